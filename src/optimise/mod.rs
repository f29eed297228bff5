//! Optimisers and sampling over design variables: Nelder–Mead (MATLAB
//! fminsearch's rules), generalised pattern search (MATLAB patternsearch's
//! semantics), an augmented-Lagrangian wrapper for nonlinear constraints,
//! multi-start and full-factorial grids.
//!
//! The algorithms see a [`Problem`]: bounds, optional log scaling, linear
//! inequalities and an [`Objective`] whose evaluation may fail. A failed or
//! infeasible evaluation is an [`Outcome::Infeasible`] with its reason; the
//! searches rank it after every feasible point and never give it a finite cost.
//!
//! All searches run in *normalised coordinates*: each variable's bounds map to
//! [0, 1] (log10-linearly for `log` variables), so tolerances are fractions of
//! the range and a stiffness spanning 6e5 .. 1e9 N/m is searched evenly.
//! Batches of points are evaluated in parallel and consumed in a fixed order,
//! so a result depends on the seed, never on the number of threads.

mod auglag;
mod calibrate;
mod design;
mod evaluator;
mod grid;
mod lsq;
mod merge;
mod multistart;
mod nelder_mead;
mod objective;
mod pattern;
mod report;
mod rng;
mod run;
mod shard;
mod simulator;
mod space;
mod study;

pub use auglag::InnerSearch;
pub use auglag::{augmented_lagrangian, AugLagOptions};
pub use calibrate::{calibrate, Calibration, ChannelFit};
pub use design::bind_design;
pub use evaluator::{Evaluator, Record};
pub use grid::{full_factorial, grid_axis};
pub use lsq::{levenberg_marquardt, LsqOptions, LsqResult, LsqStop};
pub use merge::{merge_shards, parse_shard, Merged, ParsedShard, ShardFile};
pub use multistart::{latin_hypercube, multi_start, multi_start_with, Run};
pub use nelder_mead::{nelder_mead, NelderMeadOptions};
pub use objective::{Failure, Landing, PointDetail, Simulate, StudyObjective};
pub use pattern::{pattern_search, PatternOptions};
pub use report::{
    aggregate_starts, json_number, on_bounds, CaseReport, OnBound, OptReport, PointReport,
    RunReport, ShardHeader, ShardLine, ShardStudy, ShardUnit, Side, SweepReport, SHARD_FORMAT,
};
pub use rng::SplitMix64;
pub use run::{local_search, run_study, run_study_from, StudyRun};
pub use shard::Shard;
pub use simulator::{simulator, BasisCache};
pub use space::{LinearConstraint, Space, Variable};
pub use study::{MetricValues, NonlinearConstraint, StudyProblem};

/// The result of evaluating the objective at one point.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// A finite cost and the nonlinear constraint values (`g_i(x) <= 0` is satisfied).
    Feasible { cost: f64, constraints: Vec<f64> },
    /// No usable cost: the simulation failed, the strut bottomed, a bound or a
    /// linear constraint was violated. The reason is kept for reports.
    /// `shortfall` in (0, 1] grades how far from feasible the point is, where
    /// that can be measured (a strut that bottoms early falls further short
    /// than one that bottoms late): a search that has found no feasible
    /// point yet moves towards smaller shortfalls ([`PHASE_ONE`]).
    Infeasible {
        reason: String,
        shortfall: Option<f64>,
    },
}

impl Outcome {
    /// The cost, if feasible.
    pub fn cost(&self) -> Option<f64> {
        match self {
            Outcome::Feasible { cost, .. } => Some(*cost),
            Outcome::Infeasible { .. } => None,
        }
    }

    /// Largest constraint violation (0 when every `g_i <= 0`), if feasible.
    pub fn violation(&self) -> Option<f64> {
        match self {
            Outcome::Feasible { constraints, .. } => {
                Some(constraints.iter().fold(0.0_f64, |m, &g| m.max(g)))
            }
            Outcome::Infeasible { .. } => None,
        }
    }
}

/// What an optimiser minimises: called with physical (not normalised) values.
pub trait Objective: Sync {
    fn evaluate(&self, x: &[f64]) -> Outcome;

