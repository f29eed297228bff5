//! The examples of `docs/language.md` are checked by the compiler.
//!
//! Every fenced block whose info string starts with `lgn` is an example:
//!
//! - ```` ```lgn ````: a whole file that must check with no diagnostics at all;
//! - ```` ```lgn,error ````: a whole file that must report at least one error,
//!   and every code named on its first line (`// error: E0200` or
//!   `// error: E0200, E0101`) must be among the errors;
//! - ```` ```lgn,warning ````: a whole file that must check without errors
//!   but with the warnings named on its first line (`// warning: W0002`);
//! - ```` ```lgn,fragment ````: part of a file, not checked;
//! - ```` ```lgn,file=lib/springs.lgn ````: a whole file that is also written
//!   under that path, so that other examples can `use "lib/springs.lgn"`.
//!
//! Each checked example is written to its own file in a fresh directory under
//! `std::env::temp_dir()` (marked as the project root with an `lgnc.toml`),
//! next to copies of the stdlib's tyre and road property files, so that
//! `tyre t = "mlg.tir";` and relative imports resolve. Whole-file examples must
//! also be in canonical form: `lgnc fmt` leaves them unchanged (examples of
//! syntax errors, which cannot be formatted, excepted).

use std::path::{Path, PathBuf};

/// How an example is checked.
#[derive(Debug, Clone, PartialEq)]
enum Kind {
    /// No diagnostics at all.
    Ok,
    /// At least one error, and these codes among the errors.
    Error(Vec<String>),
    /// No errors, and these codes among the warnings.
    Warning(Vec<String>),
    /// Not checked.
    Fragment,
}

/// One fenced example.
#[derive(Debug, Clone)]
struct Example {
    /// Line of the opening fence in docs/language.md (1-based).
    line: usize,
    kind: Kind,
    /// `file=PATH`: also written there for other examples to import.
    file: Option<String>,
    text: String,
}

fn docs_path() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/language.md")
}

/// The codes named by a `// error: E0200, E0101` first line.
fn expected_codes(text: &str, tag: &str) -> Vec<String> {
    let first = text.lines().next().unwrap_or("").trim();
    first
        .strip_prefix("//")
        .map(str::trim_start)
        .and_then(|rest| rest.strip_prefix(tag))
        .and_then(|rest| rest.strip_prefix(':'))
        .map(|codes| {
            codes
                .split(',')
                .map(|c| c.trim().to_string())
                .filter(|c| !c.is_empty())
                .collect()
        })
        .unwrap_or_default()
}

/// Parses the info string and body of one `lgn` block.
fn example(line: usize, info: &str, text: String) -> Option<Example> {
    let mut parts = info.split(',').map(str::trim);
    if parts.next() != Some("lgn") {
        return None;
    }
    let mut kind = Kind::Ok;
    let mut file = None;
    for p in parts {
        match p {
            "error" => kind = Kind::Error(expected_codes(&text, "error")),
            "warning" => kind = Kind::Warning(expected_codes(&text, "warning")),
            "fragment" => kind = Kind::Fragment,
            p if p.starts_with("file=") => file = p.strip_prefix("file=").map(str::to_string),
            other => panic!("docs/language.md:{line}: unknown fence attribute `{other}`"),
        }
    }
    Some(Example {
        line,
        kind,
        file,
        text,
    })
}

/// Every fenced block of the document with an `lgn` info string.
fn examples(doc: &str) -> Vec<Example> {
    let mut out = Vec::new();
    // (line of the opening fence, info string, body so far)
    let mut open: Option<(usize, String, String)> = None;
    for (i, line) in doc.lines().enumerate() {
        let trimmed = line.trim();
        match open.take() {
            None => {
                if let Some(info) = trimmed.strip_prefix("```") {
                    open = Some((i + 1, info.trim().to_string(), String::new()));
                }
            }
            Some((start, info, mut text)) => {
                if trimmed == "```" {
                    out.extend(example(start, &info, text));
                } else {
                    text.push_str(line);
                    text.push('\n');
                    open = Some((start, info, text));
                }
            }
        }
    }
    assert!(
        open.is_none(),
        "docs/language.md: a code block is not closed"
    );
    out
}

fn load() -> Vec<Example> {
    let doc = std::fs::read_to_string(docs_path()).expect("docs/language.md exists");
    examples(&doc)
}

