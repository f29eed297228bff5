//! A rational function and its bounded roots → the function as shown to
//! people: pole–zero pairs that coincide within [`DISPLAY_CANCEL_TOL`]
//! cancelled, with a count of what was cancelled and the largest distance.
//!
//! Why: a network's admittance formed from its element values carries every
//! common factor of its series–parallel algebra (a Bott–Duffin realisation of
//! a degree-5 function has degree 19: a fourfold real factor, four double
//! factors and two poles doubled against one zero). Rounding splits an
//! m-fold common factor by about ε^{1/m} (1e-8 for a double one, 3e-4 for a
//! fourfold one), so deflating the polynomials by a computed factor
//! corrupts the rest. Here the pairs are matched in the plane of the roots,
//! the polynomials are never divided, and a root that remains of a cluster
//! is placed at the cluster's best-bounded member (a simple root of the
//! other polynomial is accurate where the split multiple root is not).
//!
//! Two users, one matching ([`cancel_pairs`], given when two roots are
//! near): display ([`cancel_near_pairs`], within [`DISPLAY_CANCEL_TOL`]) and
//! [`super::Rational::cancel`], whose criterion is rounding itself
//! (inclusion disks that meet, a backward error at the level of ε).
//!
//! Invariant: the lists stay closed under conjugation; a root's `bound` is
//! its bound as a root of the given polynomial plus how far it was moved.
//! The display tolerance never reaches the exact function (the
//! positive-realness certificate, `lgnc lower`).

use super::{Poly, Rational, Root, C64};

/// Relative distance under which a pole and a zero are shown cancelled:
/// |p − z| ≤ tol · max(|p|, |z|). Measured: the pairs the
/// Bott–Duffin realisation of the Syn1 target leaves are at most 1.2e-4
/// apart (its fourfold factor, whose members spread over 2.5e-4; double
/// ones 1e-7), while the closest distinct pole and zero of the networks of
/// `examples/layouts.lgn` are 0.24 apart. Scaling s to the network's
/// frequencies before forming the coefficients does not narrow the pairs
/// (measured: the same spread), as rounding splits an m-fold factor by
/// about ε^{1/m} whatever the scale.
pub const DISPLAY_CANCEL_TOL: f64 = 1e-3;

/// The function as shown, with what was cancelled.
#[derive(Debug, Clone, PartialEq)]
pub struct Shown {
    /// The function with the pairs cancelled, its denominator monic; the
    /// input itself when nothing was cancelled.
    pub q: Rational,
    pub poles: Vec<Root>,
    pub zeros: Vec<Root>,
    /// How many pole–zero pairs were cancelled (a conjugate pair counts two).
    pub cancelled: usize,
    /// The largest relative distance of a cancelled pair (0 when none).
    pub largest: f64,
}

/// The distance of a pole and a zero relative to the larger of their
/// moduli (no absolute floor: interlaced roots at 1e-6 rad/s, 4e-7 apart,
/// are distinct; `tests/roots.rs`). Two roots at s = 0 are 0 apart.
pub fn pair_distance(p: C64, z: C64) -> f64 {
    let m = p.norm().max(z.norm());
    if m > 0.0 {
        (p - z).norm() / m
    } else {
        0.0
    }
}

/// `q` with the poles `poles` and zeros `zeros` (the roots of its
/// denominator and numerator), pairs within `tol` cancelled.
pub fn cancel_near_pairs(q: &Rational, poles: &[Root], zeros: &[Root], tol: f64) -> Shown {
    let near = |p: &Root, z: &Root| pair_distance(p.z, z.z) <= tol;
    cancel_pairs(q, poles, zeros, &near, &near)
}

