//! Issue 17, items 1, 4, 6 and 7: what lgnc writes and reads at the edges
//! of the file system.
//!
//! - every output goes through one safe writer: a FIFO is written through,
//!   a symbolic link's target is replaced (link and permissions kept), a
//!   directory is E0770 with exit 2, and no temporary file survives;
//! - no file named by a model (`use`, tyre, road, a tyre's `from`, a modal
//!   airframe's `file`) is read through a symbolic link that leaves the
//!   project root (E0104 at the path), unless `lgnc.toml` allows the
//!   directory;
//! - a closed stdout ends the command with exit 0 and nothing on stderr;
//! - `sim -o DIR` writes all of its files or none.

#![cfg(unix)]

mod common;

use std::fs;
use std::io::Read;
use std::os::unix::fs::{symlink, FileTypeExt, PermissionsExt};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

const LGNC: &str = env!("CARGO_BIN_EXE_lgnc");
const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// A fresh, empty directory for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lgnc-hardening-{name}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&d);
    fs::create_dir_all(&d).expect("scratch dir");
    d
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// The names in `dir`, sorted.
fn entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .expect("readable dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Asserts that no temporary file of lgnc's is left in `dir`.
fn no_temporaries(dir: &Path) {
    let left: Vec<String> = entries(dir)
        .into_iter()
        .filter(|n| n.contains(".lgnc-") || n.contains(".tmp"))
        .collect();
    assert!(left.is_empty(), "temporary files left in {dir:?}: {left:?}");
}

fn mkfifo(path: &Path) {
    let st = Command::new("mkfifo")
        .arg(path)
        .status()
        .expect("mkfifo runs");
    assert!(st.success(), "mkfifo {path:?}");
}

/// Reads a FIFO to its end on a thread (the writer blocks until it opens).
fn drain(path: &Path) -> std::thread::JoinHandle<String> {
    let p = path.to_path_buf();
    std::thread::spawn(move || {
        let mut text = String::new();
        fs::File::open(&p)
            .expect("fifo opens")
            .read_to_string(&mut text)
            .expect("fifo reads");
        text
    })
}

// ---- item 1: one safe writer ------------------------------------------

#[test]
fn output_onto_a_fifo_is_written_through() {
    let d = scratch("fifo");
    let fifo = d.join("out.lgn");
    for args in [
        vec!["synth", "--expr", "(s + 1)/(s + 2)", "-o"],
        vec![
            "export",
            "examples/layouts.lgn",
            "L2_opt",
            "--to",
            "spice",
            "-o",
        ],
        vec!["bode", "examples/layouts.lgn", "L3_opt", "--csv"],
    ] {
        mkfifo(&fifo);
        let reader = drain(&fifo);
        let mut a = args.clone();
        a.push(s(&fifo));
        let (code, _, err) = common::lgnc_in(Path::new(ROOT), &a);
        assert_eq!(code, 0, "{args:?}: {err}");
        // Before joining: a replaced FIFO would leave the reader blocked.
        let ft = fs::symlink_metadata(&fifo)
            .expect("still there")
            .file_type();
        assert!(ft.is_fifo(), "{args:?} replaced the FIFO");
        let text = reader.join().expect("reader");
        assert!(text.len() > 20, "{args:?} wrote {text:?}");
        no_temporaries(&d);
        fs::remove_file(&fifo).expect("remove fifo");
    }
}

#[test]
fn output_onto_a_symlink_replaces_its_target_and_keeps_link_and_permissions() {
    let d = scratch("symlink");
    let target = d.join("real.cir");
    fs::write(&target, "old\n").expect("seed");
    fs::set_permissions(&target, fs::Permissions::from_mode(0o640)).expect("chmod");
    // A relative link, and a link to that link.
    symlink("real.cir", d.join("link.cir")).expect("link");
    symlink("link.cir", d.join("link2.cir")).expect("link of a link");
    for link in ["link.cir", "link2.cir"] {
        let (code, _, err) = common::lgnc_in(
            Path::new(ROOT),
            &[
                "export",
                "examples/layouts.lgn",
                "L2_opt",
                "--to",
                "spice",
                "-o",
                s(&d.join(link)),
            ],
        );
        assert_eq!(code, 0, "{err}");
        let m = fs::symlink_metadata(d.join(link)).expect("link");
        assert!(m.file_type().is_symlink(), "{link} is no longer a link");
        let text = fs::read_to_string(&target).expect("target");
        assert!(text.contains(".ac"), "the target holds the netlist: {text}");
        let mode = fs::metadata(&target).expect("target").permissions().mode() & 0o777;
        assert_eq!(mode, 0o640, "permissions of the target kept");
        fs::write(&target, "old\n").expect("reset");
    }
    // A dangling link: the file it names is created.
    symlink("made.lgn", d.join("dangling.lgn")).expect("dangling link");
    let (code, _, err) = common::lgnc_in(
        Path::new(ROOT),
        &[
            "synth",
            "--expr",
            "(s + 1)/(s + 3)",
            "-o",
            s(&d.join("dangling.lgn")),
        ],
    );
    assert_eq!(code, 0, "{err}");
    assert!(fs::read_to_string(d.join("made.lgn"))
        .expect("created")
        .contains("network"));
    assert!(fs::symlink_metadata(d.join("dangling.lgn"))
        .expect("link")
        .file_type()
        .is_symlink());
    no_temporaries(&d);
}

#[test]
fn fmt_through_a_symlink_rewrites_the_target() {
    let d = scratch("fmt-link");
    fs::write(d.join("model.lgn"), "network   N=spring( 1 N/m ) ;\n").expect("seed");
    fs::set_permissions(d.join("model.lgn"), fs::Permissions::from_mode(0o600)).expect("chmod");
    symlink("model.lgn", d.join("alias.lgn")).expect("link");
    let (code, _, err) = common::lgnc_in(&d, &["fmt", "alias.lgn"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        fs::read_to_string(d.join("model.lgn")).expect("target"),
        "network N = spring(1 N/m);\n"
    );
    assert!(fs::symlink_metadata(d.join("alias.lgn"))
        .expect("link")
        .file_type()
        .is_symlink());
    let mode = fs::metadata(d.join("model.lgn"))
        .expect("m")
        .permissions()
        .mode()
        & 0o777;
    assert_eq!(mode, 0o600);
    no_temporaries(&d);
}

#[test]
fn output_onto_a_directory_is_a_usage_error_naming_it() {
    let d = scratch("dir");
    let out = d.join("out");
    fs::create_dir(&out).expect("mkdir");
    symlink("out", d.join("dirlink")).expect("link to a directory");
    for path in [&out, &d.join("dirlink")] {
        let p = s(path);
        for args in [
            vec!["synth", "--expr", "(s + 1)/(s + 2)", "-o", p],
            vec![
                "export",
                "examples/layouts.lgn",
                "L2_opt",
                "--to",
                "json",
                "-o",
                p,
            ],
            vec!["bode", "examples/layouts.lgn", "L3_opt", "-o", p],
            vec!["bode", "examples/layouts.lgn", "L3_opt", "--csv", p],
            vec![
                "modes",
                "stdlib/a220_300.lgn",
                "a220_300",
                "--svg",
                p,
                "--mode",
                "1",
            ],
            vec!["frf", "stdlib/a220_300.lgn", "a220_300", "--csv", p],
        ] {
            let (code, _, err) = common::lgnc_in(Path::new(ROOT), &args);
            assert_eq!(code, 2, "{args:?}: {err}");
            assert!(err.contains("error[E0770]"), "{args:?}: {err}");
            assert!(err.contains(p), "{args:?} names the path: {err}");
        }
    }
    assert!(fs::metadata(&out).expect("still there").is_dir());
    assert!(entries(&out).is_empty());
    no_temporaries(&d);
}

// ---- item 6: a closed pipe ----------------------------------------------

/// Runs lgnc with stdout a pipe whose reader reads `keep` bytes and then
/// goes, or (`keep == 0`) has gone before lgnc starts; (exit code, stderr).
fn closed_pipe(args: &[&str], keep: usize) -> (i32, String) {
    let mut cmd = Command::new(LGNC);
    cmd.args(args)
        .current_dir(ROOT)
        .env("NO_COLOR", "1")
        .stderr(Stdio::piped());
    if keep == 0 {
        // No reader at all: the first write fails, however small the output.
        let (r, w) = std::io::pipe().expect("a pipe");
        drop(r);
        cmd.stdout(w);
    } else {
        cmd.stdout(Stdio::piped());
    }
    let mut child = cmd.spawn().expect("lgnc runs");
    drop(cmd);
    if let Some(mut stdout) = child.stdout.take() {
        let mut buf = vec![0u8; keep];
        stdout.read_exact(&mut buf).expect("first bytes");
        // The reader goes here.
    }
    let mut err = String::new();
    child
        .stderr
        .take()
        .expect("stderr")
        .read_to_string(&mut err)
        .expect("stderr reads");
    let status = child.wait().expect("lgnc ends");
    (status.code().unwrap_or(-1), err)
}

#[test]
fn a_closed_pipe_on_a_large_json_output_is_a_quiet_exit_0() {
    // About 2.9 MB of JSON: far more than a pipe holds (64 KiB).
    let args = [
        "bode",
        "examples/layouts.lgn",
        "L1_opt",
        "L2_opt",
        "L3_opt",
        "L4_opt",
        "--points-per-decade",
        "4000",
        "--format",
        "json",
    ];
    let (code, err) = closed_pipe(&args, 10);
    assert_eq!((code, err.as_str()), (0, ""));
}

#[test]
fn a_reader_gone_before_the_first_byte_is_a_quiet_exit_0() {
    for args in [
        vec!["explain"],
        vec!["explain", "E0104"],
        vec!["synth", "--expr", "(s^2 + s + 1)/(s^2 + s + 4)"],
        vec!["admittance", "examples/layouts.lgn", "L6_2_opt"],
        vec!["check", "--message-format", "json", "examples/layouts.lgn"],
        vec![
            "lower",
            "examples/layouts.lgn",
            "L2_opt",
            "--format",
            "json",
        ],
    ] {
        let (code, err) = closed_pipe(&args, 0);
        assert_eq!((code, err.as_str()), (0, ""), "{args:?}");
    }
}

#[test]
fn a_full_stdout_is_e0759_not_a_panic() {
    if !Path::new("/dev/full").exists() {
        return;
    }
    let out = Command::new(LGNC)
        .args(["explain"])
        .current_dir(ROOT)
        .env("NO_COLOR", "1")
        .stdout(
            fs::OpenOptions::new()
                .write(true)
                .open("/dev/full")
                .expect("/dev/full"),
        )
        .output()
        .expect("lgnc runs");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("error[E0759]") && err.contains("<stdout>"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
}

// ---- item 7: sim -o DIR, all or nothing ------------------------------------

fn sim_into(dir: &Path) -> (i32, String, String) {
    common::lgnc_in(
        Path::new(ROOT),
        &[
            "sim",
            "tests/sim/rigid.lgn",
            "--flexibility",
            "rigid",
            "-o",
            s(dir),
        ],
    )
}

const SIM_FILES: [&str; 7] = [
    "accelerations.svg",
    "force.svg",
    "force_stroke.svg",
    "index.html",
    "metrics.json",
    "stroke.svg",
    "timeseries.csv",
];

#[test]
fn sim_output_is_all_or_nothing() {
    // The reproducer: metrics.json is a directory.
    let d = scratch("sim-dir");
    fs::create_dir(d.join("metrics.json")).expect("mkdir");
    let (code, _, err) = sim_into(&d);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("error[E0770]"), "{err}");
    assert!(err.contains("metrics.json"), "names the file: {err}");
    assert_eq!(entries(&d), ["metrics.json"]);

    // The last file fails only once every other one is staged: a dangling
    // link into a missing directory. Old files stay as they were.
    let d = scratch("sim-last");
    fs::write(d.join("timeseries.csv"), "old\n").expect("seed");
    symlink("missing/acc.svg", d.join("accelerations.svg")).expect("link");
    let (code, _, err) = sim_into(&d);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("error[E0759]"), "{err}");
    assert!(err.contains("accelerations.svg"), "names the file: {err}");
    assert_eq!(entries(&d), ["accelerations.svg", "timeseries.csv"]);
    assert_eq!(
        fs::read_to_string(d.join("timeseries.csv")).expect("old"),
        "old\n"
    );

    // And the run that works writes the seven files, nothing else.
    let d = scratch("sim-ok");
    let out = d.join("run");
    let (code, _, err) = sim_into(&out);
    assert_eq!(code, 0, "{err}");
    assert_eq!(entries(&out), SIM_FILES);
}

// ---- item 4: symbolic links out of the project root ---------------------

/// A project `proj/` (with `lgnc.toml`) beside a directory `outside/`
/// holding a module, a tyre and a road file; `proj/sub/` links to them.
fn project(name: &str, config: &str) -> PathBuf {
    let d = scratch(name);
    let proj = d.join("proj");
    let outside = d.join("outside");
    fs::create_dir_all(proj.join("sub")).expect("mkdir");
    fs::create_dir_all(&outside).expect("mkdir");
    fs::write(proj.join("lgnc.toml"), config).expect("lgnc.toml");
    fs::write(
        outside.join("lib.lgn"),
        "/// A library spring.\nnetwork Lib = spring(1e5 N/m);\n",
    )
    .expect("lib");
    let std_tyres = Path::new(ROOT).join("stdlib/tyres");
    fs::copy(std_tyres.join("mlg.tir"), outside.join("mlg.tir")).expect("tir");
    fs::copy(std_tyres.join("flat.rdf"), outside.join("flat.rdf")).expect("rdf");
    symlink("../../outside/lib.lgn", proj.join("sub/link.lgn")).expect("link");
    symlink(outside.join("mlg.tir"), proj.join("sub/t.tir")).expect("link");
    symlink("../../outside/flat.rdf", proj.join("sub/r.rdf")).expect("link");
    fs::write(outside.join("modes.json"), "{ \"modes\": [] }\n").expect("modes");
    symlink("../../outside/modes.json", proj.join("sub/modes.json")).expect("link");
    symlink("../outside", proj.join("libs")).expect("link to a directory");
    if Path::new("/etc/passwd").exists() {
        symlink("/etc/passwd", proj.join("sub/passwd.lgn")).expect("link");
    }
    proj
}

/// Each kind of file reference, one file each: (file name, text, the
/// referenced path as written).
const REFERENCES: &[(&str, &str, &str)] = &[
    ("use.lgn", "use \"sub/link.lgn\";\n", "\"sub/link.lgn\""),
    ("use_dir.lgn", "use \"libs/lib.lgn\";\n", "\"libs/lib.lgn\""),
    ("tyre.lgn", "tyre t = \"sub/t.tir\";\n", "\"sub/t.tir\""),
    ("road.lgn", "road r = \"sub/r.rdf\";\n", "\"sub/r.rdf\""),
    (
        "from.lgn",
        "tyre t {\n    from = \"sub/t.tir\";\n}\n",
        "\"sub/t.tir\"",
    ),
    // A modal airframe's file is relative to the working directory (the
    // project here).
    (
        "modal.lgn",
        "airframe a {\n    modal {\n        mass = 1000 kg;\n        cg = (0 m, 0 m, 0 m);\n        inertia = (1 kg*m^2, 1 kg*m^2, 1 kg*m^2);\n        file = \"sub/modes.json\";\n    }\n}\n",
        "\"sub/modes.json\"",
    ),
];

/// The E0104 diagnostics of `lgnc check --message-format json FILE`, as
/// (line, column) of their primary spans.
fn e0104_at(proj: &Path, file: &str) -> (i32, Vec<(u64, u64)>, serde_json::Value) {
    let (code, out, err) = common::lgnc_in(proj, &["check", "--message-format", "json", file]);
    let v: serde_json::Value =
        serde_json::from_str(&out).unwrap_or_else(|e| panic!("{e}: {out} {err}"));
    let at = v["diagnostics"]
        .as_array()
        .expect("diagnostics")
        .iter()
        .filter(|d| d["code"] == "E0104")
        .map(|d| {
            let sp = &d["spans"][0];
            (
                sp["line_start"].as_u64().expect("line"),
                sp["column_start"].as_u64().expect("column"),
            )
        })
        .collect();
    (code, at, v)
}

#[test]
fn a_symlink_out_of_the_root_is_e0104_for_every_kind_of_file_reference() {
    let proj = project("escape", "");
    for (file, text, lit) in REFERENCES {
        fs::write(proj.join(file), text).expect("model");
        let (code, at, v) = e0104_at(&proj, file);
        assert_eq!(code, 1, "{file}: {v}");
        let line = text.lines().position(|l| l.contains(lit)).expect("literal") + 1;
        let col = text
            .lines()
            .nth(line - 1)
            .expect("line")
            .find(lit)
            .expect("col")
            + 1;
        assert_eq!(at, [(line as u64, col as u64)], "{file}: {v}");
        let rendered = v["diagnostics"][0]["rendered"].as_str().expect("rendered");
        assert!(rendered.contains("symbolic link"), "{rendered}");
        assert!(
            rendered.contains("outside"),
            "says where it leads: {rendered}"
        );
    }
}

#[test]
fn a_link_to_etc_passwd_is_refused_and_never_shown() {
    if !Path::new("/etc/passwd").exists() {
        return;
    }
    let first_line = fs::read_to_string("/etc/passwd")
        .expect("passwd")
        .lines()
        .next()
        .unwrap_or_default()
        .to_string();
    let proj = project("passwd", "[paths]\nallowed_roots = [\"../outside\"]\n");
    for text in [
        "tyre t = \"sub/passwd.lgn\";\n",
        "use \"sub/passwd.lgn\";\n",
    ] {
        fs::write(proj.join("main.lgn"), text).expect("model");
        let (code, out, err) = common::lgnc_in(&proj, &["check", "main.lgn"]);
        assert_eq!(code, 1, "{err}");
        assert!(err.contains("error[E0104]"), "{err}");
        assert!(err.contains("main.lgn:1:"), "located: {err}");
        assert!(
            !first_line.is_empty() && !err.contains(&first_line),
            "{err}"
        );
        assert!(!out.contains(&first_line));
    }
}

#[test]
fn allowed_roots_in_lgnc_toml_let_the_links_in() {
    let proj = project("allowed", "[paths]\nallowed_roots = [\"../outside\"]\n");
    for (file, text, _) in REFERENCES {
        fs::write(proj.join(file), text).expect("model");
        let (code, at, v) = e0104_at(&proj, file);
        assert!(at.is_empty(), "{file}: {v}");
        assert_eq!(code, 0, "{file}: {v}");
    }
    // The extra root is a root of its own: files there are read directly too.
    fs::write(proj.join("direct.lgn"), "use \"../outside/lib.lgn\";\n").expect("model");
    let (code, at, v) = e0104_at(&proj, "direct.lgn");
    assert_eq!((code, at.len()), (0, 0), "{v}");
    // Without it the same direct path is refused.
    let plain = project("not-allowed", "");
    fs::write(plain.join("direct.lgn"), "use \"../outside/lib.lgn\";\n").expect("model");
    let (code, at, v) = e0104_at(&plain, "direct.lgn");
    assert_eq!((code, at), (1, vec![(1, 5)]), "{v}");
}

#[test]
fn lgnc_toml_problems_are_located_in_it() {
    let proj = project("bad-toml", "[paths]\nallowed_roots = \"../outside\"\n");
    fs::write(proj.join("main.lgn"), "network N = spring(1 N/m);\n").expect("model");
    let (code, _, err) = common::lgnc_in(&proj, &["check", "main.lgn"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("error[E0771]"), "{err}");
    assert!(err.contains("lgnc.toml:2:"), "{err}");

    let proj = project("typo-toml", "[paths]\nallowed_root = [\"../outside\"]\n");
    fs::write(proj.join("main.lgn"), "network N = spring(1 N/m);\n").expect("model");
    let (code, _, err) = common::lgnc_in(&proj, &["check", "main.lgn"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("error[E0771]") && err.contains("allowed_root"),
        "{err}"
    );

    let proj = project(
        "missing-root",
        "[paths]\nallowed_roots = [\"../nowhere\"]\n",
    );
    fs::write(proj.join("main.lgn"), "network N = spring(1 N/m);\n").expect("model");
    let (code, _, err) = common::lgnc_in(&proj, &["check", "main.lgn"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        err.contains("warning[W0770]") && err.contains("lgnc.toml:2:"),
        "{err}"
    );
}

#[test]
fn a_link_inside_the_project_is_still_fine() {
    let proj = project("inside", "");
    fs::write(proj.join("real.lgn"), "network R = spring(1 N/m);\n").expect("model");
    symlink("../real.lgn", proj.join("sub/alias.lgn")).expect("link");
    fs::write(
        proj.join("main.lgn"),
        "use \"sub/alias.lgn\";\nnetwork M = R;\n",
    )
    .expect("model");
    let (code, _, err) = common::lgnc_in(&proj, &["check", "main.lgn"]);
    assert_eq!(code, 0, "{err}");
    // And a missing file under a lexically inside path is E0103, not E0104.
    fs::write(proj.join("miss.lgn"), "use \"sub/none.lgn\";\n").expect("model");
    let (code, _, err) = common::lgnc_in(&proj, &["check", "miss.lgn"]);
    assert_eq!(code, 1);
    assert!(err.contains("error[E0103]"), "{err}");
}
