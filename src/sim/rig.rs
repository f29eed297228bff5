//! A drop test (CS 25.723) → the system of its rig and the state at first
//! tyre contact: one leg of a gear under a rigid carriage that a
//! frictionless guide lets move only vertically ([`Aircraft::into_rig`]),
//! dropped onto a flat platen at the rig's impact speed.
//!
//! The dropped mass is the leg's share of the aircraft, W/g, with a lift
//! L·W on the carriage (`lift_by = force`), or the effective mass of former
//! 14 CFR 23.725(b), W_e = W (h + (1 − L) d)/(h + d), without lift
//! (`lift_by = effective_mass`). There d is the travel of the dropped mass
//! from first contact to its lowest point (tyre deflection plus axle
//! travel): the rig's `travel`, or found by dropping again until the d it
//! assumes and the d it measures agree ([`prepare_drop`]).
//!
//! A platen speed (`ground_speed`) spins the wheel up as a landing at that
//! forward speed does: the guide holds the carriage's forward speed, and
//! the energy budget counts the platen's work in the carriage's frame
//! ([`Aircraft::rig_platen_work`]).
//!
//! Invariant: `check` accepted the rig (a positive carriage at every
//! dropped mass the iteration can reach), so the only errors here are the
//! simulator's own (integration, a strut that bottoms when asked to stop).

use serde::Serialize;

use super::setup::{integrator_params, touchdown_state, Prepared};
use super::system::{Aircraft, GearSlot, G};
use super::{SimError, SimOptions};
use crate::airframe::ModalBasis;
use crate::model::{DropTestDef, Flexibility, GearRole, LandingDef, Model, RigLift, RigRef};
use crate::tyre::TyreOptions;

/// Most drops of the effective-mass iteration.
const MAX_DROPS: usize = 12;

/// Relative change of the travel d at which the iteration stops.
const TRAVEL_TOLERANCE: f64 = 1e-3;

/// What a run of a rig needs beyond the system: how its dropped mass
/// was found.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
pub struct DropSetup {
    /// The `drop_test` item's name.
    pub rig: String,
    /// W: the weight on the leg, `mass` · g (N).
    pub weight_n: f64,
    /// The mass dropped, gear included (kg): W/g, or W_e/g.
    pub dropped_mass_kg: f64,
    /// L.
    pub lift_ratio: f64,
    /// `force` or `effective_mass`.
    pub lift_by: String,
    /// Lift force on the carriage (N): L·W, or 0 with an effective mass.
    pub lift_n: f64,
    /// Free drop height h (m) and impact speed (m/s).
    pub height_m: f64,
    pub sink_m_s: f64,
    /// With an effective mass: the d of W_e (m).
    pub travel_m: Option<f64>,
    /// Drops the iteration took to find d (1 when d is given or unused).
    pub drops: usize,
}

/// The basis of a rig's carriage: a rigid unit mass with no modes (a
/// study's basis slot; [`prepare_drop`] builds the carriage itself).
pub fn carriage_basis() -> ModalBasis {
    ModalBasis {
        mass_kg: 1.0,
        cg_m: [0.0; 3],
        inertia: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        points: Vec::new(),
        modes: Vec::new(),
    }
}

/// The run of a drop test, with the effective mass's travel d found by
/// iteration when the rig does not give it.
pub fn prepare_drop(
    model: &Model,
    sd: &crate::model::StudyDef,
    r: &RigRef,
    o: &SimOptions,
) -> Result<Prepared, SimError> {
    let def = model.get(r.rig);
    let RigLift::EffectiveMass { travel_m: None } = def.lift else {
        let travel = match def.lift {
            RigLift::EffectiveMass { travel_m } => travel_m,
            RigLift::Force => None,
        };
        return prepare_at(model, sd, r, o, travel, 1);
    };
    // Start from the stroke plus a tenth of the tyre radius.
    let gd = model.get(def.gear);
    let radius = gd
        .tyres
        .iter()
        .map(|t| model.get(t.tyre).data.unloaded_radius_m)
        .fold(0.0, f64::max);
    let mut d = gd.stroke_m * def.attitude_rad.cos() + 0.1 * radius;
    let mut drops = 1;
    loop {
        let p = prepare_at(model, sd, r, o, Some(d), drops)?;
        // Within the largest travel `check` allowed for.
        let measured = carriage_travel(&super::run(&p)?.carriage_z_m).min(gd.stroke_m + radius);
        let done = (measured - d).abs() <= TRAVEL_TOLERANCE * measured;
        if done || drops == MAX_DROPS {
            let mut p = prepare_at(model, sd, r, o, Some(measured), drops)?;
            if !done {
                p.warnings.push(format!(
                    "the effective mass's travel d did not settle in {MAX_DROPS} drops (last {d:.5} m, measured {measured:.5} m); give the rig a `travel`"
                ));
            }
            return Ok(p);
        }
        d = measured;
        drops += 1;
    }
}

