//! The architecture's rules, read from the source: which top-level module
//! of `src/` names which (`crate::x` paths and `use crate::{x, ...}` lists).
//!
//! - Numeric modules never import the front end (syntax, ast, resolve,
//!   check), diagnostics, the driver layer (elaborate), the faces (cli, lsp)
//!   or the formatter, and never re-enter the front end through the crate
//!   root's `compile*` functions.
//! - `metrics` is a leaf: it imports nothing of the crate.
//! - Only the faces import `cli` and `lsp`; `lib.rs` imports no `cli`.
//! - No cycle between top-level modules.

mod common;

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

const NUMERIC: &[&str] = &[
    "algebra", "pr", "synth", "lower", "network", "airframe", "gear", "tyre", "sim", "metrics",
    "optimise", "bode", "export", "units", "model",
];
const UPPER: &[&str] = &[
    "syntax",
    "ast",
    "resolve",
    "check",
    "diag",
    "elaborate",
    "driver",
    "cli",
    "lsp",
    "fmt",
    "render",
];
const FACES: &[&str] = &["cli", "lsp"];

/// The source without `//` comments (doc comments name modules in prose).
fn code(text: &str) -> String {
    text.lines()
        .map(|l| match l.find("//") {
            Some(i) if !l[..i].contains('"') => &l[..i],
            _ => l,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Names following `crate::`, including each name of a `crate::{a, b::c}` list.
fn crate_names(text: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    let mut rest = text;
    while let Some(i) = rest.find("crate::") {
        rest = &rest[i + "crate::".len()..];
        if let Some(list) = rest.strip_prefix('{') {
            let end = list.find('}').unwrap_or(list.len());
            for part in list[..end].split(',') {
                let name: String = part
                    .trim()
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                if !name.is_empty() {
                    out.insert(name);
                }
            }
        } else {
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            out.insert(name);
        }
    }
    out
}

/// Top-level module → the crate-level names its files use.
fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for f in common::files_with_ext(&src, "rs") {
        let rel = f.strip_prefix(&src).expect("under src");
        let first = rel.components().next().expect("a component");
        let module = first
            .as_os_str()
            .to_string_lossy()
            .trim_end_matches(".rs")
            .to_string();
        if module == "main" {
            continue;
        }
        let text = code(&std::fs::read_to_string(&f).expect("readable"));
        let names = crate_names(&text);
        let entry = g.entry(module.clone()).or_default();
        entry.extend(names.into_iter().filter(|n| *n != module));
    }
    g
}

fn modules(g: &BTreeMap<String, BTreeSet<String>>) -> BTreeSet<String> {
    g.keys().filter(|k| *k != "lib").cloned().collect()
}

#[test]
fn numeric_modules_import_no_front_end_face_or_diagnostics() {
    let g = graph();
    let mut bad = Vec::new();
    for m in NUMERIC {
        for name in g.get(*m).into_iter().flatten() {
            if UPPER.contains(&name.as_str()) || name.starts_with("compile") {
                bad.push(format!("{m} uses crate::{name}"));
            }
        }
    }
    assert!(
        bad.is_empty(),
        "numeric modules reach upward:\n{}",
        bad.join("\n")
    );
}

#[test]
fn metrics_is_a_leaf() {
    let g = graph();
    let used: Vec<&String> = g
        .get("metrics")
        .into_iter()
        .flatten()
        .filter(|n| modules(&g).contains(*n))
        .collect();
    assert!(used.is_empty(), "metrics imports {used:?}");
}

#[test]
fn only_faces_import_the_faces() {
    let g = graph();
    let mut bad = Vec::new();
    for (m, names) in &g {
        for face in FACES {
            if names.contains(*face) && !FACES.contains(&m.as_str()) {
                bad.push(format!("{m} uses crate::{face}"));
            }
        }
    }
    let lib = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("src/lib.rs"))
        .expect("lib.rs");
    let lib = code(&lib);
    for line in lib.lines() {
        let t = line.trim();
        if (t.contains("cli::") || t.contains("cli;")) && t != "pub mod cli;" {
            bad.push(format!("lib.rs: {t}"));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn no_cycle_between_top_level_modules() {
    let g = graph();
    let mods = modules(&g);
    // Kahn's algorithm on the module graph: what is left over lies on a cycle.
    let edges: BTreeMap<&String, Vec<&String>> = mods
        .iter()
        .map(|m| {
            let to = g[m].iter().filter(|n| mods.contains(*n)).collect();
            (m, to)
        })
        .collect();
    let mut indegree: BTreeMap<&String, usize> = mods.iter().map(|m| (m, 0)).collect();
    for to in edges.values() {
        for t in to {
            *indegree.get_mut(t).expect("a module") += 1;
        }
    }
    let mut ready: Vec<&String> = indegree
        .iter()
        .filter(|(_, d)| **d == 0)
        .map(|(m, _)| *m)
        .collect();
    let mut done = BTreeSet::new();
    while let Some(m) = ready.pop() {
        done.insert(m);
        for t in &edges[m] {
            let d = indegree.get_mut(t).expect("a module");
            *d -= 1;
            if *d == 0 {
                ready.push(t);
            }
        }
    }
    let cyclic: Vec<&String> = mods.iter().filter(|m| !done.contains(m)).collect();
    assert!(cyclic.is_empty(), "modules on a cycle: {cyclic:?}");
}

#[test]
fn the_reader_sees_use_lists() {
    let names =
        crate_names("use crate::{model::Net, diag::Diagnostic};\nlet x = crate::sim::run();");
    assert_eq!(
        names.into_iter().collect::<Vec<_>>(),
        ["diag", "model", "sim"]
    );
}
