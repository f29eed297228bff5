//! Integration, sampling at a uniform rate, the energy budget and the strut
//! metrics of one landing.
//!
//! Energy budget (J, from touchdown to the end): the initial kinetic energy
//! plus the work of gravity and lift W_gl equals the kinetic energy left +
//! strut work ∫F ṡ dt (stored in springs and stop, dissipated in dampers
//! and orifices, held by inerters) + tyre work (vertical ∫Fz δ̇ dt, slip
//! −∫Fx (V − ωR_e) dt, rolling resistance ∫M ω dt) + change of attachment
//! spring energy + change of modal strain energy + structural dissipation
//! ∫Σ 2ζω η̇² dt. Lift equals the total weight but acts at the CG, so W_gl is
//! not zero: it is the weight of the gear masses times their travel relative
//! to the CG (the unsprung masses rise as the struts close), computed
//! exactly from positions.

use serde::{Deserialize, Serialize};

use super::integrator::RhsError;
use super::integrator::{integrate_while, IntegratorInfo};
use super::setup::Prepared;
use super::system::{Aircraft, Probe, G};
use super::SimError;
use crate::model::GearRole;

/// The energy budget (J).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct EnergyBudget {
    /// ½ M V_sink² of the whole aircraft.
    pub sink_j: f64,
    pub kinetic_initial_j: f64,
    pub kinetic_final_j: f64,
    /// Work of gravity and lift.
    pub gravity_lift_work_j: f64,
    pub strut_work_j: f64,
    pub tyre_work_j: f64,
    pub attachment_energy_j: f64,
    pub strain_energy_j: f64,
    pub structural_dissipation_j: f64,
    pub peak_strain_energy_j: f64,
    /// A drop test's platen: its work on the tyres as they spin up, in the
    /// carriage's frame (absent for a landing). A drop test's kinetic
    /// energies are in that frame too.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub platen_work_j: Option<f64>,
    /// In − out; zero up to the integration error.
    pub residual_j: f64,
    /// |residual| / the energy put in: the sink energy, plus a drop
    /// test's platen work (the spin-up's input, which a landing draws from
    /// its forward motion instead).
    pub relative_residual: f64,
}

/// A gear strokes when its largest stroke exceeds this (m). A gear that
/// stays off the ground still moves: the nose gear of a tail-down landing
/// hangs on its extension stop at about −0.1 mm. 1 mm is ten times that and
/// 0.2 % of the A220's 0.5 m stroke, far below the tenths of a metre of a
/// gear that takes the landing.
pub const STROKE_THRESHOLD_M: f64 = 1e-3;

/// A strut pushed past its extension stop by more than this fraction of its
/// stroke has a force at full extension (a gas spring's F0, a study's
/// preload) that the stop cannot hold: W0782. The stop is a penalty spring
/// of [`crate::gear::strut::STOP_STIFFNESS_N_M`]; a landing's top-out overshoots it
/// by millimetres, a tenth of a millimetre at rest, never 5 % of a stroke.
pub const STOP_OVERRUN_FRACTION: f64 = 0.05;

/// A warning of a run, with its code (W0751 for most, W0782 for a strut
/// pushed through its extension stop). Serialised as its message, as the
/// JSON's `warnings` have always been.
#[derive(Debug, Clone, PartialEq)]
pub struct RunWarning {
    pub code: &'static str,
    pub message: String,
}

impl RunWarning {
    /// A W0751 run warning.
    pub fn run(message: impl Into<String>) -> RunWarning {
        RunWarning {
            code: "W0751",
            message: message.into(),
        }
    }
}

impl Serialize for RunWarning {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.message)
    }
}

/// Metrics of one gear.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GearMetrics {
    pub name: String,
    /// Its role in the aircraft: only `main` gears make [`SimResult`]'s sums and the cost.
    pub role: GearRole,
    /// `role == main`, kept for the JSON key `main` of earlier versions.
    pub main: bool,
    /// Whether the strut stroked: its largest stroke exceeds [`STROKE_THRESHOLD_M`].
    pub stroked: bool,
    /// The largest upward (aircraft +z) force of the gear on the airframe at
    /// its attachment, inertial forces of the gear's masses included (N); 0
    /// when it never pushes up (a gear hanging in the air only pulls down).
    pub peak_force_n: f64,
    /// The largest strut force (N, compression positive), b∞ s̈ included;
    /// negative when the strut only held the hanging gear on its extension stop.
    pub peak_strut_force_n: f64,
    /// The largest stroke (m, compression positive); 0 when the gear did not stroke.
    pub max_stroke_m: f64,
    /// Eq. 3.35 over the compression to the maximum stroke; `None` (JSON
    /// `null`) when the gear did not stroke.
    pub stroke_efficiency: Option<f64>,
    pub max_angle_deg: f64,
    pub peak_torque_n_m: f64,
    pub strut_work_j: f64,
    /// The strut extended back onto its stop after touchdown.
    pub topped_out: bool,
    /// The strut reached its full stroke (a linear strut's bottoming stop).
    pub bottomed: bool,
}

