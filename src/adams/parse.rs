//! Line parser: property-file text → [`PropertyFile`].
//!
//! Each line is one of: blank or comment (`$` to end of line, or a line
//! starting with `!`), `[SECTION]`, `(SUB_BLOCK)`, a free-text line inside a
//! sub-block, `{table header}`, `KEY = value`, a bare-word table header, or a
//! table row of numbers. Inside a sub-block every line up to the next
//! `[SECTION]` or `(SUB_BLOCK)` is free text. Errors are reported and parsing
//! goes on with the next line, so one run reports every problem of the file.

use super::lex::{classify, is_key, strip_comment, Token};
use super::property_file::{
    Entry, Number, PropertyFile, Row, Section, SubSection, Table, TableHeader, TextLine, Value,
    ValueKind,
};
use super::{BAD_TABLE, BAD_VALUE, MISSING, SYNTAX};
use crate::diag::{Diagnostic, Sink};
use crate::source::{FileId, Span};
use std::collections::HashMap;

/// Parses a property file. Returns `None` only if the file has no `[SECTION]`
/// header at all (reported as `E0401`); other errors are reported and the
/// offending lines left out.
pub fn parse(file: FileId, text: &str, sink: &mut Sink) -> Option<PropertyFile> {
    let mut p = Parser {
        file,
        text,
        sink,
        sections: Vec::new(),
        names: HashMap::new(),
        keys: HashMap::new(),
        in_text: false,
    };
    for line in text.split_inclusive('\n') {
        p.line(line);
    }
    p.close_section();
    if p.sections.is_empty() {
        let label = "no `[SECTION]` header in this file";
        let d = Diagnostic::error(
            MISSING,
            "missing property sections",
            Span::new(file, 0, 0),
            label,
        );
        p.sink.push(d.with_hint(
            "an Adams property file starts with `[MDI_HEADER]`; check that this is a .tir or .rdf file",
        ));
        return None;
    }
    Some(PropertyFile {
        file,
        sections: p.sections,
    })
}

struct Parser<'t, 's> {
    file: FileId,
    text: &'t str,
    sink: &'s mut Sink,
    sections: Vec<Section>,
    /// Header span of each section name seen so far.
    names: HashMap<String, Span>,
    /// Key span of each key of the current section.
    keys: HashMap<String, Span>,
    /// Inside a `(SUB_BLOCK)`: lines are free text until the next header.
    in_text: bool,
}

