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

/// Drops end coefficients below `tol` times `scale` (rounding residue of an
/// exact cancellation).
pub fn clean(p: &Poly, scale: f64, tol: f64) -> Poly {
    let mut c = p.coeffs().to_vec();
    while c.last().is_some_and(|x| x.abs() <= tol * scale) {
        c.pop();
    }
    if c.first().is_some_and(|x| x.abs() <= tol * scale) {
        c[0] = 0.0;
    }
    Poly::new(c)
}

/// p / (s² + w²), dropping the remainder (known to vanish).
pub fn div_pair(p: &Poly, w: f64) -> Poly {
    p.div_rem(&Poly::new(vec![w * w, 0.0, 1.0])).0
}

/// p / (s − k), dropping the remainder (known to vanish).
pub fn div_root(p: &Poly, k: f64) -> Poly {
    p.div_rem(&Poly::new(vec![-k, 1.0])).0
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
    let rho = r.iter().map(|z| z.norm()).fold(0.0, f64::max).max(1.0);
    let mut has_zero = false;
    for z in &r {
        if z.norm() <= tol.axis * rho {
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
    let mut c = (&f.num - &bsd).coeffs().to_vec();
    c.truncate(deg(&f.den) + 1);
    let scale = f.num.norm_inf();
    tidy(Rational::new(clean(&Poly::new(c), scale, 1e-12), f.den.clone()))
}

/// F − k/s (the pole at 0 removed).
pub fn remove_zero(f: &Rational) -> Rational {
    let mut c = f.den.coeffs().to_vec();
    c[0] = 0.0;
    let d1 = Poly::new(c).shift_down(1);
    let k = f.num.eval(0.0) / d1.eval(0.0);
    let mut n = (&f.num - &d1.scale(k)).coeffs().to_vec();
    if !n.is_empty() {
        n[0] = 0.0;
    }
    let n1 = Poly::new(n).shift_down(1);
    let scale = f.num.norm_inf();
    tidy(Rational::new(clean(&n1, scale, 1e-12), d1))
}

/// F − 2K s/(s² + ω²) (a pole pair removed).
pub fn remove_pair(f: &Rational, w: f64, k2: f64) -> Rational {
    let d1 = div_pair(&f.den, w);
    let n = &f.num - &(&Poly::s() * &d1).scale(k2);
    let n1 = div_pair(&n, w);
    let scale = f.num.norm_inf();
    tidy(Rational::new(clean(&n1, scale, 1e-12), d1))
}

/// F − r, with the coefficient that must cancel (at ω = 0 or ∞) set to zero.
pub fn remove_constant(f: &Rational, r: f64, at: Extremum) -> Rational {
    let mut c = (&f.num - &f.den.scale(r)).coeffs().to_vec();
    match at {
        Extremum::Zero => {
            if !c.is_empty() {
                c[0] = 0.0;
            }
        }
        Extremum::Infinity => c.truncate(deg(&f.den)),
        Extremum::Interior(_) => {}
    }
    let scale = f.num.norm_inf().max(r * f.den.norm_inf());
    tidy(Rational::new(clean(&Poly::new(c), scale, 1e-12), f.den.clone()))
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
    let g = |x: f64| a.eval(x) / b.eval(x);
    let mut best = (g(0.0), Extremum::Zero);
    let at_inf = if deg(&a) == deg(&b) {
        a.leading() / b.leading()
    } else {
        0.0
    };
    if at_inf < best.0 {
        best = (at_inf, Extremum::Infinity);
    }
    let h = &(&a.derivative() * &b) - &(&a * &b.derivative());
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
        if !(x > 0.0) {
            continue;
        }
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
