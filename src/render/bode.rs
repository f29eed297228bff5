//! A [`Bode`] → one SVG document ([`super::chart`]): magnitude in dB re
//! 1 N·s/m over phase in degrees on a shared logarithmic frequency axis in
//! Hz, a legend column on the right, poles (×) and zeros (○) marked on the
//! magnitude curves at their natural frequencies.
//!
//! Invariants: the chart's (legend beside the plots, each curve its own
//! colour, dash and width, wider first so coinciding curves stay visible);
//! the magnitude axis spans at most [`MAX_SPAN_DB`] below its top, deeper
//! notches clamped to its edge.

use super::axis::Quantity;
use super::chart::{self, Axis, Curve, Figure, MarkerKind, Panel};
use crate::bode::{interpolate, Bode, Root};

/// Plot area of the magnitude panel, pixels (the phase panel is shorter).
const PLOT: (f64, f64) = (860.0, 430.0);

/// Deepest part of a notch shown below the highest magnitude, dB.
pub const MAX_SPAN_DB: f64 = 100.0;

/// Renders the diagram as an SVG document; `title` heads it.
pub fn render_svg(bode: &Bode, title: &str) -> Result<String, String> {
    let f0 = *bode.frequency_hz.first().ok_or("no frequencies")?;
    let f1 = *bode.frequency_hz.last().ok_or("no frequencies")?;
    let (mag_range, phase_range) = ranges(bode);
    let freq = || Axis {
        log: true,
        range: Some((f0, f1)),
        ..Axis::new("frequency", Quantity::Frequency)
    };
    let mag_step = if mag_range.1 - mag_range.0 > 80.0 {
        20.0
    } else {
        10.0
    };
    let span = phase_range.1 - phase_range.0;
    let phase_step = if span > 800.0 {
        180.0
    } else if span > 400.0 {
        90.0
    } else {
        45.0
    };
    let magnitude = Panel {
        title: "Admittance magnitude, 20 log₁₀ |Q(j2πf)| / (1 N·s/m)".into(),
        x: freq(),
        y: Axis {
            range: Some(mag_range),
            step: Some(mag_step),
            ..Axis::new("magnitude", Quantity::AdmittanceDb)
        },
        curves: bode
            .series
            .iter()
            .map(|s| magnitude_curve(bode, s, (f0, f1)))
            .collect(),
        legend: true,
    };
    let phase = Panel {
        title: "Phase".into(),
        x: freq(),
        y: Axis {
            range: Some(phase_range),
            step: Some(phase_step),
            ..Axis::new("phase", Quantity::PhaseDeg)
        },
        curves: bode
            .series
            .iter()
            .map(|s| Curve::new(&s.name, bode.frequency_hz.clone(), s.phase_deg.clone()))
            .collect(),
        legend: false,
    };
    Ok(chart::render(&Figure {
        title: title.to_string(),
        panels: vec![magnitude, phase],
        keys: vec![
            (MarkerKind::Cross, "pole, |p|/2π".into()),
            (MarkerKind::Circle, "zero, |z|/2π".into()),
        ],
        notes: vec![
            "Markers sit at the natural frequency".into(),
            "on the magnitude curve; roots at".into(),
            "0 Hz or out of range are not marked.".into(),
        ],
        plot_size: PLOT,
    }))
}

/// One series' magnitude (−∞ dB drawn at the axis floor) with its poles
/// and zeros inside `[f0, f1]`.
fn magnitude_curve(bode: &Bode, s: &crate::bode::Series, (f0, f1): (f64, f64)) -> Curve {
    let y = s
        .magnitude_db
        .iter()
        .map(|m| if m.is_nan() { f64::NEG_INFINITY } else { *m })
        .collect();
    let mut c = Curve::new(&s.name, bode.frequency_hz.clone(), y);
    let at = |r: &Root| -> Option<(f64, f64)> {
        let f = r.frequency_hz;
        (f >= f0 && f <= f1)
            .then(|| interpolate(&bode.frequency_hz, &s.magnitude_db, f))
            .flatten()
            .map(|m| (f, m))
    };
    let marks = |roots: &[Root], k: MarkerKind| -> Vec<(f64, f64, MarkerKind)> {
        roots
            .iter()
            .filter_map(at)
            .map(|(f, m)| (f, m, k))
            .collect()
    };
    c.markers = marks(&s.poles, MarkerKind::Cross);
    c.markers.extend(marks(&s.zeros, MarkerKind::Circle));
    c
}

/// Axis ranges: (magnitude dB, phase deg).
fn ranges(bode: &Bode) -> ((f64, f64), (f64, f64)) {
    let finite = |v: &f64| v.is_finite();
    let mags = bode.series.iter().flat_map(|s| s.magnitude_db.iter());
    let (lo, hi) = mags
        .filter(|v| finite(v))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let mag = if lo.is_finite() {
        let top = (hi / 10.0).ceil() * 10.0;
        let bottom = ((lo / 10.0).floor() * 10.0).max(top - MAX_SPAN_DB);
        let (bottom, top) = if top - bottom < 20.0 {
            let mid = ((top + bottom) / 20.0).round() * 10.0;
            (mid - 10.0, mid + 10.0)
        } else {
            (bottom, top)
        };
        // A little room so that the end ticks are inside and labelled.
        let pad = 0.02 * (top - bottom);
        (bottom - pad, top + pad)
    } else {
        (-20.0, 20.0)
    };
    let phases = bode.series.iter().flat_map(|s| s.phase_deg.iter());
    let (lo, hi) = phases
        .filter(|v| finite(v))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let phase = if lo.is_finite() {
        // The slack keeps −90.000000001° from widening the range by 45°.
        let bottom = ((lo + 1e-6) / 45.0).floor() * 45.0;
        let top = ((hi - 1e-6) / 45.0).ceil() * 45.0;
        let (bottom, top) = if top - bottom < 90.0 {
            let mid = (top + bottom) / 2.0;
            (mid - 45.0, mid + 45.0)
        } else {
            (bottom, top)
        };
        (bottom - 10.0, top + 10.0)
    } else {
        (-90.0, 90.0)
    };
    (mag, phase)
}
