//! Hover, completion and symbols of the language server, in-process: the
//! numbers shown are those of the compiler (SI values, the PR verdict).

use lsp_server::{Message, Notification, Request, RequestId};
use serde_json::{json, Value};

use lgnc::lsp::Server;

const TEXT: &str = "use std::layouts::L2;\n\
\n\
/// Rod diameter.\n\
const d: length = 25 mm;\n\
\n\
target Bad = admittance (s - 1) / (s + 2);\n\
\n\
network Pair(k: stiffness, c: damping = 50 N*s/m) = spring(k) || damper(c);\n";

fn open(text: &str) -> (Server, String) {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("lsp-features");
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("f.lgn");
    std::fs::write(&path, text).expect("write");
    let uri = format!("file://{}", path.canonicalize().expect("exists").display());
    let mut s = Server::default();
    s.handle(Message::Notification(Notification::new(
        "textDocument/didOpen".into(),
        json!({"textDocument": {"uri": uri, "languageId": "lgn", "version": 1, "text": text}}),
    )));
    (s, uri)
}

fn request(s: &mut Server, method: &str, params: Value) -> Value {
    let out = s.handle(Message::Request(Request::new(
        RequestId::from(7),
        method.into(),
        params,
    )));
    for m in out.messages {
        if let Message::Response(r) = m {
            return r.response_result.expect("no error");
        }
    }
    panic!("no response to {method}");
}

fn hover_at(s: &mut Server, uri: &str, text: &str, needle: &str) -> String {
    let off = text.find(needle).expect("needle");
    let line = text[..off].matches('\n').count();
    let col = off - text[..off].rfind('\n').map_or(0, |i| i + 1);
    let r = request(
        s,
        "textDocument/hover",
        json!({"textDocument": {"uri": uri}, "position": {"line": line, "character": col}}),
    );
    r["contents"]["value"]
        .as_str()
        .unwrap_or_default()
        .to_string()
}

#[test]
fn hovers_show_si_values_and_verdicts() {
    let (mut s, uri) = open(TEXT);
    let h = hover_at(&mut s, &uri, TEXT, "d: length");
    // 25 mm = 0.025 m exactly as the unit table converts it.
    assert!(h.contains("= 0.025 m (length (m))"), "{h}");
    assert!(h.contains("Rod diameter."), "{h}");
    let h = hover_at(&mut s, &uri, TEXT, "Bad");
    assert!(h.contains("- zeros: 1\n"), "{h}");
    assert!(h.contains("- poles: -2\n"), "{h}");
    assert!(h.contains("positive-real: no"), "{h}");
    // A network with a parameter without a default: symbolic only.
    let h = hover_at(&mut s, &uri, TEXT, "Pair");
    assert!(h.contains("c: damping = 50 N*s/m"), "{h}");
    assert!(h.contains("need a value for `k`"), "{h}");
    assert!(h.contains("Q(s) = "), "{h}");
    // The stdlib layout through its import: symbolic admittance of Eq. 5.3b.
    let h = hover_at(&mut s, &uri, TEXT, "L2;");
    assert!(
        h.contains("network L2(c1: damping, b1: inertance, ka: stiffness = 633610 N/m)"),
        "{h}"
    );
    // A module in a `use` path: its items.
    let h = hover_at(&mut s, &uri, TEXT, "layouts::");
    assert!(h.starts_with("module `std::layouts`"), "{h}");
    assert!(h.contains("`Syn1` (network)"), "{h}");
    // A unit: its SI factor.
    let h = hover_at(&mut s, &uri, TEXT, "mm;");
    assert!(h.contains("1 mm = 0.001 m"), "{h}");
    // A parameter inside its network.
    let h = hover_at(&mut s, &uri, TEXT, "k) ||");
    assert!(h.contains("parameter of `Pair`: stiffness"), "{h}");
}

