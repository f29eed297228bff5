//! Text → [`ast::File`]: the pest grammar in `grammar/lgn.pest`, driven one
//! top-level item at a time so that a syntax error in one item does not hide
//! the errors of the next.
//!
//! Invariant: every node of the returned tree has a span into `file`, and the
//! returned tree holds exactly the items that parsed without error.

pub(crate) mod comments;
mod error;
mod lower;

use std::num::NonZeroUsize;
use std::sync::Once;

use pest::Parser;

use crate::ast;
use crate::diag::{Diagnostic, Sink};
use crate::source::{FileId, Span};

pub use error::describe_rule;

/// The pest parser generated from `grammar/lgn.pest`.
#[derive(pest_derive::Parser)]
#[grammar = "../grammar/lgn.pest"]
pub struct LgnParser;

/// Deepest bracket nesting accepted before parsing.
pub const MAX_NESTING: usize = 64;

/// Deepest nesting of one expression tree (unary operators, operators
/// inside brackets, a power whose exponent holds a unary minus); a flat
/// chain such as `1 + 1 + … + 1` is one level whatever its length.
pub const MAX_EXPR_DEPTH: usize = 512;

/// E0790 at `span`: an expression nesting `depth` levels, deeper than
/// [`MAX_EXPR_DEPTH`].
pub fn too_deep(span: Span, depth: usize) -> Diagnostic {
    Diagnostic::error(
        "E0790",
        "expression nests too deeply",
        span,
        "this expression nests too deeply",
    )
    .with_note(format!(
        "it nests {depth} levels deep; an expression may nest at most {MAX_EXPR_DEPTH} levels (a flat chain such as `a + b + c` is one level, however long)"
    ))
    .with_hint("remove repeated signs (`- -x` is `x`), or split the expression into named constants")
}

/// Largest source accepted (bytes); larger files are refused with a diagnostic.
pub const MAX_SOURCE_BYTES: usize = 16 << 20;

/// The keywords that begin an item.
pub const ITEM_KEYWORDS: &[&str] = &[
    "use",
    "const",
    "network",
    "target",
    "tyre",
    "road",
    "airframe",
    "gear",
    "aircraft",
    "landing",
    "drop_test",
    "study",
];

fn configure_pest() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        pest::set_error_detail(true);
        // A generous bound on rule calls per parse keeps adversarial input from hanging.
        pest::set_call_limit(NonZeroUsize::new(50_000_000));
    });
}

/// Parses a whole file, reporting syntax errors into `sink` and recovering at
/// the next top-level item.
pub fn parse(file: FileId, text: &str, sink: &mut Sink) -> ast::File {
    configure_pest();
    let mut items = Vec::new();
    if !check_limits(file, text, sink) {
        return ast::File { items };
    }
    if let Some(start) = unterminated_comment(text) {
        sink.push(
            Diagnostic::error(
                "E0001",
                "syntax error",
                Span::new(file, start, start + 2),
                "this block comment is never closed",
            )
            .with_note("everything after it is part of the comment")
            .with_hint("close it with `*/`"),
        );
    }
    let mut pos = 0;
    loop {
        pos = skip_trivia(text, pos);
        if pos >= text.len() {
            break;
        }
        let rest = &text[pos..];
        match LgnParser::parse(Rule::item, rest) {
            Ok(mut pairs) => {
                let Some(pair) = pairs.next() else { break };
                let end = pair.as_span().end();
                let lowerer = lower::Lowerer::new(file, pos);
                match lowerer.item(pair) {
                    Ok(item) => items.push(item),
                    Err(diags) => sink.extend(diags),
                }
                sink.extend(lowerer.take_warnings());
                if end == 0 {
                    break;
                }
                pos += end;
            }
            Err(err) => {
                sink.push(error::syntax_error(file, text, pos, &err));
                match next_item_start(text, pos) {
                    Some(next) => pos = next,
                    None => break,
                }
            }
        }
    }
    ast::File { items }
}

/// Parses a command-line expression (`--expr`).
pub fn parse_expr(file: FileId, text: &str) -> Result<ast::Expr, Vec<Diagnostic>> {
    parse_input(
        file,
        text,
        Rule::expr_input,
        |lowerer, mut inner| match inner.find(|p| p.as_rule() == Rule::expr) {
            Some(e) => lowerer.expr(e),
            None => Err(vec![empty_input(file)]),
        },
    )
}

/// Parses a `--set name=value` assignment.
pub fn parse_set(file: FileId, text: &str) -> Result<(ast::Ident, ast::Expr), Vec<Diagnostic>> {
    parse_input(file, text, Rule::set_input, |lowerer, mut inner| {
        match (inner.next(), inner.next()) {
            (Some(name), Some(value)) => Ok((lowerer.ident(name), lowerer.expr(value)?)),
            _ => Err(vec![empty_input(file)]),
        }
    })
}

