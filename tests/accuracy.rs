//! The simulator's accuracy against committed references, so that a faster
//! integrator (issue 18) stays the same answer.
//!
//! `tests/golden/accuracy/references.json` holds, for each case, the
//! metrics of the solver as it was before the speed work at tolerance 1e-7
//! (`reference`) and at the run's tolerance 1e-3 (`baseline`), the
//! baseline's relative energy residual, and the slope of error against
//! tolerance over 1e-4 … 1e-6. Today's build must meet, per metric,
//!
//!   |new − ref| ≤ max(1.5 |baseline − ref|, 1e-3 |ref|, floor)
//!
//! with absolute floors (force 10 N, stroke 1e-5 m, acceleration 1e-3 g,
//! jerk 0.1 g/s, PSD 1e-5 g²/Hz, energy 1 J, DRI, efficiency and cost 1e-4),
//! an energy residual ≤ max(2 × 1e-3, 1.5 × the baseline's), and a
//! convergence slope within 0.3 of the reference's.
//!
//! `LGNC_ACCURACY_BLESS=1` rewrites the file from this build. Do that only to
//! add a case, and only with a build whose solver is the one the file
//! describes: blessing after a solver change would make the test compare
//! the new solver with itself.

mod common;

use std::collections::BTreeMap;

use serde_json::{json, Value};

const DATA: &str = "tests/golden/accuracy/references.json";
const TOLERANCE: f64 = 1e-3;
const CONVERGENCE: [f64; 3] = [1e-4, 1e-5, 1e-6];

/// One landing: `lgnc sim` arguments (without `--tolerance`).
struct Case {
    name: &'static str,
    args: &'static [&'static str],
}

const CASES: &[Case] = &[
    Case {
        name: "a220_full",
        args: &["examples/tail_down_op.lgn", "--flexibility", "full"],
    },
    Case {
        name: "a220_wings",
        args: &["examples/tail_down_op.lgn", "--flexibility", "wings"],
    },
    Case {
        name: "a220_rigid",
        args: &["examples/tail_down_op.lgn", "--flexibility", "rigid"],
    },
    Case {
        name: "three_mode",
        args: &["tests/sim/flexible.lgn"],
    },
    Case {
        name: "L1_bottoming",
        args: &["examples/a220_layouts.lgn", "--study", "tail_down_L1"],
    },
    Case {
        name: "L6_2_preloaded",
        args: &[
            "examples/a220_layouts.lgn",
            "--study",
            "tail_down_L6_2_preloaded",
        ],
    },
];

/// The case whose convergence slope is pinned, and the metrics fitted.
const SLOPE_CASE: &str = "a220_full";
const SLOPE_METRICS: [&str; 3] = ["peak_force", "max_stroke", "dri"];

/// The OP DOE points: a 7 × 7 grid at 1e-3 and its twin at 1e-7.
const DOE: &str = "tests/accuracy/op_doe49.lgn";

fn number(v: &Value) -> Option<f64> {
    v.as_f64().filter(|x| x.is_finite())
}

/// The compared metrics of `lgnc sim`'s JSON metrics object, by name.
fn metrics(m: &Value) -> BTreeMap<String, f64> {
    let mut out = BTreeMap::new();
    for k in [
        "peak_force",
        "max_stroke",
        "stroke_efficiency",
        "dri",
        "peak_seat_accel_g",
        "peak_lumbar_accel_g",
        "bl_psd_g2_per_hz",
        "avg_jerk_g_per_s",
        "peak_strain_energy",
        "cost",
    ] {
        if let Some(x) = number(&m[k]) {
            out.insert(k.to_string(), x);
        }
    }
    if let Some(gears) = m["peak_force_per_gear"].as_object() {
        for (g, v) in gears {
            if let Some(x) = number(v) {
                out.insert(format!("peak_force.{g}"), x);
            }
        }
    }
    for s in m["stations"].as_array().into_iter().flatten() {
        let name = s["name"].as_str().unwrap_or("?");
        for k in [
            "dri",
            "peak_seat_accel_g",
            "peak_lumbar_accel_g",
            "bl_psd_g2_per_hz",
            "avg_jerk_g_per_s",
        ] {
            if let Some(x) = number(&s[k]) {
                out.insert(format!("{name}.{k}"), x);
            }
        }
    }
    out
}

