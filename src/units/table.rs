//! The unit table: base and derived SI units, imperial units, and SI prefixes.

use super::Dim;

/// A unit: its SI factor and dimension.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UnitDef {
    pub name: &'static str,
    pub factor: f64,
    pub dim: Dim,
    /// Whether SI prefixes apply (`kN`, `mm`, `GPa`).
    pub prefixable: bool,
    pub description: &'static str,
}

const fn u(
    name: &'static str,
    factor: f64,
    dim: Dim,
    prefixable: bool,
    description: &'static str,
) -> UnitDef {
    UnitDef {
        name,
        factor,
        dim,
        prefixable,
        description,
    }
}

const PI: f64 = std::f64::consts::PI;

/// Every named unit. Exact definitions: 1 in = 0.0254 m, 1 ft = 0.3048 m,
/// 1 lbm = 0.45359237 kg, 1 lbf = 1 lbm · g0 = 4.4482216152605 N, g0 = 9.80665 m/s².
pub const UNITS: &[UnitDef] = &[
    u("m", 1.0, Dim::LENGTH, true, "metre"),
    u("g", 1e-3, Dim::MASS, true, "gram"),
    u("s", 1.0, Dim::TIME, true, "second"),
    u("N", 1.0, Dim::FORCE, true, "newton"),
    u("Pa", 1.0, Dim::PRESSURE, true, "pascal"),
    u("J", 1.0, Dim::ENERGY, true, "joule"),
    u("W", 1.0, Dim::new(1, 2, -3), true, "watt"),
    u("Hz", 1.0, Dim::RATE, true, "hertz (cycles per second)"),
    u("rad", 1.0, Dim::ONE, true, "radian"),
    u("deg", PI / 180.0, Dim::ONE, false, "degree of angle"),
    u("rev", 2.0 * PI, Dim::ONE, false, "revolution"),
    u(
        "rpm",
        2.0 * PI / 60.0,
        Dim::RATE,
        false,
        "revolution per minute (as an angular rate)",
    ),
    u("min", 60.0, Dim::TIME, false, "minute"),
    u("h", 3600.0, Dim::TIME, false, "hour"),
    u("L", 1e-3, Dim::new(0, 3, 0), true, "litre"),
    u("t", 1e3, Dim::MASS, false, "tonne"),
    u("bar", 1e5, Dim::PRESSURE, true, "bar"),
    u("in", 0.0254, Dim::LENGTH, false, "inch"),
    u("ft", 0.3048, Dim::LENGTH, false, "foot"),
    u("lbm", 0.45359237, Dim::MASS, false, "pound mass"),
    u("lbf", 4.4482216152605, Dim::FORCE, false, "pound force"),
    u(
        "psi",
        4.4482216152605 / (0.0254 * 0.0254),
        Dim::PRESSURE,
        false,
        "pound force per square inch",
    ),
    u("kt", 1852.0 / 3600.0, Dim::VELOCITY, false, "knot"),
    u("g0", 9.80665, Dim::ACCELERATION, false, "standard gravity"),
];

const PREFIXES: &[(&str, f64)] = &[
    ("G", 1e9),
    ("M", 1e6),
    ("k", 1e3),
    ("c", 1e-2),
    ("m", 1e-3),
    ("u", 1e-6),
    ("µ", 1e-6),
    ("n", 1e-9),
];

/// Finds a unit by name, with an SI prefix if the unit takes one.
pub fn lookup_unit(name: &str) -> Option<UnitDef> {
    if let Some(u) = UNITS.iter().find(|u| u.name == name) {
        return Some(*u);
    }
    for (p, f) in PREFIXES {
        if let Some(base) = name.strip_prefix(p) {
            if let Some(u) = UNITS.iter().find(|u| u.name == base && u.prefixable) {
                return Some(UnitDef {
                    factor: u.factor * f,
                    ..*u
                });
            }
        }
    }
    None
}

/// What an unknown unit most likely meant: two units run together
/// (`Nm` → `N*m`, `Ns` → `N*s`), or a unit in the wrong case (`kn` → `kN`,
/// `HZ` → `Hz`) unless it starts with a unit (`Nw`); `None` when neither
/// fits.
pub fn suggest_unit(name: &str) -> Option<String> {
    for (i, _) in name.char_indices().skip(1) {
        let (a, b) = name.split_at(i);
        if lookup_unit(a).is_some() && lookup_unit(b).is_some() {
            return Some(format!("{a}*{b}"));
        }
    }
    // `Nw` is more likely `N` than `nW`: a name that starts with a unit
    // keeps it, and only the edit distance may suggest a fix.
    let first = name.chars().next()?;
    if UNITS.iter().any(|u| u.name == first.to_string()) {
        return None;
    }
    let lower = name.to_lowercase();
    let prefixed = PREFIXES.iter().flat_map(|(p, _)| {
        UNITS
            .iter()
            .filter(|u| u.prefixable)
            .map(move |u| format!("{p}{}", u.name))
    });
    UNITS
        .iter()
        .map(|u| u.name.to_string())
        .chain(prefixed)
        .find(|c| c.to_lowercase() == lower && c != name)
}

#[cfg(test)]
mod suggest_tests {
    use super::suggest_unit;

    #[test]
    fn run_together_and_miscased_units_are_recognised() {
        assert_eq!(suggest_unit("Nm").as_deref(), Some("N*m"));
        assert_eq!(suggest_unit("Ns").as_deref(), Some("N*s"));
        assert_eq!(suggest_unit("kNm").as_deref(), Some("kN*m"));
        assert_eq!(suggest_unit("kn").as_deref(), Some("kN"));
        assert_eq!(suggest_unit("HZ").as_deref(), Some("Hz"));
        assert_eq!(suggest_unit("qq"), None);
        assert_eq!(suggest_unit("Nw"), None);
        assert_eq!(suggest_unit("KN").as_deref(), Some("kN"));
    }
}
