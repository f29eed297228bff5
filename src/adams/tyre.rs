//! `.tir` tyre files of format `AIR_BASIC` (Adams aircraft basic tyre,
//! `FUNCTION_NAME = 'TYR1500'`) → [`Tyre`] in SI units.
//!
//! Dimensions used for conversion: radii, width and relaxation length are
//! lengths; `VERTICAL_DAMPING` is force·time/length; `CSLIP` is force per unit
//! (dimensionless) slip ratio; `CALPHA` is force per angle, so it is converted
//! with both the FORCE and the ANGLE unit (a file in lbf and degrees gives
//! `CALPHA` in lbf/deg, converted to N/rad); `ROLLING_RESISTANCE`, `UMAX`,
//! `UMIN`, `RR_DEFL_FACTOR` and `ASPECT_RATIO` are dimensionless; `[AIR_CURVE]`
//! rows are (penetration: length, vertical force: force).

use super::lookup::{Quantity, Reader};
use super::parse::parse;
use super::property_file::{PropertyFile, Row, Section};
use super::units::Dim;
use super::{BAD_TABLE, BAD_VALUE};
use crate::diag::{Diagnostic, Sink};
use crate::source::FileId;

/// `VERTICAL_DAMPING`: force·time/length.
const DAMPING: Dim = Dim::new(-1, 1, 0, 0, 1);
/// `CALPHA`: force per angle.
const CORNERING: Dim = Dim::new(0, 1, -1, 0, 0);

/// An `AIR_BASIC` aircraft tyre, every quantity in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct Tyre {
    /// The first quoted line of `(COMMENTS)` in `[MDI_HEADER]`; empty if the
    /// file has none (the caller may substitute the file name).
    pub name: String,
    /// `[MODEL] PROPERTY_FILE_FORMAT` as written (`AIR_BASIC`).
    pub property_file_format: String,
    /// `[MODEL] FUNCTION_NAME` as written (`TYR1500`); empty if absent.
    pub function_name: String,
    /// `UNLOADED_RADIUS` \[m\], positive.
    pub unloaded_radius_m: f64,
    /// `WIDTH` \[m\], positive.
    pub width_m: f64,
    /// `ASPECT_RATIO` (section height / width), positive.
    pub aspect_ratio: f64,
    /// `BOTTOMING_RADIUS` \[m\], if given: positive and below the unloaded radius.
    pub bottoming_radius_m: Option<f64>,
    /// `VERTICAL_DAMPING` \[N·s/m\], non-negative.
    pub vertical_damping_n_s_per_m: f64,
    /// `RELAXATION_LENGTH` \[m\], non-negative.
    pub relaxation_length_m: f64,
    /// `ROLLING_RESISTANCE` coefficient, non-negative.
    pub rolling_resistance: f64,
    /// `CSLIP`, longitudinal slip stiffness \[N per unit slip ratio\], non-negative.
    pub cslip_n: f64,
    /// `CALPHA`, cornering stiffness \[N/rad\], non-negative.
    pub calpha_n_per_rad: f64,
    /// `UMAX`, friction coefficient at zero slip, non-negative.
    pub umax: f64,
    /// `UMIN`, friction coefficient at full slip, between 0 and `umax`.
    pub umin: f64,
    /// `RR_DEFL_FACTOR`, rolling-radius deflection factor, non-negative.
    pub rr_defl_factor: f64,
    /// `[AIR_CURVE]` as (penetration \[m\], vertical force \[N\]): at least two
    /// points, penetration strictly increasing, both columns non-negative.
    pub air_curve: Vec<(f64, f64)>,
}

impl Tyre {
    /// Vertical force \[N\] at `penetration_m` \[m\], by piecewise-linear
    /// interpolation of the air curve. 0 for penetration ≤ 0 (or NaN); between
    /// 0 and the first point the force runs linearly from (0, 0); beyond the
    /// last point it is extrapolated with the last segment's slope. Never
    /// negative, never NaN (saturates at `f64::MAX`).
    pub fn vertical_force_n(&self, penetration_m: f64) -> f64 {
        let pen = penetration_m;
        if pen.is_nan() || pen <= 0.0 {
            return 0.0;
        }
        let mut prev = (0.0, 0.0);
        let mut before_last = prev;
        for &point in &self.air_curve {
            if pen <= point.0 {
                return clamp(lerp(prev, point, pen));
            }
            before_last = prev;
            prev = point;
        }
        let (a, b) = (before_last, prev);
        if b.0 <= a.0 {
            return clamp(b.1);
        }
        let slope = (b.1 - a.1) / (b.0 - a.0);
        if slope == 0.0 || slope.is_nan() {
            return clamp(b.1);
        }
        clamp(b.1 + slope * (pen - b.0))
    }
}

