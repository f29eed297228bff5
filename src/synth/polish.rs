//! Least-squares polish of element values: the topology from the removals
//! is exact, but each removal rounds, and ill-conditioned targets (nearly
//! cancelling poles and zeros, lightly damped pairs) can leave 1e-8 errors.
//! Gauss–Newton on the logarithms of the values (so they stay positive;
//! lever ratios are kept) against Q on the verification grid; kept only if
//! the error falls, and only from an error below 1e-3 (the topology is right
//! and the values are near: a flat minimum of Re Q located to √ε, say).

use crate::algebra::{Rational, C64};

use super::Tree;

/// The admittance of a tree at `s` (`None` if singular).
pub fn eval(t: &Tree, s: C64) -> Option<C64> {
    Some(match t {
        Tree::Spring(k) => C64::new(*k, 0.0) / s,
        Tree::Damper(c) => C64::new(*c, 0.0),
        Tree::Inerter(b) => s * *b,
        Tree::Parallel(p) => {
            let mut y = C64::new(0.0, 0.0);
            for x in p {
                y += eval(x, s)?;
            }
            y
        }
        Tree::Series(p) => {
            let mut z = C64::new(0.0, 0.0);
            for x in p {
                z += 1.0 / eval(x, s)?;
            }
            1.0 / z
        }
        Tree::Section(sec) => section(sec, s)?,
    })
}

/// A section's admittance by nodal analysis: node 1 is the reference and
/// a unit force enters node 0.
fn section(sec: &super::Section, s: C64) -> Option<C64> {
    let branches = sec
        .edges
        .iter()
        .map(|(t, i, j)| Some((*i, *j, eval(t, s)?)))
        .collect::<Option<Vec<_>>>()?;
    crate::network::nodal::Nodal {
        nodes: sec.nodes,
        reference: 1,
        input: 0,
        branches,
        levers: &sec.levers,
    }
    .admittance()
}

fn values(t: &Tree, out: &mut Vec<f64>) {
    match t {
        Tree::Spring(v) | Tree::Damper(v) | Tree::Inerter(v) => out.push(*v),
        Tree::Series(p) | Tree::Parallel(p) => p.iter().for_each(|x| values(x, out)),
        Tree::Section(s) => s.edges.iter().for_each(|(x, _, _)| values(x, out)),
    }
}

fn set_values(t: &mut Tree, v: &[f64], at: &mut usize) {
    match t {
        Tree::Spring(x) | Tree::Damper(x) | Tree::Inerter(x) => {
            *x = v[*at];
            *at += 1;
        }
        Tree::Series(p) | Tree::Parallel(p) => p.iter_mut().for_each(|x| set_values(x, v, at)),
        Tree::Section(s) => s
            .edges
            .iter_mut()
            .for_each(|(x, _, _)| set_values(x, v, at)),
    }
}

fn residuals(t: &Tree, q: &[C64], omegas: &[f64]) -> Option<Vec<f64>> {
    let mut r = Vec::with_capacity(2 * omegas.len());
    for (w, target) in omegas.iter().zip(q) {
        let y = eval(t, C64::new(0.0, *w))?;
        let e = (y - target) / target.norm().max(y.norm());
        r.push(e.re);
        r.push(e.im);
    }
    r.iter().all(|x| x.is_finite()).then_some(r)
}

fn worst(r: &[f64]) -> f64 {
    r.chunks(2).map(|c| c[0].hypot(c[1])).fold(0.0, f64::max)
}

/// Polishes `tree` toward `q` on `omegas`; returns the final max relative error.
pub fn polish(tree: &mut Tree, q: &Rational, omegas: &[f64]) -> Option<f64> {
    let target: Vec<C64> = omegas.iter().map(|w| q.eval_jw(*w)).collect();
    let mut r = residuals(tree, &target, omegas)?;
    let mut err = worst(&r);
    if err > 1e-3 {
        // Not an error of the values: leave it for the verification to report.
        return Some(err);
    }
    let mut v = Vec::new();
    values(tree, &mut v);
    let n = v.len();
    if n == 0 || n > 400 {
        return Some(err);
    }
    for _ in 0..8 {
        if err < 1e-11 {
            break;
        }
        // Jacobian in log values by forward differences.
        let h: f64 = 1e-7;
        let mut jac = vec![vec![0.0; r.len()]; n];
        for j in 0..n {
            let mut trial = tree.clone();
            let mut vj = v.clone();
            vj[j] *= h.exp();
            set_values(&mut trial, &vj, &mut 0);
            let rj = residuals(&trial, &target, omegas)?;
            for (i, x) in rj.iter().enumerate() {
                jac[j][i] = (x - r[i]) / h;
            }
        }
        // Normal equations with a small Levenberg term.
        let mut a = vec![vec![0.0; n + 1]; n];
        for i in 0..n {
            for k in i..n {
                let s: f64 = jac[i].iter().zip(&jac[k]).map(|(x, y)| x * y).sum();
                a[i][k] = s;
                a[k][i] = s;
            }
            a[i][n] = -jac[i].iter().zip(&r).map(|(x, y)| x * y).sum::<f64>();
        }
        let trace: f64 = (0..n).map(|i| a[i][i]).sum::<f64>() / n as f64;
        for (i, row) in a.iter_mut().enumerate() {
            row[i] += 1e-12 * trace.max(1e-300);
        }
        let step = solve(a)?;
        let vn: Vec<f64> = v.iter().zip(&step).map(|(x, d)| x * d.exp()).collect();
        let mut trial = tree.clone();
        set_values(&mut trial, &vn, &mut 0);
        let rn = residuals(&trial, &target, omegas)?;
        let en = worst(&rn);
        if en.is_nan() || en >= err {
            break;
        }
        *tree = trial;
        v = vn;
        r = rn;
        err = en;
    }
    Some(err)
}

/// Gaussian elimination with partial pivoting on an augmented matrix.
fn solve(mut a: Vec<Vec<f64>>) -> Option<Vec<f64>> {
    let n = a.len();
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        a.swap(c, p);
        let d = a[c][c];
        if d == 0.0 || !d.is_finite() {
            return None;
        }
        let (top, rest) = a.split_at_mut(c + 1);
        let pivot = &top[c];
        for row in rest {
            let f = row[c] / d;
            if f != 0.0 {
                for (x, p) in row[c..].iter_mut().zip(&pivot[c..]) {
                    *x -= f * p;
                }
            }
        }
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|k| a[i][k] * x[k]).sum();
        x[i] = (a[i][n] - s) / a[i][i];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}
