//! Issue 20, item 5: a network that `lgnc synth` built reads back as its
//! target. Its admittance formed from the element values carries common
//! factors split by rounding into near pole–zero pairs; `lgnc admittance`
//! and the Bode markers show them cancelled within
//! `algebra::DISPLAY_CANCEL_TOL` (1e-3 relative) and say so, while the
//! positive-realness verdict is of the uncancelled function. A distinct
//! pair farther apart than the tolerance is kept.

mod common;
use common::lgnc;

use std::path::PathBuf;

use lgnc::algebra::{pair_distance, C64, DISPLAY_CANCEL_TOL};

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lgnc-readback-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// The Syn1 target of `examples/syn1_target.lgn` and its Bott–Duffin
/// realisation (23 elements) in one file: `Ideal` and `IdealSynth`.
fn target_and_built(tag: &str) -> PathBuf {
    let dir = temp_dir(tag);
    let out = dir.join("built.lgn");
    let (code, _, err) = lgnc(&[
        "synth",
        "examples/syn1_target.lgn",
        "Ideal",
        "--method",
        "bott-duffin",
        "-o",
        out.to_str().expect("utf-8"),
    ]);
    assert_eq!(code, 0, "{err}");
    let target = std::fs::read_to_string("examples/syn1_target.lgn").expect("example");
    let built = std::fs::read_to_string(&out).expect("written");
    let both = dir.join("both.lgn");
    std::fs::write(&both, format!("{target}\n{built}")).expect("writable");
    both
}

fn json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = lgnc(args);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str(&out).expect("JSON")
}

fn roots(doc: &serde_json::Value, key: &str) -> Vec<C64> {
    doc[key]
        .as_array()
        .expect("roots")
        .iter()
        .map(|r| C64::new(r[0].as_f64().expect("re"), r[1].as_f64().expect("im")))
        .collect()
}

/// The largest distance (relative, as [`pair_distance`]) from a root of
/// `a` to the nearest of `b`, with `a` and `b` of the same length.
fn worst_match(a: &[C64], b: &[C64]) -> f64 {
    assert_eq!(a.len(), b.len(), "{a:?} against {b:?}");
    a.iter()
        .map(|x| {
            b.iter()
                .map(|y| pair_distance(*x, *y))
                .fold(f64::INFINITY, f64::min)
        })
        .fold(0.0, f64::max)
}

#[test]
fn a_bott_duffin_network_reads_back_as_its_target() {
    let both = target_and_built("admittance");
    let path = both.to_str().expect("utf-8");
    let target = json(&["admittance", path, "Ideal", "--format", "json"]);
    let built = json(&["admittance", path, "IdealSynth", "--format", "json"]);
    // Degree 19 as formed, 5 once the 14 near pairs are cancelled; the
    // farthest of them (of the fourfold factor) 1.2e-4 apart, inside the
    // tolerance by a factor 8.
    let c = &built["cancelled"];
    assert_eq!(c["pairs"], 14, "{c}");
    assert_eq!(c["exact_degree"], 19, "{c}");
    let far = c["largest_relative_distance"].as_f64().expect("distance");
    assert!(far > 0.0 && far < 0.25 * DISPLAY_CANCEL_TOL, "{far}");
    assert_eq!(target["cancelled"]["pairs"], 0);
    // The same poles and zeros as the target, to 1e-12 relative (measured:
    // 4e-14), and no near pair left.
    for key in ["poles", "zeros"] {
        let w = worst_match(&roots(&built, key), &roots(&target, key));
        assert!(w < 1e-12, "{key}: {w:e}");
    }
    let (p, z) = (roots(&built, "poles"), roots(&built, "zeros"));
    let closest = p
        .iter()
        .flat_map(|x| z.iter().map(move |y| pair_distance(*x, *y)))
        .fold(f64::INFINITY, f64::min);
    assert!(closest > 0.1, "{closest}");
    // The verdict is of the uncancelled function: positive-real, as the
    // construction guarantees.
    assert_eq!(built["positive_real"], true, "{}", built["reasons"]);
    let (code, text, err) = lgnc(&["admittance", path, "IdealSynth"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        text.contains("shown with 14 pole–zero pairs cancelled (within 1e-3 relative"),
        "{text}"
    );
    assert!(text.contains("uncancelled function of degree 19"), "{text}");
}

#[test]
fn bode_markers_of_the_built_network_are_the_targets() {
    let both = target_and_built("bode");
    let doc = json(&[
        "bode",
        both.to_str().expect("utf-8"),
        "Ideal",
        "IdealSynth",
        "--format",
        "json",
    ]);
    let hz = |k: usize, key: &str| -> Vec<f64> {
        doc["series"][k][key]
            .as_array()
            .expect("frequencies")
            .iter()
            .map(|v| v.as_f64().expect("finite"))
            .collect()
    };
    for key in ["poles_hz", "zeros_hz"] {
        let (a, b) = (hz(0, key), hz(1, key));
        assert_eq!(a.len(), b.len(), "{key}: {a:?} against {b:?}");
        for (x, y) in a.iter().zip(&b) {
            assert!(
                (x - y).abs() <= 1e-12 * x.max(1.0),
                "{key}: {x} against {y}"
            );
        }
    }
    // The curves agree to 1e-9 dB (from the network's nodal analysis).
    let mag = |k: usize| -> Vec<f64> {
        doc["series"][k]["magnitude_db"]
            .as_array()
            .expect("values")
            .iter()
            .map(|v| v.as_f64().expect("finite"))
            .collect()
    };
    let worst = mag(0)
        .iter()
        .zip(mag(1))
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "{worst}");
}

