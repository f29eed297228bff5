//! Byte offsets ↔ LSP positions (0-based line, UTF-16 code units), file
//! paths ↔ `file://` URIs, and [`Diagnostic`] → `lsp_types::Diagnostic`.
//!
//! Invariant: every conversion accepts any input; out-of-range positions
//! clamp (as the LSP specification asks for characters past a line's end)
//! or return `None`, never panic.

use std::path::{Path, PathBuf};
use std::str::FromStr;

use lsp_types as lsp;

use crate::diag::{Diagnostic, Severity};
use crate::source::{FileId, SourceMap, Span};

/// The LSP position of byte `offset` in `text` (clamped to the text and to a
/// character boundary).
pub fn position(text: &str, offset: usize) -> lsp::Position {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let line_start = text[..offset].rfind('\n').map_or(0, |i| i + 1);
    let line = text[..line_start].matches('\n').count();
    let character: usize = text[line_start..offset].chars().map(char::len_utf16).sum();
    lsp::Position::new(to_u32(line), to_u32(character))
}

/// The byte offset of an LSP position; a character past the end of its line
/// means the line's end. `None` when the line does not exist.
pub fn offset(text: &str, pos: lsp::Position) -> Option<usize> {
    let line = pos.line as usize;
    let mut start = 0;
    for _ in 0..line {
        start += text[start..].find('\n')? + 1;
    }
    let rest = &text[start..];
    let line_text = &rest[..rest.find('\n').unwrap_or(rest.len())];
    let line_text = line_text.strip_suffix('\r').unwrap_or(line_text);
    let mut units = 0usize;
    for (i, c) in line_text.char_indices() {
        if units >= pos.character as usize {
            return Some(start + i);
        }
        units += c.len_utf16();
    }
    Some(start + line_text.len())
}

/// Like [`offset`], but a missing line means the end of the text.
pub fn offset_clamped(text: &str, pos: lsp::Position) -> usize {
    offset(text, pos).unwrap_or(text.len())
}

/// The LSP range of a byte range of `text`.
pub fn range(text: &str, start: usize, end: usize) -> lsp::Range {
    lsp::Range::new(position(text, start), position(text, end.max(start)))
}

/// The range covering all of `text`.
pub fn whole(text: &str) -> lsp::Range {
    range(text, 0, text.len())
}

/// Applies one `didChange` content change (full text or a range edit).
pub fn apply_change(text: &mut String, change: &lsp::TextDocumentContentChangeEvent) {
    match change.range {
        None => text.clone_from(&change.text),
        Some(r) => {
            let a = offset_clamped(text, r.start);
            let b = offset_clamped(text, r.end);
            let (a, b) = (a.min(b), a.max(b));
            text.replace_range(a..b, &change.text);
        }
    }
}

fn to_u32(n: usize) -> u32 {
    u32::try_from(n).unwrap_or(u32::MAX)
}

/// The file path of a `file://` URI (percent-decoded), if it is one.
pub fn uri_to_path(uri: &lsp::Uri) -> Option<PathBuf> {
    let rest = uri.as_str().strip_prefix("file://")?;
    // `file://host/path` is not a local file; `file:///path` has an empty host.
    let path = rest.strip_prefix("localhost").unwrap_or(rest);
    if !path.starts_with('/') {
        return None;
    }
    let path = path.split(['?', '#']).next().unwrap_or(path);
    let bytes = percent_decode(path)?;
    Some(PathBuf::from(String::from_utf8(bytes).ok()?))
}

fn percent_decode(s: &str) -> Option<Vec<u8>> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = s.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    Some(out)
}

/// The `file://` URI of an absolute path (relative paths are made absolute).
pub fn path_to_uri(path: &Path) -> Option<lsp::Uri> {
    let abs = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir().ok()?.join(path)
    };
    let text = abs.to_str()?;
    let mut s = String::from("file://");
    for &byte in text.as_bytes() {
        let keep = byte.is_ascii_alphanumeric() || b"/-._~".contains(&byte);
        if keep {
            s.push(char::from(byte));
        } else {
            s.push_str(&format!("%{byte:02X}"));
        }
    }
    lsp::Uri::from_str(&s).ok()
}

