//! Floating-point operations on a positive-real function F = N/D in the
//! normalised variable (frequency and magnitude near 1), each removal
//! forcing the factor it removes to divide out exactly, so rounding never
//! raises the degree.

use crate::algebra::{roots, Poly, Rational, C64};

use super::Tolerances;

/// Axis poles of a function: at ∞ (residue b), at 0 (residue k) and pairs
/// ±jω (residue 2K of 2K s/(s² + ω²)).
#[derive(Debug, Clone, Default)]
pub struct AxisPoles {
    pub infinity: Option<f64>,
    pub zero: Option<f64>,
    pub pairs: Vec<(f64, f64)>,
}

impl AxisPoles {
    /// Whether there is nothing to remove.
    pub fn is_empty(&self) -> bool {
        self.infinity.is_none() && self.zero.is_none() && self.pairs.is_empty()
    }
}

/// Whether x is positive and finite (false for NaN).
pub fn positive(x: f64) -> bool {
    x > 0.0 && x.is_finite()
}

/// The degree (0 for the zero polynomial).
pub fn deg(p: &Poly) -> usize {
    p.degree().unwrap_or(0)
}

/// 1/F (F nonzero).
pub fn inv(f: &Rational) -> Rational {
    Rational::new(f.den.clone(), f.num.clone())
}

/// Scales numerator and denominator so the denominator's largest coefficient is 1.
pub fn tidy(f: Rational) -> Rational {
    let m = f.den.norm_inf();
    if m > 0.0 && m.is_finite() {
        Rational::new(f.num.scale(1.0 / m), f.den.scale(1.0 / m))
    } else {
        f
    }
}

/// Relative size of a difference of two coefficients taken as an exact cancellation.
pub const CANCEL: f64 = 1e-13;

/// a − b, where a coefficient that cancels to within [`CANCEL`] of the
/// terms' size is exactly zero (so rounding never leaves a spurious tiny
/// leading coefficient, i.e. a fake pole or zero at ∞ or 0).
pub fn csub(a: &Poly, b: &Poly) -> Poly {
    let (x, y) = (a.coeffs(), b.coeffs());
    let n = x.len().max(y.len());
    Poly::new(
        (0..n)
            .map(|i| {
                let (u, v) = (
                    x.get(i).copied().unwrap_or(0.0),
                    y.get(i).copied().unwrap_or(0.0),
                );
                let d = u - v;
                if d.abs() <= CANCEL * u.abs().max(v.abs()) {
                    0.0
                } else {
                    d
                }
            })
            .collect(),
    )
}

/// p / (s² + w²), dropping the remainder (known to vanish).
pub fn div_pair(p: &Poly, w: f64) -> Poly {
    deflate(p, &[w * w, 0.0, 1.0])
}

/// p / (s − k), dropping the remainder (known to vanish).
pub fn div_root(p: &Poly, k: f64) -> Poly {
    deflate(p, &[-k, 1.0])
}

/// p / d for a divisor d of p (d(0) ≠ 0), by composite deflation: the low
/// coefficients of the quotient from division upwards from s⁰, the high ones
/// from ordinary division downwards, split where the residual is least.
/// Dividing downwards alone loses digits when d's roots are large (and
/// upwards when they are small): a factor (s − 87) would cost eight.
pub fn deflate(p: &Poly, d: &[f64]) -> Poly {
    let pc = p.coeffs();
    let m = d.len() - 1;
    if pc.len() <= m || d[0] == 0.0 {
        return p.div_rem(&Poly::new(d.to_vec())).0;
    }
    let nq = pc.len() - m;
    let mut down = vec![0.0; nq];
    for i in (0..nq).rev() {
        let mut acc = pc[i + m];
        for (j, dj) in d.iter().enumerate().take(m) {
            if let Some(q) = down.get(i + m - j) {
                acc -= dj * q;
            }
        }
        down[i] = acc / d[m];
    }
    let mut up = vec![0.0; nq];
    for i in 0..nq {
        let mut acc = pc[i];
        for j in 1..=m.min(i) {
            acc -= d[j] * up[i - j];
        }
        up[i] = acc / d[0];
    }
    let mut best = (f64::INFINITY, down.clone());
    for split in 0..=nq {
        let q: Vec<f64> = (0..nq)
            .map(|i| if i < split { up[i] } else { down[i] })
            .collect();
        let mut worst: f64 = 0.0;
        for (i, pi) in pc.iter().enumerate() {
            let mut e = *pi;
            let mut scale = pi.abs();
            for (j, dj) in d.iter().enumerate() {
                if i >= j && i - j < nq {
                    e -= dj * q[i - j];
                    scale += (dj * q[i - j]).abs();
                }
            }
            if scale > 0.0 {
                worst = worst.max(e.abs() / scale);
            }
        }
        if worst < best.0 {
            best = (worst, q);
        }
    }
    Poly::new(best.1)
}