/// `q` with the pole–zero pairs that `near` matches cancelled; a root left
/// in a cluster where pairs were cancelled (roots joined by `link`) is
/// recentred ([`recentred`]). The input itself when nothing matched.
pub(super) fn cancel_pairs(
    q: &Rational,
    poles: &[Root],
    zeros: &[Root],
    near: &dyn Fn(&Root, &Root) -> bool,
    link: &dyn Fn(&Root, &Root) -> bool,
) -> Shown {
    let pairs = matched_pairs(poles, zeros, near);
    if pairs.is_empty() {
        return Shown {
            q: q.clone(),
            poles: poles.to_vec(),
            zeros: zeros.to_vec(),
            cancelled: 0,
            largest: 0.0,
        };
    }
    let largest = pairs
        .iter()
        .map(|&(i, j)| pair_distance(poles[i].z, zeros[j].z))
        .fold(0.0, f64::max);
    let (kept_p, kept_z) = recentred(poles, zeros, &pairs, link);
    let gain = q.num.leading() / q.den.leading();
    let shown = Rational::new(from_roots(&kept_z).scale(gain), from_roots(&kept_p));
    Shown {
        q: shown,
        poles: kept_p,
        zeros: kept_z,
        cancelled: pairs.len(),
        largest,
    }
}

/// Greedy matching of the pairs `near` accepts, closest pairs first; a pair
/// off the real axis is taken only with its mirror image, so both lists stay
/// closed under conjugation.
fn matched_pairs(
    poles: &[Root],
    zeros: &[Root],
    near: &dyn Fn(&Root, &Root) -> bool,
) -> Vec<(usize, usize)> {
    let mut cand: Vec<(f64, usize, usize)> = Vec::new();
    for (i, p) in poles.iter().enumerate() {
        for (j, z) in zeros.iter().enumerate() {
            if near(p, z) {
                cand.push((pair_distance(p.z, z.z), i, j));
            }
        }
    }
    cand.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut used_p = vec![false; poles.len()];
    let mut used_z = vec![false; zeros.len()];
    let mut out = Vec::new();
    for (_, i, j) in cand {
        if used_p[i] || used_z[j] {
            continue;
        }
        used_p[i] = true;
        used_z[j] = true;
        let (p, z) = (poles[i].z, zeros[j].z);
        if p.im == 0.0 && z.im == 0.0 {
            out.push((i, j));
            continue;
        }
        let a = mirror(poles, &used_p, p);
        let b = mirror(zeros, &used_z, z);
        match (a, b) {
            (Some(a), Some(b)) if near(&poles[a], &zeros[b]) => {
                used_p[a] = true;
                used_z[b] = true;
                out.push((i, j));
                out.push((a, b));
            }
            _ => {
                used_p[i] = false;
                used_z[j] = false;
            }
        }
    }
    out
}

/// The unused root that mirrors `x`: its conjugate when `x` is complex,
/// the nearest other real root when `x` is real.
fn mirror(roots: &[Root], used: &[bool], x: C64) -> Option<usize> {
    let target = x.conj();
    roots
        .iter()
        .enumerate()
        .filter(|(k, r)| {
            !used[*k]
                && if x.im == 0.0 {
                    r.z.im == 0.0
                } else {
                    r.z == target
                }
        })
        .min_by(|a, b| (a.1.z - target).norm().total_cmp(&(b.1.z - target).norm()))
        .map(|(k, _)| k)
}

/// The roots left after cancelling `pairs`. A cluster (roots joined by
/// `link`) is one point of the exact function split by
/// rounding, so a root left in a cluster where pairs were cancelled is
/// moved to its best-bounded member, poles and zeros alike (mirrored into
/// its own half-plane; its real part when it is real).
fn recentred(
    poles: &[Root],
    zeros: &[Root],
    pairs: &[(usize, usize)],
    link: &dyn Fn(&Root, &Root) -> bool,
) -> (Vec<Root>, Vec<Root>) {
    let mut all: Vec<Root> = poles.iter().chain(zeros).copied().collect();
    let np = poles.len();
    let cluster = clusters(&all, link);
    let mut gone = vec![false; all.len()];
    for &(i, j) in pairs {
        gone[i] = true;
        gone[np + j] = true;
    }
    let fixed = all.clone();
    for k in 0..all.len() {
        let here: Vec<usize> = (0..fixed.len())
            .filter(|&m| cluster[m] == cluster[k])
            .collect();
        if gone[k] || !here.iter().any(|&m| gone[m]) {
            continue;
        }
        let Some(&best) = here
            .iter()
            .min_by(|&&a, &&b| fixed[a].bound.total_cmp(&fixed[b].bound))
        else {
            continue;
        };
        let b = fixed[best].z;
        let z = fixed[k].z;
        let to = if z.im == 0.0 {
            C64::new(b.re, 0.0)
        } else if (z.im > 0.0) == (b.im > 0.0) {
            b
        } else {
            b.conj()
        };
        all[k] = Root {
            z: to,
            bound: fixed[k].bound + (to - z).norm(),
        };
    }
    let keep = |range: std::ops::Range<usize>| -> Vec<Root> {
        range.filter(|&k| !gone[k]).map(|k| all[k]).collect()
    };
    (keep(0..np), keep(np..all.len()))
}

