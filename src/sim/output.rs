//! A [`SimResult`] → `timeseries.csv`, `metrics.json` and SVG plots, written
//! atomically: every file is rendered in memory first, then written to a
//! temporary name in the directory and renamed, so an error leaves no
//! half-written file.

use serde_json::{json, Value};

use super::SimResult;

/// Acceleration of gravity used to express accelerations in g.
const G0: f64 = 9.80665;

/// The metrics object (`--format json`, `metrics.json`): comfort fields are
/// station means (Section 3.10.1), null when they could not be computed.
pub fn metrics_json(r: &SimResult, case: &str) -> Value {
    let per_gear: serde_json::Map<String, Value> = r
        .gears
        .iter()
        .map(|g| (g.name.clone(), json!(g.peak_force_n)))
        .collect();
    let comfort = |m: Option<&crate::metrics::StationMetrics>| match m {
        Some(m) => json!({
            "dri": m.dri,
            "peak_seat_accel_g": m.peak_seat_accel_g,
            "peak_lumbar_accel_g": m.peak_lumbar_accel_g,
            "bl_psd_g2_per_hz": m.bl_psd_g2_per_hz,
            "avg_jerk_g_per_s": m.avg_jerk_g_per_s,
        }),
        None => json!({
            "dri": Value::Null,
            "peak_seat_accel_g": Value::Null,
            "peak_lumbar_accel_g": Value::Null,
            "bl_psd_g2_per_hz": Value::Null,
            "avg_jerk_g_per_s": Value::Null,
        }),
    };
    let stations: Vec<Value> = r
        .stations
        .iter()
        .enumerate()
        .map(|(i, (name, a))| {
            let peak_z = a[2].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let mut v = comfort(r.comfort.as_ref().map(|c| &c.0[i]));
            v["name"] = json!(name);
            v["peak_vertical_accel_g"] = json!(peak_z / G0);
            v
        })
        .collect();
    let mean = comfort(r.comfort.as_ref().map(|c| &c.1));
    let mut out = json!({
        "case": case,
        "peak_force": r.peak_force_n,
        "peak_force_per_gear": per_gear,
        "energy": r.energy,
        "max_stroke": r.max_stroke_m,
        "stroke_efficiency": r.stroke_efficiency,
        "peak_strain_energy": r.energy.peak_strain_energy_j,
        "dri": mean["dri"],
        "peak_seat_accel_g": mean["peak_seat_accel_g"],
        "peak_lumbar_accel_g": mean["peak_lumbar_accel_g"],
        "bl_psd_g2_per_hz": mean["bl_psd_g2_per_hz"],
        "psd_window_s": r.psd_window_s,
        "avg_jerk_g_per_s": mean["avg_jerk_g_per_s"],
        "cost": r.cost,
        "stations": stations,
        "gears": r.gears,
        "integrator": r.info,
        "warnings": r.warnings,
    });
    if let Some(d) = &r.drop {
        out["drop"] = json!(d);
    }
    if let Some(c) = &r.reserve {
        out["reserve_energy"] = json!(c);
    }
    out
}

/// The time series as CSV: time, per gear stroke, strut force, attachment
/// force, tyre forces, wheel speed, gear angle; per station x, y, z acceleration.
pub fn timeseries_csv(r: &SimResult) -> String {
    let mut out = String::from("time_s");
    for g in &r.gears {
        let n = &g.name;
        out.push_str(&format!(
            ",{n}.stroke_m,{n}.strut_force_n,{n}.attach_force_z_n,{n}.tyre_fz_n,{n}.tyre_fx_n,{n}.wheel_speed_rad_s,{n}.angle_deg"
        ));
    }
    for (s, _) in &r.stations {
        out.push_str(&format!(",{s}.ax_m_s2,{s}.ay_m_s2,{s}.az_m_s2"));
    }
    out.push('\n');
    for (i, t) in r.time_s.iter().enumerate() {
        out.push_str(&format!("{t:.6}"));
        for g in &r.gear_series {
            for v in [
                g.stroke_m[i],
                g.strut_force_n[i],
                g.attach_force_z_n[i],
                g.tyre_fz_n[i],
                g.tyre_fx_n[i],
                g.wheel_speed_rad_s[i],
                g.angle_deg[i],
            ] {
                out.push_str(&format!(",{v:.9e}"));
            }
        }
        for (_, a) in &r.stations {
            for c in a {
                out.push_str(&format!(",{:.9e}", c[i]));
            }
        }
        out.push('\n');
    }
    out
}

/// The landing metrics a study's objective and constraints read, typed (SI;
/// `None` where the landing has no finite value: no stations, no gear that
/// stroked). The same numbers as [`metrics_json`]'s top-level keys.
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

impl crate::model::Metric {
    /// This metric's value in a landing's metrics; `None` when it has none
    /// or it is not finite (as the JSON's `null`).
    pub fn of(self, m: &Metrics) -> Option<f64> {
        use crate::model::Metric as M;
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
