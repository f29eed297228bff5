//! Stroke and force histories → stroke efficiency (Eq. 3.35) and the cost of Eq. 3.36.

use super::MetricsError;

/// Maximum landing mass m_L of Eq. 3.36 (Table 3.1), kg.
pub const MLM_KG: f64 = 58_740.0;

/// η_s = ∫ F ds over the compression up to the maximum stroke / (s_max · F_max), Eq. 3.35.
///
/// The integral is the trapezoidal work over each new stretch of stroke on
/// the way to the largest one: a sample adds F ds only for the part of its
/// stroke beyond the largest stroke so far, so a strut that vibrates before
/// (or instead of) its real compression does not count the damper's work of
/// every cycle, and η_s ≤ 1 whatever the history. For a compression that
/// only increases up to its maximum (the main gears' case), this is the
/// plain ∫ F ds. Stroke is measured from its first value, and F_max is the
/// largest force of the whole record. A record that never compresses or
/// never pushes has η_s = 0.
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
    let mut reached = s0;
    let mut work = 0.0;
    for i in 0..i_max {
        let (a, b) = (stroke_m[i], stroke_m[i + 1]);
        if b <= reached {
            continue;
        }
        // The force at the stroke `reached`, if the step starts below it.
        let lo = reached.max(a);
        let f_lo = if b > a {
            force_n[i] + (force_n[i + 1] - force_n[i]) * (lo - a) / (b - a)
        } else {
            force_n[i + 1]
        };
        work += 0.5 * (f_lo + force_n[i + 1]) * (b - lo);
        reached = b;
    }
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
    fn vibration_before_the_compression_counts_once() {
        // Monotone compression at constant force: η = 1.
        let s: Vec<f64> = (0..=10).map(|i| 0.01 * i as f64).collect();
        let f = vec![100.0; 11];
        assert!((try_stroke_efficiency(&s, &f).expect("valid") - 1.0).abs() < 1e-12);
        // 50 cycles over the first millimetre, pushing harder on the way in
        // (a damper) than out, then the same compression: still η = 1, where
        // the plain ∫ F ds would add every cycle's loop.
        let mut s2 = Vec::new();
        let mut f2 = Vec::new();
        for _ in 0..50 {
            s2.extend([0.0, 0.001]);
            f2.extend([100.0, 100.0]);
            s2.push(0.0005);
            f2.push(0.0);
        }
        s2.extend(s.iter().copied());
        f2.extend(f.iter().copied());
        let eta = try_stroke_efficiency(&s2, &f2).expect("valid");
        assert!(eta <= 1.0 + 1e-12 && eta > 0.95, "{eta}");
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
