//! The lowest modes of `K φ = ω² M φ` only, by shift-inverted subspace
//! iteration with Rayleigh–Ritz (Bathe, "Finite Element Procedures", §11.6)
//! on a sparse Cholesky factor of `A = K + σM`.
//!
//! A touchdown needs the modes below the cut-off (≈ 60 of 1 422 for the
//! A220 at 100 Hz), and the dense solver spends over a second computing the
//! other 1 360. Here each iteration costs p sparse triangular solves and a
//! p × p eigenproblem (p ≈ 2 × the modes wanted), about 100 × less.
//!
//! Ritz values bound the eigenvalues from above, and the iteration converges
//! to the lowest p eigenpairs from random (seeded) start vectors; the block
//! grows until the Ritz values below the cut-off are well inside it, and
//! converged means the eigenvalue estimates of every wanted mode and the
//! next one changed by less than [`TOL`] × the cut-off eigenvalue between
//! iterations (eigenvectors then agree with the dense solver's to ~1e-6;
//! `tests/airframe_eigen.rs`).

use faer::linalg::solvers::Solve;
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::sparse::linalg::matmul::sparse_dense_matmul;
use faer::sparse::{SparseColMat, Triplet};
use faer::{Accum, Mat, Par, Side};

use super::eigen::Eigen;

/// Relative eigenvalue change (of the cut-off eigenvalue) that ends the iteration.
pub const TOL: f64 = 1e-12;

/// Iterations before giving up (each costs ~5 ms at p = 130, n = 1 422).
const MAX_ITER: usize = 200;

/// The nonzeros of a dense row-major n × n matrix as a sparse one.
fn sparse(a: &[f64], n: usize) -> Result<SparseColMat<usize, f64>, String> {
    let triplets: Vec<Triplet<usize, usize, f64>> = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .filter(|&(i, j)| a[i * n + j] != 0.0)
        .map(|(i, j)| Triplet::new(i, j, a[i * n + j]))
        .collect();
    SparseColMat::try_new_from_triplets(n, n, &triplets)
        .map_err(|_| format!("the sparse {n} × {n} matrix could not be assembled"))
}

/// `out = m · x`.
fn mul(m: &SparseColMat<usize, f64>, x: &Mat<f64>, out: &mut Mat<f64>) {
    sparse_dense_matmul(
        out.as_mut(),
        Accum::Replace,
        m.as_ref(),
        x.as_ref(),
        1.0,
        Par::Seq,
    );
}

/// Deterministic uniform numbers in (−½, ½) (SplitMix64).
fn random(seed: &mut u64) -> f64 {
    *seed = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *seed;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64 - 0.5
}

