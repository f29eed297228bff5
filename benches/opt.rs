//! Benchmark of a 625-point DOE (25 × 25 over F0 and C0, Figure 5.1's grid)
//! through the study machinery — basis once, points in parallel — on the
//! rigid modal fixture (0.5 s records at tolerance 1e-2), of one evaluation
//! on it, and of the thesis's own grid (`examples/thesis/op_doe.lgn`: the
//! fully flexible A220, Case 4, tolerance 1e-3) on all cores. The full
//! thesis study is timed by `lgnc report` itself. Run with
//! `cargo bench --bench opt`.

use std::path::Path;
use std::sync::atomic::AtomicBool;

use criterion::{criterion_group, criterion_main, Criterion};
use lgnc::model::ItemDef;
use lgnc::optimise::{
    full_factorial, simulator, BasisCache, Evaluator, Objective, StudyObjective, StudyProblem,
};

fn benches(c: &mut Criterion) {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/opt/rigid_studies.lgn");
    let comp = lgnc::compile_paths(&[file]);
    assert!(!comp.has_errors(), "fixture compiles");
    let id = comp.model.find_def("op_grid").expect("study");
    let ItemDef::Study(study) = &comp.model.item(id).def else {
        panic!("op_grid is a study")
    };
    let problem = StudyProblem::new(study);
    let mut cache = BasisCache::default();
    let sim = simulator(&comp.model, id, &mut cache).expect("simulator");
    let stop = AtomicBool::new(false);
    let tick = || {};
    let grid = full_factorial(&problem.space, &[25, 25]);
    let mut g = c.benchmark_group("opt");
    g.sample_size(10);
    g.bench_function("doe_625_rigid", |b| {
        b.iter(|| {
            let objective = StudyObjective::new(&problem, sim.as_ref(), &stop, &tick);
            let mut ev = Evaluator::new(&problem.space, &objective);
            ev.eval_batch(&grid).len()
        })
    });
    g.bench_function("one_evaluation_rigid", |b| {
        let objective = StudyObjective::new(&problem, sim.as_ref(), &stop, &tick);
        b.iter(|| objective.evaluate(std::hint::black_box(&[12000.0, 27500.0])))
    });
    g.finish();

    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/thesis/op_doe.lgn");
    let comp = lgnc::compile_paths(&[file]);
    assert!(!comp.has_errors(), "the thesis study compiles");
    let id = comp.model.find_def("op_doe").expect("study");
    let ItemDef::Study(study) = &comp.model.item(id).def else {
        panic!("op_doe is a study")
    };
    let problem = StudyProblem::new(study);
    let mut cache = BasisCache::default();
    let sim = simulator(&comp.model, id, &mut cache).expect("simulator");
    let grid = full_factorial(&problem.space, &[25, 25]);
    let mut g = c.benchmark_group("thesis");
    g.sample_size(10);
    g.bench_function("op_doe_625_a220", |b| {
        b.iter(|| {
            let objective = StudyObjective::new(&problem, sim.as_ref(), &stop, &tick);
            let mut ev = Evaluator::new(&problem.space, &objective);
            ev.eval_batch(&grid).len()
        })
    });
    g.finish();
}

criterion_group!(opt, benches);
criterion_main!(opt);
