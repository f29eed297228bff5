//! Exact polynomials over the rationals. Every finite `f64` is a dyadic
//! rational, so a verdict computed here is exact for the coefficients given:
//! gcd, square-free factorisation (Yun), Sturm sequences and the Routh test.

use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};

use super::Poly;

/// A polynomial with rational coefficients, ascending; no trailing zeros.
#[derive(Debug, Clone, PartialEq)]
pub struct QPoly {
    c: Vec<BigRational>,
}

fn q(v: i64) -> BigRational {
    BigRational::from_integer(BigInt::from(v))
}

impl QPoly {
    /// From coefficients (trimmed).
    pub fn new(mut c: Vec<BigRational>) -> QPoly {
        while c.last().is_some_and(Zero::is_zero) {
            c.pop();
        }
        QPoly { c }
    }

    /// The exact value of a float polynomial; `None` if a coefficient is not finite.
    pub fn from_poly(p: &Poly) -> Option<QPoly> {
        let c: Option<Vec<BigRational>> = p
            .coeffs()
            .iter()
            .map(|x| BigRational::from_float(*x))
            .collect();
        Some(QPoly::new(c?))
    }

    /// The nearest float polynomial.
    pub fn to_poly(&self) -> Poly {
        Poly::new(
            self.c
                .iter()
                .map(|x| x.to_f64().unwrap_or(f64::NAN))
                .collect(),
        )
    }

    /// Ascending coefficients.
    pub fn coeffs(&self) -> &[BigRational] {
        &self.c
    }

    /// Whether the polynomial is zero.
    pub fn is_zero(&self) -> bool {
        self.c.is_empty()
    }

    /// The degree (`None` for zero).
    pub fn degree(&self) -> Option<usize> {
        self.c.len().checked_sub(1)
    }

    fn lead(&self) -> BigRational {
        self.c.last().cloned().unwrap_or_else(BigRational::zero)
    }

    /// Sum.
    pub fn add(&self, o: &QPoly) -> QPoly {
        let n = self.c.len().max(o.c.len());
        QPoly::new(
            (0..n)
                .map(|i| {
                    self.c.get(i).cloned().unwrap_or_else(BigRational::zero)
                        + o.c.get(i).cloned().unwrap_or_else(BigRational::zero)
                })
                .collect(),
        )
    }

    /// Product.
    pub fn mul(&self, o: &QPoly) -> QPoly {
        if self.is_zero() || o.is_zero() {
            return QPoly::new(Vec::new());
        }
        let mut c = vec![BigRational::zero(); self.c.len() + o.c.len() - 1];
        for (i, a) in self.c.iter().enumerate() {
            for (j, b) in o.c.iter().enumerate() {
                c[i + j] += a * b;
            }
        }
        QPoly::new(c)
    }

    /// Multiplies by a rational constant.
    pub fn scale(&self, k: &BigRational) -> QPoly {
        QPoly::new(self.c.iter().map(|x| x * k).collect())
    }

    /// `p(−s)`.
    pub fn neg_s(&self) -> QPoly {
        QPoly::new(
            self.c
                .iter()
                .enumerate()
                .map(|(i, a)| if i % 2 == 1 { -a } else { a.clone() })
                .collect(),
        )
    }

    /// The derivative.
    pub fn derivative(&self) -> QPoly {
        QPoly::new(
            self.c
                .iter()
                .enumerate()
                .skip(1)
                .map(|(i, a)| a * q(i as i64))
                .collect(),
        )
    }

    /// Quotient and remainder; `None` when dividing by zero.
    pub fn div_rem(&self, d: &QPoly) -> Option<(QPoly, QPoly)> {
        let dn = d.degree()?;
        let lead = d.lead();
        let mut r = self.c.clone();
        if r.len() <= dn {
            return Some((QPoly::new(Vec::new()), self.clone()));
        }
        let mut quo = vec![BigRational::zero(); r.len() - dn];
        for i in (0..quo.len()).rev() {
            let f = &r[i + dn] / &lead;
            for (j, dj) in d.c.iter().enumerate() {
                let t = &f * dj;
                r[i + j] -= t;
            }
            quo[i] = f;
        }
        r.truncate(dn);
        Some((QPoly::new(quo), QPoly::new(r)))
    }

    /// Scales to leading coefficient 1 (zero stays zero).
    pub fn monic(&self) -> QPoly {
        if self.is_zero() {
            return self.clone();
        }
        let l = self.lead().recip();
        self.scale(&l)
    }

    /// The polynomial times the lcm of its denominators: integer coefficients.
    fn to_integer(&self) -> super::integer::IPoly {
        let l = self.c.iter().fold(BigInt::from(1), |l, x| {
            num_integer::Integer::lcm(&l, x.denom())
        });
        super::integer::IPoly::new(
            self.c
                .iter()
                .map(|x| (x * BigRational::from_integer(l.clone())).to_integer())
                .collect(),
        )
    }

