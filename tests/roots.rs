//! Polynomial roots with a-posteriori bounds (issue 17, item 5).
//!
//! - Interlaced positive-real functions of degree 10–40 over 6–12 decades:
//!   every printed root is real and in the left half-plane, as the Sturm
//!   count and the Routh certificate say, and lies within its bound plus the
//!   first-order effect of rounding the coefficients of the known root.
//! - Spread complex roots and a multiple root: the same against known values.
//! - An mpmath oracle (required under `LGNC_REQUIRE_ORACLES`): 80-digit
//!   Newton on the given `f64` coefficients, from each root, converges within
//!   that root's bound and to distinct roots, up to degree 120 over 12
//!   decades.

mod common;
use common::Rng;

use lgnc::algebra::exact::QPoly;
use lgnc::algebra::{roots_bounded, Poly, Rational, Root, C64};

const U: f64 = f64::EPSILON / 2.0;

/// 2n distinct points spread log-uniformly over `decades`, jittered, ascending.
fn spread(rng: &mut Rng, n: usize, decades: f64) -> Vec<f64> {
    let lo = rng.log_uniform(1e-3, 1e1);
    (0..n)
        .map(|k| {
            let jitter = 0.3 * (rng.next() - 0.5);
            lo * 10f64.powf(decades * (k as f64 + 0.5 + jitter) / n as f64)
        })
        .collect()
}

fn from_roots(rs: &[C64]) -> Poly {
    let mut p = Poly::constant(1.0);
    for r in rs {
        p = if r.im == 0.0 {
            &p * &Poly::new(vec![-r.re, 1.0])
        } else if r.im > 0.0 {
            &p * &Poly::new(vec![r.norm_sqr(), -2.0 * r.re, 1.0])
        } else {
            p
        };
    }
    p
}

/// First-order change of the simple root `r` of `p` (its other roots
/// `others`) when each coefficient carries a relative error of `eta`:
/// eta Σ|c_k||r|^k / |p'(r)|, with p'(r) = c_n ∏(r − r_j).
fn perturbation(p: &Poly, r: C64, others: &[C64], eta: f64) -> f64 {
    let c = p.coeffs();
    let log_s = {
        let (ar, mut acc, mut log) = (r.norm(), 0.0f64, 0.0f64);
        // Σ|c_k||r|^k in logs: |r|^n Σ|c_k||r|^{k−n} for |r| > 1.
        if ar <= 1.0 {
            for ck in c.iter().rev() {
                acc = acc * ar + ck.abs();
            }
        } else {
            for ck in c.iter() {
                acc = acc / ar + ck.abs();
            }
            log = (c.len() - 1) as f64 * ar.ln();
        }
        log + acc.ln()
    };
    let log_dp =
        c[c.len() - 1].abs().ln() + others.iter().map(|o| (r - o).norm().ln()).sum::<f64>();
    eta * (log_s - log_dp).exp()
}

/// Checks every computed root against the known ones (a bijection by
/// nearest match) within bound + 10 × the coefficient-rounding perturbation.
fn against_known(p: &Poly, known: &[C64], got: &[Root], what: &str) {
    assert_eq!(got.len(), known.len(), "{what}: root count");
    let n = known.len() as f64;
    let mut used = vec![false; known.len()];
    for g in got {
        let (i, _) = known
            .iter()
            .enumerate()
            .filter(|(i, _)| !used[*i])
            .min_by(|a, b| (g.z - a.1).norm().total_cmp(&(g.z - b.1).norm()))
            .expect("a known root left");
        used[i] = true;
        let others: Vec<C64> = known
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .map(|(_, z)| *z)
            .collect();
        // Products of n factors round each coefficient by up to ~2n u.
        let slack = 10.0 * perturbation(p, known[i], &others, 2.0 * n * U);
        let d = (g.z - known[i]).norm();
        assert!(
            d <= g.bound + slack,
            "{what}: root {} is {d:e} from the known {} (bound {:e}, rounding slack {slack:e})",
            g.z,
            known[i],
            g.bound
        );
    }
}

/// The exact number of distinct real roots (Sturm, on the f64 coefficients).
fn sturm_real_roots(p: &Poly) -> usize {
    let q = QPoly::from_poly(p).expect("finite");
    let zero = usize::from(p.coeffs()[0] == 0.0);
    q.count_positive_roots()
        + QPoly::from_poly(&p.neg_s())
            .expect("finite")
            .count_positive_roots()
        + zero
}

