//! The mass matrix of the airframe with its gears, solved through its
//! structure instead of as a dense matrix.
//!
//! With the airframe's coordinates a (rigid body, then modes) and the gears'
//! g (stroke and angle per gear), Kane's method gives
//!
//! ```text
//! M = [D + UᵀU   UᵀG  ]      D = diag(m·I₃, I_body, I_modes)
//!     [GᵀU       B+GᵀG]      B = diag(b∞ on each stroke, 0 on each angle)
//! ```
//!
//! where each gear point adds three rows √m·J_P = [U | G] (and a body of
//! points, three more for its spread: [`MassFactor::add_spread`]). On the
//! A220 that is 27 rows against 69 coordinates. With λ = U x_a + G x_g (the points'
//! mass-weighted accelerations), M x = f becomes
//!
//! ```text
//! (I + H) λ = U D⁻¹ f_a + G x_g,   H = U D⁻¹ Uᵀ
//! (B + Gᵀ (I + H)⁻¹ G) x_g = f_g − Gᵀ (I + H)⁻¹ U D⁻¹ f_a
//! x_a = D⁻¹ (f_a − Uᵀ λ)
//! ```
//!
//! Two small positive-definite factorisations (I + H = L Lᵀ, rows × rows,
//! and S = B + YᵀY with Y = L⁻¹G, gear coordinates squared) replace the
//! Cholesky of the full matrix. In the
//! scaled rows Ũ = U Φ⁻ᵀ, where D = Φ Φᵀ, H is a Gram matrix of rows.

use super::dense::{dot, dot2};

/// Gears whose attachment motion [`MassFactor::apply`] keeps on the stack.
const APPLY_GEARS: usize = 8;

/// The modal part of a point's partial velocities: at gear g, mode k moves
/// a point at gear-frame offset d by tₖ + rₖ × d, so its rows are
/// √m (T_g − [d×] R_g) with T_g, R_g the attachment's mode shapes (3 × modes).
/// Their products between gears are fixed, which makes H cost the same
/// whatever the number of modes.
#[derive(Debug, Clone, Default)]
struct ShapeProducts {
    /// Per gear pair (g, h): T_g T_hᵀ, T_g R_hᵀ, R_g T_hᵀ, R_g R_hᵀ.
    pair: Vec<[M3; 4]>,
    /// Per gear: the shapes, for the products with vectors.
    t: Vec<Vec<[f64; 3]>>,
    r: Vec<Vec<[f64; 3]>>,
}

type M3 = [[f64; 3]; 3];

/// One gear point of the current assembly.
#[derive(Debug, Clone, Copy)]
struct Point {
    gear: usize,
    sqrt_m: f64,
    /// Gear-frame offset d (before the modal rotation).
    d: [f64; 3],
    /// Weight of the attachment's translation tₖ in the modal rows: 1 for a
    /// point, 0 for the rows of a group's lateral spread (which only turn).
    t: f64,
    /// Rows of Ũ over the rigid speeds (3 × 6).
    rigid: [[f64; 6]; 3],
    /// The same rows unscaled: U over the rigid speeds.
    rigid_raw: [[f64; 6]; 3],
    /// Its two gear coordinates and their mass-weighted columns.
    gear_cols: [(usize, [f64; 3]); 2],
}

impl Point {
    /// The point's modal rows applied to its gear's attachment motion
    /// (translation t, rotation r): Pₚ (t, r) = √m (w t + r × d), with w its
    /// translation weight.
    fn modal_row(&self, t: [f64; 3], r: [f64; 3]) -> [f64; 3] {
        scale3(add3(scale3(t, self.t), cross3(r, self.d)), self.sqrt_m)
    }

    /// Pₚᵀ v: the (translation, rotation) parts, √m (w v, d × v).
    fn transpose(&self, v: [f64; 3]) -> ([f64; 3], [f64; 3]) {
        (
            scale3(v, self.sqrt_m * self.t),
            scale3(cross3(self.d, v), self.sqrt_m),
        )
    }
}

/// How the modes couple to everything through the gear attachments: with
/// Φ the attachments' mode shapes (six rows per gear: the translations T_g,
/// then the rotations R_g, over the modes), the mass matrix's modal block
/// is I + Φᵀ Q Φ, and its modal rows over the other coordinates are Φᵀ C.
#[derive(Debug, Clone, Default)]
pub(crate) struct Interface {
    /// Per gear, Q_g = Σₚ Pₚᵀ Pₚ (6 × 6) over its points' modal rows.
    pub(crate) q: Vec<[[f64; 6]; 6]>,
    /// C (6 per gear × the 6 rigid and then the gear coordinates),
    /// row-major: Σₚ Pₚᵀ Vₚ over each gear's points.
    pub(crate) c: Vec<f64>,
}

