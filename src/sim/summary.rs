//! A landing's result without its time series: [`SimResult`] → [`Summary`],
//! the typed record that `lgnc sim --format json`, `metrics.json`, every
//! design point of `opt`/`sweep` and every shard line carry.
//!
//! Invariant: its field names are the JSON keys; a summary serialised and
//! read back is the same summary (non-finite numbers, which JSON lacks,
//! come back as `None` where the field is optional). [`Metrics`] are the
//! numbers a study's objective reads, the same as the summary's top-level
//! fields.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::integrator::IntegratorInfo;
use super::result::{DropMetrics, EnergyBudget, GearMetrics, ReserveCheck, SimResult};
use crate::metrics::StationMetrics;
use crate::model::Metric;

/// Acceleration of gravity used to express accelerations in g.
const G0: f64 = 9.80665;

/// One landing's metrics. Comfort fields are station means (Section
/// 3.10.1), `None` when they could not be computed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// The landing case (or drop test).
    pub case: String,
    /// The main gears' peak vertical force, summed (N).
    pub peak_force: f64,
    /// Each gear's peak vertical force (N).
    pub peak_force_per_gear: BTreeMap<String, f64>,
    pub energy: EnergyBudget,
    /// The largest main-gear stroke (m).
    pub max_stroke: f64,
    pub stroke_efficiency: Option<f64>,
    /// The airframe's largest modal strain energy (J).
    pub peak_strain_energy: f64,
    pub dri: Option<f64>,
    pub peak_seat_accel_g: Option<f64>,
    pub peak_lumbar_accel_g: Option<f64>,
    pub bl_psd_g2_per_hz: Option<f64>,
    /// The BL-PSD's force window (s).
    pub psd_window_s: Option<f64>,
    pub avg_jerk_g_per_s: Option<f64>,
    /// Eq. 3.36.
    pub cost: Option<f64>,
    pub stations: Vec<StationSummary>,
    pub gears: Vec<GearMetrics>,
    pub integrator: IntegratorInfo,
    /// The run's warnings, as their messages.
    pub warnings: Vec<String>,
    /// A drop test's results.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub drop: Option<DropMetrics>,
    /// A reserve-energy case's verdict.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub reserve_energy: Option<ReserveCheck>,
}

/// One station's comfort metrics and peak vertical acceleration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StationSummary {
    pub name: String,
    /// Largest vertical acceleration, gravity removed (g).
    pub peak_vertical_accel_g: f64,
    pub dri: Option<f64>,
    pub peak_seat_accel_g: Option<f64>,
    pub peak_lumbar_accel_g: Option<f64>,
    pub bl_psd_g2_per_hz: Option<f64>,
    pub avg_jerk_g_per_s: Option<f64>,
}

/// The comfort fields of a station or the mean: all `None` without comfort.
#[derive(Default)]
struct Comfort {
    dri: Option<f64>,
    seat: Option<f64>,
    lumbar: Option<f64>,
    psd: Option<f64>,
    jerk: Option<f64>,
}

impl Comfort {
    fn of(m: Option<&StationMetrics>) -> Comfort {
        m.map_or_else(Comfort::default, |m| Comfort {
            dri: Some(m.dri),
            seat: Some(m.peak_seat_accel_g),
            lumbar: Some(m.peak_lumbar_accel_g),
            psd: Some(m.bl_psd_g2_per_hz),
            jerk: Some(m.avg_jerk_g_per_s),
        })
    }
}

impl Summary {
    /// The summary of the landing `r` of the case `case`.
    pub fn of(r: &SimResult, case: &str) -> Summary {
        let mean = Comfort::of(r.comfort.as_ref().map(|c| &c.1));
        Summary {
            case: case.to_string(),
            peak_force: r.peak_force_n,
            peak_force_per_gear: r
                .gears
                .iter()
                .map(|g| (g.name.clone(), g.peak_force_n))
                .collect(),
            energy: r.energy,
            max_stroke: r.max_stroke_m,
            stroke_efficiency: r.stroke_efficiency,
            peak_strain_energy: r.energy.peak_strain_energy_j,
            dri: mean.dri,
            peak_seat_accel_g: mean.seat,
            peak_lumbar_accel_g: mean.lumbar,
            bl_psd_g2_per_hz: mean.psd,
            psd_window_s: r.psd_window_s,
            avg_jerk_g_per_s: mean.jerk,
            cost: r.cost,
            stations: stations(r),
            gears: r.gears.clone(),
            integrator: r.info,
            warnings: r.warnings.iter().map(|w| w.message.clone()).collect(),
            drop: r.drop.clone(),
            reserve_energy: r.reserve.clone(),
        }
    }

