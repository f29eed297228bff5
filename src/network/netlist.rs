//! Netlists by modified nodal analysis: node velocities relative to the
//! second terminal, plus one force unknown per lever. A unit force enters at
//! the first terminal; Q = 1 / v(first terminal).

use super::{admittance as element_admittance, value, NetError, Values};
use crate::algebra::{Rational, C64};
use crate::model::*;
use crate::source::Span;

/// Relative distance under which a zero and a pole of an eliminated netlist cancel.
pub const NETLIST_CANCEL_TOL: f64 = 1e-5;

/// A test point for choosing pivots (any point that is not a pole or zero).
const PROBE: C64 = C64::new(0.713_7, 1.291_3);

pub fn admittance(
    model: &Model,
    nl: &Netlist,
    values: &[f64],
    span: Span,
) -> Result<Rational, NetError> {
    let env = Values(values);
    let reference = nl.terminals[1].0 as usize;
    // Unknown index of each node (None for the reference).
    let mut index = vec![None; nl.nodes.len()];
    let mut n = 0;
    for (i, slot) in index.iter_mut().enumerate() {
        if i != reference {
            *slot = Some(n);
            n += 1;
        }
    }
    let levers = nl
        .edges
        .iter()
        .filter(|e| matches!(e.kind, EdgeKind::Lever { .. }))
        .count();
    let size = n + levers;
    let zero = || Rational::constant(0.0);
    let mut a: Vec<Vec<Rational>> = (0..size)
        .map(|_| (0..size).map(|_| zero()).collect())
        .collect();
    let mut rhs: Vec<Rational> = (0..size).map(|_| zero()).collect();
    let at = |node: NodeId| index[node.0 as usize];
    let mut extra = n;
    for e in &nl.edges {
        match &e.kind {
            EdgeKind::Element(net, i, j) => {
                let y = element_admittance(model, net, values)?;
                let (i, j) = (at(*i), at(*j));
                if let Some(i) = i {
                    a[i][i] = a[i][i].add(&y);
                }
                if let Some(j) = j {
                    a[j][j] = a[j][j].add(&y);
                }
                if let (Some(i), Some(j)) = (i, j) {
                    a[i][j] = a[i][j].sub(&y);
                    a[j][i] = a[j][i].sub(&y);
                }
            }
            EdgeKind::Lever {
                ratio,
                primary,
                secondary,
            } => {
                let r = value(ratio, &env)?;
                let k = extra;
                extra += 1;
                let stamps = [
                    (primary[0], 1.0),
                    (primary[1], -1.0),
                    (secondary[0], -r),
                    (secondary[1], r),
                ];
                for (node, c) in stamps {
                    if let Some(i) = at(node) {
                        a[i][k] = a[i][k].add(&Rational::constant(c));
                        a[k][i] = a[k][i].add(&Rational::constant(c));
                    }
                }
            }
        }
    }
    let Some(input) = at(nl.terminals[0]) else {
        return Err(NetError::Singular { span });
    };
    rhs[input] = Rational::constant(1.0);
    let v = solve(a, rhs).ok_or(NetError::Singular { span })?;
    let q = v[input].inv().ok_or(NetError::Singular { span })?;
    // Elimination leaves common factors blurred by rounding: cancel them more loosely.
    Ok(q.cancel_within(NETLIST_CANCEL_TOL))
}

/// Gaussian elimination over rational functions; pivots chosen by magnitude at [`PROBE`].
fn solve(mut a: Vec<Vec<Rational>>, mut b: Vec<Rational>) -> Option<Vec<Rational>> {
    let n = b.len();
    for col in 0..n {
        let pivot = (col..n)
            .filter(|&r| !a[r][col].is_zero())
            .max_by(|&x, &y| {
                a[x][col]
                    .eval_c(PROBE)
                    .norm()
                    .total_cmp(&a[y][col].eval_c(PROBE).norm())
            })?;
        if a[pivot][col].eval_c(PROBE).norm() == 0.0 {
            return None;
        }
        a.swap(col, pivot);
        b.swap(col, pivot);
        let inv = a[col][col].inv()?;
        for r in col + 1..n {
            if a[r][col].is_zero() {
                continue;
            }
            let f = a[r][col].mul(&inv).cancel();
            let pivot_row = a[col].clone();
            for (c, p) in pivot_row.iter().enumerate().skip(col) {
                let t = f.mul(p);
                a[r][c] = a[r][c].sub(&t).cancel();
            }
            let t = f.mul(&b[col]);
            b[r] = b[r].sub(&t).cancel();
        }
    }
    let mut x: Vec<Rational> = (0..n).map(|_| Rational::constant(0.0)).collect();
    for r in (0..n).rev() {
        let mut acc = b[r].clone();
        for c in r + 1..n {
            acc = acc.sub(&a[r][c].mul(&x[c]));
        }
        x[r] = acc.div(&a[r][r])?.cancel();
    }
    Some(x)
}
