//! The `[UNITS]` block: unit names → SI factors, and conversion of a
//! property value of known dimension to SI.
//!
//! Every factor is the SI value of one file unit (1 inch = 0.0254 m exactly,
//! 1 lbf = 4.4482216152605 N exactly, 1 lbm = 0.45359237 kg, 1 degree = π/180 rad).
//! A file without `[UNITS]` is in SI.

use std::f64::consts::PI;

use super::property_file::{PropertyFile, ValueKind};
use super::{BAD_VALUE, MISSING, UNKNOWN_UNIT};
use crate::diag::{did_you_mean, Diagnostic, Sink};

/// The five base quantities of an Adams `[UNITS]` block.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnitKind {
    /// `LENGTH`, SI unit metre.
    Length,
    /// `FORCE`, SI unit newton.
    Force,
    /// `ANGLE`, SI unit radian.
    Angle,
    /// `MASS`, SI unit kilogram.
    Mass,
    /// `TIME`, SI unit second.
    Time,
}

impl UnitKind {
    /// All kinds, in the order of the `[UNITS]` block.
    const ALL: [UnitKind; 5] = [
        UnitKind::Length,
        UnitKind::Force,
        UnitKind::Angle,
        UnitKind::Mass,
        UnitKind::Time,
    ];

    /// The key in the `[UNITS]` block.
    fn key(self) -> &'static str {
        match self {
            UnitKind::Length => "LENGTH",
            UnitKind::Force => "FORCE",
            UnitKind::Angle => "ANGLE",
            UnitKind::Mass => "MASS",
            UnitKind::Time => "TIME",
        }
    }

    /// Known unit names (lower-case) and their SI values.
    fn table(self) -> &'static [(&'static str, f64)] {
        match self {
            UnitKind::Length => LENGTH,
            UnitKind::Force => FORCE,
            UnitKind::Angle => ANGLE,
            UnitKind::Mass => MASS,
            UnitKind::Time => TIME,
        }
    }
}

const INCH: f64 = 0.0254;
const FOOT: f64 = 0.3048;
const LBF: f64 = 4.4482216152605;
const LBM: f64 = 0.45359237;

const LENGTH: &[(&str, f64)] = &[
    ("meter", 1.0),
    ("metre", 1.0),
    ("m", 1.0),
    ("meters", 1.0),
    ("metres", 1.0),
    ("millimeter", 1e-3),
    ("millimetre", 1e-3),
    ("mm", 1e-3),
    ("centimeter", 1e-2),
    ("centimetre", 1e-2),
    ("cm", 1e-2),
    ("kilometer", 1e3),
    ("kilometre", 1e3),
    ("km", 1e3),
    ("inch", INCH),
    ("inches", INCH),
    ("in", INCH),
    ("foot", FOOT),
    ("feet", FOOT),
    ("ft", FOOT),
    ("mile", 1609.344),
];

const FORCE: &[(&str, f64)] = &[
    ("newton", 1.0),
    ("newtons", 1.0),
    ("n", 1.0),
    ("kilonewton", 1e3),
    ("knewton", 1e3),
    ("kn", 1e3),
    ("millinewton", 1e-3),
    ("mn", 1e-3),
    ("pound_force", LBF),
    ("lbf", LBF),
    ("kpound_force", LBF * 1e3),
    ("ounce_force", LBF / 16.0),
    ("kilogram_force", 9.80665),
    ("kg_force", 9.80665),
    ("kgf", 9.80665),
    ("dyne", 1e-5),
];

const ANGLE: &[(&str, f64)] = &[
    ("radian", 1.0),
    ("radians", 1.0),
    ("rad", 1.0),
    ("degree", PI / 180.0),
    ("degrees", PI / 180.0),
    ("deg", PI / 180.0),
    ("angular_minutes", PI / 10_800.0),
    ("am", PI / 10_800.0),
    ("angular_seconds", PI / 648_000.0),
    ("as", PI / 648_000.0),
];

const MASS: &[(&str, f64)] = &[
    ("kg", 1.0),
    ("kilogram", 1.0),
    ("kilograms", 1.0),
    ("gram", 1e-3),
    ("grams", 1e-3),
    ("g", 1e-3),
    ("tonne", 1e3),
    ("megagram", 1e3),
    ("pound_mass", LBM),
    ("lbm", LBM),
    ("kpound_mass", LBM * 1e3),
    ("ounce_mass", LBM / 16.0),
    ("slug", LBF / FOOT),
];

const TIME: &[(&str, f64)] = &[
    ("second", 1.0),
    ("seconds", 1.0),
    ("sec", 1.0),
    ("s", 1.0),
    ("millisecond", 1e-3),
    ("milli", 1e-3),
    ("ms", 1e-3),
    ("microsecond", 1e-6),
    ("minute", 60.0),
    ("min", 60.0),
    ("hour", 3600.0),
];

/// One name per distinct unit of `kind` (each table lists its preferred
/// spelling first).
fn canonical(kind: UnitKind) -> Vec<&'static str> {
    let mut names = Vec::new();
    let mut last = None;
    for &(name, factor) in kind.table() {
        if last != Some(factor) {
            names.push(name);
        }
        last = Some(factor);
    }
    names
}

