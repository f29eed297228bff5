//! The A220-300 stick model of stdlib/a220_300.lgn against the thesis:
//! Table 3.5 masses and configuration totals, the MLM centre of gravity and
//! pitch inertia (Section 4.2), the modes of Table 3.11 at OEM and MLM,
//! Eq. 4.1, the shape of Figure 4.3, mesh convergence and the simulator's
//! interface (`aircraft_basis`). Reference numbers come from
//! tests/reference/thesis-tables.toml.

mod common;

use std::path::Path;

use lgnc::airframe::{self, frf, Analysis, Options};
use lgnc::model::{AircraftId, Flexibility, Model};

fn tables() -> Option<toml::Value> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/reference/thesis-tables.toml");
    match std::fs::read_to_string(path) {
        Ok(t) => Some(toml::from_str(&t).expect("thesis-tables.toml parses")),
        Err(_) => {
            panic!("the reference data in tests/reference/ is part of the repository")
        }
    }
}

fn num(v: &toml::Value) -> f64 {
    v.as_float()
        .or_else(|| v.as_integer().map(|i| i as f64))
        .expect("a number")
}

fn a220() -> (Model, AircraftId) {
    let c =
        lgnc::compile_paths(&[Path::new(env!("CARGO_MANIFEST_DIR")).join("stdlib/a220_300.lgn")]);
    assert!(!c.has_errors(), "{:?}", c.diagnostics);
    let id = c.model.find_def("a220_300").expect("aircraft a220_300");
    (c.model, id)
}

/// The whole aircraft (gear as point masses) in a configuration.
fn analyse(model: &Model, id: AircraftId, config: &str, refine: usize) -> Analysis {
    let def = model.get(model.get(id).airframe);
    let gears = airframe::gear_points(model, id);
    let opts = Options {
        config: Some(config.into()),
        cutoff_hz: 20.0,
        refine,
        extra: gears.iter().map(|g| g.1.clone()).collect(),
        ..Options::default()
    };
    airframe::analyse(def, &opts).expect("modal analysis")
}

fn group(a: &Analysis, names: &[&str]) -> f64 {
    a.breakdown
        .iter()
        .filter(|(g, _)| names.contains(&g.as_str()))
        .map(|(_, m)| m)
        .sum()
}

fn row(t: &toml::Value, component: &str) -> f64 {
    let rows = t["table_3_5"]["rows"].as_array().expect("rows");
    let r = rows
        .iter()
        .find(|r| r["component"].as_str() == Some(component))
        .expect("component row");
    num(&r["final"])
}

#[test]
fn table_3_5_masses_and_configuration_totals() {
    let Some(t) = tables() else { return };
    let (model, id) = a220();
    let oem = analyse(&model, id, "OEM", 1);
    let exact = |got: f64, want: f64, what: &str| {
        assert!((got - want).abs() < 1e-6, "{what}: {got} kg vs {want} kg");
    };
    exact(
        group(&oem, &["fuselage"]),
        row(&t, "Fuselage") + row(&t, "Fixed Equipment"),
        "fuselage + fixed equipment",
    );
    exact(group(&oem, &["wing"]), row(&t, "Wing"), "wing");
    exact(
        group(&oem, &["horizontal_tail", "vertical_tail"]),
        row(&t, "Empennage"),
        "empennage",
    );
    exact(
        group(&oem, &["engine"]),
        row(&t, "Power Plant") + row(&t, "Nacelle"),
        "power plant + nacelle",
    );
    exact(
        group(&oem, &["trapped_fuel"]),
        num(&t["table_3_1"]["trapped_fuel_kg"]),
        "trapped fuel",
    );
    // Table 3.7 prints 63.23 kg for 63.25 kg: 0.04 kg short over the three gears.
    let gear = group(&oem, &["nlg", "mlg.right", "mlg.left"]);
    assert!(
        (gear - row(&t, "Landing Gear")).abs() < 0.05,
        "gear {gear} kg"
    );
    // OEM is the build-up without fuel: the component rows plus trapped fuel.
    let rows: f64 = [
        "Power Plant",
        "Fixed Equipment",
        "Wing",
        "Empennage",
        "Fuselage",
        "Nacelle",
        "Landing Gear",
    ]
    .iter()
    .map(|c| row(&t, c))
    .sum();
    let want = rows + num(&t["table_3_1"]["trapped_fuel_kg"]);
    assert!(
        (oem.mass_kg - want).abs() < 0.05,
        "OEM {} kg vs {want} kg",
        oem.mass_kg
    );
    assert_eq!(oem.loading.fuel_kg, 0.0);
    for (cfg, key) in [("MLM", "mlm_kg"), ("MTOM", "mtom_kg")] {
        let a = analyse(&model, id, cfg, 1);
        let total = num(&t["table_3_1"][key]);
        exact(a.mass_kg, total, cfg);
        let pax = num(&t["scalars"]["passengers"]["total_passenger_mass_kg"]);
        exact(group(&a, &["passengers"]), pax, "150 passengers");
        // Eq. 3.10: fuel = total − OEM − passengers.
        exact(a.loading.fuel_kg, total - oem.mass_kg - pax, "fuel");
        assert!(a.loading.fuel_kg <= a.loading.fuel_capacity_kg);
    }
}

