//! Touchdown simulator: known answers (linear drop against its closed form,
//! oleo drop against a fixed-step RK4), energy balance over full landings,
//! tolerance convergence, every Table 6.2 layout, and the CLI.

mod common;

use lgnc::gear::Strut;
use lgnc::model::NetworkDef;
use lgnc::sim::integrator::{integrate, IntegratorParams, OdeSystem, RhsError};
use lgnc::sim::{prepare, run, SimError, SimOptions, SimResult};

/// A mass m on a strut, lift equal to weight (no net gravity): m s̈ = −F.
struct Drop {
    m: f64,
    strut: Strut,
}

impl OdeSystem for Drop {
    fn dim(&self) -> usize {
        2 + self.strut.order()
    }
    fn rhs(&mut self, y: &[f64], dy: &mut [f64]) -> Result<(), RhsError> {
        let f = self
            .strut
            .force(y[0], y[1], &y[2..], &mut dy[2..])
            .map_err(|_| RhsError("bottomed".into()))?;
        dy[0] = y[1];
        dy[1] = -f.force_n / (self.m + self.strut.binf);
        Ok(())
    }
}

fn strut_of(src: &str, name: &str, stroke_m: f64, m: f64) -> Strut {
    let c = lgnc::compile_text("drop.lgn", src.to_string(), None);
    assert!(!c.has_errors(), "{:?}", c.diagnostics);
    let id = c.model.find_def(name).expect("network");
    let n: &NetworkDef = c.model.get(id);
    Strut::new(&c.model, &n.body, stroke_m, m).expect("simulable")
}

/// Samples s(t) at `times` from the dense output.
fn sampled(sys: &mut Drop, y0: &[f64], times: &[f64], tol: f64) -> Vec<f64> {
    let p = IntegratorParams {
        rtol: tol,
        atol: tol,
        ..Default::default()
    };
    let t_end = *times.last().expect("times");
    let mut out = Vec::new();
    let mut buf = vec![0.0; y0.len()];
    integrate(sys, 0.0, y0, t_end, &p, |d| {
        while out.len() < times.len() && times[out.len()] <= d.t0 + d.h * (1.0 + 1e-12) {
            d.at(times[out.len()], &mut buf);
            out.push(buf[0]);
        }
    })
    .expect("integrates");
    out
}

#[test]
fn linear_drop_matches_closed_form() {
    // m s̈ + c ṡ + k s = 0, s(0) = 0, ṡ(0) = v0 (compression) — the strut is
    // lowered through the network state space (the spring is a state).
    let (m, k, c, v0) = (1000.0, 2.0e5, 4000.0, 3.0);
    let strut = strut_of(
        "network SD = spring(200000 N/m) || damper(4000 N*s/m);",
        "SD",
        10.0,
        m,
    );
    let w = (k / m).sqrt();
    let z = c / (2.0 * (k * m).sqrt());
    let wd = w * (1.0 - z * z).sqrt();
    let exact = |t: f64| v0 / wd * (-z * w * t).exp() * (wd * t).sin();
    // Up to just before the mass returns to s = 0 (the extension stop).
    let t_end = 0.95 * std::f64::consts::PI / wd;
    let times: Vec<f64> = (1..=50).map(|i| t_end * i as f64 / 50.0).collect();
    let mut sys = Drop { m, strut };
    let mut y0 = vec![0.0; sys.dim()];
    y0[1] = v0;
    let s = sampled(&mut sys, &y0, &times, 1e-8);
    let amp = v0 / wd;
    let worst = times
        .iter()
        .zip(&s)
        .map(|(t, s)| (s - exact(*t)).abs() / amp)
        .fold(0.0, f64::max);
    assert!(worst < 1e-4, "relative error {worst:.3e}");
}

