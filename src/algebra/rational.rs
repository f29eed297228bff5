//! Rational functions `N(s)/D(s)` with real coefficients.

use super::near_pairs::cancel_pairs;
use super::{backward_error, cluster_roots, pair_distance, roots, roots_bounded, Poly, Root, C64};

/// `num / den`; `den` is never the zero polynomial.
#[derive(Debug, Clone, PartialEq)]
pub struct Rational {
    pub num: Poly,
    pub den: Poly,
}

/// A partial-fraction expansion: polynomial part plus, for each distinct
/// pole `p` of multiplicity `m`, coefficients `r_1 … r_m` of `r_k/(s − p)^k`.
#[derive(Debug, Clone, PartialEq)]
pub struct PartialFractions {
    pub polynomial: Poly,
    pub terms: Vec<(C64, Vec<C64>)>,
}

/// Relative tolerance under which a zero and a pole are taken to coincide and
/// cancel, and under which roots are grouped as repeated.
pub const CANCEL_TOL: f64 = 1e-8;

/// The relative coefficient change under which a zero of one polynomial is
/// taken as a root of the other in [`Rational::cancel`]: about 5 000 units
/// of rounding, what the expansion of a network's admittance accumulates.
pub const CANCEL_BACKWARD: f64 = 1e-12;

/// The farthest apart (relative) a zero and a pole whose inclusion disks
/// meet may be and still be cancelled by [`Rational::cancel`]: a disk that
/// rounding has blown up (or an unbounded one) must not swallow a distinct
/// root. The same as the display tolerance
/// ([`super::DISPLAY_CANCEL_TOL`]): the widest split measured, Syn1's
/// fourfold factor in its Bott–Duffin realisation, spans 2.5e-4.
pub const CANCEL_DISK_CAP: f64 = 1e-3;

impl Rational {
    /// `num/den`. Panics if `den` is zero (a programmer error).
    #[track_caller]
    pub fn new(num: Poly, den: Poly) -> Rational {
        assert!(!den.is_zero(), "rational function with zero denominator");
        Rational { num, den }
    }

    /// A polynomial as a rational function.
    pub fn poly(p: Poly) -> Rational {
        Rational::new(p, Poly::constant(1.0))
    }

    /// A constant.
    pub fn constant(v: f64) -> Rational {
        Rational::poly(Poly::constant(v))
    }

    /// Whether the function is identically zero.
    pub fn is_zero(&self) -> bool {
        self.num.is_zero()
    }

    /// Sum.
    pub fn add(&self, o: &Rational) -> Rational {
        if self.den == o.den {
            return Rational::new(&self.num + &o.num, self.den.clone()).reduce_s();
        }
        Rational::new(
            &(&self.num * &o.den) + &(&o.num * &self.den),
            &self.den * &o.den,
        )
        .reduce_s()
    }

    /// Difference.
    pub fn sub(&self, o: &Rational) -> Rational {
        self.add(&o.neg())
    }

    /// Negation.
    pub fn neg(&self) -> Rational {
        Rational::new(-&self.num, self.den.clone())
    }

    /// Product.
    pub fn mul(&self, o: &Rational) -> Rational {
        Rational::new(&self.num * &o.num, &self.den * &o.den).reduce_s()
    }

    /// Reciprocal; `None` for the zero function.
    pub fn inv(&self) -> Option<Rational> {
        (!self.num.is_zero()).then(|| Rational::new(self.den.clone(), self.num.clone()))
    }

    /// Quotient; `None` when dividing by zero.
    pub fn div(&self, o: &Rational) -> Option<Rational> {
        Some(self.mul(&o.inv()?))
    }

    /// Integer power; `None` for a negative power of zero.
    pub fn powi(&self, n: i32) -> Option<Rational> {
        let base = if n < 0 { self.inv()? } else { self.clone() };
        let k = n.unsigned_abs();
        Some(Rational::new(base.num.powi(k), base.den.powi(k)))
    }