    fn from_integer(p: &super::integer::IPoly) -> QPoly {
        QPoly::new(
            p.0.iter()
                .map(|x| BigRational::from_integer(x.clone()))
                .collect(),
        )
    }

    /// The monic greatest common divisor (primitive integer remainder sequence).
    pub fn gcd(&self, o: &QPoly) -> QPoly {
        if self.is_zero() || o.is_zero() {
            return self.gcd_rational(o);
        }
        QPoly::from_integer(&self.to_integer().gcd(&o.to_integer())).monic()
    }

    /// The monic gcd by Euclid over the rationals (slow; for the zero cases).
    fn gcd_rational(&self, o: &QPoly) -> QPoly {
        let (mut a, mut b) = (self.clone(), o.clone());
        while !b.is_zero() {
            let r = match a.div_rem(&b) {
                Some((_, r)) => r,
                None => break,
            };
            // Monic remainders keep the rationals from growing without bound.
            a = b;
            b = r.monic();
        }
        a.monic()
    }

    /// Exact quotient by a divisor (the remainder is dropped; callers divide by factors).
    pub fn div_exact(&self, d: &QPoly) -> QPoly {
        self.div_rem(d)
            .map(|(q, _)| q)
            .unwrap_or_else(|| self.clone())
    }

    /// Square-free factorisation (Yun): `p = c · ∏ f_i^i`; returns `f_1, f_2, …`
    /// (monic, pairwise coprime; some may be 1).
    pub fn square_free(&self) -> Vec<QPoly> {
        if let Some(f) = self.to_integer().square_free() {
            return f.iter().map(|p| QPoly::from_integer(p).monic()).collect();
        }
        self.square_free_rational()
    }

    fn square_free_rational(&self) -> Vec<QPoly> {
        let mut out = Vec::new();
        if self.degree().is_none_or(|d| d == 0) {
            return out;
        }
        let f = self.monic();
        let d = f.derivative();
        let a0 = f.gcd(&d);
        let mut b = f.div_exact(&a0);
        let mut c = d.div_exact(&a0);
        let mut dd = c.add(&b.derivative().scale(&q(-1)));
        loop {
            let a = b.gcd(&dd);
            out.push(a.clone());
            b = b.div_exact(&a);
            if b.degree().is_none_or(|x| x == 0) {
                break;
            }
            c = dd.div_exact(&a);
            dd = c.add(&b.derivative().scale(&q(-1)));
        }
        out
    }

    /// The sign of the value at `x` (−1, 0, 1).
    pub fn sign_at(&self, x: &BigRational) -> i32 {
        let v = self
            .c
            .iter()
            .rev()
            .fold(BigRational::zero(), |acc, a| acc * x + a);
        sign(&v)
    }

    /// The number of distinct real roots in the open interval (0, ∞).
    pub fn count_positive_roots(&self) -> usize {
        self.to_integer().count_positive_roots()
    }

    /// [`QPoly::count_positive_roots`] over the rationals (reference implementation).
    pub fn count_positive_roots_rational(&self) -> usize {
        let Some(first) = self.c.iter().position(|x| !x.is_zero()) else {
            return 0;
        };
        // Roots at 0 are outside the interval: divide them out.
        let p = QPoly::new(self.c[first..].to_vec());
        if p.degree().is_none_or(|d| d == 0) {
            return 0;
        }
        let chain = sturm_chain(&p);
        let at_zero = variations(chain.iter().map(|s| s.c.first().map(sign).unwrap_or(0)));
        let at_inf = variations(chain.iter().map(|s| sign(&s.lead())));
        at_zero.saturating_sub(at_inf)
    }

    /// Whether every root lies in Re s < 0 (Routh array with exact arithmetic;
    /// a zero in the first column means "not strictly Hurwitz").
    pub fn is_strictly_hurwitz(&self) -> bool {
        let Some(n) = self.degree() else { return false };
        if n == 0 {
            return true;
        }
        // Rows of the Routh array from the highest power down.
        let desc: Vec<BigRational> = self.c.iter().rev().cloned().collect();
        let mut r0: Vec<BigRational> = desc.iter().step_by(2).cloned().collect();
        let mut r1: Vec<BigRational> = desc.iter().skip(1).step_by(2).cloned().collect();
        let positive = desc[0].is_positive();
        for _ in 0..n {
            let Some(p) = r1.first().cloned() else {
                return false;
            };
            if p.is_zero()
                || p.is_positive() != positive
                || r0[0].is_zero()
                || r0[0].is_positive() != positive
            {
                return false;
            }
            let mut next = Vec::new();
            for i in 0..r0.len().saturating_sub(1) {
                let a = r0.get(i + 1).cloned().unwrap_or_else(BigRational::zero);
                let b = r1.get(i + 1).cloned().unwrap_or_else(BigRational::zero);
                next.push(a - &r0[0] * &b / &p);
            }
            while next.last().is_some_and(Zero::is_zero) {
                next.pop();
            }
            r0 = r1;
            r1 = next;
            if r1.is_empty() {
                // Only the last row (a constant) remains.
                return r0.len() == 1
                    && !r0[0].is_zero()
                    && r0[0].is_positive() == positive
                    && self.degree_left_ok(n);
            }
        }
        true
    }