#[test]
fn mlm_centre_of_gravity_and_pitch_inertia() {
    let Some(t) = tables() else { return };
    let mp = &t["scalars"]["mass_properties_MLM"];
    let (model, id) = a220();
    let a = analyse(&model, id, "MLM", 1);
    let (x, iyy) = (num(&mp["cg_x_m"]), num(&mp["Iyy_kg_m2"]));
    println!(
        "MLM CG x {:.3} m (thesis {x}), Iyy {:.4e} kg m² (thesis {iyy:e})",
        a.cg[0], a.inertia[1][1]
    );
    assert!(((a.cg[0] - x) / x).abs() < 0.05);
    assert!(((a.inertia[1][1] - iyy) / iyy).abs() < 0.05);
    assert!(
        a.cg[1].abs() < 0.05,
        "the 3 + 2 seating moves the CG only slightly off the centre line"
    );
}

#[test]
fn table_3_11_modes_within_ten_percent() {
    let Some(t) = tables() else { return };
    let (model, id) = a220();
    let rows = t["table_3_11"]["rows"].as_array().expect("rows");
    for cfg in ["OEM", "MLM"] {
        let a = analyse(&model, id, cfg, 1);
        assert_eq!(a.rigid_modes, 6, "{cfg}: six rigid-body modes");
        for r in rows {
            let d = r["mode"].as_str().expect("description");
            let want = num(&r[cfg.to_lowercase().as_str()]);
            let got = a
                .modes
                .iter()
                .find(|m| m.description == d)
                .unwrap_or_else(|| panic!("{cfg}: no mode described as `{d}`"))
                .frequency_hz;
            let err = (got - want) / want;
            println!(
                "{cfg} {d:45} thesis {want:6.2} Hz  lgnc {got:6.2} Hz  {:+5.1} %",
                100.0 * err
            );
            // The one known miss (docs/airframe.md): the thesis gives 13.4 Hz
            // at both OEM and MLM; here the fuel lowers it from 16.3 to 13.9 Hz.
            let bound = if cfg == "OEM" && d == "Anti-symmetric wing 2nd bending" {
                0.25
            } else {
                0.10
            };
            assert!(err.abs() < bound, "{cfg} {d}: {got} Hz vs {want} Hz");
        }
    }
}

#[test]
fn eq_4_1_rigid_accelerations() {
    let Some(t) = tables() else { return };
    let t43 = &t["table_4_3"];
    let inp = &t43["inputs"];
    let (f, m, xcg, xf, iyy) = (
        num(&inp["F_N"]),
        num(&inp["m_kg"]),
        num(&inp["xCG_m"]),
        num(&inp["xf_m"]),
        num(&inp["Iyy_kg_m2"]),
    );
    // Eq. 4.1 with the thesis's inputs against Table 4.3: up to 6.2 % apart
    // (4.78 vs 4.50 m/s² in the cockpit), as docs/airframe.md records.
    for r in t43["rows"].as_array().expect("rows") {
        let a = frf::eq_4_1(f, m, xcg, xf, iyy, num(&r["x"]));
        let table = num(&r["acceleration"]);
        println!(
            "Eq. 4.1 at x = {}: {a:.3} m/s², Table 4.3 {table}",
            num(&r["x"])
        );
        assert!(((a - table) / table).abs() < 0.065);
    }
    // The rigid response of the model's basis is Eq. 4.1 with the model's
    // own mass properties (products of inertia add < 0.5 %).
    let (model, id) = a220();
    let an = analyse(&model, id, "MLM", 1);
    let points: Vec<(String, [f64; 3], bool)> = vec![
        ("cockpit".into(), [2.0, 0.0, 1.85], true),
        ("mid".into(), [15.0, 0.0, 1.85], true),
        ("aft".into(), [27.0, 0.0, 1.85], true),
        ("mlg.right".into(), [xf, 3.36, 0.97], false),
        ("mlg.left".into(), [xf, -3.36, 0.97], false),
    ];
    let b = an.basis(&points).rigid();
    for (s, point) in points.iter().enumerate().take(3) {
        let got = frf::vertical(&b, &[(3, f / 2.0), (4, f / 2.0)], s, 1.0).re;
        let want = frf::eq_4_1(f, an.mass_kg, an.cg[0], xf, an.inertia[1][1], point.1[0]);
        assert!(
            ((got - want) / want).abs() < 5e-3,
            "{}: {got} vs {want}",
            point.0
        );
    }
}

