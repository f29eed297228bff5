//! `lgnc lsp` as a child process, spoken to in JSON-RPC over stdio: the
//! session an editor has while someone types, checked against `lgnc check`
//! and `lgnc fmt` on the same text.

mod common;

use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{channel, Receiver};
use std::time::Duration;

use serde_json::{json, Value};

/// Generous: the first analysis of a file with the stdlib takes milliseconds.
const WAIT: Duration = Duration::from_secs(30);

struct Client {
    child: Child,
    stdin: ChildStdin,
    rx: Receiver<Value>,
    next_id: i64,
}

impl Client {
    fn start() -> Client {
        let mut child = Command::new(env!("CARGO_BIN_EXE_lgnc"))
            .arg("lsp")
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("lgnc lsp starts");
        let stdin = child.stdin.take().expect("stdin is piped");
        let stdout = child.stdout.take().expect("stdout is piped");
        let (tx, rx) = channel();
        std::thread::spawn(move || {
            let mut r = BufReader::new(stdout);
            loop {
                let mut len = None;
                loop {
                    let mut line = String::new();
                    if r.read_line(&mut line).unwrap_or(0) == 0 {
                        return;
                    }
                    let line = line.trim_end();
                    if line.is_empty() {
                        break;
                    }
                    if let Some(v) = line.strip_prefix("Content-Length: ") {
                        len = v.parse::<usize>().ok();
                    }
                }
                let mut body = vec![0; len.expect("every message has a Content-Length")];
                if r.read_exact(&mut body).is_err() {
                    return;
                }
                let v: Value = serde_json::from_slice(&body).expect("the server sends JSON");
                if tx.send(v).is_err() {
                    return;
                }
            }
        });
        Client {
            child,
            stdin,
            rx,
            next_id: 1,
        }
    }

    fn send(&mut self, v: Value) {
        let body = v.to_string();
        write!(self.stdin, "Content-Length: {}\r\n\r\n{body}", body.len()).expect("write");
        self.stdin.flush().expect("flush");
    }

    fn notify(&mut self, method: &str, params: Value) {
        self.send(json!({"jsonrpc": "2.0", "method": method, "params": params}));
    }

