//! `Poly` → its roots, each with an a-posteriori error bound.
//!
//! Invariant: for every returned [`Root`], some exact root of the
//! polynomial *with the given `f64` coefficients* lies within `bound` of `z`
//! (first-order rigorous: the rounding of the evaluation is bounded, each
//! second-order term given a factor-2 margin; an unbounded root says so with
//! `bound = ∞`). The set is closed under conjugation: a root whose disk
//! isolates it and meets the real axis is printed real, so real-root counts
//! agree with a Sturm count whenever the disks separate the roots.
//!
//! Method (Bini 1996, "Numerical computation of polynomial zeros by means of
//! Aberth's method"; Bini & Fiorentino 2000, MPSolve):
//! 1. exact zero roots are split off (`p` divisible by `s^k`);
//! 2. starting points on circles whose radii come from the Newton polygon of
//!    log|c_k|, so roots spread over many decades start near their moduli;
//! 3. Aberth–Ehrlich iteration, stopped per root when |p(z)| falls to the
//!    rounding level of Horner's scheme; |z| > 1 is evaluated on the reversed
//!    polynomial at 1/z, so no power of z overflows;
//! 4. two refinement steps with double-double evaluation ([`super::dd`]);
//! 5. inclusion disks D(z_i, n |W_i|), W_i = p(z_i) / (c_n ∏_{j≠i}(z_i − z_j))
//!    (the Weierstrass correction): their union holds every root and a
//!    connected component of m disks holds exactly m roots. A root's bound is
//!    the radius of its component as seen from its centre.
//!
//! The companion-matrix eigenvalues this replaced were normwise backward
//! stable only: with coefficients spread over 30 decades they printed
//! right-half-plane roots of Hurwitz polynomials.

use super::dd::{horner, horner_f64, Value, U};
use super::{Poly, C64};

/// A root with its a-posteriori bound: an exact root lies in |s − z| ≤ bound.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Root {
    pub z: C64,
    pub bound: f64,
}

impl Root {
    /// The bound relative to |z| (absolute at the origin).
    pub fn relative_bound(&self) -> f64 {
        if self.z.norm() > 0.0 {
            self.bound / self.z.norm()
        } else {
            self.bound
        }
    }
}

/// Moves roots that lie in Re s > 0 only within their bound onto the jω axis.
/// For use where an exact certificate (Routh, or passivity by construction)
/// says the polynomial has no root in Re s > 0: the exact root of each disk
/// is then in the closed left half-plane, and projecting the centre onto that
/// convex set keeps it within the bound.
pub fn into_closed_lhp(roots: &mut [Root]) {
    for r in roots {
        if r.z.re > 0.0 && r.z.re <= r.bound {
            r.z.re = 0.0;
        }
    }
}

/// The componentwise backward error of `x` as a root of `p`:
/// |p(x)| / Σ|c_k||x|^k, the smallest relative change of the coefficients
/// that makes `x` an exact root (double-double evaluation; for |x| > 1 on the
/// reversed polynomial, which leaves the ratio unchanged).
pub fn backward_error(p: &Poly, x: C64) -> f64 {
    let (c, x) = if x.norm() <= 1.0 {
        (p.coeffs().to_vec(), x)
    } else {
        (
            p.coeffs().iter().rev().copied().collect(),
            div(C64::new(1.0, 0.0), x),
        )
    };
    let v = horner(&c, x);
    let ax = x.norm();
    let s = c.iter().rev().fold(0.0, |acc, ck| acc * ax + ck.abs());
    if s > 0.0 {
        v.p.norm() / s
    } else {
        0.0
    }
}

/// All roots of `p`, each repeated by multiplicity (empty for constants),
/// ordered by decreasing modulus, a conjugate pair's upper root first.
pub fn roots(p: &Poly) -> Vec<C64> {
    roots_bounded(p).into_iter().map(|r| r.z).collect()
}

