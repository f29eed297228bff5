//! Polynomial roots: eigenvalues of the companion matrix (faer), after
//! removing exact zero roots and scaling the variable so the coefficients
//! are balanced, then Newton polishing on the original polynomial.

use super::{Poly, C64};

/// All roots of `p`, each repeated by multiplicity (empty for constants).
///
/// Zero roots that are exact (`p` divisible by `s^k`) are returned exactly.
/// Complex roots of real polynomials come in conjugate pairs; each pair is
/// made exactly conjugate.
pub fn roots(p: &Poly) -> Vec<C64> {
    let Some(v) = p.valuation() else {
        return Vec::new();
    };
    let mut out = vec![C64::new(0.0, 0.0); v];
    let q = p.shift_down(v);
    let Some(n) = q.degree() else { return out };
    if n == 0 {
        return out;
    }
    // Scale s = ρ x so that the end coefficients have equal magnitude.
    let c = q.coeffs();
    let rho = (c[0].abs() / c[n].abs()).powf(1.0 / n as f64);
    let rho = if rho.is_finite() && rho > 0.0 {
        rho
    } else {
        1.0
    };
    let scaled = q.scale_s(rho);
    let sc = scaled.coeffs();
    let lead = sc[n];
    let companion = faer::Mat::<f64>::from_fn(n, n, |i, j| {
        if i == 0 {
            -sc[n - 1 - j] / lead
        } else if i == j + 1 {
            1.0
        } else {
            0.0
        }
    });
    let eig = match companion.eigenvalues() {
        Ok(e) => e,
        Err(_) => return out,
    };
    let dq = q.derivative();
    for z in eig {
        let z = C64::new(z.re * rho, z.im * rho);
        out.push(polish(&q, &dq, z));
    }
    pair_conjugates(&mut out[v..]);
    out
}

/// A few Newton steps, kept only while they reduce the residual.
fn polish(p: &Poly, dp: &Poly, mut z: C64) -> C64 {
    let mut r = p.eval_c(z).norm();
    for _ in 0..8 {
        let d = dp.eval_c(z);
        if d.norm() == 0.0 {
            break;
        }
        let next = z - p.eval_c(z) / d;
        let rn = p.eval_c(next).norm();
        if rn.is_nan() || rn >= r {
            break;
        }
        z = next;
        r = rn;
    }
    z
}

/// Makes near-real roots real and pairs complex roots with exact conjugates.
fn pair_conjugates(r: &mut [C64]) {
    for z in r.iter_mut() {
        if z.im.abs() <= 1e-12 * z.norm().max(1e-300) {
            z.im = 0.0;
        }
        if z.re.abs() <= 1e-12 * z.norm().max(1e-300) {
            z.re = 0.0;
        }
    }
    let mut used = vec![false; r.len()];
    for i in 0..r.len() {
        if used[i] || r[i].im <= 0.0 {
            continue;
        }
        let target = r[i].conj();
        let best = (0..r.len())
            .filter(|&j| j != i && !used[j] && r[j].im < 0.0)
            .min_by(|&a, &b| (r[a] - target).norm().total_cmp(&(r[b] - target).norm()));
        if let Some(j) = best {
            let re = 0.5 * (r[i].re + r[j].re);
            let im = 0.5 * (r[i].im - r[j].im);
            r[i] = C64::new(re, im);
            r[j] = C64::new(re, -im);
            used[i] = true;
            used[j] = true;
        }
    }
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