    /// Sends a request and returns its response (other messages are skipped).
    fn request(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        self.send(json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        self.wait_for(|m| m["id"] == json!(id))
    }

    fn wait_for(&mut self, want: impl Fn(&Value) -> bool) -> Value {
        loop {
            let m = self
                .rx
                .recv_timeout(WAIT)
                .expect("the server answers in time");
            if want(&m) {
                return m;
            }
        }
    }

    /// The next diagnostics published for `uri`.
    fn diagnostics(&mut self, uri: &str) -> Vec<Value> {
        let m = self.wait_for(|m| {
            m["method"] == "textDocument/publishDiagnostics" && m["params"]["uri"] == uri
        });
        m["params"]["diagnostics"]
            .as_array()
            .expect("diagnostics are a list")
            .clone()
    }
}

fn uri(p: &Path) -> String {
    let p = p.canonicalize().expect("the test file exists");
    format!("file://{}", p.display())
}

fn scratch(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch dir");
    d
}

/// The LSP position (UTF-16) of byte `offset` in `text`, computed independently of the server.
fn pos(text: &str, offset: usize) -> Value {
    let line = text[..offset].matches('\n').count();
    let start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    json!({"line": line, "character": text[start..offset].encode_utf16().count()})
}

const NETS: &str = "use std::layouts::L2;\n\
\n\
/// A spring and a damper.\n\
network N = /* µ𝄞 */ spring(1000 N/m) || damper(50 kg);\n\
\n\
network M = L2(c1 = 100 N*s/m, b1 = 200 kg);\n";

#[test]
fn an_editor_session() {
    let dir = scratch("lsp-session");
    let file = dir.join("nets.lgn");
    std::fs::write(&file, NETS).expect("write");
    let u = uri(&file);
    let mut c = Client::start();

    let init = c.request(
        "initialize",
        json!({"processId": null, "rootUri": null, "capabilities": {}}),
    );
    let caps = &init["result"]["capabilities"];
    assert_eq!(caps["hoverProvider"], json!(true), "{init}");
    assert_eq!(
        caps["textDocumentSync"]["change"],
        json!(2),
        "incremental sync"
    );
    c.notify("initialized", json!({}));

    // didOpen of a file with a dimension error: the diagnostic of `lgnc check`, in UTF-16.
    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": u, "languageId": "lgn", "version": 1, "text": NETS}}),
    );
    let diags = c.diagnostics(&u);
    let (code, check_json, _) = common::lgnc(&[
        "check",
        "--message-format",
        "json",
        file.to_str().expect("utf-8 path"),
    ]);
    assert_eq!(code, 1);
    let check: Value = serde_json::from_str(&check_json).expect("check prints JSON");
    let expected = &check["diagnostics"][0];
    assert_eq!(diags.len(), 1, "{diags:?}");
    let d = &diags[0];
    assert_eq!(d["code"], expected["code"]);
    assert_eq!(d["code"], "E0200");
    assert_eq!(d["severity"], 1);
    let span = &expected["spans"][0];
    let (a, b) = (
        span["byte_start"].as_u64().expect("offset") as usize,
        span["byte_end"].as_u64().expect("offset") as usize,
    );
    assert_eq!(&NETS[a..b], "50 kg");
    assert_eq!(
        d["range"],
        json!({"start": pos(NETS, a), "end": pos(NETS, b)})
    );
    // 𝄞 is one character for `lgnc check` but two UTF-16 units for the LSP.
    assert_eq!(
        d["range"]["start"]["character"].as_u64(),
        Some(span["column_start"].as_u64().expect("column") - 1 + 1)
    );
    let msg = d["message"].as_str().expect("message");
    assert!(msg.starts_with("dimension mismatch\n"), "{msg}");
    assert!(
        msg.contains(span["label"].as_str().expect("label")),
        "{msg}"
    );
    for child in expected["children"].as_array().expect("children") {
        assert!(
            msg.contains(child["message"].as_str().expect("text")),
            "{msg}"
        );
    }

