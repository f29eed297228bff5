//! A seat acceleration and its parts (the rigid body, each mode) → what
//! each part carries of the peak, of the DRI and of the signal's energy.
//!
//! Input: the vertical acceleration a(t) (m/s², uniformly sampled) and
//! parts aₖ(t) with Σₖ aₖ = a at every sample (the caller passes what its
//! modes do not explain as one more part). Every share is linear in the
//! part, so the shares add up to the whole:
//! - at the peak: aₖ(t*) at the sample t* of the largest a (Σ = a(t*));
//! - of the DRI: ω_n² δₖ(t_d)/g, δₖ the spine model's response to aₖ alone
//!   and t_d the sample of the largest δ (the spine is linear: Σ δₖ = δ);
//! - of the energy: ∫aₖ a dt / ∫a² dt (Σ = 1; a part that cancels
//!   another has a negative share).
//!
//! Invariant: every number is finite; the sums hold to rounding. The DRI
//! here is the sampled maximum of δ, which [`super::dri::dri`] refines
//! inside the step: the two differ by the sampling (below 0.1 % at 1 kHz).

use super::dri::{spinal_compression_m, OMEGA_N_RAD_S};
use super::{MetricsError, G_M_S2};

/// What one part of the acceleration carries.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Share {
    /// Its value at the sample of the peak acceleration (m/s²).
    pub at_peak_m_s2: f64,
    /// Its largest magnitude over the record (m/s²).
    pub largest_m_s2: f64,
    /// Its part of the DRI (ω_n² δₖ(t_d)/g).
    pub dri: f64,
    /// ∫aₖ a dt / ∫a² dt.
    pub energy_share: f64,
}

/// The whole signal and each part's [`Share`].
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Participation {
    /// The largest acceleration (m/s²) and its time (s).
    pub peak_m_s2: f64,
    pub peak_time_s: f64,
    /// The sampled DRI and the time of the largest spinal compression (s).
    pub dri: f64,
    pub dri_time_s: f64,
    /// One per part, in the order given.
    pub parts: Vec<Share>,
}

/// Splits the peak, the DRI and the energy of `total` over `parts`.
pub fn participation(
    total: &[f64],
    parts: &[Vec<f64>],
    fs_hz: f64,
) -> Result<Participation, MetricsError> {
    check(total, parts, fs_hz)?;
    let peak_at = argmax(total);
    let delta = spinal_compression_m(total, fs_hz);
    let dri_at = argmax(&delta);
    let scale = OMEGA_N_RAD_S * OMEGA_N_RAD_S / G_M_S2;
    let energy = dot(total, total);
    let parts = parts
        .iter()
        .map(|p| Share {
            at_peak_m_s2: p[peak_at],
            largest_m_s2: p.iter().fold(0.0, |m: f64, v| m.max(v.abs())),
            dri: scale * spinal_compression_m(p, fs_hz)[dri_at],
            energy_share: if energy > 0.0 {
                dot(p, total) / energy
            } else {
                0.0
            },
        })
        .collect();
    Ok(Participation {
        peak_m_s2: total[peak_at],
        peak_time_s: peak_at as f64 / fs_hz,
        dri: scale * delta[dri_at],
        dri_time_s: dri_at as f64 / fs_hz,
        parts,
    })
}

fn check(total: &[f64], parts: &[Vec<f64>], fs_hz: f64) -> Result<(), MetricsError> {
    if !(fs_hz.is_finite() && fs_hz > 0.0) {
        return Err(MetricsError::BadSampleRate { fs_hz });
    }
    if total.is_empty() {
        return Err(MetricsError::TooShort {
            samples: 0,
            min: 1,
            why: "a peak needs a sample",
        });
    }
    if parts.iter().any(|p| p.len() != total.len()) {
        return Err(MetricsError::LengthMismatch {
            what: "total and part",
            lengths: std::iter::once(total.len())
                .chain(parts.iter().map(Vec::len))
                .collect(),
        });
    }
    super::all_finite(
        std::iter::once(("total", total)).chain(parts.iter().map(|p| ("part", &p[..]))),
    )
}

/// The first index of the largest value.
fn argmax(v: &[f64]) -> usize {
    v.iter()
        .enumerate()
        .fold(
            (0, f64::NEG_INFINITY),
            |(i, m), (j, &x)| {
                if x > m {
                    (j, x)
                } else {
                    (i, m)
                }
            },
        )
        .0
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2 Hz and a 20 Hz half-sine-like part: the shares add up to the
    /// whole, and the slow part carries the DRI (the spine's 8.4 Hz
    /// resonance passes 2 Hz at about unit gain and attenuates 20 Hz).
    #[test]
    fn shares_add_up_to_the_whole() {
        let fs = 1000.0;
        let t: Vec<f64> = (0..700).map(|i| i as f64 / fs).collect();
        let slow: Vec<f64> = t
            .iter()
            .map(|t| 9.0 * (std::f64::consts::TAU * 2.0 * t).sin())
            .collect();
        let fast: Vec<f64> = t
            .iter()
            .map(|t| 3.0 * (std::f64::consts::TAU * 20.0 * t).sin())
            .collect();
        let total: Vec<f64> = slow.iter().zip(&fast).map(|(a, b)| a + b).collect();
        let p = participation(&total, &[slow, fast], fs).expect("finite");
        let sum = |f: fn(&Share) -> f64| p.parts.iter().map(f).sum::<f64>();
        assert!((sum(|s| s.at_peak_m_s2) - p.peak_m_s2).abs() < 1e-12);
        assert!((sum(|s| s.dri) - p.dri).abs() < 1e-12 * p.dri);
        assert!((sum(|s| s.energy_share) - 1.0).abs() < 1e-12);
        assert!(p.parts[0].dri > 5.0 * p.parts[1].dri.abs(), "{p:?}");
        // The sampled DRI is the DRI to the sampling.
        let exact = crate::metrics::dri::dri(&total, fs).compression;
        assert!(
            (p.dri - exact).abs() < 1e-3 * exact,
            "{} against {exact}",
            p.dri
        );
    }

    #[test]
    fn bad_records_are_errors() {
        assert!(participation(&[], &[], 1000.0).is_err());
        assert!(participation(&[1.0, 2.0], &[vec![1.0]], 1000.0).is_err());
        assert!(participation(&[1.0, f64::NAN], &[], 1000.0).is_err());
        assert!(participation(&[1.0], &[], 0.0).is_err());
    }
}
