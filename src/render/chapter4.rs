//! Figures 4.1–4.3 of the thesis recomputed by `lgnc report`: time histories
//! of one quantity at several flexibility levels (4.1 the MLG force, 4.2 the
//! cockpit acceleration) and the FRF magnitude of Figure 4.3 on log–log
//! axes (1–100 Hz in the thesis) with each station's rigid level. Pure:
//! named curves in SI values → an SVG string drawn by [`super::chart`],
//! whose invariants (legend beside the plots, engineering units,
//! distinguishable curves) hold for each.

use super::axis::Quantity;
use super::chart::{self, Axis, Curve};
use crate::airframe::frf::Frf;

/// One named time history: (name, time in s, values in SI).
pub type Series = (String, Vec<f64>, Vec<f64>);

/// Time histories of one quantity (`y_title`, in `quantity`'s units), one
/// curve per series, in the order given.
pub fn time_histories_svg(
    title: &str,
    y_title: &str,
    quantity: Quantity,
    series: &[Series],
) -> String {
    let curves = series
        .iter()
        .map(|(n, t, v)| Curve::new(n, t.clone(), v.clone()))
        .collect();
    chart::one_panel(
        title,
        Axis::new("time", Quantity::Time),
        Axis::new(y_title, quantity),
        curves,
    )
}

/// Figure 4.3: each station's FRF magnitude on log–log axes from the
/// lowest positive frequency of `frf`, each followed by its rigid level.
pub fn frf_log_svg(frf: &Frf, title: &str) -> String {
    let positive = |v: &f64| v.is_finite() && *v > 0.0;
    let f0 = frf
        .freq_hz
        .iter()
        .copied()
        .filter(positive)
        .fold(f64::INFINITY, f64::min);
    let f1 = frf
        .freq_hz
        .iter()
        .copied()
        .filter(positive)
        .fold(0.0, f64::max);
    let (amin, amax) = frf
        .magnitude
        .iter()
        .flatten()
        .chain(frf.rigid.iter())
        .map(|v| v.abs())
        .filter(positive)
        .fold((f64::INFINITY, 0.0f64), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    let curves = super::frf::station_curves(frf, f0, f1);
    let mut x = Axis::new("frequency", Quantity::Frequency);
    x.log = true;
    x.range = Some((f0, f1));
    let mut y = Axis::new("vertical acceleration", Quantity::Acceleration);
    y.log = true;
    // Antiresonances dip by decades; three decades below the peak show
    // the resonances and the rigid levels, as the thesis's plot does.
    if amin.is_finite() && amax > 0.0 {
        y.range = Some((amin.max(amax * 1e-3), amax * 1.2));
    }
    chart::one_panel(title, x, y, curves)
}
