//! `lgnc check` of the A220 study files, in-process: parse, resolve, check and
//! elaborate (element values over the design box, struts built at the start
//! point, admittances, targets). Run with `cargo bench --bench check`; the
//! issue's budget is well under 50 ms per file.

use std::path::PathBuf;

use criterion::{criterion_group, criterion_main, Criterion};

fn benches(c: &mut Criterion) {
    for file in [
        "examples/tail_down_op.lgn",
        "examples/a220_layouts.lgn",
        "examples/thesis/candidates.lgn",
        "examples/thesis/op_doe.lgn",
        "examples/thesis/syn1.lgn",
    ] {
        let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(file);
        let name = format!("check_{}", file.trim_end_matches(".lgn").replace('/', "_"));
        c.bench_function(&name, |b| {
            b.iter(|| {
                let c = lgnc::compile_paths(std::slice::from_ref(&path));
                assert!(!c.has_errors());
                c
            })
        });
    }
}

criterion_group!(check, benches);
criterion_main!(check);
