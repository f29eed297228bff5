//! Touchdown simulation: a study (aircraft, landing case, struts) → time
//! series at a uniform rate from the first tyre's touchdown, an energy
//! budget that closes, and the strut metrics (peak forces, stroke, stroke
//! efficiency). Comfort metrics come from the series (the metrics module).
//!
//! Stages: [`basis::aircraft_basis`] (the airframe as rigid body + modes),
//! [`crate::gear::gears`] (gear subsystems and struts), [`setup`] (steady
//! descent initial state), [`integrator::integrate`] (Rosenbrock W-method),
//! [`result`] (sampling, budget, metrics).

pub mod basis;
mod dense;
pub mod integrator;
mod iteration;
mod mass;
mod modal_iteration;
pub mod participation;
pub mod result;
pub mod rig;
pub mod setup;
pub mod summary;
pub mod system;

pub use integrator::{IntegratorError, IntegratorInfo, IntegratorParams};
pub use result::{
    DropMetrics, EnergyBudget, GearMetrics, ModalRecord, ReserveCheck, RunWarning, SimResult,
    STOP_OVERRUN_FRACTION, STROKE_THRESHOLD_M,
};
pub use setup::{prepare, prepare_def, study_basis, Prepared};

use crate::model::Flexibility;

/// Settings of one simulation; `None` takes the study's value, then the default.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SimOptions {
    /// The landing case (overrides the study's); the driver resolves `--case`.
    pub case: Option<crate::model::LandingId>,
    /// Relative and absolute tolerance (default 1e-3).
    pub tolerance: Option<f64>,
    /// Mode cut-off (Hz, default 100).
    pub cutoff_hz: Option<f64>,
    pub flexibility: Option<Flexibility>,
    /// Simulated time after touchdown (s, default 0.7).
    pub duration_s: Option<f64>,
    /// Output sample rate (Hz, default 1000, at least 1000).
    pub sample_hz: Option<f64>,
    /// Factor on every gear's attachment stiffness (the Table 4.2 study).
    pub attachment_factor: Option<f64>,
    /// End the run with [`SimError::Bottomed`] as soon as a strut reaches
    /// its full stroke (an optimiser discards such a design anyway, and the
    /// stiff stop would make it the slowest landing to integrate).
    pub stop_at_bottoming: bool,
    /// Evaluate every output sample in full (mass solve included) at the
    /// integrator's order-2 continuous extension, instead of taking the
    /// accelerations from its Hermite output: slower, for checking.
    pub exact_output: bool,
    /// Keep each mode's coordinate, rate and acceleration at the output
    /// samples ([`SimResult::modal`]), for the participation analysis
    /// ([`participation`], `lgnc sim --participation`).
    pub record_modes: bool,
}

/// Why a simulation could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// The airframe's modal basis could not be formed: the stick model's
    /// assembly or eigen-solution, or a modal-form airframe's mode file.
    #[error("airframe `{airframe}`: {error}")]
    Airframe {
        airframe: String,
        error: crate::airframe::AirframeError,
    },
    /// A gear could not be built at this design point (`check` built every
    /// gear at the study's start point; another point may still fail).
    #[error("{0}")]
    Gear(crate::gear::GearError),
    /// No static equilibrium of the airborne aircraft before touchdown.
    #[error("{0}")]
    Equilibrium(String),
    /// A study's `static_stroke` cannot be met (exit 1).
    #[error("{0}")]
    Preload(crate::gear::PreloadError),
    /// The integration failed (exit 3).
    #[error("{0}")]
    Integration(IntegratorError),
    /// A strut reached its full stroke and the run was asked to stop there.
    #[error("the strut of gear `{gear}` bottomed at t = {t_s:.4} s")]
    Bottomed { gear: String, t_s: f64 },
}

/// Runs a prepared simulation.
pub fn run(p: &Prepared) -> Result<SimResult, SimError> {
    result::simulate(p)
}

/// One design point with its airframe's modal basis given: the set-up
/// (gears, static equilibrium), the landing, its output and metrics. Kept
/// out of line so that `valgrind --tool=callgrind
/// --toggle-collect='lgnc::sim::design_point'` counts exactly this
/// (`docs/simulator.md`, "Cost").
#[inline(never)]
pub fn design_point(
    model: &crate::model::Model,
    sd: &crate::model::StudyDef,
    o: &SimOptions,
    basis: &(crate::airframe::ModalBasis, Vec<String>),
) -> Result<(Prepared, SimResult), SimError> {
    let p = prepare_def(model, sd, o, Some(basis))?;
    let r = run(&p)?;
    Ok((p, r))
}
