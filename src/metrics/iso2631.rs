//! Seat acceleration (m/s²) → ISO 2631-5:2004 lumbar spine acceleration (m/s²).
//!
//! Pre-processing follows thesis §2.2.2: a 2nd-order Butterworth low-pass at
//! 80 Hz applied forward and backward (MATLAB/SciPy `filtfilt`, odd-extension
//! padding of 3·max(len a, len b) samples, steady-state initial conditions),
//! then linear interpolation onto t_k = k/160 s. The vertical model is the
//! standard's recurrent network; the horizontal one its linear recursion. The
//! coefficients are the published ones (ISO 2631-5:2004 annex, as transcribed in
//! Project Chrono's `ChISO2631_5_Wz`/`ChISO2631_5_Wxy` and, for x/y, in the
//! MATLAB annex of GOST 31191.5-2007); both models work at 160 Hz only.

use super::MetricsError;

/// The only sample rate of the ISO 2631-5 spine models, Hz.
pub const FS_ISO_HZ: f64 = 160.0;

/// Anti-aliasing cut-off of thesis §2.2.2, Hz.
pub const ANTI_ALIAS_CUTOFF_HZ: f64 = 80.0;

/// Input-layer weights `w[i][j]` of the vertical network: rows 0..4 multiply the
/// lumbar output A(n−1)…A(n−4), rows 4..12 the seat input a(n−1)…a(n−8),
/// row 12 is the hidden bias; columns are the 7 tanh units.
const W_IN: [[f64; 7]; 13] = [
    [
        0.00130, 0.01841, -0.00336, 0.01471, 0.00174, 0.00137, 0.00145,
    ],
    [
        -0.00646, -0.00565, -0.00539, 0.01544, -0.00542, 0.00381, 0.00497,
    ],
    [
        -0.00091, -0.02073, 0.00708, -0.00091, 0.00255, -0.00216, 0.01001,
    ],
    [
        0.00898, -0.02626, 0.00438, -0.00595, -0.00774, -0.00034, 0.0128,
    ],
    [
        0.00201, 0.00579, 0.00330, -0.00065, -0.00459, -0.00417, -0.00468,
    ],
    [
        0.00158, 0.00859, 0.00166, 0.00490, -0.00546, 0.00057, -0.00797,
    ],
    [
        0.00361, 0.00490, 0.00452, 0.00079, -0.00604, -0.00638, -0.00529,
    ],
    [
        0.00167, -0.00098, 0.00743, 0.00795, -0.01095, 0.00627, -0.00341,
    ],
    [
        -0.00078, -0.00261, 0.00771, 0.00600, -0.00908, 0.00504, 0.00135,
    ],
    [
        -0.00405, -0.00210, 0.00520, 0.00176, -0.00465, -0.00198, 0.00451,
    ],
    [
        -0.00563, 0.00218, -0.00105, 0.00195, 0.00296, -0.00190, 0.00306,
    ],
    [
        -0.00372, 0.00037, -0.00045, -0.00197, 0.00289, -0.00448, 0.00216,
    ],
    [
        -0.31088, -0.95883, -0.67105, 0.14423, 0.04063, 0.07029, 1.03300,
    ],
];

/// Output weights W[1..7] of the vertical network.
const W_OUT: [f64; 7] = [
    57.96539, 52.32773, 49.78227, 53.16885, 56.02619, -27.79550, 72.34446,
];

/// Output bias W[8] of the vertical network, m/s².
const B_OUT: f64 = 21.51959;

/// Horizontal model numerator b0..b2 (x and y alike).
const XY_B: [f64; 3] = [0.0192752, 0.00433451, -0.0167763];
/// Horizontal model denominator a1, a2 (a0 = 1).
const XY_A: [f64; 2] = [-1.957115, 0.963949];

/// Samples `filtfilt` pads on each side (3 · max(len a, len b) for a biquad).
pub const FILTFILT_PAD: usize = 9;

/// Biquad coefficients b (numerator) and a (denominator, `a[0]` = 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Biquad {
    /// Numerator b0, b1, b2.
    pub b: [f64; 3],
    /// Denominator 1, a1, a2.
    pub a: [f64; 3],
}