/// The mass matrix in its structured form (see the module docs).
#[derive(Debug, Clone, Default)]
pub(crate) struct MassFactor {
    shapes: ShapeProducts,
    nm: usize,
    ng: usize,
    /// Φ: √m of the translation, the Cholesky factor L of the inertia.
    sqrt_m: f64,
    /// The airframe's mass and inertia themselves (for products with M).
    mass_kg: f64,
    inertia: M3,
    l: M3,
    points: Vec<Point>,
    /// B: the inerters on the gear coordinates.
    b: Vec<f64>,
    /// G (rows × ng), row-major.
    g: Vec<f64>,
    /// Factor of I + H (rows × rows, lower, row-major).
    h: Vec<f64>,
    /// Y = L⁻¹ G (rows × ng), with L the factor of I + H.
    hg: Vec<f64>,
    /// Factor of B + Gᵀ (I + H)⁻¹ G (ng × ng).
    s: Vec<f64>,
    /// With fewer coordinates than point rows (few modes): the factor of
    /// the whole matrix in scaled coordinates, Φ⁻¹ M Φ⁻ᵀ, instead.
    dense: Option<Vec<f64>>,
    /// Buffers of [`MassFactor::solve`].
    per_gear: Vec<([f64; 3], [f64; 3])>,
    w: Vec<f64>,
    /// Buffer of [`MassFactor::factor`].
    col: Vec<f64>,
    /// Φ: the attachments' shapes as rows (T_g then R_g per gear, each
    /// over the modes), for products by rows instead of by 3-vectors.
    phi: Vec<f64>,
}

impl MassFactor {
    /// The fixed part: an airframe of mass `mass_kg` and body inertia
    /// `inertia` with unit modal masses, and per gear its attachment's
    /// (translation, rotation) in every mode; two coordinates per gear.
    /// `None` if the mass or inertia is not positive definite.
    pub(crate) fn new(
        mass_kg: f64,
        inertia: &M3,
        shapes: &[&[([f64; 3], [f64; 3])]],
    ) -> Option<MassFactor> {
        let mut l = [0.0; 9];
        for i in 0..3 {
            for j in 0..3 {
                l[i * 3 + j] = inertia[i][j];
            }
        }
        if mass_kg.is_nan() || mass_kg <= 0.0 || !cholesky(&mut l, 3) {
            return None;
        }
        // Φ's formulas below divide by the diagonal itself.
        for i in 0..3 {
            l[i * 3 + i] = 1.0 / l[i * 3 + i];
        }
        let nm = shapes.first().map_or(0, |s| s.len());
        let t: Vec<Vec<[f64; 3]>> = shapes
            .iter()
            .map(|s| s.iter().map(|x| x.0).collect())
            .collect();
        let r: Vec<Vec<[f64; 3]>> = shapes
            .iter()
            .map(|s| s.iter().map(|x| x.1).collect())
            .collect();
        let outer = |a: &[[f64; 3]], b: &[[f64; 3]]| {
            let mut m = [[0.0; 3]; 3];
            for (x, y) in a.iter().zip(b) {
                for i in 0..3 {
                    for j in 0..3 {
                        m[i][j] += x[i] * y[j];
                    }
                }
            }
            m
        };
        let mut pair = Vec::with_capacity(shapes.len() * shapes.len());
        for g in 0..shapes.len() {
            for h in 0..shapes.len() {
                pair.push([
                    outer(&t[g], &t[h]),
                    outer(&t[g], &r[h]),
                    outer(&r[g], &t[h]),
                    outer(&r[g], &r[h]),
                ]);
            }
        }
        let mut phi = Vec::with_capacity(6 * shapes.len() * nm);
        for (tg, rg) in t.iter().zip(&r) {
            for part in [tg, rg] {
                for i in 0..3 {
                    phi.extend(part.iter().map(|v| v[i]));
                }
            }
        }
        Some(MassFactor {
            phi,
            shapes: ShapeProducts { pair, t, r },
            nm,
            ng: 2 * shapes.len(),
            sqrt_m: mass_kg.sqrt(),
            mass_kg,
            inertia: *inertia,
            l: [[l[0], 0.0, 0.0], [l[3], l[4], 0.0], [l[6], l[7], l[8]]],
            ..MassFactor::default()
        })
    }

    /// Starts an assembly.
    pub(crate) fn begin(&mut self) {
        self.points.clear();
        self.b.clear();
        self.b.resize(self.ng, 0.0);
    }

    /// Adds b∞ to gear coordinate `j`'s diagonal.
    pub(crate) fn add_inerter(&mut self, j: usize, b: f64) {
        self.b[j] += b;
    }

    /// Adds a point of mass `m` on gear `gear` at gear-frame offset `d`,
    /// whose velocity is Σ rigid[a] u_a over the six rigid speeds, the modal
    /// part of [`ShapeProducts`], and (gear coordinate, column) pairs.
    pub(crate) fn add_point(
        &mut self,
        m: f64,
        gear: usize,
        d: [f64; 3],
        rigid: &[[f64; 3]; 6],
        gear_cols: [(usize, [f64; 3]); 2],
    ) {
        let sm = m.sqrt();
        let mut rows = [[0.0; 6]; 3];
        let mut raw = [[0.0; 6]; 3];
        for (c, row) in rows.iter_mut().enumerate() {
            for (a, col) in rigid.iter().enumerate() {
                row[a] = sm * col[c];
                raw[c][a] = sm * col[c];
            }
            // Ũ = U Φ⁻ᵀ: translation over √m, rotation through L⁻¹.
            for v in &mut row[0..3] {
                *v /= self.sqrt_m;
            }
            let l = &self.l;
            row[3] /= l[0][0];
            row[4] = (row[4] - l[1][0] * row[3]) / l[1][1];
            row[5] = (row[5] - l[2][0] * row[3] - l[2][1] * row[4]) / l[2][2];
        }
        let gear_cols = gear_cols.map(|(j, col)| (j, scale3(col, sm)));
        self.points.push(Point {
            gear,
            sqrt_m: sm,
            d,
            t: 1.0,
            rigid: rows,
            rigid_raw: raw,
            gear_cols,
        });
    }

