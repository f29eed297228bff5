//! Build script: records the commit lgnc is built from (`LGNC_COMMIT`), so
//! that `lgnc --version` and the header of every `--shard` file name the
//! build, and `lgnc merge` refuses shards of different builds.
//!
//! The id is the short commit hash, with `-modified` when tracked files
//! differ from it, or `unknown` outside a git checkout (a source archive).
//!
//! It also lists the stdlib's files for embedding (`$OUT_DIR/stdlib.rs`: a
//! table of relative names and `include_bytes!`), so that the binary needs
//! no source tree beside it (`src/resolve/embedded.rs`).

use std::path::{Path, PathBuf};
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// Every file under `dir`, relative to `root`, sorted.
fn files(root: &Path, dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = rd.flatten().map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            files(root, &p, out);
        } else if p.is_file() {
            out.push(p.strip_prefix(root).unwrap_or(&p).to_path_buf());
        }
    }
}

/// `$OUT_DIR/stdlib.rs`: `(relative name, bytes)` of every stdlib file.
fn embed_stdlib() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("stdlib");
    let mut list = Vec::new();
    files(&root, &root, &mut list);
    let mut code = String::from("pub static FILES: &[(&str, &[u8])] = &[\n");
    for rel in &list {
        let name = rel.to_string_lossy().replace('\\', "/");
        let abs = root.join(rel);
        code.push_str(&format!(
            "    ({name:?}, include_bytes!({:?})),\n",
            abs.display().to_string()
        ));
    }
    code.push_str("];\n");
    let out = PathBuf::from(std::env::var("OUT_DIR").unwrap_or_else(|_| ".".into()));
    std::fs::write(out.join("stdlib.rs"), code).unwrap_or_else(|e| panic!("stdlib.rs: {e}"));
}

fn main() {
    embed_stdlib();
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
