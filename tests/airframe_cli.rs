//! `lgnc modes` and `lgnc frf` on the A220-300: JSON keys and values, the
//! mode-shape SVG, the FRF CSV, and clear errors for bad input.

mod common;

use common::lgnc;

#[test]
fn modes_json_has_the_documented_keys() {
    let (code, out, err) = lgnc(&[
        "modes",
        "stdlib/a220_300.lgn",
        "--config",
        "MLM",
        "--cutoff",
        "15Hz",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert!((v["mass"].as_f64().expect("mass") - 58740.0).abs() < 1e-6);
    assert_eq!(v["cg"].as_array().expect("cg").len(), 3);
    let inertia = v["inertia"].as_array().expect("inertia");
    assert_eq!(inertia.len(), 3);
    // Symmetric about the CG.
    assert_eq!(inertia[0][2], inertia[2][0]);
    let modes = v["modes"].as_array().expect("modes");
    assert!(!modes.is_empty());
    assert!(modes.iter().all(|m| m["frequency_hz"]
        .as_f64()
        .is_some_and(|f| f > 0.0 && f <= 15.0)));
    assert_eq!(modes[0]["description"], "Symmetric wing 1st bending");
    assert_eq!(modes[0]["symmetric"], true);
    assert_eq!(v["rigid_modes"], 6);
}

#[test]
fn mode_shape_svg_and_frf_csv_are_written() {
    let dir = std::env::temp_dir().join(format!("lgnc-airframe-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let svg = dir.join("mode1.svg");
    let (code, out, err) = lgnc(&[
        "modes",
        "stdlib/a220_300.lgn",
        "--config",
        "OEM",
        "--cutoff",
        "5Hz",
        "--svg",
        svg.to_str().expect("path"),
        "--mode",
        "1",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("Symmetric wing 1st bending"), "{out}");
    let text = std::fs::read_to_string(&svg).expect("svg written");
    assert!(text.starts_with("<svg") && text.contains("top view") && text.contains("side view"));
    let csv = dir.join("frf.csv");
    let (code, out, err) = lgnc(&[
        "frf",
        "stdlib/a220_300.lgn",
        "--config",
        "MLM",
        "--cutoff",
        "30Hz",
        "--points",
        "101",
        "--csv",
        csv.to_str().expect("path"),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("cockpit") && out.contains("Eq. 4.1"), "{out}");
    let text = std::fs::read_to_string(&csv).expect("csv written");
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 102);
    assert!(lines[0].starts_with("frequency_hz,cockpit_m_s2,cockpit_rigid_m_s2"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_requests_are_clear_errors() {
    let (code, _, err) = lgnc(&["modes", "stdlib/a220_300.lgn", "--config", "XYZ"]);
    assert_eq!(code, 1);
    assert!(
        err.contains("no mass configuration `XYZ`") && err.contains("OEM, MLM, MTOM"),
        "{err}"
    );
    let (code, _, err) = lgnc(&["modes", "stdlib/a220_300.lgn", "--cutoff", "-3Hz"]);
    assert_eq!(code, 2, "{err}");
    let (code, _, err) = lgnc(&[
        "modes",
        "stdlib/a220_300.lgn",
        "--cutoff",
        "3Hz",
        "--svg",
        "x.svg",
        "--mode",
        "40",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--mode 40"), "{err}");
    let (code, _, err) = lgnc(&["modes", "stdlib/a220_300.lgn", "mlg"]);
    assert_eq!(code, 1);
    assert!(err.contains("not an aircraft or airframe"), "{err}");
}

/// One spelling of the middle flexibility level everywhere: the language's
/// `wings_and_fuselage` is what every command prints; the other spellings
/// are accepted by `sim` and `modes` alike.
#[test]
fn flexibility_has_one_spelling_and_accepts_the_others() {
    for spelling in [
        "wings_and_fuselage",
        "wings+fuselage",
        "wings-and-fuselage",
        "wings_fuselage",
    ] {
        let (code, out, err) = lgnc(&["modes", "stdlib/a220_300.lgn", "--flexibility", spelling]);
        assert_eq!(code, 0, "{spelling}: {err}");
        assert!(out.contains("flexibility wings_and_fuselage,"), "{out}");
        let (code, _, err) = lgnc(&[
            "sim",
            "examples/tail_down_op.lgn",
            "--flexibility",
            spelling,
            "--duration",
            "0.05s",
        ]);
        assert_eq!(code, 0, "{spelling}: {err}");
    }
    let (code, _, err) = lgnc(&["sim", "examples/tail_down_op.lgn", "--flexibility", "wing"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("rigid, wings, wings_and_fuselage, full"),
        "{err}"
    );
}