    /// Adds the spread of a group of points that move as one along an axis
    /// `e` of the gear frame (wheels and axle along y): with the group's
    /// mass at its centre (an [`MassFactor::add_point`]), Σ m (y − ȳ)² = `i`
    /// times the rows of ∂J/∂y, whose rigid part is `rigid` and whose modal
    /// part is rₖ × e. Exact, as J is affine in the offset.
    pub(crate) fn add_spread(&mut self, i: f64, gear: usize, e: [f64; 3], rigid: &[[f64; 3]; 6]) {
        let at = self.points.len();
        self.add_point(i, gear, e, rigid, [(0, [0.0; 3]), (0, [0.0; 3])]);
        self.points[at].t = 0.0;
    }

    /// The 3 × 3 block of H = Ũ Ũᵀ between points p and q.
    fn h_block(&self, p: &Point, q: &Point) -> M3 {
        let ng = self.shapes.t.len();
        let [tt, tr, rt, rr] = &self.shapes.pair[p.gear * ng + q.gear];
        // (w_p T − [d_p×] R)(w_q T − [d_q×] R)ᵀ
        //   = w_p w_q T Tᵀ + w_p T Rᵀ [d_q×] − [d_p×] (w_q R Tᵀ + R Rᵀ [d_q×]).
        let mut x = [[0.0; 3]; 3];
        let mut m = [[0.0; 3]; 3];
        for i in 0..3 {
            let a = cross3(tr[i], q.d);
            let b = cross3(rr[i], q.d);
            for j in 0..3 {
                m[i][j] = p.t * (q.t * tt[i][j] + a[j]);
                x[i][j] = q.t * rt[i][j] + b[j];
            }
        }
        for j in 0..3 {
            let dx = cross3(p.d, [x[0][j], x[1][j], x[2][j]]);
            for i in 0..3 {
                m[i][j] -= dx[i];
            }
        }
        let w = p.sqrt_m * q.sqrt_m;
        let mut out = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                let rigid: f64 = (0..6).map(|a| p.rigid[i][a] * q.rigid[j][a]).sum();
                out[i][j] = rigid + w * m[i][j];
            }
        }
        out
    }

    /// Factors the assembled matrix; `false` if it is not positive definite.
    pub(crate) fn factor(&mut self) -> bool {
        let (ng, r) = (self.ng, 3 * self.points.len());
        if 6 + self.nm + ng <= r {
            return self.factor_dense();
        }
        self.dense = None;
        // Every entry on and below the diagonal is written below, and
        // nothing reads above it: no need to clear the last factor.
        self.h.resize(r * r, 0.0);
        for (pi, p) in self.points.iter().enumerate() {
            for (qi, q) in self.points[..=pi].iter().enumerate() {
                let blk = self.h_block(p, q);
                for (i, row) in blk.iter().enumerate() {
                    // The diagonal block's upper part is left unwritten.
                    let cols = if qi == pi { i + 1 } else { 3 };
                    let at = (3 * pi + i) * r + 3 * qi;
                    self.h[at..at + cols].copy_from_slice(&row[..cols]);
                }
            }
        }
        for a in 0..r {
            self.h[a * r + a] += 1.0;
        }
        if !cholesky(&mut self.h, r) {
            return false;
        }
        self.g.clear();
        self.g.resize(r * ng, 0.0);
        for (pi, p) in self.points.iter().enumerate() {
            for (j, col) in p.gear_cols {
                for (c, v) in col.iter().enumerate() {
                    self.g[(3 * pi + c) * ng + j] += v;
                }
            }
        }
        // Y = L⁻¹ G by forward substitution from each column's first
        // non-zero row (a gear's columns start at its first point).
        self.hg.clear();
        self.hg.resize(r * ng, 0.0);
        let mut col = std::mem::take(&mut self.col);
        col.resize(r, 0.0);
        for j in 0..ng {
            let Some(first) = (0..r).find(|&p| self.g[p * ng + j] != 0.0) else {
                continue;
            };
            col.iter_mut().for_each(|c| *c = 0.0);
            for p in first..r {
                let s = self.g[p * ng + j] - dot(&self.h[p * r + first..p * r + p], &col[first..p]);
                col[p] = s * self.h[p * r + p];
            }
            for (p, c) in col.iter().enumerate() {
                self.hg[p * ng + j] = *c;
            }
        }
        self.col = col;
        // S = B + Gᵀ (I + H)⁻¹ G = B + Yᵀ Y.
        self.s.clear();
        self.s.resize(ng * ng, 0.0);
        for p in 0..r {
            let y = &self.hg[p * ng..(p + 1) * ng];
            for i in 0..ng {
                if y[i] == 0.0 {
                    continue;
                }
                for j in 0..=i {
                    self.s[i * ng + j] += y[i] * y[j];
                }
            }
        }
        for i in 0..ng {
            self.s[i * ng + i] += self.b[i];
        }
        cholesky(&mut self.s, ng)
    }

    /// The dense alternative of [`MassFactor::factor`]: I + ŨᵀŨ over the
    /// airframe, with G and B, assembled and factored whole.
    fn factor_dense(&mut self) -> bool {
        let (nm, ng) = (self.nm, self.ng);
        let (na, n) = (6 + nm, 6 + nm + ng);
        let mut rows = vec![0.0; n];
        let mut m = vec![0.0; n * n];
        for p in &self.points {
            for c in 0..3 {
                rows.iter_mut().for_each(|v| *v = 0.0);
                rows[..6].copy_from_slice(&p.rigid[c]);
                let (t, r) = (&self.shapes.t[p.gear], &self.shapes.r[p.gear]);
                for k in 0..nm {
                    rows[6 + k] = p.sqrt_m * (p.t * t[k][c] + cross3(r[k], p.d)[c]);
                }
                for (j, col) in p.gear_cols {
                    rows[na + j] += col[c];
                }
                for a in 0..n {
                    if rows[a] == 0.0 {
                        continue;
                    }
                    for b in 0..=a {
                        m[a * n + b] += rows[a] * rows[b];
                    }
                }
            }
        }
        for a in 0..na {
            m[a * n + a] += 1.0;
        }
        for (j, b) in self.b.iter().enumerate() {
            m[(na + j) * n + na + j] += b;
        }
        let ok = cholesky(&mut m, n);
        self.dense = Some(m);
        ok
    }

    /// Overwrites `x` (6 rigid, the modal, then the gear coordinates) with
    /// M⁻¹ x, using the last [`MassFactor::factor`].
    pub(crate) fn solve(&mut self, x: &mut [f64]) {
        let (nm, ng, r) = (self.nm, self.ng, 3 * self.points.len());
        let l = &self.l;
        {
            // g = Φ⁻¹ f_a.
            for v in &mut x[0..3] {
                *v /= self.sqrt_m;
            }
            x[3] /= l[0][0];
            x[4] = (x[4] - l[1][0] * x[3]) / l[1][1];
            x[5] = (x[5] - l[2][0] * x[3] - l[2][1] * x[4]) / l[2][2];
        }
        if let Some(m) = &self.dense {
            chol_solve(m, 6 + nm + ng, x);
            self.unscale(x);
            return;
        }
        let (xa, xg) = x.split_at_mut(6 + nm);
        // w = (I + H)⁻¹ Ũ g, the modal part per gear: T g_m and R g_m.
        let (rigid, modal) = xa.split_at_mut(6);
        let mut per_gear = std::mem::take(&mut self.per_gear);
        per_gear.clear();
        per_gear.extend((0..self.shapes.t.len()).map(|gi| {
            (
                mat_t_vec(&self.shapes.t[gi], modal),
                mat_t_vec(&self.shapes.r[gi], modal),
            )
        }));
        let mut w = std::mem::take(&mut self.w);
        w.clear();
        for p in &self.points {
            let (tg, rg) = per_gear[p.gear];
            let m = sub3(scale3(tg, p.t), cross3(p.d, rg));
            for (row, mc) in p.rigid.iter().zip(m) {
                let rg: f64 = row.iter().zip(rigid.iter()).map(|(a, b)| a * b).sum();
                w.push(rg + p.sqrt_m * mc);
            }
        }
        // z = L⁻¹ Ũ g; x_g = S⁻¹ (f_g − Yᵀ z); λ = L⁻ᵀ (z + Y x_g).
        forward(&self.h, r, &mut w);
        for (j, v) in xg.iter_mut().enumerate() {
            for (p, wp) in w.iter().enumerate() {
                *v -= self.hg[p * ng + j] * wp;
            }
        }
        chol_solve(&self.s, ng, xg);
        for (p, wp) in w.iter_mut().enumerate() {
            *wp += dot(&self.hg[p * ng..(p + 1) * ng], xg);
        }
        backward(&self.h, r, &mut w);
        let sums = &mut per_gear;
        sums.iter_mut().for_each(|s| *s = ([0.0; 3], [0.0; 3]));
        for (pi, p) in self.points.iter().enumerate() {
            let lam = [w[3 * pi], w[3 * pi + 1], w[3 * pi + 2]];
            for (a, v) in rigid.iter_mut().enumerate() {
                *v -= (0..3).map(|c| p.rigid[c][a] * lam[c]).sum::<f64>();
            }
            let s = &mut sums[p.gear];
            s.0 = add3(s.0, scale3(lam, p.t * p.sqrt_m));
            s.1 = add3(s.1, scale3(cross3(p.d, lam), p.sqrt_m));
        }
        for ((a, b), (ts, rs)) in sums.iter().zip(self.shapes.t.iter().zip(&self.shapes.r)) {
            for (v, (t, rr)) in modal.iter_mut().zip(ts.iter().zip(rs)) {
                *v -= t[0] * a[0] + t[1] * a[1] + t[2] * a[2];
                *v -= rr[0] * b[0] + rr[1] * b[1] + rr[2] * b[2];
            }
        }
        self.per_gear = per_gear;
        self.w = w;
        self.unscale(x);
    }

    /// `out` = M x over the coordinates (6 rigid, the modal, then the gear
    /// coordinates) of the last assembly, through its structure: D x plus
    /// Σ Vₚᵀ (Vₚ x) over the point rows, the modes entering only through
    /// each gear's attachment motion (T x, R x).
    pub(crate) fn apply(&self, x: &[f64], out: &mut [f64]) {
        let nm = self.nm;
        let (rigid, rest) = x.split_at(6);
        let (modal, gear) = rest.split_at(nm);
        for i in 0..3 {
            out[i] = self.mass_kg * x[i];
            out[3 + i] = (0..3).map(|j| self.inertia[i][j] * x[3 + j]).sum();
        }
        out[6..6 + nm].copy_from_slice(modal);
        for (j, b) in self.b.iter().enumerate() {
            out[6 + nm + j] = b * gear[j];
        }
        // The attachments' motion Φ x_m, and what the points push back.
        let gears = self.shapes.t.len();
        let (mut motion_s, mut back_s) = ([0.0; 6 * APPLY_GEARS], [0.0; 6 * APPLY_GEARS]);
        let mut heap;
        let (motion, back): (&mut [f64], &mut [f64]) = if gears <= APPLY_GEARS {
            (&mut motion_s[..6 * gears], &mut back_s[..6 * gears])
        } else {
            heap = (vec![0.0; 6 * gears], vec![0.0; 6 * gears]);
            (&mut heap.0, &mut heap.1)
        };
        for (m, row) in motion.iter_mut().zip(self.phi.chunks_exact(nm.max(1))) {
            *m = dot(row, modal);
        }
        for p in &self.points {
            let g = 6 * p.gear;
            let t = [motion[g], motion[g + 1], motion[g + 2]];
            let r = [motion[g + 3], motion[g + 4], motion[g + 5]];
            let mut v = p.modal_row(t, r);
            for (c, vc) in v.iter_mut().enumerate() {
                *vc += (0..6).map(|a| p.rigid_raw[c][a] * rigid[a]).sum::<f64>();
            }
            for (j, col) in p.gear_cols {
                v = add3(v, scale3(col, gear[j]));
            }
            for (a, o) in out[..6].iter_mut().enumerate() {
                *o += (0..3).map(|c| p.rigid_raw[c][a] * v[c]).sum::<f64>();
            }
            for (j, col) in p.gear_cols {
                out[6 + nm + j] += col[0] * v[0] + col[1] * v[1] + col[2] * v[2];
            }
            let (bt, br) = p.transpose(v);
            for i in 0..3 {
                back[g + i] += bt[i];
                back[g + 3 + i] += br[i];
            }
        }
        let om = &mut out[6..6 + nm];
        for (bk, row) in back.iter().zip(self.phi.chunks_exact(nm.max(1))) {
            for (o, p) in om.iter_mut().zip(row) {
                *o += p * bk;
            }
        }
    }

    /// Φ: the attachments' mode shapes as rows (per gear T_g, then R_g;
    /// 6 × gears rows over the modes, row-major).
    pub(crate) fn phi(&self) -> &[f64] {
        &self.phi
    }

    /// The modes' coupling through the gear attachments (see [`Interface`]).
    pub(crate) fn interface(&self) -> Interface {
        let gears = self.shapes.t.len();
        let nc = 6 + self.ng;
        let mut q = vec![[[0.0; 6]; 6]; gears];
        let mut c = vec![0.0; 6 * gears * nc];
        for p in &self.points {
            let qg = &mut q[p.gear];
            for j in 0..6 {
                let mut e = [0.0; 6];
                e[j] = 1.0;
                let (t, r) = p.transpose(p.modal_row([e[0], e[1], e[2]], [e[3], e[4], e[5]]));
                for i in 0..3 {
                    qg[i][j] += t[i];
                    qg[3 + i][j] += r[i];
                }
            }
            let mut col = |k: usize, v: [f64; 3]| {
                let (t, r) = p.transpose(v);
                for i in 0..3 {
                    c[(6 * p.gear + i) * nc + k] += t[i];
                    c[(6 * p.gear + 3 + i) * nc + k] += r[i];
                }
            };
            for a in 0..6 {
                col(a, [p.rigid_raw[0][a], p.rigid_raw[1][a], p.rigid_raw[2][a]]);
            }
            for (j, v) in p.gear_cols {
                col(6 + j, v);
            }
        }
        Interface { q, c }
    }

    /// M⁻¹ e_{6+k} for every mode k, one column after another in `out`
    /// (each `6 + modes + gear coordinates` long): the Jacobian's modal
    /// columns. It is [`MassFactor::solve`] on all of them at once — the
    /// substitutions run along rows of all the columns, and the modal block,
    /// I − Ũₘᵀ Λ, is symmetric, so half of it is copied — instead of one
    /// solve per mode.
    pub(crate) fn modal_columns(&mut self, out: &mut Vec<f64>) {
        let (nm, ng, r) = (self.nm, self.ng, 3 * self.points.len());
        let nq = 6 + nm + ng;
        out.clear();
        out.resize(nm * nq, 0.0);
        if self.dense.is_some() {
            for k in 0..nm {
                let col = &mut out[k * nq..(k + 1) * nq];
                col[6 + k] = 1.0;
                self.solve(col);
            }
            return;
        }
        // Z = Ũ Eₘ (rows × modes): a modal unit vector needs no scaling.
        let mut z = vec![0.0; r * nm];
        for (pi, p) in self.points.iter().enumerate() {
            let (t, rr) = (&self.shapes.t[p.gear], &self.shapes.r[p.gear]);
            for k in 0..nm {
                let m = sub3(scale3(t[k], p.t), cross3(p.d, rr[k]));
                for c in 0..3 {
                    z[(3 * pi + c) * nm + k] = p.sqrt_m * m[c];
                }
            }
        }
        // Z ← L⁻¹ Z, row by row.
        for i in 0..r {
            let (done, rest) = z.split_at_mut(i * nm);
            let row = &mut rest[..nm];
            for j in 0..i {
                let lij = self.h[i * r + j];
                if lij != 0.0 {
                    for (v, w) in row.iter_mut().zip(&done[j * nm..(j + 1) * nm]) {
                        *v -= lij * w;
                    }
                }
            }
            let d = self.h[i * r + i];
            row.iter_mut().for_each(|v| *v *= d);
        }
        // X_g = −S⁻¹ Yᵀ Z, a column at a time (ng is small).
        let mut xg = vec![0.0; ng * nm];
        let mut col = vec![0.0; ng];
        for k in 0..nm {
            for (j, c) in col.iter_mut().enumerate() {
                *c = -(0..r)
                    .map(|p| self.hg[p * ng + j] * z[p * nm + k])
                    .sum::<f64>();
            }
            chol_solve(&self.s, ng, &mut col);
            for (j, c) in col.iter().enumerate() {
                xg[j * nm + k] = *c;
            }
        }
        // Λ = L⁻ᵀ (Z + Y X_g), row by row from the last.
        for p in 0..r {
            let row = &mut z[p * nm..(p + 1) * nm];
            for j in 0..ng {
                let y = self.hg[p * ng + j];
                if y != 0.0 {
                    for (v, x) in row.iter_mut().zip(&xg[j * nm..(j + 1) * nm]) {
                        *v += y * x;
                    }
                }
            }
        }
        for i in (0..r).rev() {
            let (head, tail) = z.split_at_mut(i * nm);
            let row = &mut tail[..nm];
            let d = self.h[i * r + i];
            row.iter_mut().for_each(|v| *v *= d);
            for k in 0..i {
                let lik = self.h[i * r + k];
                if lik != 0.0 {
                    for (v, w) in head[k * nm..(k + 1) * nm].iter_mut().zip(row.iter()) {
                        *v -= lik * w;
                    }
                }
            }
        }
        // Per gear, Σ √m t λ and Σ √m d × λ over its points (3 × modes each).
        let ngears = self.shapes.t.len();
        let mut sums = vec![[[0.0; 3]; 2]; ngears * nm];
        for (pi, p) in self.points.iter().enumerate() {
            for k in 0..nm {
                let lam = [
                    z[3 * pi * nm + k],
                    z[(3 * pi + 1) * nm + k],
                    z[(3 * pi + 2) * nm + k],
                ];
                let s = &mut sums[p.gear * nm + k];
                s[0] = add3(s[0], scale3(lam, p.t * p.sqrt_m));
                s[1] = add3(s[1], scale3(cross3(p.d, lam), p.sqrt_m));
            }
        }
        for k in 0..nm {
            let (prev, cur) = out.split_at_mut(k * nq);
            let col = &mut cur[..nq];
            // Rigid rows: −Ũᵣᵀ λ, then Φ⁻ᵀ.
            for (pi, p) in self.points.iter().enumerate() {
                for c in 0..3 {
                    let lam = z[(3 * pi + c) * nm + k];
                    for (a, v) in col[..6].iter_mut().enumerate() {
                        *v -= p.rigid[c][a] * lam;
                    }
                }
            }
            // Modal rows j ≥ k: δⱼₖ − Σ_g tⱼ·a + rⱼ·b; the rest by symmetry.
            col[6 + k] = 1.0;
            for gi in 0..ngears {
                let [a, b] = sums[gi * nm + k];
                let (t, rr) = (&self.shapes.t[gi], &self.shapes.r[gi]);
                for j in k..nm {
                    col[6 + j] -= t[j][0] * a[0] + t[j][1] * a[1] + t[j][2] * a[2];
                    col[6 + j] -= rr[j][0] * b[0] + rr[j][1] * b[1] + rr[j][2] * b[2];
                }
            }
            for j in 0..k {
                col[6 + j] = prev[j * nq + 6 + k];
            }
            for (j, v) in col[6 + nm..].iter_mut().enumerate() {
                *v = xg[j * nm + k];
            }
            self.unscale(col);
        }
    }

    /// x_a ← Φ⁻ᵀ x_a on the rigid coordinates.
    fn unscale(&self, x: &mut [f64]) {
        let l = &self.l;
        for v in &mut x[0..3] {
            *v /= self.sqrt_m;
        }
        x[5] /= l[2][2];
        x[4] = (x[4] - l[2][1] * x[5]) / l[1][1];
        x[3] = (x[3] - l[1][0] * x[4] - l[2][0] * x[5]) / l[0][0];
    }
}

