//! Benchmarks of one touchdown, Case 4 with the OP struts, tolerance 1e-3,
//! 0.7 s: on the flexible modal fixture (three modes below 100 Hz), with and
//! without sampling the output at 1000 Hz; and on the A220 stick model
//! (fully flexible, the 57 modes ≤ 100 Hz) as an optimiser sees it — the
//! modal basis computed once, then per landing the static equilibrium, the
//! integration and the metrics — the modal analysis alone, and one
//! evaluation of the right-hand side.
//! Run with `cargo bench --bench sim`.

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use lgnc::sim::integrator::{integrate, OdeSystem};
use lgnc::sim::{prepare, prepare_def, run, study_basis, SimOptions};

fn benches(c: &mut Criterion) {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/sim/flexible.lgn");
    let comp = lgnc::compile_paths(&[file]);
    assert!(!comp.has_errors(), "fixture compiles");
    let id = comp.model.find_def("flex_case4").expect("study");
    let p = prepare(&comp.model, id, &SimOptions::default()).expect("prepares");
    c.bench_function("sim_case4_flexible_integrate", |b| {
        b.iter(|| {
            let mut sys = p.aircraft.clone();
            integrate(&mut sys, 0.0, &p.y0, p.duration_s, &p.params, |_| {}).expect("integrates")
        })
    });
    c.bench_function("sim_case4_flexible_with_output", |b| {
        b.iter(|| run(std::hint::black_box(&p)).expect("runs"))
    });

    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/tail_down_op.lgn");
    let comp = lgnc::compile_paths(&[file]);
    assert!(!comp.has_errors(), "example compiles");
    let id = comp.model.find_def("tail_down_op").expect("study");
    let sd = comp.model.get(id);
    let o = SimOptions::default();
    let mut g = c.benchmark_group("a220");
    g.sample_size(10);
    g.bench_function("sim_a220_case4_modal_basis", |b| {
        b.iter(|| study_basis(&comp.model, sd, &o).expect("basis"))
    });
    let basis = study_basis(&comp.model, sd, &o).expect("basis");
    g.bench_function("sim_a220_case4_landing", |b| {
        b.iter(|| {
            let p = prepare_def(&comp.model, sd, &o, Some(&basis)).expect("prepares");
            run(&p).expect("runs")
        })
    });
    let p = prepare_def(&comp.model, sd, &o, Some(&basis)).expect("prepares");
    g.bench_function("sim_a220_case4_rhs", |b| {
        let mut sys = p.aircraft.clone();
        let mut dy = vec![0.0; p.y0.len()];
        b.iter(|| {
            sys.rhs(std::hint::black_box(&p.y0), &mut dy)
                .expect("evaluates")
        })
    });
    g.finish();
}

criterion_group!(sim, benches);
criterion_main!(sim);
