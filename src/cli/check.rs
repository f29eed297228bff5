//! `lgnc check FILE…|DIR… | --expr EXPR [--set name=value…]`: a directory
//! stands for every `.lgn` file under it (hidden directories and symbolic
//! links to directories left out), in name order.

use std::path::PathBuf;

use super::{CompileArgs, Face, EXIT_INPUT, EXIT_OK};
use crate::driver::errors::{self, Failure};
use crate::{compile_expr, compile_paths, ExprMode};

/// Arguments of `lgnc check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// Files to check (with everything they import); a directory checks
    /// every `.lgn` file under it.
    pub files: Vec<PathBuf>,
    /// Check an expression instead: a network (`spring(1e5 N/m) || damper(2e3 N*s/m)`)
    /// or a target admittance in `s` (`(s + 1)*(s + 3)/(s*(s + 2))`). With a FILE,
    /// the expression sees that file's names.
    #[arg(long, allow_hyphen_values = true)]
    pub expr: Option<String>,
    /// Values for names in --expr: `--set a=2,b=3.5N/m` (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub sets: Vec<String>,
    #[command(flatten)]
    pub compile: CompileArgs,
}

/// Runs `lgnc check`.
pub fn run(args: CheckArgs) -> u8 {
    let mut face = Face::new(&args.compile, false);
    let compilation = match compile(&args) {
        Ok(c) => c,
        Err(f) => {
            let code = face.fail_unlocated(f);
            return face.finish(code);
        }
    };
    face.report(&compilation.diagnostics, &compilation.sources);
    if compilation.has_errors() {
        return face.finish(EXIT_INPUT);
    }
    if face.format == super::MessageFormat::Human {
        let n = compilation.model.modules.len();
        eprintln!(
            "ok: {n} module{} checked, no errors",
            if n == 1 { "" } else { "s" }
        );
    }
    face.finish(EXIT_OK)
}

/// Compiles the files, or the expression in the scope of at most one file.
fn compile(args: &CheckArgs) -> Result<crate::Compilation, Failure> {
    if let Some(expr) = &args.expr {
        if args.files.len() > 1 {
            return Err(errors::usage("--expr takes at most one FILE for context"));
        }
        if let Some(f) = args.files.first() {
            errors::require_file(f)?;
        }
        return Ok(compile_expr(
            expr,
            args.files.first().cloned(),
            ExprMode::Auto,
            &args.sets,
        ));
    }
    if args.files.is_empty() {
        return Err(errors::usage(
            "nothing to check; give FILE… or --expr EXPR (see `lgnc check --help`)",
        ));
    }
    if !args.sets.is_empty() {
        return Err(errors::usage(
            "--set gives values to names of --expr; it needs --expr",
        ));
    }
    let mut files = Vec::new();
    for f in &args.files {
        if f.is_dir() {
            let before = files.len();
            lgn_files(f, &mut files);
            if files.len() == before {
                return Err(errors::usage(format!(
                    "`{}` holds no `.lgn` file",
                    f.display()
                )));
            }
        } else {
            errors::require_file(f)?;
            files.push(f.clone());
        }
    }
    Ok(compile_paths(&files))
}

/// The `.lgn` files under `dir`, in name order, depth first; hidden
/// directories (`.git`) and symbolic links to directories are skipped.
fn lgn_files(dir: &std::path::Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = rd.flatten().map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        let hidden = p
            .file_name()
            .and_then(|n| n.to_str())
            .is_some_and(|n| n.starts_with('.'));
        let link = p
            .symlink_metadata()
            .is_ok_and(|m| m.file_type().is_symlink());
        if p.is_dir() && !hidden && !link {
            lgn_files(&p, out);
        } else if p.is_file() && p.extension().is_some_and(|e| e == "lgn") {
            out.push(p);
        }
    }
}
