//! The referee: the outputs of every shipped example, pinned.
//!
//! `tests/golden/cases.toml` lists one `lgnc` run per case; its stdout is
//! kept in `tests/golden/<name>.json` (or `.txt`), and a run that does not
//! succeed keeps its exit code and stderr in `<name>.fail`. By default every
//! output must equal its golden file byte for byte (a refactor moves no
//! number). A change meant to move numbers is checked with
//! `LGNC_GOLDEN=tolerance`, which compares numbers one by one against
//! `tests/golden/tolerances.toml`; it is then blessed with `LGNC_BLESS=1`
//! and its commit says why. With `LGNC_GOLDEN_REPORT=1` (set in CI) the
//! whole thesis study is rerun and its JSON compared with
//! `docs/thesis-reproduction.json`.
//!
//! `cargo test --test golden [FILTER]` runs the cases whose name contains
//! FILTER.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use serde::Deserialize;
use serde_json::Value;

const GOLDEN: &str = "tests/golden";

/// The files whose items must all be pinned.
const SHIPPED: &[&str] = &["stdlib", "examples", "examples/thesis"];

#[derive(Deserialize)]
struct Cases {
    case: Vec<Case>,
}

#[derive(Deserialize, Clone)]
struct Case {
    name: String,
    args: Vec<String>,
}

#[derive(Deserialize)]
struct Tolerances {
    default: Tol,
    #[serde(default)]
    rule: Vec<Rule>,
}

#[derive(Deserialize, Clone, Copy)]
struct Tol {
    rel: f64,
    abs: f64,
}

#[derive(Deserialize)]
struct Rule {
    /// The JSON object key the rule applies to (the last component of the path).
    key: String,
    /// Only cases whose name contains this.
    #[serde(default)]
    cases: Option<String>,
    rel: f64,
    abs: f64,
}

impl Tolerances {
    fn for_key(&self, case: &str, key: &str) -> Tol {
        self.rule
            .iter()
            .filter(|r| r.key == key && r.cases.as_ref().is_none_or(|c| case.contains(c.as_str())))
            .map(|r| Tol {
                rel: r.rel,
                abs: r.abs,
            })
            .next_back()
            .unwrap_or(self.default)
    }
}

/// What one run printed.
struct Run {
    /// The golden file's extension: `json`, `txt` or `fail`.
    ext: &'static str,
    text: String,
}

fn run(case: &Case) -> Run {
    let out = Command::new(env!("CARGO_BIN_EXE_lgnc"))
        .args(&case.args)
        .env("NO_COLOR", "1")
        .env_remove("LGNC_TRACE")
        .output()
        .expect("lgnc runs");
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    match out.status.code() {
        Some(0) if serde_json::from_str::<Value>(&stdout).is_ok() || is_json_lines(&stdout) => {
            Run {
                ext: "json",
                text: stdout,
            }
        }
        Some(0) => Run {
            ext: "txt",
            text: stdout,
        },
        code => Run {
            ext: "fail",
            text: format!(
                "exit {}\n{}",
                code.map_or("signal".to_string(), |c| c.to_string()),
                String::from_utf8_lossy(&out.stderr)
            ),
        },
    }
}

fn is_json_lines(text: &str) -> bool {
    !text.trim().is_empty()
        && text
            .lines()
            .filter(|l| !l.trim().is_empty())
            .all(|l| serde_json::from_str::<Value>(l).is_ok())
}

fn parse_json_doc(text: &str) -> Option<Vec<Value>> {
    if let Ok(v) = serde_json::from_str::<Value>(text) {
        return Some(vec![v]);
    }
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| serde_json::from_str(l).ok())
        .collect()
}

/// One number, or one structural difference, found by the tolerant comparison.
struct Deviation {
    path: String,
    expected: String,
    actual: String,
    /// |a − b| / (abs + rel |b|): ≤ 1 is within tolerance.
    ratio: f64,
}