/// Connected components of `x` under `link`: for each point, the index of
/// the first point of its component.
fn clusters(x: &[Root], link: &dyn Fn(&Root, &Root) -> bool) -> Vec<usize> {
    let mut label: Vec<usize> = (0..x.len()).collect();
    // Repeated relaxation to the smallest label reachable: n is small.
    loop {
        let mut changed = false;
        for a in 0..x.len() {
            for b in 0..x.len() {
                if label[b] < label[a] && link(&x[a], &x[b]) {
                    label[a] = label[b];
                    changed = true;
                }
            }
        }
        if !changed {
            return label;
        }
    }
}

/// The monic real polynomial with these roots (closed under conjugation):
/// a linear factor per real root, a quadratic per pair in Im > 0.
fn from_roots(roots: &[Root]) -> Poly {
    let mut p = Poly::constant(1.0);
    for r in roots {
        let z = r.z;
        if z.im == 0.0 {
            p = &p * &Poly::new(vec![-z.re, 1.0]);
        } else if z.im > 0.0 {
            p = &p * &Poly::new(vec![z.norm_sqr(), -2.0 * z.re, 1.0]);
        }
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root(re: f64, im: f64) -> Root {
        Root {
            z: C64::new(re, im),
            bound: 0.0,
        }
    }

    #[test]
    fn a_split_double_pair_cancels_and_recentres_the_remaining_pole() {
        // Poles −2 (twice, split), zero −2 (exact): one pole −2 remains.
        let q = Rational::new(
            Poly::new(vec![2.0, 1.0]),
            &Poly::new(vec![2.0 + 1e-5, 1.0]) * &Poly::new(vec![2.0 - 1e-5, 1.0]),
        );
        let s = cancel_near_pairs(
            &q,
            &[
                Root {
                    z: C64::new(-2.0 - 1e-5, 0.0),
                    bound: 1e-4,
                },
                Root {
                    z: C64::new(-2.0 + 1e-5, 0.0),
                    bound: 1e-4,
                },
            ],
            &[Root {
                z: C64::new(-2.0, 0.0),
                bound: 1e-15,
            }],
            DISPLAY_CANCEL_TOL,
        );
        assert_eq!(s.cancelled, 1);
        assert_eq!(s.poles.len(), 1);
        assert!((s.poles[0].z.re + 2.0).abs() < 1e-15);
        assert!(s.zeros.is_empty());
        assert_eq!(s.q.den.degree(), Some(1));
    }

    #[test]
    fn a_complex_pair_cancels_against_two_split_real_roots() {
        let q = Rational::constant(1.0);
        let poles = [root(-3.0, 1e-4), root(-3.0, -1e-4)];
        let zeros = [root(-3.0 - 1e-4, 0.0), root(-3.0 + 1e-4, 0.0)];
        let s = cancel_near_pairs(&q, &poles, &zeros, DISPLAY_CANCEL_TOL);
        assert_eq!(s.cancelled, 2);
        assert!(s.poles.is_empty() && s.zeros.is_empty());
    }

    #[test]
    fn distinct_roots_are_kept() {
        let q = Rational::new(Poly::new(vec![1.01, 1.0]), Poly::new(vec![1.0, 1.0]));
        let s = cancel_near_pairs(&q, &[root(-1.0, 0.0)], &[root(-1.01, 0.0)], 1e-3);
        assert_eq!(s.cancelled, 0);
        assert_eq!(s.q, q);
    }
}