/// Σₖ vₖ cols[k] (a 3 × n matrix stored by columns, times a vector).
fn mat_t_vec(cols: &[[f64; 3]], v: &[f64]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (c, x) in cols.iter().zip(v) {
        for i in 0..3 {
            out[i] += c[i] * x;
        }
    }
    out
}

fn cross3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn add3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn sub3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn scale3(a: [f64; 3], k: f64) -> [f64; 3] {
    [a[0] * k, a[1] * k, a[2] * k]
}

/// In-place Cholesky A = L Lᵀ of the lower triangle of a row-major n × n
/// matrix, with the reciprocals of L's diagonal stored on the diagonal (the
/// substitutions then multiply: a division's latency dominated them);
/// `false` unless positive definite and finite.
fn cholesky(a: &mut [f64], n: usize) -> bool {
    for j in 0..n {
        let row_j = &mut a[j * n..(j + 1) * n];
        let mut d = row_j[j];
        for v in &row_j[..j] {
            d -= v * v;
        }
        if d.is_nan() || d <= 0.0 || !d.is_finite() {
            return false;
        }
        let inv = 1.0 / d.sqrt();
        row_j[j] = inv;
        // Two rows at a time share the loads of row j.
        let (top, below) = a.split_at_mut((j + 1) * n);
        let lj = &top[j * n..j * n + j];
        let mut rows = below.chunks_exact_mut(2 * n);
        for pair in &mut rows {
            let (r1, r2) = pair.split_at_mut(n);
            let (d1, d2) = dot2(&r1[..j], &r2[..j], lj);
            r1[j] = (r1[j] - d1) * inv;
            r2[j] = (r2[j] - d2) * inv;
        }
        let last = rows.into_remainder();
        if !last.is_empty() {
            last[j] = (last[j] - dot(&last[..j], lj)) * inv;
        }
    }
    true
}

