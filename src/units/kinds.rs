//! Named quantity kinds for parameter types: `stiffness`, `damping`, ...

use super::Dim;

/// A named kind of quantity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kind {
    pub name: &'static str,
    pub dim: Dim,
    /// The SI unit it is written in, for messages and formatting.
    pub unit: &'static str,
    /// The name used when describing a dimension (one per dimension).
    pub primary: bool,
}

const fn k(name: &'static str, dim: Dim, unit: &'static str, primary: bool) -> Kind {
    Kind {
        name,
        dim,
        unit,
        primary,
    }
}

/// Every quantity kind, primary names first for each dimension.
pub const KINDS: &[Kind] = &[
    k("dimensionless", Dim::ONE, "1", true),
    k("ratio", Dim::ONE, "1", false),
    k("angle", Dim::ONE, "rad", false),
    k("damping_ratio", Dim::ONE, "1", false),
    k("mass", Dim::MASS, "kg", true),
    k("inertance", Dim::MASS, "kg", false),
    k("length", Dim::LENGTH, "m", true),
    k("time", Dim::TIME, "s", true),
    k("rate", Dim::RATE, "1/s", true),
    k("frequency", Dim::RATE, "Hz", false),
    k("angular_frequency", Dim::RATE, "rad/s", false),
    k("velocity", Dim::VELOCITY, "m/s", true),
    k("acceleration", Dim::ACCELERATION, "m/s^2", true),
    k("force", Dim::FORCE, "N", true),
    k("stiffness", Dim::STIFFNESS, "N/m", true),
    k("damping", Dim::DAMPING, "N*s/m", true),
    k("admittance", Dim::ADMITTANCE, "N*s/m", false),
    k("impedance", Dim::IMPEDANCE, "m/(N*s)", true),
    k(
        "quadratic_damping",
        Dim::QUADRATIC_DAMPING,
        "N*s^2/m^2",
        true,
    ),
    k(
        "rotational_stiffness",
        Dim::ROTATIONAL_STIFFNESS,
        "N*m/rad",
        true,
    ),
    k("torque", Dim::ROTATIONAL_STIFFNESS, "N*m", false),
    k("energy", Dim::ENERGY, "J", false),
    k("moment_of_inertia", Dim::INERTIA, "kg*m^2", true),
    k("area", Dim::AREA, "m^2", true),
    k("volume", Dim::new(0, 3, 0), "m^3", true),
    k("second_moment_of_area", Dim::SECOND_MOMENT, "m^4", true),
    k("pressure", Dim::PRESSURE, "Pa", true),
    k("modulus", Dim::PRESSURE, "Pa", false),
    k("density", Dim::DENSITY, "kg/m^3", true),
    k("jerk", Dim::new(0, 1, -3), "m/s^3", true),
];

/// Finds a kind by name.
pub fn kind_by_name(name: &str) -> Option<&'static Kind> {
    KINDS.iter().find(|k| k.name == name)
}

/// The primary kind name of a dimension, if it has one.
pub fn kind_name(dim: Dim) -> Option<&'static str> {
    KINDS
        .iter()
        .find(|k| k.dim == dim && k.primary)
        .map(|k| k.name)
}