    fn degree_left_ok(&self, _n: usize) -> bool {
        true
    }

    /// Whether the coefficients are all one sign (a value is `One` check helper).
    pub fn is_one(&self) -> bool {
        self.c.len() == 1 && self.c[0].is_one()
    }
}

fn sign(x: &BigRational) -> i32 {
    if x.is_zero() {
        0
    } else if x.is_positive() {
        1
    } else {
        -1
    }
}

fn variations(signs: impl Iterator<Item = i32>) -> usize {
    let mut last = 0;
    let mut n = 0;
    for s in signs.filter(|s| *s != 0) {
        if last != 0 && s != last {
            n += 1;
        }
        last = s;
    }
    n
}

fn sturm_chain(p: &QPoly) -> Vec<QPoly> {
    let mut chain = vec![p.clone(), p.derivative()];
    loop {
        let n = chain.len();
        let Some((_, r)) = chain[n - 2].div_rem(&chain[n - 1]) else {
            break;
        };
        if r.is_zero() {
            break;
        }
        // −r scaled by a positive number: signs (all Sturm needs) are kept.
        let lead = r.lead().abs();
        chain.push(r.scale(&(-lead.recip())));
    }
    chain
}

#[cfg(test)]
mod tests {
    use super::*;

    fn qp(c: &[f64]) -> QPoly {
        QPoly::from_poly(&Poly::new(c.to_vec())).expect("finite")
    }

    #[test]
    fn hurwitz() {
        assert!(qp(&[5.0, 2.0, 2.0]).is_strictly_hurwitz()); // 2s² + 2s + 5
        assert!(qp(&[6.0, 11.0, 6.0, 1.0]).is_strictly_hurwitz()); // (s+1)(s+2)(s+3)
        assert!(!qp(&[1.0, 0.0, 1.0]).is_strictly_hurwitz()); // s² + 1
        assert!(!qp(&[-1.0, 1.0]).is_strictly_hurwitz()); // s − 1
        assert!(!qp(&[0.0, 1.0]).is_strictly_hurwitz()); // s
        assert!(!qp(&[6.0, -1.0, 1.0, 1.0]).is_strictly_hurwitz()); // s³ + s² − s + 6
        assert!(qp(&[-3.0, -1.0]).is_strictly_hurwitz()); // −(s + 3)
        assert!(!qp(&[1.0, 1.0, 1.0, 1.0]).is_strictly_hurwitz()); // (s+1)(s²+1)
    }

    #[test]
    fn square_free_and_sturm() {
        // (x − 2)²: one distinct positive root, of even multiplicity.
        let p = qp(&[4.0, -4.0, 1.0]);
        assert_eq!(p.count_positive_roots(), 1);
        let f = p.square_free();
        assert_eq!(f.len(), 2);
        assert!(f[0].is_one());
        assert_eq!(f[1], qp(&[-2.0, 1.0]));
        // x (x − 1)(x − 3)(x + 2)
        let p = qp(&[0.0, 6.0, -5.0, -2.0, 1.0]);
        assert_eq!(p.count_positive_roots(), 2);
        assert_eq!(qp(&[1.0, 0.0, 1.0]).count_positive_roots(), 0);
    }

    #[test]
    fn integer_and_rational_paths_agree() {
        // Products of (x − r)^m for small integer and half-integer r, with and without repeats.
        let mut seed = 7u64;
        let mut rnd = |n: u64| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 33) % n
        };
        for _ in 0..200 {
            let mut p = qp(&[1.0]);
            for _ in 0..1 + rnd(4) {
                let r = rnd(9) as f64 * 0.5 - 2.0;
                let m = 1 + rnd(3) as usize;
                for _ in 0..m {
                    p = p.mul(&qp(&[-r, 1.0]));
                }
            }
            p = p.mul(&qp(&[1.0 + rnd(3) as f64, 0.0, 1.0]));
            assert_eq!(
                p.count_positive_roots(),
                p.count_positive_roots_rational(),
                "{:?}",
                p.to_poly()
            );
            assert_eq!(
                p.square_free(),
                p.square_free_rational(),
                "{:?}",
                p.to_poly()
            );
            let q = p.derivative();
            assert_eq!(p.gcd(&q), p.gcd_rational(&q));
        }
    }
}