/// The travel of the dropped mass from first contact to its lowest point (m).
pub fn carriage_travel(z: &[f64]) -> f64 {
    let start = z.first().copied().unwrap_or(0.0);
    z.iter().fold(0.0f64, |d, v| d.max(start - v))
}

/// The run of a drop test whose effective mass (if any) assumes travel `travel_m`.
fn prepare_at(
    model: &Model,
    sd: &crate::model::StudyDef,
    r: &RigRef,
    o: &SimOptions,
    travel_m: Option<f64>,
    drops: usize,
) -> Result<Prepared, SimError> {
    let def = model.get(r.rig);
    let mut gd = model.get(def.gear).clone();
    // One leg: the one the gear block declares.
    gd.mirror = false;
    let net = r.overrides.first().map_or(&gd.strut, |ov| &ov.strut);
    let name = model.name(def.gear);
    let mut legs =
        crate::gear::gears(model, name, &gd, GearRole::Main, net).map_err(SimError::Gear)?;
    let gear = legs.remove(0);
    let gear_kg: f64 = gear.points.iter().map(|p| p.mass_kg).sum();
    let setup = setup(model, r, def, travel_m, drops);
    let carriage_kg = setup.dropped_mass_kg - gear_kg;
    debug_assert!(carriage_kg > 0.0, "check: carriage {carriage_kg} kg");
    let slot = GearSlot {
        gear,
        rho0: [0.0; 3],
        shape: Vec::new(),
        net_at: 0,
        tyre_at: 0,
    };
    // The inertia only keeps the mass matrix regular: the guide holds ω.
    let i = carriage_kg;
    let inertia = [[i, 0.0, 0.0], [0.0, i, 0.0], [0.0, 0.0, i]];
    let mut a = Aircraft::new(
        carriage_kg,
        inertia,
        Vec::new(),
        vec![slot],
        Vec::new(),
        0.0,
        TyreOptions::default(),
    )
    .into_rig();
    a.lift_n = setup.lift_n;
    let case = LandingDef {
        mass_kg: setup.dropped_mass_kg,
        forward_m_s: def.ground_speed_m_s,
        sink_m_s: def.sink_m_s,
        lateral_m_s: 0.0,
        pitch_rad: def.attitude_rad,
        roll_rad: 0.0,
        yaw_rad: 0.0,
        config: None,
        config_span: None,
        reserve_energy: false,
    };
    let y0 = touchdown_state(&mut a, &case)?;
    let tol = o.tolerance.or(sd.tolerance).unwrap_or(1e-3);
    Ok(Prepared {
        aircraft: a,
        y0,
        duration_s: o.duration_s.or(sd.duration_s).unwrap_or(0.7),
        params: integrator_params(tol),
        sample_hz: o.sample_hz.unwrap_or(1000.0),
        warnings: Vec::new(),
        case,
        case_name: model.name(r.rig).to_string(),
        flexibility: Flexibility::Rigid,
        cutoff_hz: 0.0,
        stop_at_bottoming: o.stop_at_bottoming,
        exact_output: o.exact_output,
        record_modes: false,
        mode_labels: Vec::new(),
        preloads: Vec::new(),
        drop: Some(setup),
    })
}

/// The rig's dropped mass and lift at travel `travel_m`.
fn setup(
    model: &Model,
    r: &RigRef,
    def: &DropTestDef,
    travel_m: Option<f64>,
    drops: usize,
) -> DropSetup {
    let weight_n = def.mass_kg * G;
    let (dropped_mass_kg, lift_n, lift_by, travel_m) = match def.lift {
        RigLift::Force => (def.mass_kg, def.lift_ratio * weight_n, "force", None),
        RigLift::EffectiveMass { .. } => {
            let d = travel_m.unwrap_or(0.0);
            (def.effective_mass_kg(d), 0.0, "effective_mass", Some(d))
        }
    };
    DropSetup {
        rig: model.name(r.rig).to_string(),
        weight_n,
        dropped_mass_kg,
        lift_ratio: def.lift_ratio,
        lift_by: lift_by.to_string(),
        lift_n,
        height_m: def.height_m,
        sink_m_s: def.sink_m_s,
        travel_m,
        drops,
    }
}