/// [`roots`] with the a-posteriori bound of each (see the module doc).
pub fn roots_bounded(p: &Poly) -> Vec<Root> {
    let Some(v) = p.valuation() else {
        return Vec::new();
    };
    let zero = Root {
        z: C64::new(0.0, 0.0),
        bound: 0.0,
    };
    let mut out = vec![zero; v];
    let q = p.shift_down(v);
    let c = q.coeffs();
    let n = c.len() - 1;
    if n == 0 {
        return out;
    }
    if !c.iter().all(|x| x.is_finite()) {
        let nan = C64::new(f64::NAN, f64::NAN);
        out.extend((0..n).map(|_| Root {
            z: nan,
            bound: f64::INFINITY,
        }));
        return out;
    }
    let mut rs = if n == 1 {
        let z = C64::new(-c[0] / c[1], 0.0);
        vec![Root {
            z,
            bound: U * z.norm(),
        }]
    } else {
        let mut z = starting_points(c);
        aberth(c, &mut z);
        refine(c, &mut z);
        let mut radius = radii(c, &z);
        if symmetrise(&mut z, &radius) {
            radius = radii(c, &z);
        }
        component_bounds(&z, &radius)
    };
    rs.sort_by(|a, b| {
        b.z.norm()
            .total_cmp(&a.z.norm())
            .then(b.z.im.total_cmp(&a.z.im))
    });
    out.extend(rs);
    out
}

/// Bini's starting points: for each edge (k₀, k₁) of the upper convex hull of
/// (k, log|c_k|), k₁ − k₀ points on the circle of radius
/// (|c_k₀| / |c_k₁|)^{1/(k₁−k₀)}, rotated off the real axis.
fn starting_points(c: &[f64]) -> Vec<C64> {
    let n = c.len() - 1;
    let pts: Vec<(usize, f64)> = c
        .iter()
        .enumerate()
        .filter(|(_, x)| **x != 0.0)
        .map(|(k, x)| (k, x.abs().ln()))
        .collect();
    let mut hull: Vec<(usize, f64)> = Vec::new();
    for p in pts {
        while hull.len() >= 2 {
            let (a, b) = (hull[hull.len() - 2], hull[hull.len() - 1]);
            // Drop b when it lies on or below the chord a–p.
            let cross = (b.0 - a.0) as f64 * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0) as f64;
            if cross >= 0.0 {
                hull.pop();
            } else {
                break;
            }
        }
        hull.push(p);
    }
    let tau = 2.0 * std::f64::consts::PI;
    let mut z = Vec::with_capacity(n);
    for w in hull.windows(2) {
        let (k0, l0) = w[0];
        let (k1, l1) = w[1];
        let m = k1 - k0;
        let rho = ((l0 - l1) / m as f64).exp();
        let rho = if rho.is_finite() && rho > 0.0 {
            rho
        } else {
            1.0
        };
        for j in 0..m {
            let angle = tau * (j as f64 / m as f64 + k0 as f64 / n as f64) + 0.7;
            z.push(C64::from_polar(rho, angle));
        }
    }
    z
}

/// a / b without overflow in |b|² (num_complex divides naively): both are
/// scaled by the larger part of b first.
fn div(a: C64, b: C64) -> C64 {
    let m = b.re.abs().max(b.im.abs());
    if m == 0.0 || !m.is_finite() {
        return a / b;
    }
    (a / m) / (b / m)
}

/// The Newton ratio p(z)/p'(z) and whether |p(z)| is at the rounding level,
/// on the reversed polynomial at w = 1/z when |z| > 1:
/// p(z) = zⁿ R(w), so p/p' = z / (n − w R'(w)/R(w)).
fn newton(c: &[f64], rev: &[f64], z: C64, dd: bool) -> (C64, bool) {
    let eval = if dd { horner } else { horner_f64 };
    if z.norm() <= 1.0 {
        let v = eval(c, z);
        (div(v.p, v.dp), v.p.norm() <= v.err)
    } else {
        let w = div(C64::new(1.0, 0.0), z);
        let v = eval(rev, w);
        let n = (c.len() - 1) as f64;
        (div(z, n - w * div(v.dp, v.p)), v.p.norm() <= v.err)
    }
}

/// The Aberth correction N / (1 − N Σ_{j≠i} 1/(z_i − z_j)).
fn aberth_step(z: &[C64], i: usize, ratio: C64) -> C64 {
    let mut sum = C64::new(0.0, 0.0);
    for (j, zj) in z.iter().enumerate() {
        if j != i {
            sum += div(C64::new(1.0, 0.0), z[i] - zj);
        }
    }
    div(ratio, 1.0 - ratio * sum)
}

