//! Real polynomials in ascending powers: `c[0] + c[1] s + c[2] s² + …`.

use std::ops::{Add, Mul, Neg, Sub};

use super::C64;

/// A real polynomial; trailing (highest-power) exact zeros are trimmed.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Poly {
    c: Vec<f64>,
}

impl Poly {
    /// A polynomial from ascending coefficients.
    pub fn new(mut c: Vec<f64>) -> Poly {
        while c.last() == Some(&0.0) {
            c.pop();
        }
        Poly { c }
    }

    /// The zero polynomial.
    pub fn zero() -> Poly {
        Poly { c: Vec::new() }
    }

    /// A constant.
    pub fn constant(v: f64) -> Poly {
        Poly::new(vec![v])
    }

    /// `a s^n`.
    pub fn monomial(a: f64, n: usize) -> Poly {
        let mut c = vec![0.0; n + 1];
        c[n] = a;
        Poly::new(c)
    }

    /// The variable `s`.
    pub fn s() -> Poly {
        Poly::monomial(1.0, 1)
    }

    /// Ascending coefficients.
    pub fn coeffs(&self) -> &[f64] {
        &self.c
    }

    /// Whether every coefficient is zero.
    pub fn is_zero(&self) -> bool {
        self.c.is_empty()
    }

    /// The degree (`None` for the zero polynomial).
    pub fn degree(&self) -> Option<usize> {
        self.c.len().checked_sub(1)
    }

    /// The highest coefficient (0 for the zero polynomial).
    pub fn leading(&self) -> f64 {
        self.c.last().copied().unwrap_or(0.0)
    }

    /// The largest coefficient magnitude.
    pub fn norm_inf(&self) -> f64 {
        self.c.iter().fold(0.0, |m, x| m.max(x.abs()))
    }

    /// Multiplies by a constant.
    pub fn scale(&self, k: f64) -> Poly {
        Poly::new(self.c.iter().map(|x| x * k).collect())
    }

    /// Value at a real point (Horner).
    pub fn eval(&self, x: f64) -> f64 {
        self.c.iter().rev().fold(0.0, |acc, a| acc * x + a)
    }

    /// Value at a complex point (Horner).
    pub fn eval_c(&self, z: C64) -> C64 {
        self.c
            .iter()
            .rev()
            .fold(C64::new(0.0, 0.0), |acc, a| acc * z + a)
    }

    /// The derivative.
    pub fn derivative(&self) -> Poly {
        Poly::new(
            self.c
                .iter()
                .enumerate()
                .skip(1)
                .map(|(i, a)| a * i as f64)
                .collect(),
        )
    }

    /// `p(−s)`.
    pub fn neg_s(&self) -> Poly {
        Poly::new(
            self.c
                .iter()
                .enumerate()
                .map(|(i, a)| if i % 2 == 1 { -a } else { *a })
                .collect(),
        )
    }

    /// `p(k s)`.
    pub fn scale_s(&self, k: f64) -> Poly {
        let mut f = 1.0;
        Poly::new(
            self.c
                .iter()
                .map(|a| {
                    let v = a * f;
                    f *= k;
                    v
                })
                .collect(),
        )
    }

    /// The even and odd parts: `p = e(s) + o(s)` with `e` even, `o` odd.
    pub fn even_odd(&self) -> (Poly, Poly) {
        let even = self
            .c
            .iter()
            .enumerate()
            .map(|(i, a)| if i % 2 == 0 { *a } else { 0.0 })
            .collect();
        let odd = self
            .c
            .iter()
            .enumerate()
            .map(|(i, a)| if i % 2 == 1 { *a } else { 0.0 })
            .collect();
        (Poly::new(even), Poly::new(odd))
    }

    /// The lowest power with a nonzero coefficient (`None` for zero).
    pub fn valuation(&self) -> Option<usize> {
        self.c.iter().position(|x| *x != 0.0)
    }

    /// Divides by `s^k` (dropping the lowest `k` coefficients).
    pub fn shift_down(&self, k: usize) -> Poly {
        Poly::new(self.c.iter().skip(k).copied().collect())
    }

