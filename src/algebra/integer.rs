//! Integer polynomials for the exact decisions: primitive pseudo-remainder
//! sequences keep coefficients small where rational Euclid grows them, so
//! gcd, square-free factorisation and Sturm counts run in milliseconds.
//! Results are defined up to a positive constant factor.

use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, Signed, Zero};

/// An integer polynomial, ascending; no trailing zeros.
#[derive(Debug, Clone, PartialEq)]
pub struct IPoly(pub Vec<BigInt>);

impl IPoly {
    /// Trims trailing zeros.
    pub fn new(mut c: Vec<BigInt>) -> IPoly {
        while c.last().is_some_and(Zero::is_zero) {
            c.pop();
        }
        IPoly(c)
    }

    pub fn is_zero(&self) -> bool {
        self.0.is_empty()
    }

    pub fn degree(&self) -> Option<usize> {
        self.0.len().checked_sub(1)
    }

    fn lead(&self) -> BigInt {
        self.0.last().cloned().unwrap_or_else(BigInt::zero)
    }

    /// Divides by the (positive) gcd of the coefficients.
    pub fn primitive(&self) -> IPoly {
        let g = self.0.iter().fold(BigInt::zero(), |g, c| g.gcd(c));
        if g.is_zero() || g.is_one() {
            return self.clone();
        }
        IPoly(self.0.iter().map(|c| c / &g).collect())
    }

    pub fn derivative(&self) -> IPoly {
        IPoly::new(
            self.0
                .iter()
                .enumerate()
                .skip(1)
                .map(|(i, c)| c * BigInt::from(i))
                .collect(),
        )
    }

    /// Pseudo-division by `b` with a positive scale |lc(b)|^k: (quotient, remainder).
    pub fn pdiv(&self, b: &IPoly) -> (IPoly, IPoly) {
        let Some(db) = b.degree() else {
            return (IPoly(Vec::new()), self.clone());
        };
        let lb = b.lead();
        let scale = lb.abs();
        let mut r = self.0.clone();
        if r.len() <= db {
            return (IPoly(Vec::new()), self.clone());
        }
        let mut q = vec![BigInt::zero(); r.len() - db];
        for i in (0..q.len()).rev() {
            // Make r[i + db] divisible by lb: scale everything by |lb|.
            for x in r.iter_mut() {
                *x *= &scale;
            }
            for x in q.iter_mut() {
                *x *= &scale;
            }
            let f = &r[i + db] / &lb;
            for (j, bj) in b.0.iter().enumerate() {
                r[i + j] -= &f * bj;
            }
            q[i] = f;
        }
        r.truncate(db);
        (IPoly::new(q), IPoly::new(r))
    }

    /// The primitive greatest common divisor.
    pub fn gcd(&self, o: &IPoly) -> IPoly {
        let (mut a, mut b) = (self.primitive(), o.primitive());
        while !b.is_zero() {
            let (_, r) = a.pdiv(&b);
            a = b;
            b = r.primitive();
        }
        a.primitive()
    }

    /// `self / d` exactly, for a primitive `d` that divides `self` (Gauss's
    /// lemma makes the quotient integral); `None` if it does not divide.
    pub fn div_exact(&self, d: &IPoly) -> Option<IPoly> {
        let db = d.degree()?;
        let lb = d.lead();
        let mut r = self.0.clone();
        if r.len() <= db {
            return if self.is_zero() {
                Some(IPoly(Vec::new()))
            } else {
                None
            };
        }
        let mut q = vec![BigInt::zero(); r.len() - db];
        for i in (0..q.len()).rev() {
            let (f, rem) = r[i + db].div_rem(&lb);
            if !rem.is_zero() {
                return None;
            }
            for (j, dj) in d.0.iter().enumerate() {
                r[i + j] -= &f * dj;
            }
            q[i] = f;
        }
        r.iter().all(Zero::is_zero).then(|| IPoly::new(q))
    }

    fn sub(&self, o: &IPoly) -> IPoly {
        let n = self.0.len().max(o.0.len());
        let z = BigInt::zero();
        IPoly::new(
            (0..n)
                .map(|i| self.0.get(i).unwrap_or(&z) - o.0.get(i).unwrap_or(&z))
                .collect(),
        )
    }

    fn scale(&self, k: &BigInt) -> IPoly {
        IPoly::new(self.0.iter().map(|c| c * k).collect())
    }

    /// Yun's square-free factorisation: `f_1, f_2, …` with self ∝ ∏ f_i^i
    /// (each primitive). `None` only if an exact division fails, which
    /// cannot happen for a consistent input.
    pub fn square_free(&self) -> Option<Vec<IPoly>> {
        let mut out = Vec::new();
        if self.degree().is_none_or(|d| d == 0) {
            return Some(out);
        }
        let f = self.primitive();
        let d = f.derivative();
        let a0 = f.gcd(&d);
        let mut b = f.div_exact(&a0)?;
        let mut c = d.div_exact(&a0)?;
        let mut dd = c.sub(&b.derivative());
        loop {
            let a = b.gcd(&dd);
            out.push(a.clone());
            b = b.div_exact(&a)?;
            if b.degree().is_none_or(|x| x == 0) {
                break;
            }
            c = dd.div_exact(&a)?;
            dd = c.sub(&b.derivative());
        }
        Some(out)
    }

    /// Distinct real roots in (0, ∞), by a Sturm sequence.
    pub fn count_positive_roots(&self) -> usize {
        let Some(first) = self.0.iter().position(|x| !x.is_zero()) else {
            return 0;
        };
        let p = IPoly::new(self.0[first..].to_vec()).primitive();
        if p.degree().is_none_or(|d| d == 0) {
            return 0;
        }
        let mut chain = vec![p.clone(), p.derivative().primitive()];
        loop {
            let n = chain.len();
            let (_, r) = chain[n - 2].pdiv(&chain[n - 1]);
            if r.is_zero() {
                break;
            }
            chain.push(r.primitive().scale(&BigInt::from(-1)));
        }
        let sign = |x: &BigInt| {
            if x.is_zero() {
                0
            } else if x.is_positive() {
                1
            } else {
                -1
            }
        };
        let at_zero = variations(chain.iter().map(|s| s.0.first().map(sign).unwrap_or(0)));
        let at_inf = variations(chain.iter().map(|s| sign(&s.lead())));
        at_zero.saturating_sub(at_inf)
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