/// The SI value of one `name` unit of this kind (case-insensitive), such as
/// `si_factor(UnitKind::Length, "inch") == Some(0.0254)`.
pub fn si_factor(kind: UnitKind, name: &str) -> Option<f64> {
    let name = name.trim();
    kind.table()
        .iter()
        .find(|(n, _)| n.eq_ignore_ascii_case(name))
        .map(|(_, f)| *f)
}

/// The dimension of a property as integer powers of the five base units.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Dim {
    /// Power of `LENGTH`.
    pub length: i32,
    /// Power of `FORCE`.
    pub force: i32,
    /// Power of `ANGLE`.
    pub angle: i32,
    /// Power of `MASS`.
    pub mass: i32,
    /// Power of `TIME`.
    pub time: i32,
}

impl Dim {
    /// Dimensionless (friction coefficients, ratios, slip).
    pub const NONE: Dim = Dim::new(0, 0, 0, 0, 0);
    /// A length.
    pub const LENGTH: Dim = Dim::new(1, 0, 0, 0, 0);
    /// A force.
    pub const FORCE: Dim = Dim::new(0, 1, 0, 0, 0);
    /// An angle.
    pub const ANGLE: Dim = Dim::new(0, 0, 1, 0, 0);

    /// A dimension from powers of length, force, angle, mass and time.
    pub const fn new(length: i32, force: i32, angle: i32, mass: i32, time: i32) -> Dim {
        Dim {
            length,
            force,
            angle,
            mass,
            time,
        }
    }
}

/// The SI values of the file's five base units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Units {
    /// Metres per file length unit.
    pub length: f64,
    /// Newtons per file force unit.
    pub force: f64,
    /// Radians per file angle unit.
    pub angle: f64,
    /// Kilograms per file mass unit.
    pub mass: f64,
    /// Seconds per file time unit.
    pub time: f64,
}

impl Units {
    /// SI units: every factor is 1.
    pub const SI: Units = Units {
        length: 1.0,
        force: 1.0,
        angle: 1.0,
        mass: 1.0,
        time: 1.0,
    };

    /// The SI value of one file unit of dimension `dim`.
    pub fn factor(&self, dim: Dim) -> f64 {
        self.length.powi(dim.length)
            * self.force.powi(dim.force)
            * self.angle.powi(dim.angle)
            * self.mass.powi(dim.mass)
            * self.time.powi(dim.time)
    }

    /// Converts a value in file units of dimension `dim` to SI (may overflow
    /// to infinity for huge inputs; callers check).
    pub fn to_si(&self, value: f64, dim: Dim) -> f64 {
        value * self.factor(dim)
    }

    fn set(&mut self, kind: UnitKind, factor: f64) {
        match kind {
            UnitKind::Length => self.length = factor,
            UnitKind::Force => self.force = factor,
            UnitKind::Angle => self.angle = factor,
            UnitKind::Mass => self.mass = factor,
            UnitKind::Time => self.time = factor,
        }
    }
}

/// Reads the `[UNITS]` block; SI if there is none. Within a `[UNITS]` block
/// all five keys are required. Unit names that cannot be read are reported
/// and left at SI, so later checks still run.
pub(crate) fn read_units(pf: &PropertyFile, sink: &mut Sink) -> Units {
    let mut units = Units::SI;
    let Some(section) = pf.section("UNITS") else {
        return units;
    };
    for kind in UnitKind::ALL {
        let key = kind.key();
        let Some(entry) = section.entry(key) else {
            sink.push(
                Diagnostic::error(
                    MISSING,
                    "missing property",
                    section.header_span,
                    format!("[UNITS] has no {key}"),
                )
                .with_hint(format!(
                    "add `{key} = '{}'` to [UNITS]",
                    kind.table().first().map_or("", |(n, _)| *n)
                )),
            );
            continue;
        };
        let span = entry.value.span;
        match &entry.value.kind {
            ValueKind::Text { text, .. } => match si_factor(kind, text) {
                Some(f) => units.set(kind, f),
                None => {
                    let what = key.to_ascii_lowercase();
                    let names = kind.table().iter().map(|(n, _)| *n);
                    let hint = match did_you_mean(&text.to_ascii_lowercase(), names) {
                        Some(n) => format!("did you mean '{n}'?"),
                        None => format!("known {what} units: {}", canonical(kind).join(", ")),
                    };
                    sink.push(
                        Diagnostic::error(
                            UNKNOWN_UNIT,
                            "unknown property unit",
                            span,
                            format!("unknown {what} unit"),
                        )
                        .with_hint(hint),
                    );
                }
            },
            ValueKind::Numbers(_) => sink.push(
                Diagnostic::error(
                    BAD_VALUE,
                    "invalid property value",
                    span,
                    "expected a unit name",
                )
                .with_hint(format!(
                    "write the unit in quotes, such as `{key} = '{}'`",
                    kind.table().first().map_or("", |(n, _)| *n)
                )),
            ),
            ValueKind::Invalid => {}
        }
    }
    units
}
