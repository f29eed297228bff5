//! Networks → simulation form. A linear network's admittance is split as
//! Q(s) = b∞ s + d0 + Q_sp(s): b∞ is an inerter between the strut's
//! terminals (it enters the mass matrix), d0 a damper, and Q_sp a strictly
//! proper part realised as a well-conditioned minimal state space driven by
//! the relative velocity v: ẋ = A x + B v, F = C x + d0 v + b∞ v̇.
//! Nonlinear networks (the oleo-pneumatic strut) lower to their force law.
//!
//! Q_sp is realised in modal form — one block per real pole or complex pair,
//! residues from the polynomials — when the poles are distinct, and otherwise
//! as a cascade of first- and second-order sections built from its poles and
//! zeros (complex pairs in real rotation form, real pairs in a scaled
//! companion form, which also holds repeated poles). Neither is one companion
//! matrix, whose conditioning degrades quickly with degree and scale spread.

mod force_law;

pub use force_law::{force_law, ForceLaw, ForceTerm, Loads, FRICTION_SMOOTHING_M_S};

use crate::algebra::{roots, roots_bounded, Poly, Rational, C64};

/// A linear network in simulation form.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StateSpace {
    /// Inertance at infinity (kg): the coefficient of s in Q(s) for large s.
    pub binf: f64,
    /// Direct damping (N·s/m).
    pub d0: f64,
    /// n × n, row-major.
    pub a: Vec<Vec<f64>>,
    /// n, input (relative velocity) to state derivatives.
    pub b: Vec<f64>,
    /// n, state to force.
    pub c: Vec<f64>,
}

/// Why a function cannot be lowered.
#[derive(Debug, Clone, PartialEq)]
pub enum LowerError {
    /// deg N − deg D > 1: more than an inerter at high frequency.
    TooImproper { difference: i64 },
    /// A coefficient or root is not finite.
    NotFinite,
    /// A pole lies in the right half-plane beyond its error bound (and
    /// beyond [`RHP_TOL`] of its modulus): the state space would grow
    /// without bound. A passive network has none; its admittance's
    /// coefficients lost the digits that place its poles.
    Unstable { pole: C64 },
}

/// How far (relative to its modulus) a pole may lie in Re s > 0 and still
/// be taken as one on the jω axis displaced by rounding: its growth over a
/// landing, e^{Re p · t}, stays below 1 + 1e-6 up to 1 kHz.
pub const RHP_TOL: f64 = 1e-9;

impl StateSpace {
    /// Number of states.
    pub fn order(&self) -> usize {
        self.b.len()
    }

    /// The admittance b∞ s + d0 + C (sI − A)⁻¹ B at a complex point.
    pub fn response(&self, s: C64) -> C64 {
        let n = self.order();
        let mut m: Vec<Vec<C64>> = (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| {
                        if i == j {
                            s - self.a[i][j]
                        } else {
                            C64::new(-self.a[i][j], 0.0)
                        }
                    })
                    .collect()
            })
            .collect();
        let mut x: Vec<C64> = self.b.iter().map(|v| C64::new(*v, 0.0)).collect();
        solve_complex(&mut m, &mut x);
        let cx: C64 = self.c.iter().zip(&x).map(|(c, x)| x * c).sum();
        s * self.binf + self.d0 + cx
    }
}

/// Gaussian elimination with partial pivoting, in place (`x` becomes the solution).
fn solve_complex(m: &mut [Vec<C64>], x: &mut [C64]) {
    let n = x.len();
    for col in 0..n {
        let piv = (col..n)
            .max_by(|&a, &b| m[a][col].norm().total_cmp(&m[b][col].norm()))
            .unwrap_or(col);
        m.swap(col, piv);
        x.swap(col, piv);
        let p = m[col][col];
        if p.norm() == 0.0 {
            continue;
        }
        for r in col + 1..n {
            let f = m[r][col] / p;
            if f.norm() == 0.0 {
                continue;
            }
            let pivot_row = m[col].clone();
            for (c, v) in pivot_row.iter().enumerate().skip(col) {
                m[r][c] -= f * v;
            }
            let xc = x[col];
            x[r] -= f * xc;
        }
    }
    for r in (0..n).rev() {
        let mut acc = x[r];
        for c in r + 1..n {
            acc -= m[r][c] * x[c];
        }
        x[r] = acc / m[r][r];
    }
}

/// One section: r(s)/d(s) + direct, d monic of degree 1 or 2.
struct Section {
    a: Vec<Vec<f64>>,
    b: Vec<f64>,
    c: Vec<f64>,
    d: f64,
}

