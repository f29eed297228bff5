//! Renderers: codespan-reporting for people, a rustc-like JSON schema for tools.

use codespan_reporting::diagnostic as cs;
use codespan_reporting::term::{self, termcolor};
use serde::Serialize;

use super::{Diagnostic, Severity};
use crate::source::{SourceMap, Span};

/// Colour choice for terminal output.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RenderStyle {
    Plain,
    Colour,
}

fn to_codespan(diag: &Diagnostic, map: &SourceMap) -> cs::Diagnostic<crate::source::FileId> {
    let severity = match diag.severity {
        Severity::Error => cs::Severity::Error,
        Severity::Warning => cs::Severity::Warning,
        Severity::Note => cs::Severity::Note,
    };
    let mut labels = Vec::new();
    let mut notes = Vec::new();
    let valid = |s: Span| {
        !s.is_detached()
            && map
                .get(s.file)
                .is_some_and(|f| s.range().end <= f.text.len())
    };
    if valid(diag.primary.span) {
        labels.push(
            cs::Label::primary(diag.primary.span.file, diag.primary.span.range())
                .with_message(&diag.primary.message),
        );
    } else if !diag.primary.message.is_empty() {
        notes.push(diag.primary.message.clone());
    }
    for l in &diag.secondary {
        if valid(l.span) {
            labels.push(cs::Label::secondary(l.span.file, l.span.range()).with_message(&l.message));
        } else {
            notes.push(format!("note: {}", l.message));
        }
    }
    notes.extend(diag.notes.iter().map(|n| format!("note: {n}")));
    if let Some(h) = &diag.hint {
        notes.push(format!("help: {h}"));
    }
    cs::Diagnostic::new(severity)
        .with_code(diag.code)
        .with_message(&diag.title)
        .with_labels(labels)
        .with_notes(notes)
}

/// Renders diagnostics for a terminal (or plain text for snapshots).
pub fn render_human(diags: &[Diagnostic], map: &SourceMap, style: RenderStyle) -> String {
    let config = term::Config::default();
    let mut out = String::new();
    for d in diags {
        let cd = to_codespan(d, map);
        match style {
            RenderStyle::Plain => match term::emit_into_string(&config, map, &cd) {
                Ok(s) => out.push_str(&s),
                Err(e) => out.push_str(&format!("error[{}]: {} ({e})\n", d.code, d.title)),
            },
            RenderStyle::Colour => {
                let mut buf = termcolor::Buffer::ansi();
                if term::emit_to_write_style(&mut buf, &config, map, &cd).is_ok() {
                    out.push_str(&String::from_utf8_lossy(buf.as_slice()));
                } else {
                    out.push_str(&format!("error[{}]: {}\n", d.code, d.title));
                }
            }
        }
    }
    out
}

/// One span in the JSON schema (1-based lines and columns; columns in characters).
#[derive(Debug, Serialize)]
pub struct JsonSpan {
    pub file_name: String,
    pub byte_start: u32,
    pub byte_end: u32,
    pub line_start: usize,
    pub column_start: usize,
    pub line_end: usize,
    pub column_end: usize,
    pub is_primary: bool,
    pub label: String,
}

/// A note or help line attached to a diagnostic.
#[derive(Debug, Serialize)]
pub struct JsonChild {
    pub level: &'static str,
    pub message: String,
}

/// One diagnostic in the JSON schema.
#[derive(Debug, Serialize)]
pub struct JsonDiagnostic {
    pub message: String,
    pub code: &'static str,
    pub level: Severity,
    pub spans: Vec<JsonSpan>,
    pub children: Vec<JsonChild>,
    pub rendered: String,
}

fn json_span(map: &SourceMap, span: Span, primary: bool, label: &str) -> Option<JsonSpan> {
    let file = map.get(span.file)?;
    let (line_start, column_start) = file.line_col(span.start as usize);
    let (line_end, column_end) = file.line_col(span.end as usize);
    Some(JsonSpan {
        file_name: file.name.clone(),
        byte_start: span.start,
        byte_end: span.end,
        line_start,
        column_start,
        line_end,
        column_end,
        is_primary: primary,
        label: label.to_string(),
    })
}

/// Converts diagnostics to the JSON schema.
pub fn to_json(diags: &[Diagnostic], map: &SourceMap) -> Vec<JsonDiagnostic> {
    diags
        .iter()
        .map(|d| {
            let mut spans = Vec::new();
            let primary = json_span(map, d.primary.span, true, &d.primary.message);
            // A diagnostic with nowhere to point (a path, an option) keeps
            // its label as the first note, as the terminal renderer does.
            let unplaced = primary.is_none() && !d.primary.message.is_empty();
            spans.extend(primary);
            for l in &d.secondary {
                spans.extend(json_span(map, l.span, false, &l.message));
            }
            let mut children: Vec<JsonChild> = unplaced
                .then(|| d.primary.message.clone())
                .into_iter()
                .chain(d.notes.iter().cloned())
                .map(|message| JsonChild {
                    level: "note",
                    message,
                })
                .collect();
            if let Some(h) = &d.hint {
                children.push(JsonChild {
                    level: "help",
                    message: h.clone(),
                });
            }
            JsonDiagnostic {
                message: d.title.clone(),
                code: d.code,
                level: d.severity,
                spans,
                children,
                rendered: render_human(std::slice::from_ref(d), map, RenderStyle::Plain),
            }
        })
        .collect()
}

/// Renders diagnostics as one JSON document: `{"diagnostics": [...], "errors": n, "warnings": n}`.
pub fn render_json(diags: &[Diagnostic], map: &SourceMap) -> String {
    let errors = diags
        .iter()
        .filter(|d| d.severity == Severity::Error)
        .count();
    let warnings = diags
        .iter()
        .filter(|d| d.severity == Severity::Warning)
        .count();
    let doc = serde_json::json!({
        "diagnostics": to_json(diags, map),
        "errors": errors,
        "warnings": warnings,
    });
    serde_json::to_string_pretty(&doc).unwrap_or_else(|_| "{}".to_string())
}
