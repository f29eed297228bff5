//! The Rosenbrock iteration matrix of a modal airframe, solved through its
//! structure: the Jacobian's difference columns taken on the forces (the
//! generalised forces F of M u̇ = F, each gear's attachment wrench, and
//! J's other rows) and the mass matrix at their state → W⁻¹ b, equal to the
//! dense [`super::iteration::IterationMatrix`]'s for J = M⁻¹ ∂F/∂y to
//! rounding, at a cost that grows linearly with the number of modes.
//!
//! The airframe's accelerations are u̇ = M⁻¹ F, and the Jacobian's modal
//! columns are those of the linear modes, ∂u̇/∂η_k = −ω_k² M⁻¹ e_k and
//! ∂u̇/∂η̇_k = −2ζ_kω_k M⁻¹ e_k (nothing else depends on a mode in the
//! Jacobian). Multiplying W's speed rows by M (the *mass form*) and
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
//! strut states: ~27) reach the modes only through the attachments too: the
//! modal rows of a column are Φᵀ Ȳ_j, with Ȳ = Y − hγ (W₁ + hγ W₂) from the
//! mass coupling Y and the wrench derivatives W₁ (of the column's state)
//! and W₂ (of its eliminated position); the rest rows see the modes as
//! Yᵀ Φ. With μ = Φ x_m (the attachments' motion, 6 per gear), the modal
//! unknowns drop out:
//!
//! ```text
//! [ I + E Q   E Ȳ  ] [ μ   ]   [ Φ Λ⁻¹ c_m + E d ]      E = Φ Λ⁻¹ Φᵀ
//! [ Yᵀ        A_rr ] [ x_r ] = [ c_r             ]
//! x_m = Λ⁻¹ (c_m − Φᵀ (Q μ + Ȳ x_r − d))
//! ```
//!
//! where c is the right-hand side in mass form and Φᵀ d its part from the
//! eliminated positions. One LU of 6·gears + 27 unknowns (45 on the A220)
//! instead of 83, and solves that touch each mode twice. Invariant: the
//! solution is the dense one's for the same Jacobian (unit test below).

use super::dense::{dot, Lu};
use super::integrator::Iteration;
use super::iteration::{reduction, Quadratures};
use super::mass::{Interface, MassFactor};

/// The Jacobian's difference columns on the forces, for
/// [`ModalIteration::set_forces`]: per column (a state), ∂F/∂y over the
/// generalised coordinates and ∂wrench/∂y over the attachment rows.
#[derive(Debug, Clone, Default)]
pub(crate) struct ForceColumns {
    /// The state of each column.
    pub(crate) states: Vec<usize>,
    /// ∂F/∂y, `nq` per column.
    pub(crate) force: Vec<f64>,
    /// ∂wrench/∂y, 6 per gear per column.
    pub(crate) wrench: Vec<f64>,
}

/// W for a modal airframe (see the module docs).
#[derive(Debug, Clone)]
pub(crate) struct ModalIteration {
    n: usize,
    /// Generalised coordinates, modes, attachment rows (6 per gear).
    nq: usize,
    nm: usize,
    na: usize,
    /// (ω rad/s, ζ) per mode.
    modes: Vec<(f64, f64)>,
    /// The eliminated states (state e, the state of its speed).
    elim: Vec<(usize, usize)>,
    /// The kept states other than the modal speeds, in order, each with
    /// its eliminated position (if any).
    rest: Vec<(usize, Option<usize>)>,
    /// The mass matrix and the force columns at the Jacobian's state.
    mass: Option<MassFactor>,
    forces: ForceColumns,
    /// Per Jacobian, by rest column j (`nr` long each): the mass form of
    /// W's column at hγ = 0 (t0), of J's column (t1) and of J's column of
    /// j's eliminated position (t2), over the rest rows, scaled by
    /// `row_scale`; and (na long each) Y, W₁ and W₂.
    t0_r: Vec<f64>,
    t1_r: Vec<f64>,
    t2_r: Vec<f64>,
    y: Vec<f64>,
    w1: Vec<f64>,
    w2: Vec<f64>,
    /// The rest rows' scaling, 1 / their diagonal at hγ = 0 (M_cc on a
    /// speed): the mass form multiplies W's rows by M, whose condition
    /// (kg next to kg·m² next to unit modal masses) the residual would
    /// otherwise inherit.
    row_scale: Vec<f64>,
    /// Q per gear.
    q: Vec<[[f64; 6]; 6]>,
    /// The rows of J of the uncoupled states.
    quadratures: Quadratures,
    /// Per factorisation: hγ, Ȳ (na × nr, by columns) and the LU of the
    /// bordered system (Λ, Φ Λ⁻¹ and E in `buf`).
    hg: f64,
    ybar: Vec<f64>,
    lu: Option<Lu>,
    buf: Buffers,
}