#[test]
fn completion_offers_scope_units_and_stdlib_modules() {
    let text = format!("{TEXT}network Q = spring(k) || Pa\nuse std::\n");
    let (mut s, uri) = open(&text);
    let line = text.lines().count() - 2;
    let labels = |r: Value| -> Vec<String> {
        r.as_array()
            .expect("items")
            .iter()
            .filter_map(|c| c["label"].as_str().map(String::from))
            .collect()
    };
    let r = request(
        &mut s,
        "textDocument/completion",
        json!({"textDocument": {"uri": uri}, "position": {"line": line, "character": 27}}),
    );
    let got = labels(r);
    assert!(got.contains(&"Pair".to_string()), "{got:?}");
    assert!(got.contains(&"Pa".to_string()), "{got:?}");
    assert!(got.iter().all(|l| l.starts_with("Pa")), "{got:?}");
    let r = request(
        &mut s,
        "textDocument/completion",
        json!({"textDocument": {"uri": uri}, "position": {"line": line + 1, "character": 9}}),
    );
    let got = labels(r);
    for m in ["layouts", "struts", "cases", "tyres"] {
        assert!(got.contains(&m.to_string()), "{got:?}");
    }
}

#[test]
fn symbols_outline_the_file() {
    let (mut s, uri) = open(TEXT);
    let r = request(
        &mut s,
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": uri}}),
    );
    let names: Vec<&str> = r
        .as_array()
        .expect("symbols")
        .iter()
        .filter_map(|x| x["name"].as_str())
        .collect();
    assert_eq!(names, ["d", "Bad", "Pair"]);
    let pair = &r[2];
    assert_eq!(pair["children"][0]["name"], "k");
    assert_eq!(pair["children"][1]["detail"], "damping");
    assert_eq!(
        pair["selectionRange"]["start"],
        json!({"line": 7, "character": 8})
    );
}

#[test]
fn an_overlay_replaces_the_file_on_disk() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("lsp-overlay");
    std::fs::create_dir_all(&dir).expect("dir");
    std::fs::write(dir.join("lgnc.toml"), "").expect("project root");
    let lib = dir.join("lib.lgn");
    std::fs::write(&lib, "network Soft = spring(1000 N/m);\n").expect("write");
    let main = "use \"lib.lgn\"::{Soft};\nnetwork Use = Soft;\n".to_string();
    let roots = [lgnc::resolve::RootSource::Text {
        name: "main.lgn".into(),
        path: Some(dir.join("main.lgn")),
        text: main,
    }];
    let plain = lgnc::compile(&roots, lgnc::resolve::LoadOptions::default());
    assert!(plain.diagnostics.is_empty(), "{:?}", plain.diagnostics);
    let mut opts = lgnc::resolve::LoadOptions::default();
    let key = lib.canonicalize().expect("exists");
    opts.overlay
        .insert(key, "network Hard = spring(1000 N/m);\n".into());
    let over = lgnc::compile(&roots, opts);
    // `Soft` is gone from the overlaid text: the import fails.
    assert!(over.has_errors(), "{:?}", over.diagnostics);
    let lib_file = over
        .sources
        .ids()
        .find(|&id| over.sources.file(id).path.as_deref() == Some(lib.as_path()))
        .expect("lib.lgn loaded");
    assert!(over.sources.file(lib_file).text.contains("Hard"));
}

