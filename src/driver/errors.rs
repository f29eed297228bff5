//! The driver's own diagnostics: facts about the command line, the input
//! files and the run (a file that cannot be read, a name that is not there,
//! a simulation that failed) → a [`Diagnostic`] with a stable code of the
//! block E0750–E0799 (and W0750–W0751), so that every face renders them
//! through the one renderer, as terminal text or JSON.
//!
//! Spans: a `--set` or an item has a place to point at; a path or an
//! option does not, and then the primary span is [`Span::DETACHED`] and the
//! label becomes the first note.

use std::path::Path;

use crate::diag::Diagnostic;
use crate::source::Span;

/// Exit code: success.
pub const EXIT_OK: u8 = 0;
/// Exit code: the input has errors.
pub const EXIT_INPUT: u8 = 1;
/// Exit code: usage or I/O error.
pub const EXIT_USAGE: u8 = 2;
/// Exit code: a numerical failure.
pub const EXIT_NUMERIC: u8 = 3;

/// A located error or warning with the exit code it stands for.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// Boxed: a `Result<_, Failure>` stays small on its `Ok` path.
    pub diagnostic: Box<Diagnostic>,
    pub exit: u8,
}

impl Failure {
    /// A failure with an exit code.
    pub fn new(diagnostic: Diagnostic, exit: u8) -> Failure {
        Failure {
            diagnostic: Box::new(diagnostic),
            exit,
        }
    }

    /// An input error (exit 1).
    pub fn input(diagnostic: Diagnostic) -> Failure {
        Failure::new(diagnostic, EXIT_INPUT)
    }

    /// A usage or I/O error (exit 2).
    pub fn usage(diagnostic: Diagnostic) -> Failure {
        Failure::new(diagnostic, EXIT_USAGE)
    }

    /// A numerical failure (exit 3).
    pub fn numeric(diagnostic: Diagnostic) -> Failure {
        Failure::new(diagnostic, EXIT_NUMERIC)
    }
}

/// An error that has no place in a source file to point at.
pub fn unlocated(code: &'static str, title: &str, message: impl Into<String>) -> Diagnostic {
    Diagnostic::error(code, title, Span::DETACHED, message)
}

/// E0500: an input file is missing or unreadable.
pub fn unreadable(path: &Path, reason: impl std::fmt::Display) -> Failure {
    Failure::usage(
        unlocated(
            "E0500",
            "cannot read file",
            format!("cannot read `{}`: {reason}", path.display()),
        )
        .with_hint("check the path; it is relative to the current directory"),
    )
}

/// E0500 for a file that exists but cannot be read as text (not UTF-8, no
/// permission): an input error, as `lgnc check` reports it (exit 1).
pub fn unreadable_input(path: &Path, reason: impl std::fmt::Display) -> Diagnostic {
    unlocated(
        "E0500",
        "cannot read file",
        format!("cannot read `{}`", path.display()),
    )
    .with_note(reason.to_string())
}

/// E0500 when `path` is not a readable file.
pub fn require_file(path: &Path) -> Result<(), Failure> {
    if path.is_file() {
        Ok(())
    } else {
        Err(unreadable(path, "no such file"))
    }
}

/// E0750: the arguments do not make a command.
pub fn usage(message: impl Into<String>) -> Failure {
    Failure::usage(unlocated("E0750", "invalid command line", message))
}

/// E0759: an output file could not be written.
pub fn unwritable(path: &Path, reason: impl std::fmt::Display) -> Failure {
    Failure::usage(unlocated(
        "E0759",
        "cannot write file",
        format!("cannot write `{}`: {reason}", path.display()),
    ))
}
