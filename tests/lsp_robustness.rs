//! The language server's handlers (in-process) under random edits and
//! random positions, in and out of range: every request gets a response
//! that is not an internal error (the server's per-request panic guard would
//! turn a panic into one), and no notification panics.

use std::time::{Duration, Instant};

use lsp_server::{Message, Notification, Request, RequestId};
use proptest::prelude::*;
use serde_json::{json, Value};

use lgnc::lsp::Server;

/// Snippets typed at random places: tokens of the language, broken syntax,
/// units, non-ASCII text and characters outside the BMP (two UTF-16 units).
const SNIPPETS: &[&str] = &[
    "",
    "network",
    " N = ",
    "spring(",
    ")",
    "||",
    "--",
    "damper(50 N*s/m)",
    "kg",
    "N/m^2",
    ";",
    "{",
    "}",
    "use std::",
    "use std::layouts::{L2, L3};",
    "use \"missing.lgn\";",
    "/*",
    "*/",
    "//",
    "\"",
    "µ",
    "𝄞",
    "é\n",
    "\n",
    "\r\n",
    "::",
    "L2(c1 = 1 N*s/m)",
    "const x: length = 3 kg;",
    "target T = admittance (s - 1) / (s + 2);",
    "lever(2) { spring(1 N/m) }",
    "study s {",
    "1e999",
    "0x",
    "((((((((",
    "with mlg.strut = ",
    "=",
    "..",
    "vary a in 1 .. 2;",
];

fn example_texts() -> Vec<(String, String)> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    [
        "examples/tail_down_op.lgn",
        "examples/layouts.lgn",
        "examples/bridge.lgn",
    ]
    .iter()
    .map(|p| {
        let path = root.join(p).canonicalize().expect("example exists");
        let text = std::fs::read_to_string(&path).expect("example reads");
        (format!("file://{}", path.display()), text)
    })
    .collect()
}

#[derive(Debug, Clone)]
enum Op {
    /// Replace the range between two random positions with a snippet.
    Edit(u32, u32, u32, u32, usize),
    /// Replace the whole text with a snippet.
    Full(usize),
    Request(usize, u32, u32),
    Tick,
    Save,
}

fn op() -> impl Strategy<Value = Op> {
    // Lines and characters mostly in range, sometimes far past it.
    let line = prop_oneof![4 => 0u32..40, 1 => 0u32..u32::MAX];
    let ch = prop_oneof![4 => 0u32..60, 1 => 0u32..u32::MAX];
    prop_oneof![
        6 => (line.clone(), ch.clone(), line.clone(), ch.clone(), 0..SNIPPETS.len())
            .prop_map(|(a, b, c, d, s)| Op::Edit(a, b, c, d, s)),
        1 => (0..SNIPPETS.len()).prop_map(Op::Full),
        6 => (0usize..6, line, ch).prop_map(|(m, l, c)| Op::Request(m, l, c)),
        1 => Just(Op::Tick),
        1 => Just(Op::Save),
    ]
}

fn notify(method: &str, params: Value) -> Message {
    Message::Notification(Notification::new(method.into(), params))
}

