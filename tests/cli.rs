//! The `lgnc` binary: exit codes, human and JSON diagnostics, `--expr`,
//! `--set`, `fmt --check` and `explain`.

mod common;
use common::lgnc;

use std::path::Path;

fn temp_file(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("lgnc-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let p = dir.join(name);
    std::fs::write(&p, text).expect("writable");
    p
}

#[test]
fn spring_with_a_mass_is_an_error_with_position_and_help() {
    let p = temp_file("spring_mass.lgn", "network N = spring(5 kg);\n");
    let (code, _, err) = lgnc(&["check", p.to_str().expect("utf-8")]);
    assert_eq!(code, 1);
    assert!(err.contains("error[E0200]: dimension mismatch"), "{err}");
    assert!(err.contains("spring_mass.lgn:1:20"), "{err}");
    assert!(err.contains("= help:"), "{err}");
}

#[test]
fn json_diagnostics_parse_and_carry_positions() {
    let p = temp_file(
        "json.lgn",
        "network N = spring(5 kg);\nnetwork M = damper(1 N/m);\n",
    );
    let (code, out, _) = lgnc(&[
        "check",
        "--message-format",
        "json",
        p.to_str().expect("utf-8"),
    ]);
    assert_eq!(code, 1);
    let v: serde_json::Value = serde_json::from_str(&out).expect("one JSON document");
    let diags = v["diagnostics"].as_array().expect("array");
    assert_eq!(diags.len(), 2);
    assert_eq!(v["errors"], 2);
    let span = &diags[0]["spans"][0];
    assert_eq!(diags[0]["code"], "E0200");
    assert_eq!(span["line_start"], 1);
    assert_eq!(span["column_start"], 20);
    assert_eq!(span["byte_start"], 19);
    assert_eq!(span["byte_end"], 23);
    assert_eq!(diags[1]["spans"][0]["line_start"], 2);
}

#[test]
fn clean_files_exit_zero_and_json_is_empty() {
    let (code, out, _) = lgnc(&[
        "check",
        "--message-format",
        "json",
        "stdlib/layouts.lgn",
        "examples/layouts.lgn",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v["diagnostics"].as_array().map(Vec::len), Some(0));
}

#[test]
fn missing_files_and_bad_usage_exit_two() {
    assert_eq!(lgnc(&["check", "no/such/file.lgn"]).0, 2);
    assert_eq!(lgnc(&["check"]).0, 2);
    assert_eq!(lgnc(&["check", "--bogus"]).0, 2);
    assert_eq!(lgnc(&["explain", "E9999"]).0, 2);
}

#[test]
fn expressions_check_as_targets_or_networks() {
    assert_eq!(
        lgnc(&["check", "--expr", "(s + 1)*(s + 3) / (s*(s + 2))"]).0,
        0
    );
    assert_eq!(
        lgnc(&["check", "--expr", "spring(1e5 N/m) || damper(2e3 N*s/m)"]).0,
        0
    );
    assert_eq!(
        lgnc(&[
            "check",
            "--expr",
            "L6_2(c1 = 411 N*s/m, c2 = 7.631e4 N*s/m, b1 = 4963 kg)"
        ])
        .0,
        0
    );
    let (code, _, err) = lgnc(&["check", "--expr", "spring(5 kg)"]);
    assert_eq!(code, 1);
    assert!(err.contains("<expr>:1:8"), "{err}");
    let (code, _, err) = lgnc(&["check", "--expr", "spring(1 N/m) ||"]);
    assert_eq!(code, 1);
    assert!(err.contains("E0001"), "{err}");
}

#[test]
fn set_gives_values_to_free_names() {
    assert_eq!(
        lgnc(&["check", "--expr", "(s + a) / (s + b)", "--set", "a=1,b=2"]).0,
        0
    );
    assert_eq!(
        lgnc(&[
            "check",
            "--expr",
            "spring(k1) || damper(c1)",
            "--set",
            "k1=1.5e6N/m",
            "--set",
            "c1=411"
        ])
        .0,
        0
    );
    let (code, _, err) = lgnc(&["check", "--expr", "spring(k1)", "--set", "k1=3kg"]);
    assert_eq!(code, 1);
    assert!(err.contains("E0200"), "{err}");
    assert_eq!(lgnc(&["check", "--expr", "(s + a)", "--set", "a="]).0, 1);
}

#[test]
fn fmt_check_passes_on_shipped_files_and_flags_changes() {
    let (code, _, err) = lgnc(&[
        "fmt",
        "--check",
        "stdlib/layouts.lgn",
        "examples/bridge.lgn",
    ]);
    assert_eq!(code, 0, "{err}");
    let p = temp_file(
        "ugly.lgn",
        "network   N=spring( 1 N/m )||damper(2 N*s/m);\n",
    );
    let (code, out, _) = lgnc(&["fmt", "--check", p.to_str().expect("utf-8")]);
    assert_eq!(code, 1);
    assert!(out.contains("ugly.lgn"));
    assert_eq!(lgnc(&["fmt", p.to_str().expect("utf-8")]).0, 0);
    let text = std::fs::read_to_string(&p).expect("readable");
    assert_eq!(text, "network N = spring(1 N/m) || damper(2 N*s/m);\n");
    assert_eq!(lgnc(&["fmt", "--check", p.to_str().expect("utf-8")]).0, 0);
}

#[test]
fn a_non_utf8_file_is_e0500_exit_1_for_check_and_fmt_alike() {
    let p = temp_file("latin1.lgn", "");
    std::fs::write(&p, b"// caf\xe9\nnetwork N = spring(1 N/m);\n").expect("writable");
    let good = temp_file("fine.lgn", "network   M=spring( 1 N/m );\n");
    let file = p.to_str().expect("utf-8");
    for args in [
        vec!["check", file],
        vec!["fmt", file],
        vec!["fmt", "--check", file],
    ] {
        let (code, _, err) = lgnc(&args);
        assert_eq!(code, 1, "{args:?}: {err}");
        assert!(err.contains("error[E0500]"), "{args:?}: {err}");
    }
    // The other files of the command are still formatted.
    let (code, _, err) = lgnc(&["fmt", file, good.to_str().expect("utf-8")]);
    assert_eq!(code, 1, "{err}");
    assert_eq!(
        std::fs::read_to_string(&good).expect("readable"),
        "network M = spring(1 N/m);\n"
    );
    // A missing file stays a usage error for both.
    let missing = p.with_file_name("no_such_file.lgn");
    let missing = missing.to_str().expect("utf-8");
    assert_eq!(lgnc(&["check", missing]).0, 2);
    assert_eq!(lgnc(&["fmt", missing]).0, 2);
}

#[test]
fn tiny_literals_and_lever_ratios_that_underflow_warn() {
    let p = temp_file(
        "underflow.lgn",
        "const A = 1e-400;\nconst B = 0.0e-400;\nconst C = 3e-320;\n\
         network N = lever(1e-200, spring(1 N/m)) || spring(2 N/m);\n\
         network M = lever(1e-150, spring(1 N/m));\n",
    );
    let (code, out, err) = lgnc(&[
        "check",
        "--message-format",
        "json",
        p.to_str().expect("utf-8"),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("one JSON document");
    let diags = v["diagnostics"].as_array().expect("array");
    let codes: Vec<(&str, u64)> = diags
        .iter()
        .map(|d| {
            (
                d["code"].as_str().expect("code"),
                d["spans"][0]["line_start"].as_u64().expect("line"),
            )
        })
        .collect();
    // 1e-400 underflows; 0.0e-400 is an exact zero and 3e-320 a subnormal;
    // 1e-200 squared underflows, 1e-150 squared does not.
    assert_eq!(codes, [("W0780", 1), ("W0781", 4)], "{out}");
    let (_, _, err) = lgnc(&["check", p.to_str().expect("utf-8")]);
    assert!(err.contains("underflows to 0"), "{err}");
}

#[test]
fn explain_describes_codes() {
    let (code, out, _) = lgnc(&["explain", "E0200"]);
    assert_eq!(code, 0);
    assert!(out.contains("dimension mismatch"));
    let (code, out, _) = lgnc(&["explain"]);
    assert_eq!(code, 0);
    assert!(out.lines().count() >= 20);
    assert!(Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("src/diag/codes.rs")
        .exists());
}

#[test]
fn check_of_a_directory_checks_every_lgn_file_under_it() {
    let dir = std::env::temp_dir().join(format!("lgnc-check-dir-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("sub")).expect("dir");
    std::fs::create_dir_all(dir.join(".hidden")).expect("dir");
    std::fs::write(dir.join("a.lgn"), "network a = spring(1e5 N/m);\n").expect("write");
    std::fs::write(dir.join("sub/b.lgn"), "network b = damper(1e5 Ns/m);\n").expect("write");
    std::fs::write(dir.join(".hidden/c.lgn"), "network c = spring(;\n").expect("write");
    std::fs::write(dir.join("notes.txt"), "not lgn").expect("write");
    let (code, _, err) = lgnc(&["check", dir.to_str().expect("utf-8")]);
    // b.lgn's unit is wrong; the hidden directory is not read.
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("b.lgn") && err.contains("did you mean `N*s`?"),
        "{err}"
    );
    assert!(!err.contains("c.lgn"), "{err}");
    std::fs::write(dir.join("sub/b.lgn"), "network b = damper(1e5 N*s/m);\n").expect("write");
    let (code, _, err) = lgnc(&["check", dir.to_str().expect("utf-8")]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("2 modules checked"), "{err}");
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).expect("dir");
    let (code, _, err) = lgnc(&["check", empty.to_str().expect("utf-8")]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("holds no `.lgn` file"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_stdlib_case_not_imported_gets_the_use_to_add() {
    let (code, _, err) = lgnc(&[
        "sim",
        "examples/tail_down_op.lgn",
        "--case",
        "case3",
        "--flexibility",
        "rigid",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("add `use std::cases::case3;`"), "{err}");
}