impl<'t> Parser<'t, '_> {
    /// The span of `sub`, which must be a slice of `self.text`.
    fn span(&self, sub: &str) -> Span {
        let start = (sub.as_ptr() as usize).saturating_sub(self.text.as_ptr() as usize);
        Span::new(self.file, start, start + sub.len())
    }

    fn error(
        &self,
        code: &'static str,
        title: &str,
        at: &str,
        label: impl Into<String>,
    ) -> Diagnostic {
        Diagnostic::error(code, title, self.span(at), label)
    }

    fn line(&mut self, raw: &'t str) {
        let raw = raw.strip_prefix('\u{feff}').unwrap_or(raw);
        let t = strip_comment(raw).trim();
        if t.is_empty() || t.starts_with('!') {
            return;
        }
        if let Some(body) = t.strip_prefix('[') {
            self.section_header(t, body);
        } else if let Some(body) = t.strip_prefix('(') {
            self.subsection_header(t, body);
        } else if self.in_text {
            self.text_line(t);
        } else if let Some(body) = t.strip_prefix('{') {
            self.table_header(t, body);
        } else if t.starts_with(['\'', '"']) {
            let d = self.error(
                SYNTAX,
                "text outside a sub-block",
                t,
                "free text is not allowed here",
            );
            self.sink.push(d.with_hint(
                "put comment strings after a `(COMMENTS)` line, or write `KEY = 'text'`",
            ));
        } else if let Some((key, value)) = t.split_once('=') {
            self.entry(t, key, value);
        } else {
            self.data_line(t);
        }
    }

    fn section_header(&mut self, t: &'t str, body: &'t str) {
        self.close_section();
        self.in_text = false;
        let name = match body.split_once(']') {
            Some((name, rest)) => {
                let rest = rest.trim();
                if !rest.is_empty() {
                    let d = self.error(
                        SYNTAX,
                        "unexpected text after section header",
                        rest,
                        "nothing may follow `]`",
                    );
                    self.sink.push(d);
                }
                name.trim()
            }
            None => {
                let d = self.error(SYNTAX, "unclosed section header", t, "expected `]`");
                self.sink
                    .push(d.with_hint("section headers are written `[NAME]`"));
                body.trim()
            }
        };
        if !is_key(name) {
            let label = if name.is_empty() {
                "empty section name"
            } else {
                "not a valid section name"
            };
            let d = self.error(SYNTAX, "invalid section name", t, label);
            self.sink
                .push(d.with_hint("section names are letters, digits and `_`, such as `[UNITS]`"));
        }
        let name = name.to_ascii_uppercase();
        let header_span = self.span(t);
        if let Some(&first) = self.names.get(&name) {
            self.sink.push(
                Diagnostic::error(
                    SYNTAX,
                    "duplicate section",
                    header_span,
                    format!("[{name}] appears a second time"),
                )
                .with_secondary(first, "first defined here")
                .with_hint("merge the two sections; only the first is read"),
            );
        }
        self.names.entry(name.clone()).or_insert(header_span);
        self.keys.clear();
        self.sections.push(Section {
            name,
            header_span,
            entries: Vec::new(),
            subsections: Vec::new(),
            table: None,
        });
    }

    /// Reports a bare-word header line that was never followed by rows: it
    /// was most likely an entry with its `=` missing.
    fn close_section(&mut self) {
        let Some(section) = self.sections.last_mut() else {
            return;
        };
        let Some(table) = &section.table else { return };
        let Some(header) = &table.header else { return };
        if header.braced || !table.rows.is_empty() || table.had_errors {
            return;
        }
        let span = header.span;
        if let [word] = header.columns.as_slice() {
            if is_key(word) {
                let key = word.to_ascii_uppercase();
                let value = Value {
                    kind: ValueKind::Invalid,
                    span,
                };
                let _ = self.add_entry(Entry {
                    key,
                    key_span: span,
                    value,
                });
            }
        }
        self.sink.push(
            Diagnostic::error(
                SYNTAX,
                "expected `KEY = value`",
                span,
                "this line has no `=` and no table rows follow it",
            )
            .with_hint("write `KEY = value`, or follow a table header with rows of numbers"),
        );
    }

    fn subsection_header(&mut self, t: &'t str, body: &'t str) {
        let name = match body.split_once(')') {
            Some((name, rest)) if rest.trim().is_empty() => name.trim(),
            Some(_) => {
                let d = self.error(
                    SYNTAX,
                    "unexpected text after sub-block name",
                    t,
                    "nothing may follow `)`",
                );
                self.sink.push(
                    d.with_hint("sub-block names are written `(COMMENTS)` on a line of their own"),
                );
                return;
            }
            None => {
                let d = self.error(SYNTAX, "unclosed sub-block name", t, "expected `)`");
                self.sink
                    .push(d.with_hint("sub-block names are written `(COMMENTS)`"));
                return;
            }
        };
        let span = self.span(t);
        let Some(section) = self.sections.last_mut() else {
            let d = self.error(
                SYNTAX,
                "sub-block outside a section",
                t,
                "no `[SECTION]` header above this line",
            );
            self.sink
                .push(d.with_hint("`(COMMENTS)` belongs in `[MDI_HEADER]`"));
            return;
        };
        section.subsections.push(SubSection {
            name: name.to_ascii_uppercase(),
            span,
            lines: Vec::new(),
        });
        self.in_text = true;
    }

    fn text_line(&mut self, t: &'t str) {
        let quoted = ['\'', '"']
            .into_iter()
            .find_map(|q| t.strip_prefix(q).and_then(|s| s.strip_suffix(q)));
        let braced = t.strip_prefix('{').and_then(|s| s.strip_suffix('}'));
        let line = match (quoted, braced) {
            (Some(text), _) => (text.to_string(), true),
            (None, Some(text)) => (text.trim().to_string(), false),
            (None, None) => (t.to_string(), false),
        };
        let span = self.span(t);
        if let Some(sub) = self
            .sections
            .last_mut()
            .and_then(|s| s.subsections.last_mut())
        {
            sub.lines.push(TextLine {
                text: line.0,
                quoted: line.1,
                span,
            });
        }
    }

    fn table_header(&mut self, t: &'t str, body: &'t str) {
        let Some(inner) = body.strip_suffix('}') else {
            let d = self.error(
                SYNTAX,
                "unclosed table header",
                t,
                "expected `}` at the end of the line",
            );
            self.sink
                .push(d.with_hint("table headers are written `{pen fz}`"));
            return;
        };
        let header = TableHeader {
            columns: inner.split_whitespace().map(str::to_string).collect(),
            braced: true,
            span: self.span(t),
        };
        self.set_header(t, header);
    }

    fn set_header(&mut self, t: &'t str, header: TableHeader) {
        let Some(section) = self.sections.last_mut() else {
            let d = self.error(
                SYNTAX,
                "table outside a section",
                t,
                "no `[SECTION]` header above this line",
            );
            self.sink.push(d);
            return;
        };
        let table = section.table.get_or_insert_with(Table::default);
        let problem = match (&table.header, table.rows.first()) {
            (_, Some(row)) => Some((row.span, "table header after rows", "the rows start here")),
            (Some(first), None) => Some((first.span, "second table header", "first header here")),
            (None, None) => None,
        };
        match problem {
            Some((other, title, note)) => {
                table.had_errors = true;
                let d = self.error(
                    SYNTAX,
                    title,
                    t,
                    "a section holds one table with one header",
                );
                self.sink.push(d.with_secondary(other, note));
            }
            None => table.header = Some(header),
        }
    }

    fn entry(&mut self, t: &'t str, key: &'t str, value: &'t str) {
        let eq_at = self.span(t).start as usize + key.len();
        let eq = Span::new(self.file, eq_at, eq_at + 1);
        let (key, value) = (key.trim(), value.trim());
        if self.sections.is_empty() {
            let d = self.error(
                SYNTAX,
                "entry outside a section",
                t,
                "no `[SECTION]` header above this line",
            );
            self.sink
                .push(d.with_hint("add a header such as `[MODEL]` above this line"));
            return;
        }
        if !is_key(key) {
            let (at, label) = if key.is_empty() {
                (t, "expected a key before `=`")
            } else {
                (key, "not a valid key")
            };
            let d = self.error(SYNTAX, "invalid key", at, label);
            self.sink
                .push(d.with_hint("keys are letters, digits and `_`, such as `UNLOADED_RADIUS`"));
            return;
        }
        let value = self.value(value, eq);
        let key_span = self.span(key);
        let key = key.to_ascii_uppercase();
        let label = format!("{key} is set a second time in this section");
        if let Err(first) = self.add_entry(Entry {
            key,
            key_span,
            value,
        }) {
            self.sink.push(
                Diagnostic::error(SYNTAX, "duplicate key", key_span, label)
                    .with_secondary(first, "first set here")
                    .with_hint("remove one of the two lines; only the first is read"),
            );
        }
    }

    /// Adds an entry to the current section, or returns the span of the
    /// key already set there.
    fn add_entry(&mut self, entry: Entry) -> Result<(), Span> {
        if let Some(&first) = self.keys.get(&entry.key) {
            return Err(first);
        }
        let Some(section) = self.sections.last_mut() else {
            return Ok(());
        };
        self.keys.insert(entry.key.clone(), entry.key_span);
        section.entries.push(entry);
        Ok(())
    }

    /// Parses the text after `=`; `eq` is the span of the `=`.
    fn value(&mut self, v: &'t str, eq: Span) -> Value {
        if v.is_empty() {
            let d = Diagnostic::error(SYNTAX, "missing value", eq, "expected a value after `=`");
            self.sink
                .push(d.with_hint("write a number or a quoted string, such as `LENGTH = 'meter'`"));
            return Value {
                kind: ValueKind::Invalid,
                span: eq,
            };
        }
        if let Some(q) = ['\'', '"'].into_iter().find(|q| v.starts_with(*q)) {
            let body = v.get(1..).unwrap_or("");
            let Some((inner, rest)) = body.split_once(q) else {
                let d = self.error(
                    SYNTAX,
                    "unterminated string",
                    v,
                    format!("expected a closing `{q}`"),
                );
                self.sink
                    .push(d.with_hint(format!("close the string with `{q}`")));
                return Value {
                    kind: ValueKind::Invalid,
                    span: self.span(v),
                };
            };
            let rest = rest.trim();
            if !rest.is_empty() {
                let d = self.error(
                    SYNTAX,
                    "unexpected text after string",
                    rest,
                    "nothing may follow the closing quote",
                );
                self.sink
                    .push(d.with_hint("start trailing comments with `$`"));
            }
            let span = self.span(v.get(..inner.len() + 2).unwrap_or(v));
            let kind = ValueKind::Text {
                text: inner.to_string(),
                quoted: true,
            };
            return Value { kind, span };
        }
        let span = self.span(v);
        let mut numbers = Vec::new();
        let mut overflow = None;
        for tok in v.split_whitespace() {
            match classify(tok) {
                Token::Num(value) => numbers.push(Number {
                    value,
                    span: self.span(tok),
                }),
                Token::Overflow => overflow = overflow.or(Some(tok)),
                Token::Word => {
                    let kind = ValueKind::Text {
                        text: v.to_string(),
                        quoted: false,
                    };
                    return Value { kind, span };
                }
            }
        }
        if let Some(tok) = overflow {
            let d = self.error(
                BAD_VALUE,
                "invalid property value",
                tok,
                "number out of range",
            );
            self.sink
                .push(d.with_note("property values must be finite 64-bit floating-point numbers"));
            return Value {
                kind: ValueKind::Invalid,
                span,
            };
        }
        Value {
            kind: ValueKind::Numbers(numbers),
            span,
        }
    }

    /// A line without `=`: a table row, a bare-word table header, or an entry
    /// whose `=` is missing.
    fn data_line(&mut self, t: &'t str) {
        let toks: Vec<(&'t str, Token)> = t.split_whitespace().map(|s| (s, classify(s))).collect();
        let Some(in_table) = self.sections.last().map(|s| s.table.is_some()) else {
            let d = self.error(
                SYNTAX,
                "data outside a section",
                t,
                "no `[SECTION]` header above this line",
            );
            self.sink
                .push(d.with_hint("add a header such as `[AIR_CURVE]` above this line"));
            return;
        };
        let bad = toks.iter().find(|(_, k)| !matches!(k, Token::Num(_)));
        let all_words = toks.iter().all(|(_, k)| matches!(k, Token::Word));
        let first_is_word = matches!(toks.first(), Some((_, Token::Word)));
        match bad {
            None => {
                let cells = toks
                    .iter()
                    .filter_map(|(s, k)| match k {
                        Token::Num(value) => Some(Number {
                            value: *value,
                            span: self.span(s),
                        }),
                        _ => None,
                    })
                    .collect();
                let row = Row {
                    cells,
                    span: self.span(t),
                };
                if let Some(section) = self.sections.last_mut() {
                    section
                        .table
                        .get_or_insert_with(Table::default)
                        .rows
                        .push(row);
                }
            }
            Some(_) if !in_table && all_words => {
                let header = TableHeader {
                    columns: toks.iter().map(|(s, _)| s.to_string()).collect(),
                    braced: false,
                    span: self.span(t),
                };
                self.set_header(t, header);
            }
            Some(_) if !in_table && first_is_word => self.missing_equals(t, &toks),
            Some((cell, kind)) => {
                if let Some(section) = self.sections.last_mut() {
                    section.table.get_or_insert_with(Table::default).had_errors = true;
                }
                let label = match kind {
                    Token::Overflow => "number out of range",
                    _ => "expected a number",
                };
                let d = self.error(BAD_TABLE, "invalid property table", cell, label);
                self.sink.push(d.with_note(
                    "table rows are whitespace-separated finite numbers; this row is left out",
                ));
            }
        }
    }

    /// Reports `KEY value` (no `=`) and records `KEY` as already reported.
    fn missing_equals(&mut self, t: &'t str, toks: &[(&'t str, Token)]) {
        let key = toks.first().map_or("", |(s, _)| *s);
        let rest = t.get(key.len()..).unwrap_or("").trim();
        let d = self.error(
            SYNTAX,
            "missing `=` in entry",
            t,
            format!("expected `=` after `{key}`"),
        );
        self.sink
            .push(d.with_hint(format!("write `{key} = {rest}`")));
        if is_key(key) {
            let key_span = self.span(key);
            let value = Value {
                kind: ValueKind::Invalid,
                span: self.span(t),
            };
            let key = key.to_ascii_uppercase();
            let _ = self.add_entry(Entry {
                key,
                key_span,
                value,
            });
        }
    }
}
