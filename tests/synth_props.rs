//! Property tests of `lgnc::synth`: 2000 random positive-real admittances of
//! degree 1 to 8, each synthesised by every applicable method; the
//! re-derived admittance (compiled `.lgn`, network algebra) must equal the
//! target within 1e-8 relative on 200 jω-axis points, and every element must
//! be positive and finite.

mod common;

use common::Rng;
use lgnc::algebra::{Poly, Rational};
use lgnc::synth::{self, Method, SynthError, SynthParams, Tree};

/// The admittance of a tree (test-side evaluator of the generator).
fn admittance(t: &Tree) -> Rational {
    match t {
        Tree::Spring(k) => Rational::new(Poly::constant(*k), Poly::s()),
        Tree::Damper(c) => Rational::constant(*c),
        Tree::Inerter(b) => Rational::poly(Poly::monomial(*b, 1)),
        Tree::Parallel(p) => p
            .iter()
            .fold(Rational::constant(0.0), |acc, x| acc.add(&admittance(x))),
        Tree::Series(p) => {
            let z = p.iter().fold(Rational::constant(0.0), |acc, x| {
                acc.add(&admittance(x).inv().expect("nonzero element"))
            });
            z.inv().expect("nonzero impedance")
        }
        Tree::Section(_) => unreachable!("the generator builds series/parallel trees"),
    }
}

/// A random series/parallel network with `reactive` springs and inerters.
fn random_network(rng: &mut Rng, reactive: usize) -> Tree {
    if reactive == 0 {
        return Tree::Damper(rng.log_uniform(0.1, 10.0));
    }
    if reactive == 1 {
        let e = if rng.next() < 0.5 {
            Tree::Spring(rng.log_uniform(0.1, 10.0))
        } else {
            Tree::Inerter(rng.log_uniform(0.1, 10.0))
        };
        if rng.next() < 0.5 {
            return e;
        }
        let d = Tree::Damper(rng.log_uniform(0.1, 10.0));
        return if rng.next() < 0.5 {
            Tree::series(vec![e, d])
        } else {
            Tree::parallel(vec![e, d])
        };
    }
    let left = 1 + (rng.next() * (reactive - 1) as f64) as usize;
    let a = random_network(rng, left);
    let b = random_network(rng, reactive - left);
    if rng.next() < 0.5 {
        Tree::series(vec![a, b])
    } else {
        Tree::parallel(vec![a, b])
    }
}

/// A lossless function: a random subset of b s, k/s and 2K s/(s² + ω²).
fn random_lossless(rng: &mut Rng, pairs: usize) -> Rational {
    let mut q = Rational::constant(0.0);
    for _ in 0..pairs {
        let w = rng.log_uniform(0.2, 5.0);
        let k2 = rng.log_uniform(0.2, 5.0);
        q = q.add(&Rational::new(
            Poly::new(vec![0.0, k2]),
            Poly::new(vec![w * w, 0.0, 1.0]),
        ));
    }
    if rng.next() < 0.5 {
        q = q.add(&Rational::poly(Poly::monomial(
            rng.log_uniform(0.2, 5.0),
            1,
        )));
    }
    if rng.next() < 0.5 || q.is_zero() {
        q = q.add(&Rational::new(
            Poly::constant(rng.log_uniform(0.2, 5.0)),
            Poly::s(),
        ));
    }
    q
}

/// A biquadratic minimum function: Re Q(jω) touches zero at ω² = √(bd).
fn random_biquad_minimum(rng: &mut Rng) -> Rational {
    let (a, b, d) = (
        rng.log_uniform(0.2, 5.0),
        rng.log_uniform(0.2, 5.0),
        rng.log_uniform(0.2, 5.0),
    );
    let c = (b.sqrt() - d.sqrt()).powi(2) / a;
    Rational::new(Poly::new(vec![b, a, 1.0]), Poly::new(vec![d, c, 1.0]))
}

/// A minimum function from a random network: Q − min Re Q(jω) (when the
/// minimum is at a finite nonzero ω).
fn random_minimum(rng: &mut Rng, reactive: usize) -> Option<Rational> {
    let q = admittance(&random_network(rng, reactive)).cancel();
    if !lgnc::synth::func::axis_poles(&q, &Default::default()).is_empty() {
        return None;
    }
    let (r, at) = lgnc::synth::func::min_real_part(&q);
    // A minimum at a tiny ω leaves a zero near s = 0 that is neither at 0
    // nor away from it at this precision; such targets are skipped.
    let lgnc::synth::func::Extremum::Interior(w) = at else {
        return None;
    };
    if r <= 0.0 || w < 1e-3 {
        return None;
    }
    Some(Rational::new(
        lgnc::synth::func::csub(&q.num, &q.den.scale(r)),
        q.den.clone(),
    ))
}

