//! `lgnc fmt [--check] FILE…`: each file → its canonical text, written in
//! place, or with `--check` the list of files that would change (exit 1).

use std::path::PathBuf;

use super::{CompileArgs, Face, EXIT_INPUT, EXIT_OK};
use crate::driver::errors;
use crate::source::SourceMap;

/// Arguments of `lgnc fmt`.
#[derive(Debug, clap::Args)]
pub struct FmtArgs {
    /// Files to format.
    pub files: Vec<PathBuf>,
    /// Do not write; list the files that would change and exit 1 if any.
    #[arg(long)]
    pub check: bool,
    #[command(flatten)]
    pub compile: CompileArgs,
}

/// Runs `lgnc fmt`.
pub fn run(args: FmtArgs) -> u8 {
    let mut face = Face::new(&args.compile, false);
    let code = execute(&args, &mut face);
    face.finish(code)
}

fn execute(args: &FmtArgs, face: &mut Face) -> u8 {
    if args.files.is_empty() {
        return face.fail_unlocated(errors::usage("no files given (see `lgnc fmt --help`)"));
    }
    let mut changed = Vec::new();
    let mut failed = false;
    let mut sources = SourceMap::new();
    for path in &args.files {
        // The rule of `lgnc check`: a missing file is a usage error (E0500,
        // exit 2); a file that exists but cannot be read as UTF-8 text is an
        // input error (E0500, exit 1), and the other files are still formatted.
        if let Err(f) = errors::require_file(path) {
            return face.fail_unlocated(f);
        }
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) => {
                face.report(&[errors::unreadable_input(path, e)], &sources);
                failed = true;
                continue;
            }
        };
        let name = crate::resolve::display_name(path);
        match crate::fmt::format_in(&mut sources, &name, &text) {
            Ok(formatted) if formatted != text => {
                changed.push(path.clone());
                if !args.check {
                    if let Err(e) = crate::render::write_file(path, &formatted) {
                        return face.fail_unlocated(e.to_failure());
                    }
                }
            }
            Ok(_) => {}
            Err(diags) => {
                face.report(&diags, &sources);
                failed = true;
            }
        }
    }
    if args.check {
        for c in &changed {
            outln!("{}", c.display());
        }
        if !changed.is_empty() {
            if face.format == super::MessageFormat::Human {
                eprintln!("{} file(s) would be reformatted", changed.len());
            }
            return EXIT_INPUT;
        }
    }
    if failed {
        EXIT_INPUT
    } else {
        EXIT_OK
    }
}
