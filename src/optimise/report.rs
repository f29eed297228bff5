//! Results of studies as data: what `lgnc opt` and `lgnc sweep` print as
//! JSON, what `--shard` writes as JSON lines and what `lgnc merge` reads back.
//! A sharded run merged gives the same document as a single run because both
//! go through the same aggregation ([`aggregate_starts`], index order) and
//! every float survives its JSON round trip exactly (serde_json's
//! `float_roundtrip`; see [`super::merge`]).

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use super::{better, Outcome, Record, Space, StudyObjective};
use crate::model::Metric;
use crate::sim::summary::Summary;

/// One evaluated design point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PointReport {
    /// Design values by variable name (SI).
    pub parameters: Map<String, Value>,
    /// `null` when infeasible.
    pub cost: Option<f64>,
    /// Why the point has no cost.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub infeasible: Option<String>,
    /// How far an infeasible point fell short, where that is graded (the
    /// searches rank infeasible points by it; see [`Outcome::Infeasible`]).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub shortfall: Option<f64>,
    /// Scaled nonlinear constraint values (`<= 0` satisfied).
    #[serde(skip_serializing_if = "Vec::is_empty", default)]
    pub constraints: Vec<f64>,
    /// A multi-case study: the case with the largest share of the cost
    /// (for `aggregate = worst`, the one that sets it).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub critical: Option<String>,
    /// The simulation's metrics (as in `lgnc sim`'s JSON), when it ran; of
    /// a multi-case study, those of the critical case.
    #[serde(
        skip_serializing_if = "Option::is_none",
        serialize_with = "crate::sim::summary::sorted_opt",
        default
    )]
    pub metrics: Option<Summary>,
    /// A multi-case study: each case's cost, constraints and metrics, in
    /// the study's case order.
    #[serde(skip_serializing_if = "Vec::is_empty", default)]
    pub cases: Vec<CaseReport>,
}

/// One case of a multi-case study's design point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseReport {
    pub case: String,
    /// The case's own cost, before aggregation (`null` for a reserve-energy
    /// check, which only has to be survived).
    pub cost: Option<f64>,
    #[serde(skip_serializing_if = "std::ops::Not::not", default)]
    pub reserve_energy: bool,
    /// The scaled constraint values in this case (`<= 0` satisfied).
    #[serde(skip_serializing_if = "Vec::is_empty", default)]
    pub constraints: Vec<f64>,
    #[serde(serialize_with = "crate::sim::summary::sorted")]
    pub metrics: Summary,
}

impl PointReport {
    pub fn new(space: &Space, r: &Record, objective: &StudyObjective<'_>) -> PointReport {
        let parameters = space
            .vars
            .iter()
            .zip(&r.x)
            .map(|(v, x)| (v.name.clone(), json_number(*x)))
            .collect();
        let (cost, infeasible, shortfall, constraints) = match &r.outcome {
            Outcome::Feasible { cost, constraints } => {
                (Some(*cost), None, None, constraints.clone())
            }
            Outcome::Infeasible { reason, shortfall } => {
                (None, Some(reason.clone()), *shortfall, Vec::new())
            }
        };
        let detail = objective.detail_at(&r.x);
        PointReport {
            parameters,
            cost,
            infeasible,
            shortfall,
            constraints,
            critical: detail.as_ref().and_then(|d| d.critical.clone()),
            metrics: detail.as_ref().map(|d| d.metrics.clone()),
            cases: detail.map(|d| d.cases).unwrap_or_default(),
        }
    }

    /// The report of a search's best point.
    pub fn of_best(space: &Space, b: &super::Best, objective: &StudyObjective<'_>) -> PointReport {
        let r = Record {
            x: b.x.clone(),
            outcome: b.outcome.clone(),
        };
        PointReport::new(space, &r, objective)
    }

    /// The outcome this report stands for (to rank reports read back from disk).
    pub fn outcome(&self) -> Outcome {
        match (self.cost, &self.infeasible) {
            (Some(cost), None) => Outcome::Feasible {
                cost,
                constraints: self.constraints.clone(),
            },
            (_, reason) => Outcome::Infeasible {
                reason: reason.clone().unwrap_or_else(|| "no cost".into()),
                shortfall: self.shortfall,
            },
        }
    }

    /// What the report says was simulated (for `lgnc opt --from`).
    pub fn detail(&self) -> Option<super::PointDetail> {
        Some(super::PointDetail {
            metrics: self.metrics.clone()?,
            critical: self.critical.clone(),
            cases: self.cases.clone(),
        })
    }

