//! The Rosenbrock iteration matrix of a modal airframe, solved through its
//! structure: a Jacobian (row-major, with the shape of
//! [`super::system::Aircraft`]'s) and the mass matrix at its state →
//! W⁻¹ b, equal to the dense [`super::iteration::IterationMatrix`]'s to
//! rounding, at a cost that grows linearly with the number of modes.
//!
//! The airframe's accelerations are u̇ = M⁻¹ F, and the Jacobian's modal
//! columns are those of the linear modes, ∂u̇/∂η_k = −ω_k² M⁻¹ e_k and
//! ∂u̇/∂η̇_k = −2ζ_kω_k M⁻¹ e_k (nothing else depends on a mode in the
//! Jacobian). Multiplying W's velocity rows by M (the *mass form*) and
//! substituting the positions η = b_η + hγ η̇ as the dense matrix does, the
//! modal block becomes
//!
//! ```text
//! A_mm = Λ + Φᵀ Q Φ,   Λ = diag(1 + hγ 2ζ_kω_k + (hγ)² ω_k²)
//! ```
//!
//! with Φ the gear attachments' mode shapes (6 rows per gear) and Q the
//! gear points' mass seen at the attachments ([`super::mass::Interface`]).
//! The other kept states r (Euler angles, rigid and gear speeds, tyre and
//! strut states: ~27) couple to the modes through Φ as well: A_rm = Yᵀ Φ.
//! With μ = Φ x_m (the attachments' motion, 6 per gear), the modal unknowns
//! drop out:
//!
//! ```text
//! [ I + E Q   Φ Λ⁻¹ A_mr ] [ μ   ]   [ Φ Λ⁻¹ c_m ]      E = Φ Λ⁻¹ Φᵀ
//! [ Yᵀ        A_rr       ] [ x_r ] = [ c_r       ]
//! x_m = Λ⁻¹ (c_m − Φᵀ Q μ − A_mr x_r)
//! ```
//!
//! one LU of 6·gears + 27 unknowns (45 on the A220) instead of 83, and
//! solves that touch each mode a few times. Invariant: the solution is the
//! dense one's for the same Jacobian (unit test below, ≤ 1e-12).

use super::dense::{dot, Lu};
use super::integrator::Iteration;
use super::iteration::reduction;
use super::mass::MassFactor;

/// W for a modal airframe (see the module docs).
#[derive(Debug, Clone)]
pub(crate) struct ModalIteration {
    n: usize,
    coupled: usize,
    /// Generalised coordinates, modes, attachment rows (6 per gear).
    nq: usize,
    nm: usize,
    na: usize,
    /// (ω rad/s, ζ) per mode.
    modes: Vec<(f64, f64)>,
    /// Φ (na × nm, row-major).
    phi: Vec<f64>,
    /// The eliminated states (state e, the state of its speed).
    elim: Vec<(usize, usize)>,
    /// The kept states other than the modal speeds, in order, each with
    /// its eliminated position (if any).
    rest: Vec<(usize, Option<usize>)>,
    /// The mass matrix at the Jacobian's state.
    mass: Option<MassFactor>,
    /// Per Jacobian, by rest column j (each `nm` resp. `nr` long): the mass
    /// form of W's column at hγ = 0 (t0), of J's column (t1) and of J's
    /// column of j's eliminated position (t2), over the modal and the rest
    /// rows.
    t0_m: Vec<f64>,
    t1_m: Vec<f64>,
    t2_m: Vec<f64>,
    t0_r: Vec<f64>,
    t1_r: Vec<f64>,
    t2_r: Vec<f64>,
    /// Y (na × nr, by columns) and Q per gear.
    y: Vec<f64>,
    /// The rest rows' scaling, 1 / their diagonal at hγ = 0 (M_cc on a
    /// speed): the mass form multiplies W's rows by M, whose condition
    /// (kg next to kg·m² next to unit modal masses) the residual would
    /// otherwise inherit.
    row_scale: Vec<f64>,

    q: Vec<[[f64; 6]; 6]>,
    /// The rows of J of the uncoupled states over the coupled ones.
    j_down: Vec<f64>,
    /// Per factorisation: hγ, A_mr (nm × nr, by columns) and the LU of
    /// the bordered system (Λ and the rest in `buf`).
    hg: f64,
    a_mr: Vec<f64>,
    lu: Option<Lu>,
    buf: Buffers,
    /// Buffers.
    full: Vec<f64>,
    mx: Vec<f64>,
}