impl Biquad {
    /// The 2nd-order digital Butterworth low-pass (bilinear, pre-warped), as `butter(2, fc/(fs/2))`.
    pub fn butterworth_lowpass(cutoff_hz: f64, fs_hz: f64) -> Result<Self, MetricsError> {
        if !(cutoff_hz > 0.0 && cutoff_hz < fs_hz / 2.0) {
            return Err(MetricsError::BadOption {
                name: "iso.anti_alias_cutoff_hz",
                reason: format!(
                    "the cut-off {cutoff_hz} Hz must lie strictly between 0 and half the sample rate ({} Hz)",
                    fs_hz / 2.0
                ),
            });
        }
        let k = (std::f64::consts::PI * cutoff_hz / fs_hz).tan();
        let r2 = std::f64::consts::SQRT_2;
        let norm = 1.0 / (1.0 + r2 * k + k * k);
        let b0 = k * k * norm;
        Ok(Biquad {
            b: [b0, 2.0 * b0, b0],
            a: [
                1.0,
                2.0 * (k * k - 1.0) * norm,
                (1.0 - r2 * k + k * k) * norm,
            ],
        })
    }

    /// Transposed direct form II, from state `z` (the SciPy `lfilter` recursion).
    fn run(&self, x: impl Iterator<Item = f64>, mut z: [f64; 2]) -> Vec<f64> {
        let (b, a) = (self.b, self.a);
        x.map(|xn| {
            let y = b[0] * xn + z[0];
            z[0] = b[1] * xn - a[1] * y + z[1];
            z[1] = b[2] * xn - a[2] * y;
            y
        })
        .collect()
    }

    /// The state that a unit step holds in steady state (SciPy `lfilter_zi`).
    fn step_state(&self) -> [f64; 2] {
        let (b, a) = (self.b, self.a);
        let gain = (b[0] + b[1] + b[2]) / (a[0] + a[1] + a[2]);
        let z1 = b[2] - a[2] * gain;
        [b[1] - a[1] * gain + z1, z1]
    }

    /// Zero-phase forward–backward filtering with odd-extension padding, as SciPy's `filtfilt`.
    pub fn filtfilt(&self, x: &[f64]) -> Result<Vec<f64>, MetricsError> {
        let n = x.len();
        let pad = FILTFILT_PAD;
        if n <= pad {
            return Err(MetricsError::TooShort {
                samples: n,
                min: pad + 1,
                why: "forward-backward anti-alias filter padding",
            });
        }
        let (first, last) = (x[0], x[n - 1]);
        let mut ext = Vec::with_capacity(n + 2 * pad);
        ext.extend((1..=pad).rev().map(|i| 2.0 * first - x[i]));
        ext.extend_from_slice(x);
        ext.extend((1..=pad).map(|i| 2.0 * last - x[n - 1 - i]));
        let zi = self.step_state();
        let scaled = |s: f64| [zi[0] * s, zi[1] * s];
        let fwd = self.run(ext.iter().copied(), scaled(ext[0]));
        let y_end = fwd[fwd.len() - 1];
        let mut back = self.run(fwd.iter().rev().copied(), scaled(y_end));
        back.reverse();
        Ok(back[pad..pad + n].to_vec())
    }
}

/// Linear interpolation of `x` (sampled at `fs_hz`) at t_k = k/160 s up to its last sample.
pub fn resample_to_160(x: &[f64], fs_hz: f64) -> Vec<f64> {
    let Some(last) = x.len().checked_sub(1) else {
        return Vec::new();
    };
    let end = last as f64 * FS_ISO_HZ;
    (0..)
        .map(|k| k as f64)
        .take_while(|&k| k * fs_hz <= end)
        .map(|k| {
            let p = k * fs_hz / FS_ISO_HZ;
            // p ≤ last by the take_while bound; the floor is a valid index.
            let i = (p.floor() as usize).min(last);
            if i == last {
                x[last]
            } else {
                let f = p - i as f64;
                x[i] + f * (x[i + 1] - x[i])
            }
        })
        .collect()
}

