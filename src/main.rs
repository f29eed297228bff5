//! The `lgnc` command: parse arguments, run, exit with the command's code.

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = lgnc::cli::Cli::parse();
    ExitCode::from(lgnc::cli::run(args))
}
