//! `.rdf` 3D road files (`METHOD = '3D'`, triangles of `[NODES]` and
//! `[ELEMENTS]`) → [`Road`] in SI units.
//!
//! Node coordinates and `[REFSYS] OFFSET` are lengths; the friction
//! coefficient `mu` is dimensionless. Node numbers in the file are 1-based and
//! must run 1, 2, 3, ... in order; the [`Road`] holds 0-based indices.

use super::lookup::{Quantity, Reader};
use super::parse::parse;
use super::property_file::{PropertyFile, Row, Section};
use super::units::Dim;
use super::{BAD_TABLE, BAD_VALUE};
use crate::diag::{Diagnostic, Sink};
use crate::source::FileId;

/// A 3D road of triangles, coordinates in metres.
#[derive(Debug, Clone, PartialEq)]
pub struct Road {
    /// `[MODEL] METHOD` as written (`3D`).
    pub method: String,
    /// Node coordinates (x, y, z) \[m\] in the road reference frame.
    pub nodes: Vec<[f64; 3]>,
    /// Triangles: three distinct 0-based indices into `nodes`, and the
    /// friction coefficient `mu` (non-negative).
    pub elements: Vec<([usize; 3], f64)>,
    /// `[REFSYS] OFFSET` \[m\] of the road frame; zero if absent.
    pub offset_m: [f64; 3],
}

/// Reads a 3D road file. Returns `None` if any error was reported for this
/// file. Checks that `NUMBER_OF_NODES` and `NUMBER_OF_ELEMENTS` match the
/// number of table rows and that element node numbers refer to existing nodes.
pub fn read_road(file: FileId, text: &str, sink: &mut Sink) -> Option<Road> {
    let before = sink.error_count();
    let pf = parse(file, text, sink)?;
    let road = read(&pf, sink);
    if sink.error_count() > before {
        return None;
    }
    road
}

fn read(pf: &PropertyFile, sink: &mut Sink) -> Option<Road> {
    let mut r = Reader::new(pf, sink);
    if !r.file_type("rdf") {
        return None;
    }
    let method = method(&mut r);
    let offset = refsys(&mut r);
    let node_section = r.section("NODES");
    let nodes = node_section.and_then(|s| nodes(&mut r, s));
    // Element node numbers are checked against the node rows, even if the
    // node count or a node row is wrong.
    let node_rows = node_section
        .and_then(|s| s.table.as_ref())
        .filter(|t| !t.had_errors)
        .map(|t| t.rows.len());
    let elements = r.section("ELEMENTS");
    let elements = elements.and_then(|s| elements_of(&mut r, s, node_rows));
    Some(Road {
        method: method?,
        nodes: nodes?,
        elements: elements?,
        offset_m: offset?,
    })
}

/// `[MODEL] METHOD`, which must be `3D`.
fn method(r: &mut Reader) -> Option<String> {
    let model = r.section("MODEL")?;
    let (method, span) = r.text(model, "METHOD")?;
    if !method.eq_ignore_ascii_case("3D") {
        r.push(
            Diagnostic::error(
                BAD_VALUE,
                "invalid property value",
                span,
                "unsupported road method",
            )
            .with_note(format!("METHOD is '{method}'"))
            .with_hint("lgnc reads 3D triangle roads: METHOD = '3D' with [NODES] and [ELEMENTS]"),
        );
        return None;
    }
    Some(method.to_string())
}

/// `[REFSYS]`: optional OFFSET (3 lengths); a rotation is not supported.
fn refsys(r: &mut Reader) -> Option<[f64; 3]> {
    let Some(refsys) = r.pf.section("REFSYS") else {
        return Some([0.0; 3]);
    };
    if let Some(rot) = r.optional_number(refsys, "ROTATION_ANGLE_XY_PLANE", Dim::ANGLE)? {
        let ok = rot.si == 0.0;
        r.check(
            rot,
            ok,
            "ROTATION_ANGLE_XY_PLANE",
            "0 (rotated roads are not supported)",
        );
    }
    let Some(entry) = refsys.entry("OFFSET") else {
        return Some([0.0; 3]);
    };
    match r.numbers_of(entry, 3, Dim::LENGTH)?.as_slice() {
        [x, y, z] => Some([x.si, y.si, z.si]),
        _ => None,
    }
}

/// `NUMBER_OF_...` as a count, reported if it is not a whole number ≥ 0.
fn count(r: &mut Reader, section: &Section, key: &str) -> Option<Quantity> {
    let q = r.number(section, key, Dim::NONE)?;
    r.check(q, index(q.si).is_some(), key, "a whole number")
        .then_some(q)
}

