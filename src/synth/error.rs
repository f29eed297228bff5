//! Synthesis errors as facts; the driver turns them into diagnostics
//! (`driver::synth_diagnostic`) at the target's span.

/// Why synthesis produced no network.
#[derive(Debug, Clone, PartialEq)]
pub enum SynthError {
    /// Q ≡ 0: an open circuit, nothing to build.
    Zero,
    /// The method does not apply to this function.
    NotApplicable {
        method: &'static str,
        reason: String,
    },
    /// A Brune cycle was needed and levers are not allowed.
    NeedsLever,
    /// A removal step could not be carried out in floating point.
    Numerical { step: String },
    /// A built element value or lever ratio is not positive and finite.
    NonPositive { method: &'static str },
    /// The re-derived admittance differs from the target (`at_resonance`:
    /// at the target's pole and zero frequencies, not on the log grid).
    Mismatch {
        error: f64,
        tolerance: f64,
        at_resonance: bool,
    },
}

impl SynthError {
    /// Whether the failure is numerical (exit code 3) rather than about the input.
    pub fn is_numerical(&self) -> bool {
        matches!(
            self,
            SynthError::Numerical { .. }
                | SynthError::NonPositive { .. }
                | SynthError::Mismatch { .. }
        )
    }
}

impl std::fmt::Display for SynthError {
    /// The fact in words (the driver adds the target's location and a hint).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SynthError::Zero => f.write_str("the target is zero"),
            SynthError::NotApplicable { method, reason } => write!(f, "{method}: {reason}"),
            SynthError::NeedsLever => f.write_str("a Brune cycle needs a lever"),
            SynthError::Numerical { step } => f.write_str(step),
            SynthError::NonPositive { method } => write!(
                f,
                "{method} produced an element value that is not positive and finite"
            ),
            SynthError::Mismatch {
                error,
                tolerance,
                at_resonance,
            } => write!(
                f,
                "the network differs from the target by {error:.3e}{} (tolerance {tolerance:.1e})",
                if *at_resonance {
                    " at a pole or zero frequency"
                } else {
                    ""
                }
            ),
        }
    }
}
