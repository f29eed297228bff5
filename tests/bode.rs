//! `lgnc bode`: magnitude and phase against `Rational::eval_jw`, the single
//! elements' textbook asymptotes, the SVG, CSV and JSON outputs for the
//! converged networks of Table 6.2, and the shape claims of Stachiw (2020)
//! Sections 5.2.3 and 6.2.2 (Figures 5.5 and 6.1).

mod common;
use common::lgnc;

use std::f64::consts::PI;
use std::path::PathBuf;
use std::process::Command;

use lgnc::algebra::Rational;
use lgnc::bode::{self, Bode};

/// The nine converged networks of `examples/layouts.lgn` (Table 6.2 also
/// lists the OP baseline, which is nonlinear and has no admittance).
const LAYOUTS: [&str; 9] = [
    "L1_opt", "L2_opt", "L3_opt", "L4_opt", "L5_opt", "L6_opt", "L6_2_opt", "L7_opt", "Syn1_opt",
];

fn temp_dir(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lgnc-bode-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn temp_file(name: &str, text: &str) -> PathBuf {
    let p = temp_dir("src").join(name);
    std::fs::write(&p, text).expect("writable");
    p
}

/// The admittance of a parameterless network defined in `src`.
fn admittance(src: &str, name: &str) -> Rational {
    let c = lgnc::compile_text("test.lgn", src.to_string(), None);
    assert!(!c.has_errors(), "{:?}", c.diagnostics);
    let id = c.model.find_def(name).expect("defined");
    lgnc::network::network_admittance(&c.model, id, &[]).expect("linear")
}

/// The admittance of a network of `examples/layouts.lgn`.
fn layout(name: &str) -> Rational {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/layouts.lgn");
    let c = lgnc::compile_paths(&[path]);
    assert!(!c.has_errors(), "{:?}", c.diagnostics);
    let id = c.model.find_def(name).expect("defined");
    lgnc::network::network_admittance(&c.model, id, &[]).expect("linear")
}

/// Phase difference modulo 360°, in (−180, 180].
fn wrapped(d: f64) -> f64 {
    let r = d.rem_euclid(360.0);
    if r > 180.0 {
        r - 360.0
    } else {
        r
    }
}

#[test]
fn magnitude_and_phase_are_eval_jw() {
    let q = layout("Syn1_opt");
    let f = bode::log_grid(0.1, 100.0, 50);
    let s = bode::series("Syn1_opt", &q, &f);
    for (i, fi) in f.iter().enumerate() {
        let v = q.eval_jw(2.0 * PI * fi);
        let m = 20.0 * v.norm().log10();
        assert!((s.magnitude_db[i] - m).abs() < 1e-9, "at {fi} Hz");
        let d = wrapped(s.phase_deg[i] - v.arg().to_degrees());
        assert!(d.abs() < 1e-6, "phase at {fi} Hz off by {d}");
    }
    // Unwrapped: no jump of a full turn between neighbours.
    for w in s.phase_deg.windows(2) {
        assert!((w[1] - w[0]).abs() < 181.0, "{w:?}");
    }
}

#[test]
fn damper_is_flat_at_sixty_db_and_zero_degrees() {
    let q = admittance("network D = damper(1000 N*s/m);", "D");
    let f = bode::log_grid(0.1, 100.0, 20);
    let s = bode::series("D", &q, &f);
    assert!(s.magnitude_db.iter().all(|m| (m - 60.0).abs() < 1e-9));
    assert!(s.phase_deg.iter().all(|p| p.abs() < 1e-9));
    assert!(s.poles.is_empty() && s.zeros.is_empty());
}

#[test]
fn spring_falls_twenty_db_per_decade_at_minus_ninety() {
    let k = 2.0e5;
    let q = admittance("network K = spring(2e5 N/m);", "K");
    let f = bode::log_grid(0.1, 100.0, 20);
    let s = bode::series("K", &q, &f);
    for (i, fi) in f.iter().enumerate() {
        let expect = 20.0 * (k / (2.0 * PI * fi)).log10();
        assert!((s.magnitude_db[i] - expect).abs() < 1e-9);
        assert!((s.phase_deg[i] + 90.0).abs() < 1e-9);
    }
    let per_decade = s.magnitude_db[20] - s.magnitude_db[0];
    assert!((per_decade + 20.0).abs() < 1e-9, "{per_decade}");
    // One pole, at the origin.
    assert_eq!(s.poles.len(), 1);
    assert_eq!(s.poles[0].frequency_hz, 0.0);
}

#[test]
fn inerter_rises_twenty_db_per_decade_at_plus_ninety() {
    let q = admittance("network B = inerter(500 kg);", "B");
    let f = bode::log_grid(0.1, 100.0, 20);
    let s = bode::series("B", &q, &f);
    assert!(s.phase_deg.iter().all(|p| (p - 90.0).abs() < 1e-9));
    let per_decade = s.magnitude_db[40] - s.magnitude_db[20];
    assert!((per_decade - 20.0).abs() < 1e-9, "{per_decade}");
}

#[test]
fn a_spring_damper_corner_is_marked_at_k_over_c() {
    // Series spring–damper: Q = k c/(c s + k), one real pole at k/c rad/s.
    let q = admittance(
        "network M = spring(6283.185307 N/m) -- damper(100 N*s/m);",
        "M",
    );
    let f = bode::log_grid(0.1, 1000.0, 100);
    let s = bode::series("M", &q, &f);
    assert_eq!(s.poles.len(), 1);
    assert!((s.poles[0].frequency_hz - 10.0).abs() < 1e-6);
    assert!((s.poles[0].damping - 1.0).abs() < 1e-12);
    // −3 dB and −45° at the corner.
    let m = bode::interpolate(&f, &s.magnitude_db, 10.0).expect("in range");
    let p = bode::interpolate(&f, &s.phase_deg, 10.0).expect("in range");
    assert!((m - (40.0 - 10.0 * 2f64.log10())).abs() < 0.01, "{m}");
    assert!((p + 45.0).abs() < 0.1, "{p}");
    assert_eq!(bode::auto_range([&q]), (1.0, 100.0));
}

/// Frequencies of local minima of `name`'s magnitude on a fine grid.
fn dips(name: &str) -> Vec<f64> {
    let f = bode::log_grid(0.1, 100.0, 400);
    let s = bode::series(name, &layout(name), &f);
    bode::local_minima(&s.magnitude_db)
        .into_iter()
        .map(|i| f[i])
        .collect()
}

fn has_dip_near(dips: &[f64], f: f64, rel: f64) -> bool {
    dips.iter().any(|d| ((d - f) / f).abs() <= rel)
}

#[test]
fn syn1_has_anti_resonances_at_2_02_and_10_2_hz() {
    // Table 6.2: sqrt(k1/b1)/2π and sqrt(k2/b2)/2π.
    let f1 = (1.499e6f64 / 9345.0).sqrt() / (2.0 * PI);
    let f2 = (2.967e6f64 / 722.9).sqrt() / (2.0 * PI);
    assert!((f1 - 2.02).abs() < 0.01 && (f2 - 10.2).abs() < 0.01);
    let d = dips("Syn1_opt");
    assert!(has_dip_near(&d, f1, 0.05), "dips {d:?}");
    assert!(has_dip_near(&d, f2, 0.05), "dips {d:?}");
    // Section 6.2.2: the two zero pairs are undamped.
    let s = bode::series("Syn1_opt", &layout("Syn1_opt"), &[1.0]);
    let undamped: Vec<f64> = s
        .zeros
        .iter()
        .filter(|z| z.damping.abs() < 1e-6)
        .map(|z| z.frequency_hz)
        .collect();
    assert_eq!(undamped.len(), 2, "{:?}", s.zeros);
    assert!((undamped[0] - f1).abs() < 1e-3 * f1);
    assert!((undamped[1] - f2).abs() < 1e-3 * f2);
}

#[test]
fn l6_2_has_a_dip_near_its_complex_zero_pair_around_2_hz() {
    let s = bode::series("L6_2_opt", &layout("L6_2_opt"), &[1.0]);
    let pair: Vec<_> = s.zeros.iter().filter(|z| z.s[1] > 0.0).collect();
    assert_eq!(pair.len(), 1, "{:?}", s.zeros);
    let fz = pair[0].frequency_hz;
    assert!((1.7..2.1).contains(&fz), "{fz}");
    let d = dips("L6_2_opt");
    assert_eq!(d.len(), 1, "{d:?}");
    // The pair (1.80 Hz) is damped, ζ ≈ 0.37, and the pole at 2.46 Hz is
    // close, so |Q| bottoms out above |z|/2π: at 1.895 Hz, 5.3 % below the
    // thesis's "near 2 Hz" and 5.1 % above |z|/2π; hence 10 %, not the 5 %
    // that the undamped pairs of Syn1 meet.
    assert!(has_dip_near(&d, 2.0, 0.10), "dips {d:?}");
    assert!(has_dip_near(&d, fz, 0.10), "dips {d:?}, zero at {fz} Hz");
    assert!(d[0] > fz, "the dip of a damped pair lies above |z|/2π");
    // And L2, the other shock-strut layout, likewise (Section 5.2.3): its
    // pair is at 1.86 Hz (ζ ≈ 0.34) and |Q| bottoms out at 1.89 Hz.
    assert!(has_dip_near(&dips("L2_opt"), 2.0, 0.10));
}

#[test]
fn comfort_layouts_dip_near_ten_hz() {
    // Section 5.2.3: L1, L4, L5, L6 have lightly damped zero pairs near 9–10 Hz.
    for name in ["L1_opt", "L4_opt", "L5_opt", "L6_opt"] {
        let d = dips(name);
        assert!(d.iter().any(|f| (9.0..10.5).contains(f)), "{name}: {d:?}");
    }
}

#[test]
fn svg_and_csv_of_the_converged_layouts() {
    let dir = temp_dir("layouts");
    let svg = dir.join("b.svg");
    let csv = dir.join("b.csv");
    let mut args = vec!["bode", "examples/layouts.lgn"];
    args.extend(LAYOUTS);
    let (svg_s, csv_s) = (svg.to_str().expect("utf-8"), csv.to_str().expect("utf-8"));
    args.extend(["-o", svg_s, "--csv", csv_s]);
    let (code, out, err) = lgnc(&args);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("wrote"), "{out}");

    let text = std::fs::read_to_string(&svg).expect("svg written");
    assert!(text.starts_with("<svg"), "{}", &text[..80.min(text.len())]);
    assert!(text.trim_end().ends_with("</svg>"));
    for name in LAYOUTS {
        assert!(text.contains(name), "{name} missing from the legend");
    }
    for label in ["frequency, Hz", "magnitude, dB re 1 N·s/m", "phase, deg"] {
        assert!(text.contains(label), "{label} missing");
    }
    assert!(!text.contains("kg/s"), "the admittance's unit is N·s/m");
    assert_eq!(
        text.matches("<text").count(),
        text.matches("</text>").count()
    );

    let table = std::fs::read_to_string(&csv).expect("csv written");
    let mut lines = table.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    assert_eq!(header.len(), 1 + 2 * LAYOUTS.len());
    assert_eq!(header[0], "frequency_hz");
    assert_eq!(header[1], "L1_opt_mag_db");
    assert_eq!(header[2], "L1_opt_phase_deg");
    let mut last = 0.0;
    let mut rows = 0;
    for line in lines {
        let cells: Vec<f64> = line
            .split(',')
            .map(|c| c.parse().expect("number"))
            .collect();
        assert_eq!(cells.len(), header.len());
        assert!(cells[0] > last, "frequencies increase");
        last = cells[0];
        rows += 1;
    }
    assert!((last - 100.0).abs() < 1e-9);
    assert!(rows > 100);
    // Default range 0.1–100 Hz.
    let first: f64 = table
        .lines()
        .nth(1)
        .expect("row")
        .split(',')
        .next()
        .expect("f")
        .parse()
        .expect("number");
    assert!((first - 0.1).abs() < 1e-12);
}

