//! A study's objective: one simulation per design point, its metrics turned
//! into a cost and constraint values, kept for reports, counted for progress
//! and stoppable (Ctrl-C).

use std::collections::HashMap;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

use serde_json::{Map, Value};

use crate::model::Metric;
use crate::sim::output::Metrics;

use super::{MetricValues, Objective, Outcome, StudyProblem};

/// One simulated design point: the typed metrics the objective and
/// constraints read, and `lgnc sim`'s JSON metrics object for reports.
#[derive(Debug, Clone, PartialEq)]
pub struct Landing {
    pub metrics: Metrics,
    pub json: Map<String, Value>,
}

/// Simulates one design point: its [`Landing`], or why the point has no
/// result (integrator failure, bottoming, ...).
pub trait Simulate: Sync {
    fn simulate(&self, x: &[f64]) -> Result<Landing, Failure>;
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

impl<F: Fn(&[f64]) -> Result<Landing, String> + Sync> Simulate for F {
    fn simulate(&self, x: &[f64]) -> Result<Landing, Failure> {
        self(x).map_err(Failure::from)
    }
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
    metrics: Mutex<HashMap<Vec<u64>, Map<String, Value>>>,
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

    /// Keeps `json` as the metrics simulated at `x` (a point simulated by
    /// an earlier run, for `lgnc opt --from`).
    pub fn remember(&self, x: &[f64], json: Map<String, Value>) {
        let mut map = self.metrics.lock().unwrap_or_else(|e| e.into_inner());
        map.insert(Self::key(x), json);
    }

    /// The metrics simulated at `x`, if any.
    pub fn metrics_at(&self, x: &[f64]) -> Option<Map<String, Value>> {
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
    /// One simulation and its cost and constraints.
    fn simulate(&self, x: &[f64]) -> Outcome {
        let result = self.sim.simulate(x);
        self.simulations.fetch_add(1, Ordering::Relaxed);
        (self.on_done)();
        let landing = match result {
            Ok(l) => l,
            Err(Failure { reason, shortfall }) => return Outcome::Infeasible { reason, shortfall },
        };
        let cost = self.problem.cost(x, &landing.metrics);
        let constraints = self.problem.constraints(x, Some(&landing.metrics));
        {
            let mut map = self.metrics.lock().unwrap_or_else(|e| e.into_inner());
            map.insert(Self::key(x), landing.json);
        }
        match cost {
            Some(c) if c.is_finite() && constraints.iter().all(|g| g.is_finite()) => {
                Outcome::Feasible {
                    cost: c,
                    constraints,
                }
            }
            _ => Outcome::Infeasible {
                reason: "the cost or a constraint is not a finite number".into(),
                shortfall: None,
            },
        }
    }
}
