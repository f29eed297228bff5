//! A command's face: its diagnostics and its result → the terminal.
//!
//! `--message-format human` (the default): diagnostics are rendered on
//! stderr as they are reported, with one summary line at the end, and the
//! result is printed on stdout as it is produced — byte for byte what the
//! command printed before faces existed.
//!
//! `--message-format json`: stdout carries exactly one JSON document,
//! `{"diagnostics": [...], "errors": n, "warnings": n}` as `lgnc check`
//! prints, plus `"result"` when the command produced output: the JSON value
//! with `--format json`, otherwise the text it would have printed, as a
//! string. To that end the result is captured while the command runs
//! (`out!`/`outln!` write through `write_out`).
//!
//! Every byte for stdout goes through [`write_stdout`]: once the reader
//! has gone (`lgnc bode … | head -c 10`), the process exits 0 with nothing
//! on stderr, as ripgrep does, instead of panicking in `println!`.

use std::fmt::Arguments;
use std::io::{IsTerminal, Write};
use std::sync::Mutex;

use super::{ColourChoice, CompileArgs, MessageFormat};
use crate::diag::{render_human, to_json, Diagnostic, JsonDiagnostic, RenderStyle, Severity};
use crate::driver::errors::Failure;
use crate::source::SourceMap;

/// The result text captured under `--message-format json` (`None`: print).
static CAPTURE: Mutex<Option<String>> = Mutex::new(None);

/// Writes result text: to stdout, or into the capture.
pub fn write_out(args: Arguments<'_>) {
    let mut capture = CAPTURE.lock().unwrap_or_else(|e| e.into_inner());
    match capture.as_mut() {
        Some(buf) => {
            let _ = std::fmt::Write::write_fmt(buf, args);
        }
        None => {
            drop(capture);
            write_stdout(|out| out.write_fmt(args));
        }
    }
}