impl ModalIteration {
    /// The structure for `n` states of which those from `coupled` on are
    /// quadratures, `nq` generalised coordinates (6 rigid, the modes, then
    /// the gear coordinates) with their speeds from `nq` on, pure-integrator
    /// rows `integrators`, the modes' (ω, ζ) and per gear its attachment's
    /// (translation, rotation) in each mode.
    pub(crate) fn new(
        n: usize,
        coupled: usize,
        nq: usize,
        integrators: &[(usize, usize)],
        modes: &[(f64, f64)],
        shapes: &[&[([f64; 3], [f64; 3])]],
    ) -> ModalIteration {
        let (nm, na) = (modes.len(), 6 * shapes.len());
        let mut phi = vec![0.0; na * nm];
        for (g, shape) in shapes.iter().enumerate() {
            for (k, (t, r)) in shape.iter().enumerate() {
                for i in 0..3 {
                    phi[(6 * g + i) * nm + k] = t[i];
                    phi[(6 * g + 3 + i) * nm + k] = r[i];
                }
            }
        }
        let (kept, elim) = reduction(n, coupled.min(n), integrators);
        let elim: Vec<(usize, usize)> = elim.into_iter().map(|(e, p)| (e, kept[p])).collect();
        let modal_speed = |s: usize| (nq + 6..nq + 6 + nm).contains(&s);
        let rest = kept
            .iter()
            .filter(|&&s| !modal_speed(s))
            .map(|&s| (s, elim.iter().find(|&&(_, v)| v == s).map(|&(e, _)| e)))
            .collect();
        ModalIteration {
            n,
            coupled: coupled.min(n),
            nq,
            nm,
            na,
            modes: modes.to_vec(),
            phi,
            elim,
            rest,
            mass: None,
            t0_m: Vec::new(),
            t1_m: Vec::new(),
            t2_m: Vec::new(),
            t0_r: Vec::new(),
            t1_r: Vec::new(),
            t2_r: Vec::new(),
            y: Vec::new(),
            row_scale: Vec::new(),

            q: Vec::new(),
            j_down: Vec::new(),
            hg: 0.0,
            a_mr: Vec::new(),
            lu: None,
            buf: Buffers::default(),
            full: Vec::new(),
            mx: Vec::new(),
        }
    }

    /// The mass matrix at the state of the next Jacobian (assembled and
    /// factored there).
    pub(crate) fn set_mass(&mut self, mass: &MassFactor) {
        match &mut self.mass {
            Some(m) => m.clone_from(mass),
            None => self.mass = Some(mass.clone()),
        }
    }

    /// The mass form of a full-length vector v over the kept rows: M v on
    /// the speeds, v itself elsewhere; appended to `m` (modal rows) and
    /// `r` (rest rows).
    fn mass_form(&mut self, v: &[f64], m: &mut Vec<f64>, r: &mut Vec<f64>) {
        let (nq, nm) = (self.nq, self.nm);
        let mut mx = std::mem::take(&mut self.mx);
        mx.resize(nq, 0.0);
        if let Some(mass) = &self.mass {
            mass.apply(&v[nq..2 * nq], &mut mx);
        }
        m.extend_from_slice(&mx[6..6 + nm]);
        r.extend(self.rest.iter().map(|&(s, _)| {
            if (nq..2 * nq).contains(&s) {
                mx[s - nq]
            } else {
                v[s]
            }
        }));
        self.mx = mx;
    }

    /// Column `col` of the row-major Jacobian into `self.full`.
    fn column(&mut self, jac: &[f64], col: Option<usize>) {
        let n = self.n;
        self.full.clear();
        match col {
            Some(c) => self.full.extend((0..n).map(|i| jac[i * n + c])),
            None => self.full.resize(n, 0.0),
        }
    }
}

