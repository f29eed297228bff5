//! The optimisers on standard test problems with known optima.

use lgnc::optimise::{
    augmented_lagrangian, extreme_barrier, full_factorial, latin_hypercube, multi_start,
    nelder_mead, pattern_search, AugLagOptions, Evaluator, LinearConstraint, NelderMeadOptions,
    Outcome, PatternOptions, SearchResult, Space, Variable,
};

fn var(name: &str, lo: f64, hi: f64) -> Variable {
    Variable {
        name: name.into(),
        lo,
        hi,
        log: false,
    }
}

fn plain(cost: f64) -> Outcome {
    Outcome::Feasible {
        cost,
        constraints: Vec::new(),
    }
}

fn rosenbrock(x: &[f64]) -> Outcome {
    plain(100.0 * (x[1] - x[0] * x[0]).powi(2) + (1.0 - x[0]).powi(2))
}

fn best_x(r: &SearchResult) -> Vec<f64> {
    r.best.as_ref().expect("a feasible optimum").x.clone()
}

fn assert_near(x: &[f64], want: &[f64], tol: f64) {
    for (a, b) in x.iter().zip(want) {
        assert!((a - b).abs() <= tol, "{x:?} vs {want:?} (tol {tol})");
    }
}

#[test]
fn nelder_mead_finds_the_rosenbrock_valley_minimum() {
    let space = Space::new(vec![var("x", -2.0, 2.0), var("y", -2.0, 2.0)]);
    let f = rosenbrock;
    let mut ev = Evaluator::new(&space, &f);
    let opts = NelderMeadOptions {
        tol_x: 1e-9,
        tol_fun: 1e-12,
        max_iterations: Some(2000),
        max_evaluations: Some(4000),
        ..Default::default()
    };
    let u0 = space.to_unit(&[-1.2, 1.0]);
    let r = nelder_mead(&mut ev, &u0, &opts, &extreme_barrier);
    // tol_x 1e-9 of a range of 4: the minimum (1, 1) to 1e-6.
    assert_near(&best_x(&r), &[1.0, 1.0], 1e-6);
}

#[test]
fn nelder_mead_defaults_stop_at_fminsearch_tolerances() {
    let space = Space::new(vec![var("x", -2.0, 2.0), var("y", -2.0, 2.0)]);
    let f = |x: &[f64]| plain((x[0] - 0.3).powi(2) + (x[1] + 0.4).powi(2));
    let mut ev = Evaluator::new(&space, &f);
    let r = nelder_mead(
        &mut ev,
        &[0.5, 0.5],
        &NelderMeadOptions::default(),
        &extreme_barrier,
    );
    // TolX 1e-4 in normalised units is 4e-4 here.
    assert_near(&best_x(&r), &[0.3, -0.4], 4e-4);
    assert!(ev.evaluations() <= 400, "200·n evaluations at most");
}

#[test]
fn pattern_search_stops_on_an_active_bound() {
    let space = Space::new(vec![var("x", 0.0, 2.0), var("y", 0.0, 2.0)]);
    let f = |x: &[f64]| plain((x[0] - 3.0).powi(2) + (x[1] + 1.0).powi(2));
    let mut ev = Evaluator::new(&space, &f);
    let r = pattern_search(
        &mut ev,
        &[0.3, 0.7],
        &PatternOptions::default(),
        &extreme_barrier,
    );
    // The lattice from (0.3, 0.7) need not contain the bound; the search stops
    // within two final meshes (< 2 · 1e-6 normalised, 4e-6 here) of it.
    assert_near(&best_x(&r), &[2.0, 0.0], 4e-6);
}

#[test]
fn pattern_search_slides_along_a_linear_constraint() {
    let mut space = Space::new(vec![var("x", 0.0, 3.0), var("y", 0.0, 3.0)]);
    space.linear.push(LinearConstraint {
        coeffs: vec![1.0, 1.0],
        bound: 2.0,
    });
    let f = |x: &[f64]| plain((x[0] - 2.0).powi(2) + (x[1] - 2.0).powi(2));
    let mut ev = Evaluator::new(&space, &f);
    let u0 = space.to_unit(&[0.2, 0.1]);
    let r = pattern_search(&mut ev, &u0, &PatternOptions::default(), &extreme_barrier);
    assert_near(&best_x(&r), &[1.0, 1.0], 1e-4);
}