impl ModalIteration {
    /// The structure for `n` states of which those from `coupled` on are
    /// quadratures, `nq` generalised coordinates (6 rigid, the modes, then
    /// the gear coordinates) with their speeds from `nq` on, pure-integrator
    /// rows `integrators`, the modes' (ω, ζ) and `gears` gears (the
    /// attachments' shapes Φ come with the mass matrix).
    pub(crate) fn new(
        n: usize,
        coupled: usize,
        nq: usize,
        integrators: &[(usize, usize)],
        modes: &[(f64, f64)],
        gears: usize,
    ) -> ModalIteration {
        let (nm, na) = (modes.len(), 6 * gears);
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
            nq,
            nm,
            na,
            modes: modes.to_vec(),
            elim,
            rest,
            mass: None,
            forces: ForceColumns::default(),
            t0_r: Vec::new(),
            t1_r: Vec::new(),
            t2_r: Vec::new(),
            y: Vec::new(),
            w1: Vec::new(),
            w2: Vec::new(),
            row_scale: Vec::new(),
            q: Vec::new(),
            quadratures: Quadratures::new(n, coupled),
            hg: 0.0,
            ybar: Vec::new(),
            lu: None,
            buf: Buffers::default(),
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

    /// The next Jacobian's difference columns on the forces; its rows
    /// other than the speeds' come with [`Iteration::set_jacobian`].
    pub(crate) fn set_forces(&mut self, forces: &ForceColumns) {
        self.forces.clone_from(forces);
    }

    /// The mass form of a full-length vector v over the kept rows: M v on
    /// the speeds, v itself elsewhere; appended to `m` (modal rows) and
    /// `r` (rest rows), with `mx` a buffer.
    fn mass_form(&self, v: &[f64], mx: &mut Vec<f64>, m: &mut Vec<f64>, r: &mut Vec<f64>) {
        let (nq, nm) = (self.nq, self.nm);
        mx.resize(nq, 0.0);
        if let Some(mass) = &self.mass {
            mass.apply(&v[nq..2 * nq], mx);
        }
        m.extend_from_slice(&mx[6..6 + nm]);
        r.extend(self.rest.iter().map(|&(s, _)| {
            if (nq..2 * nq).contains(&s) {
                mx[s - nq]
            } else {
                v[s]
            }
        }));
    }

    /// Appends to Y the mass coupling of rest state `s` to the attachments:
    /// the interface's C column of its coordinate if `s` is a rigid or gear
    /// speed, zeros otherwise.
    fn push_coupling(&mut self, iface: &Interface, s: usize) {
        let (nq, nm, na) = (self.nq, self.nm, self.na);
        let nc = nq - nm;
        let coord = (nq..2 * nq).contains(&s).then(|| s - nq);
        let c = coord.and_then(|c| match c {
            0..=5 => Some(c),
            c if c >= 6 + nm => Some(c - nm),
            _ => None,
        });
        for a in 0..na {
            let v = c.map_or(0.0, |c| iface.c.get(a * nc + c).copied().unwrap_or(0.0));
            self.y.push(v);
        }
    }

    /// The mass form of J's column of state `s` over the rest rows (the
    /// speeds' rows are ∂F/∂y itself), appended to `r`, and its wrench
    /// derivative, appended to `w`; zeros for `None`.
    fn force_column(&self, jac: &[f64], s: Option<usize>, r: &mut Vec<f64>, w: &mut Vec<f64>) {
        let (n, nq, na) = (self.n, self.nq, self.na);
        let col = s.and_then(|s| self.forces.states.iter().position(|&c| c == s));
        let (Some(s), Some(col)) = (s, col) else {
            r.resize(r.len() + self.rest.len(), 0.0);
            w.resize(w.len() + na, 0.0);
            return;
        };
        let force = &self.forces.force[col * nq..(col + 1) * nq];
        r.extend(self.rest.iter().map(|&(i, _)| {
            if (nq..2 * nq).contains(&i) {
                force[i - nq]
            } else {
                jac[i * n + s]
            }
        }));
        w.extend_from_slice(&self.forces.wrench[col * na..(col + 1) * na]);
    }
}

impl Iteration for ModalIteration {
    fn set_jacobian(&mut self, jac: &[f64]) {
        let (n, nr) = (self.n, self.rest.len());
        let iface = self
            .mass
            .as_ref()
            .map(MassFactor::interface)
            .unwrap_or_default();
        let mut t = [
            std::mem::take(&mut self.t0_r),
            std::mem::take(&mut self.t1_r),
            std::mem::take(&mut self.t2_r),
        ];
        let (mut w1, mut w2) = (std::mem::take(&mut self.w1), std::mem::take(&mut self.w2));
        for v in t.iter_mut().chain([&mut w1, &mut w2]) {
            v.clear();
        }
        self.y.clear();
        let (mut unit, mut modal, mut mx) = (vec![0.0; n], Vec::new(), Vec::new());
        for j in 0..nr {
            let (s, pos) = self.rest[j];
            self.push_coupling(&iface, s);
            unit[s] = 1.0;
            self.mass_form(&unit, &mut mx, &mut modal, &mut t[0]);
            unit[s] = 0.0;
            modal.clear();
            self.force_column(jac, Some(s), &mut t[1], &mut w1);
            self.force_column(jac, pos, &mut t[2], &mut w2);
        }
        self.row_scale.clear();
        let t0 = &t[0];
        self.row_scale
            .extend((0..nr).map(|i| 1.0 / t0[i * nr + i].abs().max(f64::MIN_POSITIVE)));
        for tk in &mut t {
            for col in tk.chunks_exact_mut(nr) {
                for (v, r) in col.iter_mut().zip(&self.row_scale) {
                    *v *= r;
                }
            }
        }
        let [t0, t1, t2] = t;
        (self.t0_r, self.t1_r, self.t2_r) = (t0, t1, t2);
        (self.w1, self.w2) = (w1, w2);
        self.q = iface.q;
        self.quadratures.set_jacobian(jac);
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
        combine(&mut bf.a_rr, &self.t0_r, &self.t1_r, &self.t2_r, hg);
        combine(&mut self.ybar, &self.y, &self.w1, &self.w2, hg);
        // Φ Λ⁻¹ (na × nm) and E = Φ Λ⁻¹ Φᵀ.
        let phi = self.mass.as_ref().map_or(&[][..], MassFactor::phi);
        bf.pl.clear();
        for row in phi.chunks_exact(nm) {
            bf.pl.extend(row.iter().zip(&bf.lam).map(|(p, l)| p / l));
        }
        bf.e.clear();
        bf.e.resize(na * na, 0.0);
        for a in 0..na {
            for b in 0..=a {
                let v = dot(&bf.pl[a * nm..(a + 1) * nm], &phi[b * nm..(b + 1) * nm]);
                bf.e[a * na + b] = v;
                bf.e[b * na + a] = v;
            }
        }
        let mut small = std::mem::take(&mut self.buf.small);
        self.bordered(&mut small);
        let ns = na + nr;
        let old = self.lu.take();
        self.lu = Lu::factor_rows(small, ns);
        self.buf.small = old.map(Lu::into_storage).unwrap_or_default();
        self.lu.is_some()
    }

