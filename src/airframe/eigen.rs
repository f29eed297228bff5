//! The generalised symmetric-definite eigenproblem `K φ = ω² M φ` with faer.
//!
//! faer has no dsygv. Reducing with a Cholesky of M loses accuracy on the
//! low modes (the spectrum spans ~1e11) and fails for a free-free K, so the
//! shifted stiffness `A = K + σ M = L Lᵀ` is factored instead (rust-crates.md
//! §3): `L⁻¹ M L⁻ᵀ ψ = μ ψ`, `ω² = 1/μ − σ`, `φ = L⁻ᵀ ψ`, and the largest μ are
//! the lowest modes. `φᵀ A φ = 1` gives `φᵀ M φ = μ`, which mass-normalises φ.

use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{Mat, Par, Side};

/// Eigenpairs, lowest ω² first; shapes mass-normalised (`φᵀ M φ = 1`).
#[derive(Debug, Clone)]
pub struct Eigen {
    pub omega2: Vec<f64>,
    /// Column `j` of the row-major n × m matrix is mode `j`.
    pub shapes: Vec<Vec<f64>>,
}

/// Solves for every mode with nonzero modal mass. `sigma` (rad²/s²) must
/// make `K + σM` positive definite (any σ > 0 does for a structure whose
/// every DOF has stiffness or mass).
pub fn solve(k: &[f64], m: &[f64], n: usize, sigma: f64) -> Result<Eigen, String> {
    if n == 0 {
        return Ok(Eigen {
            omega2: Vec::new(),
            shapes: Vec::new(),
        });
    }
    let a = Mat::<f64>::from_fn(n, n, |i, j| k[i * n + j] + sigma * m[i * n + j]);
    let llt = a
        .llt(Side::Lower)
        .map_err(|_| "K + σM is not positive definite: a DOF has neither stiffness nor mass, or a mass is negative".to_string())?;
    let l = llt.L();
    // C = L⁻¹ M L⁻ᵀ: solve L X = M, then L Cᵀ = Xᵀ (C is symmetric).
    let mut x = Mat::<f64>::from_fn(n, n, |i, j| m[i * n + j]);
    solve_lower_triangular_in_place(l, x.as_mut(), Par::Seq);
    let mut c = x.transpose().to_owned();
    solve_lower_triangular_in_place(l, c.as_mut(), Par::Seq);
    let c = Mat::<f64>::from_fn(n, n, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
    let evd = c
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| "the symmetric eigensolver did not converge".to_string())?;
    let s = evd.S().column_vector();
    let u = evd.U();
    // φ = L⁻ᵀ ψ for all ψ at once.
    let mut phi = u.to_owned();
    solve_upper_triangular_in_place(l.transpose(), phi.as_mut(), Par::Seq);
    let scale = 1e-12 * s.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
    let mut out: Vec<(f64, Vec<f64>)> = Vec::new();
    for j in 0..n {
        let mu = s[j];
        if mu <= scale {
            continue; // massless: infinite frequency
        }
        let w2 = 1.0 / mu - sigma;
        let norm = 1.0 / mu.sqrt();
        out.push((w2, (0..n).map(|i| phi[(i, j)] * norm).collect()));
    }
    out.sort_by(|p, q| p.0.total_cmp(&q.0));
    Ok(Eigen {
        omega2: out.iter().map(|p| p.0).collect(),
        shapes: out.into_iter().map(|p| p.1).collect(),
    })
}

/// Below this many DOFs the dense solver is as fast as the subspace one.
pub const DENSE_UP_TO: usize = 400;

/// The modes with ω² ≤ `w2_max` (rigid modes included), and possibly more:
/// by subspace iteration for large models, densely for small ones or when
/// the wanted modes are a large part of the spectrum.
pub fn solve_up_to(
    k: &[f64],
    m: &[f64],
    n: usize,
    sigma: f64,
    w2_max: f64,
) -> Result<Eigen, String> {
    if n > DENSE_UP_TO && w2_max.is_finite() {
        if let Some(e) = super::subspace::solve_lowest(k, m, n, sigma, w2_max)? {
            return Ok(e);
        }
    }
    solve(k, m, n, sigma)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_masses_on_a_spring_free_free() {
        // m1 = 1, m2 = 2, k = 3: ω² = 0 and k (1/m1 + 1/m2) = 4.5.
        let k = [3.0, -3.0, -3.0, 3.0];
        let m = [1.0, 0.0, 0.0, 2.0];
        let e = solve(&k, &m, 2, 1.0).expect("solves");
        assert!(e.omega2[0].abs() < 1e-12);
        assert!((e.omega2[1] - 4.5).abs() < 1e-12);
        let p = &e.shapes[1];
        let gm = p[0] * p[0] + 2.0 * p[1] * p[1];
        assert!((gm - 1.0).abs() < 1e-12);
    }
}
