//! One design point of a study, for `lgnc sim`: the study's design
//! variables and `--set` text → a value for each variable (the `--set`
//! value, else its `start`, else the normalised midpoint — the geometric
//! mean for a `log` variable, as the optimiser starts) and the warnings of
//! `--set` values outside the bounds (W0750); then, after the simulation,
//! the study's objective and the margin of every `subject to` link, and for
//! a multi-case study each case's cost, their aggregate and the critical
//! case.

use super::errors::Failure;
use super::sets::{bind_sets_at, Slot};
use crate::diag::Diagnostic;
use crate::model::{CmpOp, Env, Expr, Model, StudyDef, Var};
use crate::optimise::{MetricValues, StudyProblem};
use crate::source::SourceMap;

/// Where a design variable's value came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PointSource {
    /// `--set NAME=VALUE`.
    Set,
    /// The variable's `start`.
    Start,
    /// The middle of its range (geometric for `log`).
    Midpoint,
}

/// The design point a study is simulated at.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignPoint {
    /// SI values, one per design variable in declaration order.
    pub x: Vec<f64>,
    pub sources: Vec<PointSource>,
    /// W0750 for each `--set` value outside its variable's bounds.
    pub warnings: Vec<Diagnostic>,
}

/// The point of `study` given `--set` text (see the module doc).
pub fn design_point(
    sources: &mut SourceMap,
    study: &StudyDef,
    sets: &[String],
) -> Result<DesignPoint, Failure> {
    let slots: Vec<Slot<'_>> = study
        .vars
        .iter()
        .map(|v| Slot {
            name: &v.name,
            dim: v.dim,
        })
        .collect();
    let given = bind_sets_at(sources, &slots, sets, "design variable")?;
    // The point `check` built the struts at (crate::elaborate::start_point).
    let start = crate::elaborate::start_point(study);
    let mut point = DesignPoint {
        x: Vec::with_capacity(study.vars.len()),
        sources: Vec::with_capacity(study.vars.len()),
        warnings: Vec::new(),
    };
    for (i, v) in study.vars.iter().enumerate() {
        let (x, source) = match (given[i], v.start) {
            (Some((x, span)), _) => {
                if !(v.lo..=v.hi).contains(&x) {
                    point
                        .warnings
                        .push(out_of_bounds(&v.name, x, v.lo, v.hi, span));
                }
                (x, PointSource::Set)
            }
            (None, Some(_)) => (start[i], PointSource::Start),
            (None, None) => (start[i], PointSource::Midpoint),
        };
        point.x.push(x);
        point.sources.push(source);
    }
    Ok(point)
}

/// Refuses a design point at which a bound strut is not passive (a `--set`
/// value, or a point W0700 warned of): E0203 at the strut override, with the
/// element and its value. `bound` is the study with the point bound.
pub fn passive_at(model: &Model, bound: &StudyDef, x: &[f64]) -> Result<(), Failure> {
    for ov in bound.overrides() {
        let Some(a) = crate::network::active_element(model, &ov.strut, &[]) else {
            continue;
        };
        let point: Vec<String> = bound
            .vars
            .iter()
            .zip(x)
            .map(|(v, x)| format!("{} = {x}", v.name))
            .collect();
        let d = Diagnostic::error(
            "E0203",
            "value out of range",
            ov.span,
            format!(
                "the strut of gear `{}` is not passive at this design point: {a}",
                model.item(ov.gear).name
            ),
        )
        .with_note(format!("the design point: {}", point.join(", ")))
        .with_hint("passive elements have non-negative values: choose a point inside the range the strut allows");
        return Err(Failure::input(d));
    }
    Ok(())
}

fn out_of_bounds(name: &str, x: f64, lo: f64, hi: f64, span: crate::source::Span) -> Diagnostic {
    Diagnostic::warning(
        "W0750",
        format!("`{name}` is outside its bounds"),
        span,
        format!("{x} is outside {lo} .. {hi} (SI)"),
    )
    .with_note("the study is simulated at this value all the same")
    .with_hint("an optimisation never visits it; widen the `vary` range if it should")
}

/// The margin of one link `lhs op rhs` of a `subject to` chain.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Margin {
    /// The chain (1-based, in the study's order) and the link within it.
    pub constraint: usize,
    pub link: usize,
    pub lhs: f64,
    /// `<=`, `<`, `>=` or `>`.
    pub op: &'static str,
    pub rhs: f64,
    /// How far the link is from being violated, in the units of its sides
    /// (`rhs − lhs` for `<=`, `lhs − rhs` for `>=`): negative when violated.
    pub margin: f64,
    pub satisfied: bool,
}

/// Binds the design point and the simulation's metrics.
struct PointEnv<'a> {
    x: &'a [f64],
    metrics: &'a dyn MetricValues,
}

impl Env for PointEnv<'_> {
    fn var(&self, var: &Var) -> Option<f64> {
        match var {
            Var::Design(i) => self.x.get(*i).copied(),
            Var::Metric(m) => self.metrics.metric(*m),
            _ => None,
        }
    }
}

/// The study's objective at `x` (`None` without `minimize`: the cost of
/// Eq. 3.36 is reported with the metrics already).
pub fn objective(study: &StudyDef, x: &[f64], metrics: &dyn MetricValues) -> Option<f64> {
    study.objective.as_ref()?;
    StudyProblem::new(study).cost(x, metrics)
}

