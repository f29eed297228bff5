//! Typed, diagnosing access to a [`PropertyFile`]: required sections and
//! keys (`E0401`), numbers converted to SI (`E0404`), and tables with a fixed
//! column count (`E0403`). Shared by the tyre and road readers.

use super::property_file::{Entry, PropertyFile, Row, Section, ValueKind};
use super::units::{read_units, Dim, Units};
use super::{BAD_TABLE, BAD_VALUE, MISSING};
use crate::diag::{did_you_mean, Diagnostic, Sink};
use crate::source::Span;

/// A number read from the file: its SI value, as written, and where.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Quantity {
    /// The value converted to SI.
    pub si: f64,
    /// The value as written, in file units.
    pub raw: f64,
    /// Where it was written.
    pub span: Span,
}

/// Reads typed values out of a parsed file, reporting what is wrong.
pub(crate) struct Reader<'a, 's> {
    pub pf: &'a PropertyFile,
    pub units: Units,
    pub sink: &'s mut Sink,
}

impl<'a, 's> Reader<'a, 's> {
    /// A reader for `pf`, with its `[UNITS]` block already read.
    pub fn new(pf: &'a PropertyFile, sink: &'s mut Sink) -> Reader<'a, 's> {
        let units = read_units(pf, sink);
        Reader { pf, units, sink }
    }

    /// Reports an error.
    pub fn push(&mut self, d: Diagnostic) {
        self.sink.push(d);
    }

    /// Checks `[MDI_HEADER] FILE_TYPE` if present; false (reported) if the
    /// file is of another type.
    pub fn file_type(&mut self, expected: &str) -> bool {
        let Some(entry) = self
            .pf
            .section("MDI_HEADER")
            .and_then(|s| s.entry("FILE_TYPE"))
        else {
            return true;
        };
        match &entry.value.kind {
            ValueKind::Text { text, .. } if !text.trim().eq_ignore_ascii_case(expected) => {
                self.push(
                    Diagnostic::error(
                        BAD_VALUE,
                        "invalid property value",
                        entry.value.span,
                        format!("expected FILE_TYPE = '{expected}'"),
                    )
                    .with_note(format!("FILE_TYPE is '{}'", text.trim()))
                    .with_hint(format!(
                        "check that the right file was given; a .{expected} file is needed here"
                    )),
                );
                false
            }
            _ => true,
        }
    }

