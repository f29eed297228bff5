//! Synthesis facts ([`SynthError`]) → diagnostics at the target's span.

use crate::diag::Diagnostic;
use crate::source::Span;
use crate::synth::SynthError;

/// The diagnostic, labelled at `span` (the target's expression).
pub fn synth_diagnostic(e: &SynthError, span: Span) -> Diagnostic {
    match e {
        SynthError::Zero => Diagnostic::error(
            "E0600",
            "target is zero",
            span,
            "Q(s) ≡ 0 here",
        )
        .with_note("an admittance of zero is an open circuit: there is no network to build")
        .with_hint("give a nonzero admittance"),
        SynthError::NotApplicable { method, reason } => Diagnostic::error(
            "E0601",
            format!("{method} synthesis does not apply to this target"),
            span,
            "not realisable in this form",
        )
        .with_note(reason.clone())
        .with_hint("use --method auto, brune or bott-duffin, which realise every positive-real function"),
        SynthError::NeedsLever => Diagnostic::error(
            "E0602",
            "a Brune cycle needs a lever",
            span,
            "a minimum function remains after the preamble",
        )
        .with_note("after removing every jω-axis pole and the minimum real part, Re Q(jω) touches zero at a finite ω with Q(jω) ≠ 0; Brune's cycle realises this with an ideal transformer, a lever")
        .with_hint("pass --allow-levers, or use --method bott-duffin for a transformerless network"),
        SynthError::Numerical { step } => Diagnostic::error(
            "E0603",
            "synthesis failed numerically",
            span,
            "this target",
        )
        .with_note(step.clone())
        .with_hint("try another --method; badly scaled or nearly degenerate coefficients make removal decisions ill-conditioned"),
        SynthError::NonPositive { method } => Diagnostic::error(
            "E0603",
            "synthesis failed numerically",
            span,
            "this target",
        )
        .with_note(format!("{method} produced an element value that is not positive and finite"))
        .with_hint("try another --method"),
        SynthError::Mismatch {
            error,
            tolerance,
            at_resonance,
        } => Diagnostic::error(
            "E0604",
            "synthesised network does not match the target",
            span,
            "this target",
        )
        .with_note(format!(
            "the re-derived admittance differs from the target by {error:.3e} (relative) {}; the tolerance is {tolerance:.1e}",
            if *at_resonance {
                "at one of the target's pole and zero frequencies: a resonance narrower than the verification grid's spacing, or a pole pair damped below the axis tolerance (1e-8) and built lossless"
            } else {
                "on the jω axis"
            }
        ))
        .with_hint("try another --method; this is a numerical failure, not a problem with the target"),
    }
}