/// The absolute floor of a metric, by its name.
fn floor(name: &str) -> f64 {
    let last = name.rsplit('.').next().unwrap_or(name);
    if name.starts_with("peak_force") {
        10.0
    } else if last == "max_stroke" {
        1e-5
    } else if last.ends_with("accel_g") {
        1e-3
    } else if last.ends_with("jerk_g_per_s") {
        0.1
    } else if last.ends_with("g2_per_hz") {
        1e-5
    } else if last == "peak_strain_energy" {
        1.0
    } else {
        1e-4
    }
}

/// `lgnc sim … --tolerance tol --format json`: its metrics object.
fn sim(args: &[&str], tol: f64) -> Value {
    let t = format!("{tol:e}");
    let mut a = vec!["sim"];
    a.extend_from_slice(args);
    a.extend(["--tolerance", &t, "--format", "json"]);
    let (code, out, err) = common::lgnc(&a);
    assert_eq!(code, 0, "{a:?}: {err}");
    let doc: Value = serde_json::from_str(&out).unwrap_or_else(|e| panic!("{a:?}: {e}"));
    match doc.get("metrics") {
        Some(m) => m.clone(),
        None => doc,
    }
}

/// The metrics of every point of a sweep study, in grid order.
fn sweep(study: &str) -> Vec<Value> {
    let (code, out, err) =
        common::lgnc(&["sweep", DOE, "--study", study, "--format", "json", "-q"]);
    assert_eq!(code, 0, "{study}: {err}");
    let doc: Value = serde_json::from_str(&out).expect("sweep JSON");
    doc["studies"][0]["points"]
        .as_array()
        .expect("points")
        .iter()
        .map(|p| p["metrics"].clone())
        .collect()
}

fn residual(m: &Value) -> f64 {
    number(&m["energy"]["relative_residual"]).unwrap_or(f64::NAN)
}

/// Least-squares slope of log10 error against log10 tolerance.
fn slope(errors: &[f64]) -> f64 {
    let xs: Vec<f64> = CONVERGENCE.iter().map(|t| t.log10()).collect();
    let ys: Vec<f64> = errors.iter().map(|e| e.max(1e-300).log10()).collect();
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx) * (x - mx)).sum();
    sxy / sxx
}

fn entry(reference: &Value, baseline: &Value) -> Value {
    json!({
        "reference": metrics(reference),
        "baseline": metrics(baseline),
        "baseline_residual": residual(baseline),
    })
}

fn bless() {
    let mut cases = serde_json::Map::new();
    for c in CASES {
        cases.insert(
            c.name.to_string(),
            entry(&sim(c.args, 1e-7), &sim(c.args, TOLERANCE)),
        );
    }
    for (i, (r, b)) in sweep("op_doe49_ref")
        .iter()
        .zip(sweep("op_doe49"))
        .enumerate()
    {
        cases.insert(format!("op_doe49.{i:02}"), entry(r, &b));
    }
    let case = CASES
        .iter()
        .find(|c| c.name == SLOPE_CASE)
        .expect("slope case");
    let reference = metrics(&sim(case.args, 1e-7));
    let runs: Vec<BTreeMap<String, f64>> = CONVERGENCE
        .iter()
        .map(|&t| metrics(&sim(case.args, t)))
        .collect();
    let mut slopes = serde_json::Map::new();
    for m in SLOPE_METRICS {
        let errors: Vec<f64> = runs.iter().map(|r| (r[m] - reference[m]).abs()).collect();
        slopes.insert(
            m.to_string(),
            json!({"errors": errors, "slope": slope(&errors)}),
        );
    }
    let doc = json!({
        "about": "lgnc's simulator before issue 18's speed work: `reference` at tolerance 1e-7, \
                  `baseline` at 1e-3 (tests/accuracy.rs)",
        "build": common::lgnc(&["--version"]).1.trim(),
        "cases": cases,
        "convergence": { "case": SLOPE_CASE, "tolerances": CONVERGENCE, "metrics": slopes },
    });
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(DATA);
    std::fs::create_dir_all(path.parent().expect("dir")).expect("mkdir");
    let text = serde_json::to_string_pretty(&doc).expect("json") + "\n";
    std::fs::write(&path, text).expect("write references");
    eprintln!("blessed {DATA}");
}

fn data() -> Value {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(DATA);
    let text = std::fs::read_to_string(&path).expect("the accuracy references");
    serde_json::from_str(&text).expect("references JSON")
}

