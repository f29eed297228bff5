//! `lgnc check FILE… | --expr EXPR [--set name=value…]`.

use std::path::PathBuf;

use super::{CompileArgs, Reporter, EXIT_INPUT, EXIT_OK, EXIT_USAGE};
use crate::{compile_expr, compile_paths, ExprMode};

/// Arguments of `lgnc check`.
#[derive(Debug, clap::Args)]
pub struct CheckArgs {
    /// Files to check (with everything they import).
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
    let reporter = Reporter::new(&args.compile);
    let compilation = match &args.expr {
        Some(expr) => {
            if args.files.len() > 1 {
                eprintln!("error: --expr takes at most one FILE for context");
                return EXIT_USAGE;
            }
            compile_expr(
                expr,
                args.files.first().cloned(),
                ExprMode::Auto,
                &args.sets,
            )
        }
        None => {
            if args.files.is_empty() {
                eprintln!(
                    "error: nothing to check; give FILE… or --expr EXPR (see `lgnc check --help`)"
                );
                return EXIT_USAGE;
            }
            if !args.sets.is_empty() {
                eprintln!("error: --set gives values to names of --expr; it needs --expr");
                return EXIT_USAGE;
            }
            if let Some(missing) = args.files.iter().find(|f| !f.is_file()) {
                eprintln!("error: cannot read `{}`: no such file", missing.display());
                return EXIT_USAGE;
            }
            compile_paths(&args.files)
        }
    };
    reporter.emit(&compilation.diagnostics, &compilation.sources);
    if compilation.has_errors() {
        EXIT_INPUT
    } else {
        if reporter.format == super::MessageFormat::Human {
            let n = compilation.model.modules.len();
            eprintln!(
                "ok: {n} module{} checked, no errors",
                if n == 1 { "" } else { "s" }
            );
        }
        EXIT_OK
    }
}
