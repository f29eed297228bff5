//! The TextMate grammar in `editors/vscode/`: scope assertions in
//! `editors/vscode/tests/*.lgn` checked by `vscode-tmgrammar-test` (pinned in
//! `editors/vscode/package.json`, installed by `.ci/run`), and the grammar's
//! coverage of the language's keywords, elements and kinds.

use std::path::Path;
use std::process::Command;

fn vscode_dir() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/editors/vscode"))
}

#[test]
fn the_grammar_scopes_the_sample_as_asserted() {
    let dir = vscode_dir();
    let tool = dir.join("node_modules/.bin/vscode-tmgrammar-test");
    let node = Command::new("node").arg("--version").output();
    if !tool.is_file() || !node.is_ok_and(|o| o.status.success()) {
        eprintln!(
            "SKIPPED: vscode-tmgrammar-test not installed (apt-get install nodejs npm; \
             cd editors/vscode && npm ci)"
        );
        assert!(
            std::env::var_os("LGNC_REQUIRE_ORACLES").is_none(),
            "vscode-tmgrammar-test is required when LGNC_REQUIRE_ORACLES is set"
        );
        return;
    }
    let out = Command::new(&tool)
        .args(["-g", "syntaxes/lgn.tmLanguage.json", "tests/*.lgn"])
        .current_dir(dir)
        .output()
        .expect("vscode-tmgrammar-test runs");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.status.success(), "{text}");
    assert!(text.contains("sample.lgn run successfuly"), "{text}");
}

#[test]
fn the_grammar_knows_every_keyword_element_and_kind() {
    let grammar = std::fs::read_to_string(vscode_dir().join("syntaxes/lgn.tmLanguage.json"))
        .expect("the grammar exists");
    let g: serde_json::Value = serde_json::from_str(&grammar).expect("the grammar is JSON");
    assert_eq!(g["scopeName"], "source.lgn");
    let pest = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/grammar/lgn.pest"))
        .expect("the pest grammar exists");
    // Every keyword literal of the pest grammar (lower-case words of 2+ letters).
    let mut keywords: Vec<&str> = pest
        .split('"')
        .skip(1)
        .step_by(2)
        .filter(|w| w.len() >= 2 && w.chars().all(|c| c.is_ascii_lowercase()))
        .collect();
    keywords.sort();
    keywords.dedup();
    assert!(keywords.contains(&"network"), "{keywords:?}");
    let elements = [
        "spring",
        "damper",
        "inerter",
        "orifice",
        "gas_spring",
        "lever",
    ];
    let kinds = lgnc::units::KINDS.iter().map(|k| k.name);
    for w in keywords.into_iter().chain(elements).chain(kinds) {
        let bounded = [
            format!("({w}|"),
            format!("|{w}|"),
            format!("|{w})"),
            format!("({w})"),
        ];
        let found = bounded.iter().any(|b| grammar.contains(b.as_str()))
            || grammar.contains(&format!("\\\\b{w}\\\\b"));
        assert!(found, "the TextMate grammar does not mention `{w}`");
    }
}
