//! Positive-realness: a table of hand-built cases with their verdict and
//! reason (PR, RHP pole, double jω-axis pole, negative residue, negative real
//! part in a band only, degree difference 2, j-axis zeros, touching Re = 0,
//! lossless functions).

use lgnc::algebra::{Poly, Rational};
use lgnc::pr::{certify, structural_cause, PrError};

fn p(c: &[f64]) -> Poly {
    Poly::new(c.to_vec())
}

fn q(num: Poly, den: Poly) -> Rational {
    Rational::new(num, den)
}

#[derive(Debug)]
enum Want {
    /// PR; Brune points (rad/s) and whether lossless.
    Pr(&'static [f64], bool),
    Degree,
    RhpPole,
    RhpZeroOrBand,
    AxisMultiple,
    Residue,
    Band(f64, f64),
    AnyError,
}

fn check(name: &str, f: Rational, want: Want) {
    let r = certify(&f);
    let ok = match (&want, &r) {
        (Want::Pr(brune, lossless), Ok(c)) => {
            c.lossless == *lossless
                && c.brune_points.len() == brune.len()
                && c.brune_points
                    .iter()
                    .zip(brune.iter())
                    .all(|(a, b)| (a - b).abs() < 1e-9 * b.max(1.0))
        }
        (Want::Degree, Err(PrError::DegreeDifference { .. })) => true,
        (Want::RhpPole, Err(PrError::RightHalfPlanePole { .. })) => true,
        (
            Want::RhpZeroOrBand,
            Err(PrError::RightHalfPlaneZero { .. } | PrError::NegativeRealPart { .. }),
        ) => {
            matches!(
                structural_cause(&f),
                Some(PrError::RightHalfPlaneZero { .. })
            )
        }
        (Want::AxisMultiple, Err(e)) => {
            matches!(e, PrError::MultipleAxisPole { .. })
                || matches!(structural_cause(&f), Some(PrError::MultipleAxisPole { .. }))
        }
        (Want::Residue, Err(PrError::NegativeResidue { .. })) => true,
        (Want::Band(lo, hi), Err(PrError::NegativeRealPart { from, to, .. })) => {
            (from - lo).abs() < 1e-6 && (to - hi).abs() < 1e-6
        }
        (Want::AnyError, Err(_)) => true,
        _ => false,
    };
    assert!(ok, "{name}: wanted {want:?}, got {r:?}");
}

#[test]
fn positive_real_table() {
    let sqrt2 = 2f64.sqrt();
    // PR functions.
    check(
        "Brune biquad (s²+s+1)/(s²+s+4), Re touches 0 at √2",
        q(p(&[1.0, 1.0, 1.0]), p(&[4.0, 1.0, 1.0])),
        Want::Pr(&[std::f64::consts::SQRT_2], false),
    );
    check(
        "spring 2/s",
        q(p(&[2.0]), p(&[0.0, 1.0])),
        Want::Pr(&[], true),
    );
    check("damper 3", q(p(&[3.0]), p(&[1.0])), Want::Pr(&[], false));
    check(
        "inerter 5s",
        q(p(&[0.0, 5.0]), p(&[1.0])),
        Want::Pr(&[], true),
    );
    check(
        "open circuit 0",
        q(Poly::zero(), p(&[1.0])),
        Want::Pr(&[], true),
    );
    check(
        "(s+2)/(s+1)",
        q(p(&[2.0, 1.0]), p(&[1.0, 1.0])),
        Want::Pr(&[], false),
    );
    check(
        "(s+1)/(s+2)",
        q(p(&[1.0, 1.0]), p(&[2.0, 1.0])),
        Want::Pr(&[], false),
    );
    let rc_num = &p(&[1.0, 1.0]) * &p(&[3.0, 1.0]);
    let rc_den = &(&p(&[0.0, 1.0]) * &p(&[2.0, 1.0])) * &p(&[4.0, 1.0]);
    check(
        "RC (s+1)(s+3)/(s(s+2)(s+4))",
        q(rc_num, rc_den),
        Want::Pr(&[], false),
    );
    check(
        "LC (s⁴+4s²+3)/(s³+2s)",
        q(p(&[3.0, 0.0, 4.0, 0.0, 1.0]), p(&[0.0, 2.0, 0.0, 1.0])),
        Want::Pr(&[], true),
    );
    check(
        "lossless (s²+1)/(s(s²+2))",
        q(p(&[1.0, 0.0, 1.0]), p(&[0.0, 2.0, 0.0, 1.0])),
        Want::Pr(&[], true),
    );
    check(
        "lossless s/(s²+1)",
        q(p(&[0.0, 1.0]), p(&[1.0, 0.0, 1.0])),
        Want::Pr(&[], true),
    );
    check(
        "jω-axis zeros (s²+1)/(s²+s+1), Re touches 0 at 1",
        q(p(&[1.0, 0.0, 1.0]), p(&[1.0, 1.0, 1.0])),
        Want::Pr(&[1.0], false),
    );
    check(
        "mechanical s(3s+2)/(s²+0.6s+0.4)",
        q(p(&[0.0, 2.0, 3.0]), p(&[0.4, 0.6, 1.0])),
        Want::Pr(&[], false),
    );
    check(
        "Foster s/(s²+1) + 1/(s+2)",
        q(p(&[1.0, 2.0, 2.0]), p(&[2.0, 1.0, 2.0, 1.0])),
        Want::Pr(&[], false),
    );
    // Not PR.
    check(
        "RHP pole 1/(s−1)",
        q(p(&[1.0]), p(&[-1.0, 1.0])),
        Want::RhpPole,
    );
    check(
        "RHP zero (s−1)/(s+2)",
        q(p(&[-1.0, 1.0]), p(&[2.0, 1.0])),
        Want::RhpZeroOrBand,
    );
    check(
        "RHP zeros (s²−s+1)/(s²+s+1)",
        q(p(&[1.0, -1.0, 1.0]), p(&[1.0, 1.0, 1.0])),
        Want::RhpZeroOrBand,
    );
    check(
        "RHP zero (s−1)/s",
        q(p(&[-1.0, 1.0]), p(&[0.0, 1.0])),
        Want::RhpZeroOrBand,
    );
    check(
        "double pole at 0: (s+1)/s²",
        q(p(&[1.0, 1.0]), p(&[0.0, 0.0, 1.0])),
        Want::AxisMultiple,
    );
    let d2 = &p(&[0.0, 1.0]) * &p(&[1.0, 0.0, 1.0]).powi(2);
    check(
        "double jω pole (s⁴+3s²+1)/(s(s²+1)²)",
        q(p(&[1.0, 0.0, 3.0, 0.0, 1.0]), d2),
        Want::AxisMultiple,
    );
    check(
        "negative residue (s²+2)/(s(s²+1))",
        q(p(&[2.0, 0.0, 1.0]), p(&[0.0, 1.0, 0.0, 1.0])),
        Want::Residue,
    );
    check(
        "negative residue at ∞: −s",
        q(p(&[0.0, -1.0]), p(&[1.0])),
        Want::Residue,
    );
    check(
        "negative constant −1",
        q(p(&[-1.0]), p(&[1.0])),
        Want::AnyError,
    );
    check(
        "degree difference −2: 1/(s²+s+1)",
        q(p(&[1.0]), p(&[1.0, 1.0, 1.0])),
        Want::Degree,
    );
    check(
        "degree difference +2: s³/(s+1)",
        q(p(&[0.0, 0.0, 0.0, 1.0]), p(&[1.0, 1.0])),
        Want::Degree,
    );
    check(
        "band only (s²+0.01s+1)/(s²+s+4)",
        q(p(&[1.0, 0.01, 1.0]), p(&[4.0, 1.0, 1.0])),
        Want::Band(1.001_673_005_787_077, 1.996_659_167_493_523),
    );
    let n = &p(&[1.0, 0.0, 1.0]) * &p(&[2.0, 1.0]);
    let d = &p(&[2.0, 0.0, 1.0]) * &p(&[1.0, 1.0]);
    check(
        "band 1 < ω < √2: (s²+1)(s+2)/((s²+2)(s+1))",
        q(n, d),
        Want::Band(1.0, sqrt2),
    );
}

#[test]
fn brune_biquad_reference_facts() {
    // tests/reference/synthesis-notes.md §8: A(x) = (x − 2)², N + D = 2s² + 2s + 5, ω0 = √2.
    let f = q(p(&[1.0, 1.0, 1.0]), p(&[4.0, 1.0, 1.0]));
    let c = certify(&f).expect("PR");
    assert_eq!(c.brune_points.len(), 1);
    assert!((c.brune_points[0] - 2f64.sqrt()).abs() < 1e-12);
    let z = f.eval_jw(2f64.sqrt());
    assert!(
        z.re.abs() < 1e-15 && (z.im - 2f64.sqrt() / 2.0).abs() < 1e-15,
        "{z}"
    );
}

#[test]
fn verdicts_do_not_depend_on_frequency_scale() {
    // The Brune biquad with s → s/1000 and a gain of 1e5: still PR, Brune point at 1000√2.
    let f = q(p(&[1e5, 1e2, 1e-1]), p(&[4.0, 1e-3, 1e-6]));
    let c = certify(&f).expect("PR");
    assert!((c.brune_points[0] / (1000.0 * 2f64.sqrt()) - 1.0).abs() < 1e-9);
}
