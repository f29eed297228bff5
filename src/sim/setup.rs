//! A study → the assembled system and its initial state: the aircraft in
//! steady descent with lift equal to weight, the lowest tyre just touching
//! the road at t = 0, the gears extended in static equilibrium on their
//! extension stops and attachment springs, the wings in their static shape
//! under the gear weight, wheels not spinning (Table 3.18). A study's
//! `static_stroke` preloads the struts first ([`crate::gear::preload()`]), so
//! the extension stops also carry the preloads.

use std::collections::BTreeMap;

use super::basis::aircraft_basis;
use super::integrator::{IntegratorParams, RhsError};
use super::system::{rotation, Aircraft, GearSlot, StationSlot, G};
use super::{SimError, SimOptions};
use crate::airframe::ModalBasis;
use crate::gear::GearPreload;
use crate::model::{
    AircraftRef, Flexibility, GearId, LandingDef, LandingId, Model, Net, RoadDef, StudyDef, StudyId,
};
use crate::tyre::TyreOptions;

/// Everything a run needs.
#[derive(Debug, Clone)]
pub struct Prepared {
    pub aircraft: Aircraft,
    pub y0: Vec<f64>,
    pub duration_s: f64,
    pub params: IntegratorParams,
    pub sample_hz: f64,
    pub warnings: Vec<String>,
    pub case: LandingDef,
    pub case_name: String,
    pub flexibility: Flexibility,
    pub cutoff_hz: f64,
    /// See [`SimOptions::stop_at_bottoming`].
    pub stop_at_bottoming: bool,
    /// See [`SimOptions::exact_output`].
    pub exact_output: bool,
    /// See [`SimOptions::record_modes`].
    pub record_modes: bool,
    /// Each mode's frequency (Hz) and description, with
    /// [`Prepared::record_modes`] (empty without).
    pub mode_labels: Vec<(f64, String)>,
    /// The strut preloads of the study's `static_stroke` (empty without).
    pub preloads: Vec<GearPreload>,
    /// A drop test's rig (`None` for a landing).
    pub drop: Option<super::rig::DropSetup>,
}

/// Builds the system of a study.
pub fn prepare(model: &Model, study: StudyId, o: &SimOptions) -> Result<Prepared, SimError> {
    prepare_def(model, model.get(study), o, None)
}

/// The aircraft and landing case a run uses: the options' case
/// (`--case`, or one case of a multi-case study), else the study's first;
/// `None` for a drop test.
fn landing_of<'s>(sd: &'s StudyDef, o: &SimOptions) -> Option<(&'s AircraftRef, LandingId)> {
    sd.landing()
        .map(|(a, cases)| (a, o.case.unwrap_or(cases[0])))
}

/// The airframe's modal basis for a study's settings, with warnings: the
/// expensive part of [`prepare`], which an optimisation computes once.
pub fn study_basis(
    model: &Model,
    sd: &StudyDef,
    o: &SimOptions,
) -> Result<(ModalBasis, Vec<String>), SimError> {
    let Some((aircraft, case)) = landing_of(sd, o) else {
        return Ok((super::rig::carriage_basis(), Vec::new()));
    };
    let flexibility = o.flexibility.unwrap_or(sd.flexibility);
    let cutoff_hz = o.cutoff_hz.or(sd.cutoff_hz).unwrap_or(100.0);
    let config = model.get(case).config.clone();
    aircraft_basis(
        model,
        aircraft.aircraft,
        config.as_deref(),
        cutoff_hz,
        flexibility,
    )
}