impl Iteration for ModalIteration {
    fn set_jacobian(&mut self, jac: &[f64]) {
        let (n, nq, na) = (self.n, self.nq, self.na);
        let (mut t0_m, mut t1_m, mut t2_m) = (Vec::new(), Vec::new(), Vec::new());
        let (mut t0_r, mut t1_r, mut t2_r) = (Vec::new(), Vec::new(), Vec::new());
        std::mem::swap(&mut t0_m, &mut self.t0_m);
        std::mem::swap(&mut t1_m, &mut self.t1_m);
        std::mem::swap(&mut t2_m, &mut self.t2_m);
        std::mem::swap(&mut t0_r, &mut self.t0_r);
        std::mem::swap(&mut t1_r, &mut self.t1_r);
        std::mem::swap(&mut t2_r, &mut self.t2_r);
        for v in [
            &mut t0_m, &mut t1_m, &mut t2_m, &mut t0_r, &mut t1_r, &mut t2_r,
        ] {
            v.clear();
        }
        let iface = self
            .mass
            .as_ref()
            .map(MassFactor::interface)
            .unwrap_or_default();
        let nc = 6 + (nq - 6 - self.nm);
        self.y.clear();
        for j in 0..self.rest.len() {
            let (s, pos) = self.rest[j];
            let coord = (nq..2 * nq).contains(&s).then(|| s - nq);
            // Y: the rest speed's coupling to the attachments.
            let c = coord.and_then(|c| match c {
                0..=5 => Some(c),
                c if c >= 6 + self.nm => Some(c - self.nm),
                _ => None,
            });
            for a in 0..na {
                let v = c.map_or(0.0, |c| iface.c.get(a * nc + c).copied().unwrap_or(0.0));
                self.y.push(v);
            }
            self.full.clear();
            self.full.resize(n, 0.0);
            self.full[s] = 1.0;
            let unit = std::mem::take(&mut self.full);
            self.mass_form(&unit, &mut t0_m, &mut t0_r);
            self.full = unit;
            self.column(jac, Some(s));
            let col = std::mem::take(&mut self.full);
            self.mass_form(&col, &mut t1_m, &mut t1_r);
            self.full = col;
            if pos.is_some() {
                self.column(jac, pos);
                let col = std::mem::take(&mut self.full);
                self.mass_form(&col, &mut t2_m, &mut t2_r);
                self.full = col;
            } else {
                t2_m.resize(t2_m.len() + self.nm, 0.0);
                t2_r.resize(t2_r.len() + self.rest.len(), 0.0);
            }
        }
        let nr = self.rest.len();
        self.row_scale.clear();
        self.row_scale
            .extend((0..nr).map(|i| 1.0 / t0_r[i * nr + i].abs().max(f64::MIN_POSITIVE)));
        for t in [&mut t0_r, &mut t1_r, &mut t2_r] {
            for col in t.chunks_exact_mut(nr) {
                for (v, r) in col.iter_mut().zip(&self.row_scale) {
                    *v *= r;
                }
            }
        }
        for (col, r) in self.y.chunks_exact_mut(na).zip(&self.row_scale) {
            col.iter_mut().for_each(|v| *v *= r);
        }
        self.q = iface.q;
        self.t0_m = t0_m;
        self.t1_m = t1_m;
        self.t2_m = t2_m;
        self.t0_r = t0_r;
        self.t1_r = t1_r;
        self.t2_r = t2_r;
        let c = self.coupled;
        self.j_down.clear();
        for i in c..n {
            self.j_down.extend_from_slice(&jac[i * n..i * n + c]);
        }
        self.lu = None;
    }

