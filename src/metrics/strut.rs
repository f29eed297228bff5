//! Stroke and force histories → stroke efficiency (Eq. 3.35) and the cost of Eq. 3.36.

use super::MetricsError;

/// Maximum landing mass m_L of Eq. 3.36 (Table 3.1), kg.
pub const MLM_KG: f64 = 58_740.0;

/// η_s = ∫ F ds over the compression up to the maximum stroke / (s_max · F_max), Eq. 3.35.
///
/// The integral is the trapezoidal work along the samples from the first one
/// to the first sample at the largest stroke; stroke is measured from its first
/// value, and F_max is the largest force of the whole record. A record that
/// never compresses or never pushes has η_s = 0.
pub fn try_stroke_efficiency(stroke_m: &[f64], force_n: &[f64]) -> Result<f64, MetricsError> {
    if stroke_m.len() != force_n.len() {
        return Err(MetricsError::LengthMismatch {
            what: "stroke and force",
            lengths: vec![stroke_m.len(), force_n.len()],
        });
    }
    for (channel, v) in [("stroke", stroke_m), ("force", force_n)] {
        if let Some((index, &value)) = v.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(MetricsError::NonFinite {
                channel,
                index,
                value,
            });
        }
    }
    let Some(&s0) = stroke_m.first() else {
        return Ok(0.0);
    };
    let (i_max, s_max) = stroke_m
        .iter()
        .copied()
        .enumerate()
        .fold((0, s0), |b, (i, s)| if s > b.1 { (i, s) } else { b });
    let f_max = force_n.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let range = s_max - s0;
    if range <= 0.0 || f_max <= 0.0 {
        return Ok(0.0);
    }
    let work: f64 = (0..i_max)
        .map(|i| 0.5 * (force_n[i] + force_n[i + 1]) * (stroke_m[i + 1] - stroke_m[i]))
        .sum();
    Ok(work / (range * f_max))
}

/// Eq. 3.35 for simulator output, which is finite and of equal lengths by construction.
///
/// # Panics
/// If the lengths differ or a sample is not finite (see [`try_stroke_efficiency`]).
#[track_caller]
pub fn stroke_efficiency(stroke_m: &[f64], force_n: &[f64]) -> f64 {
    match try_stroke_efficiency(stroke_m, force_n) {
        Ok(v) => v,
        Err(e) => panic!("stroke_efficiency: {e}"),
    }
}

/// f = F_max / m_L + DRI − 2 η_s (Eq. 3.36), F_max in N and m_L = 58 740 kg as numbers.
pub fn cost_eq_3_36(peak_force_n: f64, dri: f64, stroke_efficiency: f64) -> f64 {
    peak_force_n / MLM_KG + dri - 2.0 * stroke_efficiency
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_strut_that_never_strokes_has_zero_efficiency() {
        assert_eq!(try_stroke_efficiency(&[], &[]), Ok(0.0));
        assert_eq!(try_stroke_efficiency(&[0.1, 0.1], &[5.0, 6.0]), Ok(0.0));
        assert_eq!(try_stroke_efficiency(&[0.0, 0.1], &[0.0, 0.0]), Ok(0.0));
    }

    #[test]
    fn bad_histories_are_errors() {
        assert!(matches!(
            try_stroke_efficiency(&[0.0], &[1.0, 2.0]),
            Err(MetricsError::LengthMismatch { .. })
        ));
        assert!(matches!(
            try_stroke_efficiency(&[0.0, f64::NAN], &[1.0, 2.0]),
            Err(MetricsError::NonFinite {
                channel: "stroke",
                index: 1,
                ..
            })
        ));
    }

    #[test]
    fn work_after_the_maximum_stroke_is_not_counted() {
        // Rectangle up to s_max = 1, then the strut extends at a higher force.
        let s = [0.0, 0.5, 1.0, 0.5];
        let f = [2.0, 2.0, 2.0, 4.0];
        assert!((stroke_efficiency(&s, &f) - 0.5).abs() < 1e-15);
    }
}
