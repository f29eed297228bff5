//! Airframes for simulation: a rigid body plus mass-normalised flexible modes
//! sampled at named points (stations, gear attachments).
//!
//! The simulator only needs a [`ModalBasis`]; it comes either from the stick
//! model's modal analysis ([`analysis`]) or from modes a user brings from
//! another FE model ([`crate::model::ModalAirframe`]).

pub mod analysis;
pub mod beam;
pub mod build;
pub mod classify;
pub mod eigen;
pub mod error;
pub mod frf;
pub mod geom;
pub mod mass;
pub mod modal;
pub mod modal_file;
pub mod structure;
pub mod subspace;

pub use analysis::{analyse, Analysis, Options};
pub use error::AirframeError;
pub use modal::{BasisMode, BasisPoint, ModalBasis};

use crate::model::{AircraftId, AirframeDef, AirframeId, Flexibility, GearDef, Model};
use mass::ExtraMass;

/// The gear of an aircraft as named attachment points and point masses
/// (`NAME`, or `NAME.right`/`NAME.left` for a mirrored gear).
pub fn gear_points(model: &Model, aircraft: AircraftId) -> Vec<(String, ExtraMass)> {
    let a = model.get(aircraft);
    let mut out = Vec::new();
    for &g in &a.gears {
        let gear = model.get(g);
        let name = model.name(g).to_string();
        let m = gear_mass(gear);
        let [x, y, z] = gear.attach_m;
        if gear.mirror {
            let (right, left) = if y >= 0.0 { (y, -y) } else { (-y, y) };
            for (side, yy) in [("right", right), ("left", left)] {
                let n = format!("{name}.{side}");
                out.push((
                    n.clone(),
                    ExtraMass {
                        name: n,
                        at: [x, yy, z],
                        mass: m,
                    },
                ));
            }
        } else {
            out.push((
                name.clone(),
                ExtraMass {
                    name,
                    at: [x, y, z],
                    mass: m,
                },
            ));
        }
    }
    out
}

/// A gear's mass: body, piston and axle plus its wheels (Tables 3.6–3.7).
pub fn gear_mass(g: &GearDef) -> f64 {
    g.masses.body_kg
        + g.masses.piston_kg
        + g.masses.axle_kg
        + g.wheel_mass_kg * g.tyres.len() as f64
}

/// The stations of an airframe as basis points.
fn stations(def: &AirframeDef) -> Vec<(String, [f64; 3], bool)> {
    def.stations
        .iter()
        .map(|s| (s.name.clone(), s.at_m, true))
        .collect()
}

/// The basis of a modal-form airframe; a `file` (JSON, see [`modal_file`],
/// read relative to the working directory) supplies the modes.
fn from_modal(
    def: &AirframeDef,
    cutoff_hz: f64,
    flexible: Flexibility,
) -> Option<Result<ModalBasis, AirframeError>> {
    let m = def.modal.as_ref()?;
    let mut b = ModalBasis::from_modal_input(m);
    if let Some(path) = &m.file {
        let origin = path.display().to_string();
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) => {
                return Some(Err(AirframeError::Modal(format!(
                    "cannot read `{origin}`: {e}"
                ))))
            }
        };
        if let Err(e) = modal_file::apply(&mut b, &text, &origin) {
            return Some(Err(e));
        }
    }
    b.truncate(cutoff_hz);
    if flexible == Flexibility::Rigid {
        b = b.rigid();
    }
    Some(Ok(b))
}

/// The modal basis of an airframe at its stations. `flexible` says which
/// components may deform (the others are tied rigid); for a modal-form
/// airframe only `Rigid` (no modes) differs from the rest.
pub fn modal_basis(
    model: &Model,
    airframe: AirframeId,
    config: Option<&str>,
    cutoff_hz: f64,
    flexible: Flexibility,
) -> Result<ModalBasis, AirframeError> {
    let def = model.get(airframe);
    if let Some(b) = from_modal(def, cutoff_hz, flexible) {
        return b;
    }
    let opts = Options {
        config: config.map(str::to_string),
        cutoff_hz,
        flexibility: flexible,
        ..Options::default()
    };
    Ok(analyse(def, &opts)?.basis(&stations(def)))
}

/// The modal basis of an aircraft: the airframe's stations plus each gear
/// attachment. The gear masses count towards the configuration's total mass
/// (so the fuel is what it is with the gear on board) but are left out of
/// the modes and the mass properties, because the simulator models the gear
/// (Section 3.3.1: the MNF omits them).
pub fn aircraft_basis(
    model: &Model,
    aircraft: AircraftId,
    config: Option<&str>,
    cutoff_hz: f64,
    flexible: Flexibility,
) -> Result<ModalBasis, AirframeError> {
    let def = model.get(model.get(aircraft).airframe);
    let gears = gear_points(model, aircraft);
    if let Some(b) = from_modal(def, cutoff_hz, flexible) {
        let b = b?;
        for (name, _) in &gears {
            if b.point(name).is_none() {
                return Err(AirframeError::Modal(format!(
                    "the modal airframe has no point `{name}` for the gear attachment"
                )));
            }
        }
        return Ok(b);
    }
    let opts = aircraft_options(&gears, config, cutoff_hz, flexible);
    let mut points = stations(def);
    points.extend(gears.iter().map(|(n, g)| (n.clone(), g.at, false)));
    Ok(analyse(def, &opts)?.basis(&points))
}

/// Whether [`aircraft_basis`] can build the aircraft's stick model in
/// `config` (everything short of the eigen-solution, [`analysis::check`]);
/// `Ok` for a modal-form airframe, which has no stick model.
pub fn check_aircraft(
    model: &Model,
    aircraft: AircraftId,
    config: Option<&str>,
    flexible: Flexibility,
) -> Result<(), AirframeError> {
    let def = model.get(model.get(aircraft).airframe);
    if def.modal.is_some() {
        return Ok(());
    }
    let gears = gear_points(model, aircraft);
    analysis::check(def, &aircraft_options(&gears, config, 0.0, flexible))
}

/// The stick-model options of an aircraft: its gears count towards the
/// configuration's mass and are left out of the modal model.
fn aircraft_options(
    gears: &[(String, ExtraMass)],
    config: Option<&str>,
    cutoff_hz: f64,
    flexible: Flexibility,
) -> Options {
    Options {
        config: config.map(str::to_string),
        cutoff_hz,
        flexibility: flexible,
        extra: gears.iter().map(|g| g.1.clone()).collect(),
        omit_extra: true,
        ..Options::default()
    }
}
