//! From a checked study to a search problem: design variables become a
//! [`Space`], `subject to` chains become linear inequalities (when affine in
//! the design variables and free of metrics, so the poll set can respect
//! them) or scaled nonlinear constraints, and `minimize` becomes the cost.

use crate::model::{
    Aggregate, ArithOp, CmpOp, Constraint, Env, Expr, ExprKind, Metric, StudyDef, Var,
};

use super::{LinearConstraint, Space, Variable};

/// Metric values of one simulation, by metric.
pub trait MetricValues {
    fn metric(&self, m: Metric) -> Option<f64>;
}

/// An environment binding the design variables and, optionally, metrics.
struct StudyEnv<'a> {
    x: &'a [f64],
    metrics: Option<&'a dyn MetricValues>,
}

impl Env for StudyEnv<'_> {
    fn var(&self, var: &Var) -> Option<f64> {
        match var {
            Var::Design(i) => self.x.get(*i).copied(),
            Var::Metric(m) => self.metrics?.metric(*m),
            _ => None,
        }
    }
}

/// One link `lhs op rhs` of a `subject to` chain, as `g <= 0`.
#[derive(Debug, Clone)]
pub struct NonlinearConstraint {
    lhs: Expr,
    rhs: Expr,
    /// `lhs <= rhs` when false; `lhs >= rhs` when true.
    flipped: bool,
    /// The constant side's magnitude, which scales `g` to order one.
    scale: Option<f64>,
}

impl NonlinearConstraint {
    /// Whether it needs a simulation (uses a metric).
    pub fn uses_metrics(&self) -> bool {
        let m = |k: &ExprKind| matches!(k, ExprKind::Var(Var::Metric(_)));
        self.lhs.uses(&m) || self.rhs.uses(&m)
    }

    /// `g(x)`, scaled: `(lhs − rhs) / scale` (sign flipped for `>=`); NaN
    /// when a value is missing (the caller treats it as infeasible).
    pub fn value(&self, x: &[f64], metrics: Option<&dyn MetricValues>) -> f64 {
        let env = StudyEnv { x, metrics };
        let (Some(a), Some(b)) = (self.lhs.eval(&env), self.rhs.eval(&env)) else {
            return f64::NAN;
        };
        let scale = self
            .scale
            .unwrap_or_else(|| a.abs().max(b.abs()))
            .max(f64::MIN_POSITIVE);
        let g = (a - b) / scale;
        if self.flipped {
            -g
        } else {
            g
        }
    }
}

/// A study's search problem, without the simulation.
#[derive(Debug, Clone)]
pub struct StudyProblem {
    pub space: Space,
    pub nonlinear: Vec<NonlinearConstraint>,
    /// `None`: the cost of Eq. 3.36 (the `cost` metric).
    pub objective: Option<Expr>,
    /// How the costs of the study's cases combine (one case: itself).
    pub aggregate: Aggregate,
}

impl StudyProblem {
    pub fn new(study: &StudyDef) -> StudyProblem {
        let vars = study
            .vars
            .iter()
            .map(|v| Variable {
                name: v.name.clone(),
                lo: v.lo,
                hi: v.hi,
                log: v.log,
            })
            .collect();
        let mut space = Space::new(vars);
        let mut nonlinear = Vec::new();
        for c in &study.constraints {
            for (lhs, rhs, flipped) in links(c) {
                match linear_form(lhs, rhs, flipped, space.dim()) {
                    Some(lin) => space.linear.push(lin),
                    None => nonlinear.push(NonlinearConstraint {
                        scale: constant_magnitude(lhs).or_else(|| constant_magnitude(rhs)),
                        lhs: lhs.clone(),
                        rhs: rhs.clone(),
                        flipped,
                    }),
                }
            }
        }
        StudyProblem {
            space,
            nonlinear,
            objective: study.objective.clone(),
            aggregate: study.aggregate().clone(),
        }
    }

    /// The cost at `x` given the simulation's metrics.
    pub fn cost(&self, x: &[f64], metrics: &dyn MetricValues) -> Option<f64> {
        match &self.objective {
            Some(e) => e.eval(&StudyEnv {
                x,
                metrics: Some(metrics),
            }),
            None => metrics.metric(Metric::Cost),
        }
    }

    /// Constraint values `g_i <= 0` at `x`.
    pub fn constraints(&self, x: &[f64], metrics: Option<&dyn MetricValues>) -> Vec<f64> {
        self.nonlinear.iter().map(|c| c.value(x, metrics)).collect()
    }
}

/// The links of a chain `a op b op c`, each as (lhs, rhs, flipped).
fn links(c: &Constraint) -> impl Iterator<Item = (&Expr, &Expr, bool)> {
    c.ops.iter().enumerate().map(|(i, op)| {
        let flipped = matches!(op, CmpOp::Ge | CmpOp::Gt);
        (&c.operands[i], &c.operands[i + 1], flipped)
    })
}

/// The magnitude of an expression free of variables.
fn constant_magnitude(e: &Expr) -> Option<f64> {
    if e.uses(&|k| matches!(k, ExprKind::Var(_) | ExprKind::Param(_))) {
        return None;
    }
    e.eval(&crate::model::NoEnv)
        .map(f64::abs)
        .filter(|v| *v > 0.0)
}

/// Whether an expression is affine in the design variables and free of metrics.
fn affine(e: &Expr) -> bool {
    let constant = |e: &Expr| !e.uses(&|k| matches!(k, ExprKind::Var(_) | ExprKind::Param(_)));
    match &e.kind {
        ExprKind::Number(_) => true,
        ExprKind::Var(Var::Design(_)) => true,
        ExprKind::Neg(a) => affine(a),
        ExprKind::Chain(first, rest) => {
            // Folded from the left: `prefix op x` for each operand in turn.
            let (mut aff, mut cons) = (affine(first), constant(first));
            for (op, x) in rest {
                let (ax, cx) = (affine(x), constant(x));
                aff = match op {
                    ArithOp::Add | ArithOp::Sub => aff && ax,
                    ArithOp::Mul => (cons && ax) || (aff && cx),
                    ArithOp::Div => aff && cx,
                };
                cons = cons && cx;
            }
            aff
        }
        _ => constant(e),
    }
}

/// `lhs <= rhs` (or `>=`) as `a·x <= b` when affine; the coefficients come
/// from evaluating at the origin and the unit vectors (exact for affine forms).
fn linear_form(lhs: &Expr, rhs: &Expr, flipped: bool, n: usize) -> Option<LinearConstraint> {
    if !(affine(lhs) && affine(rhs)) {
        return None;
    }
    let d = |x: &[f64]| -> Option<f64> {
        let env = StudyEnv { x, metrics: None };
        Some(lhs.eval(&env)? - rhs.eval(&env)?)
    };
    let zero = vec![0.0; n];
    let c0 = d(&zero)?;
    let mut coeffs = Vec::with_capacity(n);
    for i in 0..n {
        let mut e = zero.clone();
        e[i] = 1.0;
        coeffs.push(d(&e)? - c0);
    }
    let sign = if flipped { -1.0 } else { 1.0 };
    Some(LinearConstraint {
        coeffs: coeffs.iter().map(|c| sign * c).collect(),
        bound: -sign * c0,
    })
}
