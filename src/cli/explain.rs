//! `lgnc explain CODE`: the long description of an error code.

use super::{EXIT_OK, EXIT_USAGE};

/// Arguments of `lgnc explain`.
#[derive(Debug, clap::Args)]
pub struct ExplainArgs {
    /// The code, e.g. E0200; without it, every code is listed.
    pub code: Option<String>,
}

/// Runs `lgnc explain`.
pub fn run(args: ExplainArgs) -> u8 {
    match args.code {
        None => {
            for c in crate::diag::CODES {
                println!("{}  {}", c.code, c.title);
            }
            EXIT_OK
        }
        Some(code) => match crate::diag::explain(&code) {
            Some(text) => {
                print!("{text}");
                EXIT_OK
            }
            None => {
                eprintln!("error: no error code `{code}`; `lgnc explain` lists them");
                EXIT_USAGE
            }
        },
    }
}
