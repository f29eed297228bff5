//! `Rational` → [`PositiveReal`] certificate or [`PrError`]: decides whether
//! an admittance Q = N/D is positive-real, exactly for the `f64`
//! coefficients given (every finite `f64` is a dyadic rational).
//!
//! The recipe (docs: tests/reference/synthesis-notes.md §4):
//! 1. |deg N − deg D| ≤ 1.
//! 2. N + D strictly Hurwitz (Routh array in exact arithmetic), which for
//!    coprime N, D is equivalent to: no poles or zeros in Re s > 0, and poles on
//!    the jω axis (0 and ∞ included) simple with real positive residues.
//! 3. Re Q(jω) ≥ 0 for all ω: the even part's numerator
//!    E(s) = N(s)D(−s) + N(−s)D(s) becomes A(x) with x = ω²; A must have no root
//!    of odd multiplicity in (0, ∞) (Sturm count on the odd-multiplicity part
//!    of Yun's square-free factorisation) and a non-negative leading
//!    coefficient. Roots of even multiplicity are Brune points, where Re Q(jω)
//!    touches zero: they pass and are reported.
//!
//! When a check fails, floating-point analysis finds *where* (the pole, the
//! frequency band) for the message; the verdict itself never depends on it,
//! except for one documented tolerance: a negative band whose minimum of
//! Re Q(jω) is below [`TOUCH_TOL`] times max |Q(jω)| is taken as touching
//! zero (a Brune point blurred by rounding in the coefficients).

mod error;

use num_rational::BigRational;
use num_traits::Signed;

use crate::algebra::exact::QPoly;
use crate::algebra::{
    cancel_near_pairs, cluster_roots, into_closed_lhp, roots, roots_bounded, Rational, Root, Shown,
    C64, DISPLAY_CANCEL_TOL,
};

pub use error::describe;

/// Relative size of a negative real part treated as rounding (see module doc).
pub const TOUCH_TOL: f64 = 1e-10;

/// A certificate that a function is positive-real.
#[derive(Debug, Clone, PartialEq)]
pub struct PositiveReal {
    /// The function with common factors cancelled.
    pub q: Rational,
    /// Frequencies (rad/s) where Re Q(jω) touches zero (Brune points), ascending.
    pub brune_points: Vec<f64>,
    /// Whether Re Q(jω) = 0 for all ω (a lossless function).
    pub lossless: bool,
    /// What was checked, for reports.
    pub reasons: Vec<String>,
}

impl PositiveReal {
    /// Poles and zeros of the certified function with their bounds
    /// ([`roots_bounded`]). The Routh test proved that none lies in Re s > 0,
    /// so a root computed just right of the jω axis within its bound is
    /// moved onto it ([`into_closed_lhp`]).
    pub fn poles_zeros(&self) -> (Vec<Root>, Vec<Root>) {
        let mut poles = roots_bounded(&self.q.den);
        let mut zeros = roots_bounded(&self.q.num);
        into_closed_lhp(&mut poles);
        into_closed_lhp(&mut zeros);
        (poles, zeros)
    }
}

/// Poles and zeros of `q` with their bounds, kept in the closed left
/// half-plane when `cert` certifies this very function (no factor cancelled).
pub fn located_roots(q: &Rational, cert: Option<&PositiveReal>) -> (Vec<Root>, Vec<Root>) {
    match cert {
        Some(c) if c.q == *q => c.poles_zeros(),
        _ => (roots_bounded(&q.den), roots_bounded(&q.num)),
    }
}

/// The function as shown to people: its poles and zeros located as by
/// [`located_roots`], then pole–zero pairs within
/// [`DISPLAY_CANCEL_TOL`] cancelled ([`cancel_near_pairs`]). For display
/// only: the certificate itself is of `q`, uncancelled.
pub fn shown(q: &Rational, cert: Option<&PositiveReal>) -> Shown {
    let (poles, zeros) = located_roots(q, cert);
    cancel_near_pairs(q, &poles, &zeros, DISPLAY_CANCEL_TOL)
}