/// Solves L Lᵀ x = b in place with the factor from [`cholesky`].
fn chol_solve(l: &[f64], n: usize, x: &mut [f64]) {
    forward(l, n, x);
    backward(l, n, x);
}

/// x ← L⁻¹ x.
fn forward(l: &[f64], n: usize, x: &mut [f64]) {
    for i in 0..n {
        let s = x[i] - dot(&l[i * n..i * n + i], &x[..i]);
        x[i] = s * l[i * n + i];
    }
}

/// x ← L⁻ᵀ x, by columns of Lᵀ (rows of L), which are contiguous.
fn backward(l: &[f64], n: usize, x: &mut [f64]) {
    for i in (0..n).rev() {
        x[i] *= l[i * n + i];
        let xi = x[i];
        for (xk, lik) in x[..i].iter_mut().zip(&l[i * n..i * n + i]) {
            *xk -= lik * xi;
        }
    }
}

/// Per mode, an attachment's (translation, rotation).
#[cfg(test)]
pub(crate) type GearShapes = Vec<([f64; 3], [f64; 3])>;

/// A random assembled (not yet factored) mass matrix of `gears` gears and
/// `nm` modes, three point row sets per gear (the third a lateral spread),
/// with its dense form (row-major) and the shapes; for tests.
#[cfg(test)]
pub(crate) fn random_mass(
    nm: usize,
    gears: usize,
    st: &mut u64,
) -> (MassFactor, Vec<f64>, Vec<GearShapes>) {
    use super::dense::lcg;
    let (na, ng) = (6 + nm, 2 * gears);
    let n = na + ng;
    let inertia = [[3.0e6, 0.0, 2.0e5], [0.0, 5.0e6, 0.0], [2.0e5, 0.0, 7.0e6]];
    let mass = 5.0e4;
    let shapes: Vec<Vec<([f64; 3], [f64; 3])>> = (0..gears)
        .map(|_| {
            (0..nm)
                .map(|_| ([lcg(st), lcg(st), lcg(st)], [lcg(st), lcg(st), lcg(st)]))
                .collect()
        })
        .collect();
    let refs: Vec<&[([f64; 3], [f64; 3])]> = shapes.iter().map(|s| s.as_slice()).collect();
    let mut mf = MassFactor::new(mass, &inertia, &refs).expect("spd inertia");
    mf.begin();
    // Dense reference: D + Σ m JᵀJ + B.
    let mut m = vec![0.0; n * n];
    for i in 0..3 {
        m[i * n + i] = mass;
        for j in 0..3 {
            m[(3 + i) * n + 3 + j] = inertia[i][j];
        }
    }
    for k in 6..na {
        m[k * n + k] = 1.0;
    }
    for gi in 0..gears {
        mf.add_inerter(2 * gi, 40.0 * (gi as f64));
        m[(na + 2 * gi) * n + na + 2 * gi] += 40.0 * (gi as f64);
        for _point in 0..3 {
            let pm = 200.0 + 1000.0 * lcg(st).abs();
            let d = [lcg(st), lcg(st), 2.0 * lcg(st)];
            // A point of the airframe at ρ (metres from the CG): the
            // rigid speeds move it by eₐ and eₐ × ρ.
            let rho = [20.0 * lcg(st), 15.0 * lcg(st), 3.0 * lcg(st)];
            let axes = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
            let mut rigid = [[0.0; 3]; 6];
            for a in 0..3 {
                rigid[a] = axes[a];
                rigid[3 + a] = cross3(axes[a], rho);
            }
            let gc = [
                (2 * gi, [lcg(st), lcg(st), 1.0]),
                (2 * gi + 1, [1.0 + lcg(st), lcg(st), lcg(st)]),
            ];
            // Every third row set is a lateral spread (no translation
            // in the modes, no gear columns).
            let spread = _point == 2;
            if spread {
                mf.add_spread(pm, gi, d, &rigid);
            } else {
                mf.add_point(pm, gi, d, &rigid, gc);
            }
            let mut full = vec![[0.0; 3]; n];
            full[..6].copy_from_slice(&rigid);
            let tw = if spread { 0.0 } else { 1.0 };
            for (k, (t, r)) in shapes[gi].iter().enumerate() {
                full[6 + k] = add3(scale3(*t, tw), cross3(*r, d));
            }
            if !spread {
                for (j, c) in gc {
                    full[na + j] = c;
                }
            }
            for a in 0..n {
                for b in 0..n {
                    m[a * n + b] += pm
                        * (full[a][0] * full[b][0]
                            + full[a][1] * full[b][1]
                            + full[a][2] * full[b][2]);
                }
            }
        }
    }
    (mf, m, shapes)
}