#[test]
fn interlaced_positive_real_functions_have_real_left_half_plane_roots() {
    let mut rng = Rng(1717);
    for case in 0..24 {
        let degree = 10 + (case * 30) / 23;
        let decades = 6.0 + 6.0 * (case % 4) as f64 / 3.0;
        let pts = spread(&mut rng, 2 * degree, decades);
        // p₁ < z₁ < p₂ < …: an RL-type admittance, positive-real.
        let poles: Vec<C64> = pts.iter().step_by(2).map(|x| C64::new(-x, 0.0)).collect();
        let zeros: Vec<C64> = pts
            .iter()
            .skip(1)
            .step_by(2)
            .map(|x| C64::new(-x, 0.0))
            .collect();
        let q = Rational::new(from_roots(&zeros), from_roots(&poles));
        let what = format!("case {case} (degree {degree}, {decades} decades)");
        let (ps, zs) = (roots_bounded(&q.den), roots_bounded(&q.num));
        against_known(&q.den, &poles, &ps, &format!("{what} poles"));
        against_known(&q.num, &zeros, &zs, &format!("{what} zeros"));
        for r in ps.iter().chain(&zs) {
            assert_eq!(r.z.im, 0.0, "{what}: {} printed complex", r.z);
            assert!(r.z.re < 0.0, "{what}: {} not in Re s < 0", r.z);
        }
        if degree <= 20 {
            assert_eq!(sturm_real_roots(&q.den), degree, "{what}: Sturm");
            assert_eq!(sturm_real_roots(&q.num), degree, "{what}: Sturm");
        }
        if degree <= 24 {
            let cert = lgnc::pr::certify(&q).unwrap_or_else(|e| panic!("{what}: {e:?}"));
            let (cp, cz) = lgnc::pr::located_roots(&q, Some(&cert));
            assert!(cp.iter().chain(&cz).all(|r| r.z.re <= 0.0), "{what}");
        }
    }
}

#[test]
fn spread_complex_roots_match_their_known_values() {
    let mut rng = Rng(4242);
    for case in 0..12 {
        let pairs = 5 + case * 15 / 11;
        let decades = 6.0 + (case % 3) as f64 * 3.0;
        let w = spread(&mut rng, pairs, decades);
        let mut known = Vec::new();
        for wn in w {
            let zeta = rng.log_uniform(0.01, 0.9);
            let r = C64::new(-zeta * wn, wn * (1.0 - zeta * zeta).sqrt());
            known.push(r);
            known.push(r.conj());
        }
        let p = from_roots(&known);
        let got = roots_bounded(&p);
        against_known(&p, &known, &got, &format!("case {case} ({pairs} pairs)"));
        let real = got.iter().filter(|r| r.z.im == 0.0).count();
        assert_eq!(real, 0, "case {case}: no real root");
        if pairs <= 10 {
            assert_eq!(sturm_real_roots(&p), 0, "case {case}: Sturm");
        }
    }
}

#[test]
fn a_multiple_root_is_bounded_by_its_cluster() {
    // (s + 3)^4 (s² + s + 1): the cluster's disks overlap, so each of its
    // roots is bounded by the whole cluster, which still holds −3 exactly.
    let p = &Poly::new(vec![3.0, 1.0]).powi(4) * &Poly::new(vec![1.0, 1.0, 1.0]);
    let r = roots_bounded(&p);
    assert_eq!(r.len(), 6);
    let cluster: Vec<&Root> = r.iter().filter(|x| (x.z + 3.0).norm() < 0.1).collect();
    assert_eq!(cluster.len(), 4);
    for x in cluster {
        assert!((x.z + 3.0).norm() <= x.bound, "{} bound {:e}", x.z, x.bound);
        assert!(x.bound < 1e-2, "{:e}", x.bound);
    }
}

