//! Seat acceleration (g) → peak, rise time and average onset jerk J = a_peak / t_R.
//!
//! The thesis (Eq. 2.24) takes t_R "by the method of MIL-DTL-9479E", whose
//! text is not public. lgnc's choice (reference note §3), the usual impact-
//! pulse convention: t₁₀ is the last upward crossing of 0.1·a_peak before the
//! peak, t₉₀ the first upward crossing of 0.9·a_peak after t₁₀ (both
//! interpolated linearly between samples), t_R = (t₉₀ − t₁₀)/0.8, the time a
//! straight line through those points takes from 0 to a_peak. The other
//! conventions are behind [`JerkMethod`].

use super::MetricsError;

/// How the rise time t_R is measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum JerkMethod {
    /// t_R = (t₉₀ − t₁₀)/0.8 (lgnc's default).
    #[default]
    Slope1090,
    /// t_R = t₉₀ − t₁₀.
    Plain1090,
    /// t_R = t_peak − t₁₀.
    PeakFromTen,
    /// t_R = t_peak − 0 (sample 0 is touchdown).
    PeakFromTouchdown,
}

/// The timing of the acceleration onset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Onset {
    /// The largest seat acceleration, g.
    pub peak_g: f64,
    /// Time of the first sample at the peak, s.
    pub t_peak_s: f64,
    /// Last upward crossing of 10 % of the peak before it, s.
    pub t10_s: f64,
    /// First upward crossing of 90 % of the peak after t₁₀, s.
    pub t90_s: f64,
    /// Rise time of the chosen method, s.
    pub rise_time_s: f64,
    /// a_peak / t_R, g/s.
    pub jerk_g_per_s: f64,
}

/// Time of the upward crossing of `level` between samples i−1 and i.
fn crossing(a: &[f64], i: usize, level: f64, fs_hz: f64) -> f64 {
    let (p, q) = (a[i - 1], a[i]);
    ((i - 1) as f64 + (level - p) / (q - p)) / fs_hz
}

/// The onset of `a_g` (finite samples, g, sample 0 at touchdown); `None` when it never rises above 0.
pub fn onset(a_g: &[f64], fs_hz: f64, method: JerkMethod) -> Result<Option<Onset>, MetricsError> {
    let Some((i_peak, peak)) = a_g.iter().copied().enumerate().fold(
        None,
        |best: Option<(usize, f64)>, (i, v)| match best {
            Some((_, b)) if b >= v => best,
            _ => Some((i, v)),
        },
    ) else {
        return Ok(None);
    };
    if peak <= 0.0 {
        return Ok(None);
    }
    let (lo, hi) = (0.1 * peak, 0.9 * peak);
    let up = |i: usize, level: f64| a_g[i - 1] < level && a_g[i] >= level;
    let Some(i10) = (1..=i_peak).rev().find(|&i| up(i, lo)) else {
        return Err(MetricsError::OnsetBeforeRecord { threshold_g: lo });
    };
    // a[i10 − 1] < lo < hi ≤ a[i_peak], so an upward crossing of hi lies in i10..=i_peak.
    let Some(i90) = (i10..=i_peak).find(|&i| up(i, hi)) else {
        unreachable!("the 90 % level is crossed between the 10 % crossing and the peak")
    };
    let (t10, t90) = (crossing(a_g, i10, lo, fs_hz), crossing(a_g, i90, hi, fs_hz));
    let t_peak = i_peak as f64 / fs_hz;
    let rise = match method {
        JerkMethod::Slope1090 => (t90 - t10) / 0.8,
        JerkMethod::Plain1090 => t90 - t10,
        JerkMethod::PeakFromTen => t_peak - t10,
        JerkMethod::PeakFromTouchdown => t_peak,
    };
    // t10 < t90 ≤ t_peak strictly after sample 0, so every rise time is positive.
    Ok(Some(Onset {
        peak_g: peak,
        t_peak_s: t_peak,
        t10_s: t10,
        t90_s: t90,
        rise_time_s: rise,
        jerk_g_per_s: peak / rise,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_record_that_never_rises_has_no_onset() {
        assert_eq!(onset(&[], 1000.0, JerkMethod::default()), Ok(None));
        assert_eq!(
            onset(&[0.0, -1.0, -0.5], 1000.0, JerkMethod::default()),
            Ok(None)
        );
    }

    #[test]
    fn a_record_starting_high_is_an_error() {
        assert!(matches!(
            onset(&[1.0, 2.0, 1.0], 1000.0, JerkMethod::default()),
            Err(MetricsError::OnsetBeforeRecord { .. })
        ));
    }

    #[test]
    fn last_crossing_before_the_peak_is_used() {
        // A precursor bump crosses 10 % and falls back; the main rise starts later.
        let a = [0.0, 2.0, 0.0, 0.0, 5.0, 10.0, 0.0];
        let o = onset(&a, 1.0, JerkMethod::Plain1090)
            .expect("valid")
            .expect("rises");
        assert!((o.t10_s - 3.2).abs() < 1e-12 && (o.t90_s - 4.8).abs() < 1e-12);
    }
}