/// Time series of one gear, at the sample times.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct GearSeries {
    pub stroke_m: Vec<f64>,
    pub strut_force_n: Vec<f64>,
    pub attach_force_z_n: Vec<f64>,
    pub tyre_fz_n: Vec<f64>,
    pub tyre_fx_n: Vec<f64>,
    pub wheel_speed_rad_s: Vec<f64>,
    pub angle_deg: Vec<f64>,
}

/// Each mode's coordinate, rate and acceleration at the sample times (per
/// mode, per sample), kept with [`super::SimOptions::record_modes`].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ModalRecord {
    pub eta: Vec<Vec<f64>>,
    pub eta_dot: Vec<Vec<f64>>,
    pub eta_ddot: Vec<Vec<f64>>,
}

impl ModalRecord {
    fn new(modes: usize, samples: usize) -> ModalRecord {
        let empty = || vec![Vec::with_capacity(samples); modes];
        ModalRecord {
            eta: empty(),
            eta_dot: empty(),
            eta_ddot: empty(),
        }
    }
}

/// A finished simulation.
#[derive(Debug, Clone)]
pub struct SimResult {
    pub fs_hz: f64,
    pub time_s: Vec<f64>,
    pub gears: Vec<GearMetrics>,
    pub gear_series: Vec<GearSeries>,
    /// Station name and x, y, z acceleration (m/s², aircraft axes, gravity removed).
    pub stations: Vec<(String, [Vec<f64>; 3])>,
    pub energy: EnergyBudget,
    pub info: IntegratorInfo,
    pub warnings: Vec<RunWarning>,
    /// Sum of the main gears' peak forces (N), each at least 0.
    pub peak_force_n: f64,
    /// Largest stroke of any gear (m); 0 when no gear stroked.
    pub max_stroke_m: f64,
    /// Mean stroke efficiency of the main gears that stroked; `None` when none did.
    pub stroke_efficiency: Option<f64>,
    /// Comfort metrics per station (same order as `stations`) and their mean.
    pub comfort: Option<(
        Vec<crate::metrics::StationMetrics>,
        crate::metrics::StationMetrics,
    )>,
    /// Eq. 3.36 from the summed peak force, the mean DRI and the stroke
    /// efficiency; `None` without comfort metrics or a main gear that stroked.
    pub cost: Option<f64>,
    /// The BL-PSD's force window (s): 2 s, or the record's length when
    /// shorter; `None` without comfort metrics.
    pub psd_window_s: Option<f64>,
    /// A drop test's carriage height at the sample times (m; empty for a landing).
    pub carriage_z_m: Vec<f64>,
    /// A drop test's results (`None` for a landing).
    pub drop: Option<DropMetrics>,
    /// The verdict of a reserve-energy case (`reserve_energy = true`;
    /// `None` otherwise).
    pub reserve: Option<ReserveCheck>,
    /// The modes' histories, with [`super::SimOptions::record_modes`].
    pub modal: Option<ModalRecord>,
}

/// The reserve-energy check of CS 25.723(b): whether a main-gear strut
/// bottoms in the 3.7 m/s descent, and the stroke the least-margin main
/// gear has left.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReserveCheck {
    /// Some main-gear strut reached its full stroke.
    pub bottomed: bool,
    /// The main gear with the least stroke left.
    pub gear: String,
    /// Its usable stroke and largest stroke (m).
    pub stroke_m: f64,
    pub max_stroke_m: f64,
    /// Stroke left (m, ≥ 0) and as a share of the stroke (%).
    pub stroke_left_m: f64,
    pub stroke_left_percent: f64,
    /// The main gears' peak force, summed (N).
    pub peak_force_n: f64,
}