#[test]
fn errors_in_an_unopened_import_show_on_its_use_with_their_place() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("lsp-import-error");
    std::fs::create_dir_all(&dir).expect("dir");
    std::fs::write(dir.join("lgnc.toml"), "").expect("project root");
    let lib = dir.join("lib.lgn");
    std::fs::write(&lib, "network Soft = spring(1000 kg);\n").expect("write");
    let path = dir.join("main.lgn");
    let text = "use \"lib.lgn\";\nnetwork Use = damper(1 N*s/m);\n";
    std::fs::write(&path, text).expect("write");
    let uri = format!("file://{}", path.canonicalize().expect("exists").display());
    let mut s = Server::default();
    let out = s.handle(Message::Notification(Notification::new(
        "textDocument/didOpen".into(),
        json!({"textDocument": {"uri": uri, "languageId": "lgn", "version": 1, "text": text}}),
    )));
    let Some(Message::Notification(n)) = out.messages.first() else {
        panic!("diagnostics are published: {:?}", out.messages);
    };
    let d = &n.params["diagnostics"];
    assert_eq!(d.as_array().map(Vec::len), Some(1), "{d}");
    assert_eq!(d[0]["code"], "E0200");
    assert_eq!(
        d[0]["range"],
        json!({"start": {"line": 0, "character": 0}, "end": {"line": 0, "character": 14}})
    );
    assert!(
        d[0]["message"]
            .as_str()
            .is_some_and(|m| m.starts_with("in `")),
        "{d}"
    );
    let rel = &d[0]["relatedInformation"][0]["location"];
    let lib_uri = format!("file://{}", lib.canonicalize().expect("exists").display());
    assert_eq!(rel["uri"], json!(lib_uri));
    assert_eq!(rel["range"]["start"], json!({"line": 0, "character": 22}));
}

#[test]
fn hovers_give_key_data_of_tyres_gears_and_airframes() {
    let text = "use std::tyres::mlg;\nuse std::a220_300::{a220_300_airframe, nlg};\n";
    let (mut s, uri) = open(text);
    // The tyre's radius as the Adams reader converts it (21 inch = 0.5334 m).
    let tir = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/stdlib/tyres/mlg.tir"))
        .expect("mlg.tir");
    let mut sink = lgnc::diag::Sink::new();
    let tyre = lgnc::adams::read_tyre(lgnc::source::FileId(0), &tir, &mut sink).expect("reads");
    let h = hover_at(&mut s, &uri, text, "mlg;");
    assert!(h.starts_with("```lgn\ntyre mlg\n```"), "{h}");
    let radius = format!("unloaded radius {} m", tyre.unloaded_radius_m);
    assert!(h.contains(&radius), "{radius} in {h}");
    let h = hover_at(&mut s, &uri, text, "a220_300_airframe");
    assert!(h.contains("beam(s)"), "{h}");
    assert!(h.contains("structural damping ratio"), "{h}");
    let h = hover_at(&mut s, &uri, text, "nlg}");
    assert!(h.starts_with("```lgn\ngear nlg\n```"), "{h}");
    assert!(h.contains("- stroke "), "{h}");
}

#[test]
fn study_and_landing_fields_have_hovers_and_completions() {
    let text = "use std::a220_300::a220_300;\n\
use std::cs25::{level_dlw, tail_down_dlw};\n\
\n\
landing heavy {\n    mass = 58740 kg;\n    forward = 70 m/s;\n    sink = 3.7 m/s;\n    reserve_energy = true;\n}\n\
\n\
study s {\n    aircraft = a220_300;\n    cases = [level_dlw, tail_down_dlw];\n    aggregate = worst;\n    flexibility = rigid;\n}\n";
    let (mut s, uri) = open(text);
    let h = hover_at(&mut s, &uri, text, "cases =");
    assert!(
        h.contains("field `cases` of a study") && h.contains("envelope"),
        "{h}"
    );
    let h = hover_at(&mut s, &uri, text, "reserve_energy");
    assert!(h.contains("CS 25.723(b)"), "{h}");
    // The cursor after `agg` of `aggregate = worst;`.
    let line = text
        .lines()
        .position(|l| l.trim().starts_with("aggregate"))
        .expect("line");
    let r = request(
        &mut s,
        "textDocument/completion",
        json!({"textDocument": {"uri": uri}, "position": {"line": line, "character": 7}}),
    );
    let got: Vec<String> = r
        .as_array()
        .expect("items")
        .iter()
        .filter_map(|c| c["label"].as_str().map(String::from))
        .collect();
    assert!(got.contains(&"aggregate".to_string()), "{got:?}");
}