#[test]
fn augmented_lagrangian_meets_an_active_nonlinear_constraint() {
    // min x + y subject to x² + y² <= 1: optimum (−1/√2, −1/√2).
    let space = Space::new(vec![var("x", -2.0, 2.0), var("y", -2.0, 2.0)]);
    let f = |x: &[f64]| Outcome::Feasible {
        cost: x[0] + x[1],
        constraints: vec![x[0] * x[0] + x[1] * x[1] - 1.0],
    };
    let want = -std::f64::consts::FRAC_1_SQRT_2;
    let inner_gps = |ev: &mut Evaluator<'_>, u: &[f64], m: &dyn Fn(&Outcome) -> f64| {
        pattern_search(ev, u, &PatternOptions::default(), m)
    };
    let inner_nm = |ev: &mut Evaluator<'_>, u: &[f64], m: &dyn Fn(&Outcome) -> f64| {
        let o = NelderMeadOptions {
            tol_x: 1e-8,
            tol_fun: 1e-10,
            ..Default::default()
        };
        nelder_mead(ev, u, &o, m)
    };
    for inner in [
        &inner_gps as &dyn Fn(&mut Evaluator<'_>, &[f64], &dyn Fn(&Outcome) -> f64) -> SearchResult,
        &inner_nm,
    ] {
        let mut ev = Evaluator::new(&space, &f);
        let r = augmented_lagrangian(&mut ev, &[0.6, 0.7], &AugLagOptions::default(), inner);
        let x = best_x(&r);
        assert_near(&x, &[want, want], 2e-3);
        let g = x[0] * x[0] + x[1] * x[1] - 1.0;
        assert!(g <= 1e-6, "returned point is feasible: g = {g}");
    }
}

#[test]
fn infeasible_points_never_win() {
    // The unconstrained minimum (0.5, 0.5) lies where the "simulation fails".
    let space = Space::new(vec![var("x", 0.0, 1.0), var("y", 0.0, 1.0)]);
    let f = |x: &[f64]| {
        if (x[0] - 0.5).hypot(x[1] - 0.5) < 0.2 {
            Outcome::Infeasible {
                reason: "strut bottomed".into(),
                shortfall: None,
            }
        } else {
            plain((x[0] - 0.5).powi(2) + (x[1] - 0.5).powi(2))
        }
    };
    let mut ev = Evaluator::new(&space, &f);
    let r = pattern_search(
        &mut ev,
        &[0.05, 0.5],
        &PatternOptions::default(),
        &extreme_barrier,
    );
    let x = best_x(&r);
    assert!((x[0] - 0.5).hypot(x[1] - 0.5) >= 0.2 - 1e-9, "{x:?}");
    assert!(r.best.as_ref().is_some_and(|b| b.outcome.cost().is_some()));
    assert!(ev.history.iter().any(
        |r| matches!(&r.outcome, Outcome::Infeasible { reason, .. } if reason == "strut bottomed")
    ));
}

#[test]
fn the_poll_batch_changes_the_evaluations_but_not_the_iterates() {
    // A 4-D quadratic with unequal curvatures, whose successes come at
    // every position of the poll set.
    let space = Space::new((0..4).map(|i| var(&format!("x{i}"), -2.0, 2.0)).collect());
    let f = |x: &[f64]| {
        plain(
            x.iter()
                .enumerate()
                .map(|(i, v)| (i + 1) as f64 * (v - 0.3 * i as f64).powi(2))
                .sum(),
        )
    };
    let run = |batch: usize| {
        let mut ev = Evaluator::new(&space, &f);
        let opts = PatternOptions {
            poll_batch: batch,
            ..PatternOptions::default()
        };
        let r = pattern_search(&mut ev, &[0.9, 0.1, 0.5, 0.2], &opts, &extreme_barrier);
        (best_x(&r), r.iterations, ev.evaluations())
    };
    let (x1, it1, n1) = run(1);
    let (x2, it2, n2) = run(2);
    let (xall, itall, nall) = run(usize::MAX);
    assert_eq!(x1, x2, "the iterates must not depend on the batch");
    assert_eq!(x1, xall);
    assert_eq!((it1, it2), (itall, itall));
    assert!(n1 <= n2 && n2 < nall, "evaluations {n1} ≤ {n2} < {nall}");
    assert_near(&x1, &[0.0, 0.3, 0.6, 0.9], 1e-5);
}