    /// Cancels the common power of `s` (exact).
    pub fn reduce_s(self) -> Rational {
        let (Some(a), Some(b)) = (self.num.valuation(), self.den.valuation()) else {
            return self;
        };
        let k = a.min(b);
        if k == 0 {
            return self;
        }
        Rational::new(self.num.shift_down(k), self.den.shift_down(k))
    }

    /// Scales so that the denominator's leading coefficient is 1.
    pub fn monic(&self) -> Rational {
        let l = self.den.leading();
        Rational::new(self.num.scale(1.0 / l), self.den.scale(1.0 / l))
    }

    /// Value at a complex point.
    pub fn eval_c(&self, z: C64) -> C64 {
        self.num.eval_c(z) / self.den.eval_c(z)
    }

    /// Value at `s = jω`.
    pub fn eval_jw(&self, omega: f64) -> C64 {
        self.eval_c(C64::new(0.0, omega))
    }

    /// Poles (roots of the denominator), with multiplicity.
    pub fn poles(&self) -> Vec<C64> {
        roots(&self.den)
    }

    /// Zeros (roots of the numerator), with multiplicity.
    pub fn zeros(&self) -> Vec<C64> {
        roots(&self.num)
    }

    /// deg N − deg D (0 for the zero function).
    pub fn degree_difference(&self) -> i64 {
        match (self.num.degree(), self.den.degree()) {
            (Some(n), Some(d)) => n as i64 - d as i64,
            _ => 0,
        }
    }

    /// The function with its common factors removed. A zero and a pole are
    /// one factor split by rounding when
    /// - they coincide within `CANCEL_TOL` (relative);
    /// - or their inclusion disks ([`roots_bounded`]) meet and they are within
    ///   `CANCEL_DISK_CAP` (relative): the coefficients cannot tell them
    ///   apart (an m-fold factor is split by ~ε^{1/m}, 3e-4 for a fourfold
    ///   one, and its disks cover the split);
    /// - or each is a root of the other polynomial after a relative change
    ///   of its coefficients below `CANCEL_BACKWARD`.
    ///
    /// The pairs are matched in the plane of the roots and the function is
    /// rebuilt from the roots that remain, a root left in a split cluster
    /// placed at the cluster's best-bounded member, as
    /// [`super::cancel_near_pairs`] does for display.
    /// The polynomials are never deflated: deflating by a split root
    /// corrupted the rest of a degree-19 Bott–Duffin admittance into
    /// right-half-plane poles. Returned unchanged (but for common powers of
    /// s) when no pair matches.
    pub fn cancel(&self) -> Rational {
        let r = self.clone().reduce_s();
        let zeros = roots_bounded(&r.num);
        let poles = roots_bounded(&r.den);
        let link = |a: &Root, b: &Root| {
            let d = pair_distance(a.z, b.z);
            d <= CANCEL_TOL || (d <= CANCEL_DISK_CAP && (a.z - b.z).norm() <= a.bound + b.bound)
        };
        let near = |p: &Root, z: &Root| {
            link(p, z)
                || (backward_error(&r.num, p.z) <= CANCEL_BACKWARD
                    && backward_error(&r.den, z.z) <= CANCEL_BACKWARD)
        };
        cancel_pairs(&r, &poles, &zeros, &near, &link).q
    }

    /// The partial-fraction expansion; repeated poles are those within
    /// `CANCEL_TOL` of each other.
    pub fn partial_fractions(&self) -> PartialFractions {
        let (q, rem) = self.num.div_rem(&self.den);
        let lead = self.den.leading();
        let clusters = cluster_roots(&self.poles(), 1e-6);
        let mut terms = Vec::new();
        for (i, (p, m)) in clusters.iter().enumerate() {
            // G(s) = rem(s) / (lead ∏_{other} (s − p_j)^{m_j}); r_{m−k} = G^{(k)}(p)/k!.
            let g = |z: C64| {
                let mut d = C64::new(lead, 0.0);
                for (j, (pj, mj)) in clusters.iter().enumerate() {
                    if j != i {
                        d *= (z - pj).powi(*mj as i32);
                    }
                }
                rem.eval_c(z) / d
            };
            let coeffs = taylor(&g, *p, *m);
            // coeffs[k] is the k-th Taylor coefficient; the term 1/(s−p)^{m−k}.
            let mut r = vec![C64::new(0.0, 0.0); *m];
            for (k, c) in coeffs.into_iter().enumerate() {
                r[*m - 1 - k] = c;
            }
            terms.push((*p, r));
        }
        PartialFractions {
            polynomial: q,
            terms,
        }
    }
}

