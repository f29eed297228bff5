//! Results of studies as data: what `lgnc opt` and `lgnc sweep` print as
//! JSON, what `--shard` writes as JSON lines and what `lgnc merge` reads back.
//! A sharded run merged gives the same document as a single run because both
//! go through the same aggregation ([`aggregate_starts`], index order).

use serde::{Deserialize, Serialize};
use serde_json::{Map, Value};

use super::{better, Outcome, Record, Space, StudyObjective};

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
    /// Scaled nonlinear constraint values (`<= 0` satisfied).
    #[serde(skip_serializing_if = "Vec::is_empty", default)]
    pub constraints: Vec<f64>,
    /// The simulation's metrics (as in `lgnc sim`'s JSON), when it ran.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub metrics: Option<Map<String, Value>>,
}

impl PointReport {
    pub fn new(space: &Space, r: &Record, objective: &StudyObjective<'_>) -> PointReport {
        let parameters = space
            .vars
            .iter()
            .zip(&r.x)
            .map(|(v, x)| (v.name.clone(), json_number(*x)))
            .collect();
        let (cost, infeasible, constraints) = match &r.outcome {
            Outcome::Feasible { cost, constraints } => (Some(*cost), None, constraints.clone()),
            Outcome::Infeasible { reason, .. } => (None, Some(reason.clone()), Vec::new()),
        };
        PointReport {
            parameters,
            cost,
            infeasible,
            constraints,
            metrics: objective.metrics_at(&r.x),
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
                shortfall: None,
            },
        }
    }

    /// A metric as a number.
    pub fn metric(&self, name: &str) -> Option<f64> {
        self.metrics.as_ref()?.get(name)?.as_f64()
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

/// A line of a sharded run's output.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ShardLine {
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
    }
}

/// Merges shard lines (any order, any files) into the reports a single run
/// gives; an incomplete or inconsistent set is an error naming what is missing.
pub fn merge_lines(lines: Vec<ShardLine>) -> Result<(Vec<OptReport>, Vec<SweepReport>), String> {
    use std::collections::BTreeMap;
    type Sweep = (Vec<String>, Vec<usize>, usize, BTreeMap<usize, PointReport>);
    type Starts = (String, Vec<String>, usize, BTreeMap<usize, RunReport>);
    let mut sweeps: BTreeMap<String, Sweep> = BTreeMap::new();
    let mut starts: BTreeMap<String, Starts> = BTreeMap::new();
    for line in lines {
        match line {
            ShardLine::Point {
                study,
                variables,
                shape,
                index,
                total,
                point,
            } => {
                let e = sweeps
                    .entry(study.clone())
                    .or_insert_with(|| (variables.clone(), shape.clone(), total, BTreeMap::new()));
                if e.0 != variables || e.1 != shape || e.2 != total {
                    return Err(format!("shards of sweep `{study}` disagree on its grid"));
                }
                if e.3
                    .insert(index, point.clone())
                    .is_some_and(|old| old != point)
                {
                    return Err(format!("point {index} of `{study}` differs between shards"));
                }
            }
            ShardLine::Start {
                study,
                method,
                variables,
                index,
                total,
                run,
            } => {
                let e = starts
                    .entry(study.clone())
                    .or_insert_with(|| (method.clone(), variables.clone(), total, BTreeMap::new()));
                if e.0 != method || e.1 != variables || e.2 != total {
                    return Err(format!("shards of study `{study}` disagree on its method"));
                }
                if e.3.insert(index, run.clone()).is_some_and(|old| old != run) {
                    return Err(format!("start {index} of `{study}` differs between shards"));
                }
            }
        }
    }
    let missing = |name: &str, total: usize, have: Vec<usize>| -> Result<(), String> {
        let gaps: Vec<String> = (0..total)
            .filter(|i| !have.contains(i))
            .take(5)
            .map(|i| i.to_string())
            .collect();
        if gaps.is_empty() {
            Ok(())
        } else {
            Err(format!(
                "`{name}` is incomplete: {} of {total} missing (first: {}); merge the output of every shard",
                total - have.len(),
                gaps.join(", ")
            ))
        }
    };
    let mut opt = Vec::new();
    for (name, (method, variables, total, runs)) in starts {
        missing(&name, total, runs.keys().copied().collect())?;
        let runs: Vec<RunReport> = runs.into_values().collect();
        opt.push(aggregate_starts(&name, &method, &variables, &runs));
    }
    let mut sweep = Vec::new();
    for (name, (variables, shape, total, points)) in sweeps {
        missing(&name, total, points.keys().copied().collect())?;
        sweep.push(SweepReport {
            name,
            variables,
            shape,
            points: points.into_values().collect(),
            interrupted: false,
        });
    }
    Ok((opt, sweep))
}