/// Builds the system of a study definition (e.g. one whose struts carry a
/// design point), reusing `basis` from [`study_basis`] when given.
pub fn prepare_def(
    model: &Model,
    sd: &StudyDef,
    o: &SimOptions,
    basis: Option<&(ModalBasis, Vec<String>)>,
) -> Result<Prepared, SimError> {
    let (aircraft_ref, case_id) = match &sd.subject {
        crate::model::Subject::Drop(r) => return super::rig::prepare_drop(model, sd, r, o),
        crate::model::Subject::Landing {
            aircraft, cases, ..
        } => (aircraft, o.case.unwrap_or(cases[0])),
    };
    let case = model.get(case_id);
    let flexibility = o.flexibility.unwrap_or(sd.flexibility);
    let cutoff_hz = o.cutoff_hz.or(sd.cutoff_hz).unwrap_or(100.0);
    let tol = o.tolerance.or(sd.tolerance).unwrap_or(1e-3);
    let duration_s = o.duration_s.or(sd.duration_s).unwrap_or(0.7);
    let sample_hz = o.sample_hz.unwrap_or(1000.0);
    // The study's values are checked by `check` (E0203), the options by
    // the driver (`driver::simulate::options`): both are in range here.
    debug_assert!(tol > 0.0 && tol < 1.0, "tolerance {tol}");
    debug_assert!(
        duration_s > 0.0 && duration_s.is_finite(),
        "duration {duration_s}"
    );
    debug_assert!(
        sample_hz >= 1000.0 && sample_hz.is_finite(),
        "sample rate {sample_hz}"
    );
    debug_assert!(cutoff_hz >= 0.0, "cut-off {cutoff_hz}");
    let ac_id = aircraft_ref.aircraft;
    let ac = model.get(ac_id);
    // Borrowed when given: an optimisation reuses one basis for every point.
    let computed;
    let (basis, mut warnings) = match basis {
        Some((b, w)) => (b, w.clone()),
        None => {
            computed =
                aircraft_basis(model, ac_id, case.config.as_deref(), cutoff_hz, flexibility)?;
            (&computed.0, computed.1.clone())
        }
    };
    let overrides: BTreeMap<GearId, &Net> = aircraft_ref
        .overrides
        .iter()
        .map(|ov| (ov.gear, &ov.strut))
        .collect();
    let mut slots = Vec::new();
    // Per slot: whether the study's `static_stroke` applies to its gear.
    let mut preloaded = Vec::new();
    for (gid, role) in ac.gears.iter().zip(&ac.roles) {
        let gd = model.get(*gid);
        let net = overrides.get(gid).copied().unwrap_or(&gd.strut);
        for mut gear in
            crate::gear::gears(model, model.name(*gid), gd, *role, net).map_err(SimError::Gear)?
        {
            gear.attachment_stiffness *= o.attachment_factor.unwrap_or(1.0);
            let pt = basis.point(&gear.name);
            let shape = basis
                .modes
                .iter()
                .map(|m| {
                    let s = pt.map_or([0.0; 6], |i| m.shape[i]);
                    ([s[0], s[1], s[2]], [s[3], s[4], s[5]])
                })
                .collect();
            let rho0 = sub(gear.attach_m, basis.cg_m);
            preloaded.push(sd.preload.as_ref().is_some_and(|p| p.applies_to(*gid)));
            slots.push(GearSlot {
                gear,
                rho0,
                shape,
                net_at: 0,
                tyre_at: 0,
            });
        }
    }
    let preloads = match &sd.preload {
        Some(p) => {
            let gears: Vec<&crate::gear::Gear> = slots.iter().map(|s| &s.gear).collect();
            crate::gear::preload(
                &gears,
                &preloaded,
                basis.mass_kg,
                basis.cg_m,
                p.static_stroke,
                G,
            )
            .map_err(SimError::Preload)?
        }
        None => Vec::new(),
    };
    for p in &preloads {
        slots[p.index].gear.strut.preload_n = p.preload_n;
    }
    let stations = model
        .get(ac.airframe)
        .stations
        .iter()
        .map(|st| {
            let pt = basis.point(&st.name);
            StationSlot {
                name: st.name.clone(),
                rho0: sub(st.at_m, basis.cg_m),
                shape: basis
                    .modes
                    .iter()
                    .map(|m| {
                        let s = pt.map_or([0.0; 6], |i| m.shape[i]);
                        [s[0], s[1], s[2]]
                    })
                    .collect(),
            }
        })
        .collect();
    let (road_z, road_mu) = match ac.road.map(|r| model.get(r)) {
        Some(RoadDef::Flat { z_m, mu }) => (*z_m, *mu),
        Some(RoadDef::File { data, .. }) => {
            let zs: Vec<f64> = data.nodes.iter().map(|n| n[2] + data.offset_m[2]).collect();
            let z = zs.iter().sum::<f64>() / zs.len().max(1) as f64;
            if zs.iter().any(|v| (v - z).abs() > 1e-6) {
                warnings.push(
                    "the road file is not flat; lgnc simulates a flat road at its mean height"
                        .into(),
                );
            }
            (z, data.elements.first().map_or(1.0, |e| e.1))
        }
        None => (0.0, 1.0),
    };
    let modes: Vec<(f64, f64)> = basis
        .modes
        .iter()
        .map(|m| (2.0 * std::f64::consts::PI * m.frequency_hz, m.damping))
        .collect();
    let tyre_options = TyreOptions {
        road_mu,
        ..Default::default()
    };
    let mut a = Aircraft::new(
        basis.mass_kg,
        basis.inertia,
        modes,
        slots,
        stations,
        road_z,
        tyre_options,
    );
    let total = a.total_mass_kg();
    if (total - case.mass_kg).abs() > 0.01 * case.mass_kg {
        warnings.push(format!(
            "the airframe and gears weigh {total:.0} kg but the landing case gives {:.0} kg; lgnc simulates {total:.0} kg",
            case.mass_kg
        ));
    }
    a.lift_n = total * G;
    let y = touchdown_state(&mut a, case)?;
    let params = integrator_params(tol);
    Ok(Prepared {
        aircraft: a,
        y0: y,
        duration_s,
        params,
        sample_hz,
        warnings,
        case: case.clone(),
        case_name: model.name(case_id).to_string(),
        flexibility,
        cutoff_hz,
        stop_at_bottoming: o.stop_at_bottoming,
        exact_output: o.exact_output,
        record_modes: o.record_modes,
        mode_labels: if o.record_modes {
            basis
                .modes
                .iter()
                .map(|m| (m.frequency_hz, m.description.clone()))
                .collect()
        } else {
            Vec::new()
        },
        preloads,
        drop: None,
    })
}

