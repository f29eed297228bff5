//! A study's objective: one simulation per design point, its metrics turned
//! into a cost and constraint values, kept for reports, counted for progress
//! and stoppable (Ctrl-C).

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

use crate::model::{Aggregate, Metric};
use crate::sim::summary::{Metrics, Summary};

use super::{CaseReport, MetricValues, Objective, Outcome, StudyProblem};

/// One simulated case of a design point: the typed metrics the objective
/// and constraints read, and `lgnc sim`'s JSON metrics object for reports.
#[derive(Debug, Clone, PartialEq)]
pub struct Landing {
    /// The landing case (or drop test) it simulates.
    pub case: String,
    /// The case is a reserve-energy check (see [`Aggregate::scored`]).
    pub reserve_energy: bool,
    pub metrics: Metrics,
    pub summary: Summary,
}

/// Simulates one design point in every case of its study: one [`Landing`]
/// per case, in the study's case order, or why the point has no result
/// (integrator failure, bottoming in some case, ...).
pub trait Simulate: Sync {
    fn simulate(&self, x: &[f64]) -> Result<Vec<Landing>, Failure>;
}

/// Why a design point has no metrics, and how far it fell short where that
/// can be graded (see [`Outcome::Infeasible`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    pub reason: String,
    pub shortfall: Option<f64>,
}

impl From<String> for Failure {
    fn from(reason: String) -> Failure {
        Failure {
            reason,
            shortfall: None,
        }
    }
}

/// A closure simulating a single-case study.
impl<F: Fn(&[f64]) -> Result<Landing, String> + Sync> Simulate for F {
    fn simulate(&self, x: &[f64]) -> Result<Vec<Landing>, Failure> {
        self(x).map(|l| vec![l]).map_err(Failure::from)
    }
}

/// What a simulated point's report shows besides its outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct PointDetail {
    /// The metrics of the point's case; of a multi-case study, those of
    /// its critical case.
    pub metrics: Summary,
    /// A multi-case study: the case with the largest share of the cost.
    pub critical: Option<String>,
    /// A multi-case study: every case's cost, constraints and metrics.
    pub cases: Vec<CaseReport>,
}

impl MetricValues for Metrics {
    fn metric(&self, m: Metric) -> Option<f64> {
        m.of(self)
    }
}

/// The objective of a study over a simulator.
pub struct StudyObjective<'a> {
    pub problem: &'a StudyProblem,
    pub sim: &'a dyn Simulate,
    /// Set by Ctrl-C: new evaluations become infeasible ("interrupted").
    pub interrupted: &'a AtomicBool,
    /// Called after each simulation (progress).
    pub on_done: &'a (dyn Fn() + Sync),
    metrics: Mutex<HashMap<Vec<u64>, PointDetail>>,
    pub simulations: AtomicUsize,
}

impl<'a> StudyObjective<'a> {
    pub fn new(
        problem: &'a StudyProblem,
        sim: &'a dyn Simulate,
        interrupted: &'a AtomicBool,
        on_done: &'a (dyn Fn() + Sync),
    ) -> Self {
        StudyObjective {
            problem,
            sim,
            interrupted,
            on_done,
            metrics: Mutex::new(HashMap::new()),
            simulations: AtomicUsize::new(0),
        }
    }

    fn key(x: &[f64]) -> Vec<u64> {
        x.iter().map(|v| v.to_bits()).collect()
    }

    /// Keeps `detail` as what was simulated at `x` (a point simulated by
    /// an earlier run, for `lgnc opt --from`).
    pub fn remember(&self, x: &[f64], detail: PointDetail) {
        let mut map = self.metrics.lock().unwrap_or_else(|e| e.into_inner());
        map.insert(Self::key(x), detail);
    }

    /// What was simulated at `x`, if anything.
    pub fn detail_at(&self, x: &[f64]) -> Option<PointDetail> {
        let map = self.metrics.lock().unwrap_or_else(|e| e.into_inner());
        map.get(&Self::key(x)).cloned()
    }
}

impl Objective for StudyObjective<'_> {
    fn evaluate(&self, x: &[f64]) -> Outcome {
        self.try_evaluate(x).unwrap_or_else(|| Outcome::Infeasible {
            reason: "interrupted".into(),
            shortfall: None,
        })
    }

    fn stopped(&self) -> bool {
        self.interrupted.load(Ordering::Relaxed)
    }

    fn try_evaluate(&self, x: &[f64]) -> Option<Outcome> {
        if self.stopped() {
            return None;
        }
        Some(self.simulate(x))
    }
}

impl StudyObjective<'_> {
    /// One simulation per case, their costs aggregated and their
    /// constraints required in every case (the largest value of each).
    fn simulate(&self, x: &[f64]) -> Outcome {
        let result = self.sim.simulate(x);
        self.simulations.fetch_add(1, Ordering::Relaxed);
        (self.on_done)();
        let landings = match result {
            Ok(l) => l,
            Err(Failure { reason, shortfall }) => return Outcome::Infeasible { reason, shortfall },
        };
        let reserve: Vec<bool> = landings.iter().map(|l| l.reserve_energy).collect();
        let mut cases = Vec::with_capacity(landings.len());
        for (l, scored) in landings.iter().zip(Aggregate::scored(&reserve)) {
            if !scored {
                cases.push(CaseReport {
                    case: l.case.clone(),
                    cost: None,
                    constraints: Vec::new(),
                    reserve_energy: true,
                    metrics: l.summary.clone(),
                });
                continue;
            }
            let cost = self.problem.cost(x, &l.metrics).filter(|c| c.is_finite());
            let constraints = self.problem.constraints(x, Some(&l.metrics));
            if cost.is_none() || !constraints.iter().all(|g| g.is_finite()) {
                let within = if landings.len() > 1 {
                    format!(" in case `{}`", l.case)
                } else {
                    String::new()
                };
                return Outcome::Infeasible {
                    reason: format!("the cost or a constraint is not a finite number{within}"),
                    shortfall: None,
                };
            }
            cases.push(CaseReport {
                case: l.case.clone(),
                cost,
                constraints,
                reserve_energy: false,
                metrics: l.summary.clone(),
            });
        }
        let costs: Vec<Option<f64>> = cases.iter().map(|c| c.cost).collect();
        let aggregate = &self.problem.aggregate;
        let critical = aggregate.critical(&costs).unwrap_or(0);
        let mut constraints = vec![f64::NEG_INFINITY; self.problem.nonlinear.len()];
        for c in &cases {
            for (m, g) in constraints.iter_mut().zip(&c.constraints) {
                *m = m.max(*g);
            }
        }
        let detail = PointDetail {
            metrics: cases[critical].metrics.clone(),
            critical: (cases.len() > 1).then(|| cases[critical].case.clone()),
            cases: if cases.len() > 1 { cases } else { Vec::new() },
        };
        {
            let mut map = self.metrics.lock().unwrap_or_else(|e| e.into_inner());
            map.insert(Self::key(x), detail);
        }
        Outcome::Feasible {
            cost: aggregate.combine(&costs),
            constraints,
        }
    }
}
