//! A landing's files: a [`SimResult`] → `metrics.json` (its [`Summary`]),
//! `timeseries.csv` and the four SVG plots of `sim -o DIR` (stroke, strut
//! force, force–stroke, station accelerations), and stacked panels of named
//! curves for other commands (calibration overlays). Pure: every file is
//! rendered into a string; [`crate::render::write`] puts it on disk.

use plotters::prelude::*;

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

type Curve<'a> = (String, &'a [f64], &'a [f64]);

/// One line chart as SVG.
fn chart(
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[Curve<'_>],
) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1000, 640)).into_drawing_area();
        draw(&root, title, x_label, y_label, curves)
            .map_err(|e| format!("plotting failed: {e}"))?;
        root.present()
            .map_err(|e| format!("plotting failed: {e}"))?;
    }
    Ok(svg)
}

/// One panel of [`panels_svg`]: title, axis labels, (name, x, y) curves.
pub type Panel = (String, String, String, Vec<(String, Vec<f64>, Vec<f64>)>);

/// Line charts stacked in one SVG, one panel above the other.
pub fn panels_svg(panels: &[Panel]) -> Result<String, String> {
    let mut svg = String::new();
    {
        let h = 480 * panels.len().max(1) as u32;
        let root = SVGBackend::with_string(&mut svg, (1000, h)).into_drawing_area();
        let areas = root.split_evenly((panels.len().max(1), 1));
        for ((title, xl, yl, curves), area) in panels.iter().zip(&areas) {
            let c: Vec<Curve<'_>> = curves
                .iter()
                .map(|(n, x, y)| (n.clone(), &x[..], &y[..]))
                .collect();
            draw(area, title, xl, yl, &c).map_err(|e| format!("plotting failed: {e}"))?;
        }
        root.present()
            .map_err(|e| format!("plotting failed: {e}"))?;
    }
    Ok(svg)
}

fn range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = 0.05 * (hi - lo).max(1e-12);
    (lo - pad, hi + pad)
}

fn draw(
    root: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    title: &str,
    x_label: &str,
    y_label: &str,
    curves: &[Curve<'_>],
) -> Result<(), Box<dyn std::error::Error>> {
    root.fill(&WHITE)?;
    let xr = range(curves.iter().flat_map(|c| c.1.iter().copied()));
    let yr = range(curves.iter().flat_map(|c| c.2.iter().copied()));
    let mut ch = ChartBuilder::on(root)
        .caption(title, ("sans-serif", 24))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(90)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
    ch.configure_mesh()
        .x_desc(x_label)
        .y_desc(y_label)
        .label_style(("sans-serif", 16))
        .axis_desc_style(("sans-serif", 18))
        .draw()?;
    for (i, (name, x, y)) in curves.iter().enumerate() {
        let colour = Palette99::pick(i).to_rgba();
        ch.draw_series(LineSeries::new(
            x.iter().zip(y.iter()).map(|(a, b)| (*a, *b)),
            colour.stroke_width(2),
        ))?
        .label(name.clone())
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2)));
    }
    ch.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font(("sans-serif", 16))
        .draw()?;
    Ok(())
}

/// The four plots: (file name, SVG).
pub fn plots(r: &SimResult) -> Result<Vec<(String, String)>, String> {
    let t = &r.time_s[..];
    let per_gear = |f: &dyn Fn(&GearSeries) -> &[f64]| -> Vec<Curve<'_>> {
        r.gears
            .iter()
            .zip(&r.gear_series)
            .map(|(g, s)| (g.name.clone(), t, f(s)))
            .collect()
    };
    let stroke = per_gear(&|s| &s.stroke_m);
    let force = per_gear(&|s| &s.strut_force_n);
    let fs: Vec<Curve<'_>> = r
        .gears
        .iter()
        .zip(&r.gear_series)
        .map(|(g, s)| (g.name.clone(), &s.stroke_m[..], &s.strut_force_n[..]))
        .collect();
    let acc: Vec<Curve<'_>> = r
        .stations
        .iter()
        .map(|(n, a)| (n.clone(), t, &a[2][..]))
        .collect();
    Ok(vec![
        (
            "stroke.svg".into(),
            chart("Strut stroke", "time, s", "stroke, m", &stroke)?,
        ),
        (
            "force.svg".into(),
            chart("Strut force", "time, s", "force, N", &force)?,
        ),
        (
            "force_stroke.svg".into(),
            chart("Force–stroke", "stroke, m", "force, N", &fs)?,
        ),
        (
            "accelerations.svg".into(),
            chart(
                "Station vertical accelerations (gravity removed)",
                "time, s",
                "acceleration, m/s²",
                &acc,
            )?,
        ),
    ])
}
