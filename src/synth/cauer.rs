//! Cauer forms: continued fractions. Cauer I removes at ∞ (the pole b s,
//! else the value F(∞)) and inverts when F(∞) = 0; Cauer II does the same
//! at 0 (the pole k/s, else F(0)). Both are tried on Q and on 1/Q; a form
//! applies when every removed value is positive (a ladder of springs,
//! dampers and inerters, e.g. lossless or spring–damper-only functions).

use crate::algebra::Rational;

use super::func::{self, deg, Extremum};
use super::{Realisation, Side, SynthError, Tolerances, Tree};

/// The Cauer form with the fewest elements.
pub fn cauer(qn: &Rational, _tol: &Tolerances) -> Result<Realisation, SynthError> {
    let mut best: Option<Realisation> = None;
    for (at_inf, name) in [(true, "cauer-i"), (false, "cauer-ii")] {
        for side in [Side::Admittance, Side::Impedance] {
            let f = match side {
                Side::Admittance => qn.clone(),
                Side::Impedance => func::inv(qn),
            };
            let mut steps = Vec::new();
            let limit = 4 * (deg(&qn.num) + deg(&qn.den)) + 8;
            if let Ok(Some(tree)) = ladder(&f, side, at_inf, &mut steps, limit) {
                if best
                    .as_ref()
                    .is_none_or(|b| tree.counts().total() < b.tree.counts().total())
                {
                    best = Some(Realisation {
                        tree,
                        method: name,
                        steps,
                    });
                }
            }
        }
    }
    best.ok_or(SynthError::NotApplicable {
        method: "cauer",
        reason: "a continued-fraction expansion of Q or 1/Q, at ∞ or at 0, reaches a value that is not positive".to_string(),
    })
}

fn ladder(
    f: &Rational,
    side: Side,
    at_inf: bool,
    steps: &mut Vec<String>,
    limit: usize,
) -> Result<Option<Tree>, ()> {
    if limit == 0 {
        return Err(());
    }
    if f.num.is_zero() {
        return Ok(None);
    }
    let l = side.letter();
    if let Some(c) = func::constant_value(f) {
        if !func::positive(c) {
            return Err(());
        }
        steps.push(format!("{l} = {c:e}"));
        return Ok(Some(side.r(c)));
    }
    let (dn, dd) = (deg(&f.num), deg(&f.den));
    let dscale = 1e-12 * f.den.norm_inf();
    let nscale = 1e-12 * f.num.norm_inf();
    let (term, rest) = if at_inf {
        if dn == dd + 1 {
            let b = f.num.leading() / f.den.leading();
            steps.push(format!("{l}: pole at ∞, {b:e}"));
            (side.l(b), func::remove_infinity(f, b))
        } else if dn == dd {
            let r = f.num.leading() / f.den.leading();
            steps.push(format!("{l}({}) = {r:e}", "∞"));
            (side.r(r), func::remove_constant(f, r, Extremum::Infinity))
        } else {
            return ladder(&func::inv(f), side.flip(), at_inf, steps, limit - 1);
        }
    } else if f.den.coeffs()[0].abs() <= dscale {
        let mut c = f.den.coeffs().to_vec();
        c[0] = 0.0;
        let d1 = crate::algebra::Poly::new(c).shift_down(1);
        let k = f.num.eval(0.0) / d1.eval(0.0);
        steps.push(format!("{l}: pole at 0, {k:e}"));
        (side.c(1.0 / k), func::remove_zero(f))
    } else if f.num.coeffs()[0].abs() > nscale {
        let r = f.num.eval(0.0) / f.den.eval(0.0);
        steps.push(format!("{l}(0) = {r:e}"));
        (side.r(r), func::remove_constant(f, r, Extremum::Zero))
    } else {
        let mut c = f.num.coeffs().to_vec();
        c[0] = 0.0;
        let g = Rational::new(f.den.clone(), crate::algebra::Poly::new(c));
        return ladder(&g, side.flip(), at_inf, steps, limit - 1);
    };
    let value_ok = match &term {
        Tree::Spring(v) | Tree::Damper(v) | Tree::Inerter(v) => *v > 0.0 && v.is_finite(),
        _ => false,
    };
    if !value_ok {
        return Err(());
    }
    Ok(Some(match ladder(&rest, side, at_inf, steps, limit - 1)? {
        Some(t) => side.sum(vec![term, t]),
        None => term,
    }))
}