/// The axis poles of F (within `tol.axis`).
pub fn axis_poles(f: &Rational, tol: &Tolerances) -> AxisPoles {
    let mut out = AxisPoles::default();
    let (dn, dd) = (deg(&f.num), deg(&f.den));
    if f.num.is_zero() {
        return out;
    }
    if dn == dd + 1 {
        out.infinity = Some(f.num.leading() / f.den.leading());
    }
    let r = roots(&f.den);
    let mut has_zero = false;
    for z in &r {
        // In the normalised variable frequencies of interest are near 1.
        if z.norm() <= tol.axis {
            has_zero = true;
        } else if z.im > 0.0 && z.re.abs() <= tol.axis * z.norm() {
            out.pairs.push((z.norm(), 0.0));
        }
    }
    if has_zero {
        let mut c = f.den.coeffs().to_vec();
        c[0] = 0.0;
        let d1 = Poly::new(c).shift_down(1);
        out.zero = Some(f.num.eval(0.0) / d1.eval(0.0));
    }
    out.pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (w, res) in out.pairs.iter_mut() {
        let d1 = div_pair(&f.den, *w);
        let jw = C64::new(0.0, *w);
        *res = (f.num.eval_c(jw) / (jw * d1.eval_c(jw))).re;
    }
    out
}

/// F − b s (the pole at ∞ removed).
pub fn remove_infinity(f: &Rational, b: f64) -> Rational {
    let bsd = (&Poly::s() * &f.den).scale(b);
    let mut c = csub(&f.num, &bsd).coeffs().to_vec();
    c.truncate(deg(&f.den) + 1);
    tidy(Rational::new(Poly::new(c), f.den.clone()))
}

/// F − k/s (the pole at 0 removed).
pub fn remove_zero(f: &Rational) -> Rational {
    let mut c = f.den.coeffs().to_vec();
    c[0] = 0.0;
    let d1 = Poly::new(c).shift_down(1);
    let k = f.num.eval(0.0) / d1.eval(0.0);
    let mut n = csub(&f.num, &d1.scale(k)).coeffs().to_vec();
    if !n.is_empty() {
        n[0] = 0.0;
    }
    let n1 = Poly::new(n).shift_down(1);
    tidy(Rational::new(n1, d1))
}

/// F − 2K s/(s² + ω²) (a pole pair removed).
pub fn remove_pair(f: &Rational, w: f64, k2: f64) -> Rational {
    let d1 = div_pair(&f.den, w);
    let n = csub(&f.num, &(&Poly::s() * &d1).scale(k2));
    let n1 = div_pair(&n, w);
    tidy(Rational::new(n1, d1))
}

/// F − r, with the coefficient that must cancel (at ω = 0 or ∞) set to zero.
pub fn remove_constant(f: &Rational, r: f64, at: Extremum) -> Rational {
    let mut c = csub(&f.num, &f.den.scale(r)).coeffs().to_vec();
    match at {
        Extremum::Zero => {
            if !c.is_empty() {
                c[0] = 0.0;
            }
        }
        Extremum::Infinity => c.truncate(deg(&f.den)),
        Extremum::Interior(_) => {}
    }
    tidy(Rational::new(Poly::new(c), f.den.clone()))
}

/// Where Re F(jω) is least.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Extremum {
    Zero,
    Infinity,
    /// At ω (rad/s, normalised).
    Interior(f64),
}

