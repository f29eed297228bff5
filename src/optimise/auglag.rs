//! Nonlinear inequality constraints `g_i(x) <= 0` by the classical
//! (Powell–Hestenes–Rockafellar) augmented Lagrangian: each outer iteration
//! minimises
//!
//! `Φ(x) = f(x) + Σ_i [ρ/2 · max(0, g_i + λ_i/ρ)² − λ_i²/(2ρ)]`
//!
//! with an inner search (pattern search or Nelder–Mead), then updates
//! `λ_i ← max(0, λ_i + ρ g_i)` and multiplies ρ by `penalty_growth` when the
//! violation did not fall below a quarter of the previous one. MATLAB's
//! patternsearch uses a related Lagrangian barrier (Conn, Gould, Toint); the
//! PHR form needs no strictly feasible start. The constraint values should be
//! scaled to order one (the study layer divides by the right-hand side).
//!
//! The answer is the best point evaluated whose violation is within
//! `constraint_tol`, so a returned point is feasible by construction.

use super::{better, Best, Evaluator, Outcome, SearchResult, Stop};

/// Outer-loop settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AugLagOptions {
    pub max_outer: usize,
    /// Largest accepted `g_i` (MATLAB ConstraintTolerance 1e-6).
    pub constraint_tol: f64,
    pub initial_penalty: f64,
    pub penalty_growth: f64,
}

impl Default for AugLagOptions {
    fn default() -> Self {
        AugLagOptions {
            max_outer: 12,
            constraint_tol: 1e-6,
            initial_penalty: 10.0,
            penalty_growth: 10.0,
        }
    }
}

/// An inner search: evaluator, normalised start and merit → result.
pub type InnerSearch<'s> =
    dyn Fn(&mut Evaluator<'_>, &[f64], &dyn Fn(&Outcome) -> f64) -> SearchResult + 's;

/// Minimises the cost subject to the outcomes' constraint values.
pub fn augmented_lagrangian(
    ev: &mut Evaluator<'_>,
    u0: &[f64],
    opts: &AugLagOptions,
    inner: &InnerSearch<'_>,
) -> SearchResult {
    let mut u = u0.to_vec();
    let mut lambda: Vec<f64> = Vec::new();
    let mut rho = opts.initial_penalty;
    let mut last_violation = f64::INFINITY;
    let mut iterations = 0;
    for _ in 0..opts.max_outer {
        let merit = |o: &Outcome| match o {
            Outcome::Feasible { cost, constraints } => {
                let penalty: f64 = constraints
                    .iter()
                    .enumerate()
                    .map(|(i, &g)| {
                        let l = lambda.get(i).copied().unwrap_or(0.0);
                        let t = (g + l / rho).max(0.0);
                        rho / 2.0 * t * t - l * l / (2.0 * rho)
                    })
                    .sum();
                cost + penalty
            }
            Outcome::Infeasible { .. } => super::infeasible_merit(o),
        };
        let r = inner(ev, &u, &merit);
        iterations += r.iterations;
        let Some(best) = r.best else { break };
        u = ev.space.to_unit(&best.x);
        let Outcome::Feasible { constraints, .. } = &best.outcome else {
            break;
        };
        lambda.resize(constraints.len(), 0.0);
        for (l, &g) in lambda.iter_mut().zip(constraints) {
            *l = (*l + rho * g).max(0.0);
        }
        let violation = best.outcome.violation().unwrap_or(f64::INFINITY);
        if violation <= opts.constraint_tol && r.stop != Stop::MaxEvaluations {
            break;
        }
        if violation > 0.25 * last_violation {
            rho *= opts.penalty_growth;
        }
        last_violation = violation;
        if ev.exhausted() {
            break;
        }
    }
    best_feasible(ev, opts.constraint_tol, iterations)
}

/// The evaluated point with the lowest cost among those within `tol`.
fn best_feasible(ev: &Evaluator<'_>, tol: f64, iterations: usize) -> SearchResult {
    let mut best: Option<&super::Record> = None;
    for r in &ev.history {
        let ok = r.outcome.violation().is_some_and(|v| v <= tol);
        if ok && best.is_none_or(|b| better(&r.outcome, &b.outcome)) {
            best = Some(r);
        }
    }
    match best {
        Some(r) => SearchResult {
            best: Some(Best {
                x: r.x.clone(),
                outcome: r.outcome.clone(),
            }),
            iterations,
            stop: Stop::Converged,
        },
        None => SearchResult {
            best: None,
            iterations,
            stop: Stop::NoFeasiblePoint,
        },
    }
}
