//! The oleo's losses beyond the thesis's law (`recoil_orifice`, `friction`,
//! `seal_friction`, `bearing_friction`, and `std::struts::oleo_full`): under
//! a prescribed sinusoidal stroke s = A (1 − cos ωt), the loop area ∮F ds of
//! the force law equals the energy its losses dissipate, in closed form per
//! term; the bearings' normal loads are a two-support beam's.

use lgnc::lower::{force_law, ForceLaw};
use lgnc::model::Bearings;

/// The force law of `std::struts::oleo_full` at the given values.
fn oleo_full(args: &str) -> ForceLaw {
    let src = format!("use std::struts::oleo_full;\nnetwork n = oleo_full({args});\n");
    let c = lgnc::compile_text("oleo.lgn", src, None);
    assert!(!c.has_errors(), "{:?}", c.diagnostics);
    let id = c.model.find_def("n").expect("network");
    let n: &lgnc::model::NetworkDef = c.model.get(id);
    force_law(&c.model, &n.body, &[]).expect("a force law")
}

const A: f64 = 0.15;
const OMEGA: f64 = 2.0 * std::f64::consts::PI * 1.5;

/// ∮F ds over one period, by the trapezoidal rule in time on F v.
fn loop_area(law: &ForceLaw) -> f64 {
    let n = 400_000;
    let period = 2.0 * std::f64::consts::PI / OMEGA;
    let dt = period / n as f64;
    let power = |t: f64| {
        let s = A * (1.0 - (OMEGA * t).cos());
        let v = A * OMEGA * (OMEGA * t).sin();
        let a = A * OMEGA * OMEGA * (OMEGA * t).cos();
        law.force(s, v, a).expect("inside the stroke") * v
    };
    (0..n)
        .map(|i| 0.5 * (power(i as f64 * dt) + power((i + 1) as f64 * dt)) * dt)
        .sum()
}

/// ∫₀^{π/ω} (Aω sin ωt)³ dt = (4/3) A³ ω².
fn cubic_half() -> f64 {
    4.0 / 3.0 * A.powi(3) * OMEGA * OMEGA
}

#[test]
fn the_orifices_dissipate_their_closed_form() {
    // Both ways C0, extension C0 + Cr: (C0 + C0 + Cr) (4/3) A³ ω².
    let (c0, cr) = (25294.0, 40000.0);
    let law = oleo_full(&format!(
        "F0 = 10805 N, C0 = {c0} N*s^2/m^2, Cr = {cr} N*s^2/m^2"
    ));
    let want = (2.0 * c0 + cr) * cubic_half();
    let got = loop_area(&law);
    assert!((got - want).abs() < 1e-6 * want, "{got} J against {want} J");
    // The thesis's oleo alone: the gas spring gives no loop.
    let law = oleo_full(&format!("F0 = 10805 N, C0 = {c0} N*s^2/m^2"));
    let got = loop_area(&law);
    let want = 2.0 * c0 * cubic_half();
    assert!((got - want).abs() < 1e-6 * want, "{got} J against {want} J");
}

#[test]
fn the_frictions_dissipate_their_closed_form() {
    // Constant friction: 4 Ff A (the tanh smoothing takes ~(v_ε/Aω)² of it).
    let ff = 3000.0;
    let law = oleo_full(&format!("F0 = 10805 N, C0 = 0 N*s^2/m^2, Ff = {ff} N"));
    let want = 4.0 * ff * A;
    let got = loop_area(&law);
    assert!((got - want).abs() < 1e-3 * want, "{got} J against {want} J");
    // Seal friction μ F_gas: 2 μ ∫₀^{2A} F_gas ds, with
    // ∫ F0 (1 − s/st)^−γ ds = F0 st/(γ − 1) ((1 − 2A/st)^(1−γ) − 1).
    let (f0, mu, gamma, st) = (10805.0, 0.08, 1.4f64, 0.5);
    let law = oleo_full(&format!("F0 = {f0} N, C0 = 0 N*s^2/m^2, seal = {mu}"));
    let gas_work = f0 * st / (gamma - 1.0) * ((1.0 - 2.0 * A / st).powf(1.0 - gamma) - 1.0);
    let want = 2.0 * mu * gas_work;
    let got = loop_area(&law);
    assert!((got - want).abs() < 2e-3 * want, "{got} J against {want} J");
}