/// What a drop test measures, beside the gear's metrics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DropMetrics {
    #[serde(flatten)]
    pub setup: super::rig::DropSetup,
    /// Largest vertical ground force, the leg's tyres summed (N).
    pub peak_ground_force_n: f64,
    /// F/W: the peak ground force over the weight on the leg.
    pub ground_load_factor: f64,
    /// F/W + L: the limit inertia load factor n = n_j W_e/W + L of
    /// former 14 CFR 23.725, n_j the dropped mass's deceleration in g plus 1.
    pub inertia_load_factor: f64,
    /// The dropped mass's travel from first contact to its lowest point (m).
    pub measured_travel_m: f64,
}

/// Integrates a prepared landing and measures it.
pub fn simulate(p: &Prepared) -> Result<SimResult, SimError> {
    let mut sys = p.aircraft.clone();
    let dt = 1.0 / p.sample_hz;
    let n_samples = (p.duration_s * p.sample_hz).floor() as usize + 1;
    let times: Vec<f64> = (0..n_samples).map(|i| i as f64 * dt).collect();
    let t_end = times[n_samples - 1];
    let (rec, y_end, info) = integrate_sampled(p, &mut sys, &times)?;
    let Recorder {
        series,
        stations,
        peak_strain,
        carriage_z,
        modal,
        ..
    } = rec;
    let all_finite = series.iter().all(|g| {
        g.strut_force_n
            .iter()
            .chain(&g.stroke_m)
            .all(|v| v.is_finite())
    }) && stations
        .iter()
        .all(|s| s.1.iter().flatten().all(|v| v.is_finite()));
    if !all_finite {
        return Err(SimError::Integration(super::IntegratorError {
            t: t_end,
            cause: "non-finite output".into(),
        }));
    }
    let energy = budget(p, &sys, &y_end, peak_strain);
    let gears: Vec<GearMetrics> = series
        .iter()
        .enumerate()
        .map(|(gi, gs)| gear_metrics(&sys.gears[gi].gear, gs, y_end[sys.quad_at + gi]))
        .collect();
    let mut warnings: Vec<RunWarning> = p.warnings.iter().map(RunWarning::run).collect();
    for (gi, gs) in series.iter().enumerate() {
        let strut = &sys.gears[gi].gear.strut;
        let least = gs.stroke_m.iter().copied().fold(0.0, f64::min);
        if least < -STOP_OVERRUN_FRACTION * strut.stroke_m {
            warnings.push(RunWarning {
                code: "W0782",
                message: format!(
                    "the strut of gear `{}` was pushed {:.4} m past its extension stop: its force at full extension ({}) is more than the stop holds; a stroke below 0 is not physical, so max_stroke counts it as 0 (the time series keep the model's values)",
                    sys.gears[gi].gear.name,
                    -least,
                    extension_force(strut),
                ),
            });
        }
    }
    for g in &gears {
        if g.bottomed {
            warnings.push(RunWarning::run(format!(
                "the strut of gear `{}` bottomed: its stroke reached {:.4} m of {:.4} m (the bottoming stop took the rest)",
                g.name,
                g.max_stroke_m,
                sys.gears.iter().find(|s| s.gear.name == g.name).map_or(0.0, |s| s.gear.strut.stroke_m)
            )));
        }
        if g.topped_out {
            warnings.push(RunWarning::run(format!(
                "the strut of gear `{}` topped out (extended back onto its stop)",
                g.name
            )));
        }
    }
    let (peak_force_n, stroke_efficiency) = main_gear_totals(&gears);
    let max_stroke_m = gears.iter().map(|g| g.max_stroke_m).fold(0.0, f64::max);
    let mut comfort_warnings = Vec::new();
    let comfort = match p.drop {
        Some(_) => None,
        None => comfort(p.sample_hz, &stations, &mut comfort_warnings),
    };
    let drop = p
        .drop
        .as_ref()
        .map(|setup| drop_metrics(setup, &series, &carriage_z));
    let reserve = p
        .case
        .reserve_energy
        .then(|| reserve_check(&sys, &gears, peak_force_n))
        .flatten();
    warnings.extend(comfort_warnings.into_iter().map(RunWarning::run));
    let cost = comfort.as_ref().and_then(|(_, mean)| {
        stroke_efficiency.map(|eta| crate::metrics::cost_eq_3_36(peak_force_n, mean.dri, eta))
    });
    let psd_window = comfort
        .as_ref()
        .and_then(|_| psd_window_s(p.sample_hz, times.len()));
    Ok(SimResult {
        comfort,
        cost,
        psd_window_s: psd_window,
        fs_hz: p.sample_hz,
        time_s: times,
        gears,
        gear_series: series,
        stations,
        energy,
        info,
        warnings,
        peak_force_n,
        max_stroke_m,
        stroke_efficiency,
        carriage_z_m: carriage_z,
        drop,
        reserve,
        modal,
    })
}