/// Lowers a rational admittance (common factors should be cancelled first);
/// refuses a function with a pole definitely in the right half-plane.
pub fn state_space(q: &Rational) -> Result<StateSpace, LowerError> {
    if !q.num.is_finite() || !q.den.is_finite() {
        return Err(LowerError::NotFinite);
    }
    let q = q.monic();
    if let Some(p) = roots_bounded(&q.den)
        .into_iter()
        .find(|r| r.z.re > r.bound.max(RHP_TOL * r.z.norm()))
    {
        return Err(LowerError::Unstable { pole: p.z });
    }
    let (poly, rem) = q.num.div_rem(&q.den);
    let difference = q.degree_difference();
    if poly.degree().unwrap_or(0) > 1 {
        return Err(LowerError::TooImproper { difference });
    }
    let binf = poly.coeffs().get(1).copied().unwrap_or(0.0);
    let d0 = poly.coeffs().first().copied().unwrap_or(0.0);
    if rem.is_zero() || q.den.degree().unwrap_or(0) == 0 {
        return Ok(StateSpace {
            binf,
            d0,
            a: Vec::new(),
            b: Vec::new(),
            c: Vec::new(),
        });
    }
    let cascade = cascade(&rem, &q.den, binf, d0);
    let modal = modal(&rem, &q.den, binf, d0);
    // Both forms are exact in exact arithmetic; keep the one whose response
    // matches Q best over the band of its poles. Where both match to rounding
    // the modal form is kept: a choice flipping on rounding noise would move
    // landings, whose step control sees how the states are scaled.
    match (cascade, modal) {
        (Ok(c), Some(m)) => {
            let (fm, fc) = (misfit(&m, &q), misfit(&c, &q));
            Ok(if fm <= (2.0 * fc).max(MISFIT_ROUNDING) {
                m
            } else {
                c
            })
        }
        (Ok(c), None) => Ok(c),
        (Err(_), Some(m)) => Ok(m),
        (Err(e), None) => Err(e),
    }
}

/// A misfit at the level of rounding, where the two forms are equivalent.
const MISFIT_ROUNDING: f64 = 1e-13;

/// The largest relative mismatch of a realisation's response over the
/// frequencies of Q's poles (two decades beyond each side).
fn misfit(ss: &StateSpace, q: &Rational) -> f64 {
    let mags: Vec<f64> = q
        .poles()
        .iter()
        .map(|p| p.norm())
        .filter(|m| *m > 0.0)
        .collect();
    let lo = mags.iter().copied().fold(f64::INFINITY, f64::min).min(1.0) * 1e-2;
    let hi = mags.iter().copied().fold(0.0, f64::max).max(1.0) * 1e2;
    let grid: Vec<f64> = (0..=60)
        .map(|k| lo * (hi / lo).powf(k as f64 / 60.0))
        .collect();
    let peak = grid
        .iter()
        .map(|w| q.eval_jw(*w).norm())
        .fold(0.0, f64::max);
    grid.iter()
        .map(|w| {
            let s = C64::new(0.0, *w);
            let want = q.eval_c(s);
            (ss.response(s) - want).norm() / want.norm().max(1e-6 * peak).max(f64::MIN_POSITIVE)
        })
        .fold(0.0, f64::max)
}

/// The cascade form of R/D (see the module doc).
fn cascade(rem: &Poly, den: &Poly, binf: f64, d0: f64) -> Result<StateSpace, LowerError> {
    let gain = rem.leading() / den.leading();
    let sections = sections(rem, den)?;
    // Cascade: each section feeds the next; the gain scales the output.
    let mut a: Vec<Vec<f64>> = Vec::new();
    let mut b: Vec<f64> = Vec::new();
    let mut c: Vec<f64> = Vec::new();
    let mut d = 1.0;
    for s in sections {
        let (n1, n2) = (b.len(), s.b.len());
        let mut na = vec![vec![0.0; n1 + n2]; n1 + n2];
        for i in 0..n1 {
            na[i][..n1].copy_from_slice(&a[i]);
        }
        for i in 0..n2 {
            for j in 0..n1 {
                na[n1 + i][j] = s.b[i] * c[j];
            }
            na[n1 + i][n1..].copy_from_slice(&s.a[i]);
        }
        let mut nb = b.clone();
        nb.extend(s.b.iter().map(|x| x * d));
        let mut nc: Vec<f64> = c.iter().map(|x| x * s.d).collect();
        nc.extend(&s.c);
        a = na;
        b = nb;
        c = nc;
        d *= s.d;
    }
    let c: Vec<f64> = c.iter().map(|x| x * gain).collect();
    if !c.iter().chain(&b).all(|x| x.is_finite()) || !a.iter().flatten().all(|x| x.is_finite()) {
        return Err(LowerError::NotFinite);
    }
    // The remainder is strictly proper, so the cascade's direct term d·gain is zero.
    Ok(StateSpace { binf, d0, a, b, c })
}

