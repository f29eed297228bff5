//! Drop tests (`drop_test` rigs): a linear gear against the exact solution
//! of its linear equations, the energy budget of every rig, the effective
//! mass of former 14 CFR 23.725(b), and `lgnc sim` on `examples/drop_test.lgn`.

mod common;

use nalgebra::{DMatrix, DVector};

use lgnc::sim::{prepare, run, SimOptions, SimResult};

const G: f64 = 9.81;

fn simulate(file: &str, study: &str, o: &SimOptions) -> SimResult {
    let c = lgnc::compile_paths(&[file.into()]);
    assert!(!c.has_errors(), "{file}: {:?}", c.diagnostics);
    let id = c.model.find_def(study).expect("study");
    let p = prepare(&c.model, id, o).expect("prepares");
    run(&p).expect("runs")
}

/// The linear rig of `tests/drop/rigs.lgn` without lift: carriage and gear
/// body M1 = 9 800 kg, unsprung m2 = 200 kg (piston, axle, wheel), strut
/// F = k s + c ṡ, tyre k_t δ. With u1, u2 the carriage's and axle's
/// displacements from first contact, s = u2 − u1 and δ = −u2:
///
///   M1 ü1 = −M1 g + k (u2 − u1) + c (u̇2 − u̇1)
///   m2 ü2 = −m2 g − k (u2 − u1) − c (u̇2 − u̇1) − k_t u2
///
/// from u = 0, u̇ = −v0: x = (u1, u2, u̇1, u̇2) solves ẋ = A x + b exactly as
/// [x; 1](t) = exp(B t) [x0; 1], B = [A b; 0 0].
fn linear_exact(t: f64) -> [f64; 4] {
    let (m1, m2, k, c, kt, v0) = (9800.0, 200.0, 3e5, 2e4, 2e6, 3.0);
    let mut b = DMatrix::<f64>::zeros(5, 5);
    b[(0, 2)] = 1.0;
    b[(1, 3)] = 1.0;
    b[(2, 0)] = -k / m1;
    b[(2, 1)] = k / m1;
    b[(2, 2)] = -c / m1;
    b[(2, 3)] = c / m1;
    b[(2, 4)] = -G;
    b[(3, 0)] = k / m2;
    b[(3, 1)] = -(k + kt) / m2;
    b[(3, 2)] = c / m2;
    b[(3, 3)] = -c / m2;
    b[(3, 4)] = -G;
    let x0 = DVector::from_vec(vec![0.0, 0.0, -v0, -v0, 1.0]);
    let x = (b * t).exp() * x0;
    [x[0], x[1], x[2], x[3]]
}

#[test]
fn a_linear_drop_follows_its_exact_solution() {
    let r = simulate(
        "tests/drop/rigs.lgn",
        "lin_free_drop",
        &SimOptions::default(),
    );
    let g = &r.gear_series[0];
    let z0 = r.carriage_z_m[0];
    let (mut compared, mut worst_s, mut worst_z, mut worst_f) = (0, 0.0f64, 0.0f64, 0.0f64);
    for (i, &t) in r.time_s.iter().enumerate() {
        let [u1, u2, ..] = linear_exact(t);
        let (s, delta) = (u2 - u1, -u2);
        // The linear equations hold while the strut is off its stop and
        // the tyre is on the ground.
        if s <= 1e-4 || delta <= 1e-5 {
            if t > 0.01 {
                break;
            }
            continue;
        }
        compared += 1;
        worst_s = worst_s.max((g.stroke_m[i] - s).abs());
        worst_z = worst_z.max((r.carriage_z_m[i] - z0 - u1).abs());
        worst_f = worst_f.max((g.tyre_fz_n[i] - 2e6 * delta).abs());
    }
    eprintln!("compared {compared}: stroke {worst_s:.3e} m, carriage {worst_z:.3e} m, tyre {worst_f:.3e} N");
    // The compression and most of the rebound (~0.1 s at 1 kHz).
    assert!(compared > 80, "{compared} samples compared");
    // Tolerance 1e-8: stroke and travel within 1 µm, tyre force within 2 N
    // (of ~1.7e5 N).
    assert!(worst_s < 1e-6, "stroke off by {worst_s} m");
    assert!(worst_z < 1e-6, "carriage off by {worst_z} m");
    assert!(worst_f < 2.0, "tyre force off by {worst_f} N");
    let d = r.drop.as_ref().expect("a drop test");
    assert_eq!(d.setup.lift_n, 0.0);
    assert!((d.setup.weight_n - 10000.0 * G).abs() < 1e-9);
    // The load factor is the peak of the tyre force series over W.
    let peak = g.tyre_fz_n.iter().copied().fold(0.0f64, f64::max);
    assert_eq!(d.peak_ground_force_n, peak);
    assert!((d.ground_load_factor - peak / (10000.0 * G)).abs() < 1e-12);
}