#[test]
fn a_distinct_close_pair_is_kept() {
    // Zero −100.5 against pole −100: 5e-3 apart relative, five times the
    // tolerance; both are shown, the rational as written.
    let doc = json(&[
        "admittance",
        "--expr",
        "(s + 100.5)/(s + 100)",
        "--format",
        "json",
    ]);
    assert_eq!(doc["cancelled"]["pairs"], 0);
    assert_eq!(roots(&doc, "poles"), vec![C64::new(-100.0, 0.0)]);
    assert_eq!(roots(&doc, "zeros"), vec![C64::new(-100.5, 0.0)]);
    assert_eq!(doc["numerator"], serde_json::json!([100.5, 1.0]));
}

#[test]
fn a_pair_within_the_tolerance_is_cancelled_and_reported() {
    // 1e-4 apart: cancelled for display, the verdict still of the whole.
    let doc = json(&[
        "admittance",
        "--expr",
        "(s + 100.01)/(s + 100) * (s + 1)/(s + 2)",
        "--format",
        "json",
    ]);
    let c = &doc["cancelled"];
    assert_eq!(c["pairs"], 1, "{c}");
    assert_eq!(c["exact_degree"], 2, "{c}");
    let d = c["largest_relative_distance"].as_f64().expect("distance");
    assert!((d - 0.01 / 100.01).abs() < 1e-12, "{d}");
    assert_eq!(roots(&doc, "poles"), vec![C64::new(-2.0, 0.0)]);
    assert_eq!(roots(&doc, "zeros"), vec![C64::new(-1.0, 0.0)]);
    assert_eq!(doc["positive_real"], true);
}

/// Before `Rational::cancel` matched pairs in the plane of the roots it
/// deflated the degree-19 admittance by split factors, and `lower` made a
/// 17-state space with poles at +29.8 ± 8.5j: a landing on the built network
/// diverged. Now it lowers to the target's five states, all stable, and the
/// landing (A220 Case 4, rigid) ends with a finite, small energy residual.
#[test]
fn a_bott_duffin_network_lowers_to_its_targets_states_and_lands() {
    let both = target_and_built("lower");
    let path = both.to_str().expect("utf-8");
    let ss = json(&["lower", path, "IdealSynth", "--format", "json"]);
    let a = ss["a"].as_array().expect("a");
    assert_eq!(a.len(), 5, "{ss}");
    // The block-diagonal A: each 1×1 or 2×2 block's real part on its diagonal.
    for (i, row) in a.iter().enumerate() {
        let re = row[i].as_f64().expect("number");
        assert!(re <= 1e-9, "state {i}: Re = {re}");
    }
    let study = both.with_file_name("study.lgn");
    let models = std::fs::read_to_string(&both).expect("written");
    std::fs::write(
        &study,
        format!(
            "use std::a220_300::a220_300;\nuse std::cases::case4;\n{models}\n\
             study bd {{\n  aircraft = a220_300 with mlg.strut = IdealSynth;\n  \
             case = case4;\n  method = simulate;\n  flexibility = rigid;\n}}\n"
        ),
    )
    .expect("writable");
    let run = json(&["sim", study.to_str().expect("utf-8"), "--format", "json"]);
    let cost = run["cost"].as_f64().expect("cost");
    let residual = run["energy"]["relative_residual"]
        .as_f64()
        .expect("residual");
    assert!(cost.is_finite() && cost > 0.0, "{cost}");
    // The run's tolerance is 1e-3; its residual 2.2e-3 of the sink energy.
    assert!(residual.abs() < 1e-2, "{residual}");
    for gear in run["gears"].as_array().expect("gears") {
        let stroke = gear["max_stroke_m"].as_f64().expect("stroke");
        assert!((0.0..0.6).contains(&stroke), "{gear}");
    }
}