#[test]
fn the_cache_never_evaluates_a_point_twice() {
    let space = Space::new(vec![var("x", -1.0, 1.0), var("y", -1.0, 1.0)]);
    let f = |x: &[f64]| plain(x[0].abs() + 2.0 * x[1].abs());
    let mut ev = Evaluator::new(&space, &f);
    pattern_search(
        &mut ev,
        &[0.9, 0.2],
        &PatternOptions::default(),
        &extreme_barrier,
    );
    let mut keys: Vec<Vec<u64>> = ev
        .history
        .iter()
        .map(|r| {
            space
                .to_unit(&r.x)
                .iter()
                .map(|u| (u * 2f64.powi(40)).round() as u64)
                .collect()
        })
        .collect();
    let n = keys.len();
    keys.sort();
    keys.dedup();
    assert_eq!(keys.len(), n, "duplicate evaluations in the history");
}

fn himmelblau(x: &[f64]) -> Outcome {
    plain((x[0] * x[0] + x[1] - 11.0).powi(2) + (x[0] + x[1] * x[1] - 7.0).powi(2))
}

fn run_multistart(threads: usize) -> (Vec<f64>, Vec<Vec<f64>>) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool");
    pool.install(|| {
        let space = Space::new(vec![var("x", -5.0, 5.0), var("y", -5.0, 5.0)]);
        let f = himmelblau;
        let starts = latin_hypercube(&space, 8, 42);
        let search = |ev: &mut Evaluator<'_>, u: &[f64]| {
            pattern_search(ev, u, &PatternOptions::default(), &extreme_barrier)
        };
        let (runs, best) = multi_start(&space, &f, &starts, &search);
        let best = best.expect("a best run");
        let x = runs[best].result.best.as_ref().expect("feasible").x.clone();
        let hist = runs
            .iter()
            .flat_map(|r| r.history.iter().map(|h| h.x.clone()))
            .collect();
        (x, hist)
    })
}

#[test]
fn multi_start_is_deterministic_whatever_the_thread_count() {
    let (x1, h1) = run_multistart(1);
    let (x2, h2) = run_multistart(2);
    assert_eq!(x1, x2);
    assert_eq!(h1, h2);
    // One of Himmelblau's four minima (all with f = 0).
    assert!(himmelblau(&x1).cost().is_some_and(|c| c < 1e-8), "{x1:?}");
}

#[test]
fn latin_hypercube_has_one_point_per_stratum() {
    let space = Space::new(vec![
        var("a", 0.0, 1.0),
        var("b", 0.0, 1.0),
        var("c", 0.0, 1.0),
    ]);
    let pts = latin_hypercube(&space, 10, 7);
    assert_eq!(pts.len(), 10);
    for d in 0..3 {
        let mut strata: Vec<usize> = pts.iter().map(|p| (p[d] * 10.0).floor() as usize).collect();
        strata.sort();
        assert_eq!(strata, (0..10).collect::<Vec<_>>());
    }
    assert_ne!(latin_hypercube(&space, 10, 8), pts, "the seed matters");
}

#[test]
fn log_variables_are_spread_geometrically() {
    let space = Space::new(vec![Variable {
        name: "k".into(),
        lo: 6e5,
        hi: 1e9,
        log: true,
    }]);
    let mid = space.to_physical(&[0.5])[0];
    assert!((mid / (6e5f64 * 1e9).sqrt() - 1.0).abs() < 1e-12);
    let grid = full_factorial(&space, &[3]);
    let xs: Vec<f64> = grid.iter().map(|u| space.to_physical(u)[0]).collect();
    assert!((xs[0] / 6e5 - 1.0).abs() < 1e-12 && (xs[2] / 1e9 - 1.0).abs() < 1e-12);
    assert!((space.to_unit(&[mid])[0] - 0.5).abs() < 1e-12);
}

#[test]
fn full_factorial_enumerates_every_combination() {
    let space = Space::new(vec![var("a", 0.0, 1.0), var("b", 0.0, 1.0)]);
    let g = full_factorial(&space, &[25, 25]);
    assert_eq!(g.len(), 625);
    assert_eq!(g[0], vec![0.0, 0.0]);
    assert_eq!(g[1], vec![0.0, 1.0 / 24.0]);
    assert_eq!(g[624], vec![1.0, 1.0]);
}

