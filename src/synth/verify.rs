//! Tree → verified error: the admittance of a synthesised network
//! re-derived with the network algebra ([`crate::network`]) from the tree
//! itself (no `.lgn` text round trip), compared with the target on the jω
//! axis.

use crate::algebra::{roots, roots_bounded, Rational, C64};

use super::{scales, SynthError, Tree};

/// The verification of a built network against its target.
#[derive(Debug, Clone, PartialEq)]
pub struct Verification {
    /// max over the grid of |Q_built − Q| / max(|Q|, |Q_built|).
    pub max_relative_error: f64,
    pub points: usize,
    /// The same error at the target's pole and zero frequencies
    /// ([`resonance_points`]) beyond what evaluating the target's own
    /// coefficients resolves there ([`rounding_floor`]); 0 when there are none.
    pub max_resonance_error: f64,
    pub resonance_points: usize,
    pub omega_min_rad_s: f64,
    pub omega_max_rad_s: f64,
    /// The re-derived admittance (when analysed in one piece).
    pub built: Option<Rational>,
}

/// 200 logarithmically spaced frequencies spanning the target's poles and zeros.
pub fn grid(q: &Rational, points: usize) -> Vec<f64> {
    let mags: Vec<f64> = roots(&q.num)
        .into_iter()
        .chain(roots(&q.den))
        .map(|z| z.norm())
        .filter(|m| *m > 0.0 && m.is_finite())
        .collect();
    let lo = mags.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = mags.iter().copied().fold(0.0, f64::max);
    let (lo, hi) = if mags.is_empty() {
        (1e-2, 1e2)
    } else {
        (lo / 100.0, hi * 100.0)
    };
    (0..points)
        .map(|i| lo * (hi / lo).powf(i as f64 / (points - 1) as f64))
        .collect()
}

/// The magnitudes |r| of the target's finite nonzero poles and zeros r off
/// the jω axis (their bound disks do not reach it) where Q is finite and
/// nonzero, ascending: a lightly damped pair (`s^2 + 1e-12 s + 1`) resonates
/// over a band far narrower than the spacing of [`grid`], which steps over
/// it. On the axis Q is 0 or ∞ and the relative error is not defined; the
/// neighbourhood is on the grid.
pub fn resonance_points(q: &Rational) -> Vec<f64> {
    let mut out: Vec<f64> = roots_bounded(&q.num)
        .into_iter()
        .chain(roots_bounded(&q.den))
        .filter(|r| r.z.re.abs() > r.bound && r.z.norm() > 0.0 && r.z.norm().is_finite())
        .map(|r| r.z.norm())
        .filter(|m| {
            let x = eval_ratio(q, C64::new(0.0, *m)).norm();
            x.is_finite() && x > 0.0
        })
        .collect();
    out.sort_by(f64::total_cmp);
    out.dedup();
    out
}

/// N(z)/D(z) without overflow: for |z| > 1 from the reversed polynomials
/// at 1/z (uncancelled admittances of large networks have high degree).
pub fn eval_ratio(q: &Rational, z: C64) -> C64 {
    if z.norm() <= 1.0 {
        return q.eval_c(z);
    }
    let rev = |p: &crate::algebra::Poly| {
        let mut acc = C64::new(0.0, 0.0);
        let u = 1.0 / z;
        for c in p.coeffs() {
            acc = acc * u + c;
        }
        acc
    };
    let dn = q.num.degree().unwrap_or(0) as i32;
    let dd = q.den.degree().unwrap_or(0) as i32;
    rev(&q.num) / rev(&q.den) * z.powi(dn - dd)
}

/// The largest relative mismatch between two admittances on `omegas`.
pub fn max_relative_error(a: &Rational, b: &Rational, omegas: &[f64]) -> f64 {
    omegas
        .iter()
        .map(|w| {
            let z = C64::new(0.0, *w);
            let (x, y) = (eval_ratio(a, z), eval_ratio(b, z));
            let scale = x.norm().max(y.norm());
            if scale == 0.0 {
                0.0
            } else {
                (x - y).norm() / scale
            }
        })
        .fold(
            0.0,
            |m, e| if e.is_nan() { f64::INFINITY } else { m.max(e) },
        )
}

/// The largest relative mismatch of a tree's own evaluation ([`super::polish::eval`]).
pub fn max_relative_error_tree(t: &Tree, q: &Rational, omegas: &[f64]) -> Option<f64> {
    let mut worst: f64 = 0.0;
    for w in omegas {
        let y = super::polish::eval(t, C64::new(0.0, *w))?;
        let x = q.eval_jw(*w);
        worst = worst.max((y - x).norm() / x.norm().max(y.norm()));
    }
    Some(worst)
}

