//! Tree → verified error: the admittance of a synthesised network
//! re-derived with the network algebra ([`crate::network`]) from the tree
//! itself (no `.lgn` text round trip), compared with the target on the jω
//! axis.

use crate::algebra::{roots, Rational, C64};

use super::{scales, SynthError, Tree};

/// The verification of a built network against its target.
#[derive(Debug, Clone, PartialEq)]
pub struct Verification {
    /// max over the grid of |Q_built − Q| / max(|Q|, |Q_built|).
    pub max_relative_error: f64,
    pub points: usize,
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
    let (values, whole) = rederive(&tn, &omegas)?;
    let mut err: f64 = 0.0;
    for (w, y) in omegas.iter().zip(&values) {
        let x = eval_ratio(&qn, C64::new(0.0, *w));
        let scale = x.norm().max(y.norm());
        let e = if scale == 0.0 {
            0.0
        } else {
            (x - y).norm() / scale
        };
        err = if e.is_nan() {
            f64::INFINITY
        } else {
            err.max(e)
        };
    }
    Ok(Verification {
        max_relative_error: err,
        points: omegas.len(),
        omega_min_rad_s: omegas.first().copied().unwrap_or(0.0) * rho,
        omega_max_rad_s: omegas.last().copied().unwrap_or(0.0) * rho,
        built: whole
            .map(|b| Rational::new(b.num.scale_s(1.0 / rho).scale(mu), b.den.scale_s(1.0 / rho))),
    })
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
