//! A landing's files: a [`SimResult`] → `metrics.json` (its [`Summary`]),
//! `timeseries.csv` and the four SVG plots of `sim -o DIR` (stroke in mm,
//! strut force in kN, force–stroke, station accelerations in g), and
//! stacked panels of named curves for other commands (calibration
//! overlays). Pure: every file is rendered into a string; every chart by
//! [`super::chart`], whose invariants (legend beside the plots, engineering
//! units, distinguishable curves) hold for each.

use super::axis::{quantity_of_channel, Quantity};
use super::chart::{self, Axis, Curve, Figure};
use crate::sim::result::GearSeries;
use crate::sim::summary::Summary;
use crate::sim::SimResult;

/// The metrics object (`--format json`, `metrics.json`): the landing's
/// [`Summary`] as JSON, keys in alphabetical order.
pub fn metrics_json(r: &SimResult, case: &str) -> serde_json::Value {
    serde_json::to_value(Summary::of(r, case)).unwrap_or_default()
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

/// Plot area of one chart, pixels.
const PLOT: (f64, f64) = (760.0, 470.0);

/// One panel of [`panels_svg`]: title, x label, y label, (name, x, y)
/// curves. A label names a channel (`mlg.stroke_m`) or a quantity; its
/// suffix (`_m`, `_n`, `_m_s2`, `_s`, or `, s`) gives the unit.
pub type Panel = (String, String, String, Vec<(String, Vec<f64>, Vec<f64>)>);

fn figure(title: &str, x: Axis, y: Axis, curves: Vec<Curve>, plot: (f64, f64)) -> Figure {
    Figure {
        title: title.to_string(),
        panels: vec![chart::Panel {
            title: String::new(),
            x,
            y,
            curves,
            legend: true,
        }],
        keys: Vec::new(),
        notes: Vec::new(),
        plot_size: plot,
    }
}

/// An axis from a label like `time, s` or a channel name like `mlg.stroke_m`.
fn axis_of_label(label: &str) -> Axis {
    match label.split_once(", ") {
        Some((title, "s")) => Axis::new(title, Quantity::Time),
        Some((title, "m")) => Axis::new(title, Quantity::Length),
        Some((title, "N")) => Axis::new(title, Quantity::Force),
        _ => Axis::new(&channel_title(label), quantity_of_channel(label)),
    }
}

/// `mlg.strut_force_n` → `mlg strut force`.
fn channel_title(name: &str) -> String {
    let base = ["_m_s2", "_n", "_m", "_s"]
        .iter()
        .find_map(|s| name.strip_suffix(s))
        .unwrap_or(name);
    base.replace(['.', '_'], " ")
}

/// Line charts stacked in one SVG, one panel above the other.
pub fn panels_svg(panels: &[Panel]) -> Result<String, String> {
    let panels = panels
        .iter()
        .map(|(title, xl, yl, curves)| chart::Panel {
            title: title.clone(),
            x: axis_of_label(xl),
            y: axis_of_label(yl),
            curves: curves
                .iter()
                .map(|(n, x, y)| Curve::new(n, x.clone(), y.clone()))
                .collect(),
            legend: true,
        })
        .collect();
    Ok(chart::render(&Figure {
        title: "Calibration: measured and fitted".into(),
        panels,
        keys: Vec::new(),
        notes: Vec::new(),
        plot_size: (760.0, 330.0),
    }))
}

/// The four plots: (file name, SVG).
pub fn plots(r: &SimResult) -> Result<Vec<(String, String)>, String> {
    let t = &r.time_s;
    let per_gear = |f: &dyn Fn(&GearSeries) -> &[f64]| -> Vec<Curve> {
        r.gears
            .iter()
            .zip(&r.gear_series)
            .map(|(g, s)| Curve::new(&g.name, t.clone(), f(s).to_vec()))
            .collect()
    };
    let time = || Axis::new("time", Quantity::Time);
    let stroke = || Axis::new("stroke", Quantity::Length);
    let force = || Axis::new("strut force", Quantity::Force);
    let fs: Vec<Curve> = r
        .gears
        .iter()
        .zip(&r.gear_series)
        .map(|(g, s)| Curve::new(&g.name, s.stroke_m.clone(), s.strut_force_n.clone()))
        .collect();
    let acc: Vec<Curve> = r
        .stations
        .iter()
        .map(|(n, a)| Curve::new(n, t.clone(), a[2].clone()))
        .collect();
    let accel = Axis::new("vertical acceleration", Quantity::Acceleration);
    let plots = [
        (
            "stroke.svg",
            figure(
                "Strut stroke",
                time(),
                stroke(),
                per_gear(&|s| &s.stroke_m),
                PLOT,
            ),
        ),
        (
            "force.svg",
            figure(
                "Strut force",
                time(),
                force(),
                per_gear(&|s| &s.strut_force_n),
                PLOT,
            ),
        ),
        (
            "force_stroke.svg",
            figure("Force–stroke", stroke(), force(), fs, PLOT),
        ),
        (
            "accelerations.svg",
            figure(
                "Station vertical accelerations (gravity removed)",
                time(),
                accel,
                acc,
                PLOT,
            ),
        ),
    ];
    Ok(plots
        .into_iter()
        .map(|(name, fig)| (name.to_string(), chart::render(&fig)))
        .collect())
}