    /// Quotient and remainder of division by a nonzero polynomial.
    ///
    /// Panics when `d` is zero (a programmer error).
    #[track_caller]
    pub fn div_rem(&self, d: &Poly) -> (Poly, Poly) {
        assert!(!d.is_zero(), "division by the zero polynomial");
        let dn = d.c.len() - 1;
        let lead = d.leading();
        let mut r = self.c.clone();
        if r.len() < d.c.len() {
            return (Poly::zero(), self.clone());
        }
        let mut q = vec![0.0; r.len() - dn];
        for i in (0..q.len()).rev() {
            let f = r[i + dn] / lead;
            q[i] = f;
            for (j, dj) in d.c.iter().enumerate() {
                r[i + j] -= f * dj;
            }
            r[i + dn] = 0.0;
        }
        r.truncate(dn);
        (Poly::new(q), Poly::new(r))
    }

    /// Removes coefficients below `tol` times the largest one (for results of
    /// cancellation, where rounding leaves tiny remainders).
    pub fn chop(&self, tol: f64) -> Poly {
        let m = self.norm_inf();
        Poly::new(
            self.c
                .iter()
                .map(|x| if x.abs() <= tol * m { 0.0 } else { *x })
                .collect(),
        )
    }

    /// Whether the coefficients are all finite.
    pub fn is_finite(&self) -> bool {
        self.c.iter().all(|x| x.is_finite())
    }

    /// Integer power.
    pub fn powi(&self, n: u32) -> Poly {
        let mut out = Poly::constant(1.0);
        for _ in 0..n {
            out = &out * self;
        }
        out
    }
}

impl Add for &Poly {
    type Output = Poly;
    fn add(self, o: &Poly) -> Poly {
        let n = self.c.len().max(o.c.len());
        Poly::new(
            (0..n)
                .map(|i| self.c.get(i).unwrap_or(&0.0) + o.c.get(i).unwrap_or(&0.0))
                .collect(),
        )
    }
}

impl Sub for &Poly {
    type Output = Poly;
    fn sub(self, o: &Poly) -> Poly {
        let n = self.c.len().max(o.c.len());
        Poly::new(
            (0..n)
                .map(|i| self.c.get(i).unwrap_or(&0.0) - o.c.get(i).unwrap_or(&0.0))
                .collect(),
        )
    }
}

impl Mul for &Poly {
    type Output = Poly;
    fn mul(self, o: &Poly) -> Poly {
        if self.is_zero() || o.is_zero() {
            return Poly::zero();
        }
        let mut c = vec![0.0; self.c.len() + o.c.len() - 1];
        for (i, a) in self.c.iter().enumerate() {
            for (j, b) in o.c.iter().enumerate() {
                c[i + j] += a * b;
            }
        }
        Poly::new(c)
    }
}

impl Neg for &Poly {
    type Output = Poly;
    fn neg(self) -> Poly {
        self.scale(-1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_and_evaluation() {
        let p = Poly::new(vec![1.0, 2.0, 3.0]); // 1 + 2s + 3s²
        let q = Poly::new(vec![-1.0, 1.0]); // s − 1
        assert_eq!((&p * &q).coeffs(), &[-1.0, -1.0, -1.0, 3.0]);
        assert_eq!((&p + &q).coeffs(), &[0.0, 3.0, 3.0]);
        assert_eq!(p.eval(2.0), 17.0);
        let z = p.eval_c(C64::new(0.0, 1.0));
        assert_eq!((z.re, z.im), (-2.0, 2.0));
        assert_eq!(p.derivative().coeffs(), &[2.0, 6.0]);
        assert_eq!(p.neg_s().coeffs(), &[1.0, -2.0, 3.0]);
        let (e, o) = p.even_odd();
        assert_eq!(
            (e.coeffs(), o.coeffs()),
            (&[1.0, 0.0, 3.0][..], &[0.0, 2.0][..])
        );
        assert_eq!(Poly::zero().degree(), None);
        assert_eq!((&p - &p).degree(), None);
    }

    #[test]
    fn division_has_the_right_remainder() {
        let p = Poly::new(vec![-4.0, 0.0, -2.0, 1.0]); // s³ − 2s² − 4
        let d = Poly::new(vec![-3.0, 1.0]); // s − 3
        let (q, r) = p.div_rem(&d);
        assert_eq!(q.coeffs(), &[3.0, 1.0, 1.0]);
        assert_eq!(r.coeffs(), &[5.0]);
        let (q, r) = d.div_rem(&p);
        assert!(q.is_zero());
        assert_eq!(r, d);
    }
}
