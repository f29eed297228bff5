//! Issue 17, items 2 and 3: input that is long or shared, not big, never
//! overflows the stack or takes exponential time. Every case runs the
//! `lgnc` binary as a child process with a wall-time cap, so that a stack
//! overflow (abort, exit 134) or a hang is a test failure rather than the
//! end of the test harness.
//!
//! - flat chains of 10⁵ terms in each operator (`+ - * / ^`, `||`, `--`)
//!   through `check`, `fmt` and `admittance`;
//! - a constant chain of 10⁴ written in reverse order, also closing a cycle;
//! - nesting past the limit (E0790) refused cleanly;
//! - a network of 2⁴⁰ leaves built from shared named networks through
//!   `check`, `admittance`, `lower` and `export` (E0791), and hovered in the
//!   language server.

use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::mpsc::channel;
use std::time::{Duration, Instant};

use serde_json::{json, Value};

/// Terms in each flat chain.
const TERMS: usize = 100_000;

/// Wall-time cap of one command: far above the ~2 s these take on a loaded
/// 2-core machine, far below a hang or an exponential blow-up.
const CAP: Duration = Duration::from_secs(90);

fn scratch(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("hardening_deep")
        .join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch dir");
    d
}

/// Runs `lgnc args` in `dir` with the wall-time cap: (exit code, stdout,
/// stderr, elapsed). A signal (stack overflow) or a timeout fails the test.
fn run(dir: &Path, args: &[&str]) -> (i32, String, String, Duration) {
    let start = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_lgnc"))
        .args(args)
        .current_dir(dir)
        .env("NO_COLOR", "1")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("lgnc runs");
    let mut out = child.stdout.take().expect("piped");
    let mut err = child.stderr.take().expect("piped");
    let so = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = out.read_to_end(&mut s);
        s
    });
    let se = std::thread::spawn(move || {
        let mut s = Vec::new();
        let _ = err.read_to_end(&mut s);
        s
    });
    let status = loop {
        if let Some(st) = child.try_wait().expect("wait") {
            break st;
        }
        if start.elapsed() > CAP {
            let _ = child.kill();
            let _ = child.wait();
            panic!("lgnc {args:?} ran longer than {CAP:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let elapsed = start.elapsed();
    let stdout = String::from_utf8_lossy(&so.join().expect("reader")).into_owned();
    let stderr = String::from_utf8_lossy(&se.join().expect("reader")).into_owned();
    let Some(code) = status.code() else {
        panic!(
            "lgnc {args:?} was killed by a signal ({status}); stderr: {}",
            head(&stderr)
        );
    };
    (code, stdout, stderr, elapsed)
}

/// The start of a long text, for failure messages.
fn head(s: &str) -> String {
    s.chars().take(600).collect()
}

fn chain(operand: &str, op: &str, n: usize) -> String {
    let mut s = String::with_capacity(n * (operand.len() + op.len() + 2));
    for i in 0..n {
        if i > 0 {
            s.push(' ');
            s.push_str(op);
            s.push(' ');
        }
        s.push_str(operand);
    }
    s
}

/// `check`, `fmt` (twice: the second is a no-op), `check` of the formatted
/// file and `admittance NAME`: all succeed; the admittance is positive-real.
fn through_the_pipeline(dir: &Path, text: &str, name: &str) {
    let file = dir.join("long.lgn");
    std::fs::write(&file, text).expect("write");
    let f = "long.lgn";
    let (code, _, err, _) = run(dir, &["check", f]);
    assert_eq!(code, 0, "check: {}", head(&err));
    let (code, _, err, _) = run(dir, &["fmt", f]);
    assert_eq!(code, 0, "fmt: {}", head(&err));
    let (code, out, err, _) = run(dir, &["fmt", "--check", f]);
    assert_eq!(code, 0, "fmt is idempotent: {} {}", head(&out), head(&err));
    let (code, _, err, _) = run(dir, &["check", f]);
    assert_eq!(code, 0, "check after fmt: {}", head(&err));
    let (code, out, err, _) = run(dir, &["admittance", f, name]);
    assert_eq!(code, 0, "admittance: {}", head(&err));
    assert!(out.contains("positive-real: yes"), "{}", head(&out));
}

#[test]
fn flat_arithmetic_chains_of_1e5_terms() {
    // Each constant is a positive stiffness; `-` starts high enough to stay positive.
    for (op, first) in [("+", "1"), ("-", "1e6"), ("*", "1"), ("/", "1"), ("^", "1")] {
        let dir = scratch(&format!("arith-{}", op.as_bytes()[0]));
        let mut expr = String::from(first);
        expr.push_str(&format!(" {op} "));
        expr.push_str(&chain("1", op, TERMS - 1));
        let text =
            format!("const x = {expr};\nnetwork n = spring(x * 1 N/m) || damper(1 N*s/m);\n");
        through_the_pipeline(&dir, &text, "n");
    }
}

#[test]
fn flat_chains_of_parameters_and_of_s() {
    // Not folded at check time: the chain stays in the model and is
    // evaluated, symbolically too, without recursion per operand.
    let dir = scratch("params");
    let text = format!(
        "network p(k: stiffness = 1 N/m) = spring({}) || damper(1 N*s/m);\n\
         target t = admittance ({}) / s;\n",
        chain("k", "+", TERMS),
        chain("s", "+", TERMS),
    );
    through_the_pipeline(&dir, &text, "p");
    let (code, out, err, _) = run(&dir, &["admittance", "long.lgn", "t"]);
    assert_eq!(code, 0, "{}", head(&err));
    assert!(out.contains("positive-real: yes"), "{}", head(&out));
}

#[test]
fn flat_network_chains_of_1e5_springs() {
    for (op, tag) in [("||", "par"), ("--", "ser")] {
        let dir = scratch(tag);
        let text = format!("network n = {};\n", chain("spring(1 N/m)", op, TERMS));
        through_the_pipeline(&dir, &text, "n");
    }
}

#[test]
fn reverse_constant_chain_of_1e4() {
    let dir = scratch("reverse");
    let n = 10_000;
    let mut text: String = (0..n)
        .map(|i| format!("const c{i} = c{} + 1;\n", i + 1))
        .collect();
    text.push_str(&format!(
        "const c{n} = 1;\nnetwork s = spring(c0 * 1 N/m);\n"
    ));
    std::fs::write(dir.join("rev.lgn"), &text).expect("write");
    let (code, _, err, _) = run(&dir, &["check", "rev.lgn"]);
    assert_eq!(code, 0, "{}", head(&err));
    let (code, out, err, _) = run(&dir, &["admittance", "rev.lgn", "s", "--format", "json"]);
    assert_eq!(code, 0, "{}", head(&err));
    let v: Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v["numerator"], json!([(n + 1) as f64]), "{v}");

    // The same chain closing a cycle: one E0105, at the constant the
    // evaluation meets again, and no deep recursion.
    let mut cyclic: String = (0..n)
        .map(|i| format!("const c{i} = c{} + 1;\n", i + 1))
        .collect();
    cyclic.push_str(&format!("const c{n} = c0 + 1;\n"));
    std::fs::write(dir.join("cycle.lgn"), &cyclic).expect("write");
    let (code, out, err, _) = run(&dir, &["check", "--message-format", "json", "cycle.lgn"]);
    assert_eq!(code, 1, "{}", head(&err));
    let v: Value = serde_json::from_str(&out).expect("JSON");
    let codes: Vec<&str> = v["diagnostics"]
        .as_array()
        .expect("list")
        .iter()
        .map(|d| d["code"].as_str().unwrap_or(""))
        .collect();
    assert_eq!(codes, ["E0105"], "{}", head(&out));
    assert_eq!(v["diagnostics"][0]["spans"][0]["line_start"], 1);
}

#[test]
fn nesting_past_the_limit_is_refused_and_within_it_accepted() {
    let dir = scratch("nesting");
    // 500 signs nest 501 levels: accepted (the limit is 512).
    let ok = format!(
        "const x = {}1;\nnetwork n = spring(x * 1 N/m);\n",
        "-".repeat(500)
    );
    std::fs::write(dir.join("ok.lgn"), ok).expect("write");
    let (code, _, err, _) = run(&dir, &["check", "ok.lgn"]);
    assert_eq!(code, 0, "{}", head(&err));
    let (code, _, err, _) = run(&dir, &["fmt", "--check", "ok.lgn"]);
    assert!(code == 0 || code == 1, "{}", head(&err));
    for (tag, expr) in [
        ("signs", format!("{}1", "- ".repeat(20_000))),
        ("power-signs", chain("2", "^ -", 20_000)),
        ("tower", format!("{}1", "2 ^ -".repeat(9_000))),
    ] {
        let text = format!("const x = {expr};\n");
        std::fs::write(dir.join("deep.lgn"), text).expect("write");
        for cmd in [
            &["check", "--message-format", "json", "deep.lgn"][..],
            &["fmt", "deep.lgn"],
        ] {
            let (code, out, err, _) = run(&dir, cmd);
            assert_eq!(code, 1, "{tag} {cmd:?}: {}", head(&err));
            if cmd[0] == "check" {
                let v: Value = serde_json::from_str(&out).expect("JSON");
                assert_eq!(
                    v["diagnostics"][0]["code"],
                    "E0790",
                    "{tag}: {}",
                    head(&out)
                );
            }
        }
    }
}

/// `N0 = spring || damper; N1 = N0 -- N0; …; N40 = N39 -- N39`: 2⁴¹ leaves.
fn shared(levels: usize) -> String {
    let mut s = String::from("network N0 = spring(1 N/m) || damper(1 N*s/m);\n");
    for i in 1..=levels {
        s.push_str(&format!("network N{i} = N{} -- N{};\n", i - 1, i - 1));
    }
    s
}

#[test]
fn a_shared_network_of_2e40_leaves() {
    let dir = scratch("shared");
    std::fs::write(dir.join("dag.lgn"), shared(40)).expect("write");
    let quick = Duration::from_secs(20);
    let (code, _, err, t) = run(&dir, &["check", "dag.lgn"]);
    assert_eq!(code, 0, "{}", head(&err));
    assert!(t < quick, "check took {t:?}");
    let (code, out, err, t) = run(&dir, &["admittance", "dag.lgn", "N40", "--format", "json"]);
    assert_eq!(code, 0, "{}", head(&err));
    assert!(t < quick, "admittance took {t:?}");
    let v: Value = serde_json::from_str(&out).expect("JSON");
    // Q0 = 1 + 1/s; each level halves it: Q40 = 2^-40 (s + 1)/s.
    let k = 2f64.powi(-40);
    assert_eq!(v["numerator"], json!([k, k]), "{v}");
    assert_eq!(v["denominator"], json!([0.0, 1.0]), "{v}");
    assert_eq!(v["positive_real"], json!(true));
    let (code, out, err, t) = run(&dir, &["lower", "dag.lgn", "N40", "--format", "json"]);
    assert_eq!(code, 0, "{}", head(&err));
    assert!(t < quick, "lower took {t:?}");
    assert!(out.contains("\"d0\""), "{}", head(&out));
    for to in ["json", "spice"] {
        let (code, out, err, t) = run(
            &dir,
            &[
                "export",
                "dag.lgn",
                "N40",
                "--to",
                to,
                "--message-format",
                "json",
            ],
        );
        assert_eq!(code, 1, "export --to {to}: {}", head(&err));
        assert!(t < quick, "export took {t:?}");
        let v: Value = serde_json::from_str(&out).expect("JSON");
        let d = &v["diagnostics"][0];
        assert_eq!(d["code"], "E0791", "{v}");
        // Located at the item's name.
        assert_eq!(d["spans"][0]["line_start"], 41, "{v}");
        assert_eq!(d["spans"][0]["column_start"], 9, "{v}");
    }
    // A small shared network still expands.
    let (code, out, err, _) = run(&dir, &["export", "dag.lgn", "N10", "--to", "json"]);
    assert_eq!(code, 0, "{}", head(&err));
    let g: Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(g["edges"].as_array().map(Vec::len), Some(2 << 10));
}

#[test]
fn a_nonlinear_shared_network_is_refused_at_check() {
    let dir = scratch("shared-nonlinear");
    let mut text = String::from(
        "network N0 = orifice(1 N*s^2/m^2) || gas_spring(F0 = 1 N, gamma = 1.4, stroke = 1 m);\n",
    );
    for i in 1..=40 {
        text.push_str(&format!("network N{i} = N{} || N{};\n", i - 1, i - 1));
    }
    std::fs::write(dir.join("nl.lgn"), text).expect("write");
    let (code, out, err, t) = run(&dir, &["check", "--message-format", "json", "nl.lgn"]);
    assert!(t < Duration::from_secs(20), "check took {t:?}");
    assert_eq!(code, 1, "{}", head(&err));
    let v: Value = serde_json::from_str(&out).expect("JSON");
    let codes: Vec<&str> = v["diagnostics"]
        .as_array()
        .expect("list")
        .iter()
        .map(|d| d["code"].as_str().unwrap_or(""))
        .collect();
    assert!(
        codes.iter().all(|c| *c == "E0791") && !codes.is_empty(),
        "{codes:?}"
    );
}

#[test]
fn deep_chains_of_named_networks_stop_at_the_nesting_limit() {
    let dir = scratch("network-chain");
    // 256 levels: accepted, analysed.
    let mut ok = String::from("network N0 = spring(1 N/m);\n");
    for i in 1..256 {
        ok.push_str(&format!("network N{i} = N{} -- spring(1 N/m);\n", i - 1));
    }
    std::fs::write(dir.join("ok.lgn"), ok).expect("write");
    let (code, _, err, _) = run(&dir, &["check", "ok.lgn"]);
    assert_eq!(code, 0, "{}", head(&err));
    let (code, out, err, _) = run(&dir, &["admittance", "ok.lgn", "N255", "--format", "json"]);
    assert_eq!(code, 0, "{}", head(&err));
    let v: Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v["numerator"], json!([1.0 / 256.0]), "{v}");
    // 10⁴ levels, written in either order: one E0792, no deep recursion.
    let n = 10_000;
    let forward: String = std::iter::once("network N0 = spring(1 N/m);\n".to_string())
        .chain((1..=n).map(|i| format!("network N{i} = N{} -- spring(1 N/m);\n", i - 1)))
        .collect();
    let reverse: String = (0..n)
        .map(|i| format!("network N{i} = N{} -- spring(1 N/m);\n", i + 1))
        .chain(std::iter::once(format!("network N{n} = spring(1 N/m);\n")))
        .collect();
    for (tag, text) in [("forward", forward), ("reverse", reverse)] {
        std::fs::write(dir.join("deep.lgn"), text).expect("write");
        let (code, out, err, _) = run(&dir, &["check", "--message-format", "json", "deep.lgn"]);
        assert_eq!(code, 1, "{tag}: {}", head(&err));
        let v: Value = serde_json::from_str(&out).expect("JSON");
        let codes: Vec<&str> = v["diagnostics"]
            .as_array()
            .expect("list")
            .iter()
            .map(|d| d["code"].as_str().unwrap_or(""))
            .collect();
        assert_eq!(codes, ["E0792"], "{tag}: {}", head(&out));
        let (code, _, err, _) = run(&dir, &["admittance", "deep.lgn", "N0"]);
        assert_eq!(code, 1, "{tag}: {}", head(&err));
    }
}