/// The reserve-energy verdict from the main gears' strokes (`None`
/// without a main gear).
fn reserve_check(sys: &Aircraft, gears: &[GearMetrics], peak_force_n: f64) -> Option<ReserveCheck> {
    let left = |gi: usize| sys.gears[gi].gear.strut.stroke_m - gears[gi].max_stroke_m;
    let least = (0..gears.len())
        .filter(|&gi| gears[gi].role == GearRole::Main)
        .reduce(|a, b| if left(b) < left(a) { b } else { a })?;
    let stroke_m = sys.gears[least].gear.strut.stroke_m;
    let stroke_left_m = left(least).max(0.0);
    Some(ReserveCheck {
        bottomed: gears.iter().any(|g| g.role == GearRole::Main && g.bottomed),
        gear: gears[least].name.clone(),
        stroke_m,
        max_stroke_m: gears[least].max_stroke_m,
        stroke_left_m,
        stroke_left_percent: 100.0 * stroke_left_m / stroke_m,
        peak_force_n,
    })
}

/// A drop test's load factors and travel from its series.
fn drop_metrics(
    setup: &super::rig::DropSetup,
    series: &[GearSeries],
    carriage_z: &[f64],
) -> DropMetrics {
    let peak = series
        .iter()
        .flat_map(|g| g.tyre_fz_n.iter().copied())
        .fold(0.0f64, f64::max);
    let n = peak / setup.weight_n;
    DropMetrics {
        setup: setup.clone(),
        peak_ground_force_n: peak,
        ground_load_factor: n,
        inertia_load_factor: n + setup.lift_ratio,
        measured_travel_m: super::rig::carriage_travel(carriage_z),
    }
}

/// The sampled series of one landing, filled a sample at a time.
struct Recorder {
    series: Vec<GearSeries>,
    /// Station name and x, y, z acceleration, as [`SimResult::stations`].
    stations: Vec<(String, [Vec<f64>; 3])>,
    /// What the system saw at the sample being recorded.
    probe: Probe,
    strain0: f64,
    peak_strain: f64,
    /// A rig's carriage height per sample (empty for an aircraft).
    carriage_z: Vec<f64>,
    /// The modes' histories, when asked for.
    modal: Option<ModalRecord>,
}

impl Recorder {
    fn new(sys: &Aircraft, y0: &[f64], samples: usize, record_modes: bool) -> Recorder {
        let series = GearSeries {
            stroke_m: Vec::with_capacity(samples),
            strut_force_n: Vec::with_capacity(samples),
            attach_force_z_n: Vec::with_capacity(samples),
            tyre_fz_n: Vec::with_capacity(samples),
            tyre_fx_n: Vec::with_capacity(samples),
            wheel_speed_rad_s: Vec::with_capacity(samples),
            angle_deg: Vec::with_capacity(samples),
        };
        let empty = || std::array::from_fn(|_| Vec::with_capacity(samples));
        Recorder {
            series: vec![series; sys.gears.len()],
            stations: sys
                .stations
                .iter()
                .map(|s| (s.name.clone(), empty()))
                .collect(),
            probe: Probe::default(),
            strain0: sys.elastic_energy(y0).0,
            peak_strain: 0.0,
            carriage_z: Vec::new(),
            modal: record_modes.then(|| ModalRecord::new(sys.modes.len(), samples)),
        }
    }