fn compare_values(
    case: &str,
    tols: &Tolerances,
    path: &str,
    key: &str,
    e: &Value,
    a: &Value,
    out: &mut Vec<Deviation>,
) {
    match (e, a) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (
                x.as_f64().unwrap_or(f64::NAN),
                y.as_f64().unwrap_or(f64::NAN),
            );
            let tol = tols.for_key(case, key);
            let ratio = (y - x).abs() / (tol.abs + tol.rel * x.abs());
            if x != y {
                out.push(Deviation {
                    path: path.to_string(),
                    expected: x.to_string(),
                    actual: y.to_string(),
                    ratio: if ratio.is_nan() { f64::INFINITY } else { ratio },
                });
            }
        }
        (Value::Object(x), Value::Object(y)) => {
            let keys: BTreeSet<&String> = x.keys().chain(y.keys()).collect();
            for k in keys {
                let p = format!("{path}.{k}");
                match (x.get(k), y.get(k)) {
                    (Some(xe), Some(ye)) => compare_values(case, tols, &p, k, xe, ye, out),
                    (xe, ye) => out.push(structural(&p, xe, ye)),
                }
            }
        }
        (Value::Array(x), Value::Array(y)) if x.len() == y.len() => {
            for (i, (xe, ye)) in x.iter().zip(y).enumerate() {
                compare_values(case, tols, &format!("{path}[{i}]"), key, xe, ye, out);
            }
        }
        (x, y) if x == y => {}
        (x, y) => out.push(structural(path, Some(x), Some(y))),
    }
}

fn structural(path: &str, e: Option<&Value>, a: Option<&Value>) -> Deviation {
    let show = |v: Option<&Value>| {
        v.map_or("<absent>".to_string(), |v| {
            let s = v.to_string();
            if s.chars().count() > 80 {
                format!("{}…", s.chars().take(80).collect::<String>())
            } else {
                s
            }
        })
    };
    Deviation {
        path: path.to_string(),
        expected: show(e),
        actual: show(a),
        ratio: f64::INFINITY,
    }
}

/// Numbers in a text output compared token by token with the default tolerance.
fn compare_text(tols: &Tolerances, expected: &str, actual: &str, out: &mut Vec<Deviation>) {
    let (e, a): (Vec<&str>, Vec<&str>) = (expected.lines().collect(), actual.lines().collect());
    for i in 0..e.len().max(a.len()) {
        let (x, y) = (e.get(i).copied(), a.get(i).copied());
        if x == y {
            continue;
        }
        let tokens = |s: Option<&str>| -> Vec<String> {
            s.unwrap_or("")
                .split_whitespace()
                .map(str::to_string)
                .collect()
        };
        let (tx, ty) = (tokens(x), tokens(y));
        let numeric_only = tx.len() == ty.len()
            && tx
                .iter()
                .zip(&ty)
                .all(|(p, q)| p == q || (p.parse::<f64>().is_ok() && q.parse::<f64>().is_ok()));
        if !numeric_only {
            out.push(Deviation {
                path: format!("line {}", i + 1),
                expected: x.unwrap_or("<none>").to_string(),
                actual: y.unwrap_or("<none>").to_string(),
                ratio: f64::INFINITY,
            });
            continue;
        }
        for (p, q) in tx.iter().zip(&ty).filter(|(p, q)| p != q) {
            let (p, q) = (
                p.parse::<f64>().unwrap_or(0.0),
                q.parse::<f64>().unwrap_or(0.0),
            );
            let t = tols.default;
            out.push(Deviation {
                path: format!("line {}", i + 1),
                expected: p.to_string(),
                actual: q.to_string(),
                ratio: (q - p).abs() / (t.abs + t.rel * p.abs()),
            });
        }
    }
}

fn deviations(case: &str, tols: &Tolerances, expected: &str, actual: &str) -> Vec<Deviation> {
    let mut out = Vec::new();
    match (parse_json_doc(expected), parse_json_doc(actual)) {
        (Some(e), Some(a)) if e.len() == a.len() => {
            for (i, (x, y)) in e.iter().zip(&a).enumerate() {
                compare_values(case, tols, &format!("[{i}]"), "", x, y, &mut out);
            }
        }
        _ => compare_text(tols, expected, actual, &mut out),
    }
    out
}