#[test]
fn every_drop_closes_its_energy_budget() {
    // As the landings' test: tolerances 1e-3 and 1e-5, duration as written,
    // except the linear rigs at 1e-5, which stop at 0.08 s, before their
    // strut tops out onto its stiff extension stop at ~0.1 s: that impact
    // leaves 2.3e-5 of the sink energy at 1e-5 (4.4e-4 at 1e-3), the stops'
    // known weakness (docs/certification.md).
    let rigs = [
        ("tests/drop/rigs.lgn", "lin_force_drop", Some(0.08)),
        ("tests/drop/rigs.lgn", "lin_free_drop", Some(0.08)),
        ("tests/drop/rigs.lgn", "em_drop", None),
        ("tests/drop/rigs.lgn", "em_iter_drop", None),
        ("tests/drop/rigs.lgn", "tilted_drop", None),
        ("examples/drop_test.lgn", "mlg_drop", None),
        ("examples/drop_test.lgn", "mlg_drop_free", None),
        ("examples/drop_test.lgn", "mlg_drop_friction", None),
        ("examples/drop_test.lgn", "mlg_drop_bearings", None),
    ];
    for (file, study, short) in rigs {
        for tol in [1e-3, 1e-5] {
            let o = SimOptions {
                tolerance: Some(tol),
                duration_s: if tol < 1e-3 { short } else { None },
                ..SimOptions::default()
            };
            let r = simulate(file, study, &o);
            let e = &r.energy;
            // Within twice the tolerance of the energy put in (the sink
            // energy and a spin-up's platen work).
            assert!(e.relative_residual < 2.0 * tol, "{study} at {tol}: {e:?}");
            if o.duration_s.is_none() {
                assert!(e.strut_work_j > 0.3 * e.sink_j, "{study}: {e:?}");
            }
            let d = r.drop.as_ref().expect("a drop test");
            assert!(d.ground_load_factor.is_finite() && d.ground_load_factor > 0.5);
            let eta = r.stroke_efficiency.expect("the gear strokes");
            assert!(eta > 0.2 && eta < 1.0, "{study}: η_s {eta}");
        }
    }
}

#[test]
fn the_effective_mass_is_the_regulations() {
    // W_e = W (h + (1 − L) d)/(h + d) with the rig's h = 0.4741 m, L = 1,
    // d = 0.6 m (`mlg_em`).
    let r = simulate("tests/drop/rigs.lgn", "em_drop", &SimOptions::default());
    let d = r.drop.as_ref().expect("a drop test");
    let we = 28330.0 * 0.4741 / (0.4741 + 0.6);
    assert!((d.setup.dropped_mass_kg - we).abs() < 1e-9 * we);
    assert_eq!(d.setup.lift_n, 0.0);
    assert!((d.setup.sink_m_s - (2.0 * G * 0.4741f64).sqrt()).abs() < 1e-12);
    // The sink energy is the dropped mass's: ½ W_e v² = W_e g h.
    assert!((r.energy.sink_j - we * G * 0.4741).abs() < 1e-6 * r.energy.sink_j);
    // n = F/W + L.
    assert!((d.inertia_load_factor - d.ground_load_factor - 1.0).abs() < 1e-12);
    // Without `travel`, d is the drop's own: assumed and measured agree.
    let r = simulate(
        "tests/drop/rigs.lgn",
        "em_iter_drop",
        &SimOptions::default(),
    );
    let d = r.drop.as_ref().expect("a drop test");
    let assumed = d.setup.travel_m.expect("an effective mass");
    assert!(
        (assumed - d.measured_travel_m).abs() <= 2e-3 * assumed,
        "assumed {assumed} m, measured {} m",
        d.measured_travel_m
    );
    let we = 28330.0 * 0.4741 / (0.4741 + assumed);
    assert!((d.setup.dropped_mass_kg - we).abs() < 1e-9 * we);
    assert!(
        d.setup.drops > 1 && d.setup.drops < 12,
        "{} drops",
        d.setup.drops
    );
}

#[test]
fn sim_prints_a_drop_tests_budget_and_load_factor() {
    let (code, out, err) = common::lgnc(&[
        "sim",
        "examples/drop_test.lgn",
        "--study",
        "mlg_drop",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let n = v["drop"]["ground_load_factor"]
        .as_f64()
        .expect("load factor");
    assert!(n > 1.0 && n < 4.0, "{n}");
    let eta = v["stroke_efficiency"].as_f64().expect("η_s");
    assert!(eta > 0.2 && eta < 1.0, "{eta}");
    assert!(v["energy"]["relative_residual"].as_f64().expect("residual") < 2e-3);
    assert_eq!(v["drop"]["lift_by"], "force");
    let (code, out, err) = common::lgnc(&["sim", "examples/drop_test.lgn", "--study", "mlg_drop"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("drop test mlg_limit:"), "{out}");
    assert!(out.contains("load factor F/W = "), "{out}");
    // A landing case has no meaning on a rig.
    let (code, _, err) = common::lgnc(&[
        "sim",
        "examples/drop_test.lgn",
        "--study",
        "mlg_drop",
        "--case",
        "case4",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("E0767") && err.contains("`--case`"), "{err}");
}

#[test]
fn bearing_friction_works_against_the_spin_up_drag() {
    // The spin-up rig with and without μ = 0.1 on the bearings: the
    // friction's work is strut work, so the strut absorbs more; the
    // budget closes either way (above). The spin-up drag loads the
    // bearings early, while the orifice force is still low, so the load
    // is spread and the peak falls.
    let o = SimOptions::default();
    let with = simulate("examples/drop_test.lgn", "mlg_drop_bearings", &o);
    let without = simulate("examples/drop_test.lgn", "mlg_drop_spin_up", &o);
    let work = |r: &SimResult| r.gears[0].strut_work_j;
    assert!(
        work(&with) > work(&without) * 1.02,
        "{} J against {} J",
        work(&with),
        work(&without)
    );
    let peak = |r: &SimResult| r.drop.as_ref().expect("a drop").peak_ground_force_n;
    assert!(
        peak(&with) < peak(&without),
        "{} N against {} N",
        peak(&with),
        peak(&without)
    );
}
