//! Diagnostics of the checker that several checks share.

use crate::diag::Diagnostic;
use crate::source::Span;
use crate::units::{describe, Dim};

/// E0102: a name defined twice.
pub fn duplicate(name: &str, span: Span, previous: Span) -> Diagnostic {
    Diagnostic::error(
        "E0102",
        "duplicate definition",
        span,
        format!("`{name}` is defined again here"),
    )
    .with_secondary(previous, format!("`{name}` was first defined here"))
    .with_hint("rename one of them")
}

/// How a possibly unknown dimension reads in a message.
pub fn dim_text(dim: Option<Dim>) -> String {
    match dim {
        Some(d) => describe(d),
        None => "a number without unit".to_string(),
    }
}

/// E0200 for two operands of `op` with different dimensions.
pub fn mismatch(op: &str, lhs: (Span, Dim), rhs: (Span, Dim)) -> Diagnostic {
    Diagnostic::error(
        "E0200",
        "dimension mismatch",
        rhs.0,
        format!("this is {}", describe(rhs.1)),
    )
    .with_secondary(lhs.0, format!("this is {}", describe(lhs.1)))
    .with_note(format!("both sides of `{op}` must have the same dimension"))
    .with_hint(format!(
        "convert one side; the left-hand side is in {}",
        unit_hint(lhs.1)
    ))
}

/// E0200 for a value of the wrong dimension where `what` is expected.
pub fn expected(what: &str, want: Dim, found: Dim, at: Span, context: Span) -> Diagnostic {
    let mut d = Diagnostic::error(
        "E0200",
        "dimension mismatch",
        at,
        format!("expected {}, found {}", describe(want), describe(found)),
    )
    .with_note(format!("{what} must be {}", describe(want)));
    if context != at && !context.is_detached() {
        d = d.with_secondary(context, "expected because of this");
    }
    d.with_hint(format!("write the value in {}", unit_hint(want)))
}

/// A unit that writes the dimension, for hints.
pub fn unit_hint(dim: Dim) -> String {
    match crate::units::KINDS.iter().find(|k| k.dim == dim) {
        Some(k) if dim.is_one() => k.name.to_string(),
        Some(k) if k.unit == dim.to_string() => k.unit.to_string(),
        Some(k) => format!("{} (SI: {dim})", k.unit),
        None => dim.to_string(),
    }
}
