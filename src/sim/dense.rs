//! The dense factorisation the simulator needs at every step (the
//! Rosenbrock iteration matrix), through faer's blocked kernels: several
//! times faster than a textbook loop at n ≈ 150. The mass matrix has its
//! own structured solve ([`super::mass`]).

/// LU with partial pivoting of a row-major n × n matrix: factored by faer,
/// then kept as row-major factors, so that a solve is two substitutions over
/// contiguous rows (faer's general solve costs as much again at n ≈ 80).
#[derive(Debug, Clone)]
pub(crate) struct Lu {
    n: usize,
    /// L (unit, strictly below the diagonal) and U, row-major.
    lu: Vec<f64>,
    /// Row i of P A is row `perm[i]` of A.
    perm: Vec<usize>,
}

impl Lu {
    /// `None` when the matrix is singular or not finite.
    pub(crate) fn new(a: &[f64], n: usize) -> Option<Lu> {
        let mut m = faer::Mat::from_fn(n, n, |i, j| a[i * n + j]);
        Lu::factor(&mut m)
    }

    /// Factors the square matrix `m` in place (it is overwritten): faer's
    /// in-place LU, without `PartialPivLu`'s split into separate L and U
    /// matrices. `None` when singular or not finite.
    pub(crate) fn factor(m: &mut faer::Mat<f64>) -> Option<Lu> {
        use faer::dyn_stack::{MemBuffer, MemStack};
        use faer::linalg::lu::partial_pivoting::factor::{lu_in_place, lu_in_place_scratch};
        let n = m.nrows();
        let (mut fwd, mut bwd) = (vec![0usize; n], vec![0usize; n]);
        let par = faer::Par::Seq;
        let mut mem = MemBuffer::new(lu_in_place_scratch::<usize, f64>(
            n,
            n,
            par,
            Default::default(),
        ));
        lu_in_place(
            m.as_mut(),
            &mut fwd,
            &mut bwd,
            par,
            MemStack::new(&mut mem),
            Default::default(),
        );
        let mut lu = vec![0.0; n * n];
        for j in 0..n {
            for (i, v) in m.col_as_slice(j).iter().enumerate() {
                lu[i * n + j] = *v;
            }
        }
        let ok = (0..n).all(|i| {
            let d = lu[i * n + i];
            d != 0.0 && d.is_finite()
        });
        if !ok {
            return None;
        }
        Some(Lu { n, lu, perm: fwd })
    }

    /// Factors the row-major n × n matrix `a` row by row (right-looking,
    /// partial pivoting): below n ≈ 60, faster than faer's blocked kernels,
    /// whose set-up dominates there. `None` when singular or not finite.
    pub(crate) fn factor_rows(mut a: Vec<f64>, n: usize) -> Option<Lu> {
        let mut perm: Vec<usize> = (0..n).collect();
        for k in 0..n {
            let mut p = k;
            let mut big = a[k * n + k].abs();
            for i in k + 1..n {
                let v = a[i * n + k].abs();
                if v > big {
                    (p, big) = (i, v);
                }
            }
            if big.is_nan() || big <= 0.0 || !big.is_finite() {
                return None;
            }
            if p != k {
                let (top, bottom) = a.split_at_mut(p * n);
                top[k * n..(k + 1) * n].swap_with_slice(&mut bottom[..n]);
                perm.swap(k, p);
            }
            let (top, below) = a.split_at_mut((k + 1) * n);
            let pivot = &top[k * n + k..(k + 1) * n];
            let inv = 1.0 / pivot[0];
            for row in below.chunks_exact_mut(n) {
                let l = row[k] * inv;
                row[k] = l;
                if l != 0.0 {
                    for (v, u) in row[k + 1..].iter_mut().zip(&pivot[1..]) {
                        *v -= l * u;
                    }
                }
            }
        }
        Some(Lu { n, lu: a, perm })
    }

    /// The factor's storage, for the next matrix of the same size.
    pub(crate) fn into_storage(self) -> Vec<f64> {
        self.lu
    }

    /// Overwrites `x` with A⁻¹ x.
    pub(crate) fn solve(&self, x: &mut [f64]) {
        let mut buf = Vec::new();
        self.solve_with(x, &mut buf);
    }

    /// [`Lu::solve`] with a buffer of the caller's.
    pub(crate) fn solve_with(&self, x: &mut [f64], buf: &mut Vec<f64>) {
        let n = self.n;
        buf.clear();
        buf.extend(self.perm.iter().map(|&p| x[p]));
        x.copy_from_slice(buf);
        for i in 1..n {
            x[i] -= dot(&self.lu[i * n..i * n + i], &x[..i]);
        }
        for i in (0..n).rev() {
            let s = x[i] - dot(&self.lu[i * n + i + 1..(i + 1) * n], &x[i + 1..]);
            x[i] = s / self.lu[i * n + i];
        }
    }
}