    /// Records the sample at state `y`, whose output quantities are in `self.probe`.
    fn push(&mut self, sys: &Aircraft, y: &[f64]) {
        let probe = &self.probe;
        for (gi, gs) in self.series.iter_mut().enumerate() {
            let si = sys.s_index(gi);
            gs.stroke_m.push(y[si]);
            gs.angle_deg.push(y[si + 1].to_degrees());
            gs.strut_force_n.push(probe.strut_n[gi]);
            gs.attach_force_z_n.push(probe.attach_n[gi][2]);
            gs.tyre_fz_n.push(probe.tyre_fz_n[gi]);
            gs.tyre_fx_n.push(probe.tyre_fx_n[gi]);
            gs.wheel_speed_rad_s.push(y[sys.gears[gi].tyre_at]);
        }
        for (st, a) in self.stations.iter_mut().zip(&probe.station_accel) {
            for (series, v) in st.1.iter_mut().zip(a) {
                series.push(*v);
            }
        }
        let strain = sys.elastic_energy(y).0 - self.strain0;
        self.peak_strain = self.peak_strain.max(strain);
        if sys.rig {
            self.carriage_z.push(y[2]);
        }
        if let Some(m) = &mut self.modal {
            for (k, a) in probe.modal_accel.iter().enumerate() {
                m.eta[k].push(y[6 + k]);
                m.eta_dot[k].push(y[sys.nq + 6 + k]);
                m.eta_ddot[k].push(*a);
            }
        }
    }
}

/// The fewest samples in a step for which they are interpolated (see
/// [`integrate_sampled`]): the middle's evaluation then saves at least two.
/// Steps of two samples or fewer are short because something happens in
/// them (a stop lets go, a tyre touches), which a quadratic over the step
/// can round off: with two, an A220 envelope point's cockpit peak fell 1 %.
const INTERPOLATED_STEP: usize = 3;

/// A failed output evaluation, as an integration failure at time `t`.
fn output_failure(t: f64, e: RhsError) -> SimError {
    SimError::Integration(super::IntegratorError { t, cause: e.0 })
}

/// Integrates the landing and records it at `times`; stops with
/// [`SimError::Bottomed`] when the run asks to stop there.
///
/// A sample's state is the step's order-2 continuous extension. Its output
/// quantities come from the step, as it ends. In a step with three samples
/// or more, they are the quadratic through the quantities at the step's
/// start and end (recorded by the integrator's own evaluations there,
/// [`Aircraft::end_probe`]) and at its middle ([`Aircraft::probe_in_step`]
/// on the extension): the extension is itself quadratic, so the modes'
/// stiffness and damping terms are as exact as the state, and only the
/// gears' smooth forcing is interpolated. In a shorter step, where events
/// and kinks crowd the steps, each sample is evaluated: the forces at its
/// state, the accelerations with the mass-matrix factor of the step's end.
/// With [`Prepared::exact_output`] every sample is evaluated in full after
/// the integration instead (`docs/simulator.md`, "Output").
fn integrate_sampled(
    p: &Prepared,
    sys: &mut Aircraft,
    times: &[f64],
) -> Result<(Recorder, Vec<f64>, IntegratorInfo), SimError> {
    let n_samples = times.len();
    let t_end = times[n_samples - 1];
    let mut rec = Recorder::new(sys, &p.y0, n_samples, p.record_modes);
    let mut states: Vec<Vec<f64>> = Vec::new();
    let mut taken = 0;
    let mut buf = vec![0.0; p.y0.len()];
    let mut bottomed: Option<(usize, f64)> = None;
    let mut failed: Option<SimError> = None;
    let exact = p.exact_output;
    // The quantities at the start of the step being observed (its
    // predecessor's end), and at its middle.
    let mut start = Probe::default();
    let mut middle = Probe::default();
    if !exact {
        let mut dy = vec![0.0; p.y0.len()];
        sys.eval(&p.y0, &mut dy, Some(&mut start))
            .map_err(|e| output_failure(0.0, e))?;
        sys.end_probe = Some(Probe::default());
    }
    let (y_end, info) = integrate_while(sys, 0.0, &p.y0, t_end, &p.params, |d, sys| {
        let in_step = times[taken..]
            .iter()
            .take_while(|t| **t <= d.t0 + d.h * (1.0 + 1e-12))
            .count();
        // The step's end, as the integrator's evaluation there recorded it.
        let end = sys.end_probe.take();
        let interpolate = !exact && in_step >= INTERPOLATED_STEP && end.is_some();
        if interpolate {
            d.at(d.t0 + 0.5 * d.h, &mut buf);
            if let Err(e) = sys.probe_in_step(&buf, &mut middle) {
                failed = Some(output_failure(d.t0 + 0.5 * d.h, e));
                return false;
            }
        }
        for _ in 0..in_step {
            d.at(times[taken], &mut buf);
            if exact {
                states.push(buf.clone());
            } else if let (true, Some(end)) = (interpolate, &end) {
                let theta = ((times[taken] - d.t0) / d.h).clamp(0.0, 1.0);
                rec.probe.quadratic([&start, &middle, end], theta);
                rec.push(sys, &buf);
            } else if let Err(e) = sys.probe_in_step(&buf, &mut rec.probe) {
                failed = Some(output_failure(times[taken], e));
                return false;
            } else {
                rec.push(sys, &buf);
            }
            taken += 1;
        }
        if let Some(end) = &end {
            start.clone_from(end);
        }
        sys.end_probe = end;
        if p.stop_at_bottoming {
            bottomed = p
                .aircraft
                .gears
                .iter()
                .enumerate()
                .find(|(gi, g)| d.y1[p.aircraft.s_index(*gi)] > g.gear.strut.stroke_m)
                .map(|(gi, _)| (gi, d.t0 + d.h));
        }
        bottomed.is_none()
    })
    .map_err(SimError::Integration)?;
    sys.end_probe = None;
    if let Some(e) = failed {
        return Err(e);
    }
    if let Some((gi, t_s)) = bottomed {
        return Err(SimError::Bottomed {
            gear: p.aircraft.gears[gi].gear.name.clone(),
            t_s,
        });
    }
    let mut dy = vec![0.0; p.y0.len()];
    for (k, y) in states.iter().enumerate() {
        sys.eval(y, &mut dy, Some(&mut rec.probe))
            .map_err(|e| output_failure(times[k], e))?;
        rec.push(sys, y);
    }
    // Samples past the last step (rounding at the end) repeat its state.
    while taken < n_samples {
        let probed = if exact {
            sys.eval(&y_end, &mut dy, Some(&mut rec.probe))
        } else {
            sys.probe_in_step(&y_end, &mut rec.probe)
        };
        probed.map_err(|e| output_failure(t_end, e))?;
        rec.push(sys, &y_end);
        taken += 1;
    }
    Ok((rec, y_end, info))
}

