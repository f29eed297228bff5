//! Polynomial values in double-double arithmetic: `(coefficients, x)` →
//! p(x) and p'(x) carried to about 106 bits, with an error bound.
//! Invariant: the bound covers the rounding of the scheme itself (the
//! coefficients and x are taken as exact); see [`horner`].

use super::C64;

/// The unit roundoff of `f64` (2⁻⁵³).
pub const U: f64 = f64::EPSILON / 2.0;

/// An unevaluated sum hi + lo with |lo| ≤ u |hi|.
#[derive(Clone, Copy, Debug, Default)]
struct Dd {
    hi: f64,
    lo: f64,
}

fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

fn fast_two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    Dd {
        hi: s,
        lo: b - (s - a),
    }
}

impl Dd {
    fn add(self, o: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, o.hi);
        fast_two_sum(s, e + self.lo + o.lo)
    }

    fn add_f(self, x: f64) -> Dd {
        let (s, e) = two_sum(self.hi, x);
        fast_two_sum(s, e + self.lo)
    }

    fn mul_f(self, x: f64) -> Dd {
        let p = self.hi * x;
        let e = self.hi.mul_add(x, -p);
        fast_two_sum(p, e + self.lo * x)
    }

    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

/// A complex double-double.
#[derive(Clone, Copy, Debug, Default)]
struct Cdd {
    re: Dd,
    im: Dd,
}

impl Cdd {
    fn mul_c(self, x: C64) -> Cdd {
        Cdd {
            re: self.re.mul_f(x.re).add(self.im.mul_f(x.im).neg()),
            im: self.re.mul_f(x.im).add(self.im.mul_f(x.re)),
        }
    }

    fn add(self, o: Cdd) -> Cdd {
        Cdd {
            re: self.re.add(o.re),
            im: self.im.add(o.im),
        }
    }

    fn add_f(self, x: f64) -> Cdd {
        Cdd {
            re: self.re.add_f(x),
            im: self.im,
        }
    }

    fn value(self) -> C64 {
        C64::new(self.re.hi + self.re.lo, self.im.hi + self.im.lo)
    }
}

/// p(x), p'(x) and an absolute error bound on the returned p(x), for
/// p = Σ c_k x^k (`c[0]` the constant term).
pub struct Value {
    pub p: C64,
    pub dp: C64,
    pub err: f64,
}

/// Horner's scheme in double-double arithmetic. Each step rounds by a few
/// u² relative to |b||x| + |c_k|, so the accumulated error is below
/// 32 (n + 1) u² Σ|c_k||x|^k, doubled here as a margin; the final rounding
/// to `f64` adds 2u|p|.
pub fn horner(c: &[f64], x: C64) -> Value {
    let mut b = Cdd::default();
    let mut d = Cdd::default();
    let mut s = 0.0_f64;
    let ax = x.norm();
    for &ck in c.iter().rev() {
        d = d.mul_c(x).add(b);
        b = b.mul_c(x).add_f(ck);
        s = s * ax + ck.abs();
    }
    let p = b.value();
    let n = c.len() as f64;
    Value {
        p,
        dp: d.value(),
        err: 64.0 * (n + 1.0) * U * U * s * (1.0 + 4.0 * n * U) + 2.0 * U * p.norm(),
    }
}

/// Plain `f64` Horner: p(x), p'(x), and the classical bound γ₂ₙ Σ|c_k||x|^k
/// on the rounding error of p(x) (doubled for complex arithmetic).
pub fn horner_f64(c: &[f64], x: C64) -> Value {
    let mut b = C64::new(0.0, 0.0);
    let mut d = C64::new(0.0, 0.0);
    let mut s = 0.0_f64;
    let ax = x.norm();
    for &ck in c.iter().rev() {
        d = d * x + b;
        b = b * x + ck;
        s = s * ax + ck.abs();
    }
    let n = c.len() as f64;
    Value {
        p: b,
        dp: d,
        err: 4.0 * n * U * s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn double_double_sees_past_f64_cancellation() {
        // (x − 1)^3 expanded, at x = 1 + 2⁻²⁰: the value 2⁻⁶⁰ is far below
        // the f64 rounding of the terms (≈ 2⁻⁵¹) but within double-double.
        let c = [-1.0, 3.0, -3.0, 1.0];
        let h = 2f64.powi(-20);
        let v = horner(&c, C64::new(1.0 + h, 0.0));
        let want = h * h * h;
        assert!((v.p.re - want).abs() <= v.err, "{} vs {want}", v.p.re);
        assert!((v.p.re - want).abs() <= 1e-12 * want);
        assert!((v.dp.re - 3.0 * h * h).abs() <= 1e-12 * 3.0 * h * h);
        let f = horner_f64(&c, C64::new(1.0 + h, 0.0));
        assert!((f.p.re - want).abs() <= f.err);
    }
}
