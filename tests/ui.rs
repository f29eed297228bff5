//! UI tests: every `tests/ui/**/*.lgn` is checked in-process; its rendered
//! diagnostics must equal `<name>.stderr` and its JSON diagnostics
//! `<name>.json`. `LGNC_BLESS=1 cargo test --test ui` rewrites the expected
//! files. Paths are relative to the crate root, so output is the same on
//! every machine.

use std::path::{Path, PathBuf};

use lgnc::diag::{render_human, to_json, RenderStyle};

fn collect(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = rd.flatten().map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            collect(&p, out);
        } else if p.extension().is_some_and(|e| e == "lgn") {
            out.push(p);
        }
    }
}

fn diff(expected: &str, actual: &str) -> String {
    let mut out = String::new();
    let e: Vec<&str> = expected.lines().collect();
    let a: Vec<&str> = actual.lines().collect();
    for i in 0..e.len().max(a.len()) {
        match (e.get(i), a.get(i)) {
            (Some(x), Some(y)) if x == y => {}
            (x, y) => {
                out.push_str(&format!(
                    "line {}:\n  - {}\n  + {}\n",
                    i + 1,
                    x.unwrap_or(&"<none>"),
                    y.unwrap_or(&"<none>")
                ));
            }
        }
    }
    out
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::env::set_current_dir(root).expect("crate root exists");
    let bless = std::env::var_os("LGNC_BLESS").is_some();
    let filter: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    let mut files = Vec::new();
    collect(Path::new("tests/ui"), &mut files);
    let (mut passed, mut failed) = (0, 0);
    for file in &files {
        let name = file.display().to_string();
        if filter.as_ref().is_some_and(|f| !name.contains(f.as_str())) {
            continue;
        }
        let c = lgnc::compile_paths(std::slice::from_ref(file));
        let human = render_human(&c.diagnostics, &c.sources, RenderStyle::Plain);
        let json = serde_json::to_string_pretty(&to_json(&c.diagnostics, &c.sources))
            .expect("serialisable")
            + "\n";
        let stderr_path = file.with_extension("stderr");
        let json_path = file.with_extension("json");
        if bless {
            std::fs::write(&stderr_path, &human).expect("writable");
            std::fs::write(&json_path, &json).expect("writable");
        }
        let mut problems = Vec::new();
        if c.diagnostics.is_empty() {
            problems.push("expected at least one diagnostic, found none".to_string());
        }
        for (path, actual) in [(&stderr_path, &human), (&json_path, &json)] {
            match std::fs::read_to_string(path) {
                Ok(expected) if expected == *actual => {}
                Ok(expected) => problems.push(format!(
                    "{} differs:\n{}",
                    path.display(),
                    diff(&expected, actual)
                )),
                Err(_) => problems.push(format!(
                    "{} is missing (run with LGNC_BLESS=1)",
                    path.display()
                )),
            }
        }
        if problems.is_empty() {
            passed += 1;
            println!("test {name} ... ok");
        } else {
            failed += 1;
            println!("test {name} ... FAILED");
            for p in problems {
                println!("{p}");
            }
        }
    }
    println!();
    let status = if failed == 0 { "ok" } else { "FAILED" };
    println!("test result: {status}. {passed} passed; {failed} failed; 0 ignored; 0 measured; 0 filtered out");
    if files.is_empty() || failed > 0 {
        std::process::exit(1);
    }
}