/// Why a function is not positive-real.
#[derive(Debug, Clone, PartialEq)]
pub enum PrError {
    /// A coefficient is not finite.
    NotFinite,
    /// |deg N − deg D| > 1.
    DegreeDifference { difference: i64 },
    /// A pole with positive real part.
    RightHalfPlanePole { pole: C64 },
    /// A zero with positive real part (1/Q would have a RHP pole).
    RightHalfPlaneZero { zero: C64 },
    /// A pole on the jω axis (or at ∞) of multiplicity above one.
    MultipleAxisPole {
        pole: Option<C64>,
        multiplicity: usize,
    },
    /// A jω-axis pole (or the pole at ∞) whose residue is not positive real.
    NegativeResidue { pole: Option<C64>, residue: C64 },
    /// N + D is not strictly Hurwitz, and no simpler cause was located.
    NotHurwitz,
    /// Re Q(jω) < 0 for ω in (from, to) rad/s (`to` may be infinite).
    NegativeRealPart {
        from: f64,
        to: f64,
        omega_min: f64,
        min: f64,
    },
}

/// Decides positive-realness of `q`.
pub fn certify(q: &Rational) -> Result<PositiveReal, PrError> {
    if !q.num.is_finite() || !q.den.is_finite() {
        return Err(PrError::NotFinite);
    }
    let mut reasons = Vec::new();
    if q.num.is_zero() {
        reasons.push("Q ≡ 0 (an open circuit) is positive-real".to_string());
        return Ok(PositiveReal {
            q: q.clone(),
            brune_points: Vec::new(),
            lossless: true,
            reasons,
        });
    }
    let n = QPoly::from_poly(&q.num).ok_or(PrError::NotFinite)?;
    let d = QPoly::from_poly(&q.den).ok_or(PrError::NotFinite)?;
    // Cancel common factors exactly.
    let g = n.gcd(&d);
    let (n, d) = if g.degree().unwrap_or(0) > 0 {
        reasons.push(format!(
            "cancelled a common factor of degree {}",
            g.degree().unwrap_or(0)
        ));
        (n.div_exact(&g), d.div_exact(&g))
    } else {
        (n, d)
    };
    let reduced = Rational::new(n.to_poly(), d.to_poly());
    let difference = n.degree().unwrap_or(0) as i64 - d.degree().unwrap_or(0) as i64;
    if difference.abs() > 1 {
        return Err(PrError::DegreeDifference { difference });
    }
    reasons.push(format!(
        "degree difference {difference} (|deg N − deg D| ≤ 1)"
    ));
    if !n.add(&d).is_strictly_hurwitz() {
        return Err(locate_hurwitz_failure(&reduced));
    }
    reasons.push("N + D is strictly Hurwitz: no poles or zeros in Re s > 0; jω-axis poles simple with positive residues".to_string());
    let a = even_part_in_x(&n, &d);
    if a.is_zero() {
        reasons.push("Re Q(jω) = 0 for all ω (lossless)".to_string());
        return Ok(PositiveReal {
            q: reduced,
            brune_points: Vec::new(),
            lossless: true,
            reasons,
        });
    }
    let factors = a.square_free();
    let mut odd = QPoly::new(vec![BigRational::from_integer(1.into())]);
    for (i, f) in factors.iter().enumerate() {
        if i % 2 == 0 {
            odd = odd.mul(f);
        }
    }
    let lead_negative = a.coeffs().last().is_some_and(|c| c.is_negative());
    let crossings = odd.count_positive_roots();
    let mut brune_points = Vec::new();
    if crossings > 0 || lead_negative {
        brune_points = locate_negative_band(&reduced, &a)?;
        reasons.push(format!("Re Q(jω) dips below zero only by rounding (less than {TOUCH_TOL:e} of max |Q|); taken as touching"));
    } else {
        reasons.push(
            "Re Q(jω) ≥ 0 for all ω (no odd-multiplicity root of the even part for ω > 0)"
                .to_string(),
        );
    }
    // |D(jω)|² in x: roots of A shared with it are jω-axis poles, not Brune points.
    let dd = even_part_in_x(&d, &d);
    for (i, f) in factors.iter().enumerate() {
        if i % 2 == 1 {
            let f = f.div_exact(&f.gcd(&dd));
            for x in roots(&f.to_poly()) {
                if x.im == 0.0 && x.re > 0.0 {
                    brune_points.push(x.re.sqrt());
                }
            }
        }
    }
    // A double root split by rounding into a close pair of simple roots still
    // marks a touch (exact double roots were handled above).
    let scale = response_scale(&reduced);
    let near_real: Vec<C64> = roots(&odd.to_poly())
        .into_iter()
        .filter(|x| x.re > 0.0 && x.im.abs() <= 1e-6 * x.norm())
        .collect();
    for (x, m) in cluster_roots(&near_real, 1e-6) {
        if m >= 2 {
            let w = x.re.sqrt();
            let v = reduced.eval_jw(w);
            let touching =
                v.re.abs() <= 1e3 * rounding_bound(&reduced, w) && v.norm() > 1e-6 * scale;
            if touching && reduced.den.eval_c(C64::new(0.0, w)).norm() > 0.0 {
                brune_points.push(w);
            }
        }
    }
    brune_points.sort_by(f64::total_cmp);
    brune_points.dedup_by(|a, b| (*a - *b).abs() <= 1e-6 * b.abs());
    for w in &brune_points {
        reasons.push(format!(
            "Re Q(jω) touches zero at ω0 = {w:.6} rad/s ({:.6} Hz): a Brune point",
            w / (2.0 * std::f64::consts::PI)
        ));
    }
    Ok(PositiveReal {
        q: reduced,
        brune_points,
        lossless: false,
        reasons,
    })
}

