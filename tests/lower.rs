//! State-space lowering: the realisation's frequency response equals Q(jω)
//! at 200 frequencies (relative error < 1e-9) for every layout at Table 6.2's
//! values, and for 1000 random stable rational functions up to degree 10
//! (there relative to the largest of |Q|, |d0|, |b∞ ω| and 1e-6 of the peak
//! |Q| over the band: the split Q = b∞ s + d0 + Q_sp cancels where |Q| ≪ |d0|,
//! and 120 dB below the peak the coefficients' own rounding dominates).

mod common;
use common::Rng;
use std::path::Path;

use lgnc::algebra::{Poly, Rational, C64};
use lgnc::lower::state_space;

fn rel(a: C64, b: C64) -> f64 {
    (a - b).norm() / b.norm().max(1e-300)
}

fn frequencies() -> impl Iterator<Item = f64> {
    (0..200).map(|k| 10f64.powf(-2.0 + 6.0 * k as f64 / 199.0))
}

#[test]
fn every_layout_at_table_6_2_lowers_exactly() {
    let c =
        lgnc::compile_paths(&[Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/layouts.lgn")]);
    assert!(c.diagnostics.is_empty());
    let mut n = 0;
    for (id, item, _) in c.model.root_defs::<lgnc::model::NetworkDef>() {
        let q = lgnc::network::network_admittance(&c.model, id, &[])
            .expect("linear")
            .cancel();
        let ss = state_space(&q).unwrap_or_else(|e| panic!("{}: {e:?}", item.name));
        // Improper layouts (L3, L7) keep their inerter at infinity in b∞.
        if item.name == "L3_opt" || item.name == "L7_opt" {
            assert!(ss.binf > 0.0, "{}", item.name);
        }
        for w in frequencies() {
            let s = C64::new(0.0, w);
            let e = rel(ss.response(s), q.eval_c(s));
            assert!(e < 1e-9, "{} at ω = {w}: relative error {e:e}", item.name);
        }
        n += 1;
    }
    assert_eq!(n, 9);
}

#[test]
fn random_stable_functions_lower_exactly() {
    let mut rng = Rng(31);
    let mut worst: f64 = 0.0;
    for case in 0..1000 {
        let degree = 1 + (rng.next() * 10.0) as usize % 10;
        // Poles: stable real poles and complex pairs over three decades
        // (0.08–80 Hz, the band of strut networks).
        let mut den = Poly::constant(1.0);
        let mut d = 0;
        while d < degree {
            if degree - d >= 2 && rng.next() < 0.5 {
                let wn = rng.log_uniform(0.5, 500.0);
                let zeta = rng.log_uniform(0.01, 0.99);
                den = &den * &Poly::new(vec![wn * wn, 2.0 * zeta * wn, 1.0]);
                d += 2;
            } else {
                den = &den * &Poly::new(vec![rng.log_uniform(0.5, 500.0), 1.0]);
                d += 1;
            }
        }
        // Numerator of degree degree − 1, degree, or degree + 1 (an inerter at
        // infinity), from random zeros in either half-plane and a random gain.
        let nd = (degree as i64 - 1 + (rng.next() * 3.0) as i64).max(0) as usize;
        let mut num = Poly::constant((rng.next() - 0.5) * rng.log_uniform(1e-2, 1e6));
        let mut z = 0;
        while z < nd {
            let sign = if rng.next() < 0.2 { -1.0 } else { 1.0 };
            if nd - z >= 2 && rng.next() < 0.5 {
                let wn = rng.log_uniform(0.5, 500.0);
                let zeta = sign * rng.log_uniform(0.001, 0.99);
                num = &num * &Poly::new(vec![wn * wn, 2.0 * zeta * wn, 1.0]);
                z += 2;
            } else {
                num = &num * &Poly::new(vec![sign * rng.log_uniform(0.5, 500.0), 1.0]);
                z += 1;
            }
        }
        let q = Rational::new(num, den).cancel();
        let ss = state_space(&q).unwrap_or_else(|e| panic!("case {case}: {e:?}"));
        let peak = frequencies()
            .map(|w| q.eval_jw(w).norm())
            .fold(0.0, f64::max);
        for w in frequencies() {
            let s = C64::new(0.0, w);
            // Relative to the largest term of Q = b∞ s + d0 + Q_sp: where Q is far
            // smaller than d0 (a low-frequency stop band) the split itself cancels.
            let scale = (q.eval_c(s).norm() + ss.d0.abs() + ss.binf.abs() * w).max(1e-6 * peak);
            // The reference itself, Horner on expanded coefficients, is only
            // accurate to about eps · Σ|cᵢ| ωⁱ / |p(jω)| in each polynomial.
            let cond = |p: &Poly| {
                p.coeffs()
                    .iter()
                    .enumerate()
                    .map(|(i, c)| c.abs() * w.powi(i as i32))
                    .sum::<f64>()
                    / p.eval_c(s).norm()
            };
            let reference_error =
                1e3 * f64::EPSILON * (cond(&q.num) + cond(&q.den)) * q.eval_c(s).norm();
            let e = ((ss.response(s) - q.eval_c(s)).norm() - reference_error).max(0.0) / scale;
            worst = worst.max(e);
            assert!(
                e < 1e-9,
                "case {case} (degree {degree}) at ω = {w}: relative error {e:e}"
            );
        }
    }
    eprintln!("worst relative error over 1000 functions × 200 frequencies: {worst:e}");
}
