//! Checked airframes: a stick model of beams with section-property
//! distributions, point masses, stations and mass configurations, or a plain
//! modal description brought from another FE model.

use super::Expr;
use crate::source::Span;

/// An airframe.
#[derive(Debug, Clone)]
pub struct AirframeDef {
    /// Structural damping ratio of every flexible mode.
    pub damping: f64,
    pub materials: Vec<Material>,
    pub beams: Vec<Beam>,
    pub masses: Vec<PointMass>,
    pub stations: Vec<Station>,
    pub configs: Vec<MassConfig>,
    pub modal: Option<ModalAirframe>,
}

/// An isotropic material.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    pub name: String,
    pub span: Span,
    pub youngs_modulus_pa: f64,
    pub shear_modulus_pa: f64,
    pub poisson_ratio: f64,
}

/// How a component's mass is spread over its nodes (Section 3.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Distribution {
    /// By projected area (wings, empennage).
    Area,
    /// By volume (fuselage).
    Volume,
    /// By length.
    Length,
}

/// A beam component along a polyline of reference points.
#[derive(Debug, Clone)]
pub struct Beam {
    pub name: String,
    pub span: Span,
    pub material: usize,
    /// Points of the elastic axis, root first.
    pub points_m: Vec<[f64; 3]>,
    /// Number of nodes along the component.
    pub nodes: usize,
    /// Whether the component is mirrored about the x–z plane (a wing declared once).
    pub mirror: bool,
    /// Section properties as expressions of `eta`, `x`, `y`, `z`, `c`, `R`.
    pub izz: Expr,
    pub iyy: Expr,
    pub torsion: Expr,
    pub area: Expr,
    /// Local chord (lifting surfaces) or radius (fuselage), if given.
    pub chord: Option<Profile>,
    pub radius: Option<Profile>,
    pub mass_kg: Option<f64>,
    pub distribute: Distribution,
    /// The component this one is rigidly connected to at its root, if any.
    pub connect: Option<String>,
}

/// A concentrated mass with offset and inertia (like NASTRAN CONM2).
#[derive(Debug, Clone, PartialEq)]
pub struct PointMass {
    pub name: String,
    pub span: Span,
    pub at_m: [f64; 3],
    pub mass_kg: f64,
    /// Ixx, Iyy, Izz, Ixy, Ixz, Iyz about the mass's own centre (kg·m²).
    pub inertia: [f64; 6],
    /// The component the mass hangs on (nearest node of it).
    pub attach: Option<String>,
    pub mirror: bool,
}

/// A named point where accelerations are reported.
#[derive(Debug, Clone, PartialEq)]
pub struct Station {
    pub name: String,
    pub span: Span,
    pub at_m: [f64; 3],
}

/// A mass configuration (OEM, MLM, MTOM).
#[derive(Debug, Clone, PartialEq)]
pub struct MassConfig {
    pub name: String,
    pub span: Span,
    /// Total mass to reach by filling fuel, if given.
    pub total_mass_kg: Option<f64>,
    pub passengers: usize,
}

/// A rigid body plus modes given directly (frequencies and shapes at named points).
#[derive(Debug, Clone, PartialEq)]
pub struct ModalAirframe {
    pub mass_kg: f64,
    pub cg_m: [f64; 3],
    /// Ixx, Iyy, Izz, Ixy, Ixz, Iyz about the centre of gravity.
    pub inertia: [f64; 6],
    pub points: Vec<(String, [f64; 3])>,
    pub modes: Vec<Mode>,
    /// A CSV or JSON file the modes were read from.
    pub file: Option<std::path::PathBuf>,
}

/// One flexible mode: frequency, damping and translations at the named points.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    pub frequency_hz: f64,
    pub damping: f64,
    /// Translations (x, y, z) of each point, in the order of [`ModalAirframe::points`].
    pub shape: Vec<[f64; 3]>,
}

/// A quantity along a beam: an expression of the section coordinates, or a
/// table of (eta, value) points interpolated linearly.
#[derive(Debug, Clone, PartialEq)]
pub enum Profile {
    Expr(Expr),
    /// Points with strictly increasing eta from 0 to 1, values in SI.
    Table(Vec<(f64, f64)>),
}
