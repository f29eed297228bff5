//! Landing-gear subsystems for the simulator: the strut between the gear
//! body and the unsprung parts, the gear's point masses and their
//! positions relative to the attachment (Section 3.3.1, Tables 3.3, 3.6, 3.7).
//!
//! Each gear has two coordinates: the stroke s along the strut axis
//! (compression positive) and the fore-aft angle β about the aircraft y
//! axis on the torsional attachment spring (Section 3.7). The strut axis is
//! the aircraft −z axis at β = 0. The body (its mass at mid-length) hangs
//! from the attachment; the piston and axle (their mass at the axle) and
//! the wheels slide along the axis. At full extension the axle is
//! `body + piston` below the attachment, so at full compression it is
//! `body` below it, as Section 3.3 defines the body length.
//!
//! A study's `static_stroke` preloads the struts ([`mod@preload`]) from the
//! aircraft's ground statics ([`statics`]).

pub mod preload;
pub mod statics;
pub mod strut;

pub use preload::{preload, GearPreload, PreloadError};
pub use statics::{ground_reactions, StaticsError};
pub use strut::{Strut, StrutError};

use crate::model::{GearDef, GearRole, Model};

/// One point mass of a gear, in gear coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearPoint {
    pub mass_kg: f64,
    /// Lateral offset from the attachment (m, aircraft y).
    pub y_m: f64,
    /// Distance below the attachment along the strut at s = 0 (m).
    pub length_m: f64,
    /// Whether it slides with the stroke (unsprung).
    pub sliding: bool,
}

impl GearPoint {
    /// Offset d from the attachment in aircraft axes at stroke s, angle β,
    /// with ∂d/∂s, ∂d/∂β, and the velocity-product part of d̈.
    pub fn kinematics(&self, s: f64, beta: f64, sd: f64, bd: f64) -> [[f64; 3]; 4] {
        let l = if self.sliding {
            self.length_m - s
        } else {
            self.length_m
        };
        let (sn, cs) = beta.sin_cos();
        let d = [-l * sn, self.y_m, -l * cs];
        let (ds, sd) = if self.sliding {
            ([sn, 0.0, cs], sd)
        } else {
            ([0.0; 3], 0.0)
        };
        let db = [-l * cs, 0.0, l * sn];
        let acc = [
            2.0 * sd * bd * cs + l * bd * bd * sn,
            0.0,
            -2.0 * sd * bd * sn + l * bd * bd * cs,
        ];
        [d, ds, db, acc]
    }
}

/// A tyre on a gear.
#[derive(Debug, Clone, PartialEq)]
pub struct GearTyre {
    pub tyre: crate::adams::Tyre,
    /// Index of its wheel in [`Gear::points`].
    pub point: usize,
}

/// One simulated gear (a mirrored gear definition gives two).
#[derive(Debug, Clone, PartialEq)]
pub struct Gear {
    /// `nlg`, `mlg.right`, `mlg.left`.
    pub name: String,
    /// Its role in the aircraft: the main gears make the summed metrics and the cost.
    pub role: GearRole,
    pub attach_m: [f64; 3],
    pub attachment_stiffness: f64,
    pub points: Vec<GearPoint>,
    pub tyres: Vec<GearTyre>,
    pub wheel_inertia_kg_m2: f64,
    pub strut: Strut,
    /// The strut's bearings, when the gear declares them and its strut has
    /// a bearing friction to load them.
    pub bearings: Option<crate::model::Bearings>,
}

/// Why a gear cannot be simulated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GearError {
    #[error("gear `{0}` has no `lengths` block; the simulator needs the body and piston lengths to place the axle")]
    NoLengths(String),
    #[error("gear `{0}` has no tyres")]
    NoTyres(String),
    #[error("gear `{gear}`: {source}")]
    Strut { gear: String, source: StrutError },
    #[error("gear `{0}` has a non-positive mass or length")]
    BadMass(String),
    #[error("the strut of gear `{0}` has a bearing friction, but the gear declares no `bearings`")]
    NoBearings(String),
}

/// The simulated gears of one definition, each with the definition's role
/// in its aircraft: one, or right and left if mirrored.
pub fn gears(
    model: &Model,
    name: &str,
    def: &GearDef,
    role: GearRole,
    strut_net: &crate::model::Net,
) -> Result<Vec<Gear>, GearError> {
    let lengths = def
        .lengths
        .ok_or_else(|| GearError::NoLengths(name.into()))?;
    if def.tyres.is_empty() {
        return Err(GearError::NoTyres(name.into()));
    }
    let m = def.masses;
    let unsprung = m.piston_kg + m.axle_kg + def.wheel_mass_kg * def.tyres.len() as f64;
    if !(m.body_kg > 0.0 && unsprung > 0.0 && lengths.body_m > 0.0 && def.wheel_inertia_kg_m2 > 0.0)
    {
        return Err(GearError::BadMass(name.into()));
    }
    let strut = Strut::new(model, strut_net, def.stroke_m, unsprung).map_err(|source| {
        GearError::Strut {
            gear: name.into(),
            source,
        }
    })?;
    if strut.has_bearing_friction() && def.bearings.is_none() {
        return Err(GearError::NoBearings(name.into()));
    }
    let ext = lengths.body_m + lengths.piston_m;
    let build = |sign: f64, label: String| -> Result<Gear, GearError> {
        let mut points = vec![
            GearPoint {
                mass_kg: m.body_kg,
                y_m: 0.0,
                length_m: 0.5 * lengths.body_m,
                sliding: false,
            },
            GearPoint {
                mass_kg: m.piston_kg + m.axle_kg,
                y_m: 0.0,
                length_m: ext,
                sliding: true,
            },
        ];
        let mut tyres = Vec::new();
        for t in &def.tyres {
            let td = model.get(t.tyre);
            points.push(GearPoint {
                mass_kg: def.wheel_mass_kg,
                y_m: sign * t.y_m - sign * def.attach_m[1],
                length_m: ext,
                sliding: true,
            });
            tyres.push(GearTyre {
                tyre: td.data.clone(),
                point: points.len() - 1,
            });
        }
        Ok(Gear {
            name: label,
            role,
            attach_m: [def.attach_m[0], sign * def.attach_m[1], def.attach_m[2]],
            attachment_stiffness: def.attachment_stiffness,
            points,
            tyres,
            wheel_inertia_kg_m2: def.wheel_inertia_kg_m2,
            strut: strut.clone(),
            bearings: def.bearings.filter(|_| strut.has_bearing_friction()),
        })
    };
    if def.mirror {
        let right_sign = if def.attach_m[1] >= 0.0 { 1.0 } else { -1.0 };
        let (r, l) = if right_sign > 0.0 {
            (1.0, -1.0)
        } else {
            (-1.0, 1.0)
        };
        Ok(vec![
            build(r, format!("{name}.right"))?,
            build(l, format!("{name}.left"))?,
        ])
    } else {
        Ok(vec![build(1.0, name.to_string())?])
    }
}
