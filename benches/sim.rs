//! Benchmark of one touchdown: Case 4 on the flexible modal fixture (three
//! modes below the 100 Hz cut-off, OP struts), tolerance 1e-3, 0.7 s, with
//! and without sampling the output at 1000 Hz. Run with
//! `cargo bench --bench sim`.

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use lgnc::sim::integrator::integrate;
use lgnc::sim::{prepare, run, SimOptions};

fn benches(c: &mut Criterion) {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/sim/flexible.lgn");
    let comp = lgnc::compile_paths(&[file]);
    assert!(!comp.has_errors(), "fixture compiles");
    let id = comp.model.find("flex_case4").expect("study");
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
}

criterion_group!(sim, benches);
criterion_main!(sim);