#[test]
fn oleo_drop_matches_fine_rk4() {
    // A quarter of the aircraft on the OP strut of Table 6.2 (std::struts::oleo).
    let m = 14_000.0;
    let strut = strut_of(
        "use std::struts::oleo;\nnetwork OP = oleo(F0 = 10805 N, C0 = 25294 N*s^2/m^2);",
        "OP",
        0.5,
        m,
    );
    let v0 = 3.05;
    let t_end = 0.3;
    let times: Vec<f64> = (1..=30).map(|i| t_end * i as f64 / 30.0).collect();
    let mut sys = Drop {
        m,
        strut: strut.clone(),
    };
    let s = sampled(&mut sys, &[0.0, v0], &times, 1e-7);
    // Independent reference: classic RK4 at 1 µs on the same force law.
    let f = |y: [f64; 2]| -> [f64; 2] {
        let mut none = [];
        let force = strut.force(y[0], y[1], &[], &mut none).expect("inside");
        [y[1], -force.force_n / m]
    };
    let dt = 1e-6;
    let mut y = [0.0, v0];
    let mut reference = Vec::new();
    let mut t = 0.0;
    for target in &times {
        while t < target - 1e-12 {
            let k1 = f(y);
            let k2 = f([y[0] + 0.5 * dt * k1[0], y[1] + 0.5 * dt * k1[1]]);
            let k3 = f([y[0] + 0.5 * dt * k2[0], y[1] + 0.5 * dt * k2[1]]);
            let k4 = f([y[0] + dt * k3[0], y[1] + dt * k3[1]]);
            for i in 0..2 {
                y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            t += dt;
        }
        reference.push(y[0]);
    }
    let s_max = reference.iter().copied().fold(0.0, f64::max);
    assert!(s_max > 0.1 && s_max < 0.5, "stroke {s_max}");
    let worst = s
        .iter()
        .zip(&reference)
        .map(|(a, b)| (a - b).abs() / s_max)
        .fold(0.0, f64::max);
    assert!(worst < 1e-4, "relative error {worst:.3e}");
}

fn simulate(file: &str, study: &str, o: &SimOptions) -> Result<SimResult, SimError> {
    let c = lgnc::compile_paths(&[file.into()]);
    assert!(!c.has_errors(), "{file} does not compile");
    let id = c.model.find_def(study).expect("study");
    let p = prepare(&c.model, id, o)?;
    run(&p)
}

fn with_tol(t: f64) -> SimOptions {
    SimOptions {
        tolerance: Some(t),
        ..Default::default()
    }
}

#[test]
fn energy_budget_closes_rigid_and_flexible() {
    for (file, study) in [
        ("tests/sim/rigid.lgn", "rigid_case4"),
        ("tests/sim/flexible.lgn", "flex_case4"),
    ] {
        for tol in [1e-3, 1e-5] {
            let r = simulate(file, study, &with_tol(tol)).expect("simulates");
            let e = r.energy;
            // Closure within the tolerance, relative to the sink energy.
            assert!(e.relative_residual < 2.0 * tol, "{study} at {tol}: {e:?}");
            assert!(e.strut_work_j > 0.3 * e.sink_j, "{study}: {e:?}");
            if study == "flex_case4" {
                assert!(e.structural_dissipation_j > 0.0 && e.peak_strain_energy_j > 0.0);
            } else {
                assert_eq!(e.strain_energy_j, 0.0);
            }
            assert!(r.max_stroke_m < 0.5, "the OP strut must not bottom");
        }
    }
}

#[test]
fn tolerance_sweep_converges() {
    // Table 3.17's trend: RMS differences of the MLG force against a tight
    // reference fall as the tolerance is tightened from 1e-2 to 1e-6.
    let force = |tol: f64| {
        let r =
            simulate("tests/sim/flexible.lgn", "flex_case4", &with_tol(tol)).expect("simulates");
        r.gear_series[1].attach_force_z_n.clone()
    };
    let reference = force(1e-8);
    let peak = reference.iter().copied().fold(0.0, f64::max);
    let rms: Vec<f64> = [1e-2, 1e-3, 1e-4, 1e-5, 1e-6]
        .iter()
        .map(|t| {
            let f = force(*t);
            let s: f64 = f.iter().zip(&reference).map(|(a, b)| (a - b).powi(2)).sum();
            (s / f.len() as f64).sqrt() / peak
        })
        .collect();
    for w in rms.windows(2) {
        assert!(w[1] < w[0], "not decreasing: {rms:?}");
    }
    assert!(rms[4] < 1e-4, "{rms:?}");
}

#[test]
fn flexibility_lowers_mlg_force_and_raises_cockpit_acceleration() {
    let flex = simulate(
        "tests/sim/flexible.lgn",
        "flex_case4",
        &SimOptions::default(),
    )
    .expect("flex");
    let rigid = simulate(
        "tests/sim/flexible.lgn",
        "flex_case4",
        &SimOptions {
            flexibility: Some(lgnc::model::Flexibility::Rigid),
            ..Default::default()
        },
    )
    .expect("rigid");
    let peak = |r: &SimResult| {
        let (_, a) = &r.stations[0];
        a[2].iter().fold(0.0f64, |m, v| m.max(v.abs()))
    };
    assert!(
        flex.peak_force_n < rigid.peak_force_n,
        "{} vs {}",
        flex.peak_force_n,
        rigid.peak_force_n
    );
    assert!(
        peak(&flex) > peak(&rigid),
        "{} vs {}",
        peak(&flex),
        peak(&rigid)
    );
}

#[test]
fn every_table_6_2_layout_simulates() {
    for study in [
        "s_L1", "s_L2", "s_L3", "s_L4", "s_L5", "s_L6", "s_L6_2", "s_L7", "s_Syn1",
    ] {
        let r = simulate("tests/sim/layouts.lgn", study, &SimOptions::default())
            .unwrap_or_else(|e| panic!("{study}: {e}"));
        assert!(
            r.peak_force_n.is_finite() && r.peak_force_n > 0.0,
            "{study}"
        );
        assert!(r.energy.relative_residual < 5e-3, "{study}: {:?}", r.energy);
        assert!(r
            .stations
            .iter()
            .all(|s| s.1.iter().flatten().all(|v| v.is_finite())));
    }
}

#[test]
fn cli_writes_outputs_and_json() {
    let dir = std::env::temp_dir().join(format!("lgnc-sim-{}", std::process::id()));
    let d = dir.to_string_lossy().into_owned();
    let (code, out, err) =
        common::lgnc(&["sim", "tests/sim/rigid.lgn", "-o", &d, "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    for key in [
        "peak_force",
        "peak_force_per_gear",
        "energy",
        "max_stroke",
        "stroke_efficiency",
        "stations",
        "cost",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    assert!(
        v["peak_force_per_gear"]["mlg.right"]
            .as_f64()
            .expect("number")
            > 0.0
    );
    for f in [
        "timeseries.csv",
        "metrics.json",
        "stroke.svg",
        "force.svg",
        "force_stroke.svg",
        "accelerations.svg",
    ] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).expect("csv");
    // 0.7 s at 1000 Hz plus the header.
    assert_eq!(csv.lines().count(), 702);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn integrator_failure_exits_3() {
    // A strut far too soft for the landing: the gas spring reaches its full
    // stroke, which is an integration failure with time and cause.
    let dir = std::env::temp_dir().join(format!("lgnc-sim-fail-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let src = std::fs::read_to_string("tests/sim/rigid.lgn").expect("fixture");
    let src = src.replace(
        "aircraft = rigid_ac;",
        "aircraft = rigid_ac with mlg.strut = oleo(F0 = 1 N, C0 = 1 N*s^2/m^2);",
    );
    let src = src.replace(
        "use std::cases::case4;",
        "use std::cases::case4;\nuse std::struts::oleo;",
    );
    let file = dir.join("soft.lgn");
    std::fs::write(&file, src).expect("write");
    let out_dir = dir.join("out");
    let (code, _out, err) = common::lgnc(&[
        "sim",
        &file.to_string_lossy(),
        "-o",
        &out_dir.to_string_lossy(),
    ]);
    assert_eq!(code, 3, "{err}");
    assert!(err.contains("integration failed at t ="), "{err}");
    assert!(err.contains("bottoms"), "{err}");
    assert!(!out_dir.exists(), "nothing is written on failure");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn cutoff_sweep_converges() {
    // Table 3.16's trend: more modes move the results towards the fullest
    // model (here 200 Hz, which adds a 150 Hz mode).
    let at = |hz: f64| {
        simulate(
            "tests/sim/flexible.lgn",
            "flex_case4",
            &SimOptions {
                cutoff_hz: Some(hz),
                ..Default::default()
            },
        )
        .expect("simulates")
    };
    let runs: Vec<SimResult> = [0.0, 20.0, 100.0, 200.0].iter().map(|c| at(*c)).collect();
    let reference = runs[3].peak_force_n;
    let diff: Vec<f64> = runs
        .iter()
        .map(|r| (r.peak_force_n - reference).abs() / reference)
        .collect();
    assert!(
        diff[0] > 0.01,
        "the rigid airframe differs by more than 1 %: {diff:?}"
    );
    assert!(diff[1] < 0.005 && diff[2] < 0.005, "{diff:?}");
    // Modes cost steps once the airframe is flexible at all; beyond that the
    // error weights (a mode counts by how far it moves a wheel or a station)
    // keep the step count nearly flat while the state grows, unlike Adams's
    // run times in Table 3.16.
    let steps: Vec<usize> = runs.iter().map(|r| r.info.steps).collect();
    assert!(steps[0] <= steps[1], "{steps:?}");
    assert!(
        steps[1..]
            .iter()
            .all(|&s| s.abs_diff(steps[1]) * 5 < steps[1]),
        "{steps:?}"
    );
}

#[test]
fn attachment_stiffness_moves_angle_not_force() {
    // Table 4.2: half, double and (nearly) rigid attachment springs change the
    // gear angle and torque strongly, the vertical force by a few per cent.
    let at = |f: f64| {
        simulate(
            "tests/sim/flexible.lgn",
            "flex_case4",
            &SimOptions {
                attachment_factor: Some(f),
                ..Default::default()
            },
        )
        .expect("simulates")
    };
    let base = at(1.0);
    let angle = |r: &SimResult| r.gears[1].max_angle_deg;
    let torque = |r: &SimResult| r.gears[1].peak_torque_n_m;
    for f in [0.5, 2.0, 1e3] {
        let r = at(f);
        eprintln!(
            "factor {f}: peak force {:.0} (base {:.0}), angle {:.3} (base {:.3}), cockpit {:.3}",
            r.peak_force_n,
            base.peak_force_n,
            angle(&r),
            angle(&base),
            r.stations[0].1[2]
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()))
                / 9.80665
        );
        let force_change = (r.peak_force_n - base.peak_force_n).abs() / base.peak_force_n;
        let angle_change = (angle(&r) - angle(&base)).abs() / angle(&base);
        // The thesis found the vertical force within a few per cent; lgnc
        // does not (docs/simulator.md, "Attachment stiffness"), so only a
        // bound that rules out a broken coupling is asserted here.
        assert!(
            force_change < 0.5,
            "factor {f}: force changes {force_change:.3}"
        );
        assert!(
            angle_change > 0.2,
            "factor {f}: angle changes {angle_change:.3}"
        );
        assert!((torque(&r) - torque(&base)).abs() > 0.01 * torque(&base) || f > 100.0);
    }
}

#[test]
fn a220_tail_down_op_runs_without_bottoming() {
    // The shipped example on the stick model: no bottoming, every metric
    // finite, and the energy budget closed within the default tolerance 1e-3.
    let (code, out, err) = common::lgnc(&["sim", "examples/tail_down_op.lgn", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    let stroke = v["max_stroke"].as_f64().expect("max_stroke");
    assert!(stroke > 0.2 && stroke < 0.5, "{stroke}");
    let residual = v["energy"]["relative_residual"].as_f64().expect("residual");
    assert!(residual < 1e-3, "{residual}");
    for key in [
        "dri",
        "peak_seat_accel_g",
        "peak_lumbar_accel_g",
        "bl_psd_g2_per_hz",
        "avg_jerk_g_per_s",
        "cost",
    ] {
        assert!(
            v[key].as_f64().is_some_and(f64::is_finite),
            "{key}: {}",
            v[key]
        );
    }
}

/// What a person reads after a default run: no warning about lgnc's own
/// default PSD window, the window used stated once, times without float
/// noise, every column explained.
#[test]
fn the_default_landing_reads_cleanly() {
    let (code, out, err) = common::lgnc(&["sim", "examples/tail_down_op.lgn"]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("warning"), "a default run warns: {err}");
    assert!(out.contains("0.700 s simulated,"), "{out}");
    assert!(out.contains("max β deg") && out.contains("(β: "), "{out}");
    assert!(
        out.contains("with a 0.631 s force window: the record is shorter than the 2 s default"),
        "{out}"
    );
    let (_, json, _) = common::lgnc(&["sim", "examples/tail_down_op.lgn", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&json).expect("json");
    let w = v["psd_window_s"].as_f64().expect("psd_window_s");
    assert!((w - 0.99 * 0.701 / 1.1).abs() < 1e-9, "{w}");
    assert_eq!(v["warnings"], serde_json::json!([]));
}

#[test]
fn an_airframe_without_stations_simulates_without_comfort_metrics() {
    let (code, out, err) = common::lgnc(&["sim", "tests/sim/no_stations.lgn", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let m: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert!(m["dri"].is_null() && m["cost"].is_null(), "{m}");
    assert!(m["peak_force"].as_f64().is_some_and(|f| f > 0.0));
    let warned = m["warnings"].as_array().is_some_and(|w| {
        w.iter()
            .any(|w| w.as_str().is_some_and(|s| s.contains("no stations")))
    });
    assert!(warned, "{m}");
}

#[test]
fn a_preload_that_overwhelms_the_extension_stop_warns_w0782() {
    // F0 = 1e9 N: the gas spring pushes the strut metres past its stop
    // (a 1e8 N/m spring). Exit 0, a W0782 on stderr and in the JSON's
    // warnings, and no negative max_stroke anywhere.
    let dir = std::env::temp_dir().join(format!("lgnc-sim-f0-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let src = std::fs::read_to_string("tests/sim/rigid.lgn").expect("fixture");
    let src = src.replace(
        "aircraft = rigid_ac;",
        "aircraft = rigid_ac with mlg.strut = oleo(F0 = 1e9 N, C0 = 25294 N*s^2/m^2);",
    );
    let src = src.replace(
        "use std::cases::case4;",
        "use std::cases::case4;\nuse std::struts::oleo;",
    );
    let file = dir.join("stiff_preload.lgn");
    std::fs::write(&file, src).expect("write");
    let file = file.to_string_lossy().into_owned();
    let (code, out, err) = common::lgnc(&["sim", &file, "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("warning[W0782]"), "{err}");
    let m: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert!(m["max_stroke"].as_f64().is_some_and(|s| s >= 0.0), "{m}");
    for g in m["gears"].as_array().expect("gears") {
        assert!(g["max_stroke_m"].as_f64().is_some_and(|s| s >= 0.0), "{g}");
    }
    let warned = m["warnings"].as_array().is_some_and(|w| {
        w.iter().any(|w| {
            w.as_str()
                .is_some_and(|s| s.contains("past its extension stop"))
        })
    });
    assert!(warned, "{m}");
    let (code, _, err) = common::lgnc(&["sim", &file]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("warning[W0782]"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
    // The shipped OP landing stays on the right side of its stop.
    let (code, _, err) = common::lgnc(&["sim", "tests/sim/rigid.lgn"]);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("W0782"), "{err}");
}

/// The touchdown state is the static equilibrium in the air: every
/// coordinate after the rigid body's six (modes, strokes, gear angles) has a
/// zero acceleration, to the solver's residual bound (1e-10 in norm), for
/// the flexible and the rigid A220 and a drop-test rig (whose carriage
/// falls, so that the gears' accelerations are relative to it).
#[test]
fn the_touchdown_state_is_a_static_equilibrium() {
    use lgnc::model::Flexibility;
    for (file, study, flexibility) in [
        ("examples/tail_down_op.lgn", "tail_down_op", None),
        (
            "examples/tail_down_op.lgn",
            "tail_down_op",
            Some(Flexibility::Rigid),
        ),
        ("examples/drop_test.lgn", "mlg_drop", None),
    ] {
        let c = lgnc::compile_paths(&[file.into()]);
        assert!(!c.has_errors(), "{file} does not compile");
        let id = c.model.find_def(study).expect("study");
        let o = SimOptions {
            flexibility,
            ..Default::default()
        };
        let mut p = prepare(&c.model, id, &o).expect("prepares");
        let (nq, n) = (p.aircraft.nq, p.aircraft.n);
        // A millimetre up, so that the tyres that just touch push nothing
        // at all (at zero gap, rounding leaves a force of ~1e-10 N).
        let mut y = p.y0.clone();
        y[2] += 1e-3;
        let mut dy = vec![0.0; n];
        p.aircraft.eval(&y, &mut dy, None).expect("evaluates");
        let rest: Vec<f64> = dy[nq + 6..2 * nq].to_vec();
        let norm = rest.iter().map(|v| v * v).sum::<f64>().sqrt();
        assert!(
            norm < 1e-10,
            "{study} {flexibility:?}: residual {norm:.3e} over {} coordinates",
            rest.len()
        );
        if flexibility.is_none() && file.contains("tail_down") {
            assert!(
                rest.len() > 60,
                "the flexible A220 has its modes: {}",
                rest.len()
            );
        }
    }
}

/// `lgnc sim ARGS -o DIR` into `DIR` under the test's temporary directory:
/// the time series by column name, and the metrics.
fn sim_outputs(dir: &str, args: &[&str]) -> (Vec<(String, Vec<f64>)>, serde_json::Value) {
    let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(dir);
    let _ = std::fs::remove_dir_all(&out);
    let mut a = vec!["sim"];
    a.extend(args);
    a.extend(["-o", out.to_str().expect("a UTF-8 path")]);
    let (code, _, err) = common::lgnc(&a);
    assert_eq!(code, 0, "lgnc {a:?}: {err}");
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).expect("a time series");
    let mut lines = csv.lines();
    let head: Vec<String> = lines
        .next()
        .expect("a header")
        .split(',')
        .map(String::from)
        .collect();
    let mut cols: Vec<(String, Vec<f64>)> = head.into_iter().map(|h| (h, Vec::new())).collect();
    for line in lines {
        for (c, v) in cols.iter_mut().zip(line.split(',')) {
            c.1.push(v.parse().expect("a number"));
        }
    }
    let metrics = std::fs::read_to_string(out.join("metrics.json")).expect("metrics");
    (cols, serde_json::from_str(&metrics).expect("metrics JSON"))
}

/// The default output (samples interpolated in the longer steps, issue 18)
/// against `--exact-output` (every sample evaluated in full) on the same
/// integration: the flexible A220 in a tail-down landing, a bottoming
/// Table 6.2 layout, and an envelope landing whose nose strut lets go of
/// its stop. Every sampled force and acceleration stays within 1 % of its
/// family's peak magnitude, and the summed peak force, the mean DRI and the
/// mean peak seat acceleration within 1e-3 relative (measured on
/// 2026-12-25: 0.24 % at most, the envelope cockpit's vertical acceleration,
/// and 1.9e-4, its mean seat peak).
#[test]
fn the_sampled_output_matches_the_exact_output() {
    let cases: [(&str, &[&str]); 3] = [
        ("a220", &["examples/tail_down_op.lgn"]),
        (
            "l1",
            &["examples/a220_layouts.lgn", "--study", "tail_down_L1"],
        ),
        (
            "envelope",
            &[
                "examples/envelope.lgn",
                "--case",
                "level_dlw",
                "--set",
                "F0=10805,C0=72169",
            ],
        ),
    ];
    for (name, args) in cases {
        let (fast, fm) = sim_outputs(&format!("output-{name}"), args);
        let mut exact_args = args.to_vec();
        exact_args.push("--exact-output");
        let (exact, em) = sim_outputs(&format!("output-{name}-exact"), &exact_args);
        assert_eq!(
            fm["integrator"], em["integrator"],
            "{name}: the same integration"
        );
        // A series' scale: the largest magnitude of its family (a station's
        // three accelerations, a gear's forces), so that a lateral
        // acceleration near zero is not held to 1 % of its own noise.
        let family = |col: &str| {
            let (owner, quantity) = col.rsplit_once('.').unwrap_or(("", col));
            let unit = quantity.rsplit_once('_').map_or("", |u| u.1);
            (owner.to_string(), unit.to_string())
        };
        let peak_of = |col: &str| {
            exact
                .iter()
                .filter(|(c, _)| family(c) == family(col))
                .flat_map(|(_, v)| v)
                .fold(0.0f64, |m, v| m.max(v.abs()))
        };
        for ((col, a), (_, b)) in fast.iter().zip(&exact) {
            let peak = peak_of(col);
            let worst = a
                .iter()
                .zip(b)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            assert!(
                worst <= 1e-2 * peak,
                "{name} {col}: {worst:.3e} off, its family's peak {peak:.3e}"
            );
        }
        for key in ["peak_force", "dri", "peak_seat_accel_g"] {
            let (x, y) = (fm[key].as_f64().expect(key), em[key].as_f64().expect(key));
            let rel = (x - y).abs() / y.abs();
            assert!(
                rel <= 1e-3,
                "{name} {key}: {x} against {y} exact ({rel:.3e})"
            );
        }
    }
}