    /// A required section (`E0401` at the start of the file if absent).
    pub fn section(&mut self, name: &str) -> Option<&'a Section> {
        let found = self.pf.section(name);
        if found.is_none() {
            let names = self.pf.sections.iter().map(|s| s.name.as_str());
            let similar = did_you_mean(name, names).and_then(|n| self.pf.section(n));
            let label = format!("no [{name}] section in this file");
            let d = Diagnostic::error(MISSING, "missing property", self.pf.start_span(), label);
            let d = match similar {
                Some(s) => d
                    .with_secondary(s.header_span, format!("is this [{name}]?"))
                    .with_hint(format!("rename [{}] to [{name}]", s.name)),
                None => d.with_hint(format!("add a [{name}] section")),
            };
            self.push(d);
        }
        found
    }

    /// A required entry of `section` (`E0401` at the section header if absent).
    pub fn entry<'b>(&mut self, section: &'b Section, key: &str) -> Option<&'b Entry> {
        let found = section.entry(key);
        if found.is_none() {
            let keys = section.entries.iter().map(|e| e.key.as_str());
            let similar = did_you_mean(key, keys).and_then(|k| section.entry(k));
            let elsewhere = self
                .pf
                .sections
                .iter()
                .find_map(|s| Some((s, s.entry(key)?)));
            let label = format!("[{}] has no {key}", section.name);
            let d = Diagnostic::error(MISSING, "missing property", section.header_span, label);
            let d = match (similar, elsewhere) {
                (Some(e), _) => d
                    .with_secondary(e.key_span, format!("is this {key}?"))
                    .with_hint(format!("rename `{}` to `{key}`", e.key)),
                (None, Some((other, e))) => d
                    .with_secondary(e.key_span, format!("found in [{}]", other.name))
                    .with_hint(format!("move {key} to [{}]", section.name)),
                (None, None) => d.with_hint(format!("add `{key} = value` to [{}]", section.name)),
            };
            self.push(d);
        }
        found
    }

    /// A required string entry, as written (quotes removed) with its span.
    pub fn text<'b>(&mut self, section: &'b Section, key: &str) -> Option<(&'b str, Span)> {
        let entry = self.entry(section, key)?;
        match &entry.value.kind {
            ValueKind::Text { text, .. } => Some((text.trim(), entry.value.span)),
            ValueKind::Numbers(_) => {
                let d = Diagnostic::error(
                    BAD_VALUE,
                    "invalid property value",
                    entry.value.span,
                    "expected a string",
                );
                self.push(d.with_hint(format!("write `{key} = '...'` with the text in quotes")));
                None
            }
            ValueKind::Invalid => None,
        }
    }

    /// A required single number of dimension `dim`, converted to SI.
    pub fn number(&mut self, section: &Section, key: &str, dim: Dim) -> Option<Quantity> {
        let entry = self.entry(section, key)?;
        self.numbers_of(entry, 1, dim)?.first().copied()
    }

    /// An optional single number: `None` without a report if the key is absent.
    pub fn optional_number(
        &mut self,
        section: &Section,
        key: &str,
        dim: Dim,
    ) -> Option<Option<Quantity>> {
        match section.entry(key) {
            None => Some(None),
            Some(entry) => Some(self.numbers_of(entry, 1, dim)?.first().copied()),
        }
    }

    /// Exactly `n` numbers of dimension `dim` from `entry`, converted to SI.
    pub fn numbers_of(&mut self, entry: &Entry, n: usize, dim: Dim) -> Option<Vec<Quantity>> {
        let span = entry.value.span;
        let expected = if n == 1 {
            "a number".to_string()
        } else {
            format!("{n} numbers")
        };
        match &entry.value.kind {
            ValueKind::Numbers(nums) if nums.len() == n => nums
                .iter()
                .map(|x| self.convert(x.value, dim, x.span))
                .collect(),
            ValueKind::Numbers(nums) => {
                let label = format!("expected {expected}, found {}", nums.len());
                self.push(Diagnostic::error(
                    BAD_VALUE,
                    "invalid property value",
                    span,
                    label,
                ));
                None
            }
            ValueKind::Text { .. } => {
                let label = format!("expected {expected}, found text");
                let d = Diagnostic::error(BAD_VALUE, "invalid property value", span, label);
                self.push(d.with_hint(format!("write `{} = ` followed by {expected}", entry.key)));
                None
            }
            ValueKind::Invalid => None,
        }
    }

    /// Converts one number to SI, reporting a non-finite result.
    pub fn convert(&mut self, raw: f64, dim: Dim, span: Span) -> Option<Quantity> {
        let si = self.units.to_si(raw, dim);
        if si.is_finite() {
            return Some(Quantity { si, raw, span });
        }
        let d = Diagnostic::error(
            BAD_VALUE,
            "invalid property value",
            span,
            "value out of range in SI units",
        );
        self.push(d.with_note(format!(
            "{raw} times the unit factor {} is not a finite number",
            self.units.factor(dim)
        )));
        None
    }

    /// Reports `E0404` at `q` unless `ok`: `key` must be `expected`.
    pub fn check(&mut self, q: Quantity, ok: bool, key: &str, expected: &str) -> bool {
        if !ok {
            let d = Diagnostic::error(
                BAD_VALUE,
                "invalid property value",
                q.span,
                format!("{key} must be {expected}"),
            );
            self.push(d.with_note(format!(
                "{key} = {} in the file, {} in SI units",
                q.raw,
                short(q.si)
            )));
        }
        ok
    }

    /// The rows of `section`'s table if every row has `columns` cells;
    /// `what` names the columns for messages (`"pen fz"`). Reports a missing
    /// table (`E0401`) and rows of the wrong width (`E0403`).
    pub fn table<'b>(
        &mut self,
        section: &'b Section,
        columns: usize,
        what: &str,
    ) -> Option<&'b [Row]> {
        let Some(table) = &section.table else {
            let label = format!("[{}] has no table", section.name);
            let d = Diagnostic::error(MISSING, "missing property", section.header_span, label);
            self.push(d.with_hint(format!(
                "add rows of {columns} numbers ({what}) after the header"
            )));
            return None;
        };
        let mut ok = !table.had_errors;
        for row in &table.rows {
            if row.cells.len() != columns {
                ok = false;
                let label = format!("row has {} cells, expected {columns}", row.cells.len());
                let d = Diagnostic::error(BAD_TABLE, "invalid property table", row.span, label);
                self.push(d.with_note(format!("[{}] rows are: {what}", section.name)));
            }
        }
        ok.then_some(table.rows.as_slice())
    }
}

/// `x` to 10 significant digits, without trailing zeros (`-0.2159`).
fn short(x: f64) -> String {
    let rounded: f64 = format!("{x:.9e}").parse().unwrap_or(x);
    rounded.to_string()
}