/// A(x) with x = ω²: the numerator of Re Q(jω) times |D(jω)|², up to a factor 2.
fn even_part_in_x(n: &QPoly, d: &QPoly) -> QPoly {
    let e = n.mul(&d.neg_s()).add(&n.neg_s().mul(d));
    let c: Vec<BigRational> = e
        .coeffs()
        .iter()
        .enumerate()
        .filter(|(i, _)| i % 2 == 0)
        .map(|(i, c)| {
            if (i / 2) % 2 == 1 {
                -c.clone()
            } else {
                c.clone()
            }
        })
        .collect();
    QPoly::new(c)
}

/// How far rounding in the coefficients can move Re Q(jω): [`TOUCH_TOL`] times
/// (Σ|nᵢ|ωⁱ + |Q| Σ|dᵢ|ωⁱ) / |D(jω)|, the first-order error of evaluating N/D.
fn rounding_bound(q: &Rational, omega: f64) -> f64 {
    let abs_sum = |p: &crate::algebra::Poly| {
        p.coeffs()
            .iter()
            .enumerate()
            .map(|(i, c)| c.abs() * omega.powi(i as i32))
            .sum::<f64>()
    };
    let d = q.den.eval_c(C64::new(0.0, omega)).norm();
    let v = q.eval_jw(omega).norm();
    TOUCH_TOL * (abs_sum(&q.num) + v * abs_sum(&q.den)) / d
}

/// The largest finite |Q(jω)| over the frequencies of its poles and zeros
/// (two decades beyond each side): the scale rounding errors are judged on.
fn response_scale(q: &Rational) -> f64 {
    let mags: Vec<f64> = q
        .poles()
        .iter()
        .chain(q.zeros().iter())
        .map(|z| z.norm())
        .filter(|m| *m > 0.0 && m.is_finite())
        .collect();
    let lo = mags.iter().copied().fold(f64::INFINITY, f64::min).min(1.0) * 1e-2;
    let hi = mags.iter().copied().fold(0.0, f64::max).max(1.0) * 1e2;
    let mut peak: f64 = 0.0;
    for k in 0..=200 {
        let w = lo * (hi / lo).powf(k as f64 / 200.0);
        let v = q.eval_jw(w).norm();
        if v.is_finite() {
            peak = peak.max(v);
        }
    }
    peak
}

/// Finds the pole, zero or residue behind a failed Hurwitz test.
fn locate_hurwitz_failure(q: &Rational) -> PrError {
    structural_cause(q).unwrap_or(PrError::NotHurwitz)
}

/// A right-half-plane pole or zero, a multiple jω-axis pole, or a bad residue,
/// if `q` has one: the structural reason behind a negative band, for messages.
pub fn structural_cause(q: &Rational) -> Option<PrError> {
    Some(structural(q)).filter(|e| *e != PrError::NotHurwitz)
}

fn structural(q: &Rational) -> PrError {
    let scale = |z: &C64| 1e-9 * z.norm().max(1e-9);
    for p in q.poles() {
        if p.re > scale(&p) {
            return PrError::RightHalfPlanePole { pole: p };
        }
    }
    for z in q.zeros() {
        if z.re > scale(&z) {
            return PrError::RightHalfPlaneZero { zero: z };
        }
    }
    // The pole at infinity: deg N = deg D + 1 with a positive ratio of leading coefficients.
    if q.degree_difference() == 1 {
        let r = q.num.leading() / q.den.leading();
        if r <= 0.0 {
            return PrError::NegativeResidue {
                pole: None,
                residue: C64::new(r, 0.0),
            };
        }
    }
    if q.degree_difference() == -1 {
        // A zero at infinity: the same test on 1/Q.
        let r = q.den.leading() / q.num.leading();
        if r <= 0.0 {
            return PrError::NegativeResidue {
                pole: None,
                residue: C64::new(1.0 / r, 0.0),
            };
        }
    }
    for (p, m) in cluster_roots(&q.poles(), 1e-6) {
        if p.re.abs() <= scale(&p) {
            let p = C64::new(0.0, p.im);
            if m > 1 {
                return PrError::MultipleAxisPole {
                    pole: Some(p),
                    multiplicity: m,
                };
            }
            let residue = q.num.eval_c(p) / q.den.derivative().eval_c(p);
            if residue.re <= 0.0 || residue.im.abs() > 1e-6 * residue.norm() {
                return PrError::NegativeResidue {
                    pole: Some(p),
                    residue,
                };
            }
        }
    }
    for (z, m) in cluster_roots(&q.zeros(), 1e-6) {
        if z.re.abs() <= scale(&z) && m > 1 {
            return PrError::MultipleAxisPole {
                pole: Some(C64::new(0.0, z.im)),
                multiplicity: m,
            };
        }
    }
    PrError::NotHurwitz
}

