//! Evaluation with a cache, a history and parallel batches.

use std::collections::HashMap;

use rayon::prelude::*;

use super::{Objective, Outcome, Space};

/// Cache keys quantise normalised coordinates to 2⁻⁴⁰ (≈ 1e-12): far below
/// any mesh or simplex tolerance, so points a search revisits by different
/// floating-point paths share one evaluation.
const KEY_SCALE: f64 = (1u64 << 40) as f64;

/// One evaluation as it happened (cache hits are not repeated).
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Physical values.
    pub x: Vec<f64>,
    pub outcome: Outcome,
}

/// Evaluates points of a [`Space`] through an [`Objective`].
pub struct Evaluator<'a> {
    pub space: &'a Space,
    objective: &'a dyn Objective,
    cache: HashMap<Vec<i64>, Outcome>,
    /// New evaluations, in a deterministic order.
    pub history: Vec<Record>,
    /// Stop evaluating new points after this many.
    pub max_evaluations: usize,
}

impl<'a> Evaluator<'a> {
    pub fn new(space: &'a Space, objective: &'a dyn Objective) -> Self {
        Evaluator {
            space,
            objective,
            cache: HashMap::new(),
            history: Vec::new(),
            max_evaluations: usize::MAX,
        }
    }

    /// Number of distinct objective evaluations so far.
    pub fn evaluations(&self) -> usize {
        self.history.len()
    }

    /// The budget is spent, or the run was stopped.
    pub fn exhausted(&self) -> bool {
        self.history.len() >= self.max_evaluations || self.stopped()
    }

    /// Whether the run was stopped (Ctrl-C): no new point is simulated.
    pub fn stopped(&self) -> bool {
        self.objective.stopped()
    }

    /// Whether `u` was left out because the run stopped before simulating it
    /// (inside the space, not evaluated): it belongs in no report.
    pub fn skipped(&self, u: &[f64]) -> bool {
        self.space.admits(u).is_ok() && !self.cache.contains_key(&Self::key(u))
    }

    fn key(u: &[f64]) -> Vec<i64> {
        u.iter().map(|&u| (u * KEY_SCALE).round() as i64).collect()
    }

    /// Evaluates one normalised point.
    pub fn eval(&mut self, u: &[f64]) -> Outcome {
        self.eval_batch(&[u.to_vec()]).remove(0)
    }

    /// Evaluates normalised points, new ones in parallel; the outcomes and
    /// the history follow the order of `us`. Points outside the space are
    /// infeasible without an evaluation; once the evaluation budget is
    /// spent, new points are infeasible too ("evaluation limit").
    pub fn eval_batch(&mut self, us: &[Vec<f64>]) -> Vec<Outcome> {
        self.eval_batch_with(us, &|_, _| {})
    }

    /// [`Evaluator::eval_batch`], calling `on_done(i, outcome)` as soon as
    /// the outcome of `us[i]` is known (from a worker thread for a new
    /// point, so in any order), once for each point that gets one; a point
    /// left out because the run stopped gets none.
    pub fn eval_batch_with(
        &mut self,
        us: &[Vec<f64>],
        on_done: &(dyn Fn(usize, &Outcome) + Sync),
    ) -> Vec<Outcome> {
        let mut todo: Vec<(usize, Vec<i64>, Vec<f64>)> = Vec::new();
        let mut out: Vec<Option<Outcome>> = vec![None; us.len()];
        let mut pending: HashMap<Vec<i64>, usize> = HashMap::new();
        let mut repeats: Vec<usize> = Vec::new();
        for (i, u) in us.iter().enumerate() {
            if let Err(reason) = self.space.admits(u) {
                out[i] = Some(Outcome::Infeasible {
                    reason,
                    shortfall: None,
                });
            } else {
                let key = Self::key(u);
                if let Some(o) = self.cache.get(&key) {
                    out[i] = Some(o.clone());
                } else if pending.contains_key(&key) {
                    repeats.push(i);
                    continue;
                } else if self.history.len() + todo.len() >= self.max_evaluations {
                    out[i] = Some(Outcome::Infeasible {
                        reason: "evaluation limit reached".into(),
                        shortfall: None,
                    });
                } else {
                    pending.insert(key.clone(), i);
                    todo.push((i, key, self.space.to_physical(u)));
                    continue;
                }
            }
            if let Some(o) = &out[i] {
                on_done(i, o);
            }
        }
        let objective = self.objective;
        let results: Vec<Option<Outcome>> = todo
            .par_iter()
            .map(|(i, _, x)| {
                let outcome = objective.try_evaluate(x);
                if let Some(o) = &outcome {
                    on_done(*i, o);
                }
                outcome
            })
            .collect();
        // A point the objective did not simulate (the run stopped) is
        // neither cached nor recorded.
        for ((_, key, x), outcome) in todo.into_iter().zip(results) {
            if let Some(outcome) = outcome {
                self.cache.insert(key, outcome.clone());
                self.history.push(Record { x, outcome });
            }
        }
        for i in repeats {
            if let Some(o) = self.cache.get(&Self::key(&us[i])) {
                on_done(i, o);
            }
        }
        us.iter()
            .zip(out)
            .map(|(u, o)| match o {
                Some(o) => o,
                None => {
                    self.cache
                        .get(&Self::key(u))
                        .cloned()
                        .unwrap_or_else(|| Outcome::Infeasible {
                            reason: if self.stopped() {
                                "interrupted"
                            } else {
                                "evaluation limit reached"
                            }
                            .into(),
                            shortfall: None,
                        })
                }
            })
            .collect()
    }

    /// Takes evaluations made elsewhere (a merged sweep, for `lgnc opt
    /// --from`) as if this evaluator had made them, in order: each record,
    /// with the normalised point it was made at, is cached and recorded; a
    /// point outside the space is skipped, as [`Evaluator::eval_batch`]
    /// records none for it.
    pub fn preload(&mut self, records: Vec<(Vec<f64>, Record)>) {
        for (u, r) in records {
            if self.space.admits(&u).is_err() {
                continue;
            }
            let key = Self::key(&u);
            if self.cache.contains_key(&key) {
                continue;
            }
            self.cache.insert(key, r.outcome.clone());
            self.history.push(r);
        }
    }
}