/// The state at the first tyre contact: the case's attitude and
/// velocity, the gears in static equilibrium in the air, the lowest tyre
/// just touching the road, the wheels not spinning.
pub(super) fn touchdown_state(a: &mut Aircraft, case: &LandingDef) -> Result<Vec<f64>, SimError> {
    let mut y = vec![0.0; a.n];
    y[2] = 1000.0;
    y[3] = -case.roll_rad;
    y[4] = case.pitch_rad;
    y[5] = -case.yaw_rad;
    let nq = a.nq;
    y[nq] = -case.forward_m_s;
    y[nq + 1] = case.lateral_m_s;
    y[nq + 2] = -case.sink_m_s;
    static_equilibrium(a, &mut y)?;
    // The lowest tyre just touches the road.
    let mut gaps = Vec::new();
    a.tyre_gaps(&y, &mut gaps);
    let low = gaps.iter().copied().fold(f64::INFINITY, f64::min);
    y[2] -= low;
    for g in &a.gears {
        for t in 0..g.gear.tyres.len() {
            y[g.tyre_at + 2 * t + 1] = if case.forward_m_s > 0.0 { -1.0 } else { 0.0 };
        }
    }
    Ok(y)
}

/// The integrator's settings at tolerance `tol`.
pub(super) fn integrator_params(tol: f64) -> IntegratorParams {
    IntegratorParams {
        rtol: tol,
        atol: tol,
        h_max: 0.01,
        // A stale Jacobian blunts the error estimate more as the tolerance
        // tightens: 50 steps halve the cost at 1e-3, 20 keep the energy
        // budget within the tolerance below it (docs/simulator.md).
        jacobian_age: if tol >= 1e-3 { 50 } else { 20 },
        ..Default::default()
    }
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// Puts the lift at the CG and solves the modal, stroke and gear-angle
/// coordinates for zero acceleration (modified Newton).
///
/// The Newton matrix is M⁻¹ ∂F/∂q with the mass matrix at the current
/// state: a mode's column from its own stiffness (−ω² M⁻¹ e), each gear
/// coordinate's by a difference of the forces F ([`Aircraft::forces`]), so
/// that it costs a force evaluation per gear coordinate and a mass solve per
/// mode instead of a full evaluation per coordinate. What it leaves out
/// (the modes moving the gears' weight) is small next to the modes'
/// stiffness; should the iteration stall, the Jacobian is taken by
/// differences of every column, as a fallback.
pub(super) fn static_equilibrium(a: &mut Aircraft, y: &mut [f64]) -> Result<(), SimError> {
    let nq = a.nq;
    let rows: Vec<usize> = (6..nq).collect();
    let k = rows.len();
    let mut dy = vec![0.0; a.n];
    let mut residual = |a: &mut Aircraft, y: &[f64], out: &mut [f64]| -> Result<(), SimError> {
        set_lift_point(a, y);
        a.eval(y, &mut dy, None).map_err(equilibrium_error)?;
        for (o, r) in out.iter_mut().zip(&rows) {
            *o = dy[nq + r];
        }
        Ok(())
    };
    let mut r0 = vec![0.0; k];
    let mut r1 = vec![0.0; k];
    let mut jac = vec![0.0; k * k];
    // Start inside the extension stops, so that the finite differences see
    // their stiffness rather than the kink at s = 0.
    for g in 0..a.gears.len() {
        y[a.s_index(g)] = -1e-4;
    }
    // Modified Newton: the Jacobian is kept while each (damped) step removes
    // at least half of the residual it was meant to (the equilibrium is
    // nearly linear, so one Jacobian usually serves the whole solve).
    let mut lu: Option<super::dense::Lu> = None;
    let mut expected = f64::INFINITY;
    let mut stalls = 0;
    for _ in 0..60 {
        residual(a, y, &mut r0)?;
        let norm = r0.iter().map(|v| v * v).sum::<f64>().sqrt();
        if norm < 1e-10 {
            break;
        }
        if lu.is_none() || norm > expected {
            if lu.is_some() {
                stalls += 1;
            }
            if stalls < 2 {
                structured_jacobian(a, y, &mut jac)?;
            } else {
                for j in 0..k {
                    let h = perturbed(y, 6 + j, |y| residual(a, y, &mut r1))?;
                    for r in 0..k {
                        jac[r * k + j] = (r1[r] - r0[r]) / h;
                    }
                }
            }
            lu = Some(super::dense::Lu::new(&jac, k).ok_or_else(|| {
                SimError::Equilibrium("the static equilibrium before touchdown is singular".into())
            })?);
        }
        let Some(lu) = lu.as_ref() else { break };
        let mut dx: Vec<f64> = r0.iter().map(|v| -v).collect();
        lu.solve(&mut dx);
        // Damped: no coordinate moves more than 1 cm (or 10 mrad) at once.
        let big = dx.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let damp = if big > 0.01 { 0.01 / big } else { 1.0 };
        for j in 0..k {
            y[6 + j] += damp * dx[j];
        }
        expected = norm * (1.0 - 0.5 * damp);
    }
    set_lift_point(a, y);
    Ok(())
}

fn equilibrium_error(e: RhsError) -> SimError {
    SimError::Equilibrium(format!("no static equilibrium before touchdown: {}", e.0))
}

/// The Newton matrix of [`static_equilibrium`] at `y` (rows and columns
/// the coordinates after the rigid body's six), where the last full
/// evaluation was at `y`, so that its mass factor is M(y).
fn structured_jacobian(a: &mut Aircraft, y: &mut [f64], jac: &mut [f64]) -> Result<(), SimError> {
    let (nq, nm) = (a.nq, a.modes.len());
    let k = nq - 6;
    let mut col = vec![0.0; nq];
    let set = |a: &mut Aircraft, col: &mut [f64], jac: &mut [f64], j: usize| {
        if !a.mass_solve(col) {
            return Err(SimError::Equilibrium(
                "the mass matrix before touchdown is not positive definite".into(),
            ));
        }
        for r in 0..k {
            jac[r * k + j] = col[6 + r];
        }
        Ok(())
    };
    for j in 0..nm {
        col.fill(0.0);
        let wn = a.modes[j].0;
        col[6 + j] = -wn * wn;
        set(a, &mut col, jac, j)?;
    }
    let mut dy = vec![0.0; a.n];
    let mut forces = |a: &mut Aircraft, y: &[f64], out: &mut [f64]| -> Result<(), SimError> {
        set_lift_point(a, y);
        a.forces(y, &mut dy).map_err(equilibrium_error)?;
        out.copy_from_slice(&dy[nq..2 * nq]);
        Ok(())
    };
    let mut f0 = vec![0.0; nq];
    forces(a, y, &mut f0)?;
    for j in nm..k {
        let h = perturbed(y, 6 + j, |y| forces(a, y, &mut col))?;
        for (c, f) in col.iter_mut().zip(&f0) {
            *c = (*c - f) / h;
        }
        set(a, &mut col, jac, j)?;
    }
    set_lift_point(a, y);
    Ok(())
}

/// Evaluates `eval` with coordinate `i` of `y` moved by the equilibrium's
/// difference step, 1e-7 of its size (at least 1e-3), and puts it back:
/// the step taken.
fn perturbed(
    y: &mut [f64],
    i: usize,
    eval: impl FnOnce(&[f64]) -> Result<(), SimError>,
) -> Result<f64, SimError> {
    let h = 1e-7 * y[i].abs().max(1e-3);
    let keep = y[i];
    y[i] += h;
    let result = eval(y);
    y[i] = keep;
    result.map(|()| h)
}

/// The lift acts at the CG of airframe and gears (body frame, from the airframe CG).
fn set_lift_point(a: &mut Aircraft, y: &[f64]) {
    let r = rotation([y[3], y[4], y[5]]);
    let mut m = [0.0; 3];
    for (gi, g) in a.gears.iter().enumerate() {
        for (pi, p) in g.gear.points.iter().enumerate() {
            let pk = a.point(y, &r, gi, pi);
            let rel = [pk.pos[0] - y[0], pk.pos[1] - y[1], pk.pos[2] - y[2]];
            let b = super::system::mul_t(&r, rel);
            for i in 0..3 {
                m[i] += p.mass_kg * b[i];
            }
        }
    }
    let total = a.total_mass_kg();
    a.lift_at = [m[0] / total, m[1] / total, m[2] / total];
}
