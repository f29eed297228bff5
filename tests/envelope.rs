//! The landing envelope (`cases = [...]`, `aggregate = ...`): a two-case
//! study's optimum differs from each single-case optimum; its worst-case
//! cost is the largest of the per-case costs at every reported point, and
//! each per-case cost is the single-case study's own, bit for bit; mean and
//! weighted aggregates combine the cases as stated; `lgnc sim` runs every
//! case, `--case` one, and `-o DIR` writes one subdirectory per case.

mod common;

use common::lgnc;
use serde_json::Value;

const FIXTURE: &str = "tests/envelope/two_cases.lgn";

/// `lgnc sweep|opt FIXTURE --study NAME --format json`: the study's report.
fn report(command: &str, study: &str) -> Value {
    let (code, out, err) = lgnc(&[command, FIXTURE, "--study", study, "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let doc: Value = serde_json::from_str(&out).expect("JSON");
    doc["studies"][0].clone()
}

fn c0(p: &Value) -> f64 {
    p["parameters"]["C0"].as_f64().expect("C0")
}

/// The grid point with the least cost.
fn argmin(points: &[Value]) -> f64 {
    let best = points
        .iter()
        .filter(|p| p["cost"].is_f64())
        .min_by(|a, b| {
            a["cost"]
                .as_f64()
                .partial_cmp(&b["cost"].as_f64())
                .expect("ordered")
        })
        .expect("a feasible point");
    c0(best)
}

fn case_costs(p: &Value) -> Vec<(String, f64)> {
    p["cases"]
        .as_array()
        .expect("cases")
        .iter()
        .map(|c| {
            (
                c["case"].as_str().expect("case").to_string(),
                c["cost"].as_f64().expect("cost"),
            )
        })
        .collect()
}

#[test]
fn the_worst_case_optimum_differs_from_each_single_case_optimum() {
    let both = report("sweep", "both");
    let dlw = report("sweep", "dlw");
    let dtow = report("sweep", "dtow");
    let points = both["points"].as_array().expect("points");
    let (p_dlw, p_dtow) = (
        dlw["points"].as_array().expect("present"),
        dtow["points"].as_array().expect("present"),
    );
    assert_eq!(points.len(), 21);
    for (i, p) in points.iter().enumerate() {
        let costs = case_costs(p);
        assert_eq!(costs[0].0, "level_dlw");
        assert_eq!(costs[1].0, "level_dtow");
        // Each case's cost is the single-case study's, bit for bit.
        assert_eq!(
            costs[0].1.to_bits(),
            p_dlw[i]["cost"].as_f64().expect("present").to_bits()
        );
        assert_eq!(
            costs[1].1.to_bits(),
            p_dtow[i]["cost"].as_f64().expect("present").to_bits()
        );
        // The aggregate is their maximum, and the critical case sets it.
        let worst = costs[0].1.max(costs[1].1);
        assert_eq!(
            p["cost"].as_f64().expect("present").to_bits(),
            worst.to_bits(),
            "point {i}"
        );
        let critical = if costs[1].1 > costs[0].1 {
            &costs[1].0
        } else {
            &costs[0].0
        };
        assert_eq!(p["critical"].as_str(), Some(critical.as_str()), "point {i}");
        // The top-level metrics are the critical case's.
        let k = costs
            .iter()
            .position(|c| &c.0 == critical)
            .expect("present");
        assert_eq!(p["metrics"], p["cases"][k]["metrics"]);
    }
    let (a, b, w) = (argmin(p_dlw), argmin(p_dtow), argmin(points));
    assert!(
        w != a && w != b,
        "worst-case optimum C0 = {w}, single-case {a} and {b}"
    );
    assert!(
        b < w && w < a,
        "the envelope's optimum {w} lies between {b} and {a}"
    );
}

#[test]
fn the_searched_worst_case_optimum_is_the_maximum_of_its_cases() {
    let both = report("opt", "both_opt");
    let best = &both["best"];
    let costs = case_costs(best);
    let worst = costs.iter().map(|c| c.1).fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(
        best["cost"].as_f64().expect("present").to_bits(),
        worst.to_bits()
    );
    let critical = costs.iter().find(|c| c.1 == worst).expect("present");
    assert_eq!(best["critical"].as_str(), Some(critical.0.as_str()));
    // The optimum differs from each single-case optimum by more than the
    // search's resolution (mesh tolerance 1e-6 of the 1e5 range: 0.1).
    let x = c0(best);
    for single in ["dlw_opt", "dtow_opt"] {
        let r = report("opt", single);
        let y = c0(&r["best"]);
        assert!((x - y).abs() > 1000.0, "{single}: C0 = {y} against {x}");
        // The single case's optimum is no better at the envelope's point.
        assert!(r["best"]["cost"].as_f64().expect("present") <= worst + 1e-12);
    }
}

#[test]
fn mean_and_weighted_aggregates_combine_the_cases() {
    let sim = |study: &str| -> Value {
        let (code, out, err) = lgnc(&["sim", FIXTURE, "--study", study, "--format", "json"]);
        assert_eq!(code, 0, "{err}");
        serde_json::from_str(&out).expect("JSON")
    };
    let costs = |doc: &Value| -> Vec<f64> {
        doc["cases"]
            .as_array()
            .expect("present")
            .iter()
            .map(|c| c["case_cost"].as_f64().expect("present"))
            .collect()
    };
    let mean = sim("mean_of_two");
    let c = costs(&mean);
    assert_eq!(mean["aggregate"], "mean");
    let want = c[0] / 2.0 + c[1] / 2.0;
    assert!((mean["objective"].as_f64().expect("present") - want).abs() <= 1e-15 * want.abs());
    let weighted = sim("weighted_two");
    let c = costs(&weighted);
    let want = 3.0 * c[0] / 4.0 + c[1] / 4.0;
    assert!((weighted["objective"].as_f64().expect("present") - want).abs() <= 1e-15 * want.abs());
    // The critical case has the largest share: 3/4 of level_dlw's against
    // 1/4 of level_dtow's.
    let critical = if 3.0 * c[0] >= c[1] {
        "level_dlw"
    } else {
        "level_dtow"
    };
    assert_eq!(weighted["critical"], critical);
    assert_eq!(weighted["weights"], serde_json::json!([3.0, 1.0]));
}

#[test]
fn sim_runs_every_case_or_the_one_named_and_writes_a_directory_per_case() {
    let dir = std::env::temp_dir().join(format!("lgnc-envelope-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().expect("present");
    let (code, out, err) = lgnc(&["sim", FIXTURE, "--study", "mean_of_two", "-o", d]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("landing case level_dlw:"), "{out}");
    assert!(out.contains("landing case level_dtow:"), "{out}");
    assert!(out.contains("critical case:"), "{out}");
    for case in ["level_dlw", "level_dtow"] {
        for file in ["timeseries.csv", "metrics.json", "force_stroke.svg"] {
            assert!(dir.join(case).join(file).is_file(), "{case}/{file}");
        }
    }
    let doc: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("metrics.json")).expect("present"))
            .expect("present");
    assert_eq!(doc["cases"].as_array().expect("present").len(), 2);
    // One case of the two, as its own run: the same metrics as in the envelope.
    let (code, out, err) = lgnc(&[
        "sim",
        FIXTURE,
        "--study",
        "mean_of_two",
        "--case",
        "level_dtow",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let one: Value = serde_json::from_str(&out).expect("present");
    assert_eq!(one["case"], "level_dtow");
    assert!(one.get("cases").is_none());
    let envelope = &doc["cases"][1];
    assert_eq!(one["peak_force"], envelope["peak_force"]);
    assert_eq!(one["cost"], envelope["cost"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_reserve_energy_case_only_has_to_be_survived() {
    let dir = std::env::temp_dir().join(format!("lgnc-reserve-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("present");
    let file = dir.join("reserve.lgn");
    std::fs::write(
        &file,
        "use std::a220_300::a220_300;\nuse std::cs25::{level_dlw, reserve_dlw};\nuse std::struts::oleo;\n\
         study s {\n    \
         aircraft = a220_300 with mlg.strut = oleo(F0 = 10805 N, C0 = 80000 N*s^2/m^2, stroke = st);\n    \
         cases = [level_dlw, reserve_dlw];\n    vary st in 0.54 m .. 0.56 m points 2;\n    \
         flexibility = rigid;\n}\n",
    )
    .expect("present");
    let (code, out, err) = lgnc(&["sweep", file.to_str().expect("present"), "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let doc: Value = serde_json::from_str(&out).expect("present");
    let points = doc["studies"][0]["points"].as_array().expect("present");
    for p in points {
        match p["cost"].as_f64() {
            // Feasible: the cost is level_dlw's alone; the reserve case has none.
            Some(cost) => {
                assert_eq!(p["critical"], "level_dlw");
                assert_eq!(p["cases"][0]["cost"].as_f64(), Some(cost));
                assert!(p["cases"][1]["cost"].is_null());
                assert_eq!(p["cases"][1]["reserve_energy"], true);
                let left = p["cases"][1]["metrics"]["reserve_energy"]["stroke_left_m"].as_f64();
                assert!(left.is_some_and(|m| m > 0.0), "{p}");
            }
            // The larger gas volume lets the strut bottom in the reserve
            // descent: the point is infeasible, for that case.
            None => {
                let why = p["infeasible"].as_str().expect("present");
                assert!(why.starts_with("case `reserve_dlw`"), "{why}");
                assert!(why.contains("bottoms"), "{why}");
            }
        }
    }
    assert!(points[0]["cost"].is_f64(), "0.54 m of gas survives");
    assert!(points[1]["cost"].is_null(), "0.56 m of gas bottoms");
    let _ = std::fs::remove_dir_all(&dir);
}