#[cfg(test)]
mod tests {
    use super::super::dense::lcg;
    use super::*;

    #[test]
    fn products_and_interface_equal_the_dense_mass_matrix() {
        let (nm, gears) = (12, 3);
        let mut st = 5u64;
        let (mf, m, shapes) = random_mass(nm, gears, &mut st);
        let n = 6 + nm + 2 * gears;
        let close = |a: f64, b: f64, what: &str| {
            assert!((a - b).abs() < 1e-9 * (1.0 + b.abs()), "{what}: {a} vs {b}");
        };
        let x: Vec<f64> = (0..n).map(|_| lcg(&mut st)).collect();
        let mut mx = vec![0.0; n];
        mf.apply(&x, &mut mx);
        for (i, v) in mx.iter().enumerate() {
            let want: f64 = (0..n).map(|j| m[i * n + j] * x[j]).sum();
            close(*v, want, &format!("(M x)[{i}]"));
        }
        // The modal block is I + Φᵀ Q Φ, the modal rows elsewhere Φᵀ C.
        let iface = mf.interface();
        let phi = |g: usize, a: usize, k: usize| {
            let (t, r) = shapes[g][k];
            if a < 3 {
                t[a]
            } else {
                r[a - 3]
            }
        };
        for k in 0..nm {
            for l in 0..nm {
                let mut v = if k == l { 1.0 } else { 0.0 };
                for (g, q) in iface.q.iter().enumerate() {
                    for (a, qa) in q.iter().enumerate() {
                        for (b, qab) in qa.iter().enumerate() {
                            v += phi(g, a, k) * qab * phi(g, b, l);
                        }
                    }
                }
                close(v, m[(6 + k) * n + 6 + l], &format!("M[{k}, {l}]"));
            }
            let nc = 6 + 2 * gears;
            for c in 0..nc {
                let coord = if c < 6 { c } else { 6 + nm + (c - 6) };
                let v: f64 = (0..gears)
                    .flat_map(|g| (0..6).map(move |a| (g, a)))
                    .map(|(g, a)| phi(g, a, k) * iface.c[(6 * g + a) * nc + c])
                    .sum();
                close(v, m[(6 + k) * n + coord], &format!("M[mode {k}, {coord}]"));
            }
        }
    }