    // didChange (incremental) that fixes it: empty diagnostics after the debounce.
    let fixed = NETS.replace("50 kg", "50 N*s/m");
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": u, "version": 2},
               "contentChanges": [{"range": {"start": pos(NETS, a), "end": pos(NETS, b)}, "text": "50 N*s/m"}]}),
    );
    assert_eq!(c.diagnostics(&u), Vec::<Value>::new());

    // Hover on a network name: Q = k/s + c = (c s + k)/s, a pole at 0, a zero at -k/c.
    let at = fixed.find("network N").expect("N") + "network ".len();
    let h = c.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": u}, "position": pos(&fixed, at)}),
    );
    let text = h["result"]["contents"]["value"]
        .as_str()
        .expect("markdown")
        .to_string();
    assert!(text.contains("Q(s) = (50 s + 1000) / (s)"), "{text}");
    assert!(text.contains("- poles: 0\n"), "{text}");
    assert!(text.contains("- zeros: -20\n"), "{text}");
    assert!(text.contains("positive-real: yes"), "{text}");
    // An instance of a stdlib layout: the same admittance as `lgnc admittance`.
    let at = fixed.find("network M").expect("M") + "network ".len();
    let h = c.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": u}, "position": pos(&fixed, at)}),
    );
    let text = h["result"]["contents"]["value"]
        .as_str()
        .expect("markdown")
        .to_string();
    // `lgnc admittance` on the fixed text (the file on disk still has the error).
    std::fs::write(&file, &fixed).expect("write");
    let (_, adm, _) = common::lgnc(&[
        "admittance",
        "--format",
        "json",
        file.to_str().expect("utf-8"),
        "M",
    ]);
    let adm: Value = serde_json::from_str(&adm).expect("admittance JSON");
    assert_eq!(adm["positive_real"], json!(true));
    let poles = adm["poles"].as_array().expect("poles");
    let line = text
        .lines()
        .find(|l| l.starts_with("- poles: "))
        .expect("poles line");
    let shown: Vec<f64> = line["- poles: ".len()..]
        .split(", ")
        .map(|p| p.parse().expect("real poles"))
        .collect();
    assert_eq!(shown.len(), poles.len(), "{text}");
    for (s, p) in shown.iter().zip(poles) {
        let re = p[0].as_f64().expect("re");
        assert!((s - re).abs() <= 1e-5 * re.abs().max(1.0), "{s} vs {re}");
    }

    // Definition of an imported name: the stdlib file and the range of its name.
    // The stdlib as the server reads it: the binary's embedded copy.
    let layouts = lgnc::resolve::stdlib_dir()
        .expect("the stdlib")
        .join("layouts.lgn");
    let std_text = std::fs::read_to_string(&layouts).expect("stdlib");
    let def_at = std_text.find("network L2(").expect("L2 in stdlib") + "network ".len();
    let want = json!({"uri": uri(&layouts),
        "range": {"start": pos(&std_text, def_at), "end": pos(&std_text, def_at + 2)}});
    for at in [
        fixed.find("L2;").expect("use"),
        fixed.find("L2(").expect("call") + 1,
    ] {
        let r = c.request(
            "textDocument/definition",
            json!({"textDocument": {"uri": u}, "position": pos(&fixed, at)}),
        );
        assert_eq!(r["result"], want, "at byte {at}");
    }

    // Formatting: the edit gives the text `lgnc fmt` writes.
    let messy = "network   N=spring(1000 N/m)||damper(50 N*s/m) ;\n";
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": u, "version": 3}, "contentChanges": [{"text": messy}]}),
    );
    let r = c.request(
        "textDocument/formatting",
        json!({"textDocument": {"uri": u}, "options": {"tabSize": 4, "insertSpaces": true}}),
    );
    let edits = r["result"].as_array().expect("edits").clone();
    assert_eq!(edits.len(), 1, "{r}");
    assert_eq!(
        edits[0]["range"]["start"],
        json!({"line": 0, "character": 0})
    );
    assert_eq!(edits[0]["range"]["end"], json!({"line": 1, "character": 0}));
    std::fs::write(&file, messy).expect("write");
    let (code, _, err) = common::lgnc(&["fmt", file.to_str().expect("utf-8")]);
    assert_eq!(code, 0, "{err}");
    let formatted = std::fs::read_to_string(&file).expect("read");
    assert_ne!(formatted, messy);
    assert_eq!(edits[0]["newText"], json!(formatted));

    // Requests it cannot answer get errors, and the server keeps going.
    let r = c.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": u}, "position": {"line": 9999, "character": 0}}),
    );
    assert_eq!(r["error"]["code"], json!(-32602), "{r}");
    let r = c.request("textDocument/notAMethod", json!({}));
    assert_eq!(r["error"]["code"], json!(-32601), "{r}");
    let r = c.request(
        "textDocument/hover",
        json!({"textDocument": {"uri": "file:///nowhere.lgn"}, "position": {"line": 0, "character": 0}}),
    );
    assert!(r["error"].is_object(), "{r}");

    let r = c.request("shutdown", Value::Null);
    assert_eq!(r["result"], Value::Null);
    c.notify("exit", Value::Null);
    let status = c.child.wait().expect("lgnc lsp exits");
    assert!(status.success(), "{status:?}");
}

