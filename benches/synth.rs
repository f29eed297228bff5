//! Benchmarks of synthesis: Bott–Duffin and Brune on a degree-10 minimum
//! function (a ladder of five sections less its minimum real part). Run with
//! `cargo bench --bench synth`.

use criterion::{criterion_group, criterion_main, Criterion};
use lgnc::algebra::{Poly, Rational};
use lgnc::synth::{self, func, Method, SynthParams};

/// A degree-10 minimum function: Q − min Re Q(jω) for a PR ladder Q.
fn minimum_degree_ten() -> Rational {
    let mut den = Poly::constant(1.0);
    let mut num = Poly::constant(1.0);
    for k in 1..=5 {
        let w = k as f64 * 3.0;
        den = &den * &Poly::new(vec![w * w, 0.2 * w, 1.0]);
        num = &num * &Poly::new(vec![1.2 * w * w, 0.5 * w, 1.0]);
    }
    let q = Rational::new(num, den);
    let (r, _) = func::min_real_part(&q);
    Rational::new(func::csub(&q.num, &q.den.scale(r)), q.den)
}

fn benches(c: &mut Criterion) {
    let q = minimum_degree_ten();
    let pr = lgnc::pr::certify(&q).expect("a minimum function is positive-real");
    for (name, method, levers) in [
        ("synth_bott_duffin_degree_10", Method::BottDuffin, false),
        ("synth_brune_degree_10", Method::Brune, true),
    ] {
        let params = SynthParams {
            method,
            allow_levers: levers,
            ..SynthParams::default()
        };
        let r = synth::synthesise(&pr, &params).expect("synthesised");
        let v = synth::verify(&r.tree, &pr.q).expect("verified");
        eprintln!(
            "{name}: {:?}, max relative error {:.2e}",
            r.tree.counts(),
            v.max_relative_error
        );
        c.bench_function(name, |b| {
            b.iter(|| synth::synthesise(std::hint::black_box(&pr), &params))
        });
    }
}

criterion_group!(synth_benches, benches);
criterion_main!(synth_benches);