    fn factor(&mut self, hg: f64) -> bool {
        let (nm, na, nr) = (self.nm, self.na, self.rest.len());
        if self.t0_r.len() != nr * nr || self.mass.is_none() {
            return false; // no Jacobian yet
        }
        self.hg = hg;
        let bf = &mut self.buf;
        bf.lam.clear();
        bf.lam.extend(
            self.modes
                .iter()
                .map(|&(w, z)| 1.0 + hg * 2.0 * z * w + hg * hg * w * w),
        );
        combine(&mut self.a_mr, &self.t0_m, &self.t1_m, &self.t2_m, hg);
        combine(&mut bf.a_rr, &self.t0_r, &self.t1_r, &self.t2_r, hg);
        // Φ Λ⁻¹ (na × nm).
        bf.pl.clear();
        for row in self.phi.chunks_exact(nm) {
            bf.pl.extend(row.iter().zip(&bf.lam).map(|(p, l)| p / l));
        }
        // The bordered system, row-major: [I + E Q, Φ Λ⁻¹ A_mr; Yᵀ, A_rr].
        let ns = na + nr;
        let mut small = std::mem::take(&mut bf.small);
        small.clear();
        small.resize(ns * ns, 0.0);
        // E = Φ Λ⁻¹ Φᵀ.
        bf.e.clear();
        bf.e.resize(na * na, 0.0);
        for a in 0..na {
            for b in 0..=a {
                let v = dot(
                    &bf.pl[a * nm..(a + 1) * nm],
                    &self.phi[b * nm..(b + 1) * nm],
                );
                bf.e[a * na + b] = v;
                bf.e[b * na + a] = v;
            }
        }
        for a in 0..na {
            let row = &mut small[a * ns..(a + 1) * ns];
            let e = &bf.e[a * na..(a + 1) * na];
            for (g, q) in self.q.iter().enumerate() {
                let eg = &e[6 * g..6 * g + 6];
                for (bi, out) in row[6 * g..6 * g + 6].iter_mut().enumerate() {
                    *out = (0..6).map(|c| eg[c] * q[c][bi]).sum();
                }
            }
            row[a] += 1.0;
            let pla = &bf.pl[a * nm..(a + 1) * nm];
            for (j, out) in row[na..].iter_mut().enumerate() {
                *out = dot(pla, &self.a_mr[j * nm..(j + 1) * nm]);
            }
        }
        for i in 0..nr {
            let row = &mut small[(na + i) * ns..(na + i + 1) * ns];
            row[..na].copy_from_slice(&self.y[i * na..(i + 1) * na]);
            for (j, out) in row[na..].iter_mut().enumerate() {
                *out = bf.a_rr[j * nr + i];
            }
        }
        let old = self.lu.take();
        self.lu = Lu::factor_rows(small, ns);
        bf.small = old.map(Lu::into_storage).unwrap_or_default();
        self.lu.is_some()
    }

    fn solve(&mut self, x: &mut [f64]) {
        let Some(lu) = self.lu.take() else {
            return;
        };
        let (nq, nm, na, nr) = (self.nq, self.nm, self.na, self.rest.len());
        let hg = self.hg;
        let mut bf = std::mem::take(&mut self.buf);
        bf.b.clear();
        bf.b.extend_from_slice(x);
        let b = &bf.b;
        // The right-hand side in mass form, with the eliminated positions
        // substituted: c = T (b + hγ Σ_e J_e b_e).
        bf.cm.clear();
        bf.cr.clear();
        self.mass_form(b, &mut bf.cm, &mut bf.cr);
        let (cm, cr) = (&mut bf.cm, &mut bf.cr);
        for (c, r) in cr.iter_mut().zip(&self.row_scale) {
            *c *= r;
        }
        for (j, &(_, pos)) in self.rest.iter().enumerate() {
            if let Some(e) = pos {
                let be = hg * b[e];
                for (c, t) in cm.iter_mut().zip(&self.t2_m[j * nm..(j + 1) * nm]) {
                    *c += be * t;
                }
                for (c, t) in cr.iter_mut().zip(&self.t2_r[j * nr..(j + 1) * nr]) {
                    *c += be * t;
                }
            }
        }
        for (k, (c, &(w, _))) in cm.iter_mut().zip(&self.modes).enumerate() {
            *c -= hg * w * w * b[6 + k];
        }
        // The bordered system: [μ; x_r].
        bf.z.clear();
        for a in 0..na {
            bf.z.push(dot(&bf.pl[a * nm..(a + 1) * nm], cm));
        }
        bf.z.extend_from_slice(cr);
        lu.solve_with(&mut bf.z, &mut bf.perm);
        let (mu, xr) = bf.z.split_at(na);
        // x_m = Λ⁻¹ (c_m − Φᵀ Q μ − A_mr x_r).
        for (g, q) in self.q.iter().enumerate() {
            let m = &mu[6 * g..6 * g + 6];
            for (i, qi) in q.iter().enumerate() {
                let qmu: f64 = (0..6).map(|c| qi[c] * m[c]).sum();
                for (v, p) in cm
                    .iter_mut()
                    .zip(&self.phi[(6 * g + i) * nm..(6 * g + i + 1) * nm])
                {
                    *v -= p * qmu;
                }
            }
        }
        for (j, xj) in xr.iter().enumerate() {
            for (v, a) in cm.iter_mut().zip(&self.a_mr[j * nm..(j + 1) * nm]) {
                *v -= a * xj;
            }
        }
        for (k, (v, l)) in cm.iter().zip(&bf.lam).enumerate() {
            x[nq + 6 + k] = v / l;
        }
        for (&(s, _), v) in self.rest.iter().zip(xr) {
            x[s] = *v;
        }
        for &(e, v) in &self.elim {
            x[e] = b[e] + hg * x[v];
        }
        let c = self.coupled;
        for (k, i) in (c..self.n).enumerate() {
            let s = dot(&self.j_down[k * c..(k + 1) * c], &x[..c]);
            x[i] = b[i] + hg * s;
        }
        self.lu = Some(lu);
        self.buf = bf;
    }
}