    /// The outcome at `x`, or `None` when the run has been stopped (Ctrl-C)
    /// and `x` was not simulated: such a point is neither cached nor in the
    /// history, and the searches end.
    fn try_evaluate(&self, x: &[f64]) -> Option<Outcome> {
        Some(self.evaluate(x))
    }

    /// Whether the run has been stopped: no new point will be simulated.
    fn stopped(&self) -> bool {
        false
    }
}

impl<F: Fn(&[f64]) -> Outcome + Sync> Objective for F {
    fn evaluate(&self, x: &[f64]) -> Outcome {
        self(x)
    }
}

/// A search problem: the space plus the objective.
pub struct Problem<'a> {
    pub space: Space,
    pub objective: &'a dyn Objective,
}

/// The best point a search found.
#[derive(Debug, Clone, PartialEq)]
pub struct Best {
    /// Physical values.
    pub x: Vec<f64>,
    pub outcome: Outcome,
}

/// Why a search stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// Step and function tolerances met.
    Converged,
    /// The mesh (pattern search) shrank below its tolerance.
    MeshTolerance,
    MaxIterations,
    MaxEvaluations,
    /// No feasible point was ever found.
    NoFeasiblePoint,
    /// The run was stopped (Ctrl-C) before the search ended.
    Interrupted,
}

impl Stop {
    pub fn describe(self) -> &'static str {
        match self {
            Stop::Converged => "step and function tolerances met",
            Stop::MeshTolerance => "mesh size below tolerance",
            Stop::MaxIterations => "iteration limit reached",
            Stop::MaxEvaluations => "evaluation limit reached",
            Stop::NoFeasiblePoint => "no feasible point found",
            Stop::Interrupted => "interrupted",
        }
    }
}

/// A finished search.
#[derive(Debug, Clone)]
pub struct SearchResult {
    /// `None` when no feasible point was found.
    pub best: Option<Best>,
    pub iterations: usize,
    pub stop: Stop,
}

/// Ranks outcomes: feasible before infeasible; among feasible, lower
/// violation of the nonlinear constraints first, then lower cost.
pub(crate) fn better(a: &Outcome, b: &Outcome) -> bool {
    match (a, b) {
        (Outcome::Feasible { .. }, Outcome::Infeasible { .. }) => true,
        (Outcome::Infeasible { .. }, _) => false,
        (Outcome::Feasible { cost: ca, .. }, Outcome::Feasible { cost: cb, .. }) => {
            let (va, vb) = (a.violation().unwrap_or(0.0), b.violation().unwrap_or(0.0));
            if va > 0.0 || vb > 0.0 {
                va < vb || (va == vb && ca < cb)
            } else {
                ca < cb
            }
        }
    }
}

/// The merit of a graded infeasible point: above every cost, so that any
/// feasible point wins, and ordered by shortfall, so that a search started
/// where every point bottoms still has a direction to go (a phase one, as in
/// two-phase methods; MATLAB's searches have none and stall there). Costs
/// must stay below this for it to work, which Eq. 3.36-like objectives do
/// by many orders of magnitude. The point itself stays infeasible: it never
/// gets a cost, in a report or in the history.
pub const PHASE_ONE: f64 = 1e15;

/// The merit of an infeasible outcome: [`PHASE_ONE`] graded by its
/// shortfall, +∞ when it has none.
pub fn infeasible_merit(o: &Outcome) -> f64 {
    match o {
        Outcome::Infeasible {
            shortfall: Some(s), ..
        } if s.is_finite() => PHASE_ONE * (1.0 + s.clamp(0.0, 1.0)),
        _ => f64::INFINITY,
    }
}

/// The merit of a search without multipliers (extreme barrier): the cost
/// of a point that satisfies every constraint, [`infeasible_merit`] for an
/// infeasible one, +∞ for one that violates a nonlinear constraint.
pub fn extreme_barrier(o: &Outcome) -> f64 {
    match o.violation() {
        Some(v) if v <= 0.0 => o.cost().unwrap_or(f64::INFINITY),
        Some(_) => f64::INFINITY,
        None => infeasible_merit(o),
    }
}
