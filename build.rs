//! Build script: records the commit lgnc is built from (`LGNC_COMMIT`), so
//! that `lgnc --version` and the header of every `--shard` file name the
//! build, and `lgnc merge` refuses shards of different builds.
//!
//! The id is the short commit hash, with `-modified` when tracked files
//! differ from it, or `unknown` outside a git checkout (a source archive).

use std::path::Path;
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    // Rerun when the sources or the checked-out commit change; only paths
    // that exist (a missing one would rerun the script on every build).
    let mut watched = vec![
        "src".to_string(),
        "stdlib".to_string(),
        "build.rs".to_string(),
    ];
    for dir in [
        git(&["rev-parse", "--git-dir"]),
        git(&["rev-parse", "--git-common-dir"]),
    ]
    .into_iter()
    .flatten()
    {
        for f in ["HEAD", "refs/heads", "packed-refs"] {
            watched.push(format!("{dir}/{f}"));
        }
    }
    for p in watched.iter().filter(|p| Path::new(p).exists()) {
        println!("cargo:rerun-if-changed={p}");
    }
    let id = match git(&["rev-parse", "--short=12", "HEAD"]) {
        Some(commit) if !commit.is_empty() => {
            let status = git(&[
                "status",
                "--porcelain",
                "--untracked-files=no",
                "--",
                "src",
                "stdlib",
                "build.rs",
                "Cargo.toml",
                "Cargo.lock",
            ]);
            match status {
                Some(s) if s.is_empty() => commit,
                _ => format!("{commit}-modified"),
            }
        }
        _ => "unknown".to_string(),
    };
    println!("cargo:rustc-env=LGNC_COMMIT={id}");
}
