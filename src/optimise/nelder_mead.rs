//! Nelder–Mead with MATLAB fminsearch's rules (Lagarias et al. 1998):
//! reflection 1, expansion 2, contraction ½, shrink ½; stop when every vertex
//! is within `tol_x` of the best (∞-norm) and every value within `tol_fun`.
//!
//! lgnc's differences, both for bounded design spaces: the simplex lives in
//! normalised coordinates and starts with steps of 5 % of each range (flipped
//! inward at an upper bound) where fminsearch takes 5 % of each start value;
//! points outside the bounds are infeasible (merit +∞, extreme barrier) and
//! are never evaluated.

use super::{Best, Evaluator, Outcome, SearchResult, Stop};

/// Stopping rules (defaults: fminsearch's TolX = TolFun = 1e-4, 200·n iterations and evaluations).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NelderMeadOptions {
    pub tol_x: f64,
    pub tol_fun: f64,
    pub max_iterations: Option<usize>,
    pub max_evaluations: Option<usize>,
    /// Initial step along each axis, as a fraction of the range.
    pub initial_step: f64,
}

impl Default for NelderMeadOptions {
    fn default() -> Self {
        NelderMeadOptions {
            tol_x: 1e-4,
            tol_fun: 1e-4,
            max_iterations: None,
            max_evaluations: None,
            initial_step: 0.05,
        }
    }
}

struct Vertex {
    u: Vec<f64>,
    f: f64,
    outcome: Outcome,
}

/// Minimises `merit(outcome)` from the normalised start `u0`.
pub fn nelder_mead(
    ev: &mut Evaluator<'_>,
    u0: &[f64],
    opts: &NelderMeadOptions,
    merit: &dyn Fn(&Outcome) -> f64,
) -> SearchResult {
    let n = u0.len();
    let max_iter = opts.max_iterations.unwrap_or(200 * n);
    let max_evals = ev.evaluations() + opts.max_evaluations.unwrap_or(200 * n);
    let mut points = vec![u0.to_vec()];
    for i in 0..n {
        let mut u = u0.to_vec();
        let step = if u[i] + opts.initial_step <= 1.0 {
            opts.initial_step
        } else {
            -opts.initial_step
        };
        u[i] += step;
        points.push(u);
    }
    let outcomes = ev.eval_batch(&points);
    let mut simplex: Vec<Vertex> = points
        .into_iter()
        .zip(outcomes)
        .map(|(u, outcome)| Vertex {
            f: merit(&outcome),
            u,
            outcome,
        })
        .collect();

    let mut iterations = 0;
    let stop = loop {
        // Stable sort keeps the older vertex first on ties, as fminsearch does.
        simplex.sort_by(|a, b| a.f.total_cmp(&b.f));
        let best = &simplex[0];
        let spread_f = simplex
            .iter()
            .map(|v| (v.f - best.f).abs())
            .fold(0.0, f64::max);
        let spread_x = simplex
            .iter()
            .flat_map(|v| v.u.iter().zip(&best.u).map(|(a, b)| (a - b).abs()))
            .fold(0.0, f64::max);
        if spread_x <= opts.tol_x && spread_f <= opts.tol_fun {
            break Stop::Converged;
        }
        if iterations >= max_iter {
            break Stop::MaxIterations;
        }
        if ev.stopped() {
            break Stop::Interrupted;
        }
        if ev.evaluations() >= max_evals {
            break Stop::MaxEvaluations;
        }
        iterations += 1;

        let worst = &simplex[n];
        let centroid: Vec<f64> = (0..n)
            .map(|j| simplex[..n].iter().map(|v| v.u[j]).sum::<f64>() / n as f64)
            .collect();
        let along = |t: f64| -> Vec<f64> {
            centroid
                .iter()
                .zip(&worst.u)
                .map(|(c, w)| c + t * (c - w))
                .collect()
        };
        let try_point = |ev: &mut Evaluator<'_>, u: Vec<f64>| {
            let outcome = ev.eval(&u);
            Vertex {
                f: merit(&outcome),
                u,
                outcome,
            }
        };
        let reflected = try_point(ev, along(1.0));
        let replacement = if reflected.f < simplex[0].f {
            let expanded = try_point(ev, along(2.0));
            Some(if expanded.f < reflected.f {
                expanded
            } else {
                reflected
            })
        } else if reflected.f < simplex[n - 1].f {
            Some(reflected)
        } else if reflected.f < simplex[n].f {
            let outside = try_point(ev, along(0.5));
            (outside.f <= reflected.f).then_some(outside)
        } else {
            let inside = try_point(ev, along(-0.5));
            (inside.f < simplex[n].f).then_some(inside)
        };
        match replacement {
            Some(v) => simplex[n] = v,
            None => {
                let best_u = simplex[0].u.clone();
                let shrunk: Vec<Vec<f64>> = simplex[1..]
                    .iter()
                    .map(|v| {
                        best_u
                            .iter()
                            .zip(&v.u)
                            .map(|(b, x)| b + 0.5 * (x - b))
                            .collect()
                    })
                    .collect();
                let outcomes = ev.eval_batch(&shrunk);
                for (slot, (u, outcome)) in simplex[1..]
                    .iter_mut()
                    .zip(shrunk.into_iter().zip(outcomes))
                {
                    *slot = Vertex {
                        f: merit(&outcome),
                        u,
                        outcome,
                    };
                }
            }
        }
    };
    finish(
        ev,
        &simplex[0].u,
        &simplex[0].outcome,
        simplex[0].f,
        iterations,
        stop,
    )
}

/// The search result for a best vertex; no feasible point when its merit is
/// +∞ or a phase-one merit (an infeasible best).
pub(crate) fn finish(
    ev: &Evaluator<'_>,
    u: &[f64],
    outcome: &Outcome,
    f: f64,
    iterations: usize,
    stop: Stop,
) -> SearchResult {
    if f.is_finite() && !matches!(outcome, Outcome::Infeasible { .. }) {
        SearchResult {
            best: Some(Best {
                x: ev.space.to_physical(u),
                outcome: outcome.clone(),
            }),
            iterations,
            stop,
        }
    } else {
        SearchResult {
            best: None,
            iterations,
            stop: Stop::NoFeasiblePoint,
        }
    }
}
