//! Generalised pattern search with MATLAB patternsearch's semantics: the 2n
//! positive basis `[I, −I]` polled in that order, the first improving point
//! accepted, mesh ×2 after a success and ×½ after a failure; bounds and
//! linear inequalities make points infeasible, and near an active linear
//! constraint the poll set gains directions tangent to it (Lewis & Torczon
//! 2000), so the search can slide along the constraint.
//!
//! The poll set is evaluated in chunks of [`PatternOptions::poll_batch`]
//! points (default 2), each chunk in parallel and scanned in order, and the
//! poll stops at the first chunk holding a success. That yields exactly the
//! iterates of MATLAB's opportunistic consecutive poll whatever the chunk
//! and the number of threads; a chunk costs at most `poll_batch − 1`
//! evaluations past the first success (the cache keeps revisits free). The
//! chunk is fixed rather than the number of threads, so that the
//! evaluations — and, under nonlinear constraints, the best feasible point
//! among them — are the same with `-j 1` and `-j 32`.
//! lgnc's difference: the mesh lives in normalised coordinates and starts at
//! a quarter of each range (MATLAB's InitialMeshSize = 1 is in raw units).

use super::{nelder_mead::finish, Evaluator, Outcome, SearchResult, Stop};

/// Stopping rules and mesh parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatternOptions {
    pub initial_mesh: f64,
    /// Stop when the mesh is smaller than this (MATLAB MeshTolerance 1e-6).
    pub mesh_tolerance: f64,
    /// Stop when a successful step is smaller than `tol_x` and improves by less than `tol_fun`.
    pub tol_x: f64,
    pub tol_fun: f64,
    pub expansion: f64,
    pub contraction: f64,
    /// Defaults: 100·n iterations and 2000·n evaluations (MATLAB's).
    pub max_iterations: Option<usize>,
    pub max_evaluations: Option<usize>,
    /// Poll points evaluated at once, in parallel; the poll stops at the
    /// first chunk holding a success. A fixed number, so that the
    /// evaluations do not depend on the number of threads.
    pub poll_batch: usize,
}

impl Default for PatternOptions {
    fn default() -> Self {
        PatternOptions {
            initial_mesh: 0.25,
            mesh_tolerance: 1e-6,
            tol_x: 1e-6,
            tol_fun: 1e-6,
            expansion: 2.0,
            contraction: 0.5,
            max_iterations: None,
            max_evaluations: None,
            poll_batch: 2,
        }
    }
}

/// Minimises `merit(outcome)` from the normalised start `u0`.
pub fn pattern_search(
    ev: &mut Evaluator<'_>,
    u0: &[f64],
    opts: &PatternOptions,
    merit: &dyn Fn(&Outcome) -> f64,
) -> SearchResult {
    let n = u0.len();
    let max_iter = opts.max_iterations.unwrap_or(100 * n);
    let max_evals = ev.evaluations() + opts.max_evaluations.unwrap_or(2000 * n);
    let mut u = u0.to_vec();
    let mut outcome = ev.eval(&u);
    let mut f = merit(&outcome);
    let mut mesh = opts.initial_mesh;
    let mut iterations = 0;
    let stop = loop {
        if mesh < opts.mesh_tolerance {
            break Stop::MeshTolerance;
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
        let dirs = poll_directions(ev, &u, mesh);
        let trial: Vec<Vec<f64>> = dirs
            .iter()
            .map(|d| u.iter().zip(d).map(|(u, d)| u + mesh * d).collect())
            .collect();
        let mut success = None;
        for chunk in trial.chunks(opts.poll_batch.max(1)) {
            let outcomes = ev.eval_batch(chunk);
            success = chunk
                .iter()
                .zip(outcomes)
                .map(|(t, o)| (merit(&o), t.clone(), o))
                .find(|(ft, _, _)| *ft < f);
            if success.is_some() {
                break;
            }
        }
        match success {
            Some((ft, t, o)) => {
                let step = t
                    .iter()
                    .zip(&u)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                let gain = f - ft;
                (u, outcome, f) = (t, o, ft);
                if step < opts.tol_x && gain < opts.tol_fun {
                    break Stop::Converged;
                }
                mesh = (mesh * opts.expansion).min(1.0);
            }
            None => mesh *= opts.contraction,
        }
    };
    finish(ev, &u, &outcome, f, iterations, stop)
}

/// `[e_1 … e_n, −e_1 … −e_n]`, plus, when linear constraints are active
/// within the mesh size, ± the unit directions projected onto their common
/// tangent space.
fn poll_directions(ev: &Evaluator<'_>, u: &[f64], mesh: f64) -> Vec<Vec<f64>> {
    let n = u.len();
    let unit = |i: usize, s: f64| {
        let mut d = vec![0.0; n];
        d[i] = s;
        d
    };
    let mut dirs: Vec<Vec<f64>> = (0..n)
        .map(|i| unit(i, 1.0))
        .chain((0..n).map(|i| unit(i, -1.0)))
        .collect();
    let normals = orthonormal(ev.space.active_normals(u, mesh));
    if normals.is_empty() || normals.len() >= n {
        return dirs;
    }
    for i in 0..n {
        let mut d = unit(i, 1.0);
        for nv in &normals {
            let dot: f64 = d.iter().zip(nv).map(|(a, b)| a * b).sum();
            d.iter_mut().zip(nv).for_each(|(a, b)| *a -= dot * b);
        }
        let norm = d.iter().map(|a| a * a).sum::<f64>().sqrt();
        if norm > 1e-8 {
            let d: Vec<f64> = d.iter().map(|a| a / norm).collect();
            dirs.push(d.iter().map(|a| -a).collect());
            dirs.push(d);
        }
    }
    dirs
}

/// Gram–Schmidt, dropping dependent vectors.
fn orthonormal(vs: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    let mut out: Vec<Vec<f64>> = Vec::new();
    for mut v in vs {
        for q in &out {
            let dot: f64 = v.iter().zip(q).map(|(a, b)| a * b).sum();
            v.iter_mut().zip(q).for_each(|(a, b)| *a -= dot * b);
        }
        let norm = v.iter().map(|a| a * a).sum::<f64>().sqrt();
        if norm > 1e-10 {
            out.push(v.iter().map(|a| a / norm).collect());
        }
    }
    out
}
