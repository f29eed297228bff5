//! The Rosenbrock iteration matrix W = I − hγJ, factored on the states that
//! are not pure integrators.
//!
//! A mechanical system's coordinates mostly obey q̇ᵢ = uⱼ: their rows of J
//! are a single 1. Such a row of W reads xᵢ − hγ xⱼ = bᵢ, so xᵢ can be
//! substituted into every other row, and only the remaining states need an
//! LU. On the A220 stick model that is 84 of 150 states, a sixth of the
//! factorisation's work.

use super::dense::{dot, dot2, Lu};
use super::integrator::Iteration;

/// The states kept in the reduced system, in order, and the eliminated
/// ones as (state i, position in the kept states of its j), for n states of
/// which those from `coupled` on influence none, and pure-integrator rows
/// `integrators` (see [`IterationMatrix::new`]).
pub(crate) fn reduction(
    n: usize,
    coupled: usize,
    integrators: &[(usize, usize)],
) -> (Vec<usize>, Vec<(usize, usize)>) {
    let mut declared = vec![false; n];
    for &(i, _) in integrators {
        declared[i] = true;
    }
    let mut eliminated = vec![None; n];
    for &(i, j) in integrators {
        if !declared[j] {
            eliminated[i] = Some(j);
        }
    }
    let kept: Vec<usize> = (0..coupled).filter(|&i| eliminated[i].is_none()).collect();
    let mut pos = vec![usize::MAX; n];
    for (p, &i) in kept.iter().enumerate() {
        pos[i] = p;
    }
    let elim = (0..n)
        .filter_map(|i| eliminated[i].map(|j| (i, pos[j])))
        .collect();
    (kept, elim)
}

/// The rows of J of the states from `coupled` on (quadratures, which
/// influence no state) over the coupled ones: W's solve gives them last, as
/// x_i = b_i + hγ Σ_j J[i, j] x_j.
#[derive(Debug, Clone, Default)]
pub(crate) struct Quadratures {
    n: usize,
    coupled: usize,
    /// Row-major, `coupled` long each.
    rows: Vec<f64>,
}

impl Quadratures {
    pub(crate) fn new(n: usize, coupled: usize) -> Quadratures {
        Quadratures {
            n,
            coupled: coupled.min(n),
            rows: Vec::new(),
        }
    }

    /// Gathers the rows from a row-major n × n Jacobian.
    pub(crate) fn set_jacobian(&mut self, jac: &[f64]) {
        let (n, c) = (self.n, self.coupled);
        self.rows.clear();
        for i in c..n {
            self.rows.extend_from_slice(&jac[i * n..i * n + c]);
        }
    }

    /// With `x` holding the solution on the coupled states and b on the
    /// quadratures, adds hγ Σ_j J[i, j] x_j to each quadrature.
    pub(crate) fn substitute(&self, hg: f64, x: &mut [f64]) {
        let c = self.coupled;
        for (k, i) in (c..self.n).enumerate() {
            let s = dot(&self.rows[k * c..(k + 1) * c], &x[..c]);
            x[i] += hg * s;
        }
    }
}

/// W = I − hγJ, ready to solve W x = b.
pub(crate) struct IterationMatrix {
    n: usize,
    /// The states kept in the LU, in order.
    kept: Vec<usize>,
    /// The eliminated states: (state i, position in `kept` of its j).
    elim: Vec<(usize, usize)>,
    /// J[kept, kept] by columns (column b contiguous), J[kept, eliminated]
    /// by columns and by rows: the Jacobian's blocks, gathered once per
    /// Jacobian so that each factorisation reads them in order. (Deriving
    /// the rows from the columns at each factorisation costs 2 % of the
    /// A220 landing.)
    j_kk: Vec<f64>,
    j_ke_cols: Vec<f64>,
    j_ke: Vec<f64>,
    /// W[kept, eliminated] (kept × elim, row-major).
    w_ke: Vec<f64>,
    /// The rows of J of the uncoupled states (`coupled..n`).
    quadratures: Quadratures,
    /// hγ.
    hg: f64,
    /// The reduced matrix, column-major; its factorisation overwrites it.
    reduced: faer::Mat<f64>,
    /// The reduced matrix's factor; `None` until factored (or when singular).
    lu: Option<Lu>,
    /// The kept and eliminated states' right-hand sides (buffers).
    xk: Vec<f64>,
    xe: Vec<f64>,
}

impl IterationMatrix {
    /// The structure of W for n states, where every (i, j) in
    /// `integrators` declares f_i = y_j (so J's row i is the unit row j, and
    /// j is not itself declared), and the states from `coupled` on
    /// influence no state (their columns of J are zero), so they follow
    /// from the others. Nothing is factored yet: see
    /// [`IterationMatrix::set_jacobian`] and [`IterationMatrix::factor`];
    /// the buffers are kept across factorisations.
    pub(crate) fn new(n: usize, coupled: usize, integrators: &[(usize, usize)]) -> IterationMatrix {
        let coupled = coupled.min(n);
        let (kept, elim) = reduction(n, coupled, integrators);
        let nk = kept.len();
        IterationMatrix {
            n,
            kept,
            elim,
            j_kk: Vec::new(),
            j_ke_cols: Vec::new(),
            j_ke: Vec::new(),
            w_ke: Vec::new(),
            quadratures: Quadratures::new(n, coupled),
            hg: 0.0,
            reduced: faer::Mat::zeros(nk, nk),
            lu: None,
            xk: Vec::new(),
            xe: Vec::new(),
        }
    }
}

