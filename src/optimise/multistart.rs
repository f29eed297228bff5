//! Multi-start: seeded Latin-hypercube starts, each refined by a local search
//! in parallel with its own cache; the best run wins, ties to the earlier start.

use rayon::prelude::*;

use super::{better, Evaluator, Objective, Record, SearchResult, Space, SplitMix64};

/// Draws per start to find one that satisfies the linear constraints.
const MAX_DRAWS: usize = 1000;

/// `count` normalised points of a Latin hypercube (one per stratum in each
/// variable), seeded. A point violating a linear constraint is redrawn
/// uniformly (up to 1000 times, then dropped), so the design stays
/// space-filling where the constraints allow.
pub fn latin_hypercube(space: &Space, count: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = SplitMix64::new(seed);
    let n = space.dim();
    let mut columns: Vec<Vec<f64>> = Vec::with_capacity(n);
    for _ in 0..n {
        let mut perm: Vec<usize> = (0..count).collect();
        for i in (1..count).rev() {
            perm.swap(i, rng.below(i + 1));
        }
        columns.push(
            perm.iter()
                .map(|&k| (k as f64 + rng.next_f64()) / count as f64)
                .collect(),
        );
    }
    let mut out = Vec::with_capacity(count);
    for i in 0..count {
        let mut u: Vec<f64> = columns.iter().map(|c| c[i]).collect();
        let mut draws = 0;
        while space.admits(&u).is_err() && draws < MAX_DRAWS {
            u = (0..n).map(|_| rng.next_f64()).collect();
            draws += 1;
        }
        if space.admits(&u).is_ok() {
            out.push(u);
        }
    }
    out
}

/// One local run of a multi-start.
#[derive(Debug, Clone)]
pub struct Run {
    pub start: Vec<f64>,
    pub result: SearchResult,
    pub history: Vec<Record>,
}

/// Runs `search` from each normalised start (in parallel) and returns the
/// runs in start order with the index of the best.
pub fn multi_start(
    space: &Space,
    objective: &dyn Objective,
    starts: &[Vec<f64>],
    search: &(dyn Fn(&mut Evaluator<'_>, &[f64]) -> SearchResult + Sync),
) -> (Vec<Run>, Option<usize>) {
    multi_start_with(space, objective, starts, search, &|_, _| {})
}

/// [`multi_start`], calling `on_done(i, run)` as soon as the run from
/// `starts[i]` ends (from a worker thread, so in any order).
pub fn multi_start_with(
    space: &Space,
    objective: &dyn Objective,
    starts: &[Vec<f64>],
    search: &(dyn Fn(&mut Evaluator<'_>, &[f64]) -> SearchResult + Sync),
    on_done: &(dyn Fn(usize, &Run) + Sync),
) -> (Vec<Run>, Option<usize>) {
    let runs: Vec<Run> = starts
        .par_iter()
        .enumerate()
        .map(|(i, u0)| {
            let mut ev = Evaluator::new(space, objective);
            let result = search(&mut ev, u0);
            let run = Run {
                start: u0.clone(),
                result,
                history: ev.history,
            };
            on_done(i, &run);
            run
        })
        .collect();
    let mut best: Option<usize> = None;
    for (i, r) in runs.iter().enumerate() {
        let Some(b) = &r.result.best else { continue };
        let wins = match best.and_then(|j| runs[j].result.best.as_ref()) {
            None => true,
            Some(cur) => better(&b.outcome, &cur.outcome),
        };
        if wins {
            best = Some(i);
        }
    }
    (runs, best)
}