/// The modal (parallel) form for distinct poles: one first-order block per
/// real pole and one rotation block per complex pair, with residues
/// r = R(p)/D'(p) evaluated from the polynomials. `None` when poles nearly
/// coincide (then the cascade form is used).
fn modal(rem: &Poly, den: &Poly, binf: f64, d0: f64) -> Option<StateSpace> {
    let poles = roots(den);
    let n = poles.len();
    for (i, p) in poles.iter().enumerate() {
        for q in &poles[i + 1..] {
            if (p - q).norm() <= 1e-3 * p.norm().max(q.norm()) {
                return None;
            }
        }
    }
    let dd = den.derivative();
    let mut a = vec![vec![0.0; n]; n];
    let mut b = vec![0.0; n];
    let mut c = vec![0.0; n];
    let mut k = 0;
    for p in &poles {
        // Conjugate pairs take two states: a set that is not closed under
        // conjugation (it is, from `roots`) has no modal form.
        if p.im < 0.0 {
            continue;
        }
        if k + if p.im == 0.0 { 1 } else { 2 } > n {
            return None;
        }
        let r = rem.eval_c(*p) / dd.eval_c(*p);
        if p.im == 0.0 {
            a[k][k] = p.re;
            b[k] = 1.0;
            c[k] = r.re;
            k += 1;
        } else {
            // r/(s − p) + r̄/(s − p̄) = (β1 s + β0)/((s − σ)² + ω²).
            let (sigma, omega) = (p.re, p.im);
            let beta1 = 2.0 * r.re;
            let beta0 = -2.0 * (r * p.conj()).re;
            a[k][k] = sigma;
            a[k][k + 1] = omega;
            a[k + 1][k] = -omega;
            a[k + 1][k + 1] = sigma;
            b[k + 1] = 1.0;
            c[k] = (beta0 + beta1 * sigma) / omega;
            c[k + 1] = beta1;
            k += 2;
        }
    }
    let finite = c.iter().all(|x| x.is_finite()) && a.iter().flatten().all(|x| x.is_finite());
    (k == n && finite).then_some(StateSpace { binf, d0, a, b, c })
}

/// Groups poles into sections and assigns each its zeros (monic factors).
fn sections(num: &Poly, den: &Poly) -> Result<Vec<Section>, LowerError> {
    // Lowest frequencies first: the order the sections are built and given
    // their zeros in (measured: the better-conditioned cascade).
    let by_frequency = |mut r: Vec<C64>| {
        r.sort_by(|a, b| a.norm().total_cmp(&b.norm()).then(b.im.total_cmp(&a.im)));
        r
    };
    let poles = by_frequency(roots(den));
    let zeros = by_frequency(roots(num));
    if poles
        .iter()
        .chain(&zeros)
        .any(|z| !z.re.is_finite() || !z.im.is_finite())
    {
        return Err(LowerError::NotFinite);
    }
    // Pole groups: complex pairs, then real poles two by two (a lone one last).
    let mut groups: Vec<Poly> = Vec::new();
    let mut real: Vec<f64> = Vec::new();
    for p in &poles {
        if p.im > 0.0 {
            groups.push(Poly::new(vec![p.norm_sqr(), -2.0 * p.re, 1.0]));
        } else if p.im == 0.0 {
            real.push(p.re);
        }
    }
    real.sort_by(f64::total_cmp);
    for pair in real.chunks(2) {
        groups.push(match pair {
            [p1, p2] => Poly::new(vec![p1 * p2, -(p1 + p2), 1.0]),
            [p] => Poly::new(vec![-p, 1.0]),
            _ => continue,
        });
    }
    // Zero factors: complex pairs first (they need a second-order section).
    let mut zf: Vec<Poly> = Vec::new();
    for z in &zeros {
        if z.im > 0.0 {
            zf.push(Poly::new(vec![z.norm_sqr(), -2.0 * z.re, 1.0]));
        }
    }
    for z in &zeros {
        if z.im == 0.0 {
            zf.push(Poly::new(vec![-z.re, 1.0]));
        }
    }
    let mut nums: Vec<Poly> = groups.iter().map(|_| Poly::constant(1.0)).collect();
    let mut room: Vec<usize> = groups.iter().map(|g| g.degree().unwrap_or(0)).collect();
    for f in zf {
        let need = f.degree().unwrap_or(0);
        let slot = room.iter().position(|r| *r >= need);
        // Complex zero pairs go first, one per second-order section, and there are
        // fewer zeros than poles: a slot always exists for finite roots.
        let Some(i) = slot else {
            return Err(LowerError::NotFinite);
        };
        nums[i] = &nums[i] * &f;
        room[i] -= need;
    }
    Ok(groups
        .iter()
        .zip(nums)
        .map(|(d, n)| section(&n, d))
        .collect())
}

