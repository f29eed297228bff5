//! `lgnc merge SHARD.jsonl…`: combines the JSON lines of `--shard K/N` runs
//! into the document a single run prints.

use std::path::PathBuf;

use super::{EXIT_INPUT, EXIT_OK, EXIT_USAGE};
use crate::fmt::write_atomically;
use crate::optimise::{merge_lines, ShardLine};

/// Arguments of `lgnc merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Output files of `lgnc opt --shard` or `lgnc sweep --shard`.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Write the merged JSON here instead of stdout.
    #[arg(short = 'o', long = "output", value_name = "FILE.json")]
    pub output: Option<PathBuf>,
}

/// Runs `lgnc merge`.
pub fn run(args: MergeArgs) -> u8 {
    let mut lines = Vec::new();
    for f in &args.files {
        let text = match std::fs::read_to_string(f) {
            Ok(t) => t,
            Err(e) => {
                eprintln!("error: cannot read `{}`: {e}", f.display());
                return EXIT_USAGE;
            }
        };
        for (n, line) in text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty())
        {
            match serde_json::from_str::<ShardLine>(line) {
                Ok(l) => lines.push(l),
                Err(e) => {
                    eprintln!(
                        "error: {}:{}: not a shard line of `lgnc opt/sweep --shard`: {e}",
                        f.display(),
                        n + 1
                    );
                    return EXIT_INPUT;
                }
            }
        }
    }
    let (opt, sweep) = match merge_lines(lines) {
        Ok(r) => r,
        Err(m) => {
            eprintln!("error: {m}");
            return EXIT_INPUT;
        }
    };
    let text = if opt.is_empty() {
        super::study_table::sweep_json(&sweep)
    } else if sweep.is_empty() {
        super::study_table::opt_json(&opt)
    } else {
        eprintln!("error: the shards mix sweeps and optimisations; merge them separately");
        return EXIT_INPUT;
    };
    match &args.output {
        Some(p) => match write_atomically(p, &text) {
            Ok(()) => EXIT_OK,
            Err(e) => {
                eprintln!("error: cannot write `{}`: {e}", p.display());
                EXIT_USAGE
            }
        },
        None => {
            print!("{text}");
            EXIT_OK
        }
    }
}