/// A dot product in four independent sums, so that it vectorises (a single
/// running sum is a chain of dependent additions).
#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a4, b4) = (a[..n].chunks_exact(4), b[..n].chunks_exact(4));
    let tail: f64 = a4
        .remainder()
        .iter()
        .zip(b4.remainder())
        .map(|(x, y)| x * y)
        .sum();
    let mut acc = [0.0; 4];
    for (x, y) in a4.zip(b4) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// (a·c, b·c), each summed exactly as [`dot`] sums it.
#[inline]
pub(crate) fn dot2(a: &[f64], b: &[f64], c: &[f64]) -> (f64, f64) {
    let n = c.len().min(a.len()).min(b.len());
    let (a4, b4, c4) = (
        a[..n].chunks_exact(4),
        b[..n].chunks_exact(4),
        c[..n].chunks_exact(4),
    );
    let tail = |x: &[f64]| -> f64 { x.iter().zip(c4.remainder()).map(|(x, y)| x * y).sum() };
    let (ta, tb) = (tail(a4.remainder()), tail(b4.remainder()));
    let (mut sa, mut sb) = ([0.0; 4], [0.0; 4]);
    for ((x, y), z) in a4.zip(b4).zip(c4) {
        for k in 0..4 {
            sa[k] += x[k] * z[k];
            sb[k] += y[k] * z[k];
        }
    }
    (
        (sa[0] + sa[1]) + (sa[2] + sa[3]) + ta,
        (sb[0] + sb[1]) + (sb[2] + sb[3]) + tb,
    )
}

/// A small deterministic pseudo-random stream in [−0.5, 0.5), for tests.
#[cfg(test)]
pub(crate) fn lcg(state: &mut u64) -> f64 {
    *state = state
        .wrapping_mul(6_364_136_223_846_793_005)
        .wrapping_add(1);
    ((*state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dot2_sums_each_product_exactly_as_dot() {
        // The factorisations rely on this for results that do not depend on
        // which rows were paired.
        let mut st = 11u64;
        for n in 0..13 {
            let v: Vec<Vec<f64>> = (0..3)
                .map(|_| (0..n).map(|_| 1e3 * lcg(&mut st)).collect())
                .collect();
            let (x, y) = dot2(&v[0], &v[1], &v[2]);
            assert_eq!(x.to_bits(), dot(&v[0], &v[2]).to_bits(), "n = {n}");
            assert_eq!(y.to_bits(), dot(&v[1], &v[2]).to_bits(), "n = {n}");
        }
    }

    #[test]
    fn lu_solves_a_system_that_needs_pivoting() {
        // Row-major, zero leading pivot.
        let a = [0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 2.0, 0.0, 3.0];
        let x = [1.0, -2.0, 0.5];
        let mut b: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| a[i * 3 + j] * x[j]).sum())
            .collect();
        Lu::new(&a, 3).expect("regular").solve(&mut b);
        for (bi, xi) in b.iter().zip(x) {
            assert!((bi - xi).abs() < 1e-14, "{b:?}");
        }
    }

    #[test]
    fn lu_solves_a_larger_pivoting_system() {
        let n = 40;
        let mut st = 11u64;
        let mut rnd = || lcg(&mut st);
        let a: Vec<f64> = (0..n * n).map(|_| rnd()).collect();
        let x: Vec<f64> = (0..n).map(|_| rnd()).collect();
        let mut b: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| a[i * n + j] * x[j]).sum())
            .collect();
        Lu::new(&a, n).expect("regular").solve(&mut b);
        for (bi, xi) in b.iter().zip(&x) {
            assert!((bi - xi).abs() < 1e-10, "{bi} vs {xi}");
        }
    }

    #[test]
    fn lu_refuses_a_singular_matrix() {
        assert!(Lu::new(&[1.0, 2.0, 2.0, 4.0], 2).is_none());
        assert!(Lu::factor_rows(vec![1.0, 2.0, 2.0, 4.0], 2).is_none());
    }

    #[test]
    fn the_row_lu_solves_what_faer_solves() {
        let n = 45;
        let mut st = 17u64;
        let mut a: Vec<f64> = (0..n * n).map(|_| lcg(&mut st)).collect();
        a[0] = 0.0; // a zero leading pivot
        let x: Vec<f64> = (0..n).map(|_| lcg(&mut st)).collect();
        let b: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| a[i * n + j] * x[j]).sum())
            .collect();
        let (mut by_rows, mut by_faer) = (b.clone(), b);
        Lu::factor_rows(a.clone(), n)
            .expect("regular")
            .solve(&mut by_rows);
        Lu::new(&a, n).expect("regular").solve(&mut by_faer);
        for ((r, f), xi) in by_rows.iter().zip(&by_faer).zip(&x) {
            assert!(
                (r - xi).abs() < 1e-10 && (r - f).abs() < 1e-11,
                "{r} {f} {xi}"
            );
        }
    }
}
