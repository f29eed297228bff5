//! The driver through the `lgnc` binary: `sim` of any study at a design
//! point (start, midpoint, `--set`), its objective and constraint margins,
//! did-you-mean on misspelt items and `--set` names, and one JSON document
//! from every subcommand under `--message-format json`.

mod common;
use common::lgnc;

use serde_json::Value;

fn temp_file(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("lgnc-driver-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let p = dir.join(name);
    std::fs::write(&p, text).expect("writable");
    p
}

fn json(out: &str) -> Value {
    serde_json::from_str(out).unwrap_or_else(|e| panic!("not one JSON document ({e}): {out}"))
}

/// `lgnc sim FILE --flexibility rigid --format json EXTRA…`, which must
/// succeed: its metrics document.
fn sim_rigid(file: &str, extra: &[&str]) -> Value {
    let mut args = vec!["sim", file, "--flexibility", "rigid", "--format", "json"];
    args.extend_from_slice(extra);
    let (code, out, err) = lgnc(&args);
    assert_eq!(code, 0, "{args:?}: {err}");
    json(&out)
}

fn point(v: &Value) -> Vec<(String, f64, String)> {
    v["design_point"]
        .as_array()
        .expect("design_point")
        .iter()
        .map(|p| {
            (
                p["name"].as_str().expect("name").to_string(),
                p["value"].as_f64().expect("value"),
                p["source"].as_str().expect("source").to_string(),
            )
        })
        .collect()
}

/// The names of a file's studies, from `study NAME {` lines.
fn studies(path: &str) -> Vec<String> {
    let text = std::fs::read_to_string(path).expect("readable");
    text.lines()
        .filter_map(|l| l.trim().strip_prefix("study "))
        .filter_map(|l| l.split_whitespace().next())
        .map(str::to_string)
        .collect()
}

#[test]
fn every_shipped_study_simulates_rigid() {
    let (mut n, mut drops, mut envelopes) = (0, 0, 0);
    for dir in ["examples", "examples/thesis"] {
        let mut files: Vec<_> = std::fs::read_dir(dir)
            .expect("dir")
            .map(|e| e.expect("entry").path())
            .filter(|p| p.extension().is_some_and(|e| e == "lgn"))
            .collect();
        files.sort();
        for f in files {
            let f = f.to_str().expect("utf-8").to_string();
            // A drop test has no airframe to make rigid, and no comfort
            // metrics for a cost: its result is the drop's.
            let drop = f.ends_with("drop_test.lgn");
            for s in studies(&f) {
                let mut args = vec!["sim", &f, "--study", &s, "--format", "json"];
                if !drop {
                    args.extend(["--flexibility", "rigid"]);
                }
                let (code, out, err) = lgnc(&args);
                assert_eq!(code, 0, "{f} {s}: {err}");
                let v = json(&out);
                if drop {
                    assert!(v["drop"]["ground_load_factor"].as_f64().is_some());
                    drops += 1;
                } else if v.get("cases").is_some() {
                    // An envelope: an objective over its cases, a critical case.
                    assert!(v["objective"].as_f64().is_some(), "{f} {s}: {out}");
                    assert!(v["critical"].as_str().is_some(), "{f} {s}: {out}");
                    envelopes += 1;
                } else {
                    assert!(v["cost"].as_f64().is_some(), "{f} {s}: {out}");
                    n += 1;
                }
            }
        }
    }
    // examples/thesis/chapter4.lgn (issue 22) is the 34th.
    assert_eq!(n, 34, "the shipped landing studies");
    assert_eq!(drops, 5, "the shipped drop tests");
    assert_eq!(envelopes, 1, "the shipped envelope studies");
}

#[test]
fn a_study_without_start_runs_at_the_midpoint() {
    let args = [
        "sim",
        "examples/op_doe.lgn",
        "--flexibility",
        "rigid",
        "--format",
        "json",
    ];
    let (code, out, err) = lgnc(&args);
    assert_eq!(code, 0, "{err}");
    let p = point(&json(&out));
    assert_eq!(
        p,
        [
            ("F0".to_string(), 19650.0, "midpoint".to_string()),
            ("C0".to_string(), 27500.0, "midpoint".to_string())
        ]
    );
    // Text names the point first.
    let (code, out, _) = lgnc(&args[..4]);
    assert_eq!(code, 0);
    assert!(
        out.starts_with("design point (SI): F0 = 19650 (midpoint), C0 = 27500 (midpoint)\n"),
        "{out}"
    );
}

#[test]
fn log_variables_start_at_start_or_the_geometric_mean() {
    let p = point(&sim_rigid(
        "examples/thesis/candidates.lgn",
        &["--study", "L1_nm"],
    ));
    assert_eq!(p[0], ("k1".to_string(), 1e8, "start".to_string()));
    assert_eq!(p[2], ("b1".to_string(), 100.0, "start".to_string()));
    let p = point(&sim_rigid("examples/syn1_study.lgn", &[]));
    // 598410 N/m .. 1e9 N/m log: the geometric mean.
    let k = (598410.0f64 * 1e9).sqrt();
    assert!((p[0].1 - k).abs() < 1e-6 * k, "{p:?}");
    assert_eq!(p[3].2, "midpoint");
    assert!((p[4].1 - 100.0).abs() < 1e-9, "{p:?}");
}

#[test]
fn set_gives_the_point_with_units_and_warns_out_of_bounds() {
    let (code, out, err) = lgnc(&[
        "sim",
        "examples/op_doe.lgn",
        "--flexibility",
        "rigid",
        "--set",
        "F0=12kN,C0=3e4",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let p = point(&json(&out));
    assert_eq!(p[0], ("F0".to_string(), 12000.0, "set".to_string()));
    assert_eq!(p[1], ("C0".to_string(), 30000.0, "set".to_string()));
    assert!(!err.contains("W0750"), "{err}");

    let (code, out, err) = lgnc(&[
        "sim",
        "examples/op_doe.lgn",
        "--flexibility",
        "rigid",
        "--set",
        "F0=1kN",
        "--format",
        "json",
        "--message-format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    let w: Vec<&Value> = v["diagnostics"]
        .as_array()
        .expect("diagnostics")
        .iter()
        .filter(|d| d["code"] == "W0750")
        .collect();
    assert_eq!(w.len(), 1, "{out}");
    assert_eq!(w[0]["spans"][0]["file_name"], "<set>");
    assert_eq!(point(&v["result"])[0].1, 1000.0);
    assert_eq!(point(&v["result"])[1].2, "midpoint");
}

#[test]
fn an_unknown_set_name_is_exit_two_with_did_you_mean() {
    let (code, out, err) = lgnc(&["sim", "examples/op_doe.lgn", "--set", "F1=12kN"]);
    assert_eq!(code, 2, "{err}");
    assert!(out.is_empty(), "{out}");
    assert!(
        err.contains("error[E0753]: no design variable named `F1`"),
        "{err}"
    );
    assert!(err.contains("did you mean `F0`?"), "{err}");
    assert!(err.contains("design variables: F0, C0"), "{err}");
    let (code, _, err) = lgnc(&["admittance", "stdlib/layouts.lgn", "L2", "--set", "c2=1"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("did you mean `c1`?"), "{err}");
}

#[test]
fn objective_and_constraint_margins_are_reported() {
    let v = sim_rigid("examples/syn1_study.lgn", &[]);
    let num = |k: &str| v[k].as_f64().unwrap_or_else(|| panic!("{k}: {v}"));
    // minimize peak_force / 58740 N + dri - 2 * stroke_efficiency;
    let expected = num("peak_force") / 58740.0 + num("dri") - 2.0 * num("stroke_efficiency");
    assert!((num("objective") - expected).abs() < 1e-12 * expected.abs().max(1.0));
    let c = v["constraints"].as_array().expect("constraints");
    assert_eq!(c.len(), 6, "three chains of two links");
    // 598410 N/m <= 1 / (1 / k1 + 1 / k2 + 1 / k3): three equal springs at the midpoint.
    let k = (598410.0f64 * 1e9).sqrt();
    assert_eq!(c[0]["lhs"].as_f64(), Some(598410.0));
    let rhs = c[0]["rhs"].as_f64().expect("rhs");
    assert!((rhs - k / 3.0).abs() < 1e-6 * k, "{rhs}");
    assert_eq!(c[0]["margin"].as_f64(), Some(rhs - 598410.0));
    assert_eq!(c[0]["satisfied"], true);
    assert_eq!(c[1]["satisfied"], false, "above 673211 N/m");
    let (code, out, _) = lgnc(&["sim", "examples/syn1_study.lgn", "--flexibility", "rigid"]);
    assert_eq!(code, 0);
    assert!(out.contains("\nobjective (minimize): "), "{out}");
    assert!(out.contains("\nconstraint 1.2: "), "{out}");
    assert!(out.contains("(violated)\n"), "{out}");
}

#[test]
fn a_misspelt_item_gets_did_you_mean_and_the_list() {
    let (code, _, err) = lgnc(&["admittance", "stdlib/layouts.lgn", "L2opt"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("error[E0751]: no network or target named `L2opt`"),
        "{err}"
    );
    assert!(err.contains("did you mean `L2`?"), "{err}");
    assert!(err.contains("available: L1, L2, L3"), "{err}");
    let (code, _, err) = lgnc(&["sim", "examples/thesis/candidates.lgn", "--study", "L1_mn"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("did you mean `L1_nm`?"), "{err}");
    // The wrong kind points at the definition.
    let (code, _, err) = lgnc(&["lower", "examples/op_doe.lgn", "op_doe"]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("error[E0752]: `op_doe` is not a network or target"),
        "{err}"
    );
    assert!(err.contains("op_doe.lgn:9:7"), "{err}");
}

#[test]
fn warnings_of_loaded_files_are_printed_by_every_command() {
    let p = temp_file(
        "w0002.lgn",
        "network N = spring(1 N/m) || damper(2 N*s/m);\n\
         landing c {\n    mass = 37081 kg;\n    forward = 56.2 m/s;\n    sink = 3.05 m/s;\n    pitch = 0.2;\n}\n",
    );
    let f = p.to_str().expect("utf-8");
    let (code, _, err) = lgnc(&["check", f]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("warning[W0002]"), "{err}");
    for args in [
        vec!["admittance", f, "N"],
        vec!["lower", f, "N"],
        vec!["bode", f, "N"],
    ] {
        let (code, _, err) = lgnc(&args);
        assert_eq!(code, 0, "{args:?}: {err}");
        assert!(err.contains("warning[W0002]"), "{args:?}: {err}");
    }
}

/// One run under `--message-format json`: exit code and the document.
fn doc(args: &[&str]) -> (i32, Value) {
    let mut all: Vec<&str> = args.to_vec();
    all.extend(["--message-format", "json"]);
    let (code, out, err) = lgnc(&all);
    assert!(err.is_empty(), "{args:?} wrote to stderr: {err}");
    (code, json(&out))
}

#[test]
fn every_subcommand_prints_one_json_document_for_a_missing_file() {
    let missing = "no/such/file.lgn";
    let runs: Vec<Vec<&str>> = vec![
        vec!["check", missing],
        vec!["admittance", missing, "N"],
        vec!["bode", missing, "N"],
        vec!["lower", missing, "N"],
        vec!["export", missing, "N", "--to", "spice"],
        vec!["synth", missing],
        vec!["modes", missing],
        vec!["frf", missing],
        vec!["sim", missing],
        vec!["opt", missing],
        vec!["sweep", missing],
        vec!["fmt", missing],
        vec!["merge", "no/such/shard.jsonl"],
        vec!["report", "no/such/dir"],
    ];
    for args in runs {
        let (code, v) = doc(&args);
        assert_eq!(code, 2, "{args:?}");
        assert_eq!(v["errors"], 1, "{args:?}: {v}");
        assert_eq!(v["diagnostics"][0]["code"], "E0500", "{args:?}: {v}");
        assert!(v.get("result").is_none(), "{args:?}: {v}");
    }
    let (code, v) = doc(&["explain", "E0751x"]);
    assert_eq!(code, 2);
    assert_eq!(v["diagnostics"][0]["code"], "E0766", "{v}");
    assert_eq!(
        v["diagnostics"][0]["children"][1]["message"],
        "did you mean `E0751`?"
    );
}

#[test]
fn results_and_diagnostics_share_one_document() {
    let (code, v) = doc(&[
        "admittance",
        "stdlib/layouts.lgn",
        "L2",
        "--set",
        "c1=7.949e4,b1=4662",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0);
    assert_eq!(v["errors"], 0);
    assert_eq!(v["result"]["name"], "L2");
    assert_eq!(v["result"]["positive_real"], true);
    // Text results become one string.
    let (code, v) = doc(&["explain", "E0751"]);
    assert_eq!(code, 0);
    assert!(v["result"]
        .as_str()
        .is_some_and(|t| t.starts_with("E0751: no such item\n")));
    let (code, v) = doc(&["lower", "stdlib/layouts.lgn", "L2", "--set", "c1=1,b1=1"]);
    assert_eq!(code, 0);
    assert!(v["result"]
        .as_str()
        .is_some_and(|t| t.starts_with("state space of `L2`")));
    let (code, v) = doc(&["fmt", "--check", "examples/op_doe.lgn"]);
    assert_eq!(code, 0, "{v}");
    // A run-time error is a diagnostic too.
    let (code, v) = doc(&["sim", "examples/op_doe.lgn", "--set", "F1=1"]);
    assert_eq!(code, 2);
    assert_eq!(v["diagnostics"][0]["code"], "E0753");
    assert_eq!(v["diagnostics"][0]["spans"][0]["file_name"], "<set>");
    let (code, v) = doc(&["admittance", "stdlib/layouts.lgn", "L2"]);
    assert_eq!(code, 1);
    assert_eq!(v["diagnostics"][0]["code"], "E0755");
}

#[test]
fn every_new_code_is_explained() {
    for code in [
        "E0750", "E0751", "E0752", "E0753", "E0754", "E0755", "E0756", "E0757", "E0758", "E0759",
        "E0760", "E0761", "E0762", "E0763", "E0764", "E0765", "E0766", "E0767", "E0768", "E0769",
        "W0750", "W0751",
    ] {
        let (status, out, err) = lgnc(&["explain", code]);
        assert_eq!(status, 0, "{code}: {err}");
        assert!(out.starts_with(&format!("{code}: ")), "{out}");
    }
}

#[test]
fn the_driver_and_lib_import_nothing_from_cli() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = vec![root.join("src/lib.rs")];
    for e in std::fs::read_dir(root.join("src/driver")).expect("src/driver") {
        files.push(e.expect("entry").path());
    }
    for f in files {
        let text = std::fs::read_to_string(&f).expect("readable");
        for (n, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            assert!(
                !code.contains("cli::") && !code.contains("crate::cli"),
                "{}:{}: {line}",
                f.display(),
                n + 1
            );
        }
    }
}

/// Command lines whose stderr is pinned in `tests/driver/<name>.stderr`
/// (`LGNC_BLESS=1` rewrites them), as `tests/ui` pins `lgnc check`.
const SNAPSHOTS: &[(&str, &[&str])] = &[
    (
        "admittance_misspelt_item",
        &["admittance", "stdlib/layouts.lgn", "L2opt"],
    ),
    (
        "admittance_wrong_kind",
        &["admittance", "examples/op_doe.lgn", "op_doe"],
    ),
    (
        "admittance_unknown_parameter",
        &["admittance", "stdlib/layouts.lgn", "L2", "--set", "b2=4kg"],
    ),
    (
        "admittance_wrong_dimension",
        &["admittance", "stdlib/layouts.lgn", "L2", "--set", "c1=4kg"],
    ),
    (
        "admittance_unbound_parameter",
        &["admittance", "stdlib/layouts.lgn", "L6_2"],
    ),
    ("sim_missing_file", &["sim", "no/such/file.lgn"]),
    (
        "sim_misspelt_case",
        &["sim", "tests/driver/sim_case.lgn", "--case", "case44"],
    ),
    (
        "sim_case_unknown_config",
        &["sim", "tests/driver/sim_case.lgn", "--case", "heavy"],
    ),
    (
        "sim_case_not_a_landing",
        &["sim", "tests/driver/sim_case.lgn", "--case", "base"],
    ),
    (
        "sim_modal_airframe_by_component",
        &["sim", "tests/sim/flexible.lgn", "--flexibility", "wings"],
    ),
    (
        "sim_tolerance_out_of_range",
        &["sim", "tests/sim/rigid.lgn", "--tolerance", "nan"],
    ),
    (
        "sim_duration_zero",
        &["sim", "tests/sim/rigid.lgn", "--duration", "0s"],
    ),
    (
        "sim_unknown_design_variable",
        &["sim", "examples/op_doe.lgn", "--set", "C1=3e4"],
    ),
    (
        "sim_several_studies",
        &["sim", "examples/thesis/op_doe.lgn"],
    ),
    (
        "lower_nonlinear_series",
        &["lower", "tests/driver/series_oleo.lgn", "S"],
    ),
    ("explain_unknown_code", &["explain", "E0751x"]),
];

#[test]
fn cli_diagnostics_match_their_snapshots() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/driver");
    let bless = std::env::var_os("LGNC_BLESS").is_some();
    let mut failures = Vec::new();
    for (name, args) in SNAPSHOTS {
        let (code, _, err) = lgnc(args);
        let got = format!("exit {code}\n{err}");
        let path = dir.join(format!("{name}.stderr"));
        if bless {
            std::fs::write(&path, &got).expect("writable");
            continue;
        }
        let want = std::fs::read_to_string(&path).unwrap_or_default();
        if want != got {
            failures.push(format!("{name}:\n--- expected\n{want}--- got\n{got}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn a_design_point_with_an_active_strut_is_refused_at_the_strut() {
    // W0700 at check time: c2 − c1x can turn negative in the box. A `--set`
    // point where it does is refused before simulating, at the override.
    let file = "tests/ui/elaborate/elaborate_vary_maybe_negative.lgn";
    let (code, _, err) = lgnc(&["check", file]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("W0700"), "{err}");
    let (code, _, err) = lgnc(&[
        "sim",
        file,
        "--set",
        "c2=1e4,c1x=2e4",
        "--flexibility",
        "rigid",
    ]);
    assert_eq!(code, 1, "{err}");
    for w in [
        "E0203",
        "not passive at this design point",
        "damper",
        "-10000",
        "c1x = 20000",
    ] {
        assert!(err.contains(w), "`{w}` not in {err}");
    }
}

#[test]
fn an_item_that_uses_an_item_with_errors_is_invalid_too() {
    // `Outer` instances `Inner` (defined after it), whose body has an error:
    // `Outer` is marked invalid so that no stage meets an id without a
    // definition; the study that uses it through a gear is invalid too.
    let src = "network Outer = Inner() -- spring(1);\n\
               network Inner = damper(nope);\n";
    let c = lgnc::compile_text("t.lgn", src.to_string(), None);
    assert!(c.has_errors());
    for name in ["Outer", "Inner"] {
        let id = c.model.find(name).expect("defined");
        assert!(
            matches!(c.model.item(id).def, lgnc::model::ItemDef::Invalid(_)),
            "{name} should be invalid"
        );
        assert!(c.model.find_def::<lgnc::model::NetworkDef>(name).is_none());
    }
}