/// The minimum of Re F(jω) over ω ≥ 0 and where it is attained. F has no
/// axis poles.
pub fn min_real_part(f: &Rational) -> (f64, Extremum) {
    // Re F(jω) = A(x) / B(x) with x = ω², A from the even part of N(s)D(−s).
    let even_in_x = |p: &Poly| -> Poly {
        let c = p.coeffs();
        Poly::new(
            (0..c.len().div_ceil(2))
                .map(|m| {
                    let v = c.get(2 * m).copied().unwrap_or(0.0);
                    if m % 2 == 1 {
                        -v
                    } else {
                        v
                    }
                })
                .collect(),
        )
    };
    let e = &(&f.num * &f.den.neg_s()) + &(&f.num.neg_s() * &f.den);
    let a = even_in_x(&e).scale(0.5);
    let b = even_in_x(&(&f.den * &f.den.neg_s()));
    let first = minimum_of(&a, &b);
    // Again on A − r₁B: where Re F is nearly flat, A′B − AB′ is a
    // difference of nearly equal products and its roots lose digits; on
    // A − r₁B the cancellation happens once, in the coefficients.
    let ac = csub(&a, &b.scale(first.0));
    let (r2, at) = minimum_of(&ac, &b);
    if at == Extremum::Infinity && deg(&ac) < deg(&b) && first.1 != Extremum::Infinity {
        return first;
    }
    (first.0 + r2, at)
}

/// The least of A(x)/B(x) over x ≥ 0 and where (as ω = √x).
fn minimum_of(a: &Poly, b: &Poly) -> (f64, Extremum) {
    let g = |x: f64| a.eval(x) / b.eval(x);
    let mut best = (g(0.0), Extremum::Zero);
    let at_inf = if deg(a) == deg(b) {
        a.leading() / b.leading()
    } else {
        0.0
    };
    if at_inf < best.0 {
        best = (at_inf, Extremum::Infinity);
    }
    let h = &(&a.derivative() * b) - &(a * &b.derivative());
    let dh = h.derivative();
    for z in roots(&h) {
        if z.re <= 0.0 || z.im.abs() > 1e-6 * z.re {
            continue;
        }
        // Newton polish on h (a simple root at a minimum of A/B).
        let mut x = z.re;
        for _ in 0..4 {
            let d = dh.eval(x);
            if d == 0.0 {
                break;
            }
            let step = h.eval(x) / d;
            if !step.is_finite() {
                break;
            }
            x -= step;
        }
        if !positive(x) {
            continue;
        }
        let v = g(x);
        if v < best.0 {
            best = (v, Extremum::Interior(x.sqrt()));
        }
    }
    // A safeguard for clustered critical points, whose roots of h come out
    // complex: a log-spaced scan of g, refined by golden sections.
    let (lo, hi) = (1e-6f64, 1e6f64);
    let n = 400;
    let xs: Vec<f64> = (0..n)
        .map(|i| lo * (hi / lo).powf(i as f64 / (n - 1) as f64))
        .collect();
    let (mut i_best, mut v_best) = (0, f64::INFINITY);
    for (i, x) in xs.iter().enumerate() {
        let v = g(*x);
        if v < v_best {
            (i_best, v_best) = (i, v);
        }
    }
    if v_best < best.0 - 1e-12 * best.0.abs().max(1e-300) && i_best > 0 && i_best + 1 < n {
        let (mut a_, mut b_) = (xs[i_best - 1].ln(), xs[i_best + 1].ln());
        let phi = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..100 {
            let c = b_ - phi * (b_ - a_);
            let d = a_ + phi * (b_ - a_);
            if g(c.exp()) < g(d.exp()) {
                b_ = d;
            } else {
                a_ = c;
            }
        }
        let x = (0.5 * (a_ + b_)).exp();
        let v = g(x);
        if v < best.0 {
            best = (v, Extremum::Interior(x.sqrt()));
        }
    }
    best
}

/// Positive real roots of p, Newton-polished.
pub fn positive_real_roots(p: &Poly) -> Vec<f64> {
    let dp = p.derivative();
    let mut out = Vec::new();
    for z in roots(p) {
        if z.re <= 0.0 || z.im.abs() > 1e-7 * z.re {
            continue;
        }
        let mut x = z.re;
        for _ in 0..4 {
            let d = dp.eval(x);
            if d == 0.0 {
                break;
            }
            let step = p.eval(x) / d;
            if !step.is_finite() {
                break;
            }
            x -= step;
        }
        if x > 0.0 && x.is_finite() {
            out.push(x);
        }
    }
    out
}

/// Whether F is a constant (degree 0 over degree 0), and its value.
pub fn constant_value(f: &Rational) -> Option<f64> {
    if f.num.is_zero() {
        return Some(0.0);
    }
    (deg(&f.num) == 0 && deg(&f.den) == 0).then(|| f.num.coeffs()[0] / f.den.coeffs()[0])
}
