//! Positive-realness failures in words, for diagnostics and reports.

use super::PrError;
use crate::algebra::C64;

fn pole_text(p: &Option<C64>) -> String {
    match p {
        None => "s = ∞".to_string(),
        Some(p) if p.im == 0.0 => format!("s = {}", fmt(p.re)),
        Some(p) => format!(
            "s = {} {} {}j",
            fmt(p.re),
            if p.im < 0.0 { "−" } else { "+" },
            fmt(p.im.abs())
        ),
    }
}

fn fmt(x: f64) -> String {
    if x == 0.0 {
        "0".to_string()
    } else if (1e-3..1e5).contains(&x.abs()) {
        let s = format!("{x:.6}");
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        format!("{x:.4e}")
    }
}

/// The failed condition (label text) and the numbers behind it (note text).
pub fn describe(e: &PrError) -> (String, String) {
    match e {
        PrError::NotFinite => (
            "a coefficient is not finite".into(),
            "the admittance could not be evaluated".into(),
        ),
        PrError::DegreeDifference { difference } => (
            "degrees of numerator and denominator differ by more than one".into(),
            format!(
                "deg N − deg D = {difference}; a positive-real function has |deg N − deg D| ≤ 1"
            ),
        ),
        PrError::RightHalfPlanePole { pole } => (
            "a pole lies in the right half-plane".into(),
            format!(
                "pole at {}: the response grows without bound",
                pole_text(&Some(*pole))
            ),
        ),
        PrError::RightHalfPlaneZero { zero } => (
            "a zero lies in the right half-plane".into(),
            format!(
                "zero at {}: 1/Q has a right-half-plane pole",
                pole_text(&Some(*zero))
            ),
        ),
        PrError::MultipleAxisPole { pole, multiplicity } => (
            "a pole or zero on the jω axis is not simple".into(),
            format!(
                "{} has multiplicity {multiplicity}; jω-axis poles and zeros must be simple",
                pole_text(pole)
            ),
        ),
        PrError::NegativeResidue { pole, residue } => (
            "a jω-axis pole has a residue that is not positive".into(),
            format!(
                "residue at {} is {}{}; it must be real and positive",
                pole_text(pole),
                fmt(residue.re),
                if residue.im != 0.0 {
                    format!(
                        " {} {}j",
                        if residue.im < 0.0 { "−" } else { "+" },
                        fmt(residue.im.abs())
                    )
                } else {
                    String::new()
                }
            ),
        ),
        PrError::NotHurwitz => (
            "N + D is not strictly Hurwitz".into(),
            "a pole or zero lies on or right of the jω axis in a way that is not passive".into(),
        ),
        PrError::NegativeRealPart {
            from,
            to,
            omega_min,
            min,
        } => {
            let band = if to.is_infinite() {
                format!("ω > {} rad/s", fmt(*from))
            } else if *from == 0.0 {
                format!("0 ≤ ω < {} rad/s", fmt(*to))
            } else {
                format!("{} < ω < {} rad/s", fmt(*from), fmt(*to))
            };
            (
                "Re Q(jω) < 0 in a frequency band".into(),
                format!(
                    "Re Q(jω) < 0 for {band}; its minimum is {} at ω = {} rad/s",
                    fmt(*min),
                    fmt(*omega_min)
                ),
            )
        }
    }
}
