//! Printing diagnostics in the format the user chose.

use std::io::{IsTerminal, Write};

use super::{ColourChoice, CompileArgs, MessageFormat};
use crate::diag::{render_human, render_json, Diagnostic, RenderStyle};
use crate::source::SourceMap;

/// Prints diagnostics for one command.
pub struct Reporter {
    pub format: MessageFormat,
    pub style: RenderStyle,
}

impl Reporter {
    /// The reporter for a command's compile options.
    pub fn new(args: &CompileArgs) -> Reporter {
        let colour = match args.color {
            ColourChoice::Always => true,
            ColourChoice::Never => false,
            ColourChoice::Auto => {
                std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none()
            }
        };
        Reporter {
            format: args.message_format,
            style: if colour {
                RenderStyle::Colour
            } else {
                RenderStyle::Plain
            },
        }
    }

    /// Prints the diagnostics (human: stderr; JSON: one document on stdout).
    pub fn emit(&self, diags: &[Diagnostic], sources: &SourceMap) {
        match self.format {
            MessageFormat::Human => {
                let text = render_human(diags, sources, self.style);
                let mut err = std::io::stderr().lock();
                let _ = err.write_all(text.as_bytes());
                let errors = diags.iter().filter(|d| d.is_error()).count();
                let warnings = diags.len() - errors;
                if errors + warnings > 0 {
                    let _ = writeln!(err, "{}", summary(errors, warnings));
                }
            }
            MessageFormat::Json => {
                println!("{}", render_json(diags, sources));
            }
        }
    }
}

fn summary(errors: usize, warnings: usize) -> String {
    let plural = |n: usize, w: &str| {
        if n == 1 {
            format!("1 {w}")
        } else {
            format!("{n} {w}s")
        }
    };
    match (errors, warnings) {
        (0, w) => format!("{} emitted", plural(w, "warning")),
        (e, 0) => format!("{} emitted", plural(e, "error")),
        (e, w) => format!(
            "{} and {} emitted",
            plural(e, "error"),
            plural(w, "warning")
        ),
    }
}

/// The errors of a compilation other than E0300 (a target that is not
/// positive-real), which analysis commands report on rather than refuse.
pub fn errors_except_pr(c: &crate::Compilation) -> Vec<Diagnostic> {
    c.diagnostics
        .iter()
        .filter(|d| d.is_error() && d.code != "E0300")
        .cloned()
        .collect()
}