/// A section n/d with d monic (degree 1 or 2), deg n ≤ deg d.
fn section(n: &Poly, d: &Poly) -> Section {
    let deg = d.degree().unwrap_or(0);
    let direct = if n.degree() == d.degree() {
        n.leading()
    } else {
        0.0
    };
    let r = n - &d.scale(direct);
    let r0 = r.coeffs().first().copied().unwrap_or(0.0);
    let r1 = r.coeffs().get(1).copied().unwrap_or(0.0);
    if deg == 1 {
        let p = -d.coeffs()[0];
        return Section {
            a: vec![vec![p]],
            b: vec![1.0],
            c: vec![r0],
            d: direct,
        };
    }
    let (a0, a1) = (d.coeffs()[0], d.coeffs()[1]);
    let disc = a1 * a1 - 4.0 * a0;
    if disc < 0.0 {
        // Rotation form for σ ± jω.
        let sigma = -a1 / 2.0;
        let omega = (-disc).sqrt() / 2.0;
        Section {
            a: vec![vec![sigma, omega], vec![-omega, sigma]],
            b: vec![0.0, 1.0],
            c: vec![(r0 + r1 * sigma) / omega, r1],
            d: direct,
        }
    } else {
        // Scaled companion form (also fine for repeated real poles).
        let w = if a0 != 0.0 { a0.abs().sqrt() } else { 1.0 };
        Section {
            a: vec![vec![0.0, w], vec![-a0 / w, -a1]],
            b: vec![0.0, 1.0],
            c: vec![r0 / w, r1],
            d: direct,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: C64, b: C64) -> f64 {
        (a - b).norm() / b.norm().max(1e-300)
    }

    #[test]
    fn improper_and_proper_parts() {
        // L3: (b s² + c s + k)/s = b s + c + k/s.
        let q = Rational::new(Poly::new(vec![633610.0, 1.878e4, 494.2]), Poly::s());
        let ss = state_space(&q).expect("lowerable");
        assert!((ss.binf - 494.2).abs() < 1e-9);
        assert!((ss.d0 - 1.878e4).abs() < 1e-6);
        assert_eq!(ss.order(), 1);
        for w in [0.1, 1.0, 10.0, 100.0] {
            let s = C64::new(0.0, w);
            assert!(rel(ss.response(s), q.eval_c(s)) < 1e-12);
        }
        let too = Rational::poly(Poly::new(vec![0.0, 0.0, 1.0]));
        assert!(matches!(
            state_space(&too),
            Err(LowerError::TooImproper { .. })
        ));
    }

    #[test]
    fn mixed_sections() {
        // (s + 3)(s² + 2s + 5) / ((s + 1)(s + 2)(s² + s + 4)(s + 7))
        let num = &Poly::new(vec![3.0, 1.0]) * &Poly::new(vec![5.0, 2.0, 1.0]);
        let den = &(&(&Poly::new(vec![1.0, 1.0]) * &Poly::new(vec![2.0, 1.0]))
            * &Poly::new(vec![4.0, 1.0, 1.0]))
            * &Poly::new(vec![7.0, 1.0]);
        let q = Rational::new(num.scale(12.5), den);
        let ss = state_space(&q).expect("lowerable");
        assert_eq!(ss.order(), 5);
        for k in 0..50 {
            let s = C64::new(0.0, 10f64.powf(-2.0 + 4.0 * k as f64 / 49.0));
            assert!(rel(ss.response(s), q.eval_c(s)) < 1e-12, "{s}");
        }
    }

    #[test]
    fn right_half_plane_pole_refused() {
        // 1/(s − 1) grows as e^t: not a passive network's admittance.
        let q = Rational::new(Poly::constant(1.0), Poly::new(vec![-1.0, 1.0]));
        match state_space(&q) {
            Err(LowerError::Unstable { pole }) => assert!(rel(pole, C64::new(1.0, 0.0)) < 1e-12),
            other => panic!("{other:?}"),
        }
        // A pole on the jω axis (a spring, k/s) is lowered.
        let spring = Rational::new(Poly::constant(5.0), Poly::s());
        assert!(state_space(&spring).is_ok());
    }
}