    fn solve(&mut self, x: &mut [f64]) {
        let Some(lu) = self.lu.take() else {
            return;
        };
        let mut bf = std::mem::take(&mut self.buf);
        bf.b.clear();
        bf.b.extend_from_slice(x);
        self.right_hand_side(&mut bf);
        // The bordered system: [μ; x_r].
        let (nm, na) = (self.nm, self.na);
        bf.z.clear();
        for a in 0..na {
            let top =
                dot(&bf.pl[a * nm..(a + 1) * nm], &bf.cm) + dot(&bf.e[a * na..(a + 1) * na], &bf.d);
            bf.z.push(top);
        }
        bf.z.extend_from_slice(&bf.cr);
        lu.solve_with(&mut bf.z, &mut bf.perm);
        self.back_substitute(&mut bf, x);
        self.lu = Some(lu);
        self.buf = bf;
    }
}

impl ModalIteration {
    /// The bordered system of the last [`Iteration::factor`]'s Λ, E and Ȳ,
    /// row-major into `small`: [I + E Q, E Ȳ; Yᵀ, A_rr].
    fn bordered(&self, small: &mut Vec<f64>) {
        let (na, nr, bf) = (self.na, self.rest.len(), &self.buf);
        let ns = na + nr;
        small.clear();
        small.resize(ns * ns, 0.0);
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
            for (j, out) in row[na..].iter_mut().enumerate() {
                *out = dot(e, &self.ybar[j * na..(j + 1) * na]);
            }
        }
        for i in 0..nr {
            let row = &mut small[(na + i) * ns..(na + i + 1) * ns];
            let scale = self.row_scale[i];
            for (out, y) in row[..na].iter_mut().zip(&self.y[i * na..(i + 1) * na]) {
                *out = scale * y;
            }
            for (j, out) in row[na..].iter_mut().enumerate() {
                *out = bf.a_rr[j * nr + i];
            }
        }
    }