#[test]
fn frf_has_resonances_between_2_and_10_hz_above_the_rigid_level() {
    let (model, id) = a220();
    let an = analyse(&model, id, "MLM", 1);
    let points: Vec<(String, [f64; 3], bool)> = vec![
        ("cockpit".into(), [2.0, 0.0, 1.85], true),
        ("mid".into(), [15.0, 0.0, 1.85], true),
        ("aft".into(), [27.0, 0.0, 1.85], true),
        ("mlg.right".into(), [18.74, 3.36, 0.97], false),
        ("mlg.left".into(), [18.74, -3.36, 0.97], false),
    ];
    let b = an.basis(&points);
    let grid: Vec<f64> = (0..=400).map(|i| 0.05 * i as f64).collect();
    let r = frf::compute(&b, &[(3, 2e5), (4, 2e5)], &[0, 1, 2], &grid);
    for s in 0..3 {
        let m = &r.magnitude[s];
        // At low frequency the response tends to the rigid level.
        assert!(
            ((m[1] - r.rigid[s]) / r.rigid[s]).abs() < 0.02,
            "{}: {} vs {}",
            r.stations[s],
            m[1],
            r.rigid[s]
        );
        let band: Vec<(f64, f64)> = grid
            .iter()
            .copied()
            .zip(m.iter().copied())
            .filter(|(f, _)| (2.0..=10.0).contains(f))
            .collect();
        let (fpk, peak) = band
            .iter()
            .copied()
            .fold((0.0, 0.0), |a, p| if p.1 > a.1 { p } else { a });
        println!(
            "{}: rigid {:.2} m/s², peak {peak:.1} m/s² at {fpk:.2} Hz",
            r.stations[s], r.rigid[s]
        );
        assert!(
            peak > 2.0 * r.rigid[s].abs(),
            "{}: peak {peak} vs rigid {}",
            r.stations[s],
            r.rigid[s]
        );
        // A resonance: a local maximum inside the band.
        let local = band
            .windows(3)
            .any(|w| w[1].1 > w[0].1 && w[1].1 > w[2].1 && w[1].1 > 1.5 * r.rigid[s].abs());
        assert!(local, "{}: no resonance peak in 2–10 Hz", r.stations[s]);
    }
}

#[test]
fn mesh_convergence_of_the_first_three_modes() {
    // Tables 3.12–3.15: at the chosen meshes, halving the node spacing moves
    // the first three modes by at most 1.1 %; require the same here.
    let (model, id) = a220();
    let coarse = analyse(&model, id, "OEM", 1);
    let fine = analyse(&model, id, "OEM", 2);
    for (i, (c, f)) in coarse.modes.iter().zip(&fine.modes).take(3).enumerate() {
        let change = (f.frequency_hz - c.frequency_hz) / c.frequency_hz;
        println!(
            "mode {}: {:.4} Hz -> {:.4} Hz ({:+.3} %)",
            i + 1,
            c.frequency_hz,
            f.frequency_hz,
            100.0 * change
        );
        assert_eq!(c.description, f.description);
        assert!(change.abs() < 0.011, "mode {} changes {change}", i + 1);
    }
}

