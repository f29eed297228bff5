//! Interval arithmetic over checked expressions: model expressions whose
//! parameters and design variables range over intervals → an interval that
//! encloses every value the expression can take, and whether it can be NaN
//! or infinite somewhere.
//!
//! Invariant: for every assignment of the variables inside their intervals,
//! the expression's `f64` value `v` satisfies `lo <= v <= hi` or, when it is
//! NaN or infinite, `maybe_non_finite` is set. The enclosure is conservative
//! (rounding is not directed, so bounds are those of `f64` arithmetic on the
//! end points; the checks built on it compare with 0, where that is exact
//! enough for element values).

use crate::model::{ArithOp, Expr, ExprKind, Func, Var};

/// A closed interval `[lo, hi]` of reals, plus whether the value may be NaN
/// or ±∞ for some point of the box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    pub lo: f64,
    pub hi: f64,
    pub maybe_non_finite: bool,
}

impl Interval {
    /// The single value `v` (NaN or infinite values are flagged).
    pub fn point(v: f64) -> Interval {
        if v.is_finite() {
            Interval {
                lo: v,
                hi: v,
                maybe_non_finite: false,
            }
        } else {
            Interval::everything(true)
        }
    }

    /// `[lo, hi]`.
    pub fn new(lo: f64, hi: f64) -> Interval {
        if lo.is_nan() || hi.is_nan() {
            return Interval::everything(true);
        }
        Interval {
            lo: lo.min(hi),
            hi: lo.max(hi),
            maybe_non_finite: !(lo.is_finite() && hi.is_finite()),
        }
    }

    /// Every real number (a value nothing is known about).
    pub fn everything(maybe_non_finite: bool) -> Interval {
        Interval {
            lo: f64::NEG_INFINITY,
            hi: f64::INFINITY,
            maybe_non_finite,
        }
    }

    /// Whether the interval is one finite number.
    pub fn is_point(&self) -> bool {
        self.lo == self.hi && !self.maybe_non_finite
    }

    fn flag(mut self, f: bool) -> Interval {
        self.maybe_non_finite |= f;
        self
    }

    fn contains_zero(&self) -> bool {
        self.lo <= 0.0 && self.hi >= 0.0
    }

    fn hull(values: &[f64], flag: bool) -> Interval {
        if values.iter().any(|v| v.is_nan()) {
            return Interval::everything(true);
        }
        let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Interval::new(lo, hi).flag(flag)
    }

    fn add(self, o: Interval) -> Interval {
        Interval::new(self.lo + o.lo, self.hi + o.hi)
            .flag(self.maybe_non_finite | o.maybe_non_finite)
    }

    fn neg(self) -> Interval {
        Interval {
            lo: -self.hi,
            hi: -self.lo,
            maybe_non_finite: self.maybe_non_finite,
        }
    }

    fn mul(self, o: Interval) -> Interval {
        let f = self.maybe_non_finite | o.maybe_non_finite;
        // 0 × ∞ is NaN: the end-point products of unbounded intervals are unsafe.
        let ends = [
            self.lo * o.lo,
            self.lo * o.hi,
            self.hi * o.lo,
            self.hi * o.hi,
        ];
        if ends.iter().any(|v| v.is_nan()) {
            return Interval::everything(true);
        }
        Interval::hull(&ends, f)
    }

    fn div(self, o: Interval) -> Interval {
        if o.contains_zero() {
            return Interval::everything(true);
        }
        self.mul(Interval::new(1.0 / o.hi, 1.0 / o.lo).flag(o.maybe_non_finite))
    }

    /// `self ^ e` for a constant exponent; anything else is unknown.
    fn pow(self, e: Interval) -> Interval {
        if !e.is_point() {
            return if self.lo > 0.0 {
                let ends = [
                    self.lo.powf(e.lo),
                    self.lo.powf(e.hi),
                    self.hi.powf(e.lo),
                    self.hi.powf(e.hi),
                ];
                // x^y is monotone in each argument for x > 0 and x ≥ 1 or ≤ 1;
                // the hull with 1 covers the interior extremum.
                Interval::hull(&[ends[0], ends[1], ends[2], ends[3], 1.0], false)
                    .flag(self.maybe_non_finite | e.maybe_non_finite)
            } else {
                Interval::everything(true)
            };
        }
        let n = e.lo;
        let integer = n.fract() == 0.0;
        if !integer && self.lo < 0.0 {
            return Interval::everything(true);
        }
        if n < 0.0 && self.contains_zero() {
            return Interval::everything(true);
        }
        let (a, b) = (self.lo.powf(n), self.hi.powf(n));
        let even = integer && (n / 2.0).fract() == 0.0;
        if even && self.contains_zero() && n > 0.0 {
            Interval::hull(&[0.0, a, b], self.maybe_non_finite)
        } else {
            Interval::hull(&[a, b], self.maybe_non_finite)
        }
    }