/// Reports a count that differs from the number of table rows.
fn check_count(r: &mut Reader, count: Option<Quantity>, rows: &[Row], key: &str) -> bool {
    let Some(count) = count else { return false };
    if index(count.si) == Some(rows.len()) {
        return true;
    }
    let label = format!(
        "{key} = {} but the table has {} row(s)",
        count.raw,
        rows.len()
    );
    let d = Diagnostic::error(BAD_TABLE, "invalid property table", count.span, label);
    let d = match rows.last() {
        Some(last) => d.with_secondary(last.span, "last row"),
        None => d,
    };
    r.push(d.with_hint(format!(
        "set {key} = {}, or add the missing rows",
        rows.len()
    )));
    false
}

/// `[NODES]`: rows `node x y z`, node numbers 1, 2, 3, ...
fn nodes(r: &mut Reader, section: &Section) -> Option<Vec<[f64; 3]>> {
    let declared = count(r, section, "NUMBER_OF_NODES");
    let rows = r.table(section, 4, "node x_value y_value z_value")?;
    let mut ok = check_count(r, declared, rows, "NUMBER_OF_NODES");
    let mut nodes = Vec::with_capacity(rows.len());
    for (i, row) in rows.iter().enumerate() {
        let [id, xyz @ ..] = row.cells.as_slice() else {
            continue;
        };
        if index(id.value) != Some(i + 1) {
            ok = false;
            let label = format!("expected node number {}", i + 1);
            let d = Diagnostic::error(BAD_TABLE, "invalid property table", id.span, label);
            r.push(d.with_note("node numbers must run 1, 2, 3, ... in table order"));
        }
        let converted: Option<Vec<f64>> = xyz
            .iter()
            .map(|c| r.convert(c.value, Dim::LENGTH, c.span).map(|q| q.si))
            .collect();
        match converted.as_deref() {
            Some(&[x, y, z]) => nodes.push([x, y, z]),
            _ => ok = false,
        }
    }
    ok.then_some(nodes)
}

/// `[ELEMENTS]`: rows `node_1 node_2 node_3 mu`, node numbers in
/// 1..=n_nodes; `n_nodes` is `None` if the node table could not be read,
/// and then node numbers are only checked to be whole numbers ≥ 1.
fn elements_of(
    r: &mut Reader,
    section: &Section,
    n_nodes: Option<usize>,
) -> Option<Vec<([usize; 3], f64)>> {
    let declared = count(r, section, "NUMBER_OF_ELEMENTS");
    let rows = r.table(section, 4, "node_1 node_2 node_3 mu")?;
    let mut ok = check_count(r, declared, rows, "NUMBER_OF_ELEMENTS");
    let mut elements = Vec::with_capacity(rows.len());
    for row in rows {
        let [a, b, c, mu] = row.cells.as_slice() else {
            continue;
        };
        let mut ids = [0; 3];
        let mut row_ok = true;
        for (slot, cell) in ids.iter_mut().zip([a, b, c]) {
            let n = index(cell.value).filter(|n| *n >= 1 && n_nodes.is_none_or(|max| *n <= max));
            match n {
                Some(n) => *slot = n - 1,
                None => {
                    row_ok = false;
                    let note = match n_nodes {
                        Some(max) => format!("node numbers are whole numbers from 1 to {max}"),
                        None => "node numbers are whole numbers from 1".to_string(),
                    };
                    let d = Diagnostic::error(
                        BAD_TABLE,
                        "invalid property table",
                        cell.span,
                        "no such node",
                    );
                    r.push(d.with_note(note));
                }
            }
        }
        ok &= row_ok;
        if row_ok && (ids[0] == ids[1] || ids[1] == ids[2] || ids[0] == ids[2]) {
            ok = false;
            let d = Diagnostic::error(
                BAD_TABLE,
                "invalid property table",
                row.span,
                "triangle uses a node twice",
            );
            r.push(d.with_hint("each element joins three different nodes"));
        }
        if mu.value < 0.0 {
            ok = false;
            let d = Diagnostic::error(
                BAD_TABLE,
                "invalid property table",
                mu.span,
                "negative friction coefficient",
            );
            r.push(d.with_note(format!("mu = {}", mu.value)));
        }
        elements.push((ids, mu.value));
    }
    ok.then_some(elements)
}

/// A whole number in `0..=2^32` as `usize`.
fn index(v: f64) -> Option<usize> {
    (v.fract() == 0.0 && (0.0..=4_294_967_296.0).contains(&v)).then_some(v as usize)
}