/// Re-derives the admittance of `tree` by compiling its `.lgn` text and
/// analysing it with [`crate::network`], and compares it with `q`.
///
/// Both are first normalised exactly as for synthesis (s = ρ ŝ, Q = μ Q̂;
/// the relative error is unchanged). The network algebra's series/parallel
/// form does not cancel common factors, so the admittance polynomial of a
/// large Bott–Duffin tree has a degree near its element count and cannot be
/// evaluated to 1e-8; a tree of more than [`PIECE`] parts is therefore
/// re-derived piece by piece (each child subtree compiled and analysed on
/// its own), the pieces' values combined at each frequency by the
/// series/parallel rule.
pub fn verify(tree: &Tree, q: &Rational) -> Result<Verification, SynthError> {
    let (rho, mu) = scales(q);
    let mut tn = tree.clone();
    tn.map_values(&|kind, v| match kind {
        "spring" => v / (rho * mu),
        "inerter" => v * rho / mu,
        _ => v / mu,
    });
    let qn = Rational::new(q.num.scale_s(rho).scale(1.0 / mu), q.den.scale_s(rho));
    let omegas = grid(&qn, 200);
    let peaks = resonance_points(&qn);
    let all: Vec<f64> = omegas.iter().chain(&peaks).copied().collect();
    let (values, whole) = rederive(&tn, &all)?;
    let errors: Vec<f64> = all
        .iter()
        .zip(&values)
        .map(|(w, y)| relative_error(eval_ratio(&qn, C64::new(0.0, *w)), *y))
        .collect();
    let worst = |e: &[f64]| e.iter().copied().fold(0.0, f64::max);
    let (on_grid, at_peaks) = errors.split_at(omegas.len());
    let beyond_rounding: Vec<f64> = at_peaks
        .iter()
        .zip(&peaks)
        .map(|(e, w)| (e - rounding_floor(&qn, *w)).max(0.0))
        .collect();
    Ok(Verification {
        max_relative_error: worst(on_grid),
        points: omegas.len(),
        max_resonance_error: worst(&beyond_rounding),
        resonance_points: peaks.len(),
        omega_min_rad_s: omegas.first().copied().unwrap_or(0.0) * rho,
        omega_max_rad_s: omegas.last().copied().unwrap_or(0.0) * rho,
        built: whole
            .map(|b| Rational::new(b.num.scale_s(1.0 / rho).scale(mu), b.den.scale_s(1.0 / rho))),
    })
}

/// The relative error with which Q(jω) itself is known from its `f64`
/// coefficients: 8 (n + 1) u (κ_N + κ_D), κ_P = Σ|p_k| ω^k / |P(jω)|. At a
/// resonance damped by ζ, κ ≈ 1/ζ: for `s^2 + 1e-12 s + 1` at ω = 1 the
/// target's value is known to only ~5e-3, so no network can be verified
/// closer there, while one that misses the resonance is off by ~1.
pub fn rounding_floor(q: &Rational, omega: f64) -> f64 {
    let kappa = |p: &crate::algebra::Poly| {
        let s: f64 = p
            .coeffs()
            .iter()
            .rev()
            .fold(0.0, |acc, c| acc * omega + c.abs());
        s / p.eval_c(C64::new(0.0, omega)).norm()
    };
    let n = q.num.degree().max(q.den.degree()).unwrap_or(0) as f64;
    let floor = 8.0 * (n + 1.0) * (f64::EPSILON / 2.0) * (kappa(&q.num) + kappa(&q.den));
    if floor.is_nan() {
        f64::INFINITY
    } else {
        floor
    }
}

/// |x − y| / max(|x|, |y|) of the target's value x and the built one y: 0
/// where both vanish or both are infinite, 1 where the built value is
/// infinite or undefined (0/0) and the target's is not (a pole built on
/// the axis), 0 where the target's own value is undefined.
fn relative_error(x: C64, y: C64) -> f64 {
    if x.is_nan() {
        return 0.0;
    }
    if !x.is_finite() || !y.is_finite() {
        return if x.is_finite() == y.is_finite() {
            0.0
        } else {
            1.0
        };
    }
    let scale = x.norm().max(y.norm());
    let e = if scale == 0.0 {
        0.0
    } else {
        (x - y).norm() / scale
    };
    if e.is_nan() {
        f64::INFINITY
    } else {
        e
    }
}

impl Verification {
    /// Whether the built network matches: within `tol.verify` on the grid
    /// and `tol.resonance` at the pole and zero frequencies.
    pub fn passes(&self, tol: &super::Tolerances) -> bool {
        self.max_relative_error <= tol.verify && self.max_resonance_error <= tol.resonance
    }
}

/// Parts above which [`verify`] re-derives a tree piece by piece.
pub const PIECE: usize = 24;

/// The admittance of `t` at j·omegas from the network algebra (and the
/// rational function, when `t` was analysed whole).
fn rederive(t: &Tree, omegas: &[f64]) -> Result<(Vec<C64>, Option<Rational>), SynthError> {
    match t {
        Tree::Series(parts) | Tree::Parallel(parts) if t.counts().total() > PIECE => {
            let mut acc = vec![C64::new(0.0, 0.0); omegas.len()];
            for p in parts {
                let (v, _) = rederive(p, omegas)?;
                for (a, y) in acc.iter_mut().zip(v) {
                    *a += if matches!(t, Tree::Series(_)) {
                        1.0 / y
                    } else {
                        y
                    };
                }
            }
            if matches!(t, Tree::Series(_)) {
                acc.iter_mut().for_each(|a| *a = 1.0 / *a);
            }
            Ok((acc, None))
        }
        _ => {
            let built = analyse(t)?;
            let v = omegas
                .iter()
                .map(|w| eval_ratio(&built, C64::new(0.0, *w)))
                .collect();
            Ok((v, Some(built)))
        }
    }
}

/// The admittance of a tree, formed by the network algebra
/// ([`crate::network`]) from [`Tree::to_net`].
fn analyse(t: &Tree) -> Result<Rational, SynthError> {
    // Not cancelled: common factors (hidden modes of Bott–Duffin sections)
    // evaluate exactly, while cancelling them by root matching costs digits.
    crate::network::admittance(&crate::model::Model::default(), &t.to_net(), &[]).map_err(|e| {
        SynthError::Numerical {
            step: format!("the built network's admittance could not be formed: {e}"),
        }
    })
}