#[test]
fn a_shared_network_whose_degree_doubles_is_refused_at_the_degree_limit() {
    // Each level doubles the degree of the admittance: 2^40 by N40, past
    // any polynomial arithmetic; the computation stops at degree 128.
    let dir = scratch("degree");
    let mut text = String::from("network N0 = inerter(1e-3 kg) || spring(1 N/m);\n");
    for i in 1..=40 {
        text.push_str(&format!(
            "network N{i} = N{} -- (N{} || damper(1 N*s/m));\n",
            i - 1,
            i - 1
        ));
    }
    std::fs::write(dir.join("grow.lgn"), text).expect("write");
    let quick = Duration::from_secs(20);
    let (code, out, err, t) = run(&dir, &["check", "--message-format", "json", "grow.lgn"]);
    assert!(t < quick, "check took {t:?}");
    assert_eq!(code, 1, "{}", head(&err));
    let v: Value = serde_json::from_str(&out).expect("JSON");
    // One E0793, at the network where the degree first passes the limit,
    // not at the networks that use it.
    let e0793 = v["diagnostics"]
        .as_array()
        .expect("list")
        .iter()
        .filter(|d| d["code"] == "E0793")
        .count();
    assert_eq!(e0793, 1, "{}", head(&out));
}

#[test]
fn a_tower_of_variable_powers_is_refused_at_check() {
    let dir = scratch("tower");
    // Exponents that are parameters cannot be folded: 600 powers nest.
    let text = format!(
        "network n(x: dimensionless = 1) = spring(({}) * 1 N/m);\n",
        chain("x", "^", 600)
    );
    std::fs::write(dir.join("tower.lgn"), text).expect("write");
    let (code, out, err, _) = run(&dir, &["check", "--message-format", "json", "tower.lgn"]);
    assert_eq!(code, 1, "{}", head(&err));
    let v: Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v["diagnostics"][0]["code"], "E0790", "{}", head(&out));
    // 500 of them are fine.
    let text = format!(
        "network n(x: dimensionless = 1) = spring(({}) * 1 N/m);\n",
        chain("x", "^", 500)
    );
    std::fs::write(dir.join("tower.lgn"), text).expect("write");
    let (code, _, err, _) = run(&dir, &["admittance", "tower.lgn", "n"]);
    assert_eq!(code, 0, "{}", head(&err));
}