/// `q` if it is positive; reported otherwise.
fn positive(r: &mut Reader, q: Option<Quantity>, key: &str) -> Option<Quantity> {
    q.filter(|q| r.check(*q, q.si > 0.0, key, "positive"))
}

/// Linear interpolation between `a` and `b` at `x`, `a.0 < x <= b.0`.
fn lerp(a: (f64, f64), b: (f64, f64), x: f64) -> f64 {
    if b.0 <= a.0 {
        return b.1;
    }
    a.1 + (b.1 - a.1) * ((x - a.0) / (b.0 - a.0))
}

/// A force made non-negative and finite.
fn clamp(f: f64) -> f64 {
    if f.is_nan() {
        0.0
    } else {
        f.clamp(0.0, f64::MAX)
    }
}

/// Reads an `AIR_BASIC` tyre file. Returns `None` if any error was reported
/// for this file; every problem found is reported, not only the first.
pub fn read_tyre(file: FileId, text: &str, sink: &mut Sink) -> Option<Tyre> {
    let before = sink.error_count();
    let pf = parse(file, text, sink)?;
    let tyre = read(&pf, sink);
    if sink.error_count() > before {
        return None;
    }
    tyre
}

fn read(pf: &PropertyFile, sink: &mut Sink) -> Option<Tyre> {
    let mut r = Reader::new(pf, sink);
    if !r.file_type("tir") {
        return None;
    }
    let (format, function) = model(&mut r)?;
    let dim = r.section("DIMENSION");
    let par = r.section("PARAMETER");
    let air = r.section("AIR_CURVE");
    let (dim, par) = (dim?, par?);
    let radius = r.number(dim, "UNLOADED_RADIUS", Dim::LENGTH);
    let radius = positive(&mut r, radius, "UNLOADED_RADIUS");
    let width = r.number(dim, "WIDTH", Dim::LENGTH);
    let width = positive(&mut r, width, "WIDTH");
    let aspect = r.number(dim, "ASPECT_RATIO", Dim::NONE);
    let aspect = positive(&mut r, aspect, "ASPECT_RATIO");
    let bottoming = match r.optional_number(dim, "BOTTOMING_RADIUS", Dim::LENGTH) {
        Some(Some(b)) => {
            let ok = b.si > 0.0 && radius.is_none_or(|u| b.si < u.si);
            r.check(
                b,
                ok,
                "BOTTOMING_RADIUS",
                "positive and less than UNLOADED_RADIUS",
            )
            .then_some(Some(b.si))
        }
        other => other.map(|_| None),
    };
    let mut non_negative = |key, dim| {
        let q = r.number(par, key, dim)?;
        r.check(q, q.si >= 0.0, key, "zero or positive")
            .then_some(q)
    };
    let damping = non_negative("VERTICAL_DAMPING", DAMPING);
    let relaxation = non_negative("RELAXATION_LENGTH", Dim::LENGTH);
    let rolling = non_negative("ROLLING_RESISTANCE", Dim::NONE);
    let cslip = non_negative("CSLIP", Dim::FORCE);
    let calpha = non_negative("CALPHA", CORNERING);
    let umax = non_negative("UMAX", Dim::NONE);
    let umin = non_negative("UMIN", Dim::NONE);
    let rr_defl = non_negative("RR_DEFL_FACTOR", Dim::NONE);
    if let (Some(lo), Some(hi)) = (umin, umax) {
        if lo.si > hi.si {
            r.push(
                Diagnostic::error(
                    BAD_VALUE,
                    "invalid property value",
                    lo.span,
                    "UMIN is greater than UMAX",
                )
                .with_secondary(hi.span, "UMAX set here")
                .with_note(format!("UMIN = {} but UMAX = {}", lo.raw, hi.raw))
                .with_hint("UMIN is the friction at full slip and must not exceed UMAX"),
            );
        }
    }
    let curve = air.and_then(|s| air_curve(&mut r, s));
    Some(Tyre {
        name: name(pf),
        property_file_format: format,
        function_name: function,
        unloaded_radius_m: radius?.si,
        width_m: width?.si,
        aspect_ratio: aspect?.si,
        bottoming_radius_m: bottoming?,
        vertical_damping_n_s_per_m: damping?.si,
        relaxation_length_m: relaxation?.si,
        rolling_resistance: rolling?.si,
        cslip_n: cslip?.si,
        calpha_n_per_rad: calpha?.si,
        umax: umax?.si,
        umin: umin?.si,
        rr_defl_factor: rr_defl?.si,
        air_curve: curve?,
    })
}

