//! `lgnc fmt [--check] FILE…`.

use std::path::PathBuf;

use super::{EXIT_INPUT, EXIT_OK, EXIT_USAGE};

/// Arguments of `lgnc fmt`.
#[derive(Debug, clap::Args)]
pub struct FmtArgs {
    /// Files to format.
    pub files: Vec<PathBuf>,
    /// Do not write; list the files that would change and exit 1 if any.
    #[arg(long)]
    pub check: bool,
}

/// Runs `lgnc fmt`.
pub fn run(args: FmtArgs) -> u8 {
    if args.files.is_empty() {
        eprintln!("error: no files given (see `lgnc fmt --help`)");
        return EXIT_USAGE;
    }
    let mut changed = Vec::new();
    let mut failed = false;
    for path in &args.files {
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("error: cannot read `{}`: {e}", path.display());
                return EXIT_USAGE;
            }
        };
        let name = crate::resolve::display_name(path);
        match crate::fmt::format_source(&name, &text) {
            Ok(formatted) => {
                if formatted != text {
                    changed.push(path.clone());
                    if !args.check {
                        if let Err(e) = crate::fmt::write_atomically(path, &formatted) {
                            eprintln!("error: cannot write `{}`: {e}", path.display());
                            return EXIT_USAGE;
                        }
                    }
                }
            }
            Err(rendered) => {
                eprint!("{rendered}");
                failed = true;
            }
        }
    }
    if args.check {
        for c in &changed {
            println!("{}", c.display());
        }
        if !changed.is_empty() {
            eprintln!("{} file(s) would be reformatted", changed.len());
            return EXIT_INPUT;
        }
    }
    if failed {
        EXIT_INPUT
    } else {
        EXIT_OK
    }
}
