//! Foster forms: F (Q for Foster I, 1/Q for Foster II) as a role sum of
//! partial fractions, each a positive-real one- or two-element branch.
//!
//! - jω-axis poles: b s (inerter or spring), k/s, 2K s/(s² + ω²) (a
//!   spring–inerter pair); a lossless F is nothing else.
//! - Real poles −σ, for the spring–damper and inerter–damper analogues of
//!   RL and RC: either F = c∞ + Σ K/(s + σ) or, expanding F/s,
//!   F = F(0) + Σ K s/(s + σ), whichever has all K > 0.

use crate::algebra::{roots, Rational};

use super::func::{self, deg};
use super::preamble::axis_terms;
use super::{Built, Realisation, Side, SynthError, Tolerances, Tree};

/// The Foster form with the fewest elements, of Q (I) or 1/Q (II).
pub fn foster(qn: &Rational, tol: &Tolerances) -> Result<Realisation, SynthError> {
    let mut best: Option<Realisation> = None;
    let mut why = String::new();
    for (side, f, name) in [
        (Side::Admittance, qn.clone(), "foster-i"),
        (Side::Impedance, func::inv(qn), "foster-ii"),
    ] {
        match form(&f, side, tol) {
            Ok(b) => {
                if best
                    .as_ref()
                    .is_none_or(|x| b.cost() < x.tree.counts().total())
                {
                    best = Some(Realisation {
                        tree: b.tree,
                        method: name,
                        steps: b.steps,
                    });
                }
            }
            Err(e) => why.push_str(&format!("{}: {e}; ", side.letter())),
        }
    }
    best.ok_or(SynthError::NotApplicable {
        method: "foster",
        reason: format!(
            "neither Q nor 1/Q is a sum of positive partial fractions ({})",
            why.trim_end_matches("; ")
        ),
    })
}

fn form(f: &Rational, side: Side, tol: &Tolerances) -> Result<Built, String> {
    let poles = func::axis_poles(f, tol);
    let (mut parts, mut steps, rest) = axis_terms(f, side, &poles).map_err(|e| e.to_string())?;
    if !rest.num.is_zero() {
        let b = real_poles(&rest, side, tol)
            .ok_or_else(|| "poles off the axes or negative residues remain".to_string())?;
        parts.push(b.tree);
        steps.extend(b.steps);
    }
    if parts.is_empty() {
        return Err("nothing to realise".into());
    }
    Ok(Built {
        tree: side.sum(parts),
        steps,
        bott_duffin: 0,
        brune: 0,
    })
}

/// F (no axis poles) as c∞ + Σ K/(s + σ) or F(0) + Σ K s/(s + σ) with every
/// coefficient positive; `None` if neither applies.
pub fn real_poles(f: &Rational, side: Side, tol: &Tolerances) -> Option<Built> {
    if deg(&f.num) > deg(&f.den) {
        return None;
    }
    let mut sigmas = Vec::new();
    for z in roots(&f.den) {
        if z.re >= 0.0 || z.im.abs() > tol.axis * z.norm() {
            return None;
        }
        sigmas.push(-z.re);
    }
    sigmas.sort_by(f64::total_cmp);
    if sigmas.windows(2).any(|w| w[1] - w[0] <= 1e-6 * w[1]) {
        return None;
    }
    let dd = f.den.derivative();
    let at_inf = if deg(&f.num) == deg(&f.den) {
        f.num.leading() / f.den.leading()
    } else {
        0.0
    };
    let l = side.letter();
    // Form A: K/(s + σ) = 1/(s/K + σ/K).
    let ka: Vec<f64> = sigmas
        .iter()
        .map(|s| f.num.eval(-s) / dd.eval(-s))
        .collect();
    let small = 1e-12 * super::preamble::magnitude(f);
    if ka.iter().all(|k| *k > 0.0) && at_inf >= -small {
        let mut parts: Vec<Tree> = sigmas
            .iter()
            .zip(&ka)
            .map(|(s, k)| side.par(vec![side.c(1.0 / k), side.r(k / s)]))
            .collect();
        if at_inf > small {
            parts.push(side.r(at_inf));
        }
        return Some(Built {
            tree: side.sum(parts),
            steps: vec![format!("{l}: real poles {sigmas:.6?}, residues {ka:.6?}")],
            bott_duffin: 0,
            brune: 0,
        });
    }
    // Form B: K s/(s + σ) = 1/(1/K + σ/(K s)), K the residue of F/s at −σ.
    let kb: Vec<f64> = sigmas
        .iter()
        .map(|s| f.num.eval(-s) / (-s * dd.eval(-s)))
        .collect();
    let f0 = f.num.eval(0.0) / f.den.eval(0.0);
    if kb.iter().all(|k| *k > 0.0) && f0 >= -small {
        let mut parts: Vec<Tree> = sigmas
            .iter()
            .zip(&kb)
            .map(|(s, k)| side.par(vec![side.r(*k), side.l(k / s)]))
            .collect();
        if f0 > small {
            parts.push(side.r(f0));
        }
        return Some(Built {
            tree: side.sum(parts),
            steps: vec![format!("{l}/s: real poles {sigmas:.6?}, residues {kb:.6?}")],
            bott_duffin: 0,
            brune: 0,
        });
    }
    None
}