    /// The right-hand side `bf.b` in mass form, with the eliminated
    /// positions substituted: c = T (b + hγ Σ_e J_e b_e) into `bf.cm` and
    /// `bf.cr`, its modal part from the wrenches kept apart as Φᵀ `bf.d`.
    fn right_hand_side(&self, bf: &mut Buffers) {
        let (na, nr, hg) = (self.na, self.rest.len(), self.hg);
        let Buffers {
            b, cm, cr, d, mx, ..
        } = bf;
        cm.clear();
        cr.clear();
        self.mass_form(b, mx, cm, cr);
        for (c, r) in cr.iter_mut().zip(&self.row_scale) {
            *c *= r;
        }
        d.clear();
        d.resize(na, 0.0);
        for (j, &(_, pos)) in self.rest.iter().enumerate() {
            if let Some(e) = pos {
                let be = hg * b[e];
                for (c, t) in cr.iter_mut().zip(&self.t2_r[j * nr..(j + 1) * nr]) {
                    *c += be * t;
                }
                for (d, w) in d.iter_mut().zip(&self.w2[j * na..(j + 1) * na]) {
                    *d += be * w;
                }
            }
        }
        for (k, (c, &(w, _))) in cm.iter_mut().zip(&self.modes).enumerate() {
            *c -= hg * w * w * b[6 + k];
        }
    }

