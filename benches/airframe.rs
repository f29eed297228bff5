//! Benchmarks of the A220-300 stick model (stdlib/a220_300.lgn, MLM, gear
//! as point masses): mesh + mass build-up + assembly of K and M, the
//! dense shifted-Cholesky eigen-solution of the whole spectrum, the subspace
//! iteration for the modes ≤ 100 Hz, and the whole modal analysis.
//! Run with `cargo bench --bench airframe`.

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use lgnc::airframe::{self, build, eigen, mass, Options};
use lgnc::model::AircraftDef;

fn benches(c: &mut Criterion) {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("stdlib/a220_300.lgn");
    let comp = lgnc::compile_paths(&[file]);
    assert!(!comp.has_errors());
    let model = &comp.model;
    let id = model.find_def::<AircraftDef>("a220_300").expect("aircraft");
    let def = model.get(model.get(id).airframe);
    let extra: Vec<_> = airframe::gear_points(model, id)
        .into_iter()
        .map(|g| g.1)
        .collect();
    let config = def.configs.iter().find(|c| c.name == "MLM");
    let assemble = || {
        let mut mesh = build::mesh(def, 1).expect("mesh");
        let load = mass::load(def, &mesh, config, &extra, &mass::A220_CABIN).expect("masses");
        mesh.structure.masses = load.masses;
        let dofs = mesh.structure.dofs();
        let (k, m) = mesh.structure.assemble(&dofs);
        (k, m, dofs.count)
    };
    let mut group = c.benchmark_group("a220_mlm");
    group.sample_size(10);
    group.bench_function("mesh_masses_assembly", |b| b.iter(assemble));
    let (k, m, n) = assemble();
    group.bench_function("eigen_shifted_cholesky", |b| {
        b.iter(|| eigen::solve(&k, &m, n, airframe::analysis::SHIFT).expect("solves"))
    });
    let w = 2.0 * std::f64::consts::PI * 100.0;
    group.bench_function("eigen_subspace_to_100_hz", |b| {
        b.iter(|| eigen::solve_up_to(&k, &m, n, airframe::analysis::SHIFT, w * w).expect("solves"))
    });
    let opts = Options {
        config: Some("MLM".into()),
        extra: extra.clone(),
        ..Options::default()
    };
    group.bench_function("modal_analysis", |b| {
        b.iter(|| airframe::analyse(def, &opts).expect("analysis"))
    });
    group.finish();
}

criterion_group!(airframe_benches, benches);
criterion_main!(airframe_benches);