/// out = t0 − hγ (t1 + hγ t2), elementwise.
fn combine(out: &mut Vec<f64>, t0: &[f64], t1: &[f64], t2: &[f64], hg: f64) {
    out.clear();
    out.extend(
        t0.iter()
            .zip(t1.iter().zip(t2))
            .map(|(a, (b, c))| a - hg * (b + hg * c)),
    );
}

/// Buffers of [`ModalIteration`]'s factorisation and solves.
#[derive(Debug, Clone, Default)]
struct Buffers {
    /// Λ, Φ Λ⁻¹ and E of the last factorisation.
    lam: Vec<f64>,
    pl: Vec<f64>,
    e: Vec<f64>,
    a_rr: Vec<f64>,
    /// Storage for the next bordered matrix (the last factor's).
    small: Vec<f64>,
    b: Vec<f64>,
    cm: Vec<f64>,
    cr: Vec<f64>,
    z: Vec<f64>,
    perm: Vec<f64>,
}

#[cfg(test)]
mod tests {
    use super::super::dense::lcg;
    use super::super::iteration::IterationMatrix;
    use super::super::mass::random_mass;
    use super::*;

    /// A Jacobian with the airframe's shape: q̇ = u, the Euler angles' rows
    /// over the angles and body rates, every other coupled row dense over
    /// the non-modal columns, the modal columns M⁻¹(−ω² e_k) and
    /// M⁻¹(−2ζω e_k) on the speeds, and quadratures last.
    fn airframe_jacobian(
        mass: &mut MassFactor,
        modes: &[(f64, f64)],
        nq: usize,
        n: usize,
        coupled: usize,
        st: &mut u64,
    ) -> Vec<f64> {
        let nm = modes.len();
        let modal = |j: usize| (6..6 + nm).contains(&j) || (nq + 6..nq + 6 + nm).contains(&j);
        let mut jac = vec![0.0; n * n];
        for i in (0..3).chain(6..nq) {
            jac[i * n + nq + i] = 1.0;
        }
        for i in 3..6 {
            for j in (3..6).chain(nq + 3..nq + 6) {
                jac[i * n + j] = lcg(st);
            }
        }
        for i in nq..n {
            for j in (0..coupled).filter(|&j| !modal(j)) {
                jac[i * n + j] = 50.0 * lcg(st);
            }
        }
        for (k, &(w, z)) in modes.iter().enumerate() {
            let mut e = vec![0.0; nq];
            e[6 + k] = 1.0;
            mass.solve(&mut e);
            for (i, v) in e.iter().enumerate() {
                jac[(nq + i) * n + 6 + k] = -w * w * v;
                jac[(nq + i) * n + nq + 6 + k] = -2.0 * z * w * v;
            }
        }
        jac
    }