/// The LSP range of a span in its file of `sources`, if the span is attached.
pub fn span_range(sources: &SourceMap, span: Span) -> Option<lsp::Range> {
    if span.is_detached() {
        return None;
    }
    let f = sources.get(span.file)?;
    Some(range(&f.text, span.start as usize, span.end as usize))
}

/// Converts one diagnostic whose primary span lies in `file` (or elsewhere:
/// then it is shown at `fallback` with its real place as related information).
/// `uri_of` names the files of secondary labels.
pub fn diagnostic(
    d: &Diagnostic,
    sources: &SourceMap,
    file: FileId,
    fallback: lsp::Range,
    uri_of: &dyn Fn(FileId) -> Option<lsp::Uri>,
) -> lsp::Diagnostic {
    let here = d.primary.span.file == file;
    let range = if here {
        span_range(sources, d.primary.span).unwrap_or(fallback)
    } else {
        fallback
    };
    let mut message = d.title.clone();
    if !here && !d.primary.span.is_detached() {
        if let Some(f) = sources.get(d.primary.span.file) {
            message = format!("in `{}`: {message}", f.name);
        }
    }
    if !d.primary.message.is_empty() {
        message.push('\n');
        message.push_str(&d.primary.message);
    }
    for n in &d.notes {
        message.push_str("\nnote: ");
        message.push_str(n);
    }
    if let Some(h) = &d.hint {
        message.push_str("\nhelp: ");
        message.push_str(h);
    }
    let mut related = Vec::new();
    let mut relate = |span: Span, msg: &str| {
        if let (Some(uri), Some(r)) = (uri_of(span.file), span_range(sources, span)) {
            related.push(lsp::DiagnosticRelatedInformation {
                location: lsp::Location::new(uri, r),
                message: msg.to_string(),
            });
        }
    };
    if !here {
        relate(d.primary.span, &d.primary.message);
    }
    for l in &d.secondary {
        relate(l.span, &l.message);
    }
    lsp::Diagnostic {
        range,
        severity: Some(match d.severity {
            Severity::Error => lsp::DiagnosticSeverity::ERROR,
            Severity::Warning => lsp::DiagnosticSeverity::WARNING,
            Severity::Note => lsp::DiagnosticSeverity::INFORMATION,
        }),
        code: Some(lsp::NumberOrString::String(d.code.to_string())),
        code_description: None,
        source: Some("lgnc".to_string()),
        message,
        related_information: (!related.is_empty()).then_some(related),
        tags: None,
        data: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positions_count_utf16_units() {
        let text = "ab\nµ𝄞x\n";
        // µ is 2 bytes and 1 unit; 𝄞 is 4 bytes and 2 units.
        assert_eq!(position(text, 3 + 2 + 4), lsp::Position::new(1, 3));
        assert_eq!(offset(text, lsp::Position::new(1, 3)), Some(9));
        assert_eq!(offset(text, lsp::Position::new(1, 99)), Some(10));
        assert_eq!(offset(text, lsp::Position::new(2, 0)), Some(11));
        assert_eq!(offset(text, lsp::Position::new(3, 0)), None);
        // Inside a multi-byte character: clamped back to its start.
        assert_eq!(position(text, 4), lsp::Position::new(1, 0));
        assert_eq!(position(text, 999), lsp::Position::new(2, 0));
    }

    #[test]
    fn paths_round_trip_through_uris() {
        let p = Path::new("/tmp/a b/µ.lgn");
        let uri = path_to_uri(p).expect("an absolute UTF-8 path has a URI");
        assert_eq!(uri.as_str(), "file:///tmp/a%20b/%C2%B5.lgn");
        assert_eq!(uri_to_path(&uri).as_deref(), Some(p));
    }

    #[test]
    fn range_edits_apply_in_place() {
        let mut t = "const a = 1;\n".to_string();
        let change = lsp::TextDocumentContentChangeEvent {
            range: Some(lsp::Range::new(
                lsp::Position::new(0, 10),
                lsp::Position::new(0, 11),
            )),
            range_length: None,
            text: "2 m".into(),
        };
        apply_change(&mut t, &change);
        assert_eq!(t, "const a = 2 m;\n");
    }
}