#[test]
fn a_seal_friction_needs_a_gas_spring() {
    let src = "use std::a220_300::a220_300;\nuse std::cases::case4;\n\
               study s {\n    aircraft = a220_300 with mlg.strut = seal_friction(0.05) || orifice(25294 N*s^2/m^2);\n    case = case4;\n}\n";
    let c = lgnc::compile_text("seal.lgn", src.to_string(), None);
    let d = c
        .diagnostics
        .iter()
        .find(|d| d.code == "E0713")
        .unwrap_or_else(|| panic!("E0713 expected: {:?}", c.diagnostics));
    let label = &d.primary.message;
    assert!(label.contains("seal friction"), "{label}");
}

#[test]
fn the_bearing_normal_loads_are_a_beams_on_two_supports() {
    // The piston overhangs by ℓ = lower − s to the axle, the bearings are
    // b = upper − lower + s apart. Moments about each bearing of a
    // transverse force T at the axle: N_upper b = T ℓ, N_lower b = T (ℓ + b).
    let b = Bearings {
        lower_m: 0.62,
        upper_m: 0.95,
    };
    let (t, s) = (4.0e4, 0.2);
    let (l, sep) = (0.62 - s, 0.95 - 0.62 + s);
    let (n_upper, n_lower) = (t * l / sep, t * (l + sep) / sep);
    let got = b.normal_load_n(s, t);
    assert!((got - (n_upper + n_lower)).abs() < 1e-9 * got, "{got}");
    // A force either way loads the bearings alike; none, not at all.
    assert_eq!(b.normal_load_n(s, -t), got);
    assert_eq!(b.normal_load_n(s, 0.0), 0.0);
    // The bearings spread as the strut strokes: the same force loads them less.
    assert!(b.normal_load_n(0.4, t) < b.normal_load_n(0.0, t));
}

#[test]
fn the_bearing_friction_dissipates_its_closed_form() {
    // μ N(s) |v| with N(s) = T (2ℓ + b)/b = T (lower + upper − s)/(upper − lower + s)
    // over the stroke out and back: 2 μ T ∫₀^{2A} (L + U − s)/(U − L + s) ds
    // = 2 μ T [2U ln((U − L + 2A)/(U − L)) − 2A].
    let (mu, t) = (0.12, 5.0e4);
    let (lo, up) = (0.62, 0.95);
    let src = format!("network n = orifice(0 N*s^2/m^2) || bearing_friction({mu});\n");
    let c = lgnc::compile_text("bearing.lgn", src, None);
    assert!(!c.has_errors(), "{:?}", c.diagnostics);
    let id = c.model.find_def("n").expect("network");
    let n: &lgnc::model::NetworkDef = c.model.get(id);
    let law = force_law(&c.model, &n.body, &[]).expect("a force law");
    let bearings = Bearings {
        lower_m: lo,
        upper_m: up,
    };
    let steps = 400_000;
    let period = 2.0 * std::f64::consts::PI / OMEGA;
    let dt = period / steps as f64;
    let power = |time: f64| {
        let s = A * (1.0 - (OMEGA * time).cos());
        let v = A * OMEGA * (OMEGA * time).sin();
        let normal = bearings.normal_load_n(s, t);
        law.force_with(s, v, 0.0, normal).expect("a force") * v
    };
    let got: f64 = (0..steps)
        .map(|i| 0.5 * (power(i as f64 * dt) + power((i + 1) as f64 * dt)) * dt)
        .sum();
    let want = 2.0 * mu * t * (2.0 * up * ((up - lo + 2.0 * A) / (up - lo)).ln() - 2.0 * A);
    assert!((got - want).abs() < 1e-3 * want, "{got} J against {want} J");
    // Without a transverse load the bearings take nothing.
    assert_eq!(law.force(0.1, 0.5, 0.0), Some(0.0));
}

#[test]
fn a_bearing_friction_needs_the_gears_bearings() {
    let src = "use std::a220_300::a220_300;\nuse std::cases::case4;\nuse std::struts::oleo;\n\
               study s {\n    aircraft = a220_300 with mlg.strut = oleo(F0 = 10805 N, C0 = 25294 N*s^2/m^2) || bearing_friction(0.1);\n    case = case4;\n}\n";
    let c = lgnc::compile_text("bearing.lgn", src.to_string(), None);
    let d = c
        .diagnostics
        .iter()
        .find(|d| d.code == "E0718")
        .unwrap_or_else(|| panic!("E0718 expected: {:?}", c.diagnostics));
    assert!(
        d.primary.message.contains("bearing friction"),
        "{}",
        d.primary.message
    );
}