fn check_quiet(msgs: &[Message]) {
    for m in msgs {
        match m {
            Message::Response(r) => {
                if let Err(e) = &r.response_result {
                    assert_ne!(e.code, -32603, "internal error: {}", e.message);
                }
            }
            Message::Notification(n) => {
                assert_ne!(n.method, "window/logMessage", "{:?}", n.params);
            }
            Message::Request(_) => {}
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn random_edits_and_positions_never_break_the_server(
        which in 0usize..3,
        ops in proptest::collection::vec(op(), 1..40),
    ) {
        let (uri, text) = example_texts().swap_remove(which);
        let mut s = Server::default();
        let out = s.handle(notify("textDocument/didOpen", json!({"textDocument":
            {"uri": uri, "languageId": "lgn", "version": 1, "text": text}})));
        check_quiet(&out.messages);
        let mut version = 1;
        for (i, o) in ops.into_iter().enumerate() {
            let out = match o {
                Op::Edit(l1, c1, l2, c2, k) => {
                    version += 1;
                    s.handle(notify("textDocument/didChange", json!({
                        "textDocument": {"uri": uri, "version": version},
                        "contentChanges": [{"range": {
                            "start": {"line": l1, "character": c1},
                            "end": {"line": l2, "character": c2}}, "text": SNIPPETS[k]}]})))
                }
                Op::Full(k) => {
                    version += 1;
                    s.handle(notify("textDocument/didChange", json!({
                        "textDocument": {"uri": uri, "version": version},
                        "contentChanges": [{"text": SNIPPETS[k]}]})))
                }
                Op::Request(m, line, character) => {
                    let method = ["textDocument/hover", "textDocument/definition",
                        "textDocument/completion", "textDocument/documentSymbol",
                        "textDocument/formatting", "textDocument/hover"][m];
                    let params = json!({"textDocument": {"uri": uri},
                        "position": {"line": line, "character": character},
                        "options": {"tabSize": 4, "insertSpaces": true}});
                    let out = s.handle(Message::Request(Request::new(
                        RequestId::from(i as i32), method.into(), params)));
                    let answered = out.messages.iter().any(|m| matches!(m,
                        Message::Response(r) if r.id == RequestId::from(i as i32)));
                    prop_assert!(answered, "{method} got no response");
                    out
                }
                Op::Tick => s.tick(Instant::now() + Duration::from_secs(1)),
                Op::Save => s.handle(notify("textDocument/didSave",
                    json!({"textDocument": {"uri": uri}}))),
            };
            check_quiet(&out.messages);
        }
        // Whatever happened, the final text is analysed and published.
        let out = s.tick(Instant::now() + Duration::from_secs(1));
        check_quiet(&out.messages);
    }
}

/// Two scratch files, `main.lgn` importing `lib.lgn`, as (URI, text) pairs.
fn importing_pair() -> [(String, String); 2] {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("lsp-robust-pair");
    std::fs::create_dir_all(&dir).expect("dir");
    std::fs::write(dir.join("lgnc.toml"), "").expect("project root");
    let lib = "/// Soft.\nnetwork Soft = spring(1000 N/m);\nconst k0: stiffness = 5 kN/m;\n";
    let main = "use \"lib.lgn\"::{Soft, k0};\nuse std::layouts::L2;\n\nnetwork Use = Soft || spring(k0) || L2(c1 = 1 N*s/m, b1 = 2 kg);\n";
    [("lib.lgn", lib), ("main.lgn", main)].map(|(name, text)| {
        let path = dir.join(name);
        std::fs::write(&path, text).expect("write");
        let uri = format!("file://{}", path.canonicalize().expect("exists").display());
        (uri, text.to_string())
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// Edits of the imported file re-analyse the importer (overlay and
    /// dependents); requests go to either file.
    #[test]
    fn random_edits_across_an_import(ops in proptest::collection::vec((0usize..2, op()), 1..30)) {
        let docs = importing_pair();
        let mut s = Server::default();
        for (uri, text) in &docs {
            let out = s.handle(notify("textDocument/didOpen", json!({"textDocument":
                {"uri": uri, "languageId": "lgn", "version": 1, "text": text}})));
            check_quiet(&out.messages);
        }
        for (i, (d, o)) in ops.into_iter().enumerate() {
            let uri = &docs[d].0;
            let out = match o {
                Op::Edit(l1, c1, l2, c2, k) => s.handle(notify("textDocument/didChange", json!({
                    "textDocument": {"uri": uri, "version": i + 2},
                    "contentChanges": [{"range": {
                        "start": {"line": l1, "character": c1},
                        "end": {"line": l2, "character": c2}}, "text": SNIPPETS[k]}]}))),
                Op::Full(k) => s.handle(notify("textDocument/didChange", json!({
                    "textDocument": {"uri": uri, "version": i + 2},
                    "contentChanges": [{"text": SNIPPETS[k]}]}))),
                Op::Request(m, line, character) => {
                    let method = ["textDocument/hover", "textDocument/definition",
                        "textDocument/completion", "textDocument/documentSymbol",
                        "textDocument/formatting", "textDocument/definition"][m];
                    s.handle(Message::Request(Request::new(RequestId::from(i as i32),
                        method.into(), json!({"textDocument": {"uri": uri},
                        "position": {"line": line, "character": character},
                        "options": {"tabSize": 4, "insertSpaces": true}}))))
                }
                Op::Tick => s.tick(Instant::now() + Duration::from_secs(1)),
                Op::Save => s.handle(notify("textDocument/didClose",
                    json!({"textDocument": {"uri": uri}}))),
            };
            check_quiet(&out.messages);
        }
        let out = s.tick(Instant::now() + Duration::from_secs(1));
        check_quiet(&out.messages);
    }
}

#[test]
fn malformed_messages_get_errors() {
    let mut s = Server::default();
    let out = s.handle(Message::Request(Request::new(
        RequestId::from(1),
        "textDocument/hover".into(),
        json!({"nonsense": true}),
    )));
    let Some(Message::Response(r)) = out.messages.first() else {
        panic!("a response: {:?}", out.messages);
    };
    assert_eq!(
        r.response_result.as_ref().err().map(|e| e.code),
        Some(-32602)
    );
    // A notification with bad params is ignored, and the server still answers.
    let out = s.handle(notify("textDocument/didChange", json!([1, 2, 3])));
    assert!(out.messages.is_empty());
    let out = s.handle(Message::Request(Request::new(
        RequestId::from(2),
        "shutdown".into(),
        Value::Null,
    )));
    assert!(
        matches!(out.messages.first(), Some(Message::Response(r)) if r.response_result.is_ok())
    );
    assert_eq!(s.handle(notify("exit", Value::Null)).exit, Some(0));
}