/// What pushes a strut at full extension, in words.
fn extension_force(strut: &crate::gear::Strut) -> String {
    match (strut.preload_n != 0.0, strut.has_gas_spring()) {
        (true, true) => format!(
            "a preload of {:.0} N and a gas spring's F0",
            strut.preload_n
        ),
        (true, false) => format!("a preload of {:.0} N", strut.preload_n),
        (false, true) => "a gas spring's F0".to_string(),
        (false, false) => "its springs".to_string(),
    }
}

/// One gear's metrics from its sampled series; `strut_work_j` is its strut's ∫F ṡ dt.
fn gear_metrics(g: &crate::gear::Gear, gs: &GearSeries, strut_work_j: f64) -> GearMetrics {
    let peak = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (imax, max_stroke) =
        gs.stroke_m
            .iter()
            .copied()
            .enumerate()
            .fold(
                (0, f64::NEG_INFINITY),
                |b, (i, v)| if v > b.1 { (i, v) } else { b },
            );
    let stroked = max_stroke > STROKE_THRESHOLD_M;
    let max_angle = gs.angle_deg.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    GearMetrics {
        name: g.name.clone(),
        role: g.role,
        main: g.role == GearRole::Main,
        stroked,
        peak_force_n: peak(&gs.attach_force_z_n).max(0.0),
        peak_strut_force_n: peak(&gs.strut_force_n),
        max_stroke_m: if stroked { max_stroke } else { 0.0 },
        stroke_efficiency: stroked
            .then(|| crate::metrics::stroke_efficiency(&gs.stroke_m, &gs.strut_force_n)),
        max_angle_deg: max_angle,
        peak_torque_n_m: g.attachment_stiffness * max_angle.to_radians(),
        strut_work_j,
        topped_out: max_stroke > 0.01 && gs.stroke_m[imax..].iter().any(|s| *s < 0.0),
        bottomed: max_stroke >= g.strut.stroke_m,
    }
}

/// The main gears' summed peak force (N) and the mean stroke efficiency of
/// those that stroked (`None` when none did).
fn main_gear_totals(gears: &[GearMetrics]) -> (f64, Option<f64>) {
    let mains = || gears.iter().filter(|g| g.role == GearRole::Main);
    let peak_force_n = mains().map(|g| g.peak_force_n).sum();
    let etas: Vec<f64> = mains().filter_map(|g| g.stroke_efficiency).collect();
    let eta = (!etas.is_empty()).then(|| etas.iter().sum::<f64>() / etas.len() as f64);
    (peak_force_n, eta)
}

