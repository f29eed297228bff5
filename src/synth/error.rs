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
    /// The re-derived admittance differs from the target.
    Mismatch { error: f64, tolerance: f64 },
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