/// A minimal JSON-RPC client of `lgnc lsp` (framing as in `tests/lsp.rs`).
struct Lsp {
    child: std::process::Child,
    stdin: std::process::ChildStdin,
    rx: std::sync::mpsc::Receiver<Value>,
}

impl Lsp {
    fn start(dir: &Path) -> Lsp {
        let mut child = Command::new(env!("CARGO_BIN_EXE_lgnc"))
            .arg("lsp")
            .current_dir(dir)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("lgnc lsp starts");
        let stdin = child.stdin.take().expect("piped");
        let stdout = child.stdout.take().expect("piped");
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
                let Some(len) = len else { return };
                let mut body = vec![0; len];
                if r.read_exact(&mut body).is_err() {
                    return;
                }
                let Ok(v) = serde_json::from_slice::<Value>(&body) else {
                    return;
                };
                if tx.send(v).is_err() {
                    return;
                }
            }
        });
        Lsp { child, stdin, rx }
    }

    fn send(&mut self, v: Value) {
        let body = v.to_string();
        write!(self.stdin, "Content-Length: {}\r\n\r\n{body}", body.len()).expect("write");
        self.stdin.flush().expect("flush");
    }

    /// The response to request `id`, within `within`.
    fn response(&mut self, id: i64, within: Duration) -> Value {
        let deadline = Instant::now() + within;
        loop {
            let left = deadline.saturating_duration_since(Instant::now());
            match self.rx.recv_timeout(left) {
                Ok(m) if m["id"] == json!(id) => return m,
                Ok(_) => {}
                Err(_) => {
                    let _ = self.child.kill();
                    panic!("no answer to request {id} within {within:?}");
                }
            }
        }
    }
}

