//! Benchmarks of the language server's handlers, in-process: the
//! re-analysis and diagnostics after an edit (what the user waits for once the
//! debounce has passed), and a hover. Run with `cargo bench --bench lsp`.

use std::path::Path;
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion};
use lsp_server::{Message, Notification, Request, RequestId};
use serde_json::json;

fn open(path: &str) -> (lgnc::lsp::Server, String, String) {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(path)
        .canonicalize()
        .expect("file exists");
    let text = std::fs::read_to_string(&p).expect("reads");
    let uri = format!("file://{}", p.display());
    let mut s = lgnc::lsp::Server::default();
    s.handle(Message::Notification(Notification::new(
        "textDocument/didOpen".into(),
        json!({"textDocument": {"uri": uri, "languageId": "lgn", "version": 1, "text": text}}),
    )));
    (s, uri, text)
}

fn benches(c: &mut Criterion) {
    for (name, path) in [
        (
            "lsp_edit_to_diagnostics_tail_down_op",
            "examples/tail_down_op.lgn",
        ),
        ("lsp_edit_to_diagnostics_a220_300", "stdlib/a220_300.lgn"),
    ] {
        let (mut s, uri, _) = open(path);
        let mut version = 1;
        c.bench_function(name, |b| {
            b.iter(|| {
                version += 1;
                // Insert and remove a space at the top: two edits, one analysis.
                for text in [" ", ""] {
                    let end = if text.is_empty() { 1 } else { 0 };
                    s.handle(Message::Notification(Notification::new(
                        "textDocument/didChange".into(),
                        json!({"textDocument": {"uri": uri, "version": version},
                           "contentChanges": [{"range": {"start": {"line": 0, "character": 0},
                               "end": {"line": 0, "character": end}}, "text": text}]}),
                    )));
                }
                s.tick(Instant::now() + Duration::from_secs(1))
            })
        });
    }
    let (mut s, uri, text) = open("examples/layouts.lgn");
    let at = text.find("Syn1_opt").expect("Syn1_opt");
    let line = text[..at].matches('\n').count();
    let col = at - text[..at].rfind('\n').map_or(0, |i| i + 1);
    c.bench_function("lsp_hover_syn1_opt", |b| {
        b.iter(|| {
            s.handle(Message::Request(Request::new(
                RequestId::from(1),
                "textDocument/hover".into(),
                json!({"textDocument": {"uri": uri}, "position": {"line": line, "character": col}}),
            )))
        })
    });
}

criterion_group!(lsp, benches);
criterion_main!(lsp);