fn summary(devs: &[Deviation]) -> String {
    let mut sorted: Vec<&Deviation> = devs.iter().collect();
    sorted.sort_by(|a, b| b.ratio.total_cmp(&a.ratio));
    let over = devs.iter().filter(|d| d.ratio > 1.0).count();
    let mut s = format!(
        "  {} values differ, {} beyond tolerances.toml; the largest (|Δ| / tolerance):\n",
        devs.len(),
        over
    );
    for d in sorted.iter().take(8) {
        s.push_str(&format!(
            "    {}: {} → {} ({:.3})\n",
            d.path, d.expected, d.actual, d.ratio
        ));
    }
    s
}

/// The golden file of a case, whatever its extension, if there is one.
fn golden_file(name: &str) -> Option<PathBuf> {
    ["json", "txt", "fail"]
        .iter()
        .map(|ext| Path::new(GOLDEN).join(format!("{name}.{ext}")))
        .find(|p| p.exists())
}

enum Verdict {
    Same,
    Tolerated(String),
    Failed(String),
}

fn judge(case: &Case, tols: &Tolerances, tolerant: bool, bless: bool) -> Verdict {
    let got = run(case);
    let path = Path::new(GOLDEN).join(format!("{}.{}", case.name, got.ext));
    let old = golden_file(&case.name);
    if bless {
        if let Some(old) = old.as_ref().filter(|o| **o != path) {
            std::fs::remove_file(old).expect("removable");
        }
        std::fs::write(&path, &got.text).expect("writable");
        return Verdict::Same;
    }
    let Some(old) = old else {
        return Verdict::Failed(format!(
            "{}: no golden file; run with LGNC_BLESS=1 to create {}",
            case.name,
            path.display()
        ));
    };
    let expected = std::fs::read_to_string(&old).expect("readable");
    if old == path && expected == got.text {
        return Verdict::Same;
    }
    if old != path {
        return Verdict::Failed(format!(
            "{}: was {}, now {} ({})\n{}",
            case.name,
            old.display(),
            path.display(),
            case.args.join(" "),
            got.text.lines().take(6).collect::<Vec<_>>().join("\n")
        ));
    }
    let devs = deviations(&case.name, tols, &expected, &got.text);
    let report = format!(
        "{}: differs from {} (lgnc {})\n{}",
        case.name,
        path.display(),
        case.args.join(" "),
        summary(&devs)
    );
    if tolerant && !devs.is_empty() && devs.iter().all(|d| d.ratio <= 1.0) {
        Verdict::Tolerated(report)
    } else {
        Verdict::Failed(report)
    }
}

/// Item names defined in the shipped files, each of which some case must name.
fn shipped_items() -> Vec<(String, String)> {
    let mut out = Vec::new();
    for dir in SHIPPED {
        let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
            .expect("shipped directory")
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|e| e == "lgn"))
            .collect();
        files.sort();
        for f in files {
            let text = std::fs::read_to_string(&f).expect("readable");
            for line in text.lines() {
                let mut words = line.split(|c: char| !(c.is_alphanumeric() || c == '_'));
                let kind = words.next().unwrap_or("");
                if ["network", "target", "study", "aircraft"].contains(&kind) {
                    if let Some(name) = words.find(|w| !w.is_empty()) {
                        out.push((f.display().to_string(), name.to_string()));
                    }
                }
            }
        }
    }
    out
}

fn completeness(cases: &[Case]) -> Vec<String> {
    let mut problems = Vec::new();
    for (file, name) in shipped_items() {
        let covered = cases
            .iter()
            .any(|c| c.args.contains(&file) && c.args.contains(&name));
        if !covered {
            problems.push(format!(
                "`{name}` of {file} has no case in {GOLDEN}/cases.toml"
            ));
        }
    }
    let names: BTreeSet<String> = cases.iter().map(|c| c.name.clone()).collect();
    for entry in std::fs::read_dir(GOLDEN).expect("golden dir").flatten() {
        let p = entry.path();
        let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("");
        let stem = p.file_stem().and_then(|s| s.to_str()).unwrap_or("");
        if ["json", "txt", "fail"].contains(&ext) && !names.contains(stem) {
            problems.push(format!("{} belongs to no case", p.display()));
        }
    }
    problems
}