/// Aberth–Ehrlich iteration in Gauss–Seidel order until every root's
/// residual is at the rounding level of `f64` Horner (or 50 + 5n sweeps).
fn aberth(c: &[f64], z: &mut [C64]) {
    let rev: Vec<f64> = c.iter().rev().copied().collect();
    let n = z.len();
    let mut done = vec![false; n];
    for _ in 0..50 + 5 * n {
        let mut all = true;
        for i in 0..n {
            if done[i] {
                continue;
            }
            let (ratio, small) = newton(c, &rev, z[i], false);
            if small {
                done[i] = true;
                continue;
            }
            all = false;
            if !ratio.is_finite() {
                // p'(z) = 0 or a value out of range: step off the point.
                z[i] *= C64::from_polar(1.0 + 1e-3, 0.1);
                continue;
            }
            let step = aberth_step(z, i, ratio);
            if step.is_finite() {
                z[i] -= step;
            }
            if step.norm() <= U * z[i].norm() {
                done[i] = true;
            }
        }
        if all {
            break;
        }
    }
}

/// Two Aberth steps with double-double evaluation: past the `f64` rounding
/// level of p, which for clustered or widely spread roots is far above the
/// rounding of z itself.
fn refine(c: &[f64], z: &mut [C64]) {
    let rev: Vec<f64> = c.iter().rev().copied().collect();
    for _ in 0..2 {
        for i in 0..z.len() {
            let (ratio, _) = newton(c, &rev, z[i], true);
            if !ratio.is_finite() {
                continue;
            }
            let step = aberth_step(z, i, ratio);
            if step.is_finite() && step.norm() <= 1e-3 * z[i].norm().max(f64::MIN_POSITIVE) {
                z[i] -= step;
            }
        }
    }
}

/// log of an upper bound on |p(z)|, from a double-double evaluation; for
/// |z| > 1 through the reversed polynomial at the rounded w ≈ 1/z, with the
/// rounding of w (≤ 4u|w|) carried through R'.
fn log_residual(c: &[f64], rev: &[f64], z: C64) -> f64 {
    if z.norm() <= 1.0 {
        let Value { p, err, .. } = horner(c, z);
        (p.norm() + err).ln()
    } else {
        let w = div(C64::new(1.0, 0.0), z);
        let Value { p, dp, err } = horner(rev, w);
        let n = (c.len() - 1) as f64;
        let shift = 2.0 * dp.norm() * 4.0 * U * w.norm();
        n * z.norm().ln() + (p.norm() + err + shift).ln()
    }
}

/// Inclusion radii n |W_i| (module doc, step 5), computed in logarithms so
/// that neither the residual nor the product of differences overflows.
fn radii(c: &[f64], z: &[C64]) -> Vec<f64> {
    let rev: Vec<f64> = c.iter().rev().copied().collect();
    let n = z.len();
    let lead = c[n].abs().ln();
    (0..n)
        .map(|i| {
            let mut log_prod = 0.0;
            for (j, zj) in z.iter().enumerate() {
                if j != i {
                    log_prod += (z[i] - zj).norm().ln();
                }
            }
            let log_w = log_residual(c, &rev, z[i]) - lead - log_prod;
            let r = n as f64 * log_w.exp() * (1.0 + 4.0 * n as f64 * U);
            if r.is_nan() {
                f64::INFINITY
            } else {
                r
            }
        })
        .collect()
}

/// Makes the approximations closed under conjugation: a root whose disk
/// meets the real axis becomes real, the others are paired with their
/// nearest conjugate and averaged; a root whose disk meets the jω axis is put
/// on it (lossless factors). The disks are
/// recomputed at the new centres, so these moves never weaken a bound.
/// Returns whether anything moved.
fn symmetrise(z: &mut [C64], radius: &[f64]) -> bool {
    let before = z.to_vec();
    for (zi, r) in z.iter_mut().zip(radius) {
        if zi.im.abs() <= *r {
            zi.im = 0.0;
        }
        if zi.re.abs() <= *r {
            zi.re = 0.0;
        }
    }
    let n = z.len();
    let mut used = vec![false; n];
    for i in 0..n {
        if used[i] || z[i].im <= 0.0 {
            continue;
        }
        let target = z[i].conj();
        let best = (0..n)
            .filter(|&j| !used[j] && z[j].im < 0.0)
            .min_by(|&a, &b| (z[a] - target).norm().total_cmp(&(z[b] - target).norm()));
        if let Some(j) = best {
            let m = C64::new(0.5 * (z[i].re + z[j].re), 0.5 * (z[i].im - z[j].im));
            z[i] = m;
            z[j] = m.conj();
            used[i] = true;
            used[j] = true;
        }
    }
    // A root left without a partner (more upper than lower roots near the
    // axis) is real: the nonreal roots of a real polynomial pair up.
    for (zi, u) in z.iter_mut().zip(&used) {
        if !u && zi.im != 0.0 {
            zi.im = 0.0;
        }
    }
    // Two centres made equal would have no finite disk: move one by a few
    // ulps (its recomputed disk then covers both).
    for i in 0..n {
        for j in i + 1..n {
            if z[i] == z[j] {
                let nudge = 8.0 * U * z[j].norm().max(f64::MIN_POSITIVE);
                z[j].re += nudge;
            }
        }
    }
    z != before.as_slice()
}