#[test]
fn the_issue_reproducer_prints_no_right_half_plane_root() {
    // 20 interlaced real zeros and poles over 1e-6 … 1e6 rad/s, through the CLI.
    let r: Vec<f64> = (0..40)
        .map(|k| 10f64.powf(-6.0 + 12.0 * k as f64 / 39.0))
        .collect();
    let factors = |v: Vec<f64>| {
        v.iter()
            .map(|x| format!("(s+{x:e})"))
            .collect::<Vec<_>>()
            .join("*")
    };
    let expr = format!(
        "({})/({})",
        factors(r.iter().skip(1).step_by(2).copied().collect()),
        factors(r.iter().step_by(2).copied().collect())
    );
    let (code, out, err) = common::lgnc(&["admittance", "--expr", &expr, "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert_eq!(v["positive_real"], true);
    for key in ["poles", "zeros"] {
        let roots = v[key].as_array().expect("roots");
        assert_eq!(roots.len(), 20);
        for z in roots {
            assert!(z[0].as_f64().expect("re") < 0.0, "{key}: {z}");
            assert_eq!(z[1].as_f64(), Some(0.0), "{key}: {z}");
        }
    }
    let (code, out, _) = common::lgnc(&["admittance", "--expr", &expr]);
    assert_eq!(code, 0);
    assert!(out.contains("relative of an exact root"), "{out}");
    assert!(!out.contains("ζ = -"), "{out}");
}

#[test]
fn every_bound_holds_against_an_80_digit_newton_oracle() {
    let mut rng = Rng(99);
    let mut polys = Vec::new();
    // Centred on 1 rad/s so that degree 120 over 12 decades stays finite.
    let centred = |rng: &mut Rng, n: usize, decades: f64| {
        let v = spread(rng, n, decades);
        let mid = (v[0] * v[n - 1]).sqrt();
        v.into_iter().map(|x| x / mid).collect::<Vec<f64>>()
    };
    for (degree, decades) in [
        (10, 6.0),
        (20, 12.0),
        (40, 4.0),
        (40, 12.0),
        (60, 6.0),
        (120, 12.0),
    ] {
        let real: Vec<C64> = centred(&mut rng, degree, decades)
            .into_iter()
            .map(|x| C64::new(-x, 0.0))
            .collect();
        polys.push(from_roots(&real));
        let mut pairs = Vec::new();
        for wn in centred(&mut rng, degree / 2, decades) {
            let zeta = rng.log_uniform(0.02, 0.9);
            let r = C64::new(-zeta * wn, wn * (1.0 - zeta * zeta).sqrt());
            pairs.push(r);
            pairs.push(r.conj());
        }
        polys.push(from_roots(&pairs));
    }
    assert!(polys.iter().all(|p| p.is_finite()), "coefficients overflow");
    let found: Vec<Vec<Root>> = polys.iter().map(roots_bounded).collect();
    let input: Vec<serde_json::Value> = polys
        .iter()
        .zip(&found)
        .map(|(p, r)| {
            serde_json::json!({
                "coeffs": p.coeffs(),
                "roots": r.iter().map(|x| [x.z.re, x.z.im]).collect::<Vec<_>>(),
                "bounds": r.iter().map(|x| x.bound).collect::<Vec<_>>(),
            })
        })
        .collect();
    let Some(out) = common::python_oracle(
        "roots.py",
        &serde_json::Value::Array(input),
        "mpmath (roots)",
    ) else {
        return;
    };
    let mut worst: f64 = 0.0;
    for (k, (case, r)) in out
        .as_array()
        .expect("array")
        .iter()
        .zip(&found)
        .enumerate()
    {
        assert_eq!(
            case["distinct"], true,
            "poly {k}: two roots converge to one"
        );
        for (i, x) in r.iter().enumerate() {
            assert_eq!(case["converged"][i], true, "poly {k} root {i}");
            let d = case["distance"][i].as_f64().expect("distance");
            assert!(
                d <= x.bound,
                "poly {k}: root {} is {d:e} from an exact root, bound {:e}",
                x.z,
                x.bound
            );
            worst = worst.max(x.relative_bound());
        }
    }
    eprintln!(
        "largest relative bound over {} polynomials: {worst:e}",
        polys.len()
    );
}

#[test]
fn roots_of_random_real_polynomials_are_closed_under_conjugation() {
    // Random coefficients of random signs over many decades, degree 1–125:
    // lower's modal form and every printer rely on exact conjugate pairs.
    let mut rng = Rng(7);
    for case in 0..300 {
        let degree = 1 + (rng.next() * 125.0) as usize;
        let c: Vec<f64> = (0..=degree)
            .map(|_| {
                let sign = if rng.next() < 0.5 { -1.0 } else { 1.0 };
                sign * rng.log_uniform(1e-6, 1e6)
            })
            .collect();
        let r = roots_bounded(&Poly::new(c));
        assert_eq!(r.len(), degree, "case {case}");
        for x in &r {
            assert!(
                x.z.re.is_finite() && x.z.im.is_finite(),
                "case {case}: {}",
                x.z
            );
            assert!(!x.bound.is_nan(), "case {case}");
            if x.z.im != 0.0 {
                let partners = r.iter().filter(|y| y.z == x.z.conj()).count();
                assert!(partners >= 1, "case {case}: {} has no conjugate", x.z);
            }
        }
    }
}

#[test]
fn a_multiple_root_is_marked_with_its_bound_in_the_text() {
    // (s + 3)^4: the printed digits claim more than the cluster's bound.
    let (code, out, err) =
        common::lgnc(&["admittance", "--expr", "(s+3)^4/((s+1)*(s+2)*(s+4)*(s+5))"]);
    assert_eq!(code, 0, "{err}");
    let zeros = out.split("zeros").nth(1).expect("zeros listed");
    assert_eq!(zeros.matches("[within").count(), 4, "{out}");
    assert!(!out.contains("within 0.0e0"), "{out}");
    assert!(out.contains("poles (each within"), "{out}");
}
