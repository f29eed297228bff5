//! A landing's line charts: a [`SimResult`] → the four SVG plots of
//! `sim -o DIR` (stroke in mm, strut force in kN, force–stroke, station
//! accelerations in g), and stacked panels of named curves for other
//! commands (calibration overlays). Pure: every chart is rendered into a
//! string by [`super::chart`], whose invariants (legend beside the plots,
//! engineering units, distinguishable curves) hold for each.

use super::axis::{quantity_of_channel, Quantity};
use super::chart::{self, Axis, Curve, Figure};
use crate::sim::result::GearSeries;
use crate::sim::SimResult;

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