/// The whole thesis study against `docs/thesis-reproduction.json`.
fn report_case(tols: &Tolerances, tolerant: bool) -> Verdict {
    let dir = std::env::temp_dir().join(format!("lgnc-golden-report-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let md = dir.join("thesis-reproduction.md");
    let out = Command::new(env!("CARGO_BIN_EXE_lgnc"))
        .args(["report", "-q", "-o"])
        .arg(&md)
        .env("NO_COLOR", "1")
        .output()
        .expect("lgnc runs");
    let actual = std::fs::read_to_string(md.with_extension("json")).unwrap_or_default();
    let _ = std::fs::remove_dir_all(&dir);
    if !out.status.success() {
        return Verdict::Failed(format!(
            "lgnc report failed: {}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    let expected =
        std::fs::read_to_string("docs/thesis-reproduction.json").expect("committed report");
    if expected == actual {
        return Verdict::Same;
    }
    let devs = deviations("report", tols, &expected, &actual);
    let report = format!(
        "report: differs from docs/thesis-reproduction.json (rerun `lgnc report` to regenerate)\n{}",
        summary(&devs)
    );
    if tolerant && devs.iter().all(|d| d.ratio <= 1.0) {
        Verdict::Tolerated(report)
    } else {
        Verdict::Failed(report)
    }
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::env::set_current_dir(root).expect("crate root exists");
    let flag = |v: &str| std::env::var_os(v).is_some_and(|x| !x.is_empty() && x != "0");
    let bless = flag("LGNC_BLESS");
    let tolerant = std::env::var("LGNC_GOLDEN").is_ok_and(|v| v == "tolerance");
    let filter: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    let cases: Cases = toml::from_str(
        &std::fs::read_to_string(Path::new(GOLDEN).join("cases.toml")).expect("cases.toml"),
    )
    .expect("cases.toml parses");
    let tols: Tolerances = toml::from_str(
        &std::fs::read_to_string(Path::new(GOLDEN).join("tolerances.toml"))
            .expect("tolerances.toml"),
    )
    .expect("tolerances.toml parses");
    let selected: Vec<Case> = cases
        .case
        .iter()
        .filter(|c| filter.as_ref().is_none_or(|f| c.name.contains(f.as_str())))
        .cloned()
        .collect();

    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<(usize, Verdict)>> = Mutex::new(Vec::new());
    let workers = std::thread::available_parallelism().map_or(2, |n| n.get());
    std::thread::scope(|s| {
        for _ in 0..workers {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::Relaxed);
                let Some(case) = selected.get(i) else { break };
                let v = judge(case, &tols, tolerant, bless);
                results.lock().expect("not poisoned").push((i, v));
            });
        }
    });
    let mut results = results.into_inner().expect("not poisoned");
    if filter.is_none() && flag("LGNC_GOLDEN_REPORT") && !bless {
        results.push((usize::MAX, report_case(&tols, tolerant)));
    }
    results.sort_by_key(|(i, _)| *i);

    let mut failures: Vec<String> = if filter.is_none() && !bless {
        completeness(&cases.case)
    } else {
        Vec::new()
    };
    let mut tolerated = 0;
    for (_, v) in results {
        match v {
            Verdict::Same => {}
            Verdict::Tolerated(r) => {
                tolerated += 1;
                eprintln!("within tolerance: {r}");
            }
            Verdict::Failed(r) => failures.push(r),
        }
    }
    println!(
        "golden: {} cases, {} failed, {} within tolerance{}",
        selected.len(),
        failures.len(),
        tolerated,
        if bless { " (blessed)" } else { "" }
    );
    if !failures.is_empty() {
        for f in &failures {
            eprintln!("{f}");
        }
        eprintln!(
            "A refactor keeps these bytes. A change meant to move numbers: check it with \
             LGNC_GOLDEN=tolerance, bless with LGNC_BLESS=1 and say why in the commit."
        );
        std::process::exit(1);
    }
}
