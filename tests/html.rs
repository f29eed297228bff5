//! The HTML reports (`sim -o DIR`, `opt --html DIR`, `sweep --html DIR`)
//! loaded in headless Chromium: no console error, the expected headings in
//! the rendered DOM, every figure inline, nothing loaded from elsewhere and
//! every relative link pointing at a file that was written.
//!
//! Chromium (Debian's `chromium`, installed by `.ci/run`) is required under
//! `LGNC_REQUIRE_ORACLES`; without it the static checks still run, after a
//! loud SKIPPED.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::lgnc;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lgnc-html-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch dir");
    d
}

fn chromium() -> Option<PathBuf> {
    for name in ["chromium", "chromium-browser", "google-chrome"] {
        let found = Command::new("sh")
            .arg("-c")
            .arg(format!("command -v {name}"))
            .output()
            .ok()
            .filter(|o| o.status.success())
            .map(|o| PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()));
        if found.is_some() {
            return found;
        }
    }
    assert!(
        std::env::var_os("LGNC_REQUIRE_ORACLES").is_none(),
        "chromium is required when LGNC_REQUIRE_ORACLES is set"
    );
    eprintln!("SKIPPED: chromium not found; the HTML reports are checked statically only");
    None
}

/// What Chromium made of a page: the DOM after load and its console lines.
struct Loaded {
    dom: String,
    console: Vec<String>,
}

fn load(browser: &Path, page: &Path) -> Loaded {
    let profile = page.with_extension("profile");
    let out = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--enable-logging=stderr",
            "--v=0",
            "--virtual-time-budget=2000",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .arg("--dump-dom")
        .arg(format!("file://{}", page.display()))
        .output()
        .expect("chromium runs");
    assert!(
        out.status.success(),
        "chromium failed on {}",
        page.display()
    );
    let err = String::from_utf8_lossy(&out.stderr);
    Loaded {
        dom: String::from_utf8_lossy(&out.stdout).into_owned(),
        console: err
            .lines()
            .filter(|l| l.contains(":CONSOLE"))
            .map(str::to_string)
            .collect(),
    }
}

/// The page is self-contained, its relative links exist, and Chromium
/// renders it with `headings` and `figures` inline SVGs, without console
/// messages.
fn check_page(browser: Option<&Path>, page: &Path, headings: &[&str], figures: usize) {
    let html = std::fs::read_to_string(page).expect("index.html written");
    for attr in ["src=", "<script", "<link", "@import", "url("] {
        assert!(
            !html.contains(attr),
            "{}: `{attr}` loads something",
            page.display()
        );
    }
    let dir = page.parent().expect("a directory");
    for href in html.split("href=\"").skip(1) {
        let target = &href[..href.find('"').expect("closed href")];
        assert!(
            !target.contains("://"),
            "{}: an external link {target}",
            page.display()
        );
        assert!(
            dir.join(target).is_file(),
            "{}: {target} is missing",
            page.display()
        );
    }
    let Some(browser) = browser else {
        for h in headings {
            assert!(html.contains(h), "{}: no heading {h}", page.display());
        }
        return;
    };
    let loaded = load(browser, page);
    assert!(
        loaded.console.is_empty(),
        "{}: {:?}",
        page.display(),
        loaded.console
    );
    for h in headings {
        assert!(loaded.dom.contains(h), "{}: no heading {h}", page.display());
    }
    assert_eq!(
        loaded.dom.matches("<svg").count(),
        figures,
        "{}",
        page.display()
    );
}

/// The oracle can fail: a script error and a console error are caught.
#[test]
fn the_console_check_catches_a_broken_page() {
    let Some(browser) = chromium() else {
        return;
    };
    let dir = scratch("broken");
    let page = dir.join("index.html");
    std::fs::write(
        &page,
        "<!DOCTYPE html><html><body><h1>x</h1><script>console.error('boom'); missing();</script></body></html>",
    )
    .expect("write");
    let loaded = load(&browser, &page);
    assert_eq!(loaded.console.len(), 2, "{:?}", loaded.console);
    assert!(
        loaded.console[1].contains("ReferenceError"),
        "{:?}",
        loaded.console
    );
}

#[test]
fn a_landing_report_renders_with_its_tables_and_plots() {
    let browser = chromium();
    let dir = scratch("sim");
    let out = dir.join("out");
    let (code, _, err) = lgnc(&[
        "sim",
        "examples/tail_down_op.lgn",
        "-o",
        out.to_str().expect("utf-8"),
    ]);
    assert_eq!(code, 0, "{err}");
    check_page(
        browser.as_deref(),
        &out.join("index.html"),
        &[
            "<h1>lgnc sim: case4</h1>",
            "<h2>Summary</h2>",
            "<h2>Gears</h2>",
            "<h2>Stations</h2>",
            "<h2>Energy budget</h2>",
            "<h2>Figures</h2>",
        ],
        4,
    );
    let html = std::fs::read_to_string(out.join("index.html")).expect("read");
    // The numbers are the metrics': the summed peak force in kN.
    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).expect("read"))
            .expect("json");
    let kn = metrics["peak_force"].as_f64().expect("peak force") / 1e3;
    let row = format!("<td>peak force, main gears summed [kN]</td><td>{kn:.1}</td>");
    assert!(html.contains(&row), "{row}");
}

#[test]
fn an_envelope_report_links_every_case() {
    let browser = chromium();
    let dir = scratch("envelope");
    let out = dir.join("out");
    let (code, _, err) = lgnc(&[
        "sim",
        "tests/envelope/two_cases.lgn",
        "--study",
        "both",
        "-o",
        out.to_str().expect("utf-8"),
    ]);
    assert_eq!(code, 0, "{err}");
    let top = out.join("index.html");
    check_page(
        browser.as_deref(),
        &top,
        &["<h1>lgnc sim: landing envelope</h1>"],
        0,
    );
    let html = std::fs::read_to_string(&top).expect("read");
    let cases: Vec<&str> = html
        .split("href=\"")
        .skip(1)
        .map(|h| &h[..h.find('"').expect("closed")])
        .collect();
    assert_eq!(cases.len(), 2, "{html}");
    for c in cases {
        let case = c.trim_end_matches("/index.html");
        let heading = format!("<h1>lgnc sim: {case}</h1>");
        check_page(
            browser.as_deref(),
            &out.join(c),
            &[&heading, "<h2>Gears</h2>"],
            4,
        );
    }
}

#[test]
fn opt_and_sweep_reports_render() {
    let browser = chromium();
    let dir = scratch("studies");
    let opt = dir.join("opt");
    let file = "tests/opt/rigid_studies.lgn";
    let (code, _, err) = lgnc(&[
        "opt",
        file,
        "--study",
        "op_grid",
        "-q",
        "--html",
        opt.to_str().expect("utf-8"),
    ]);
    assert_eq!(code, 0, "{err}");
    check_page(
        browser.as_deref(),
        &opt.join("index.html"),
        &["<h1>lgnc opt: op_grid</h1>", "is on its upper bound"],
        0,
    );
    let sweep = dir.join("sweep");
    let (code, _, err) = lgnc(&[
        "sweep",
        file,
        "--study",
        "op_grid",
        "-q",
        "--html",
        sweep.to_str().expect("utf-8"),
    ]);
    assert_eq!(code, 0, "{err}");
    check_page(
        browser.as_deref(),
        &sweep.join("index.html"),
        &[
            "<h1>lgnc sweep: op_grid</h1>",
            "<h2>op_grid — grid 3 × 3</h2>",
            "<h2>Figures</h2>",
        ],
        1,
    );
}
