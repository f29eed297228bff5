//! The dense factorisation the simulator needs at every step (the
//! Rosenbrock iteration matrix), through faer's blocked kernels: several
//! times faster than a textbook loop at n ≈ 150. The mass matrix has its
//! own structured solve ([`super::mass`]).

use faer::linalg::solvers::{PartialPivLu, Solve};
use faer::{MatMut, MatRef};

/// LU with partial pivoting of a row-major n × n matrix.
pub(crate) struct Lu(PartialPivLu<f64>);

impl Lu {
    /// `None` when the matrix is singular or not finite.
    pub(crate) fn new(a: &[f64], n: usize) -> Option<Lu> {
        // Row-major data read as column-major is Aᵀ; factor A itself.
        let at = MatRef::from_column_major_slice(a, n, n);
        let lu = at.transpose().partial_piv_lu();
        let u = lu.U();
        let ok = (0..n).all(|i| {
            let d = u[(i, i)];
            d != 0.0 && d.is_finite()
        });
        ok.then_some(Lu(lu))
    }

    /// Overwrites `x` with A⁻¹ x.
    pub(crate) fn solve(&self, x: &mut [f64]) {
        let n = x.len();
        self.0
            .solve_in_place(MatMut::from_column_major_slice_mut(x, n, 1));
    }
}

/// A dot product in four independent sums, so that it vectorises (a single
/// running sum is a chain of dependent additions).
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

#[cfg(test)]
mod tests {
    use super::*;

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
    fn lu_refuses_a_singular_matrix() {
        assert!(Lu::new(&[1.0, 2.0, 2.0, 4.0], 2).is_none());
    }
}
