//! Benchmarks of the network algebra: the admittance and positive-realness
//! certificate of a degree-10 function, the admittance of the stdlib
//! layouts, and state-space lowering. Run with `cargo bench --bench network`.

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion};
use lgnc::algebra::{Poly, Rational};

/// A degree-10 PR function: a ladder of five spring–damper–inerter sections.
fn degree_ten() -> Rational {
    let mut den = Poly::constant(1.0);
    let mut num = Poly::constant(1.0);
    for k in 1..=5 {
        let w = k as f64 * 3.0;
        den = &den * &Poly::new(vec![w * w, 0.2 * w, 1.0]);
        num = &num * &Poly::new(vec![1.2 * w * w, 0.5 * w, 1.0]);
    }
    Rational::new(num, den)
}

fn benches(c: &mut Criterion) {
    let q = degree_ten();
    c.bench_function("pr_certify_degree_10", |b| {
        b.iter(|| lgnc::pr::certify(std::hint::black_box(&q)))
    });
    c.bench_function("lower_degree_10", |b| {
        b.iter(|| lgnc::lower::state_space(std::hint::black_box(&q)))
    });
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/layouts.lgn");
    let comp = lgnc::compile_paths(&[file]);
    let syn1 = comp.model.find_def("Syn1_opt").expect("Syn1_opt");
    c.bench_function("admittance_syn1", |b| {
        b.iter(|| lgnc::network::network_admittance(&comp.model, syn1, &[]))
    });
    c.bench_function("admittance_and_certify_syn1", |b| {
        b.iter(|| {
            let q = lgnc::network::network_admittance(&comp.model, syn1, &[]).expect("linear");
            lgnc::pr::certify(&q)
        })
    });
    let bridge =
        lgnc::compile_paths(&[Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/bridge.lgn")]);
    let id = bridge.model.find_def("Bridge").expect("Bridge");
    let vals = [Some(1e5), Some(2e5), Some(300.0), Some(1e3), Some(5e3)];
    c.bench_function("admittance_bridge_netlist", |b| {
        b.iter(|| lgnc::network::network_admittance(&bridge.model, id, &vals))
    });
    c.bench_function("check_stdlib_a220", |b| {
        b.iter(|| {
            lgnc::compile_paths(
                &[Path::new(env!("CARGO_MANIFEST_DIR")).join("stdlib/a220_300.lgn")],
            )
        })
    });
}

criterion_group!(network, benches);
criterion_main!(network);