fn degree(q: &Rational) -> usize {
    q.num.degree().unwrap_or(0).max(q.den.degree().unwrap_or(0))
}

#[derive(Default, Debug)]
struct Tally {
    targets: usize,
    runs: usize,
    not_applicable: usize,
    elements_max: usize,
}

fn check(q: &Rational, tally: &mut Tally, label: &str) {
    let Ok(pr) = lgnc::pr::certify(q) else {
        return;
    };
    let d = degree(&pr.q);
    if !(1..=8).contains(&d) {
        return;
    }
    tally.targets += 1;
    let methods = [
        (Method::Foster, false),
        (Method::Cauer, false),
        (Method::BottDuffin, false),
        (Method::Brune, true),
        (Method::Auto, false),
    ];
    for (method, allow_levers) in methods {
        let params = SynthParams {
            method,
            allow_levers,
            ..SynthParams::default()
        };
        let r = match synth::synthesise(&pr, &params) {
            Ok(r) => r,
            Err(SynthError::NotApplicable { .. })
                if matches!(method, Method::Foster | Method::Cauer) =>
            {
                tally.not_applicable += 1;
                continue;
            }
            Err(e) => panic!("{label}: {method:?} failed on {q:?}: {e:?}"),
        };
        tally.runs += 1;
        assert!(
            r.tree.all_positive(),
            "{label}: {method:?} gave a non-positive element: {:?}",
            r.tree
        );
        let v = synth::verify(&r.tree, &pr.q).expect("the built network compiles");
        assert!(
            v.max_relative_error <= 1e-8,
            "{label}: {method:?} ({}, {:?}, after {tally:?}) mismatch {:e} on {q:?}: {:?}",
            r.method,
            r.tree.counts(),
            v.max_relative_error,
            r.tree
        );
        assert_eq!(v.points, 200);
        // At the pole and zero frequencies a light damping ζ amplifies the
        // rounding of element values by ~1/ζ; 1e-6 (Tolerances::resonance).
        assert!(
            v.max_resonance_error <= 1e-6,
            "{label}: {method:?} misses a resonance by {:e} on {q:?}: {:?}",
            v.max_resonance_error,
            r.tree
        );
        tally.elements_max = tally.elements_max.max(r.tree.counts().total());
    }
}

#[test]
fn random_positive_real_functions_are_realised_exactly() {
    let mut rng = Rng(0x5157_4e54);
    let mut tally = Tally::default();
    let mut lossless = 0;
    let mut minimum = 0;
    let mut attempts = 0;
    while tally.targets < 2000 {
        attempts += 1;
        assert!(attempts < 20_000, "too few valid targets: {tally:?}");
        let before = tally.targets;
        match attempts % 5 {
            0 | 1 => {
                let n = 1 + (rng.next() * 8.0) as usize;
                let q = admittance(&random_network(&mut rng, n.min(8)));
                check(&q, &mut tally, "network");
            }
            2 => {
                let pairs = (rng.next() * 4.0) as usize;
                let q = random_lossless(&mut rng, pairs);
                check(&q, &mut tally, "lossless");
                lossless += tally.targets - before;
                // Its reciprocal has jω-axis zeros instead of poles.
                if let Some(z) = q.inv() {
                    check(&z, &mut tally, "lossless zeros");
                }
            }
            3 => {
                let q = random_biquad_minimum(&mut rng);
                let q = if rng.next() < 0.5 {
                    q
                } else {
                    q.add(&random_lossless(&mut rng, 1))
                };
                check(&q, &mut tally, "biquad minimum");
                minimum += tally.targets - before;
            }
            _ => {
                let n = 2 + (rng.next() * 5.0) as usize;
                if let Some(q) = random_minimum(&mut rng, n) {
                    check(&q, &mut tally, "network minimum");
                    minimum += tally.targets - before;
                }
            }
        }
    }
    eprintln!("{tally:?}; lossless {lossless}, minimum {minimum}");

    assert!(lossless >= 100 && minimum >= 300, "{tally:?}");
}
