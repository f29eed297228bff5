//! Units and dimensions: SI base dimensions (M, L, T), the unit table with SI
//! prefixes, named quantity kinds, and conversion to SI.
//!
//! Invariant: every quantity leaves the front end as an `f64` in SI units with
//! a [`Dim`]; angles are dimensionless (radians), as in SI.

mod kinds;
mod table;

pub use kinds::{kind_by_name, kind_name, Kind, KINDS};
pub use table::{lookup_unit, suggest_unit, UnitDef, UNITS};

use std::fmt;

/// Exponents of mass, length and time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Dim {
    pub m: i8,
    pub l: i8,
    pub t: i8,
}

impl Dim {
    /// Dimensionless.
    pub const ONE: Dim = Dim::new(0, 0, 0);
    pub const MASS: Dim = Dim::new(1, 0, 0);
    pub const LENGTH: Dim = Dim::new(0, 1, 0);
    pub const TIME: Dim = Dim::new(0, 0, 1);
    pub const RATE: Dim = Dim::new(0, 0, -1);
    pub const VELOCITY: Dim = Dim::new(0, 1, -1);
    pub const ACCELERATION: Dim = Dim::new(0, 1, -2);
    pub const FORCE: Dim = Dim::new(1, 1, -2);
    pub const STIFFNESS: Dim = Dim::new(1, 0, -2);
    pub const DAMPING: Dim = Dim::new(1, 0, -1);
    pub const QUADRATIC_DAMPING: Dim = Dim::new(1, -1, 0);
    pub const ROTATIONAL_STIFFNESS: Dim = Dim::new(1, 2, -2);
    pub const INERTIA: Dim = Dim::new(1, 2, 0);
    pub const AREA: Dim = Dim::new(0, 2, 0);
    pub const SECOND_MOMENT: Dim = Dim::new(0, 4, 0);
    pub const PRESSURE: Dim = Dim::new(1, -1, -2);
    pub const DENSITY: Dim = Dim::new(1, -3, 0);
    pub const ENERGY: Dim = Dim::new(1, 2, -2);
    /// Admittance F/V of a mechanical network (N·s/m = kg/s).
    pub const ADMITTANCE: Dim = Dim::new(1, 0, -1);
    /// Impedance V/F (m/(N·s) = s/kg).
    pub const IMPEDANCE: Dim = Dim::new(-1, 0, 1);

    /// A dimension from its exponents.
    pub const fn new(m: i8, l: i8, t: i8) -> Dim {
        Dim { m, l, t }
    }

    /// Product of two dimensions (`None` on exponent overflow).
    pub fn times(self, o: Dim) -> Option<Dim> {
        Some(Dim {
            m: self.m.checked_add(o.m)?,
            l: self.l.checked_add(o.l)?,
            t: self.t.checked_add(o.t)?,
        })
    }

    /// Quotient of two dimensions (`None` on exponent overflow).
    pub fn per(self, o: Dim) -> Option<Dim> {
        self.times(o.powi(-1)?)
    }

    /// Integer power (`None` on exponent overflow or a power outside ±12).
    pub fn powi(self, n: i32) -> Option<Dim> {
        let n = i8::try_from(n).ok()?;
        if n.abs() > 12 {
            return None;
        }
        Some(Dim {
            m: self.m.checked_mul(n)?,
            l: self.l.checked_mul(n)?,
            t: self.t.checked_mul(n)?,
        })
    }

    /// Square root, when every exponent is even.
    pub fn sqrt(self) -> Option<Dim> {
        if self.m % 2 != 0 || self.l % 2 != 0 || self.t % 2 != 0 {
            return None;
        }
        Some(Dim::new(self.m / 2, self.l / 2, self.t / 2))
    }

    /// Whether the dimension is 1.
    pub fn is_one(self) -> bool {
        self == Dim::ONE
    }
}

impl fmt::Display for Dim {
    /// Prints SI base units, e.g. `kg·m/s²`, or `1` when dimensionless.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.is_one() {
            return f.write_str("1");
        }
        let mut num = Vec::new();
        let mut den = Vec::new();
        for (sym, e) in [("kg", self.m), ("m", self.l), ("s", self.t)] {
            match e {
                0 => {}
                e if e > 0 => num.push(power(sym, e)),
                e => den.push(power(sym, -e)),
            }
        }
        let num = if num.is_empty() {
            "1".to_string()
        } else {
            num.join("·")
        };
        if den.len() > 1 {
            write!(f, "{num}/({})", den.join("·"))
        } else if den.is_empty() {
            write!(f, "{num}")
        } else {
            write!(f, "{num}/{}", den.join("·"))
        }
    }
}

fn power(sym: &str, e: i8) -> String {
    if e == 1 {
        sym.to_string()
    } else {
        format!("{sym}^{e}")
    }
}

