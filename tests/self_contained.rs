//! The repository stands alone: no source, test, bench, example, stdlib
//! module, doc or CI script names a path outside it (the developers'
//! shared directory beside their checkout). Reference data the tests need is in
//! `tests/reference/`, with its provenance.

use std::path::{Path, PathBuf};

/// Every text file under `dir`, recursively.
fn files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
            if !matches!(name, "target" | "node_modules" | ".git") {
                files(&p, out);
            }
        } else {
            out.push(p);
        }
    }
}

#[test]
fn nothing_reads_outside_the_repository() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    // Built at run time, so this file does not match itself.
    let needle = ["..", "shared"].join("/");
    let mut all = Vec::new();
    for dir in [
        "src", "tests", "benches", "examples", "stdlib", "docs", "fuzz", "editors", ".ci",
    ] {
        files(&root.join(dir), &mut all);
    }
    for f in ["README.md", "CHANGELOG.md", "Cargo.toml", "build.rs"] {
        all.push(root.join(f));
    }
    assert!(
        all.len() > 100,
        "the walk found the repository: {}",
        all.len()
    );
    let offenders: Vec<String> = all
        .iter()
        .filter_map(|p| {
            let text = std::fs::read(p).ok()?;
            let text = String::from_utf8_lossy(&text);
            text.contains(&needle)
                .then(|| p.strip_prefix(root).unwrap_or(p).display().to_string())
        })
        .collect();
    assert!(offenders.is_empty(), "{needle} named in {offenders:?}");
}

#[test]
fn the_reference_data_the_tests_read_is_in_the_repository() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/reference");
    for f in [
        "README.md",
        "thesis-tables.toml",
        "admittances.toml",
        "synthesis-notes.md",
        "metrics-tyre-oleo.md",
        "a220-geometry.md",
    ] {
        let text = std::fs::read_to_string(root.join(f)).unwrap_or_default();
        assert!(text.len() > 200, "tests/reference/{f} is missing or empty");
    }
    let tyres = std::fs::read_dir(root.join("tyres")).map_or(0, |d| d.count());
    assert!(
        tyres > 0,
        "tests/reference/tyres/ holds the thesis's .tir files"
    );
}