/// Per-root bounds from the connected components of the disks: the farthest
/// point of the component from the root's centre (its own radius when the
/// disk is isolated).
fn component_bounds(z: &[C64], radius: &[f64]) -> Vec<Root> {
    let n = z.len();
    let mut comp: Vec<usize> = (0..n).collect();
    fn find(comp: &mut [usize], i: usize) -> usize {
        let mut r = i;
        while comp[r] != r {
            r = comp[r];
        }
        comp[i] = r;
        r
    }
    for i in 0..n {
        for j in i + 1..n {
            if (z[i] - z[j]).norm() <= radius[i] + radius[j] {
                let (a, b) = (find(&mut comp, i), find(&mut comp, j));
                comp[a] = b;
            }
        }
    }
    let roots: Vec<usize> = (0..n).map(|i| find(&mut comp, i)).collect();
    (0..n)
        .map(|i| {
            let bound = (0..n)
                .filter(|&j| roots[j] == roots[i])
                .map(|j| (z[i] - z[j]).norm() + radius[j])
                .fold(0.0, f64::max);
            Root { z: z[i], bound }
        })
        .collect()
}

/// Groups roots that coincide within `tol` (relative to their magnitude, and
/// absolute near zero) into (mean, multiplicity) clusters.
pub fn cluster_roots(r: &[C64], tol: f64) -> Vec<(C64, usize)> {
    let mut out: Vec<(C64, usize)> = Vec::new();
    for z in r {
        match out
            .iter_mut()
            .find(|(c, _)| (*c - z).norm() <= tol * c.norm().max(z.norm()).max(1.0))
        {
            Some((c, m)) => {
                *c = (*c * *m as f64 + z) / (*m as f64 + 1.0);
                *m += 1;
            }
            None => out.push((*z, 1)),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sorted(mut r: Vec<C64>) -> Vec<C64> {
        r.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        r
    }

    #[test]
    fn quartic_and_zero_roots() {
        // s (s + 1)(s + 2)(s² + 1)
        let p = &(&(&Poly::s() * &Poly::new(vec![1.0, 1.0])) * &Poly::new(vec![2.0, 1.0]))
            * &Poly::new(vec![1.0, 0.0, 1.0]);
        let r = sorted(roots(&p));
        let want = [
            C64::new(-2.0, 0.0),
            C64::new(-1.0, 0.0),
            C64::new(0.0, -1.0),
            C64::new(0.0, 0.0),
            C64::new(0.0, 1.0),
        ];
        for (a, b) in r.iter().zip(want.iter()) {
            assert!((a - b).norm() < 1e-12, "{a} vs {b}");
        }
        assert_eq!(r[3], C64::new(0.0, 0.0));
    }

    #[test]
    fn badly_scaled_roots() {
        // (s + 1e-3)(s + 1e4)
        let p = &Poly::new(vec![1e-3, 1.0]) * &Poly::new(vec![1e4, 1.0]);
        let r = sorted(roots(&p));
        assert!((r[0].re + 1e4).abs() < 1e-8);
        assert!((r[1].re + 1e-3).abs() < 1e-15);
    }

    #[test]
    fn double_roots_cluster() {
        let p = Poly::new(vec![1.0, 2.0, 1.0]).powi(2); // (s + 1)⁴
        let c = cluster_roots(&roots(&p), 1e-3);
        assert_eq!(c.len(), 1);
        assert_eq!(c[0].1, 4);
        assert!((c[0].0 - C64::new(-1.0, 0.0)).norm() < 1e-4);
    }
}