#[test]
fn json_has_series_with_poles_and_zeros() {
    let (code, out, err) = lgnc(&[
        "bode",
        "examples/layouts.lgn",
        "Syn1_opt",
        "L6_2_opt",
        "--from",
        "0.5Hz",
        "--to",
        "50 Hz",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    let f = v["frequency_hz"].as_array().expect("array");
    assert!((f[0].as_f64().expect("number") - 0.5).abs() < 1e-12);
    assert!((f[f.len() - 1].as_f64().expect("number") - 50.0).abs() < 1e-12);
    let series = v["series"].as_array().expect("array");
    assert_eq!(series.len(), 2);
    assert_eq!(series[0]["name"], "Syn1_opt");
    assert_eq!(
        series[0]["magnitude_db"].as_array().expect("array").len(),
        f.len()
    );
    assert_eq!(
        series[0]["phase_deg"].as_array().expect("array").len(),
        f.len()
    );
    let zeros: Vec<f64> = series[0]["zeros_hz"]
        .as_array()
        .expect("array")
        .iter()
        .map(|z| z.as_f64().expect("number"))
        .collect();
    assert!(zeros.iter().any(|z| (z - 2.016).abs() < 0.01), "{zeros:?}");
    assert!(zeros.iter().any(|z| (z - 10.196).abs() < 0.01), "{zeros:?}");
    assert!(series[1]["poles_hz"].as_array().is_some());
}

#[test]
fn auto_range_covers_the_poles_and_zeros() {
    let (code, out, err) = lgnc(&[
        "bode",
        "examples/layouts.lgn",
        "Syn1_opt",
        "--auto",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    let f = v["frequency_hz"].as_array().expect("array");
    // Syn1's roots lie between 2.0 and 12.4 Hz: 0.1 to 1000 Hz, as Figure 6.1.
    assert!((f[0].as_f64().expect("number") - 0.1).abs() < 1e-12);
    assert!((f[f.len() - 1].as_f64().expect("number") - 1000.0).abs() < 1e-9);
}

#[test]
fn text_summary_without_output_writes_no_file() {
    let dir = temp_dir("summary");
    let exe = env!("CARGO_BIN_EXE_lgnc");
    let file = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("examples/layouts.lgn");
    let out = Command::new(exe)
        .args(["bode", file.to_str().expect("utf-8"), "Syn1_opt", "L2_opt"])
        .current_dir(&dir)
        .output()
        .expect("runs");
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("Syn1_opt") && text.contains("L2_opt"),
        "{text}"
    );
    assert!(text.contains("zeros"), "{text}");
    assert_eq!(std::fs::read_dir(&dir).expect("dir").count(), 0);
}

#[test]
fn nonlinear_networks_are_refused() {
    let p = temp_file(
        "oleo.lgn",
        "network Op = gas_spring(10805 N, 1.4, 0.5 m) || orifice(25294 N*s^2/m^2);\n",
    );
    let (code, _, err) = lgnc(&["bode", p.to_str().expect("utf-8"), "Op"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("nonlinear"), "{err}");
}

#[test]
fn missing_parameters_name_the_set_to_give() {
    let (code, _, err) = lgnc(&["bode", "stdlib/layouts.lgn", "L6_2"]);
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("--set c1=VALUE,c2=VALUE,b1=VALUE"), "{err}");
    let (code, out, err) = lgnc(&[
        "bode",
        "stdlib/layouts.lgn",
        "L6_2",
        "L2",
        "--set",
        "c1=411,c2=7.631e4",
        "--set",
        "b1=4963kg",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(v["series"].as_array().expect("array").len(), 2);
    let (code, _, err) = lgnc(&["bode", "stdlib/layouts.lgn", "L2", "--set", "zz=1"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("zz"), "{err}");
}

#[test]
fn bode_of_several_items_shares_one_grid() {
    let q1 = Rational::constant(10.0);
    let q2 = layout("L2_opt");
    let b = Bode::new(
        bode::log_grid(1.0, 10.0, 10),
        &[("a".into(), q1), ("b".into(), q2)],
    );
    assert_eq!(b.series.len(), 2);
    assert_eq!(b.frequency_hz.len(), 11);
    assert!((b.series[0].magnitude_db[3] - 20.0).abs() < 1e-12);
    let csv = lgnc::render::bode_data::bode_csv(&b);
    assert!(csv.starts_with("frequency_hz,a_mag_db,a_phase_deg,b_mag_db,b_phase_deg\n"));
    assert_eq!(csv.lines().count(), 12);
}

#[test]
fn a_synthesised_network_reads_back_as_its_target() {
    // Bott–Duffin realises the Syn1 target with 23 elements, whose
    // admittance formed as a rational from the element values has lost
    // its digits (it was 49 dB off the target before `lgnc bode` evaluated
    // networks by nodal analysis). Evaluated from the network, the curve
    // is the target's to within 1e-9 dB and 1e-9 degrees.
    let dir = temp_dir("readback");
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
    let (code, json, err) = lgnc(&[
        "bode",
        both.to_str().expect("utf-8"),
        "Ideal",
        "IdealSynth",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let doc: serde_json::Value = serde_json::from_str(&json).expect("JSON");
    let curve = |k: usize, key: &str| -> Vec<f64> {
        doc["series"][k][key]
            .as_array()
            .expect("values")
            .iter()
            .map(|v| v.as_f64().expect("finite"))
            .collect()
    };
    for (key, tol) in [("magnitude_db", 1e-9), ("phase_deg", 1e-9)] {
        let (a, b) = (curve(0, key), curve(1, key));
        let worst = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(worst < tol, "{key}: {worst}");
    }
}
