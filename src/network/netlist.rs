//! Netlists by modified nodal analysis in exact arithmetic. Unknowns: node
//! velocities relative to the second terminal, one force per element whose
//! admittance is not a polynomial (springs, sub-networks), and one force per
//! lever. Every matrix entry is then an exact polynomial in s, and
//! Q = det(M) / det(M without the first terminal's row and column)
//! (Cramer's rule for a unit force at the first terminal), with both
//! determinants from fraction-free (Bareiss) elimination over ℚ[s] and the
//! common factor cancelled exactly.

use num_rational::BigRational;
use num_traits::{One, Zero};

use super::{admittance as element_admittance, value, NetError, Values};
use crate::algebra::exact::QPoly;
use crate::algebra::{Poly, Rational};
use crate::model::*;
use crate::source::Span;

fn qp(p: &Poly) -> Result<QPoly, NetError> {
    QPoly::from_poly(p).ok_or(NetError::NotFinite {
        span: Span::DETACHED,
    })
}

fn constant(v: f64) -> Result<QPoly, NetError> {
    qp(&Poly::constant(v))
}

pub fn admittance(
    model: &Model,
    nl: &Netlist,
    values: &[f64],
    span: Span,
) -> Result<Rational, NetError> {
    let env = Values(values);
    let reference = nl.terminals[1].0 as usize;
    // A part joined to the rest only through levers has no absolute velocity:
    // one node of each such galvanic part is taken as its own reference.
    let mut parent: Vec<usize> = (0..nl.nodes.len()).collect();
    fn root(p: &mut [usize], mut i: usize) -> usize {
        while p[i] != i {
            p[i] = p[p[i]];
            i = p[i];
        }
        i
    }
    for e in &nl.edges {
        if let EdgeKind::Element(_, a, b) = &e.kind {
            let (ra, rb) = (
                root(&mut parent, a.0 as usize),
                root(&mut parent, b.0 as usize),
            );
            parent[ra] = rb;
        }
    }
    let mut grounded: Vec<usize> = vec![root(&mut parent, reference)];
    let mut index = vec![None; nl.nodes.len()];
    let mut n = 0;
    for (i, slot) in index.iter_mut().enumerate() {
        let r = root(&mut parent, i);
        if i == reference {
            continue;
        }
        if !grounded.contains(&r) && r != root(&mut parent, nl.terminals[0].0 as usize) {
            grounded.push(r);
            continue;
        }
        *slot = Some(n);
        n += 1;
    }
    let at = |node: NodeId| index[node.0 as usize];
    // Stamps: (row, col, polynomial) added into the matrix; extra unknowns appended.
    let mut stamps: Vec<(usize, usize, QPoly)> = Vec::new();
    let mut size = n;
    let one = constant(1.0)?;
    let minus_one = constant(-1.0)?;
    for e in &nl.edges {
        match &e.kind {
            EdgeKind::Element(net, i, j) => {
                let y = element_admittance(model, net, values)?.cancel();
                let (i, j) = (at(*i), at(*j));
                if y.den.degree() == Some(0) {
                    // Polynomial admittance (damper, inerter): stamp y directly.
                    let p = qp(&y.num.scale(1.0 / y.den.leading()))?;
                    let neg = p.scale(&-BigRational::one());
                    if let Some(i) = i {
                        stamps.push((i, i, p.clone()));
                    }
                    if let Some(j) = j {
                        stamps.push((j, j, p.clone()));
                    }
                    if let (Some(i), Some(j)) = (i, j) {
                        stamps.push((i, j, neg.clone()));
                        stamps.push((j, i, neg));
                    }
                } else {
                    // A force unknown f: d(s) f − n(s) (v_i − v_j) = 0; f leaves i, enters j.
                    let k = size;
                    size += 1;
                    let num = qp(&y.num)?;
                    let den = qp(&y.den)?;
                    let neg_num = num.scale(&-BigRational::one());
                    stamps.push((k, k, den));
                    if let Some(i) = i {
                        stamps.push((i, k, one.clone()));
                        stamps.push((k, i, neg_num.clone()));
                    }
                    if let Some(j) = j {
                        stamps.push((j, k, minus_one.clone()));
                        stamps.push((k, j, num.clone()));
                    }
                }
            }
            EdgeKind::Lever {
                ratio,
                primary,
                secondary,
            } => {
                let r = value(ratio, &env)?;
                let k = size;
                size += 1;
                for (node, c) in [
                    (primary[0], 1.0),
                    (primary[1], -1.0),
                    (secondary[0], -r),
                    (secondary[1], r),
                ] {
                    if let Some(i) = at(node) {
                        stamps.push((i, k, constant(c)?));
                        stamps.push((k, i, constant(c)?));
                    }
                }
            }
        }
    }
    let Some(input) = at(nl.terminals[0]) else {
        return Err(NetError::Singular { span });
    };
    let zero = QPoly::new(Vec::new());
    let mut m: Vec<Vec<QPoly>> = vec![vec![zero.clone(); size]; size];
    for (r, c, p) in stamps {
        m[r][c] = m[r][c].add(&p);
    }
    let minor: Vec<Vec<QPoly>> = m
        .iter()
        .enumerate()
        .filter(|(r, _)| *r != input)
        .map(|(_, row)| {
            row.iter()
                .enumerate()
                .filter(|(c, _)| *c != input)
                .map(|(_, x)| x.clone())
                .collect()
        })
        .collect();
    let num = determinant(m);
    let den = determinant(minor);
    if den.is_zero() || num.is_zero() && den.is_zero() {
        return Err(NetError::Singular { span });
    }
    let g = num.gcd(&den);
    let (num, den) = if g.degree().unwrap_or(0) > 0 {
        (num.div_exact(&g), den.div_exact(&g))
    } else {
        (num, den)
    };
    let q = Rational::new(num.to_poly(), den.to_poly());
    if !q.num.is_finite() || !q.den.is_finite() || q.den.is_zero() {
        return Err(NetError::Singular { span });
    }
    Ok(q.reduce_s())
}

/// The determinant of a polynomial matrix by Bareiss elimination (exact).
fn determinant(mut m: Vec<Vec<QPoly>>) -> QPoly {
    let n = m.len();
    if n == 0 {
        return QPoly::new(vec![BigRational::one()]);
    }
    let mut sign = BigRational::one();
    let mut prev = QPoly::new(vec![BigRational::one()]);
    for k in 0..n {
        if m[k][k].is_zero() {
            match (k + 1..n).find(|&r| !m[r][k].is_zero()) {
                Some(r) => {
                    m.swap(k, r);
                    sign = -sign;
                }
                None => return QPoly::new(Vec::new()),
            }
        }
        for i in k + 1..n {
            for j in k + 1..n {
                let t = m[k][k]
                    .mul(&m[i][j])
                    .add(&m[i][k].mul(&m[k][j]).scale(&-BigRational::one()));
                m[i][j] = t.div_exact(&prev);
            }
            m[i][k] = QPoly::new(Vec::new());
        }
        prev = m[k][k].clone();
    }
    let det = m[n - 1][n - 1].clone();
    if sign.is_zero() {
        return QPoly::new(Vec::new());
    }
    det.scale(&sign)
}
