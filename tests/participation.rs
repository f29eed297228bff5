//! Issue 22, items 2 and 3: the modal participation of a landing. The parts
//! of each station's acceleration add up to it (peak, DRI, energy); the
//! sampled DRI is the station's DRI; the rigid body's coupling is Eq. 4.1;
//! recording the modes changes no result; `lgnc sim --participation` prints
//! the breakdown and refuses a multi-case run without `--case`.

mod common;
use common::lgnc;

use lgnc::sim::participation::breakdown;
use lgnc::sim::{prepare, run, SimOptions};

const FIXTURE: &str = "tests/sim/flexible.lgn";

fn landing(record_modes: bool) -> (lgnc::sim::Prepared, lgnc::sim::SimResult) {
    let c = lgnc::compile_paths(&[FIXTURE.into()]);
    assert!(!c.has_errors(), "{FIXTURE} does not compile");
    let id = c.model.find_def("flex_case4").expect("study");
    let o = SimOptions {
        record_modes,
        ..Default::default()
    };
    let p = prepare(&c.model, id, &o).expect("prepares");
    let r = run(&p).expect("lands");
    (p, r)
}

#[test]
fn the_parts_add_up_to_each_station() {
    let (p, r) = landing(true);
    let b = breakdown(&p, &r).expect("modes recorded");
    assert_eq!(b.modes.len(), p.aircraft.modes.len());
    assert!(!b.modes.is_empty());
    let comfort = &r.comfort.as_ref().expect("comfort").0;
    for (st, m) in b.stations.iter().zip(comfort) {
        let all = || std::iter::once(&st.rigid_body).chain(st.modes.iter().map(|m| &m.share));
        let at_peak: f64 = all().map(|s| s.at_peak_m_s2).sum();
        let dri: f64 = all().map(|s| s.dri).sum();
        let energy: f64 = all().map(|s| s.energy_share).sum();
        assert!(
            (at_peak - st.peak_m_s2).abs() <= 1e-9 * st.peak_m_s2.abs(),
            "{}",
            st.station
        );
        assert!((dri - st.dri).abs() <= 1e-9 * st.dri, "{}", st.station);
        assert!((energy - 1.0).abs() <= 1e-9, "{}: {energy}", st.station);
        // The sampled maximum of the spine's compression against the DRI
        // found inside the step: the same to the sampling at 1 kHz.
        assert!(
            (st.dri - m.dri).abs() <= 1e-3 * m.dri,
            "{}: {} against {}",
            st.station,
            st.dri,
            m.dri
        );
        // The fixture's modes move the stations: some mode has a share.
        assert!(
            st.modes.iter().any(|m| m.share.dri.abs() > 1e-3 * st.dri),
            "{}",
            st.station
        );
    }
}

/// Eq. 4.1 in three dimensions for the fixture's diagonal inertia: a unit
/// vertical force at the main-gear attachments gives the station
/// 1/m + ρ_gear,x ρ_station,x / Iyy (positions relative to the CG).
#[test]
fn the_rigid_coupling_is_eq_4_1() {
    let (p, r) = landing(true);
    let b = breakdown(&p, &r).expect("modes recorded");
    let a = &p.aircraft;
    let mains: Vec<_> = a
        .gears
        .iter()
        .filter(|g| g.gear.role == lgnc::model::GearRole::Main)
        .collect();
    let gx = mains.iter().map(|g| g.rho0[0]).sum::<f64>() / mains.len() as f64;
    for (st, slot) in b.stations.iter().zip(&a.stations) {
        let hand = 1.0 / a.mass_kg + gx * slot.rho0[0] / a.inertia[1][1];
        let got = st.rigid_coupling_per_kg;
        assert!(
            (got - hand).abs() <= 1e-9 * hand.abs(),
            "{}: {got} against {hand}",
            st.station
        );
    }
}

#[test]
fn recording_the_modes_changes_no_result() {
    let (p0, plain) = landing(false);
    let (_, recorded) = landing(true);
    assert!(breakdown(&p0, &plain).is_none());
    assert_eq!(
        plain.peak_force_n.to_bits(),
        recorded.peak_force_n.to_bits()
    );
    assert_eq!(
        plain.cost.map(f64::to_bits),
        recorded.cost.map(f64::to_bits)
    );
    assert_eq!(plain.stations, recorded.stations);
}

#[test]
fn the_cli_prints_the_breakdown() {
    let (code, out, err) = lgnc(&["sim", FIXTURE, "--participation"]);
    assert_eq!(code, 0, "{err}");
    for heading in [
        "modal participation",
        "station cockpit:",
        "rigid body",
        "gear mlg.right:",
        "modes the landing excites most",
    ] {
        assert!(out.contains(heading), "no `{heading}` in\n{out}");
    }
    let (code, out, err) = lgnc(&["sim", FIXTURE, "--participation", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let doc: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    let stations = doc["participation"]["stations"]
        .as_array()
        .expect("stations");
    assert_eq!(stations.len(), 3);
    assert!(
        stations[0]["modes"][0]["coupling_per_kg"].is_f64(),
        "{}",
        stations[0]
    );
    let (code, _, err) = lgnc(&["sim", "examples/envelope.lgn", "--participation"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--case"), "{err}");
    // A drop-test rig has no modes to split: refused, not ignored.
    let args = [
        "sim",
        "examples/drop_test.lgn",
        "--study",
        "mlg_drop",
        "--participation",
    ];
    let (code, _, err) = lgnc(&args);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("E0767") && err.contains("--participation"),
        "{err}"
    );
}
