//! `lgnc explain [CODE]`: a code → its title and long explanation; without
//! one, the list of every code.

use super::{CompileArgs, Face, EXIT_OK};
use crate::driver::errors::{self, Failure};

/// Arguments of `lgnc explain`.
#[derive(Debug, clap::Args)]
pub struct ExplainArgs {
    /// The code, e.g. E0200; without it, every code is listed.
    pub code: Option<String>,
    #[command(flatten)]
    pub compile: CompileArgs,
}

/// Runs `lgnc explain`.
pub fn run(args: ExplainArgs) -> u8 {
    let mut face = Face::new(&args.compile, false);
    let code = match args.code {
        None => {
            for c in crate::diag::CODES {
                outln!("{}  {}", c.code, c.title);
            }
            EXIT_OK
        }
        Some(code) => match crate::diag::explain(&code) {
            Some(text) => {
                out!("{text}");
                EXIT_OK
            }
            None => face.fail_unlocated(unknown_code(&code)),
        },
    };
    face.finish(code)
}

/// E0766 with the closest code, if one is close.
fn unknown_code(code: &str) -> Failure {
    let mut d = errors::unlocated(
        "E0766",
        "no such error code",
        format!("no error code `{code}`; `lgnc explain` lists them"),
    );
    let wanted = code.trim().to_ascii_uppercase();
    if let Some(s) = crate::diag::did_you_mean(&wanted, crate::diag::CODES.iter().map(|c| c.code)) {
        d = d.with_hint(format!("did you mean `{s}`?"));
    }
    Failure::usage(d)
}
