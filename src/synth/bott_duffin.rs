//! Minimum function F with F(jω0) = jX, X > 0 → a transformerless section
//! (Bott & Duffin 1949, via Richards' theorem). With L = X/ω0 and the
//! positive root k of F(k) = L k,
//!
//!   R(s) = (k F(s) − s F(k)) / (k F(k) − s F(s))
//!
//! is positive-real of the same degree, R(±jω0) = 0, and
//!
//!   F = [F(k) R ∥ 1/(C s)] + [F(k)/R ∥ L' s],  C = 1/(k F(k)), L' = F(k)/k
//!
//! (sums and ∥ in the role of F, see [`Side`]). F(k) R has a zero and
//! F(k)/R a pole at ±jω0, so each remainder loses two degrees in the next
//! preamble. For the classic Z = (s² + s + 1)/(s² + s + 4) this gives the
//! eight-element network of synthesis-notes.md §8.

use crate::algebra::{Poly, Rational};

use super::func::{self, div_root};
use super::{preamble, Built, Ctx, Side, SynthError};

/// One Bott–Duffin section for F on `side` (X = Im F(jω0) > 0).
pub fn cycle(f: &Rational, side: Side, w0: f64, ctx: &Ctx) -> Result<Built, SynthError> {
    let x = f.eval_jw(w0).im;
    let l = x / w0;
    let p = func::csub(&f.num, &(&Poly::s() * &f.den).scale(l));
    let ks = func::positive_real_roots(&p);
    // Richards' theorem promises a positive root; prefer the one nearest ω0
    // (the best-conditioned division).
    let k = ks
        .iter()
        .copied()
        .min_by(|a, b| {
            let da = (a.ln() - w0.ln()).abs();
            let db = (b.ln() - w0.ln()).abs();
            da.total_cmp(&db)
        })
        .ok_or_else(|| SynthError::Numerical {
            step: format!("Bott–Duffin: no positive root of F(k) = {l:e} k"),
        })?;
    let fk = f.num.eval(k) / f.den.eval(k);
    if !(fk > 0.0 && fk.is_finite()) {
        return Err(SynthError::Numerical {
            step: format!("Bott–Duffin: F(k) = {fk:e} at k = {k:e} is not positive"),
        });
    }
    let num_r = div_root(
        &func::csub(&f.num.scale(k), &(&Poly::s() * &f.den).scale(fk)),
        k,
    );
    let den_r = div_root(&func::csub(&f.den.scale(k * fk), &(&Poly::s() * &f.num)), k);
    // R's numerator has the factor s² + ω0²: divide it out here, at the known
    // ω0, and remove the pole pair of F(k)/R and of 1/(F(k) R) directly
    // rather than from re-computed roots (which lie off the axis by about
    // √ε, the conditioning of the double root of Re F at ω0).
    let p = func::div_pair(&num_r, w0);
    let jw = crate::algebra::C64::new(0.0, w0);
    let ratio = den_r.eval_c(jw) / (jw * p.eval_c(jw));
    let (k2_g2, k2_g1inv) = (fk * ratio.re, ratio.re / fk);
    if !(k2_g2 > 0.0 && k2_g1inv > 0.0) {
        return Err(SynthError::Numerical {
            step: format!("Bott–Duffin: the residues at ±j{w0:e} are not positive"),
        });
    }
    let pair = |s: Side, k2: f64| s.par(vec![s.l(k2 / (w0 * w0)), s.c(1.0 / k2)]);
    let sp = &Poly::s() * &p;
    // F(k)/R − 2K s/(s² + ω0²) and R/F(k) − 2K' s/(s² + ω0²), over P.
    let rest2 = func::tidy(Rational::new(
        func::div_pair(&func::csub(&den_r.scale(fk), &sp.scale(k2_g2)), w0),
        p.clone(),
    ));
    let rest1 = func::tidy(Rational::new(
        func::div_pair(&func::csub(&den_r, &sp.scale(k2_g1inv * fk)), w0),
        p.scale(fk),
    ));
    let b1 = preamble::realise(&rest1, side.flip(), ctx)?;
    let b2 = preamble::realise(&rest2, side, ctx)?;
    let join = |s: Side, k2: f64, b: &Option<Built>| match b {
        Some(b) => s.sum(vec![pair(s, k2), b.tree.clone()]),
        None => pair(s, k2),
    };
    let t1 = join(side.flip(), k2_g1inv, &b1);
    let t2 = join(side, k2_g2, &b2);
    let (b1, b2) = (
        b1.unwrap_or_else(|| Built::leaf(t1.clone(), String::new())),
        b2.unwrap_or_else(|| Built::leaf(t2.clone(), String::new())),
    );
    let c = 1.0 / (k * fk);
    let lp = fk / k;
    let tree = side.sum(vec![
        side.par(vec![t1, side.c(c)]),
        side.par(vec![t2, side.l(lp)]),
    ]);
    let mut steps = vec![format!(
        "{}: Bott–Duffin with L = {l:e}, k = {k:e}, F(k) = {fk:e}",
        side.letter()
    )];
    steps.push(format!(
        "{}: poles at ±j{w0:e}, 2K = {k2_g1inv:e}",
        side.flip().letter()
    ));
    steps.extend(b1.steps.into_iter().filter(|s| !s.is_empty()));
    steps.push(format!(
        "{}: poles at ±j{w0:e}, 2K = {k2_g2:e}",
        side.letter()
    ));
    steps.extend(b2.steps.into_iter().filter(|s| !s.is_empty()));
    Ok(Built {
        tree,
        steps,
        bott_duffin: 1 + b1.bott_duffin + b2.bott_duffin,
        brune: b1.brune + b2.brune,
    })
}