impl Iteration for IterationMatrix {
    /// Takes a new row-major n × n Jacobian `jac`; the next
    /// [`IterationMatrix::factor`] uses it.
    fn set_jacobian(&mut self, jac: &[f64]) {
        let n = self.n;
        self.j_kk.clear();
        for &j in &self.kept {
            self.j_kk.extend(self.kept.iter().map(|&i| jac[i * n + j]));
        }
        self.j_ke_cols.clear();
        for &(e, _) in &self.elim {
            self.j_ke_cols
                .extend(self.kept.iter().map(|&i| jac[i * n + e]));
        }
        self.j_ke.clear();
        for &i in &self.kept {
            self.j_ke
                .extend(self.elim.iter().map(|&(e, _)| jac[i * n + e]));
        }
        self.quadratures.set_jacobian(jac);
        self.lu = None;
    }

    /// Factors W = I − hγJ for the last [`IterationMatrix::set_jacobian`];
    /// `false` when the reduced matrix is singular.
    fn factor(&mut self, hg: f64) -> bool {
        let nk = self.kept.len();
        self.hg = hg;
        if self.j_kk.len() != nk * nk {
            return false; // no Jacobian yet
        }
        for b in 0..nk {
            let col = self.reduced.col_as_slice_mut(b);
            for (v, j) in col.iter_mut().zip(&self.j_kk[b * nk..(b + 1) * nk]) {
                *v = -hg * j;
            }
            col[b] += 1.0;
        }
        // Substituting x_e = b_e + hγ x_j adds hγ W[i, e] to column j.
        for (ei, &(_, jp)) in self.elim.iter().enumerate() {
            let col = self.reduced.col_as_slice_mut(jp);
            for (v, j) in col.iter_mut().zip(&self.j_ke_cols[ei * nk..(ei + 1) * nk]) {
                *v += hg * (-hg * j);
            }
        }
        self.w_ke.clear();
        self.w_ke.extend(self.j_ke.iter().map(|j| -hg * j));
        self.lu = Lu::factor(&mut self.reduced);
        self.lu.is_some()
    }

    /// Overwrites `x` with W⁻¹ x, using the last successful
    /// [`IterationMatrix::factor`].
    fn solve(&mut self, x: &mut [f64]) {
        let Some(lu) = &self.lu else {
            return;
        };
        let ne = self.elim.len();
        // The eliminated states' right-hand sides, gathered once so that
        // each kept row's product is over contiguous memory.
        let mut xe = std::mem::take(&mut self.xe);
        xe.clear();
        xe.extend(self.elim.iter().map(|&(e, _)| x[e]));
        let mut xk = std::mem::take(&mut self.xk);
        xk.clear();
        if ne == 0 {
            xk.extend(self.kept.iter().map(|&i| x[i]));
        } else {
            // Two rows at a time share the loads of x_e.
            let mut kept = self.kept.chunks_exact(2);
            for (i, w) in (&mut kept).zip(self.w_ke.chunks_exact(2 * ne)) {
                let (d1, d2) = dot2(&w[..ne], &w[ne..], &xe);
                xk.push(x[i[0]] - d1);
                xk.push(x[i[1]] - d2);
            }
            if let [i] = kept.remainder() {
                let a = self.kept.len() - 1;
                xk.push(x[*i] - dot(&self.w_ke[a * ne..(a + 1) * ne], &xe));
            }
        }
        lu.solve(&mut xk);
        for &(e, jp) in &self.elim {
            x[e] += self.hg * xk[jp];
        }
        for (&i, v) in self.kept.iter().zip(&xk) {
            x[i] = *v;
        }
        self.xk = xk;
        self.xe = xe;
        self.quadratures.substitute(self.hg, x);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reduced_solve_equals_the_full_lu() {
        // y = (q0, q1, u0, u1, z, w): q̇ = u, w a quadrature of the rest.
        let n = 6;
        let mut st = 3u64;
        let mut rnd = || super::super::dense::lcg(&mut st);
        let mut jac = vec![0.0; n * n];
        jac[2] = 1.0;
        jac[n + 3] = 1.0;
        for i in 2..n {
            for j in 0..n - 1 {
                jac[i * n + j] = 40.0 * rnd();
            }
        }
        let hg = 0.01;
        let mut w = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                w[i * n + j] = -hg * jac[i * n + j];
            }
            w[i * n + i] += 1.0;
        }
        let b: Vec<f64> = (0..n).map(|_| rnd()).collect();
        let mut full = b.clone();
        Lu::new(&w, n).expect("regular").solve(&mut full);
        let mut reduced = b.clone();
        let mut w = IterationMatrix::new(n, n - 1, &[(0, 2), (1, 3)]);
        w.set_jacobian(&jac);
        assert!(w.factor(hg), "regular");
        w.solve(&mut reduced);
        for (a, r) in full.iter().zip(&reduced) {
            assert!(
                (a - r).abs() < 1e-12 * (1.0 + a.abs()),
                "{full:?} {reduced:?}"
            );
        }
    }
}
