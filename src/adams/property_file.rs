//! The generic shape of a parsed property file: sections holding entries,
//! free-text sub-blocks and at most one table, each item with its span.
//!
//! Names of sections, sub-blocks and keys are stored upper-case, so lookups
//! are case-insensitive. Numbers are finite as written (not yet unit-converted).

use crate::source::{FileId, Span};

/// A parsed property file.
#[derive(Debug, Clone, PartialEq)]
pub struct PropertyFile {
    /// The file the spans point into.
    pub file: FileId,
    /// The `[SECTION]` blocks, in file order.
    pub sections: Vec<Section>,
}

impl PropertyFile {
    /// The first section with this name (case-insensitive).
    pub fn section(&self, name: &str) -> Option<&Section> {
        self.sections
            .iter()
            .find(|s| s.name.eq_ignore_ascii_case(name))
    }

    /// An empty span at the start of the file, for things that are absent.
    pub fn start_span(&self) -> Span {
        Span::new(self.file, 0, 0)
    }
}

/// One `[NAME]` block and everything up to the next one.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// Upper-case name without brackets.
    pub name: String,
    /// The whole `[NAME]` header.
    pub header_span: Span,
    /// `KEY = value` lines, in file order.
    pub entries: Vec<Entry>,
    /// `(NAME)` sub-blocks such as `(COMMENTS)`.
    pub subsections: Vec<SubSection>,
    /// Rows of numbers, if the section has any (or a table header).
    pub table: Option<Table>,
}

impl Section {
    /// The entry with this key (case-insensitive).
    pub fn entry(&self, key: &str) -> Option<&Entry> {
        self.entries
            .iter()
            .find(|e| e.key.eq_ignore_ascii_case(key))
    }

    /// The sub-block with this name (case-insensitive, without parentheses).
    pub fn subsection(&self, name: &str) -> Option<&SubSection> {
        self.subsections
            .iter()
            .find(|s| s.name.eq_ignore_ascii_case(name))
    }
}

/// A `KEY = value` line.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry {
    /// Upper-case key.
    pub key: String,
    /// The key as written.
    pub key_span: Span,
    /// What follows the `=`.
    pub value: Value,
}

/// The right-hand side of an entry.
#[derive(Debug, Clone, PartialEq)]
pub struct Value {
    /// What kind of value it is.
    pub kind: ValueKind,
    /// The value as written, quotes included, trailing comment excluded.
    pub span: Span,
}

/// The kinds of entry value.
#[derive(Debug, Clone, PartialEq)]
pub enum ValueKind {
    /// One or more numbers separated by spaces (`OFFSET = 0.0 0.0 0.0`).
    Numbers(Vec<Number>),
    /// A string: quoted (`'inch'`, quotes removed) or a bare word.
    Text {
        /// The text without quotes.
        text: String,
        /// Whether it was written in quotes.
        quoted: bool,
    },
    /// A value already reported as an error; readers skip it silently.
    Invalid,
}

/// A finite number and where it was written.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Number {
    /// The value in the file's units.
    pub value: f64,
    /// The number as written.
    pub span: Span,
}

/// A `(NAME)` sub-block of free-text lines, such as `(COMMENTS)`.
#[derive(Debug, Clone, PartialEq)]
pub struct SubSection {
    /// Upper-case name without parentheses.
    pub name: String,
    /// The whole `(NAME)` line.
    pub span: Span,
    /// The text lines that follow, up to the next section or sub-block.
    pub lines: Vec<TextLine>,
}

/// One free-text line of a sub-block.
#[derive(Debug, Clone, PartialEq)]
pub struct TextLine {
    /// The text with quotes or braces removed.
    pub text: String,
    /// Whether it was a quoted string (`'...'` or `"..."`), as opposed to a
    /// `{label}` line or bare text such as `comment_string`.
    pub quoted: bool,
    /// The line as written.
    pub span: Span,
}

/// The rows of numbers in a section, with their optional header line.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    /// `{pen fz}`, or the brace-less `pen fz`.
    pub header: Option<TableHeader>,
    /// The rows that were read; rows with bad cells are reported and left out.
    pub rows: Vec<Row>,
    /// Whether some row was reported as an error and left out.
    pub had_errors: bool,
}

/// A table header line.
#[derive(Debug, Clone, PartialEq)]
pub struct TableHeader {
    /// Column names as written.
    pub columns: Vec<String>,
    /// Whether it was written in braces (`{pen fz}`), the proper Adams form.
    pub braced: bool,
    /// The header line as written.
    pub span: Span,
}

/// One row of a table.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The cells, in the file's units.
    pub cells: Vec<Number>,
    /// The row as written.
    pub span: Span,
}