/// Every metric of `new` within the rule against the case's entry.
fn check(name: &str, e: &Value, new: &Value, problems: &mut Vec<String>) {
    let m = metrics(new);
    let refs = e["reference"].as_object().expect("reference");
    for (k, r) in refs {
        let r = number(r).expect("a number");
        let b = number(&e["baseline"][k]).unwrap_or(r);
        let Some(&x) = m.get(k) else {
            problems.push(format!("{name}: {k} is missing"));
            continue;
        };
        let allowed = (1.5 * (b - r).abs()).max(1e-3 * r.abs()).max(floor(k));
        if (x - r).abs() > allowed {
            problems.push(format!(
                "{name}: {k} = {x} against the reference {r}: off by {:.3e} > {allowed:.3e}",
                (x - r).abs()
            ));
        }
    }
    let limit = (2.0 * TOLERANCE).max(1.5 * number(&e["baseline_residual"]).unwrap_or(0.0));
    let res = residual(new);
    if res.is_nan() || res > limit {
        problems.push(format!("{name}: energy residual {res:.3e} > {limit:.3e}"));
    }
}

#[test]
fn landings_stay_within_the_references() {
    if std::env::var_os("LGNC_ACCURACY_BLESS").is_some() {
        bless();
    }
    let d = data();
    let cases = d["cases"].as_object().expect("cases");
    let mut problems = Vec::new();
    for c in CASES {
        let e = cases
            .get(c.name)
            .unwrap_or_else(|| panic!("no reference for {}", c.name));
        check(c.name, e, &sim(c.args, TOLERANCE), &mut problems);
    }
    let doe = sweep("op_doe49");
    assert_eq!(doe.len(), 49);
    for (i, m) in doe.iter().enumerate() {
        let name = format!("op_doe49.{i:02}");
        let e = cases
            .get(&name)
            .unwrap_or_else(|| panic!("no reference for {name}"));
        check(&name, e, m, &mut problems);
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_error_falls_with_the_tolerance_as_before() {
    let d = data();
    let conv = &d["convergence"];
    let case = CASES
        .iter()
        .find(|c| c.name == SLOPE_CASE)
        .expect("slope case");
    let reference = &d["cases"][SLOPE_CASE]["reference"];
    let runs: Vec<BTreeMap<String, f64>> = CONVERGENCE
        .iter()
        .map(|&t| metrics(&sim(case.args, t)))
        .collect();
    for m in SLOPE_METRICS {
        let r = number(&reference[m]).expect("reference");
        let errors: Vec<f64> = runs.iter().map(|x| (x[m] - r).abs()).collect();
        let got = slope(&errors);
        let want = number(&conv["metrics"][m]["slope"]).expect("slope");
        assert!(
            (got - want).abs() <= 0.3,
            "{m}: error ∝ tol^{got:.2} over 1e-4…1e-6, was tol^{want:.2} (errors {errors:?})"
        );
    }
}

/// The thesis study's optima as they were before the speed work.
const OPTIMA: &str = "tests/golden/accuracy/thesis_optima.json";

/// Each committed optimum of the thesis study, evaluated again with today's
/// solver, costs what it cost within 1e-3 relative.
#[test]
fn the_thesis_optima_cost_what_they_cost() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(OPTIMA);
    let text = std::fs::read_to_string(&path).expect("the thesis optima");
    let doc: Value = serde_json::from_str(&text).expect("optima JSON");
    let optima = doc["optima"].as_array().expect("optima");
    assert!(optima.len() >= 10, "{} optima", optima.len());
    let mut problems = Vec::new();
    for o in optima {
        let study = o["study"].as_str().expect("study");
        let sets: Vec<String> = o["parameters"]
            .as_object()
            .expect("parameters")
            .iter()
            .map(|(k, v)| format!("{k}={}", number(v).expect("a value")))
            .collect();
        let sets = sets.join(",");
        let file = o["file"].as_str().expect("file");
        let m = sim(&[file, "--study", study, "--set", &sets], TOLERANCE);
        let (was, now) = (number(&o["cost"]).expect("cost"), number(&m["cost"]));
        match now {
            Some(now) if (now - was).abs() <= 1e-3 * was.abs() => {}
            _ => problems.push(format!("{study}: cost {now:?}, was {was}")),
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