/// `[MODEL]`: PROPERTY_FILE_FORMAT must be AIR_BASIC; FUNCTION_NAME, if
/// given, TYR1500. `None` stops reading: another format has other keys.
fn model(r: &mut Reader) -> Option<(String, String)> {
    let model = r.section("MODEL")?;
    let (format, span) = r.text(model, "PROPERTY_FILE_FORMAT")?;
    if !format.eq_ignore_ascii_case("AIR_BASIC") {
        r.push(
            Diagnostic::error(
                BAD_VALUE,
                "invalid property value",
                span,
                "unsupported tyre model",
            )
            .with_note(format!("PROPERTY_FILE_FORMAT is '{format}'"))
            .with_hint(
                "lgnc reads Adams aircraft basic tyres: \
                     PROPERTY_FILE_FORMAT = 'AIR_BASIC' with FUNCTION_NAME = 'TYR1500'",
            ),
        );
        return None;
    }
    let function = match model.entry("FUNCTION_NAME") {
        None => String::new(),
        Some(_) => {
            let (name, span) = r.text(model, "FUNCTION_NAME")?;
            if !name.eq_ignore_ascii_case("TYR1500") {
                r.push(
                    Diagnostic::error(
                        BAD_VALUE,
                        "invalid property value",
                        span,
                        "unsupported tyre function",
                    )
                    .with_note(format!("FUNCTION_NAME is '{name}'"))
                    .with_hint("AIR_BASIC tyres use FUNCTION_NAME = 'TYR1500'"),
                );
                return None;
            }
            name.to_string()
        }
    };
    Some((format.to_string(), function))
}

/// `[AIR_CURVE]`: at least two (penetration, force) rows, penetration
/// strictly increasing, no negative cell.
fn air_curve(r: &mut Reader, section: &Section) -> Option<Vec<(f64, f64)>> {
    let rows = r.table(
        section,
        2,
        "penetration (length) and vertical force (force)",
    )?;
    if rows.len() < 2 {
        let label = format!("[AIR_CURVE] has {} row(s)", rows.len());
        let d = Diagnostic::error(
            BAD_TABLE,
            "invalid property table",
            section.header_span,
            label,
        );
        r.push(
            d.with_note("the air curve needs at least 2 points")
                .with_hint("add rows `pen fz`, starting at `0 0`"),
        );
        return None;
    }
    let mut points = Vec::with_capacity(rows.len());
    let mut ok = true;
    let mut prev: Option<(&Row, f64)> = None;
    for row in rows {
        let Some((pen, force)) = row_point(r, row) else {
            ok = false;
            continue;
        };
        if let Some((prev_row, prev_pen)) = prev {
            if pen.si <= prev_pen {
                ok = false;
                let d = Diagnostic::error(
                    BAD_TABLE,
                    "invalid property table",
                    pen.span,
                    "penetration does not increase",
                );
                let d = match prev_row.cells.first() {
                    Some(c) => d.with_secondary(c.span, "previous penetration"),
                    None => d,
                };
                r.push(d.with_note(format!(
                    "the first column must increase strictly; {} follows a larger or equal value",
                    pen.raw
                )));
            }
        }
        prev = Some((row, pen.si));
        points.push((pen.si, force.si));
    }
    ok.then_some(points)
}

/// One converted, non-negative (penetration, force) row.
fn row_point(r: &mut Reader, row: &Row) -> Option<(Quantity, Quantity)> {
    let [pen, force] = row.cells.as_slice() else {
        return None;
    };
    let pen = r.convert(pen.value, Dim::LENGTH, pen.span)?;
    let force = r.convert(force.value, Dim::FORCE, force.span)?;
    let mut ok = true;
    for (q, what) in [(pen, "penetration"), (force, "vertical force")] {
        if q.si < 0.0 {
            ok = false;
            let d = Diagnostic::error(
                BAD_TABLE,
                "invalid property table",
                q.span,
                format!("negative {what}"),
            );
            r.push(d.with_note(format!("{what} = {} in the file", q.raw)));
        }
    }
    ok.then_some((pen, force))
}

/// The tyre's name: the first quoted line of `(COMMENTS)`.
fn name(pf: &PropertyFile) -> String {
    pf.section("MDI_HEADER")
        .and_then(|s| s.subsection("COMMENTS"))
        .and_then(|c| c.lines.iter().find(|l| l.quoted))
        .map(|l| l.text.trim().to_string())
        .unwrap_or_default()
}