/// A fresh project directory with the stdlib's property files in it.
fn project_dir(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lgnc-docs-{test}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir is writable");
    std::fs::write(dir.join("lgnc.toml"), "").expect("temp dir is writable");
    let tyres = Path::new(env!("CARGO_MANIFEST_DIR")).join("stdlib/tyres");
    for f in ["mlg.tir", "nlg.tir", "flat.rdf"] {
        std::fs::copy(tyres.join(f), dir.join(f)).expect("stdlib property files exist");
    }
    dir
}

#[test]
fn document_has_examples_of_each_kind() {
    let ex = load();
    let count = |f: fn(&Kind) -> bool| ex.iter().filter(|e| f(&e.kind)).count();
    assert!(
        count(|k| *k == Kind::Ok) >= 30,
        "expected at least 30 checked examples"
    );
    assert!(
        count(|k| matches!(k, Kind::Error(_))) >= 20,
        "expected at least 20 error examples"
    );
    for e in &ex {
        if let Kind::Error(codes) | Kind::Warning(codes) = &e.kind {
            assert!(
                !codes.is_empty(),
                "docs/language.md:{}: an error or warning example names its codes on its first line, \
                 e.g. `// error: E0200`",
                e.line
            );
        }
    }
}

#[test]
fn examples_check() {
    let ex = load();
    let dir = project_dir("check");
    for e in &ex {
        if let Some(f) = &e.file {
            let path = dir.join(f);
            let parent = path.parent().expect("a file path has a parent");
            std::fs::create_dir_all(parent).expect("temp dir is writable");
            std::fs::write(&path, &e.text).expect("temp dir is writable");
        }
    }
    let mut failures = Vec::new();
    for e in &ex {
        if e.kind == Kind::Fragment {
            continue;
        }
        let path = match &e.file {
            Some(f) => dir.join(f),
            None => {
                let p = dir.join(format!("example_{}.lgn", e.line));
                std::fs::write(&p, &e.text).expect("temp dir is writable");
                p
            }
        };
        let c = lgnc::compile_paths(std::slice::from_ref(&path));
        let rendered =
            lgnc::diag::render_human(&c.diagnostics, &c.sources, lgnc::diag::RenderStyle::Plain);
        let errors: Vec<&str> = c
            .diagnostics
            .iter()
            .filter(|d| d.is_error())
            .map(|d| d.code)
            .collect();
        let warnings: Vec<&str> = c
            .diagnostics
            .iter()
            .filter(|d| !d.is_error())
            .map(|d| d.code)
            .collect();
        let at = format!("docs/language.md:{}", e.line);
        match &e.kind {
            Kind::Ok if !c.diagnostics.is_empty() => {
                failures.push(format!("{at}: expected no diagnostics, got:\n{rendered}"));
            }
            Kind::Error(codes) => {
                if errors.is_empty() {
                    failures.push(format!("{at}: expected errors {codes:?}, got none"));
                }
                for code in codes.iter().filter(|c| !errors.contains(&c.as_str())) {
                    failures.push(format!(
                        "{at}: expected {code} among the errors, got:\n{rendered}"
                    ));
                }
            }
            Kind::Warning(codes) => {
                if !errors.is_empty() {
                    failures.push(format!("{at}: expected no errors, got:\n{rendered}"));
                }
                for code in codes.iter().filter(|c| !warnings.contains(&c.as_str())) {
                    failures.push(format!("{at}: expected warning {code}, got:\n{rendered}"));
                }
            }
            _ => {}
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        failures.is_empty(),
        "{} example(s) failed:\n\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn examples_are_formatted() {
    let mut failures = Vec::new();
    for e in load() {
        if e.kind == Kind::Fragment {
            continue;
        }
        let name = format!("example_{}.lgn", e.line);
        match lgnc::fmt::format_source(&name, &e.text) {
            Ok(formatted) if formatted != e.text => failures.push(format!(
                "docs/language.md:{}: not in canonical form; `lgnc fmt` gives:\n{formatted}",
                e.line
            )),
            Ok(_) => {}
            // Only examples of errors may fail to parse.
            Err(rendered) if !matches!(e.kind, Kind::Error(_)) => {
                failures.push(format!(
                    "docs/language.md:{}: does not parse:\n{rendered}",
                    e.line
                ));
            }
            Err(_) => {}
        }
    }
    assert!(
        failures.is_empty(),
        "{} example(s) not canonical:\n\n{}",
        failures.len(),
        failures.join("\n")
    );
}
