//! Gear roles (issue 16, item 3): the default rule and a stated `role` in
//! the checked model, and what a landing aggregates: a single centre-line
//! gear is a main gear with finite metrics and cost; a gear that does not
//! stroke reports no stroke and no efficiency and stays out of the sums.

use lgnc::model::{AircraftDef, GearRole, Model};
use lgnc::sim::{prepare, run, SimOptions, SimResult, STROKE_THRESHOLD_M};

fn compile_file(file: &str) -> Model {
    let c = lgnc::compile_paths(&[file.into()]);
    assert!(!c.has_errors(), "{file} does not compile");
    c.model
}

fn compile_src(src: &str) -> Model {
    let c = lgnc::compile_text("roles.lgn", src.to_string(), None);
    assert!(!c.has_errors(), "the source does not compile");
    c.model
}

/// Each gear of aircraft `name` with its role, by gear name.
fn roles(m: &Model, name: &str) -> Vec<(String, GearRole)> {
    let ac = m.get(m.find_def::<AircraftDef>(name).expect("aircraft"));
    assert_eq!(ac.gears.len(), ac.roles.len(), "one role per gear");
    ac.gears
        .iter()
        .zip(&ac.roles)
        .map(|(g, r)| (m.item(*g).name.clone(), *r))
        .collect()
}

fn simulate(file: &str, study: &str) -> SimResult {
    let m = compile_file(file);
    let p = prepare(
        &m,
        m.find_def(study).expect("study"),
        &SimOptions::default(),
    )
    .expect("prepares");
    run(&p).expect("simulates")
}

#[test]
fn the_a220_keeps_a_nose_gear_and_mirrored_mains() {
    let m = compile_src("use std::a220_300::a220_300;\n");
    assert_eq!(
        roles(&m, "a220_300"),
        [
            ("nlg".into(), GearRole::Nose),
            ("mlg".into(), GearRole::Main)
        ]
    );
}

#[test]
fn a_stated_role_is_honoured_on_the_centre_line() {
    let src = "use std::a220_300::{a220_300_airframe, nlg};
use std::tyres::{mlg as mlg_tyre};
use std::struts::oleo;

gear centre {
    attach = (18.74 m, 0 m, 0.97 m);
    role = main;
    stroke = 0.5 m;
    attachment_stiffness = 1e5 N*m/deg;
    masses { body = 570.6 kg; piston = 285.3 kg; axle = 285.3 kg; }
    tyres = [mlg_tyre at y = 0.45 m, mlg_tyre at y = -0.45 m];
    wheel_mass = 126.9 kg;
    wheel_inertia = 14.72 kg*m^2;
    strut = oleo(F0 = 10805 N, C0 = 25294 N*s^2/m^2);
}

aircraft bicycle {
    airframe = a220_300_airframe;
    gears = [nlg, centre];
}
";
    let m = compile_src(src);
    // Unstated, both centre-line gears would be nose (E0731).
    assert_eq!(
        roles(&m, "bicycle"),
        [
            ("nlg".into(), GearRole::Nose),
            ("centre".into(), GearRole::Main)
        ]
    );
    // A stated `tail` is honoured on a third, centre-line gear aft.
    let tail = src
        .replace("gear centre", "gear tail_wheel")
        .replace("role = main", "role = tail")
        .replace("18.74 m, 0 m", "30 m, 0 m")
        .replace("nlg};", "nlg, mlg};")
        .replace("[nlg, centre]", "[nlg, tail_wheel, mlg]");
    assert_eq!(
        roles(&compile_src(&tail), "bicycle"),
        [
            ("nlg".into(), GearRole::Nose),
            ("tail_wheel".into(), GearRole::Tail),
            ("mlg".into(), GearRole::Main)
        ]
    );
}

#[test]
fn a_single_centre_line_gear_is_main_with_finite_metrics() {
    let m = compile_file("tests/sim/single_gear.lgn");
    assert_eq!(roles(&m, "single_ac"), [("centre".into(), GearRole::Main)]);
    let r = simulate("tests/sim/single_gear.lgn", "single_drop");
    let g = &r.gears[0];
    assert_eq!((g.role, g.main, g.stroked), (GearRole::Main, true, true));
    // The main gears' sum is this gear: a ~29 t drop at 3.05 m/s on the OP
    // strut peaks near 0.56 MN (2 % covers integrator settings).
    assert_eq!(r.peak_force_n, g.peak_force_n);
    assert!(
        (r.peak_force_n - 5.56e5).abs() < 0.02 * 5.56e5,
        "peak force {} N",
        r.peak_force_n
    );
    let eta = r.stroke_efficiency.expect("a stroke efficiency");
    assert!(eta > 0.0 && eta <= 1.0, "η_s = {eta}");
    assert_eq!(Some(eta), g.stroke_efficiency);
    assert!(
        g.max_stroke_m > 0.3 && g.max_stroke_m < 0.5,
        "{} m",
        g.max_stroke_m
    );
    let cost = r.cost.expect("a cost");
    assert!(cost.is_finite() && cost > 0.0, "cost {cost}");
}

#[test]
fn a_gear_that_does_not_stroke_stays_out_of_the_sums() {
    // Tail-down Case 4 on the rigid A220: the nose gear hangs in the air.
    let r = simulate("tests/sim/rigid.lgn", "rigid_case4");
    let nose = r.gears.iter().find(|g| g.name == "nlg").expect("nlg");
    assert_eq!(
        (nose.role, nose.main, nose.stroked),
        (GearRole::Nose, false, false)
    );
    assert_eq!(nose.max_stroke_m, 0.0);
    assert_eq!(nose.stroke_efficiency, None);
    assert!(nose.peak_force_n >= 0.0, "{} N", nose.peak_force_n);
    let mains: Vec<_> = r
        .gears
        .iter()
        .filter(|g| g.role == GearRole::Main)
        .collect();
    assert_eq!(mains.len(), 2);
    for g in &mains {
        assert!(g.stroked && g.max_stroke_m > STROKE_THRESHOLD_M);
    }
    // Exact: the same sum and mean, in gear order, as the simulator forms.
    assert_eq!(
        r.peak_force_n,
        mains.iter().map(|g| g.peak_force_n).sum::<f64>()
    );
    let eta: f64 = mains
        .iter()
        .filter_map(|g| g.stroke_efficiency)
        .sum::<f64>()
        / 2.0;
    assert_eq!(r.stroke_efficiency, Some(eta));
    assert!(r.cost.is_some_and(f64::is_finite));
}