#[test]
fn an_unsaved_edit_of_an_imported_file_reaches_its_importers() {
    let dir = scratch("lsp-imports");
    let lib = dir.join("lib.lgn");
    let main = dir.join("main.lgn");
    let lib_text = "network Soft = spring(1000 N/m);\n";
    let main_text = "use \"lib.lgn\"::{Soft};\n\nnetwork Use = Soft || damper(5 N*s/m);\n";
    std::fs::write(&lib, lib_text).expect("write");
    std::fs::write(&main, main_text).expect("write");
    let (lu, mu) = (uri(&lib), uri(&main));
    let mut c = Client::start();
    c.request("initialize", json!({"processId": null, "capabilities": {}}));
    c.notify("initialized", json!({}));
    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": mu, "languageId": "lgn", "version": 1, "text": main_text}}),
    );
    assert_eq!(c.diagnostics(&mu), Vec::<Value>::new());
    c.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": lu, "languageId": "lgn", "version": 1, "text": lib_text}}),
    );
    assert_eq!(c.diagnostics(&lu), Vec::<Value>::new());

    // Rename `Soft` in the editor without saving: main.lgn loses its import.
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": lu, "version": 2},
               "contentChanges": [{"text": "network Hard = spring(9000 N/m);\n"}]}),
    );
    let d = c.diagnostics(&mu);
    assert!(!d.is_empty(), "main.lgn should see the unsaved rename");
    assert!(d.iter().all(|x| x["severity"] == 1), "{d:?}");
    // Go-to-definition from main into lib follows the buffer, not the disk.
    c.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": lu, "version": 3},
               "contentChanges": [{"text": "\n\nnetwork Soft = spring(2000 N/m);\n"}]}),
    );
    assert_eq!(c.diagnostics(&mu), Vec::<Value>::new());
    let at = main_text.find("Soft ||").expect("use of Soft");
    let r = c.request(
        "textDocument/definition",
        json!({"textDocument": {"uri": mu}, "position": pos(main_text, at)}),
    );
    assert_eq!(r["result"]["uri"], json!(lu));
    assert_eq!(
        r["result"]["range"]["start"],
        json!({"line": 2, "character": 8})
    );

    // Symbols of the importer.
    let r = c.request(
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": mu}}),
    );
    let names: Vec<&str> = r["result"]
        .as_array()
        .expect("symbols")
        .iter()
        .filter_map(|s| s["name"].as_str())
        .collect();
    assert_eq!(names, ["Use"]);

    c.request("shutdown", Value::Null);
    c.notify("exit", Value::Null);
    assert!(c.child.wait().expect("exits").success());
}

impl Client {
    fn raw(&mut self, bytes: &[u8]) {
        self.stdin.write_all(bytes).expect("write");
        self.stdin.flush().expect("flush");
    }
}

/// Malformed frames are answered (−32700 for a body that is not JSON or not
/// UTF-8, −32600 for JSON that is no message) and skipped; the server stays
/// up and answers the valid request that follows each of them.
#[test]
fn malformed_frames_are_answered_and_the_server_goes_on() {
    let mut c = Client::start();
    let init = c.request("initialize", json!({"capabilities": {}}));
    assert!(init["result"]["capabilities"].is_object(), "{init}");
    c.notify("initialized", json!({}));
    let not_json = b"{not json}";
    let bad_frames: Vec<(Vec<u8>, Option<i64>)> = vec![
        (
            format!("Content-Length: {}\r\n\r\n", not_json.len())
                .into_bytes()
                .into_iter()
                .chain(not_json.iter().copied())
                .collect(),
            Some(-32700),
        ),
        (b"Content-Length: 2\r\n\r\n{}".to_vec(), Some(-32600)),
        (
            b"Content-Length: 4\r\n\r\n\xff\xfe\xfd\xfc".to_vec(),
            Some(-32700),
        ),
        (b"Content-Length: nope\r\n\r\n".to_vec(), Some(-32700)),
        (b"garbage without headers\r\n".to_vec(), Some(-32700)),
        // A short Content-Length: the rest of the body is skipped as garbage.
        (
            b"Content-Length: 5\r\n\r\n{\"jsonrpc\":\"2.0\",\"id\":99,\"method\":\"x\"}\r\n"
                .to_vec(),
            None,
        ),
    ];
    for (i, (frame, code)) in bad_frames.into_iter().enumerate() {
        c.raw(&frame);
        if let Some(code) = code {
            let e = c.wait_for(|m| m.get("error").is_some() && m["id"].is_null());
            assert_eq!(e["error"]["code"], json!(code), "frame {i}: {e}");
        }
        // The next valid request is answered.
        let r = c.request(
            "textDocument/documentSymbol",
            json!({"textDocument": {"uri": "file:///none.lgn"}}),
        );
        assert!(
            r.get("error").is_some() || r.get("result").is_some(),
            "frame {i}: {r}"
        );
    }
    c.request("shutdown", Value::Null);
    c.notify("exit", Value::Null);
    let status = c.child.wait().expect("exits");
    assert_eq!(status.code(), Some(0));
}
