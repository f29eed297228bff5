//! MSC Adams property files: `.tir` tyre files (`AIR_BASIC` / `TYR1500`) and
//! `.rdf` 3D road files.
//!
//! Input: the text of one property file. Output: a generic [`PropertyFile`]
//! (sections, `KEY = value` entries, tables, free-text sub-blocks, each with
//! spans), and from it a [`Tyre`] or a [`Road`] with every quantity in SI units.
//!
//! Invariant: every number handed out is finite and already converted from
//! the file's `[UNITS]` block to SI (metre, newton, kilogram, second, radian).
//! Problems are reported to a [`Sink`](crate::diag::Sink) as `E0400`–`E0404`
//! diagnostics whose spans point at the offending text; no input panics.
//!
//! The reader accepts both the proper Adams forms (`{comment_string}`,
//! `{pen fz}`) and the brace-less forms found in text extracted from PDFs
//! (`comment_string`, `comment_string)`, `pen fz`, `node x_value y_value z_value`).
//! A bare line of words with no `=` that is followed by rows of numbers is taken
//! as a table header.

mod lex;
mod lookup;
mod parse;
mod property_file;
mod road;
mod tyre;
mod units;

pub use parse::parse;
pub use property_file::{
    Entry, Number, PropertyFile, Row, Section, SubSection, Table, TableHeader, TextLine, Value,
    ValueKind,
};
pub use road::{read_road, Road};
pub use tyre::{read_tyre, Tyre};
pub use units::{si_factor, Dim, UnitKind, Units};

/// `E0400`: a line could not be read.
const SYNTAX: &str = "E0400";
/// `E0401`: a required section or key is absent.
const MISSING: &str = "E0401";
/// `E0402`: the `[UNITS]` block names an unknown unit.
const UNKNOWN_UNIT: &str = "E0402";
/// `E0403`: a table is malformed.
const BAD_TABLE: &str = "E0403";
/// `E0404`: a value has the wrong type or is out of range.
const BAD_VALUE: &str = "E0404";