    /// The numbers a study's objective and constraints read.
    pub fn metrics(&self) -> Metrics {
        Metrics {
            peak_force_n: self.peak_force,
            max_stroke_m: self.max_stroke,
            stroke_efficiency: self.stroke_efficiency,
            peak_strain_energy_j: self.peak_strain_energy,
            dri: self.dri,
            peak_seat_accel_g: self.peak_seat_accel_g,
            peak_lumbar_accel_g: self.peak_lumbar_accel_g,
            bl_psd_g2_per_hz: self.bl_psd_g2_per_hz,
            avg_jerk_g_per_s: self.avg_jerk_g_per_s,
            cost: self.cost,
        }
    }

    /// A metric's finite value.
    pub fn metric(&self, m: Metric) -> Option<f64> {
        m.of(&self.metrics())
    }
}

fn stations(r: &SimResult) -> Vec<StationSummary> {
    r.stations
        .iter()
        .enumerate()
        .map(|(i, (name, a))| {
            let c = Comfort::of(r.comfort.as_ref().map(|c| &c.0[i]));
            StationSummary {
                name: name.clone(),
                peak_vertical_accel_g: a[2].iter().fold(0.0f64, |m, v| m.max(v.abs())) / G0,
                dri: c.dri,
                peak_seat_accel_g: c.seat,
                peak_lumbar_accel_g: c.lumbar,
                bl_psd_g2_per_hz: c.psd,
                avg_jerk_g_per_s: c.jerk,
            }
        })
        .collect()
}

/// Serialises a summary with its keys in alphabetical order at every
/// level, as a JSON value orders them: the order every lgnc JSON output and
/// shard line has always had.
pub fn sorted<S: serde::Serializer>(s: &Summary, ser: S) -> Result<S::Ok, S::Error> {
    use serde::ser::Error;
    serde_json::to_value(s)
        .map_err(S::Error::custom)?
        .serialize(ser)
}

/// [`sorted`] for an optional summary.
pub fn sorted_opt<S: serde::Serializer>(s: &Option<Summary>, ser: S) -> Result<S::Ok, S::Error> {
    match s {
        Some(s) => sorted(s, ser),
        None => ser.serialize_none(),
    }
}

/// The landing metrics a study's objective and constraints read, typed (SI;
/// `None` where the landing has no finite value: no stations, no gear that
/// stroked). The same numbers as [`Summary`]'s top-level fields.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Metrics {
    pub peak_force_n: f64,
    pub max_stroke_m: f64,
    pub stroke_efficiency: Option<f64>,
    pub peak_strain_energy_j: f64,
    pub dri: Option<f64>,
    pub peak_seat_accel_g: Option<f64>,
    pub peak_lumbar_accel_g: Option<f64>,
    pub bl_psd_g2_per_hz: Option<f64>,
    pub avg_jerk_g_per_s: Option<f64>,
    pub cost: Option<f64>,
}

impl Metrics {
    /// The metrics of one landing.
    pub fn of(r: &SimResult) -> Metrics {
        let mean = r.comfort.as_ref().map(|c| &c.1);
        Metrics {
            peak_force_n: r.peak_force_n,
            max_stroke_m: r.max_stroke_m,
            stroke_efficiency: r.stroke_efficiency,
            peak_strain_energy_j: r.energy.peak_strain_energy_j,
            dri: mean.map(|m| m.dri),
            peak_seat_accel_g: mean.map(|m| m.peak_seat_accel_g),
            peak_lumbar_accel_g: mean.map(|m| m.peak_lumbar_accel_g),
            bl_psd_g2_per_hz: mean.map(|m| m.bl_psd_g2_per_hz),
            avg_jerk_g_per_s: mean.map(|m| m.avg_jerk_g_per_s),
            cost: r.cost,
        }
    }
}

impl Metric {
    /// This metric's value in a landing's metrics; `None` when it has none
    /// or it is not finite (as the JSON's `null`).
    pub fn of(self, m: &Metrics) -> Option<f64> {
        use Metric as M;
        let v = match self {
            M::PeakForce => Some(m.peak_force_n),
            M::MaxStroke => Some(m.max_stroke_m),
            M::StrokeEfficiency => m.stroke_efficiency,
            M::PeakStrainEnergy => Some(m.peak_strain_energy_j),
            M::Dri => m.dri,
            M::PeakSeatAccelG => m.peak_seat_accel_g,
            M::PeakLumbarAccelG => m.peak_lumbar_accel_g,
            M::BlPsd => m.bl_psd_g2_per_hz,
            M::AvgJerk => m.avg_jerk_g_per_s,
            M::Cost => m.cost,
        };
        v.filter(|x| x.is_finite())
    }
}