impl Drop for Lsp {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

#[test]
fn hover_on_a_shared_network_and_a_long_chain_answers_promptly() {
    let dir = scratch("lsp");
    let mut text = shared(40);
    text.push_str(&format!(
        "network P = {};\n",
        chain("spring(1 N/m)", "||", TERMS)
    ));
    text.push_str(&format!("const x = {};\n", chain("1", "+", TERMS)));
    // Degree 120: the hover gives Q(s) and leaves the roots to the CLI.
    let pairs: Vec<String> = (0..60)
        .map(|i| {
            format!(
                "(inerter({} kg) || spring({} N/m))",
                1.0 + 0.01 * i as f64,
                1.0 + 0.37 * i as f64
            )
        })
        .collect();
    text.push_str(&format!(
        "network D = damper(1 N*s/m) || ({});\n",
        pairs.join(" -- ")
    ));
    let file = dir.join("dag.lgn");
    std::fs::write(&file, &text).expect("write");
    let uri = format!("file://{}", file.canonicalize().expect("exists").display());
    let mut c = Lsp::start(&dir);
    c.send(json!({"jsonrpc": "2.0", "id": 1, "method": "initialize",
        "params": {"processId": null, "rootUri": null, "capabilities": {}}}));
    c.response(1, Duration::from_secs(30));
    c.send(json!({"jsonrpc": "2.0", "method": "initialized", "params": {}}));
    c.send(json!({"jsonrpc": "2.0", "method": "textDocument/didOpen",
        "params": {"textDocument": {"uri": uri, "languageId": "lgn", "version": 1, "text": text}}}));
    let lines: Vec<&str> = text.lines().collect();
    let n39 = lines
        .iter()
        .position(|l| l.starts_with("network N39 "))
        .expect("N39");
    let n40 = lines
        .iter()
        .position(|l| l.starts_with("network N40 "))
        .expect("N40");
    let p = lines
        .iter()
        .position(|l| l.starts_with("network P "))
        .expect("P");
    let x = lines
        .iter()
        .position(|l| l.starts_with("const x "))
        .expect("x");
    let d = lines
        .iter()
        .position(|l| l.starts_with("network D "))
        .expect("D");
    for (id, (line, ch)) in [
        (2, (n39, 9)),
        (3, (n40, 9)),
        (4, (p, 9)),
        (5, (x, 7)),
        (6, (n40, 16)),
        (8, (d, 8)),
    ] {
        c.send(
            json!({"jsonrpc": "2.0", "id": id, "method": "textDocument/hover",
            "params": {"textDocument": {"uri": uri}, "position": {"line": line, "character": ch}}}),
        );
        let r = c.response(id, Duration::from_secs(30));
        assert!(r.get("error").is_none(), "{r}");
        let md = r["result"]["contents"]["value"].as_str().unwrap_or("");
        if id == 2 {
            assert!(md.contains("N39"), "{md}");
        }
        if id == 8 {
            assert!(md.contains("left to `lgnc admittance`"), "{md}");
        }
    }
    c.send(json!({"jsonrpc": "2.0", "id": 7, "method": "shutdown", "params": null}));
    c.response(7, Duration::from_secs(30));
}

#[test]
fn the_deepest_accepted_expression_fits_a_small_thread_stack() {
    // In-process, on a 2 MiB thread (the default for spawned threads and
    // test threads): check, fmt and elaboration of an expression at the
    // nesting limit must not need more.
    let text = format!(
        "const x = {}1;\nnetwork n(k: stiffness = 1 N/m) = spring({}k);\n",
        "-".repeat(510),
        "+".repeat(510)
    );
    let handle = std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(move || {
            let c = lgnc::compile_text("deep.lgn", text.clone(), None);
            let errors: Vec<_> = c.diagnostics.iter().filter(|d| d.is_error()).collect();
            assert!(errors.is_empty(), "{errors:?}");
            let formatted = lgnc::fmt::format_source("deep.lgn", &text);
            assert!(formatted.is_ok());
        })
        .expect("thread");
    handle.join().expect("no overflow");
}

#[test]
fn the_operator_stack_groups_as_the_grammar_says() {
    // Precedence and grouping of the explicit-stack parser, value by value:
    // `^` from the right and tighter than prefix signs, prefix signs tighter
    // than `*`, everything else from the left.
    let cases: [(&str, f64); 16] = [
        ("-2^2", -4.0),
        ("2^-1*3", 1.5),
        ("2^3^2", 512.0),
        ("(2^3)^2", 64.0),
        ("1 - 2 - 3", -4.0),
        ("2/2/2", 0.5),
        ("2 * -3 ^ 2", -18.0),
        ("-2 * 3 + 4", -2.0),
        ("2 ^ -1 ^ 2", 0.5),
        ("1 + 2 * 3 ^ 2 - 4 / 2", 17.0),
        ("- - 3", 3.0),
        ("2 - - 3", 5.0),
        ("12 / 2 * 3", 18.0),
        ("2 ^ 2 ^ 0.5 * 2", 2f64.powf(2f64.powf(0.5)) * 2.0),
        ("-(1 + 2) * 3 - 4 ^ 0.5", -11.0),
        ("1e3 - 1 - 2 + 3 * 4 / 2 ^ 2 ^ 1", 1000.0 - 1.0 - 2.0 + 3.0),
    ];
    let text: String = cases
        .iter()
        .enumerate()
        .map(|(i, (e, _))| format!("const c{i} = {e};\n"))
        .collect();
    let c = lgnc::compile_text("ops.lgn", text, None);
    assert!(!c.has_errors(), "{:?}", c.diagnostics);
    for (i, (e, want)) in cases.iter().enumerate() {
        let id = c.model.find(&format!("c{i}")).expect("defined");
        let lgnc::model::ItemDef::Const(k) = &c.model.item(id).def else {
            panic!("c{i} is a constant");
        };
        assert_eq!(k.value, *want, "{e}");
    }
}
