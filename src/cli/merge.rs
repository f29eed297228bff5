//! `lgnc merge SHARD.jsonl…`: the JSON lines of `--shard K/N` runs → the
//! document a single run prints (on stdout, or in `-o FILE`).

use std::path::{Path, PathBuf};

use super::{CompileArgs, Face, EXIT_OK};
use crate::driver::errors::{self, Failure};
use crate::optimise::{merge_shards, parse_shard, ShardFile};
use crate::render::write_file;

/// Arguments of `lgnc merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// Output files of `lgnc opt --shard` or `lgnc sweep --shard`.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// Write the merged JSON here instead of stdout.
    #[arg(short = 'o', long = "output", value_name = "FILE.json")]
    pub output: Option<PathBuf>,
    #[command(flatten)]
    pub compile: CompileArgs,
}

/// Runs `lgnc merge`.
pub fn run(args: MergeArgs) -> u8 {
    let mut face = Face::new(&args.compile, true);
    let code = match execute(&args) {
        Ok(()) => EXIT_OK,
        Err(f) => face.fail_unlocated(f),
    };
    face.finish(code)
}

fn execute(args: &MergeArgs) -> Result<(), Failure> {
    let mut files = Vec::new();
    for f in &args.files {
        files.push(read_shard(f)?);
    }
    let invalid =
        |m: String| Failure::input(errors::unlocated("E0765", "cannot merge the shards", m));
    let merged = merge_shards(&files).map_err(invalid)?;
    for w in &merged.warnings {
        super::output::warn(w.clone());
    }
    let text = if merged.opt.is_empty() {
        crate::render::tables::sweep_json(&merged.sweep)
    } else if merged.sweep.is_empty() {
        crate::render::tables::opt_json(&merged.opt)
    } else {
        return Err(invalid(
            "the shards mix sweeps and optimisations; merge them separately".to_string(),
        ));
    };
    match &args.output {
        Some(p) => write_file(p, &text).map_err(|e| e.to_failure()),
        None => {
            out!("{text}");
            Ok(())
        }
    }
}

/// One complete shard file (E0500 unreadable, E0765 not a complete shard).
fn read_shard(f: &Path) -> Result<ShardFile, Failure> {
    let text = std::fs::read_to_string(f).map_err(|e| errors::unreadable(f, e))?;
    let name = f.display().to_string();
    parse_shard(&text)
        .map_err(|e| format!("`{name}`: {e}"))
        .and_then(|p| p.into_complete(&name))
        .map_err(|m| Failure::input(errors::unlocated("E0765", "cannot merge the shards", m)))
}