mod studies {
    use lgnc::model::{ItemDef, Metric, StudyDef};
    use lgnc::optimise::{MetricValues, StudyProblem};

    fn study(text: &str) -> StudyDef {
        let c = lgnc::compile_text("study.lgn", text.to_string(), None);
        assert!(!c.has_errors(), "{:?}", c.diagnostics);
        let found = c.model.root_items().find_map(|(_, it)| match &it.def {
            ItemDef::Study(s) => Some(s.clone()),
            _ => None,
        });
        found.expect("a study")
    }

    struct Fixed(f64);
    impl MetricValues for Fixed {
        fn metric(&self, m: Metric) -> Option<f64> {
            match m {
                Metric::PeakForce => Some(self.0),
                Metric::Cost => Some(-1.0),
                _ => Some(0.5),
            }
        }
    }

    const SYN1: &str = include_str!("../examples/syn1_study.lgn");

    #[test]
    fn syn1_constraints_are_nonlinear_and_scaled() {
        let p = StudyProblem::new(&study(SYN1));
        assert_eq!(p.space.dim(), 6);
        assert!(p.space.linear.is_empty());
        assert_eq!(p.nonlinear.len(), 6, "three chains of two links");
        // k1 = k2 = k3 = 3 · 620 000 N/m gives a static stiffness of 620 000 N/m,
        // inside 598 410 .. 673 211; b1 with k1/b1 = (2π · 4 Hz)²; b2 at 9 Hz.
        let k = 3.0 * 620_000.0;
        let w1 = (2.0 * std::f64::consts::PI * 4.0f64).powi(2);
        let w2 = (2.0 * std::f64::consts::PI * 9.0f64).powi(2);
        let x = [k, k, k, 1e4, k / w1, k / w2];
        let g = p.constraints(&x, None);
        assert!(g.iter().all(|&g| g < 0.0), "{g:?}");
        // The lower static-stiffness link, scaled by its constant 598 410 N/m.
        let want = (598_410.0 - 620_000.0) / 598_410.0;
        assert!((g[0] - want).abs() < 1e-12, "{} vs {want}", g[0]);
        // Stiffer springs break the upper link.
        let x = [2.0 * k, k, k, 1e4, k / w1, k / w2];
        assert!(p.constraints(&x, None)[1] > 0.0);
        // The objective: peak_force / 58740 N + dri − 2 · stroke_efficiency.
        let cost = p.cost(&x, &Fixed(58_740.0)).expect("cost");
        assert!((cost - (1.0 + 0.5 - 1.0)).abs() < 1e-12);
    }

    #[test]
    fn affine_design_constraints_become_linear_and_metric_ones_stay_nonlinear() {
        let p = StudyProblem::new(&study(
            "use std::a220_300::a220_300;\nuse std::cases::case4;\nuse std::layouts::L2;\n\
             study s {\n    aircraft = a220_300 with mlg.strut = L2(c1, b1);\n    case = case4;\n\
             vary c1 in 1e3 N*s/m .. 1e6 N*s/m;\n    vary b1 in 10 kg .. 1e4 kg;\n\
             subject to 2 * c1 - 3 N*s/m >= c1 + 100 N*s/m;\n    subject to peak_force < 400 kN;\n}\n",
        ));
        assert_eq!(p.space.linear.len(), 1);
        let lin = &p.space.linear[0];
        // −(2 c1 − 3 − c1 − 100) <= 0  ⇔  −c1 <= −103.
        assert_eq!(lin.coeffs, vec![-1.0, 0.0]);
        assert!((lin.bound + 103.0).abs() < 1e-9);
        assert_eq!(p.nonlinear.len(), 1);
        assert!(p.nonlinear[0].uses_metrics());
        let g = p.constraints(&[1e4, 100.0], Some(&Fixed(440e3)));
        assert!((g[0] - 0.1).abs() < 1e-12, "(440 − 400) / 400 = {}", g[0]);
        assert_eq!(
            p.cost(&[1e4, 100.0], &Fixed(1.0)),
            Some(-1.0),
            "Eq. 3.36 by default"
        );
    }
}