/// The comfort options for a record of `samples` at `fs_hz`. The force
/// window (2 s, 10 % taper) must fit the record: a shorter landing record
/// gets a window of its own length (lgnc's choice, not a warning: the
/// default 0.7 s landing is always shorter; the window used is reported as
/// `psd_window_s`).
fn comfort_options(fs_hz: f64, samples: usize) -> crate::metrics::ComfortOptions {
    let mut o = crate::metrics::ComfortOptions::default();
    let record_s = samples as f64 / fs_hz;
    if let crate::metrics::PsdWindow::Force {
        length_s,
        taper_fraction,
    } = o.psd.window
    {
        let fit = 0.99 * record_s / (1.0 + taper_fraction);
        if fit < length_s {
            o.psd.window = crate::metrics::PsdWindow::Force {
                length_s: fit,
                taper_fraction,
            };
        }
    }
    o
}

/// The length of the PSD's force window for a record (s); `None` for a
/// window of another kind.
fn psd_window_s(fs_hz: f64, samples: usize) -> Option<f64> {
    match comfort_options(fs_hz, samples).psd.window {
        crate::metrics::PsdWindow::Force { length_s, .. } => Some(length_s),
        _ => None,
    }
}

/// The comfort metrics of every station, or `None` (with a warning) when
/// there are no stations or the record is unusable.
#[allow(clippy::type_complexity)] // (per station, mean)
fn comfort(
    fs_hz: f64,
    stations: &[(String, [Vec<f64>; 3])],
    warnings: &mut Vec<String>,
) -> Option<(
    Vec<crate::metrics::StationMetrics>,
    crate::metrics::StationMetrics,
)> {
    if stations.is_empty() {
        warnings.push("the airframe has no stations: no comfort metrics".into());
        return None;
    }
    let o = comfort_options(fs_hz, stations[0].1[2].len());
    let mut all = Vec::new();
    for (name, a) in stations {
        let s = crate::metrics::StationSeries {
            fs_hz,
            accel_m_s2: [&a[0], &a[1], &a[2]],
        };
        match crate::metrics::station_metrics(&s, &o) {
            Ok(m) => all.push(m),
            Err(e) => {
                warnings.push(format!("no comfort metrics at station `{name}`: {e}"));
                return None;
            }
        }
    }
    let mean = crate::metrics::mean_over_stations(&all);
    Some((all, mean))
}

fn budget(
    p: &Prepared,
    sys: &super::system::Aircraft,
    y: &[f64],
    peak_strain: f64,
) -> EnergyBudget {
    let ng = sys.gears.len();
    let q = sys.quad_at;
    let total = sys.total_mass_kg();
    let (ke0, ke1, platen) = if sys.rig {
        (
            sys.rig_frame_kinetic_energy(&p.y0),
            sys.rig_frame_kinetic_energy(y),
            Some(sys.rig_platen_work(&p.y0, y)),
        )
    } else {
        (sys.kinetic_energy(&p.y0), sys.kinetic_energy(y), None)
    };
    let (s0, a0) = sys.elastic_energy(&p.y0);
    let (s1, a1) = sys.elastic_energy(y);
    let wgl = sys.gravity_lift_work(&p.y0, y);
    let strut: f64 = (0..ng).map(|g| y[q + g]).sum();
    let tyre: f64 = (0..ng).map(|g| y[q + ng + g]).sum();
    let diss = y[q + 2 * ng];
    let sink = 0.5 * total * p.case.sink_m_s.powi(2);
    let residual =
        ke0 + wgl + platen.unwrap_or(0.0) - (ke1 + strut + tyre + (a1 - a0) + (s1 - s0) + diss);
    let _ = G;
    EnergyBudget {
        sink_j: sink,
        kinetic_initial_j: ke0,
        kinetic_final_j: ke1,
        gravity_lift_work_j: wgl,
        strut_work_j: strut,
        tyre_work_j: tyre,
        attachment_energy_j: a1 - a0,
        strain_energy_j: s1 - s0,
        structural_dissipation_j: diss,
        peak_strain_energy_j: peak_strain,
        platen_work_j: platen,
        residual_j: residual,
        relative_residual: residual.abs()
            / (sink + platen.map_or(0.0, f64::abs)).max(f64::MIN_POSITIVE),
    }
}