/// A multi-case point's costs: each case's (the study's objective, else
/// Eq. 3.36's cost; `None` where not a finite number), their aggregate and
/// the critical case, both `None` unless every case has a cost.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseCosts {
    /// Whether the cost counts each case ([`crate::model::Aggregate::scored`]).
    pub scored: Vec<bool>,
    pub costs: Vec<Option<f64>>,
    pub aggregate: Option<f64>,
    pub critical: Option<usize>,
}

/// The costs of the cases simulated at `x`, in case order, as `lgnc opt`
/// aggregates them; `reserve[k]`: case k is a reserve-energy check, which
/// has no cost beside others ([`crate::model::Aggregate::scored`]).
pub fn case_costs(
    study: &StudyDef,
    x: &[f64],
    metrics: &[&dyn MetricValues],
    reserve: &[bool],
) -> CaseCosts {
    let problem = StudyProblem::new(study);
    let scored = crate::model::Aggregate::scored(reserve);
    let costs: Vec<Option<f64>> = metrics
        .iter()
        .zip(&scored)
        .map(|(m, s)| s.then(|| problem.cost(x, *m)).flatten())
        .map(|c| c.filter(|c| c.is_finite()))
        .collect();
    let complete = costs.iter().zip(&scored).all(|(c, s)| c.is_some() || !s);
    let a = study.aggregate();
    CaseCosts {
        aggregate: complete.then(|| a.combine(&costs)),
        critical: complete.then(|| a.critical(&costs)).flatten(),
        costs,
        scored,
    }
}

/// The margin of every link of every `subject to` chain at `x`.
pub fn margins(study: &StudyDef, x: &[f64], metrics: &dyn MetricValues) -> Vec<Margin> {
    let env = PointEnv { x, metrics };
    let eval = |e: &Expr| e.eval(&env).unwrap_or(f64::NAN);
    let mut out = Vec::new();
    for (ci, c) in study.constraints.iter().enumerate() {
        for (li, op) in c.ops.iter().enumerate() {
            let (lhs, rhs) = (eval(&c.operands[li]), eval(&c.operands[li + 1]));
            let (margin, strict) = match op {
                CmpOp::Le => (rhs - lhs, false),
                CmpOp::Lt => (rhs - lhs, true),
                CmpOp::Ge => (lhs - rhs, false),
                CmpOp::Gt => (lhs - rhs, true),
            };
            out.push(Margin {
                constraint: ci + 1,
                link: li + 1,
                lhs,
                op: op_text(*op),
                rhs,
                margin,
                satisfied: if strict { margin > 0.0 } else { margin >= 0.0 },
            });
        }
    }
    out
}

fn op_text(op: CmpOp) -> &'static str {
    match op {
        CmpOp::Le => "<=",
        CmpOp::Lt => "<",
        CmpOp::Ge => ">=",
        CmpOp::Gt => ">",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study(text: &str) -> (crate::Compilation, StudyDef) {
        let c = crate::compile_text("t.lgn", text.to_string(), None);
        let sd = c
            .model
            .root_items()
            .find_map(|(_, it)| match &it.def {
                crate::model::ItemDef::Study(s) => Some(s.clone()),
                _ => None,
            })
            .expect("a study");
        (c, sd)
    }

    const FILE: &str = "use std::a220_300::a220_300;\nuse std::cases::case4;\n\
        use std::struts::oleo;\nstudy s {\n\
        aircraft = a220_300 with mlg.strut = oleo(F0, C0);\n    case = case4;\n\
        vary F0 in 1e4 N .. 1e6 N log;\n\
        vary C0 in 5000 N*s^2/m^2 .. 50000 N*s^2/m^2 start 20000 N*s^2/m^2;\n\
        method = nelder_mead;\n}\n";

    #[test]
    fn midpoint_is_geometric_for_log_and_start_wins() {
        let (mut c, sd) = study(FILE);
        assert!(!c.has_errors(), "{:?}", c.diagnostics);
        let p = design_point(&mut c.sources, &sd, &[]).expect("a point");
        // 1e4 N .. 1e6 N log: the geometric mean, not the arithmetic 505 000 N.
        assert!((p.x[0] - 1e5).abs() < 1e-9 * 1e5, "{}", p.x[0]);
        assert_eq!(p.x[1], 20000.0);
        assert_eq!(p.sources, [PointSource::Midpoint, PointSource::Start]);
    }

    #[test]
    fn a_set_value_wins_and_out_of_bounds_warns() {
        let (mut c, sd) = study(FILE);
        let sets = ["F0=2MN".to_string()];
        let p = design_point(&mut c.sources, &sd, &sets).expect("a point");
        assert_eq!(p.x, [2e6, 20000.0]);
        assert_eq!(p.sources[0], PointSource::Set);
        assert_eq!(p.warnings.len(), 1);
        assert_eq!(p.warnings[0].code, "W0750");
        let bad = design_point(&mut c.sources, &sd, &["F1=3".to_string()]);
        let f = bad.expect_err("unknown name");
        assert_eq!((f.exit, f.diagnostic.code), (2, "E0753"));
        assert_eq!(f.diagnostic.hint.as_deref(), Some("did you mean `F0`?"));
    }
}