    /// A metric's finite value.
    pub fn metric(&self, m: Metric) -> Option<f64> {
        self.metrics.as_ref()?.metric(m)
    }

    /// The metric of the language name `name` (`peak_force`, `dri`, …).
    pub fn metric_named(&self, name: &str) -> Option<f64> {
        self.metric(Metric::by_name(name)?.0)
    }
}

/// A JSON number (non-finite values become `null`, which JSON lacks).
pub fn json_number(v: f64) -> Value {
    serde_json::Number::from_f64(v).map_or(Value::Null, Value::Number)
}

/// One local search (a whole optimisation, or one start of a multi-start).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunReport {
    pub best: Option<PointReport>,
    pub evaluations: usize,
    pub iterations: usize,
    pub stop: String,
    pub history: Vec<PointReport>,
}

/// An optimisation study's result (`lgnc opt --format json`: `{"studies": [...]}`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OptReport {
    pub name: String,
    pub method: String,
    pub variables: Vec<String>,
    pub best: Option<PointReport>,
    pub evaluations: usize,
    pub iterations: usize,
    pub stop: String,
    /// Multi-start: the best of each start, in start order.
    #[serde(skip_serializing_if = "Vec::is_empty", default)]
    pub starts: Vec<Option<PointReport>>,
    pub history: Vec<PointReport>,
    #[serde(skip_serializing_if = "std::ops::Not::not", default)]
    pub interrupted: bool,
    /// The best point's variables that sit on a bound of the study: the
    /// optimum may lie beyond it.
    #[serde(skip_serializing_if = "Vec::is_empty", default)]
    pub on_bounds: Vec<OnBound>,
}

/// A best point's variable on a bound of its design space.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OnBound {
    pub variable: String,
    pub bound: Side,
    /// Its value (SI).
    pub value: f64,
}

/// Which bound of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    Lower,
    Upper,
}

impl Side {
    pub fn name(self) -> &'static str {
        match self {
            Side::Lower => "lower",
            Side::Upper => "upper",
        }
    }
}

/// The variables of `best` within 1e-9 of the span (or of the bound's
/// magnitude, whichever is larger) of a bound of `bounds` (`[lo, hi]` per
/// variable of `variables`, in order).
pub fn on_bounds(
    variables: &[String],
    bounds: &[[f64; 2]],
    best: Option<&PointReport>,
) -> Vec<OnBound> {
    let Some(best) = best else {
        return Vec::new();
    };
    variables
        .iter()
        .zip(bounds)
        .filter_map(|(name, &[lo, hi])| {
            let x = best.parameters.get(name)?.as_f64()?;
            let tol = 1e-9 * (hi - lo).abs().max(lo.abs().max(hi.abs()));
            let bound = if (x - lo).abs() <= tol {
                Side::Lower
            } else if (x - hi).abs() <= tol {
                Side::Upper
            } else {
                return None;
            };
            Some(OnBound {
                variable: name.clone(),
                bound,
                value: x,
            })
        })
        .collect()
}

/// A sweep study's result (`lgnc sweep --format json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepReport {
    pub name: String,
    pub variables: Vec<String>,
    /// Grid size per variable.
    pub shape: Vec<usize>,
    /// Every grid point in grid order (the last variable fastest).
    pub points: Vec<PointReport>,
    #[serde(skip_serializing_if = "std::ops::Not::not", default)]
    pub interrupted: bool,
}

/// The version of the shard file format ([`ShardHeader::format`]).
pub const SHARD_FORMAT: u32 = 1;

/// The first line of a shard file: what was run, by which build, and which
/// points of each study this shard owns. Two shards merge only when their
/// headers agree on everything but `k`, the ranges and `cpu`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardHeader {
    /// [`SHARD_FORMAT`].
    pub format: u32,
    /// `sweep` or `opt`.
    pub command: String,
    /// SHA-256 of every loaded file's bytes and of the options that change
    /// results (`sha256:` + hex).
    pub study_hash: String,
    /// `lgnc VERSION (COMMIT)` of the binary that ran the shard.
    pub build: String,
    /// The SIMD path the linear algebra took on this machine (results of
    /// machines on different paths may differ in the last bits).
    pub cpu: String,
    /// This shard, K of N.
    pub k: usize,
    pub n: usize,
    /// Every study of the run, in run order.
    pub studies: Vec<ShardStudy>,
}