/// Parses a whole command-line input with `rule` and lowers its parts with `lower`.
fn parse_input<T>(
    file: FileId,
    text: &str,
    rule: Rule,
    lower: impl FnOnce(&lower::Lowerer, pest::iterators::Pairs<'_, Rule>) -> Result<T, Vec<Diagnostic>>,
) -> Result<T, Vec<Diagnostic>> {
    configure_pest();
    let mut sink = Sink::new();
    if !check_limits(file, text, &mut sink) {
        return Err(sink.into_sorted());
    }
    match LgnParser::parse(rule, text) {
        Ok(mut pairs) => {
            // Command-line inputs carry no warnings: a `--set` literal that
            // underflows is not reported (the model's own literals are).
            let lowerer = lower::Lowerer::new(file, 0);
            match pairs.next() {
                Some(input) => lower(&lowerer, input.into_inner()),
                None => Err(vec![empty_input(file)]),
            }
        }
        Err(err) => Err(vec![error::syntax_error(file, text, 0, &err)]),
    }
}

fn empty_input(file: FileId) -> Diagnostic {
    Diagnostic::error(
        "E0001",
        "syntax error",
        Span::new(file, 0, 0),
        "expected an expression",
    )
}

/// Refuses input that is too large or nests too deeply to parse safely.
fn check_limits(file: FileId, text: &str, sink: &mut Sink) -> bool {
    if text.len() > MAX_SOURCE_BYTES {
        sink.push(
            Diagnostic::error(
                "E0002",
                "file too large",
                Span::new(file, 0, 0),
                "this file is refused",
            )
            .with_note(format!(
                "{} bytes; the limit is {MAX_SOURCE_BYTES}",
                text.len()
            )),
        );
        return false;
    }
    let mut depth = 0usize;
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'"' => {
                i += 1;
                while i < bytes.len() && bytes[i] != b'"' && bytes[i] != b'\n' {
                    i += if bytes[i] == b'\\' { 2 } else { 1 };
                }
            }
            b'/' if bytes.get(i + 1) == Some(&b'/') => {
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
            }
            b'/' if bytes.get(i + 1) == Some(&b'*') => {
                i = skip_block_comment(text, i);
                continue;
            }
            b'(' | b'[' | b'{' => {
                depth += 1;
                if depth > MAX_NESTING {
                    sink.push(
                        Diagnostic::error(
                            "E0002",
                            "nesting too deep",
                            Span::new(file, i, i + 1),
                            "this bracket is too deep",
                        )
                        .with_note(format!("brackets may nest at most {MAX_NESTING} levels"))
                        .with_hint("split the expression into named networks or constants"),
                    );
                    return false;
                }
            }
            b')' | b']' | b'}' => depth = depth.saturating_sub(1),
            _ => {}
        }
        i += 1;
    }
    true
}

/// Skips whitespace and non-doc comments from `pos`.
pub(crate) fn skip_trivia(text: &str, mut pos: usize) -> usize {
    let bytes = text.as_bytes();
    loop {
        while pos < bytes.len() && matches!(bytes[pos], b' ' | b'\t' | b'\r' | b'\n') {
            pos += 1;
        }
        if text[pos..].starts_with('\u{FEFF}') {
            pos += '\u{FEFF}'.len_utf8();
            continue;
        }
        let rest = &text[pos..];
        let is_doc = rest.starts_with("///") && !rest.starts_with("////");
        if rest.starts_with("//") && !is_doc {
            while pos < bytes.len() && bytes[pos] != b'\n' {
                pos += 1;
            }
        } else if rest.starts_with("/*") {
            pos = skip_block_comment(text, pos);
        } else {
            return pos;
        }
    }
}

/// The end of a (nestable) block comment starting at `start`.
fn skip_block_comment(text: &str, start: usize) -> usize {
    let bytes = text.as_bytes();
    let mut depth = 0usize;
    let mut i = start;
    while i + 1 < bytes.len() {
        if bytes[i] == b'/' && bytes[i + 1] == b'*' {
            depth += 1;
            i += 2;
        } else if bytes[i] == b'*' && bytes[i + 1] == b'/' {
            depth -= 1;
            i += 2;
            if depth == 0 {
                return i;
            }
        } else {
            i += 1;
        }
    }
    bytes.len()
}

/// The start of the next line after the one containing `pos` that begins, in
/// column 0, with an item keyword or a doc comment.
fn next_item_start(text: &str, pos: usize) -> Option<usize> {
    let mut line_start = text[pos..].find('\n').map(|i| pos + i + 1)?;
    while line_start < text.len() {
        let line = &text[line_start..];
        let word_end = line
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .unwrap_or(line.len());
        if line.starts_with("///") || ITEM_KEYWORDS.contains(&&line[..word_end]) {
            return Some(line_start);
        }
        line_start = match line.find('\n') {
            Some(i) => line_start + i + 1,
            None => return None,
        };
    }
    None
}

/// The start of a `/*` comment (outside strings and line comments) that is never closed.
fn unterminated_comment(text: &str) -> Option<usize> {
    comments::scan(text)
        .into_iter()
        .find(|c| !c.closed)
        .map(|c| c.start)
}
