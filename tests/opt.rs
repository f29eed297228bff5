//! `lgnc opt` and `lgnc sweep` over real (short, rigid) simulations:
//! determinism across thread counts, tables, CSV and contour plots, usage
//! errors (shards and `lgnc merge`: `tests/shards.rs`).

mod common;

use common::lgnc;
use serde_json::Value;

const FILE: &str = "tests/opt/rigid_studies.lgn";

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("lgnc-opt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir.join(name)
}

fn json(args: &[&str]) -> Value {
    let (code, out, err) = lgnc(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    serde_json::from_str(&out).unwrap_or_else(|e| panic!("{args:?}: {e}\n{out}"))
}

#[test]
fn a_sweep_covers_its_grid_and_marks_the_point_order() {
    let doc = json(&[
        "sweep", FILE, "--study", "op_grid", "--format", "json", "-q",
    ]);
    let s = &doc["studies"][0];
    assert_eq!(s["name"], "op_grid");
    assert_eq!(s["shape"], serde_json::json!([3, 3]));
    let points = s["points"].as_array().expect("points");
    assert_eq!(points.len(), 9);
    // The last variable varies fastest, both in SI.
    assert_eq!(points[0]["parameters"]["F0"], 8000.0);
    assert_eq!(points[1]["parameters"]["C0"], 27500.0);
    assert_eq!(points[8]["parameters"]["F0"], 16000.0);
    for p in points {
        let cost = p["cost"].as_f64().expect("a feasible cost");
        let m = &p["metrics"];
        let want = m["peak_force"].as_f64().expect("peak force") / 58740.0
            - 2.0 * m["stroke_efficiency"].as_f64().expect("efficiency");
        assert!(
            (cost - want).abs() < 1e-12 * want.abs().max(1.0),
            "{cost} vs {want}"
        );
    }
    // More damping, less stroke at the same F0 (physics, not a snapshot).
    let stroke = |i: usize| {
        points[i]["metrics"]["max_stroke"]
            .as_f64()
            .unwrap_or(f64::NAN)
    };
    assert!(
        stroke(2) < stroke(0),
        "C0 40000 vs 15000: {} vs {}",
        stroke(2),
        stroke(0)
    );
}

#[test]
fn results_do_not_depend_on_the_number_of_threads() {
    let one = json(&[
        "opt", FILE, "--study", "op_multi", "--format", "json", "-j", "1", "-q",
    ]);
    let two = json(&[
        "opt", FILE, "--study", "op_multi", "--format", "json", "-j", "2", "-q",
    ]);
    assert_eq!(one, two);
    let s = &one["studies"][0];
    assert!(s["evaluations"].as_u64().is_some_and(|n| n >= 2));
    assert_eq!(s["starts"].as_array().map(Vec::len), Some(2));
    assert!(s["best"]["cost"].as_f64().is_some());
    assert!(s["history"].as_array().is_some_and(|h| !h.is_empty()));
}

#[test]
fn a_pattern_search_improves_on_its_start_and_reports_its_stop() {
    let doc = json(&["opt", FILE, "--study", "op_c0", "--format", "json", "-q"]);
    let s = &doc["studies"][0];
    let history = s["history"].as_array().expect("history");
    let start = history[0]["cost"].as_f64().expect("start cost");
    let best = s["best"]["cost"].as_f64().expect("best cost");
    assert!(best <= start, "{best} > {start}");
    assert_eq!(history[0]["parameters"]["C0"], 25294.0, "starts at `start`");
    assert_eq!(s["stop"], "iteration limit reached");
    assert!(s["best"]["metrics"]["peak_force"].as_f64().is_some());
}

#[test]
fn sweeps_write_tables_csv_and_contour_plots() {
    let svg = temp("grid.svg");
    let csv = temp("grid.csv");
    let (code, out, err) = lgnc(&[
        "sweep",
        FILE,
        "--study",
        "op_grid",
        "--plot",
        &svg.display().to_string(),
        "--csv",
        &csv.display().to_string(),
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("| F0 [N] | C0 [N*s^2/m^2] | cost |"), "{out}");
    assert_eq!(
        out.lines()
            .filter(|l| l.starts_with("| 8000")
                || l.starts_with("| 12000")
                || l.starts_with("| 16000"))
            .count(),
        9
    );
    let svg = std::fs::read_to_string(&svg).expect("svg");
    assert!(svg.starts_with("<svg") && svg.contains("stroke efficiency"));
    let csv = std::fs::read_to_string(&csv).expect("csv");
    assert_eq!(csv.lines().count(), 10, "header and nine points");
    assert!(csv.starts_with("study,F0,C0,cost,"));
}

#[test]
fn usage_errors_are_reported() {
    let (code, _, err) = lgnc(&["opt", FILE, "--study", "nope", "-q"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("no study named `nope`") && err.contains("op_grid"),
        "{err}"
    );
    let (code, _, err) = lgnc(&["sweep", FILE, "--study", "op_c0", "-q"]);
    assert_eq!(code, 2);
    assert!(err.contains("points"), "{err}");
    let (code, _, err) = lgnc(&["sweep", FILE, "--shard", "3/2", "-q"]);
    assert_eq!(code, 2, "{err}");
    let (code, _, err) = lgnc(&["opt", "examples/layouts.lgn", "-q"]);
    assert_eq!(code, 2);
    assert!(err.contains("no study to run"), "{err}");
}

#[test]
fn the_report_sets_lgnc_beside_the_thesis_and_checks_its_claims() {
    // The same path as `lgnc report examples/thesis` on quick stand-in studies.
    let md = temp("report/thesis-reproduction.md");
    let o = md.display().to_string();
    let (code, _, err) = lgnc(&[
        "report",
        "tests/opt/thesis_quick",
        "--thesis",
        "examples/thesis/thesis-tables.toml",
        "-o",
        &o,
        "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&md).expect("report");
    for heading in ["Table 6.1", "Table 6.2", "Table 6.3", "Table 6.4", "claims"] {
        assert!(text.contains(heading), "{heading} missing:\n{text}");
    }
    // The thesis's OP row beside lgnc's (read from the shipped tables).
    assert!(
        text.contains("| thesis (Table 6.2) | 10805.0000 | 25294.0000 | 7.9270 |"),
        "{text}"
    );
    let svg = md.parent().expect("dir").join("figures/fig-5-1-op-doe.svg");
    assert!(std::fs::read_to_string(svg).is_ok_and(|s| s.contains("<svg")));
    // Figure 5.5 draws the layouts the study files import (here L2, at the
    // thesis's values; lgnc's own L2 optimum bottoms on the rigid fixture).
    let bode = md
        .parent()
        .expect("dir")
        .join("figures/fig-5-5-candidates.svg");
    let bode = std::fs::read_to_string(bode).expect("Figure 5.5");
    assert!(
        bode.contains("<svg") && bode.contains("L2 thesis"),
        "{bode}"
    );
    assert!(text.contains("figures/fig-5-5-candidates.svg"), "{text}");
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(md.with_extension("json")).expect("json"))
            .expect("valid json");
    let studies = json["studies"].as_array().expect("studies");
    assert_eq!(studies.len(), 3);
    // Each study's best with its metrics; the histories stay out of the file.
    for s in studies {
        assert!(s["history"].as_array().is_none_or(Vec::is_empty), "{s}");
        assert!(s["evaluations"].as_u64().is_some_and(|n| n > 0), "{s}");
        if let Some(b) = s["best"].as_object() {
            assert!(b["cost"].is_f64() && b["metrics"]["dri"].is_f64(), "{s}");
        }
    }
    // Every claim gets a verdict line.
    assert_eq!(text.matches("\n- ").count(), 9, "{text}");
}

/// The whole thesis study (`lgnc report examples/thesis`, minutes on two
/// cores): every table and figure is written, every claim of Chapters 5–6
/// gets a verdict from lgnc's own results, and the OP searches land where
/// `docs/thesis-reproduction.md` says. Run with `cargo test --release --test
/// opt -- --ignored`.
#[test]
#[ignore = "the full thesis study takes minutes"]
fn the_full_thesis_study_reproduces_its_report() {
    let md = temp("full/thesis-reproduction.md");
    let o = md.display().to_string();
    let (code, _, err) = lgnc(&["report", "examples/thesis", "-o", &o, "-q"]);
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(&md).expect("report");
    let figures = md.parent().expect("dir").join("figures");
    for f in [
        "fig-4-1-mlg-force.svg",
        "fig-4-2-cockpit.svg",
        "fig-4-3-frf.svg",
        "fig-5-1-op-doe.svg",
        "fig-5-5-candidates.svg",
        "fig-6-1-syn1.svg",
    ] {
        let svg = std::fs::read_to_string(figures.join(f)).unwrap_or_default();
        assert!(svg.contains("<svg"), "{f} missing");
    }
    // Nine claims of Chapters 5–6, then those of Chapter 4.
    let ch4 = text.matches("\n- Chapter 4: ").count();
    assert!(ch4 >= 9, "{text}");
    assert_eq!(text.matches("\n- ").count(), 9 + ch4, "{text}");
    let json: Value =
        serde_json::from_str(&std::fs::read_to_string(md.with_extension("json")).expect("json"))
            .expect("valid json");
    let study = |name: &str| {
        json["studies"]
            .as_array()
            .expect("studies")
            .iter()
            .find(|s| s["name"] == name)
            .unwrap_or_else(|| panic!("{name} ran"))
            .clone()
    };
    // Under lgnc's physics the OP optimum sits on the thesis's C0 bound
    // (docs/validation.md); the widened study finds a lower cost.
    let narrow = &study("op_doe")["best"];
    let wide = &study("op_wide")["best"];
    let c0 = narrow["parameters"]["C0"].as_f64().expect("C0");
    assert!((c0 - 50_000.0).abs() < 1.0, "{narrow}");
    assert!(
        wide["cost"].as_f64() < narrow["cost"].as_f64(),
        "{wide} vs {narrow}"
    );
    // From Table 5.1's starts (which bottom in lgnc) the phase one of
    // docs/optimiser.md reaches a feasible optimum for all layouts but L2.
    let cost = |s: &Value| s["best"]["cost"].as_f64();
    let op = cost(&study("op_doe")).expect("OP cost");
    for l in ["L1", "L3", "L4", "L5", "L6", "L6_2", "L7"] {
        let best = ["nm", "gps"]
            .iter()
            .filter_map(|a| cost(&study(&format!("{l}_{a}"))))
            .reduce(f64::min);
        // In lgnc every feasible candidate beats OP's thesis-bounded optimum.
        assert!(best.is_some_and(|c| c < op), "{l}: {best:?} vs OP {op}");
    }
    let syn1 = cost(&study("syn1")).expect("Syn1 feasible");
    assert!(syn1 < op, "Syn1 {syn1} vs OP {op}");
}

/// Every number in `v` is finite, and no key naming lgnc's side is null.
fn all_finite(path: &str, v: &Value) {
    match v {
        Value::Number(n) => assert!(n.as_f64().is_some_and(f64::is_finite), "{path}: {n}"),
        Value::Array(a) => a
            .iter()
            .enumerate()
            .for_each(|(i, x)| all_finite(&format!("{path}[{i}]"), x)),
        Value::Object(m) => {
            for (k, x) in m {
                let lgnc_side =
                    k.starts_with("lgnc") || k.starts_with("max_") || k.starts_with("peak");
                assert!(!(lgnc_side && x.is_null()), "{path}.{k} is null");
                all_finite(&format!("{path}.{k}"), x);
            }
        }
        _ => {}
    }
}

#[test]
fn the_committed_report_covers_chapters_3_and_4() {
    // `docs/thesis-reproduction.json` as `lgnc report` wrote it (the golden
    // referee reruns it): Chapter 4's numbers are all there and finite, and
    // Table 4.3 (a) is Eq. 4.1 at the thesis's printed inputs, which do not
    // give its printed accelerations.
    let json: Value = serde_json::from_str(
        &std::fs::read_to_string("docs/thesis-reproduction.json").expect("committed report"),
    )
    .expect("valid json");
    let ch = &json["chapters_3_4"];
    for key in [
        "table_3_11",
        "mass_properties_mlm",
        "table_4_1",
        "table_4_2",
        "table_4_3",
        "figure_4_3",
        "claims",
    ] {
        assert!(!ch[key].is_null(), "chapters_3_4.{key} missing");
    }
    for key in [
        "mass_properties_mlm",
        "table_4_1",
        "table_4_2",
        "table_4_3",
        "figure_4_3",
    ] {
        all_finite(key, &ch[key]);
    }
    assert_eq!(ch["table_4_1"].as_array().map(Vec::len), Some(4));
    let t: toml::Value = std::fs::read_to_string("tests/reference/thesis-tables.toml")
        .expect("the thesis's tables")
        .parse()
        .expect("toml");
    let num = |v: &toml::Value| {
        v.as_float()
            .or_else(|| v.as_integer().map(|i| i as f64))
            .expect("a number")
    };
    let t43 = &t["table_4_3"];
    let inp = &t43["inputs"];
    let (f, m, xcg, xf, iyy) = (
        num(&inp["F_N"]),
        num(&inp["m_kg"]),
        num(&inp["xCG_m"]),
        num(&inp["xf_m"]),
        num(&inp["Iyy_kg_m2"]),
    );
    let rows = t43["rows"].as_array().expect("rows");
    let stations = ch["table_4_3"]["stations"].as_array().expect("stations");
    assert_eq!(stations.len(), rows.len());
    let mut off = 0.0f64;
    for (row, st) in rows.iter().zip(stations) {
        let x = num(&row["x"]);
        let a = f * (1.0 / m + (xcg - xf) * (xcg - x) / iyy);
        let got = st["thesis_inputs_m_s2"].as_f64().expect("(a)");
        assert!((got - a).abs() < 1e-9 * a.abs(), "{st}: {got} vs {a}");
        assert_eq!(st["printed_m_s2"].as_f64(), Some(num(&row["acceleration"])));
        off = off.max(((a - num(&row["acceleration"])) / a).abs());
    }
    // The thesis's own inconsistency: several per cent at the cockpit.
    assert!(off > 0.02, "the printed inputs reproduce the table ({off})");
    assert_eq!(ch["table_4_3"]["printed_consistent"], Value::Bool(false));
}

#[test]
fn the_typed_metrics_are_the_json_metrics() {
    // The optimiser reads `Metric::of(&Metrics)`; reports print the JSON.
    // Both come from one landing and must agree on every metric.
    use lgnc::model::Metric;
    let c = lgnc::compile_paths(&["tests/sim/rigid.lgn".into()]);
    assert!(!c.has_errors());
    let (id, _, _) = c
        .model
        .root_defs::<lgnc::model::StudyDef>()
        .next()
        .expect("a study");
    let o = lgnc::sim::SimOptions::default();
    let p = lgnc::sim::prepare(&c.model, id, &o).expect("prepares");
    let r = lgnc::sim::run(&p).expect("lands");
    let typed = lgnc::sim::summary::Metrics::of(&r);
    let json = lgnc::render::sim::metrics_json(&r, &p.case_name);
    for (m, name, _) in Metric::ALL {
        let from_json = json[name].as_f64();
        assert_eq!(m.of(&typed), from_json, "{name}");
    }
    assert!(typed.cost.is_some_and(f64::is_finite) && typed.dri.is_some());
}

/// Tables for people: units on every column, counts in the singular where
/// they are one, a best point on a bound warned about, numbers without
/// float noise, and a study the command skips named.
#[test]
fn tables_have_units_counts_and_bound_warnings() {
    let (code, out, err) = lgnc(&["opt", FILE, "--study", "op_grid", "-q"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("9 evaluations, 1 iteration:"), "{out}");
    for w in [
        "`F0` = 16000 is on its upper bound",
        "`C0` = 40000 is on its upper bound",
    ] {
        assert!(out.contains(w), "{w}: {out}");
    }
    for head in [
        "| peak force [kN] |",
        "| max stroke [mm] |",
        "| η_s |",
        "| DRI |",
    ] {
        assert!(out.contains(head), "{head}: {out}");
    }
    assert!(out.contains("| F0 | 16000 N |"), "{out}");
    // The JSON says the same: each variable on its bound, with its value.
    let (code, out, err) = lgnc(&["opt", FILE, "--study", "op_grid", "-q", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let doc: serde_json::Value = serde_json::from_str(&out).expect("json");
    let bounds = &doc["studies"][0]["on_bounds"];
    let want = [("F0", 16000.0), ("C0", 40000.0)];
    assert_eq!(
        bounds.as_array().map(Vec::len),
        Some(want.len()),
        "{bounds}"
    );
    for (b, (name, value)) in bounds.as_array().into_iter().flatten().zip(want) {
        assert_eq!(b["variable"], name, "{b}");
        assert_eq!(b["bound"], "upper", "{b}");
        assert_eq!(b["value"].as_f64(), Some(value), "{b}");
    }
    let (code, out, err) = lgnc(&["sweep", FILE, "-q"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("| F0 [N] | C0 [N*s^2/m^2] | cost | peak force [kN] | max stroke [mm] |"),
        "{out}"
    );
    assert!(
        err.contains("study `op_c0` is skipped: a sweep needs `vary … points N`"),
        "{err}"
    );
}