    fn call(self, f: Func, other: Interval) -> Interval {
        let flag = self.maybe_non_finite;
        match f {
            Func::Exp => Interval::new(self.lo.exp(), self.hi.exp()).flag(flag),
            Func::Ln | Func::Log10 if self.lo <= 0.0 => Interval::everything(true),
            Func::Ln => Interval::new(self.lo.ln(), self.hi.ln()).flag(flag),
            Func::Log10 => Interval::new(self.lo.log10(), self.hi.log10()).flag(flag),
            Func::Sqrt if self.lo < 0.0 => Interval::new(0.0, self.hi.max(0.0).sqrt()).flag(true),
            Func::Sqrt => Interval::new(self.lo.sqrt(), self.hi.sqrt()).flag(flag),
            Func::Sin | Func::Cos if self.is_point() => Interval::point(f.apply(self.lo, 0.0)),
            Func::Sin | Func::Cos => Interval::new(-1.0, 1.0).flag(flag),
            Func::Tan if self.is_point() => Interval::point(self.lo.tan()),
            Func::Tan => Interval::everything(true),
            Func::Abs if self.contains_zero() => {
                Interval::new(0.0, self.lo.abs().max(self.hi.abs())).flag(flag)
            }
            Func::Abs => Interval::new(self.lo.abs(), self.hi.abs()).flag(flag),
            Func::Min => Interval::new(self.lo.min(other.lo), self.hi.min(other.hi))
                .flag(flag | other.maybe_non_finite),
            Func::Max => Interval::new(self.lo.max(other.lo), self.hi.max(other.hi))
                .flag(flag | other.maybe_non_finite),
        }
    }
}

/// The intervals of the variables an expression may use.
pub trait IntervalEnv {
    /// The i-th parameter of the enclosing network or target.
    fn param(&self, index: usize) -> Interval;
    /// A context variable (a design variable of the enclosing study).
    fn var(&self, var: &Var) -> Interval;
}

/// An enclosure of every value `e` takes over `env`.
pub fn eval(e: &Expr, env: &dyn IntervalEnv) -> Interval {
    match &e.kind {
        ExprKind::Number(v) => Interval::point(*v),
        ExprKind::Param(i) => env.param(*i),
        ExprKind::Var(v) => env.var(v),
        ExprKind::Neg(a) => eval(a, env).neg(),
        ExprKind::Chain(first, rest) => {
            let mut acc = eval(first, env);
            for (op, x) in rest {
                let b = eval(x, env);
                acc = match op {
                    ArithOp::Add => acc.add(b),
                    ArithOp::Sub => acc.add(b.neg()),
                    ArithOp::Mul => acc.mul(b),
                    ArithOp::Div => acc.div(b),
                };
            }
            acc
        }
        ExprKind::Pow(a, b) => eval(a, env).pow(eval(b, env)),
        ExprKind::Call(f, args) => {
            let a = args
                .first()
                .map_or(Interval::everything(true), |x| eval(x, env));
            let b = args.get(1).map_or(Interval::point(0.0), |x| eval(x, env));
            a.call(*f, b)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::source::Span;

    struct Box2([Interval; 2]);
    impl IntervalEnv for Box2 {
        fn param(&self, i: usize) -> Interval {
            self.0[i]
        }
        fn var(&self, _: &Var) -> Interval {
            Interval::everything(true)
        }
    }

    fn p(i: usize) -> Expr {
        Expr {
            kind: ExprKind::Param(i),
            dim: None,
            span: Span::DETACHED,
        }
    }

    fn bin(op: ArithOp, a: Expr, b: Expr) -> Expr {
        Expr {
            kind: ExprKind::Chain(Box::new(a), vec![(op, b)]),
            dim: None,
            span: Span::DETACHED,
        }
    }

    #[test]
    fn difference_of_boxes_spans_both_signs() {
        let env = Box2([Interval::new(1.0, 3.0), Interval::new(2.0, 5.0)]);
        let d = eval(&bin(ArithOp::Sub, p(0), p(1)), &env);
        assert_eq!((d.lo, d.hi, d.maybe_non_finite), (-4.0, 1.0, false));
    }

    #[test]
    fn division_by_an_interval_holding_zero_is_unknown() {
        let env = Box2([Interval::new(1.0, 3.0), Interval::new(-1.0, 5.0)]);
        let d = eval(&bin(ArithOp::Div, p(0), p(1)), &env);
        assert!(d.maybe_non_finite && d.lo == f64::NEG_INFINITY);
    }

    #[test]
    fn products_and_squares_enclose_every_corner() {
        let env = Box2([Interval::new(-2.0, 3.0), Interval::new(-1.0, 4.0)]);
        let m = eval(&bin(ArithOp::Mul, p(0), p(1)), &env);
        assert_eq!((m.lo, m.hi), (-8.0, 12.0));
        let sq = Interval::new(-2.0, 3.0).pow(Interval::point(2.0));
        assert_eq!((sq.lo, sq.hi), (0.0, 9.0));
    }

    #[test]
    fn square_root_of_a_negative_range_may_be_nan() {
        let r = Interval::new(-2.0, 4.0).call(Func::Sqrt, Interval::point(0.0));
        assert!(r.maybe_non_finite);
        assert_eq!(r.hi, 2.0);
        assert!(Interval::point(f64::NAN).maybe_non_finite);
    }
}