    /// From the bordered system's solution [μ; x_r] in `bf.z`: x_m =
    /// Λ⁻¹ (c_m − Φᵀ v) with v = Q μ + Ȳ x_r − d, then the eliminated
    /// positions and the quadratures, into `x`.
    fn back_substitute(&self, bf: &mut Buffers, x: &mut [f64]) {
        let (nq, nm, na, hg) = (self.nq, self.nm, self.na, self.hg);
        let Buffers {
            b,
            cm,
            d: v,
            z,
            lam,
            ..
        } = bf;
        let (mu, xr) = z.split_at(na);
        v.iter_mut().for_each(|d| *d = -*d);
        for (g, q) in self.q.iter().enumerate() {
            for (i, qi) in q.iter().enumerate() {
                v[6 * g + i] += (0..6).map(|c| qi[c] * mu[6 * g + c]).sum::<f64>();
            }
        }
        for (j, xj) in xr.iter().enumerate() {
            for (va, y) in v.iter_mut().zip(&self.ybar[j * na..(j + 1) * na]) {
                *va += y * xj;
            }
        }
        let phi = self.mass.as_ref().map_or(&[][..], MassFactor::phi);
        for (va, row) in v.iter().zip(phi.chunks_exact(nm)) {
            for (c, p) in cm.iter_mut().zip(row) {
                *c -= p * va;
            }
        }
        for (k, (c, l)) in cm.iter().zip(lam.iter()).enumerate() {
            x[nq + 6 + k] = c / l;
        }
        for (&(s, _), v) in self.rest.iter().zip(xr) {
            x[s] = *v;
        }
        for &(e, v) in &self.elim {
            x[e] = b[e] + hg * x[v];
        }
        self.quadratures.substitute(hg, x);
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
    d: Vec<f64>,
    z: Vec<f64>,
    perm: Vec<f64>,
    mx: Vec<f64>,
}

#[cfg(test)]
mod tests {
    use super::super::dense::lcg;
    use super::super::iteration::IterationMatrix;
    use super::super::mass::{random_mass, GearShapes};
    use super::*;

    /// A Jacobian with the airframe's shape: q̇ = u, the Euler angles' rows
    /// over the angles and body rates, every other coupled row dense over
    /// the non-modal columns (the speeds' rows M⁻¹ ∂F/∂y, with the modal
    /// forces Φᵀ ∂wrench/∂y), the modal columns M⁻¹(−ω² e_k) and
    /// M⁻¹(−2ζω e_k) on the speeds, and quadratures last; with its force
    /// columns.
    fn airframe_jacobian(
        mass: &mut MassFactor,
        modes: &[(f64, f64)],
        shapes: &[GearShapes],
        (nq, n, coupled): (usize, usize, usize),
        st: &mut u64,
    ) -> (Vec<f64>, ForceColumns) {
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
        let mut forces = ForceColumns::default();
        for j in (0..coupled).filter(|&j| !modal(j)) {
            let wrench: Vec<f64> = (0..6 * shapes.len()).map(|_| 1e3 * lcg(st)).collect();
            let mut force: Vec<f64> = (0..nq).map(|_| 1e4 * lcg(st)).collect();
            for (k, fk) in force[6..6 + nm].iter_mut().enumerate() {
                *fk = 0.0;
                for (g, shape) in shapes.iter().enumerate() {
                    let (t, r) = shape[k];
                    for i in 0..3 {
                        *fk += t[i] * wrench[6 * g + i] + r[i] * wrench[6 * g + 3 + i];
                    }
                }
            }
            let mut acc = force.clone();
            mass.solve(&mut acc);
            for i in 2 * nq..n {
                jac[i * n + j] = 50.0 * lcg(st);
            }
            for (i, a) in acc.iter().enumerate() {
                jac[(nq + i) * n + j] = *a;
            }
            forces.states.push(j);
            forces.force.extend_from_slice(&force);
            forces.wrench.extend_from_slice(&wrench);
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
        (jac, forces)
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
        let (jac, forces) =
            airframe_jacobian(&mut mass, &modes, &shapes, (nq, n, coupled), &mut st);
        let integrators: Vec<(usize, usize)> = (0..3).chain(6..nq).map(|i| (i, nq + i)).collect();
        let mut dense = IterationMatrix::new(n, coupled, &integrators);
        let mut modal = ModalIteration::new(n, coupled, nq, &integrators, &modes, gears);
        modal.set_mass(&mass);
        modal.set_forces(&forces);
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