/// Runs one write to stdout. A closed pipe (`EPIPE`) ends the process with
/// exit 0 and nothing on stderr: the reader has what it wanted. Any other
/// failure (`> /dev/full`) is E0759 on stderr and exit 2.
pub fn write_stdout(write: impl FnOnce(&mut std::io::StdoutLock<'static>) -> std::io::Result<()>) {
    let mut out = std::io::stdout().lock();
    if let Err(e) = write(&mut out) {
        drop(out);
        stdout_failed(&e);
    }
}

/// Flushes stdout under the rules of [`write_stdout`].
pub fn flush_stdout() {
    write_stdout(|out| out.flush());
}

fn stdout_failed(e: &std::io::Error) -> ! {
    if e.kind() != std::io::ErrorKind::BrokenPipe {
        let d = crate::driver::errors::unwritable(std::path::Path::new("<stdout>"), e);
        let text = render_human(
            std::slice::from_ref(&*d.diagnostic),
            &SourceMap::new(),
            RenderStyle::Plain,
        );
        let _ = std::io::stderr().lock().write_all(text.as_bytes());
        std::process::exit(i32::from(d.exit));
    }
    std::process::exit(i32::from(super::EXIT_OK))
}

/// Unlocated failures raised deep in a command (see [`raise`]), reported
/// when its face finishes.
static PENDING: Mutex<Vec<Diagnostic>> = Mutex::new(Vec::new());

/// Records a failure that has no source text to point at (an option, a
/// path, a run-time fact) for the running command's face; returns its exit
/// code.
pub fn raise(f: Failure) -> u8 {
    PENDING
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .push(*f.diagnostic);
    f.exit
}

/// Records a run warning (W0751) that has no source text to point at.
pub fn warn(message: impl Into<String>) {
    let d = Diagnostic::warning(
        "W0751",
        "run warning",
        crate::source::Span::DETACHED,
        message,
    );
    PENDING.lock().unwrap_or_else(|e| e.into_inner()).push(d);
}

/// Prints diagnostics and the result of one command.
pub struct Face {
    pub format: MessageFormat,
    pub style: RenderStyle,
    /// Whether the result is a JSON document (`--format json`).
    result_json: bool,
    json: Vec<JsonDiagnostic>,
    errors: usize,
    warnings: usize,
}

impl Face {
    /// The face for a command's options; `result_json` when it prints JSON.
    pub fn new(args: &CompileArgs, result_json: bool) -> Face {
        let colour = match args.color {
            ColourChoice::Always => true,
            ColourChoice::Never => false,
            ColourChoice::Auto => {
                std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none()
            }
        };
        if args.message_format == MessageFormat::Json {
            *CAPTURE.lock().unwrap_or_else(|e| e.into_inner()) = Some(String::new());
        }
        Face {
            format: args.message_format,
            style: if colour {
                RenderStyle::Colour
            } else {
                RenderStyle::Plain
            },
            result_json,
            json: Vec::new(),
            errors: 0,
            warnings: 0,
        }
    }

    /// Reports diagnostics whose spans lie in `sources`.
    pub fn report(&mut self, diags: &[Diagnostic], sources: &SourceMap) {
        self.errors += diags.iter().filter(|d| d.is_error()).count();
        self.warnings += diags
            .iter()
            .filter(|d| d.severity == Severity::Warning)
            .count();
        match self.format {
            MessageFormat::Human => {
                let text = render_human(diags, sources, self.style);
                let _ = std::io::stderr().lock().write_all(text.as_bytes());
            }
            MessageFormat::Json => self.json.extend(to_json(diags, sources)),
        }
    }

    /// Reports a failure and returns its exit code.
    pub fn fail(&mut self, f: Failure, sources: &SourceMap) -> u8 {
        self.report(std::slice::from_ref(&*f.diagnostic), sources);
        f.exit
    }

    /// Reports a failure without source text (an option or a path).
    pub fn fail_unlocated(&mut self, f: Failure) -> u8 {
        self.fail(f, &SourceMap::new())
    }

    /// Ends the command: the summary line, or the one JSON document.
    pub fn finish(mut self, exit: u8) -> u8 {
        let pending = std::mem::take(&mut *PENDING.lock().unwrap_or_else(|e| e.into_inner()));
        self.report(&pending, &SourceMap::new());
        let captured = CAPTURE.lock().unwrap_or_else(|e| e.into_inner()).take();
        match self.format {
            MessageFormat::Human => {
                if self.errors + self.warnings > 0 {
                    eprintln!("{}", summary(self.errors, self.warnings));
                }
            }
            MessageFormat::Json => {
                let mut doc = serde_json::json!({
                    "diagnostics": self.json,
                    "errors": self.errors,
                    "warnings": self.warnings,
                });
                if let Some(text) = captured.filter(|t| !t.is_empty()) {
                    doc["result"] = result_value(text, self.result_json);
                }
                let text = serde_json::to_string_pretty(&doc).unwrap_or_else(|_| "{}".to_string());
                write_stdout(|out| writeln!(out, "{text}"));
            }
        }
        flush_stdout();
        exit
    }
}

/// The captured result: parsed when it is one JSON document, else the text.
fn result_value(text: String, json: bool) -> serde_json::Value {
    if json {
        if let Ok(v) = serde_json::from_str::<serde_json::Value>(&text) {
            return v;
        }
    }
    serde_json::Value::String(text)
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

/// The diagnostics of a compilation other than E0300 errors (a target that
/// is not positive-real), which analysis commands report on rather than
/// refuse: its warnings and its blocking errors.
pub fn except_pr(c: &crate::Compilation) -> Vec<Diagnostic> {
    c.diagnostics
        .iter()
        .filter(|d| !(d.is_error() && d.code == "E0300"))
        .cloned()
        .collect()
}

/// Whether a list of diagnostics holds an error.
pub fn has_errors(diags: &[Diagnostic]) -> bool {
    diags.iter().any(Diagnostic::is_error)
}

/// Raises an unlocated error by its exit code: E0750 (usage, exit 2),
/// E0767 (the input cannot be run, exit 1) or E0768 (numerical, exit 3).
pub fn fail(exit: u8, message: impl std::fmt::Display) -> u8 {
    let (code, title) = match exit {
        super::EXIT_USAGE => ("E0750", "invalid command line"),
        super::EXIT_NUMERIC => ("E0768", "numerical failure"),
        _ => ("E0767", "the command cannot run on this input"),
    };
    let diagnostic = crate::driver::errors::unlocated(code, title, message.to_string());
    raise(Failure::new(diagnostic, exit))
}