/// The first `n` Taylor coefficients of `g` at `p`, from samples on a small
/// circle (a discrete Cauchy integral).
fn taylor(g: &dyn Fn(C64) -> C64, p: C64, n: usize) -> Vec<C64> {
    if n == 1 {
        return vec![g(p)];
    }
    let radius = 1e-3 * p.norm().max(1.0);
    let m = 64;
    (0..n)
        .map(|k| {
            let mut acc = C64::new(0.0, 0.0);
            for j in 0..m {
                let t = 2.0 * std::f64::consts::PI * j as f64 / m as f64;
                let w = C64::from_polar(1.0, t);
                acc += g(p + w * radius) * w.powi(-(k as i32));
            }
            acc / (m as f64 * radius.powi(k as i32))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: C64, b: C64, tol: f64) -> bool {
        (a - b).norm() <= tol * b.norm().max(1.0)
    }

    #[test]
    fn parallel_spring_damper() {
        let spring = Rational::new(Poly::constant(2.0), Poly::s());
        let damper = Rational::constant(3.0);
        let q = spring.add(&damper);
        assert_eq!(q.num.coeffs(), &[2.0, 3.0]);
        assert_eq!(q.den.coeffs(), &[0.0, 1.0]);
    }

    #[test]
    fn mechanical_reference_vector() {
        // (k = 2 ∥ c = 3) in series with b = 5: Q = (3s² + 2s)/(s² + 0.6 s + 0.4)
        // (tests/reference/synthesis-notes.md §8).
        let par = Rational::new(Poly::constant(2.0), Poly::s()).add(&Rational::constant(3.0));
        let inerter = Rational::poly(Poly::monomial(5.0, 1));
        let q = par
            .inv()
            .and_then(|a| inerter.inv().map(|b| a.add(&b)))
            .and_then(|z| z.inv())
            .expect("nonzero");
        for (w, want) in [
            (0.1, C64::new(0.0019268, 0.51252)),
            (1.0, C64::new(4.16667, 0.83333)),
            (10.0, C64::new(3.01321, -0.019285)),
        ] {
            assert!(close(q.eval_jw(w), want, 2e-5), "{w}: {}", q.eval_jw(w));
        }
    }

    #[test]
    fn cancellation_and_partial_fractions() {
        // (s + 1)(s + 3) / ((s + 1)(s + 2) s)
        let n = &Poly::new(vec![1.0, 1.0]) * &Poly::new(vec![3.0, 1.0]);
        let d = &(&Poly::new(vec![1.0, 1.0]) * &Poly::new(vec![2.0, 1.0])) * &Poly::s();
        let q = Rational::new(n, d).cancel();
        assert_eq!(q.den.degree(), Some(2));
        let pf = q.partial_fractions();
        assert!(pf.polynomial.is_zero());
        for (p, r) in &pf.terms {
            let want = if p.re.abs() < 1e-9 { 1.5 } else { -0.5 }; // 3/2 at 0, −1/2 at −2
            assert!(close(r[0], C64::new(want, 0.0), 1e-9), "{p}: {:?}", r);
        }
        // Double pole: 1/(s + 1)² + 2/(s + 1).
        let q = Rational::new(Poly::new(vec![3.0, 2.0]), Poly::new(vec![1.0, 2.0, 1.0]));
        let pf = q.partial_fractions();
        assert_eq!(pf.terms.len(), 1);
        let r = &pf.terms[0].1;
        assert!(
            close(r[0], C64::new(2.0, 0.0), 1e-6) && close(r[1], C64::new(1.0, 0.0), 1e-6),
            "{r:?}"
        );
    }

    fn product(factors: &[Poly]) -> Poly {
        factors.iter().fold(Poly::constant(1.0), |acc, f| &acc * f)
    }

    fn real_roots(p: &Poly) -> Vec<f64> {
        let mut r: Vec<f64> = roots(p).iter().map(|z| z.re).collect();
        r.sort_by(f64::total_cmp);
        r
    }

    #[test]
    fn multiple_factors_split_by_rounding_cancel() {
        // (s + 1)³(s + 2) / ((s + 1)⁴ (s + 7)): the fourfold pole is split by
        // rounding to ~ε^{1/4} and is still one factor; what remains is
        // (s + 2)/((s + 1)(s + 7)) with its roots where they were.
        let f = |a: f64| Poly::new(vec![a, 1.0]);
        let num = product(&[f(1.0), f(1.0), f(1.0), f(2.0)]).scale(3.0);
        let den = product(&[f(1.0), f(1.0), f(1.0), f(1.0), f(7.0)]);
        let q = Rational::new(num, den.clone()).cancel();
        assert_eq!((q.num.degree(), q.den.degree()), (Some(1), Some(2)));
        assert!((real_roots(&q.num)[0] + 2.0).abs() < 1e-9);
        let poles = real_roots(&q.den);
        // The pole left of the cluster is as accurate as the split allows
        // (ε^{1/4} ≈ 1.2e-4; measured 4.6e-6).
        assert!(
            (poles[0] + 7.0).abs() < 1e-9 && (poles[1] + 1.0).abs() < 1e-4,
            "{poles:?}"
        );
        let g = Rational::new(Poly::new(vec![2.0, 1.0]).scale(3.0), &f(1.0) * &f(7.0));
        for w in [0.1, 1.0, 10.0] {
            assert!(close(q.eval_jw(w), g.eval_jw(w), 1e-4), "{w}");
        }
    }

    #[test]
    fn distinct_close_roots_stay() {
        // A zero 1e-4 (relative) from a simple, well-conditioned pole is a
        // distinct root: its inclusion disk does not reach the pole.
        let num = Poly::new(vec![2.0002, 1.0]);
        let den = &Poly::new(vec![2.0, 1.0]) * &Poly::new(vec![3.0, 1.0]);
        let q = Rational::new(num, den).cancel();
        assert_eq!((q.num.degree(), q.den.degree()), (Some(1), Some(2)));
    }

    #[test]
    fn a_near_pair_of_distinct_roots_is_cancelled_without_moving_the_rest() {
        // L7 at a pattern-search point: ka/s + b1 s + k1 c1/(c1 s + k1) with
        // c1 tiny, so the zero near −k1/c1 sits 6e-9 (relative) from the
        // pole. Deflating by the pole (the old `cancel`) left the remainder
        // N(−k1/c1) in the quotient: a spring ka + k1 where there is ka and a
        // 1.4 N·s/m damper. Cancelled, the function is unchanged at landing
        // frequencies.
        let (k1, c1, b1, ka) = (
            161620.36891407607,
            1.400361732589525,
            1922.785957984599,
            633610.0,
        );
        let q = Rational::new(Poly::constant(ka), Poly::s())
            .add(&Rational::poly(Poly::new(vec![0.0, b1])))
            .add(&Rational::new(
                Poly::constant(k1 * c1),
                Poly::new(vec![k1, c1]),
            ));
        let reduced = q.cancel();
        assert_eq!(reduced.den.degree(), Some(1), "{reduced:?}");
        for w in [0.1, 1.0, 10.0, 100.0, 1000.0] {
            assert!(
                close(reduced.eval_jw(w), q.eval_jw(w), 1e-6),
                "{w}: {} against {}",
                reduced.eval_jw(w),
                q.eval_jw(w)
            );
        }
    }
}
