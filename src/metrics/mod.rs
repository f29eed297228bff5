//! Simulated time series → comfort and strut metrics (thesis §2.2.2, §3.10).
//!
//! Input: per fuselage station, uniformly sampled seat accelerations in
//! aircraft axes (m/s², gravity removed, z up, sample 0 at the first tyre's
//! touchdown); per gear, stroke and force histories. Output: DRI, peak seat
//! and ISO 2631-5 lumbar accelerations, band-limited PSD, average onset jerk
//! per station, their mean over stations (§3.10.1), stroke efficiency
//! (Eq. 3.35) and the cost of Eq. 3.36. Every result is finite: a record the
//! metrics cannot be computed from is a [`MetricsError`]. `docs/metrics.md`
//! gives each formula, its source, and which choices are lgnc's.

pub mod dri;
mod error;
pub mod iso2631;
pub mod jerk;
pub mod participation;
pub mod psd;
pub mod strut;

pub use error::MetricsError;
pub use jerk::JerkMethod;
pub use psd::{PsdOptions, PsdWindow};
pub use strut::{cost_eq_3_36, stroke_efficiency, try_stroke_efficiency, MLM_KG};

/// Standard gravity, the unit g of every metric reported in g, m/s².
pub const G_M_S2: f64 = 9.80665;

/// The seat accelerations of one fuselage station.
#[derive(Debug, Clone, Copy)]
pub struct StationSeries<'a> {
    /// Uniform sample rate, Hz (the simulator writes ≥ 1000 Hz).
    pub fs_hz: f64,
    /// x, y, z seat accelerations, m/s², gravity removed, aircraft axes (x aft, y right, z up).
    pub accel_m_s2: [&'a [f64]; 3],
}

/// Options of the ISO 2631-5 pre-processing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IsoOptions {
    /// Cut-off of the forward–backward 2nd-order Butterworth before resampling, Hz; `None` skips it.
    pub anti_alias_cutoff_hz: Option<f64>,
}

impl Default for IsoOptions {
    /// The thesis's 80 Hz.
    fn default() -> Self {
        IsoOptions {
            anti_alias_cutoff_hz: Some(iso2631::ANTI_ALIAS_CUTOFF_HZ),
        }
    }
}

/// The settable parts of the comfort metrics; `Default` is the thesis where it says, lgnc's choice elsewhere.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ComfortOptions {
    /// Band-limited PSD band, transform length and window.
    pub psd: PsdOptions,
    /// Rise-time convention of the average onset jerk.
    pub jerk: JerkMethod,
    /// ISO 2631-5 pre-processing.
    pub iso: IsoOptions,
}

/// The comfort metrics of one station (all from the vertical channel).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct StationMetrics {
    /// Dynamic Response Index (compression), Eq. 2.9.
    pub dri: f64,
    /// Largest upward seat acceleration, g.
    pub peak_seat_accel_g: f64,
    /// Largest ISO 2631-5 vertical lumbar acceleration, g.
    pub peak_lumbar_accel_g: f64,
    /// Mean one-sided PSD of the seat acceleration over the band, g²/Hz.
    pub bl_psd_g2_per_hz: f64,
    /// Peak seat acceleration over rise time, g/s (0 when it never rises above 0).
    pub avg_jerk_g_per_s: f64,
}

const AXES: [&str; 3] = ["x", "y", "z"];

/// Checks the sample rate, the channel lengths and that every sample is finite.
fn validate(s: &StationSeries) -> Result<(), MetricsError> {
    if !(s.fs_hz.is_finite() && s.fs_hz > 0.0) {
        return Err(MetricsError::BadSampleRate { fs_hz: s.fs_hz });
    }
    let lengths: Vec<usize> = s.accel_m_s2.iter().map(|c| c.len()).collect();
    if lengths.iter().any(|&n| n != lengths[0]) {
        return Err(MetricsError::LengthMismatch {
            what: "x, y and z acceleration",
            lengths,
        });
    }
    all_finite(AXES.into_iter().zip(s.accel_m_s2))
}

/// The first non-finite sample of any named channel, as an error.
pub(crate) fn all_finite<'a>(
    channels: impl IntoIterator<Item = (&'static str, &'a [f64])>,
) -> Result<(), MetricsError> {
    for (channel, c) in channels {
        if let Some((index, &value)) = c.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(MetricsError::NonFinite {
                channel,
                index,
                value,
            });
        }
    }
    Ok(())
}

/// The comfort metrics of one station.
pub fn station_metrics(
    s: &StationSeries,
    o: &ComfortOptions,
) -> Result<StationMetrics, MetricsError> {
    validate(s)?;
    let z = s.accel_m_s2[2];
    let min = iso2631::FILTFILT_PAD + 1;
    if z.len() < min {
        return Err(MetricsError::TooShort {
            samples: z.len(),
            min,
            why: "forward-backward anti-alias filter padding",
        });
    }
    let fs = s.fs_hz;
    let z_g: Vec<f64> = z.iter().map(|v| v / G_M_S2).collect();
    let a160 = iso2631::preprocess(z, fs, o.iso.anti_alias_cutoff_hz)?;
    let lumbar = iso2631::lumbar_z(&a160);
    let peak = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let jerk = jerk::onset(&z_g, fs, o.jerk)?.map_or(0.0, |on| on.jerk_g_per_s);
    Ok(StationMetrics {
        dri: dri::dri(z, fs).compression,
        peak_seat_accel_g: peak(&z_g),
        peak_lumbar_accel_g: peak(&lumbar) / G_M_S2,
        bl_psd_g2_per_hz: psd::band_limited(&z_g, fs, &o.psd)?,
        avg_jerk_g_per_s: jerk,
    })
}

/// The arithmetic mean of each metric over the stations (thesis §3.10.1).
///
/// # Panics
/// If `v` is empty: a study always has stations.
#[track_caller]
pub fn mean_over_stations(v: &[StationMetrics]) -> StationMetrics {
    assert!(
        !v.is_empty(),
        "mean_over_stations needs at least one station"
    );
    let n = v.len() as f64;
    let mean = |f: fn(&StationMetrics) -> f64| v.iter().map(f).sum::<f64>() / n;
    StationMetrics {
        dri: mean(|m| m.dri),
        peak_seat_accel_g: mean(|m| m.peak_seat_accel_g),
        peak_lumbar_accel_g: mean(|m| m.peak_lumbar_accel_g),
        bl_psd_g2_per_hz: mean(|m| m.bl_psd_g2_per_hz),
        avg_jerk_g_per_s: mean(|m| m.avg_jerk_g_per_s),
    }
}