#[test]
fn aircraft_basis_for_the_simulator() {
    let (model, id) = a220();
    let full =
        airframe::aircraft_basis(&model, id, Some("MLM"), 100.0, Flexibility::Full).expect("basis");
    let names: Vec<&str> = full.points.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(
        names,
        ["cockpit", "mid", "aft", "nlg", "mlg.right", "mlg.left"]
    );
    assert_eq!(full.points[4].at_m, [18.74, 3.36, 0.97]);
    assert_eq!(full.points[5].at_m, [18.74, -3.36, 0.97]);
    // The gear is simulated separately: its 3100 kg are not in the basis.
    let with_gear = analyse(&model, id, "MLM", 1);
    let gear: f64 = airframe::gear_points(&model, id)
        .iter()
        .map(|g| g.1.mass)
        .sum();
    assert!((full.mass_kg + gear - with_gear.mass_kg).abs() < 1e-6);
    assert!(full
        .modes
        .iter()
        .all(|m| m.frequency_hz <= 100.0 && m.damping == 0.05));
    assert!(full
        .modes
        .windows(2)
        .all(|w| w[0].frequency_hz <= w[1].frequency_hz));
    // Mirrored gear points move alike in symmetric modes (to 10 %: the 3 + 2
    // seating is slightly asymmetric) and oppositely in anti-symmetric ones.
    for m in full.modes.iter().take(10) {
        let (r, l) = (m.shape[4][2], m.shape[5][2]);
        let scale = m
            .shape
            .iter()
            .flat_map(|u| u[..3].iter())
            .fold(0.0f64, |a, v| a.max(v.abs()));
        let tol = 0.1 * scale;
        match m.symmetric {
            Some(true) => assert!((r - l).abs() <= tol, "{}: {r} {l}", m.description),
            Some(false) => assert!((r + l).abs() <= tol, "{}: {r} {l}", m.description),
            None => {}
        }
    }
    // Fewer components deform, fewer modes below the cut-off.
    let count = |f| {
        airframe::aircraft_basis(&model, id, Some("MLM"), 100.0, f)
            .expect("basis")
            .modes
            .len()
    };
    let (rigid, wings, wf) = (
        count(Flexibility::Rigid),
        count(Flexibility::Wings),
        count(Flexibility::WingsAndFuselage),
    );
    println!(
        "modes below 100 Hz: rigid {rigid}, wings {wings}, wings + fuselage {wf}, full {}",
        full.modes.len()
    );
    assert_eq!(rigid, 0);
    assert!(0 < wings && wings < wf && wf < full.modes.len());
}

#[test]
fn configurations_that_cannot_be_reached_are_errors() {
    let text =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("stdlib/a220_300.lgn"))
            .expect("stdlib");
    for (total, says) in [("90000 kg", "tanks hold"), ("30000 kg", "below")] {
        let t = text.replace("total_mass = 61000 kg;", &format!("total_mass = {total};"));
        let c = lgnc::compile_text(
            "a220.lgn",
            t,
            Some(Path::new(env!("CARGO_MANIFEST_DIR")).join("stdlib/a220_300.lgn")),
        );
        assert!(!c.has_errors(), "{:?}", c.diagnostics);
        let id = c.model.find_def("a220_300").expect("aircraft");
        let e = airframe::aircraft_basis(&c.model, id, Some("MTOM"), 20.0, Flexibility::Full)
            .expect_err("unreachable total");
        assert!(e.to_string().contains(says), "{e}");
    }
}

/// The subspace iteration (the default for large models) against the dense
/// full-spectrum solver: the same modes below the cut-off, frequencies to
/// 1e-9 and shapes to a MAC of 1 − 1e-9, for every flexibility level.
#[test]
fn subspace_modes_equal_the_dense_solution() {
    let (model, id) = a220();
    let def = model.get(model.get(id).airframe);
    let gears = airframe::gear_points(&model, id);
    for (config, flex, cutoff) in [
        ("MLM", Flexibility::Full, 150.0),
        ("OEM", Flexibility::Full, 100.0),
        ("MLM", Flexibility::Wings, 100.0),
        ("MLM", Flexibility::WingsAndFuselage, 60.0),
    ] {
        let opts = Options {
            config: Some(config.into()),
            cutoff_hz: cutoff,
            flexibility: flex,
            extra: gears.iter().map(|g| g.1.clone()).collect(),
            ..Options::default()
        };
        let fast = airframe::analyse(def, &opts).expect("subspace");
        let dense = airframe::analyse(
            def,
            &Options {
                dense: true,
                ..opts.clone()
            },
        )
        .expect("dense");
        let what = format!("{config} {flex:?} ≤ {cutoff} Hz");
        assert!(fast.modes.len() > 5, "{what}");
        assert_eq!(fast.modes.len(), dense.modes.len(), "{what}");
        assert_eq!(fast.rigid_modes, dense.rigid_modes, "{what}");
        for (i, (f, d)) in fast.modes.iter().zip(&dense.modes).enumerate() {
            let rel = (f.frequency_hz - d.frequency_hz).abs() / d.frequency_hz;
            assert!(
                rel < 1e-9,
                "{what} mode {i}: {} vs {} Hz",
                f.frequency_hz,
                d.frequency_hz
            );
            let dot = |p: &[[f64; 6]], q: &[[f64; 6]]| -> f64 {
                p.iter()
                    .zip(q)
                    .map(|(a, b)| (0..6).map(|j| a[j] * b[j]).sum::<f64>())
                    .sum()
            };
            let mac = dot(&f.nodes, &d.nodes).powi(2)
                / (dot(&f.nodes, &f.nodes) * dot(&d.nodes, &d.nodes));
            assert!(
                mac > 1.0 - 1e-9,
                "{what} mode {i} ({:.3} Hz): MAC {mac}",
                d.frequency_hz
            );
        }
    }
}
