//! The airframe's frequency responses ([`Frf`], Figure 4.3) → CSV (m/s²)
//! and a linear SVG plot in g ([`super::chart`]), one curve per station and
//! its rigid level. Invariant: the CSV has one row per frequency and two
//! columns per station; the plot's invariants are the chart's.

use std::fmt::Write;

use super::axis::{Quantity, G0};
use super::chart::{self, Axis, Curve};
use crate::airframe::frf::Frf;

/// CSV: frequency, then each station's magnitude and rigid level.
pub fn frf_csv(frf: &Frf) -> String {
    let mut s = String::from("frequency_hz");
    for n in &frf.stations {
        let _ = write!(s, ",{n}_m_s2,{n}_rigid_m_s2");
    }
    s.push('\n');
    for (k, f) in frf.freq_hz.iter().enumerate() {
        let _ = write!(s, "{f}");
        for (i, _) in frf.stations.iter().enumerate() {
            let _ = write!(s, ",{},{}", frf.magnitude[i][k], frf.rigid[i]);
        }
        s.push('\n');
    }
    s
}

/// A linear plot: one curve per station in g, each followed by its rigid
/// level as a straight line in the next style.
pub fn frf_svg(frf: &Frf, title: &str) -> String {
    let amax = frf
        .magnitude
        .iter()
        .flatten()
        .chain(frf.rigid.iter())
        .map(|v| v.abs())
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max)
        .max(1e-9)
        * 1.05;
    let (f0, f1) = (
        frf.freq_hz.first().copied().unwrap_or(0.0).min(0.0),
        frf.freq_hz.last().copied().unwrap_or(1.0),
    );
    let curves = station_curves(frf, f0, f1);
    let mut x = Axis::new("frequency", Quantity::Frequency);
    x.range = Some((f0, f1));
    let mut y = Axis::new("vertical acceleration", Quantity::Acceleration);
    y.range = Some((0.0, amax));
    chart::one_panel(title, x, y, curves)
}

/// Each station's FRF magnitude and its rigid level (a flat line from `f0`
/// to `f1`, labelled with its value in g).
pub(super) fn station_curves(frf: &Frf, f0: f64, f1: f64) -> Vec<Curve> {
    let mut curves = Vec::new();
    for (i, name) in frf.stations.iter().enumerate() {
        curves.push(Curve::new(
            name,
            frf.freq_hz.clone(),
            frf.magnitude[i].clone(),
        ));
        let rigid = frf.rigid[i].abs();
        curves.push(Curve::new(
            &format!("{name} rigid, {:.3} g", rigid / G0),
            vec![f0, f1],
            vec![rigid, rigid],
        ));
    }
    curves
}