/// Eigenpairs with ω² ≤ `w2_max` (and, if the structure is free, its rigid
/// modes), lowest first, mass-normalised. `None` when the wanted modes are
/// too many for a subspace to pay off (the caller then solves densely).
pub fn solve_lowest(
    k: &[f64],
    m: &[f64],
    n: usize,
    sigma: f64,
    w2_max: f64,
) -> Result<Option<Eigen>, String> {
    let lam_cut = w2_max + sigma;
    let mut triplets = Vec::new();
    for i in 0..n {
        for j in 0..=i {
            let v = k[i * n + j] + sigma * m[i * n + j];
            if v != 0.0 {
                triplets.push(Triplet::new(i, j, v));
            }
        }
    }
    let a = SparseColMat::<usize, f64>::try_new_from_triplets(n, n, &triplets)
        .map_err(|_| "the sparse matrix K + σM could not be assembled".to_string())?;
    let llt = a
        .sp_cholesky(Side::Lower)
        .map_err(|_| "K + σM is not positive definite: a DOF has neither stiffness nor mass, or a mass is negative".to_string())?;
    let mass = sparse(m, n)?;

    let mut seed = 0x1a2b_3c4d_u64;
    let mut p = 48.min(n);
    let mut x = Mat::<f64>::from_fn(n, p, |_, _| random(&mut seed));
    let mut prev: Vec<f64> = Vec::new();
    for _ in 0..MAX_ITER {
        // Y = A⁻¹ M X; Rayleigh–Ritz with Aᵣ = Yᵀ(M X) (as A Y = M X), Mᵣ = Yᵀ M Y.
        let mut mx = Mat::<f64>::zeros(n, p);
        mul(&mass, &x, &mut mx);
        let mut y = mx.clone();
        llt.solve_in_place(y.as_mut());
        let mut my = Mat::<f64>::zeros(n, p);
        mul(&mass, &y, &mut my);
        let ar = y.transpose() * &mx;
        let mr = y.transpose() * &my;
        let (lam, z) = ritz(&ar, &mr)?;
        x = &y * &z;
        let wanted = lam.iter().take_while(|&&l| l <= lam_cut).count();
        // The block must reach well beyond the cut-off for the wanted modes
        // to converge quickly; grow it (keeping the current vectors) if not.
        let margin = 8.max(wanted / 2);
        if wanted + margin > p {
            let grown = 2 * wanted + 8;
            if grown > n / 3 {
                return Ok(None);
            }
            let mut bigger = Mat::<f64>::zeros(n, grown);
            for c in 0..grown {
                for r in 0..n {
                    bigger[(r, c)] = if c < p { x[(r, c)] } else { random(&mut seed) };
                }
            }
            x = bigger;
            p = grown;
            prev.clear();
            continue;
        }
        let check = (wanted + 1).min(p);
        let converged =
            prev.len() >= check && (0..check).all(|i| (lam[i] - prev[i]).abs() <= TOL * lam_cut);
        prev = lam.clone();
        if converged {
            return Ok(Some(Eigen {
                omega2: lam[..wanted].iter().map(|l| l - sigma).collect(),
                shapes: (0..wanted)
                    .map(|c| (0..n).map(|r| x[(r, c)]).collect())
                    .collect(),
            }));
        }
    }
    Err(format!(
        "subspace iteration did not converge in {MAX_ITER} iterations"
    ))
}

/// Solves the projected problem `Aᵣ z = λ Mᵣ z` (ascending λ, `zᵀ Mᵣ z = 1`)
/// by a Cholesky of the diagonally scaled Mᵣ.
fn ritz(ar: &Mat<f64>, mr: &Mat<f64>) -> Result<(Vec<f64>, Mat<f64>), String> {
    let p = ar.nrows();
    let d: Vec<f64> = (0..p)
        .map(|i| 1.0 / mr[(i, i)].max(f64::MIN_POSITIVE).sqrt())
        .collect();
    let ms = Mat::<f64>::from_fn(p, p, |i, j| 0.5 * (mr[(i, j)] + mr[(j, i)]) * d[i] * d[j]);
    let chol = ms
        .llt(Side::Lower)
        .map_err(|_| "the subspace lost rank (Mᵣ is not positive definite)".to_string())?;
    let l = chol.L();
    // C = L⁻¹ (D Aᵣ D) L⁻ᵀ.
    let mut c = Mat::<f64>::from_fn(p, p, |i, j| 0.5 * (ar[(i, j)] + ar[(j, i)]) * d[i] * d[j]);
    solve_lower_triangular_in_place(l, c.as_mut(), Par::Seq);
    let mut c = c.transpose().to_owned();
    solve_lower_triangular_in_place(l, c.as_mut(), Par::Seq);
    let c = Mat::<f64>::from_fn(p, p, |i, j| 0.5 * (c[(i, j)] + c[(j, i)]));
    let evd = c
        .self_adjoint_eigen(Side::Lower)
        .map_err(|_| "the projected eigenproblem did not converge".to_string())?;
    let s = evd.S().column_vector();
    let mut z = evd.U().to_owned();
    solve_upper_triangular_in_place(l.transpose(), z.as_mut(), Par::Seq);
    for i in 0..p {
        for j in 0..p {
            z[(i, j)] *= d[i];
        }
    }
    let mut order: Vec<usize> = (0..p).collect();
    order.sort_by(|&a, &b| s[a].total_cmp(&s[b]));
    let lam: Vec<f64> = order.iter().map(|&i| s[i]).collect();
    let z = Mat::<f64>::from_fn(p, p, |i, j| z[(i, order[j])]);
    Ok((lam, z))
}
