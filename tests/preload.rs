//! A study's `static_stroke`: the static stiffness of strut networks, the
//! preload that puts a gear at its static stroke under the static load
//! (against the lever rule), the initial state on the extension stops, a
//! Case-4 landing with and without preload (energy budget, direction of the
//! change), the three refusals, and an optimisation whose stiff design
//! points become infeasible instead of aborting the study.

mod common;

use lgnc::gear::{PreloadError, Strut};
use lgnc::model::{GearRole, NetworkDef};
use lgnc::sim::system::Probe;
use lgnc::sim::{prepare, run, Prepared, SimError, SimOptions, SimResult};

const FILE: &str = "tests/preload/rigid_l6_2.lgn";
const G: f64 = 9.81;

fn compile() -> lgnc::Compilation {
    let c = lgnc::compile_paths(&[FILE.into()]);
    assert!(!c.has_errors(), "{:?}", c.diagnostics);
    c
}

fn prepared(c: &lgnc::Compilation, study: &str, o: &SimOptions) -> Result<Prepared, SimError> {
    let id = c.model.find_def(study).expect("study");
    prepare(&c.model, id, o)
}

fn strut_of(src: &str, name: &str) -> Strut {
    let c = lgnc::compile_text("strut.lgn", src.to_string(), None);
    assert!(!c.has_errors(), "{:?}", c.diagnostics);
    let id = c.model.find_def(name).expect("network");
    let n: &NetworkDef = c.model.get(id);
    Strut::new(&c.model, &n.body, 0.5, 1000.0).expect("simulable")
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// A unit vector v with M v = 0 for a singular n × n row-major M of rank
/// n − 1 (Gaussian elimination with full pivoting; the last pivot is ~0).
fn null_vector(m: &[f64], n: usize) -> Vec<f64> {
    let mut a = m.to_vec();
    let mut cols: Vec<usize> = (0..n).collect();
    for k in 0..n - 1 {
        let (mut pr, mut pc, mut big) = (k, k, -1.0);
        for r in k..n {
            for c in k..n {
                if a[r * n + c].abs() > big {
                    (pr, pc, big) = (r, c, a[r * n + c].abs());
                }
            }
        }
        for c in 0..n {
            a.swap(k * n + c, pr * n + c);
        }
        for r in 0..n {
            a.swap(r * n + k, r * n + pc);
        }
        cols.swap(k, pc);
        for r in k + 1..n {
            let f = a[r * n + k] / a[k * n + k];
            for c in k..n {
                a[r * n + c] -= f * a[k * n + c];
            }
        }
    }
    // The last (free) unknown is 1; back-substitute the others.
    let mut y = vec![0.0; n];
    y[n - 1] = 1.0;
    for k in (0..n - 1).rev() {
        let acc: f64 = (k + 1..n).map(|c| a[k * n + c] * y[c]).sum();
        y[k] = -acc / a[k * n + k];
    }
    let mut v = vec![0.0; n];
    for (k, c) in cols.iter().enumerate() {
        v[*c] = y[k];
    }
    let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    v.iter().map(|x| x / norm).collect()
}

#[test]
fn static_stiffness_is_the_dc_limit_of_the_network() {
    // L6-2: ka of Eq. 5.5 (its damper branch carries no steady load).
    let s = strut_of(
        "use std::layouts::L6_2;\nnetwork N = L6_2(c1 = 411 N*s/m, c2 = 7.631e4 N*s/m, b1 = 4963 kg);",
        "N",
    );
    assert!(
        rel(s.static_stiffness_n_m, 633_610.0) < 1e-9,
        "{}",
        s.static_stiffness_n_m
    );
    // Syn1: three springs in series (Eq. 5.33d).
    let s = strut_of(
        "use std::layouts::Syn1;\nnetwork N = Syn1(k1 = 1.499e6 N/m, k2 = 2.967e6 N/m, k3 = 1.499e6 N/m, c1 = 53280 N*s/m, b1 = 9345 kg, b2 = 722.9 kg);",
        "N",
    );
    let want = 1.0 / (1.0 / 1.499e6 + 1.0 / 2.967e6 + 1.0 / 1.499e6);
    assert!(
        rel(s.static_stiffness_n_m, want) < 1e-9,
        "{} vs {want}",
        s.static_stiffness_n_m
    );
    // A spring in series with a damper relaxes: no static stiffness.
    let s = strut_of("network N = spring(1e6 N/m) -- damper(1e4 N*s/m);", "N");
    assert_eq!(s.static_stiffness_n_m, 0.0);
    // A nonlinear parallel law: the sum of its springs; the gas spring is not one.
    let s = strut_of(
        "use std::struts::oleo;\nnetwork N = oleo(F0 = 10805 N, C0 = 25294 N*s^2/m^2) || spring(2e5 N/m) || spring(1e5 N/m);",
        "N",
    );
    assert!(rel(s.static_stiffness_n_m, 3e5) < 1e-12);
    assert!(s.has_gas_spring());
}

/// The rigid fixture's main-gear strut load at rest by the lever rule about
/// the nose and main axles (N), from the prepared aircraft's masses.
fn lever_rule_main_load(p: &Prepared) -> f64 {
    let a = &p.aircraft;
    let cg_airframe_x = a.gears[0].gear.attach_m[0] - a.gears[0].rho0[0];
    let (mut m, mut mx) = (a.mass_kg, a.mass_kg * cg_airframe_x);
    for g in &a.gears {
        for pt in &g.gear.points {
            m += pt.mass_kg;
            mx += pt.mass_kg * g.gear.attach_m[0];
        }
    }
    let x_cg = mx / m;
    let x_nose = a
        .gears
        .iter()
        .find(|g| g.gear.role == GearRole::Nose)
        .expect("nose")
        .gear
        .attach_m[0];
    let main = &a
        .gears
        .iter()
        .find(|g| g.gear.role == GearRole::Main)
        .expect("main")
        .gear;
    let x_main = main.attach_m[0];
    let mains = m * G * (x_cg - x_nose) / (x_main - x_nose);
    let unsprung: f64 = main
        .points
        .iter()
        .filter(|p| p.sliding)
        .map(|p| p.mass_kg)
        .sum();
    mains / 2.0 - unsprung * G
}

#[test]
fn the_preload_puts_the_strut_at_its_static_stroke_under_the_static_load() {
    let c = compile();
    let p = prepared(&c, "preloaded", &SimOptions::default()).expect("prepares");
    let w = lever_rule_main_load(&p);
    assert_eq!(p.preloads.len(), 2, "both main gears, not the nose");
    for pl in &p.preloads {
        assert!(pl.gear.starts_with("mlg."), "{}", pl.gear);
        assert!(rel(pl.strut_load_n, w) < 1e-9, "{} vs {w}", pl.strut_load_n);
        assert_eq!(pl.static_stroke_m, 0.25);
        let strut = &p.aircraft.gears[pl.index].gear.strut;
        assert_eq!(strut.preload_n, pl.preload_n);
        // At rest at the static stroke the network's state lies on the
        // zero-eigenvalue direction u of A (A u = 0), where the invariant of
        // ẋ = A x + B ṡ along the left null vector w (wᵀA = 0) puts it:
        // wᵀx = wᵀB s, so x = u (wᵀB s)/(wᵀu); every other mode has decayed.
        let n = strut.order();
        let at: Vec<f64> = (0..n * n).map(|k| strut.a[(k % n) * n + k / n]).collect();
        let (u, left) = (null_vector(&strut.a, n), null_vector(&at, n));
        let s = pl.static_stroke_m;
        let wb: f64 = left.iter().zip(&strut.b).map(|(a, b)| a * b).sum();
        let wu: f64 = left.iter().zip(&u).map(|(a, b)| a * b).sum();
        let x: Vec<f64> = u.iter().map(|ui| ui * wb * s / wu).collect();
        let mut dx = vec![0.0; n];
        let f = strut.force(s, 0.0, &x, &mut dx).expect("inside the stroke");
        let xn = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(dx.iter().all(|v| v.abs() < 1e-12 * xn), "at rest: {dx:?}");
        assert_eq!(f.stop_n, 0.0);
        assert!(rel(f.force_n, w) < 1e-9, "{} vs {w}", f.force_n);
    }
    // The same static stroke written as a length gives the same preloads.
    let q = prepared(&c, "preloaded_length", &SimOptions::default()).expect("prepares");
    for (a, b) in p.preloads.iter().zip(&q.preloads) {
        assert!(rel(a.preload_n, b.preload_n) < 1e-12);
    }
    // No preload without `static_stroke`.
    let plain = prepared(&c, "plain", &SimOptions::default()).expect("prepares");
    assert!(plain.preloads.is_empty());
    assert!(plain
        .aircraft
        .gears
        .iter()
        .all(|g| g.gear.strut.preload_n == 0.0));
}

#[test]
fn in_flight_the_extension_stop_carries_the_preload_and_the_unsprung_weight() {
    let c = compile();
    let mut p = prepared(&c, "preloaded", &SimOptions::default()).expect("prepares");
    let pitch = p.case.pitch_rad;
    let mut probe = Probe::default();
    let mut dy = vec![0.0; p.y0.len()];
    p.aircraft
        .eval(&p.y0, &mut dy, Some(&mut probe))
        .expect("evaluates");
    for pl in &p.preloads {
        let g = &p.aircraft.gears[pl.index].gear;
        let unsprung: f64 = g
            .points
            .iter()
            .filter(|p| p.sliding)
            .map(|p| p.mass_kg)
            .sum();
        // The strut hangs on its stop: stop = −(F_p + m_u g cos θ), the
        // gear angle on its attachment spring aside (β ≈ 1e-3 rad).
        let want = -(pl.preload_n + unsprung * G * pitch.cos());
        let stop = probe.stop_n[pl.index];
        assert!(rel(stop, want) < 1e-4, "{}: {stop} vs {want}", pl.gear);
        let s0 = p.y0[p.aircraft.s_index(pl.index)];
        assert!(
            s0 < 0.0 && rel(-s0 * 1e8, -want) < 1e-3,
            "{}: s0 = {s0}",
            pl.gear
        );
    }
}

fn simulate(c: &lgnc::Compilation, study: &str, tol: f64) -> (Prepared, SimResult) {
    let o = SimOptions {
        tolerance: Some(tol),
        ..Default::default()
    };
    let p = prepared(c, study, &o).expect("prepares");
    let r = run(&p).expect("simulates");
    (p, r)
}

/// The largest main-gear force on the airframe in the first `t_s` seconds.
fn early_force(r: &SimResult, t_s: f64) -> f64 {
    let k = r.time_s.iter().take_while(|t| **t <= t_s).count();
    r.gears
        .iter()
        .zip(&r.gear_series)
        .filter(|(g, _)| g.main)
        .flat_map(|(_, s)| s.attach_force_z_n[..k].iter().copied())
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn a_preloaded_landing_closes_its_budget_and_strokes_less() {
    let c = compile();
    let mut residuals = Vec::new();
    for tol in [1e-3, 1e-5] {
        let (_, plain) = simulate(&c, "plain", tol);
        let (p, pre) = simulate(&c, "preloaded", tol);
        for r in [&plain, &pre] {
            // Within the tolerance of the energy that passes through the
            // struts and tyres (0.9 MJ of it is tyre slip at 70 m/s, far
            // more than the 0.27 MJ sink energy).
            let e = r.energy;
            let throughput = e.strut_work_j.abs() + e.tyre_work_j.abs();
            assert!(
                e.residual_j.abs() < 2.0 * tol * throughput,
                "at {tol}: {e:?}"
            );
        }
        residuals.push(pre.energy.relative_residual);
        // The preload's work F_p Δs is in the strut work: more of the sink
        // energy goes through the struts over less stroke.
        let fp = p.preloads[0].preload_n;
        assert!(fp > 5e4, "{fp}");
        assert!(
            pre.max_stroke_m < plain.max_stroke_m - 0.01,
            "max stroke {} vs {}",
            pre.max_stroke_m,
            plain.max_stroke_m
        );
        // The strut holds until the tyres exceed F_p: more force early on.
        let (a, b) = (early_force(&pre, 0.05), early_force(&plain, 0.05));
        assert!(a > 1.2 * b, "first 50 ms: {a} vs {b}");
    }
    // And it converges with the tolerance: no work is left out of the
    // budget (F_p over the stroke would be some 40 kJ, 15 % of the sink
    // energy).
    assert!(
        residuals[1] < residuals[0] / 20.0 && residuals[1] < 1e-4,
        "{residuals:?}"
    );
}

#[test]
fn static_stroke_is_refused_where_it_cannot_be_met() {
    // A gas spring or a strut without static stiffness: refused at check
    // time, located at the strut, whatever the design point.
    let refused = lgnc::compile_paths(&["tests/preload/refused.lgn".into()]);
    let e0714: Vec<&lgnc::diag::Diagnostic> = refused
        .diagnostics
        .iter()
        .filter(|d| d.code == "E0714")
        .collect();
    assert_eq!(e0714.len(), 2, "{:?}", refused.diagnostics);
    for words in [
        "gear `nlg` has a gas spring",
        "gear `mlg` has no static stiffness",
    ] {
        assert!(
            e0714.iter().any(|d| d.primary.message.contains(words)),
            "{words}: {e0714:?}"
        );
    }
    // A spring too stiff for the static stroke depends on the design point:
    // refused when the point is simulated.
    let c = compile();
    let err = |study: &str| match prepared(&c, study, &SimOptions::default()) {
        Err(SimError::Preload(e)) => e,
        other => panic!("{study}: {:?}", other.map(|_| ())),
    };
    let PreloadError::SpringTooStiff {
        gear,
        strut_load_n,
        stiffness_n_m,
        static_stroke_m,
        stroke_m,
    } = err("too_stiff")
    else {
        panic!("not too stiff")
    };
    let ok = prepared(&c, "preloaded", &SimOptions::default()).expect("prepares");
    let w = lever_rule_main_load(&ok);
    assert_eq!(gear, "mlg.right");
    assert!(rel(strut_load_n, w) < 1e-9 && rel(stiffness_n_m, 633_610.0) < 1e-9);
    assert_eq!((static_stroke_m, stroke_m), (0.45, 0.5));
    // ka alone would hold the gear at W / ka, short of the 0.45 m asked for.
    assert!(w / stiffness_n_m < static_stroke_m);
}

#[test]
fn the_cli_names_the_gear_and_the_fix() {
    let (code, _, err) = common::lgnc(&["check", "tests/preload/refused.lgn"]);
    assert_eq!(code, 1, "{err}");
    for w in [
        "E0714",
        "`nlg`",
        "gas spring",
        "F0",
        "`mlg`",
        "no static stiffness",
    ] {
        assert!(err.contains(w), "`{w}` not in {err}");
    }
    let (code, _, err) = common::lgnc(&["sim", FILE, "--study", "too_stiff"]);
    assert_eq!(code, 1, "too_stiff: {err}");
    for w in ["`mlg.right`", "too stiff", "at most", "softer spring"] {
        assert!(err.contains(w), "too_stiff: `{w}` not in {err}");
    }
    let (code, out, err) = common::lgnc(&[
        "sim",
        FILE,
        "--study",
        "preloaded",
        "--format",
        "json",
        "--duration",
        "0.2s",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let pre = v["preloads"].as_array().expect("preloads");
    assert_eq!(pre.len(), 2);
    assert_eq!(pre[0]["gear"], "mlg.right");
    assert!(pre[0]["preload_n"].as_f64().is_some_and(|f| f > 0.0));
}

#[test]
fn an_unreachable_static_stroke_is_an_infeasible_design_point() {
    let c = compile();
    let id = c.model.find_def("ka_sweep").expect("study");
    let mut cache = lgnc::optimise::BasisCache::default();
    let sim = lgnc::optimise::simulator(&c.model, id, &mut cache).expect("simulator");
    let f = sim.simulate(&[1.2e6]).expect_err("too stiff for 0.25 m");
    assert!(f.reason.contains("too stiff"), "{}", f.reason);
    // Graded: (ka s − W)/(ka s) for the phase one of a search.
    let s = f.shortfall.expect("graded");
    assert!(s > 0.0 && s < 1.0, "{s}");
    assert!(sim.simulate(&[3e5]).is_ok(), "the soft spring is feasible");
    // The sweep runs to the end and reports the point with its reason.
    let (code, out, err) = common::lgnc(&[
        "sweep", FILE, "--study", "ka_sweep", "--format", "json", "-q",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let points = v["studies"][0]["points"].as_array().expect("points");
    assert_eq!(points.len(), 2);
    assert!(points[0]["cost"].as_f64().is_some(), "{}", points[0]);
    let reason = points[1]["infeasible"].as_str().expect("infeasible");
    assert!(reason.contains("too stiff"), "{reason}");
}
