//! A [`SimResult`] → `timeseries.csv`, `metrics.json` and SVG plots, written
//! atomically: every file is rendered in memory first, then written to a
//! temporary name in the directory and renamed, so an error leaves no
//! half-written file.

use std::path::Path;

use plotters::prelude::*;
use serde_json::{json, Value};

use super::SimResult;
use crate::metrics::{
    cost_eq_3_36, mean_over_stations, station_metrics, ComfortOptions, MetricsError, PsdWindow,
    StationMetrics, StationSeries,
};

/// Acceleration of gravity used to express accelerations in g.
const G0: f64 = 9.80665;

/// The comfort options for a record: the library's defaults with the PSD
/// force window fitted to the record (its length plus its 10 % taper fill
/// the simulated time), so the window is the same for every design of a
/// study, as the density comparison needs.
pub fn comfort_options(duration_s: f64) -> ComfortOptions {
    let mut o = ComfortOptions::default();
    if let PsdWindow::Force {
        length_s,
        taper_fraction,
    } = o.psd.window
    {
        let fit = duration_s / (1.0 + taper_fraction) * (1.0 - 1e-9);
        o.psd.window = PsdWindow::Force {
            length_s: length_s.min(fit),
            taper_fraction,
        };
    }
    o
}

/// The comfort metrics of every station and their mean (Section 3.10.1).
pub fn comfort(r: &SimResult) -> Result<(Vec<StationMetrics>, StationMetrics), MetricsError> {
    let (dt, duration) = match r.time_s.as_slice() {
        [t0, t1, .., tn] => (t1 - t0, tn - t0),
        _ => (f64::NAN, 0.0),
    };
    let fs_hz = 1.0 / dt;
    let o = comfort_options(duration);
    let per: Vec<StationMetrics> = r
        .stations
        .iter()
        .map(|(_, a)| {
            let s = StationSeries {
                fs_hz,
                accel_m_s2: [&a[0], &a[1], &a[2]],
            };
            station_metrics(&s, &o)
        })
        .collect::<Result<_, _>>()?;
    if per.is_empty() {
        return Err(MetricsError::TooShort {
            samples: 0,
            min: 1,
            why: "no station to take comfort metrics at",
        });
    }
    let mean = mean_over_stations(&per);
    Ok((per, mean))
}

/// The metrics object (`--format json`, `metrics.json`): strut and energy
/// results, the comfort metrics per station and their means, and the cost
/// of Eq. 3.36. When the comfort metrics cannot be computed (e.g. a record
/// too short for the filters), they are null and `comfort_error` says why.
pub fn metrics_json(r: &SimResult, case: &str) -> Value {
    let per_gear: serde_json::Map<String, Value> = r
        .gears
        .iter()
        .map(|g| (g.name.clone(), json!(g.peak_force_n)))
        .collect();
    let (per, mean, comfort_error) = match comfort(r) {
        Ok((per, mean)) => (Some(per), Some(mean), None),
        Err(e) => (None, None, Some(e.to_string())),
    };
    let field = |f: fn(&StationMetrics) -> f64| mean.as_ref().map_or(Value::Null, |m| json!(f(m)));
    let stations: Vec<Value> = r
        .stations
        .iter()
        .enumerate()
        .map(|(i, (name, a))| {
            let peak_z = a[2].iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let m = per.as_ref().map(|p| p[i]);
            let f = |g: fn(&StationMetrics) -> f64| m.as_ref().map_or(Value::Null, |m| json!(g(m)));
            json!({
                "name": name,
                "peak_vertical_accel_g": peak_z / G0,
                "dri": f(|m| m.dri),
                "peak_seat_accel_g": f(|m| m.peak_seat_accel_g),
                "peak_lumbar_accel_g": f(|m| m.peak_lumbar_accel_g),
                "bl_psd_g2_per_hz": f(|m| m.bl_psd_g2_per_hz),
                "avg_jerk_g_per_s": f(|m| m.avg_jerk_g_per_s),
            })
        })
        .collect();
    let cost = mean.as_ref().map_or(Value::Null, |m| {
        json!(cost_eq_3_36(r.peak_force_n, m.dri, r.stroke_efficiency))
    });
    json!({
        "case": case,
        "peak_force": r.peak_force_n,
        "peak_force_per_gear": per_gear,
        "energy": r.energy,
        "max_stroke": r.max_stroke_m,
        "stroke_efficiency": r.stroke_efficiency,
        "peak_strain_energy": r.energy.peak_strain_energy_j,
        "dri": field(|m| m.dri),
        "peak_seat_accel_g": field(|m| m.peak_seat_accel_g),
        "peak_lumbar_accel_g": field(|m| m.peak_lumbar_accel_g),
        "bl_psd_g2_per_hz": field(|m| m.bl_psd_g2_per_hz),
        "avg_jerk_g_per_s": field(|m| m.avg_jerk_g_per_s),
        "cost": cost,
        "comfort_error": comfort_error,
        "stations": stations,
        "gears": r.gears,
        "integrator": r.info,
        "warnings": r.warnings,
    })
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
    let per_gear = |f: &dyn Fn(&super::result::GearSeries) -> &[f64]| -> Vec<Curve<'_>> {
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

/// Writes files into `dir` (created if needed), each via a temporary name.
pub fn write_all(dir: &Path, files: &[(String, String)]) -> std::io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let mut temps = Vec::new();
    for (name, text) in files {
        let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
        if let Err(e) = std::fs::write(&tmp, text) {
            for t in &temps {
                let _ = std::fs::remove_file(t);
            }
            let _ = std::fs::remove_file(&tmp);
            return Err(e);
        }
        temps.push(tmp);
    }
    for ((name, _), tmp) in files.iter().zip(&temps) {
        std::fs::rename(tmp, dir.join(name))?;
    }
    Ok(())
}