/// A dimension with its common name, for messages: "stiffness (kg/s^2)".
pub fn describe(dim: Dim) -> String {
    if dim.is_one() {
        return "dimensionless".to_string();
    }
    if dim == Dim::ENERGY {
        return format!("energy, torque or rotational stiffness ({dim})");
    }
    match kinds::KINDS.iter().find(|k| k.dim == dim && k.primary) {
        Some(k) => format!("{} ({dim})", k.name.replace('_', " ")),
        None => dim.to_string(),
    }
}

/// The SI unit a dimension is written in, for messages (`N/m`, `kg`, or `kg·m/s^2`).
pub fn si_unit(dim: Dim) -> String {
    if dim.is_one() {
        return String::new();
    }
    match kinds::KINDS.iter().find(|k| k.dim == dim) {
        Some(k) => k.unit.to_string(),
        None => dim.to_string(),
    }
}

/// A unit expression's scale to SI and dimension.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scale {
    pub factor: f64,
    pub dim: Dim,
}

/// Why a unit could not be resolved.
#[derive(Debug, Clone, PartialEq)]
pub enum UnitError {
    /// The factor at this index is not a known unit.
    Unknown(usize),
    /// Powers overflow.
    Overflow(usize),
}

/// Resolves a product/quotient of named units with powers to an SI scale.
pub fn resolve_factors<'a>(
    factors: impl IntoIterator<Item = (&'a str, i32, bool)>,
) -> Result<Scale, UnitError> {
    let mut scale = Scale {
        factor: 1.0,
        dim: Dim::ONE,
    };
    for (i, (name, power, divide)) in factors.into_iter().enumerate() {
        let unit = lookup_unit(name).ok_or(UnitError::Unknown(i))?;
        let p = if divide { -power } else { power };
        let d = unit.dim.powi(p).ok_or(UnitError::Overflow(i))?;
        scale.dim = scale.dim.times(d).ok_or(UnitError::Overflow(i))?;
        scale.factor *= unit.factor.powi(p);
    }
    Ok(scale)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn si(text: &[(&str, i32, bool)]) -> Scale {
        resolve_factors(text.iter().copied()).expect("known units")
    }

    #[test]
    fn exact_conversions() {
        assert_eq!(si(&[("lbf", 1, false)]).factor, 4.4482216152605);
        assert_eq!(si(&[("in", 1, false)]).factor, 0.0254);
        assert_eq!(
            si(&[("deg", 1, false)]).factor,
            std::f64::consts::PI / 180.0
        );
        assert_eq!(si(&[("lbm", 1, false)]).factor, 0.45359237);
        assert_eq!(si(&[("ft", 1, false)]).factor, 0.3048);
        assert_eq!(si(&[("g0", 1, false)]).factor, 9.80665);
    }

    #[test]
    fn compound_units() {
        let s = si(&[("N", 1, false), ("s", 2, false), ("m", 2, true)]);
        assert_eq!(s.dim, Dim::QUADRATIC_DAMPING);
        assert_eq!(s.factor, 1.0);
        let s = si(&[("N", 1, false), ("m", 1, false), ("deg", 1, true)]);
        assert_eq!(s.dim, Dim::new(1, 2, -2));
        assert!((s.factor - 180.0 / std::f64::consts::PI).abs() < 1e-12);
        let s = si(&[("lbf", 1, false), ("s", 1, false), ("in", 1, true)]);
        assert!((s.factor - 4.4482216152605 / 0.0254).abs() < 1e-9);
        assert_eq!(s.dim, Dim::DAMPING);
    }

    #[test]
    fn prefixes() {
        assert_eq!(si(&[("kN", 1, false)]).factor, 1e3);
        assert_eq!(si(&[("GPa", 1, false)]).factor, 1e9);
        assert_eq!(si(&[("mm", 1, false)]).factor, 1e-3);
        assert_eq!(si(&[("kg", 1, false)]).factor, 1.0);
        assert_eq!(si(&[("g", 1, false)]).factor, 1e-3);
        assert_eq!(si(&[("ms", 1, false)]).factor, 1e-3);
        assert_eq!(si(&[("MHz", 1, false)]).dim, Dim::RATE);
        assert!(lookup_unit("mkg").is_none());
        assert!(lookup_unit("furlong").is_none());
    }

    #[test]
    fn dimension_display() {
        assert_eq!(Dim::STIFFNESS.to_string(), "kg/s^2");
        assert_eq!(Dim::FORCE.to_string(), "kg·m/s^2");
        assert_eq!(describe(Dim::MASS), "mass (kg)");
        assert_eq!(Dim::ONE.to_string(), "1");
        assert_eq!(describe(Dim::ONE), "dimensionless");
    }
}