#[test]
fn a_graded_infeasible_start_leads_both_searches_to_the_feasible_optimum() {
    // Everything left of x = 0.7 "bottoms", the earlier the further left;
    // the optimum (0.9, 0.5) is feasible. From (0.1, 0.1) every poll point of
    // the first meshes is infeasible, so only the shortfall shows the way.
    let space = Space::new(vec![var("x", 0.0, 1.0), var("y", 0.0, 1.0)]);
    let graded = |x: &[f64]| {
        if x[0] < 0.7 {
            Outcome::Infeasible {
                reason: "strut bottomed".into(),
                shortfall: Some(0.7 - x[0]),
            }
        } else {
            plain((x[0] - 0.9).powi(2) + (x[1] - 0.5).powi(2))
        }
    };
    let mut ev = Evaluator::new(&space, &graded);
    let r = pattern_search(
        &mut ev,
        &[0.1, 0.1],
        &PatternOptions::default(),
        &extreme_barrier,
    );
    assert_near(&best_x(&r), &[0.9, 0.5], 1e-5);
    let mut ev = Evaluator::new(&space, &graded);
    let r = nelder_mead(
        &mut ev,
        &[0.1, 0.1],
        &NelderMeadOptions::default(),
        &extreme_barrier,
    );
    assert_near(&best_x(&r), &[0.9, 0.5], 1e-3);
    // Without a grade the same start finds nothing, and says so.
    let flat = |x: &[f64]| match graded(x) {
        Outcome::Infeasible { reason, .. } => Outcome::Infeasible {
            reason,
            shortfall: None,
        },
        o => o,
    };
    let mut ev = Evaluator::new(&space, &flat);
    let r = pattern_search(
        &mut ev,
        &[0.1, 0.1],
        &PatternOptions::default(),
        &extreme_barrier,
    );
    assert!(r.best.is_none(), "{:?}", r.stop);
    // The infeasible points keep their reason and no cost.
    assert!(ev
        .history
        .iter()
        .all(|rec| rec.outcome.cost().is_none() == (rec.x[0] < 0.7)));
}

/// Rosenbrock that stops (as Ctrl-C does) after `limit` simulations.
struct Stopping {
    done: std::sync::atomic::AtomicUsize,
    limit: usize,
}

impl lgnc::optimise::Objective for Stopping {
    fn evaluate(&self, x: &[f64]) -> Outcome {
        self.try_evaluate(x).expect("not stopped")
    }

    fn try_evaluate(&self, x: &[f64]) -> Option<Outcome> {
        use std::sync::atomic::Ordering;
        (self.done.fetch_add(1, Ordering::SeqCst) < self.limit).then(|| rosenbrock(x))
    }

    fn stopped(&self) -> bool {
        self.done.load(std::sync::atomic::Ordering::SeqCst) >= self.limit
    }
}

#[test]
fn an_interrupted_search_stops_and_records_only_what_it_simulated() {
    let space = Space::new(vec![var("x", -2.0, 2.0), var("y", -2.0, 2.0)]);
    for limit in [1, 7, 40] {
        let f = Stopping {
            done: Default::default(),
            limit,
        };
        let mut ev = Evaluator::new(&space, &f);
        let r = pattern_search(
            &mut ev,
            &[0.2, 0.3],
            &PatternOptions::default(),
            &extreme_barrier,
        );
        assert_eq!(r.stop, lgnc::optimise::Stop::Interrupted, "limit {limit}");
        assert!(ev.history.len() <= limit, "{} recorded", ev.history.len());
        assert!(
            ev.history
                .iter()
                .all(|rec| matches!(rec.outcome, Outcome::Feasible { .. })),
            "no never-simulated point in the history"
        );
        // The search ends at once: a few batch calls past the stop, no more.
        let calls = f.done.load(std::sync::atomic::Ordering::SeqCst);
        assert!(calls <= limit + 8, "limit {limit}: {calls} calls");
        let f = Stopping {
            done: Default::default(),
            limit,
        };
        let mut ev = Evaluator::new(&space, &f);
        let r = nelder_mead(
            &mut ev,
            &[0.2, 0.3],
            &NelderMeadOptions::default(),
            &extreme_barrier,
        );
        assert_eq!(r.stop, lgnc::optimise::Stop::Interrupted, "limit {limit}");
        assert!(ev.history.len() <= limit);
    }
}