/// The band where Re Q(jω) < 0 and its minimum as an error; or, when every
/// dip is rounding, the frequencies where Re Q(jω) touches zero.
fn locate_negative_band(q: &Rational, a: &QPoly) -> Result<Vec<f64>, PrError> {
    let mut touches = Vec::new();
    let ap = a.to_poly();
    let mut xs: Vec<f64> = roots(&ap)
        .into_iter()
        .filter(|x| x.im == 0.0 && x.re > 0.0)
        .map(|x| x.re)
        .collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * b.abs());
    let mut edges = vec![0.0];
    edges.extend(&xs);
    edges.push(f64::INFINITY);
    let mut worst: Option<PrError> = None;
    let mut worst_min = 0.0;
    let scale = response_scale(q);
    for w in edges.windows(2) {
        let mid = if w[1].is_finite() {
            0.5 * (w[0] + w[1])
        } else {
            (w[0] * 2.0).max(1.0) * 10.0
        };
        // Two positive roots this close are a double root split by rounding.
        let narrow = w[0] > 0.0 && w[1].is_finite() && w[1] - w[0] <= 1e-6 * w[1];
        if narrow {
            let v = q.eval_jw(mid.sqrt());
            if v.re.abs() <= 1e3 * rounding_bound(q, mid.sqrt()) && v.norm() > 1e-6 * scale {
                touches.push(mid.sqrt());
                continue;
            }
        }
        if ap.eval(mid) >= 0.0 {
            continue;
        }
        // Sample the band on a log grid for the minimum of Re Q(jω).
        let (lo, hi) = (
            w[0].max(1e-12 * mid).sqrt(),
            if w[1].is_finite() {
                w[1].sqrt()
            } else {
                mid.sqrt() * 1e3
            },
        );
        let at_mid = q.eval_jw(mid.sqrt());
        let mut best = (mid.sqrt(), at_mid.re, at_mid.norm());
        for k in 0..=400 {
            let om = lo * (hi / lo).powf(k as f64 / 400.0);
            let v = q.eval_jw(om);
            if v.re.is_finite() && v.re < best.1 {
                best = (om, v.re, v.norm());
            }
        }
        // Touching zero within rounding: the dip is below the rounding bound there.
        if best.1 >= 0.0 || -best.1 <= rounding_bound(q, best.0) {
            let at_dc = w[0] == 0.0 && best.0 <= lo * 1.000_001;
            // A Brune point has Re Q = 0 with Q ≠ 0; a dip where Q itself vanishes is a zero.
            let w_mid = mid.sqrt();
            if !at_dc
                && at_mid.norm() > 1e-6 * scale
                && q.den.eval_c(C64::new(0.0, w_mid)).norm() > 0.0
            {
                touches.push(w_mid);
            }
            continue;
        }
        if w[0] == 0.0 && best.0 <= lo * 1.000_001 {
            best.0 = 0.0;
        }
        if best.1 < worst_min {
            worst_min = best.1;
            worst = Some(PrError::NegativeRealPart {
                from: w[0].sqrt(),
                to: w[1].sqrt(),
                omega_min: best.0,
                min: best.1,
            });
        }
    }
    if worst.is_none() && a.coeffs().last().is_some_and(|c| c.is_negative()) && xs.is_empty() {
        // Negative everywhere but too small to see on the grid: still a failure.
        let v = q.eval_jw(1.0).re;
        if v < 0.0 {
            worst = Some(PrError::NegativeRealPart {
                from: 0.0,
                to: f64::INFINITY,
                omega_min: 1.0,
                min: v,
            });
        }
    }
    match worst {
        Some(e) => Err(e),
        None => Ok(touches),
    }
}