    #[test]
    fn both_solves_equal_the_dense_mass_matrix() {
        // 27 point rows: 5 modes take the dense path, 30 the structured one.
        for nm in [5, 30] {
            solve_equals_the_dense_mass_matrix(nm);
        }
    }

    fn solve_equals_the_dense_mass_matrix(nm: usize) {
        let mut st = 7u64;
        let (mut mf, m, _) = random_mass(nm, 3, &mut st);
        let n = 6 + nm + 6;
        assert!(mf.factor());
        assert_eq!(mf.dense.is_some(), n <= 27, "path for {nm} modes");
        let x: Vec<f64> = (0..n).map(|_| lcg(&mut st)).collect();
        let mut f: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| m[i * n + j] * x[j]).sum())
            .collect();
        mf.solve(&mut f);
        for (a, b) in f.iter().zip(&x) {
            assert!((a - b).abs() < 1e-9 * (1.0 + b.abs()), "{f:?} vs {x:?}");
        }
        // The batched modal columns equal one solve per mode.
        let mut cols = Vec::new();
        mf.modal_columns(&mut cols);
        for k in 0..nm {
            let mut e = vec![0.0; n];
            e[6 + k] = 1.0;
            mf.solve(&mut e);
            for (a, b) in cols[k * n..(k + 1) * n].iter().zip(&e) {
                assert!(
                    (a - b).abs() < 1e-12 * (1.0 + b.abs()),
                    "mode {k}: {a} vs {b}"
                );
            }
        }
    }

    #[test]
    fn a_stroke_that_moves_no_mass_is_refused() {
        let inertia = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let mut mf = MassFactor::new(10.0, &inertia, &[&[]]).expect("spd inertia");
        mf.begin();
        let rigid = [[1.0, 0.0, 0.0]; 6];
        // Only the angle moves the point: the stroke has no mass and no b∞.
        mf.add_point(
            5.0,
            0,
            [0.0; 3],
            &rigid,
            [(0, [0.0; 3]), (1, [0.0, 0.0, 1.0])],
        );
        assert!(!mf.factor());
        mf.add_inerter(0, 3.0);
        assert!(mf.factor());
    }

    #[test]
    fn a_singular_inertia_is_refused() {
        let flat = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]];
        assert!(MassFactor::new(10.0, &flat, &[]).is_none());
        assert!(MassFactor::new(
            0.0,
            &[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            &[]
        )
        .is_none());
    }
}