/// One study of a shard: its size and this shard's slice of it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardStudy {
    pub name: String,
    /// Grid points (`point` lines) or multi-start starts (`start` lines).
    pub unit: ShardUnit,
    /// Points or starts in the whole study.
    pub total: usize,
    /// The design variables, in order.
    pub variables: Vec<String>,
    /// Their bounds `[lo, hi]` (SI), in order.
    #[serde(skip_serializing_if = "Vec::is_empty", default)]
    pub bounds: Vec<[f64; 2]>,
    /// A sweep's grid size per variable.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub shape: Option<Vec<usize>>,
    /// A multi-start's method, as its report names it.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub method: Option<String>,
    /// This shard's slice `[start, end)` of `0..total`.
    pub start: usize,
    pub end: usize,
}

/// What a shard's lines of a study are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ShardUnit {
    Point,
    Start,
}

/// A line of a sharded run's output: a header first, then one line per
/// point or start, then `end` once the shard is complete.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ShardLine {
    /// The first line.
    Header(ShardHeader),
    /// The last line of a complete shard: how many result lines precede it.
    End { lines: usize },
    /// One grid point of a sweep.
    Point {
        study: String,
        variables: Vec<String>,
        shape: Vec<usize>,
        index: usize,
        total: usize,
        point: PointReport,
    },
    /// One start of a multi-start optimisation.
    Start {
        study: String,
        method: String,
        variables: Vec<String>,
        index: usize,
        total: usize,
        run: RunReport,
    },
}

/// Combines the runs of a multi-start (in start order) into one report: the
/// best run wins, ties to the earlier start; histories in start order.
pub fn aggregate_starts(
    name: &str,
    method: &str,
    variables: &[String],
    bounds: &[[f64; 2]],
    runs: &[RunReport],
) -> OptReport {
    let mut best: Option<&PointReport> = None;
    for r in runs {
        if let Some(b) = &r.best {
            if best.is_none_or(|cur| better(&b.outcome(), &cur.outcome())) {
                best = Some(b);
            }
        }
    }
    OptReport {
        name: name.to_string(),
        method: method.to_string(),
        variables: variables.to_vec(),
        best: best.cloned(),
        evaluations: runs.iter().map(|r| r.evaluations).sum(),
        iterations: runs.iter().map(|r| r.iterations).sum(),
        stop: if best.is_some() {
            "best of the starts".into()
        } else {
            super::Stop::NoFeasiblePoint.describe().into()
        },
        starts: runs.iter().map(|r| r.best.clone()).collect(),
        history: runs
            .iter()
            .flat_map(|r| r.history.iter().cloned())
            .collect(),
        interrupted: false,
        on_bounds: on_bounds(variables, bounds, best),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run_at(x: f64, cost: f64) -> RunReport {
        let best = PointReport {
            parameters: [("a".to_string(), json_number(x))].into_iter().collect(),
            cost: Some(cost),
            infeasible: None,
            shortfall: None,
            constraints: Vec::new(),
            critical: None,
            metrics: None,
            cases: Vec::new(),
        };
        RunReport {
            best: Some(best),
            evaluations: 1,
            iterations: 1,
            stop: "done".into(),
            history: Vec::new(),
        }
    }

    #[test]
    fn a_best_point_on_a_bound_is_named_with_its_side() {
        let vars = ["a".to_string()];
        let bounds = [[1.0, 3.0]];
        let merged = aggregate_starts(
            "s",
            "m",
            &vars,
            &bounds,
            &[run_at(2.0, 5.0), run_at(3.0, 1.0)],
        );
        assert_eq!(
            merged.on_bounds,
            [OnBound {
                variable: "a".into(),
                bound: Side::Upper,
                value: 3.0
            }]
        );
        let inside = aggregate_starts("s", "m", &vars, &bounds, &[run_at(2.0, 1.0)]);
        assert!(inside.on_bounds.is_empty());
        // Within 1e-9 of the span counts; 1e-6 does not.
        let near = run_at(1.0 + 1e-10, 1.0);
        assert_eq!(
            on_bounds(&vars, &bounds, near.best.as_ref())[0].bound,
            Side::Lower
        );
        let off = run_at(1.0 + 1e-6, 1.0);
        assert!(on_bounds(&vars, &bounds, off.best.as_ref()).is_empty());
    }
}
