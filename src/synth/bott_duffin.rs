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
    let num_r = div_root(&func::csub(&f.num.scale(k), &(&Poly::s() * &f.den).scale(fk)), k);
    let den_r = div_root(&func::csub(&f.den.scale(k * fk), &(&Poly::s() * &f.num)), k);
    let g1 = func::tidy(Rational::new(num_r.scale(fk), den_r.clone()));
    let g2 = func::tidy(Rational::new(den_r.scale(fk), num_r));
    let b1 = preamble::realise(&g1, side, ctx)?;
    let b2 = preamble::realise(&g2, side, ctx)?;
    let (Some(b1), Some(b2)) = (b1, b2) else {
        return Err(SynthError::Numerical {
            step: "Bott–Duffin: a remainder vanished".to_string(),
        });
    };
    let c = 1.0 / (k * fk);
    let lp = fk / k;
    let tree = side.sum(vec![
        side.par(vec![b1.tree, side.c(c)]),
        side.par(vec![b2.tree, side.l(lp)]),
    ]);
    let mut steps = vec![format!(
        "{}: Bott–Duffin with L = {l:e}, k = {k:e}, F(k) = {fk:e}",
        side.letter()
    )];
    steps.extend(b1.steps);
    steps.extend(b2.steps);
    Ok(Built {
        tree,
        steps,
        bott_duffin: 1 + b1.bott_duffin + b2.bott_duffin,
        brune: b1.brune + b2.brune,
    })
}