/// The thesis pre-processing: optional forward–backward low-pass at `cutoff_hz`, then 160 Hz.
pub fn preprocess(
    a_m_s2: &[f64],
    fs_hz: f64,
    cutoff_hz: Option<f64>,
) -> Result<Vec<f64>, MetricsError> {
    match cutoff_hz {
        Some(fc) => Ok(resample_to_160(
            &Biquad::butterworth_lowpass(fc, fs_hz)?.filtfilt(a_m_s2)?,
            fs_hz,
        )),
        None => Ok(resample_to_160(a_m_s2, fs_hz)),
    }
}

/// Vertical lumbar acceleration A_lz (m/s²) of a 160 Hz seat acceleration (m/s²).
///
/// Zero history before the record; the current input sample is not used
/// (the network carries a pure one-sample delay).
pub fn lumbar_z(a160_m_s2: &[f64]) -> Vec<f64> {
    // Zero histories in front: input[t + 8 − i] = a(t − i), output[t + 4 − i] = A(t − i).
    let mut input = vec![0.0; 8];
    input.extend_from_slice(a160_m_s2);
    let mut output = vec![0.0; 4];
    output.reserve(a160_m_s2.len());
    for t in 0..a160_m_s2.len() {
        let mut acc = B_OUT;
        for (j, w_out) in W_OUT.iter().enumerate() {
            let mut s = W_IN[12][j];
            for i in 1..=4 {
                s += W_IN[i - 1][j] * output[t + 4 - i];
            }
            for i in 1..=8 {
                s += W_IN[3 + i][j] * input[t + 8 - i];
            }
            acc += w_out * s.tanh();
        }
        output.push(acc);
    }
    output.split_off(4)
}

/// Horizontal (x or y) lumbar acceleration (m/s²) of a 160 Hz seat acceleration (m/s²).
pub fn lumbar_xy(a160_m_s2: &[f64]) -> Vec<f64> {
    let (b, a) = (XY_B, XY_A);
    let mut out: Vec<f64> = Vec::with_capacity(a160_m_s2.len());
    for t in 0..a160_m_s2.len() {
        let x = |i: usize| if t >= i { a160_m_s2[t - i] } else { 0.0 };
        let y = |i: usize| if t >= i { out[t - i] } else { 0.0 };
        let v = b[0] * x(0) + b[1] * x(1) + b[2] * x(2) - a[0] * y(1) - a[1] * y(2);
        out.push(v);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn butterworth_has_unit_dc_gain_and_half_power_at_cutoff() {
        let f = Biquad::butterworth_lowpass(80.0, 1000.0).expect("valid cut-off");
        let dc = f.b.iter().sum::<f64>() / f.a.iter().sum::<f64>();
        assert!((dc - 1.0).abs() < 1e-14);
        let z =
            num_complex::Complex64::from_polar(1.0, -2.0 * std::f64::consts::PI * 80.0 / 1000.0);
        let h = (f.b[0] + f.b[1] * z + f.b[2] * z * z) / (f.a[0] + f.a[1] * z + f.a[2] * z * z);
        assert!((h.norm_sqr() - 0.5).abs() < 1e-12);
    }

    #[test]
    fn filtfilt_keeps_a_constant() {
        let f = Biquad::butterworth_lowpass(80.0, 1000.0).expect("valid cut-off");
        let y = f.filtfilt(&[2.5; 40]).expect("long enough");
        assert!(y.iter().all(|v| (v - 2.5).abs() < 1e-12));
        assert!(f.filtfilt(&[1.0; 9]).is_err());
    }

    #[test]
    fn resampling_hits_the_samples_on_common_times() {
        let x: Vec<f64> = (0..=1000).map(|i| i as f64).collect();
        let r = resample_to_160(&x, 1000.0);
        assert_eq!(r.len(), 161);
        assert!((r[1] - 6.25).abs() < 1e-12 && (r[160] - 1000.0).abs() < 1e-12);
    }

    #[test]
    fn horizontal_model_has_near_unit_dc_gain() {
        // The FOH-discretised SDOF has DC gain 0.99991 (reference §1.3).
        let y = lumbar_xy(&[1.0; 4000]);
        let last = *y.last().expect("non-empty");
        assert!((last - (XY_B.iter().sum::<f64>()) / (1.0 + XY_A[0] + XY_A[1])).abs() < 1e-9);
        assert!((last - 0.99991).abs() < 1e-4);
    }
}