    /// T W (row-major) for the Jacobian of [`airframe_jacobian`], its
    /// speeds' rows multiplied by the dense mass matrix `m` and the modal
    /// columns in closed form.
    fn mass_form_w(
        m: &[f64],
        jac: &[f64],
        modes: &[(f64, f64)],
        nq: usize,
        n: usize,
        hg: f64,
    ) -> Vec<f64> {
        let nm = modes.len();
        let modal = |j: usize| (6..6 + nm).contains(&j) || (nq + 6..nq + 6 + nm).contains(&j);
        let mut tw = vec![0.0; n * n];
        for i in (0..nq).chain(2 * nq..n) {
            for j in 0..n {
                tw[i * n + j] = f64::from(u8::from(i == j)) - hg * jac[i * n + j];
            }
        }
        for c in 0..nq {
            let row = &mut tw[(nq + c) * n..(nq + c + 1) * n];
            for w in 0..nq {
                row[nq + w] = m[c * nq + w];
            }
            for j in (0..n).filter(|&j| !modal(j)) {
                let mj: f64 = (0..nq).map(|w| m[c * nq + w] * jac[(nq + w) * n + j]).sum();
                row[j] -= hg * mj;
            }
        }
        for (k, &(w, z)) in modes.iter().enumerate() {
            tw[(nq + 6 + k) * n + 6 + k] += hg * w * w;
            tw[(nq + 6 + k) * n + nq + 6 + k] += hg * 2.0 * z * w;
        }
        tw
    }

    #[test]
    fn the_structured_solve_equals_the_dense_one() {
        let (nm, gears) = (40, 3);
        let mut st = 21u64;
        let (mut mass, m, shapes) = random_mass(nm, gears, &mut st);
        assert!(mass.factor());
        let nq = 6 + nm + 2 * gears;
        let (others, quads) = (7, 3);
        let coupled = 2 * nq + others;
        let n = coupled + quads;
        let modes: Vec<(f64, f64)> = (0..nm)
            .map(|k| (5.0 + 15.0 * k as f64, 0.02 + 0.001 * k as f64))
            .collect();
        let jac = airframe_jacobian(&mut mass, &modes, nq, n, coupled, &mut st);
        let integrators: Vec<(usize, usize)> = (0..3).chain(6..nq).map(|i| (i, nq + i)).collect();
        let refs: Vec<&[([f64; 3], [f64; 3])]> = shapes.iter().map(|s| s.as_slice()).collect();
        let mut dense = IterationMatrix::new(n, coupled, &integrators);
        let mut modal = ModalIteration::new(n, coupled, nq, &integrators, &modes, &refs);
        modal.set_mass(&mass);
        dense.set_jacobian(&jac);
        modal.set_jacobian(&jac);
        for hg in [1e-6, 1e-4, 3e-3, 2e-2] {
            assert!(dense.factor(hg) && modal.factor(hg), "regular at {hg}");
            let b: Vec<f64> = (0..n).map(|_| lcg(&mut st)).collect();
            let (mut xd, mut xm) = (b.clone(), b.clone());
            dense.solve(&mut xd);
            modal.solve(&mut xm);
            // The relative residual in the mass form T W x = T b, with the
            // modal columns exact: W's dense copy has them only to the
            // rounding of the mass solves that made them (cond(M) ε).
            let tw = mass_form_w(&m, &jac, &modes, nq, n, hg);
            let mut tb = b.clone();
            for c in 0..nq {
                tb[nq + c] = (0..nq).map(|w| m[c * nq + w] * b[nq + w]).sum();
            }
            let norm_tw = (0..n)
                .map(|i| (0..n).map(|j| tw[i * n + j].abs()).sum::<f64>())
                .fold(0.0, f64::max);
            let rel = |x: &[f64]| {
                let norm_x = x.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
                let residual = (0..n)
                    .map(|i| ((0..n).map(|j| tw[i * n + j] * x[j]).sum::<f64>() - tb[i]).abs())
                    .fold(0.0, f64::max);
                residual / (norm_tw * norm_x)
            };
            let (rm, rd) = (rel(&xm), rel(&xd));
            assert!(
                rm <= 1e-12,
                "hγ = {hg}: relative residual {rm:.2e} (dense {rd:.2e})"
            );
            eprintln!("hγ = {hg}: relative residual {rm:.2e} (dense {rd:.2e})");
            for (i, (d, m)) in xd.iter().zip(&xm).enumerate() {
                assert!(
                    (d - m).abs() <= 1e-9 * (1.0 + d.abs()),
                    "hγ = {hg}, state {i}: dense {d} vs structured {m}"
                );
            }
        }
    }
}
