//! Seat acceleration (g) → one-sided PSD (g²/Hz) and its band-limited mean.
//!
//! Thesis §2.2.2 takes Peterson & Bass's BL PSD (mean PSD over a band, Welch
//! with a 4096-point Hamming window and 50 % overlap) and replaces the window
//! by a force window and the band by 4–10 Hz, without giving the window's
//! length. lgnc's choice (reference note §4): a unit window over the first
//! `length_s` seconds from touchdown, a trailing cosine taper of
//! `taper_fraction · length_s`, zero after, one transform of at least `nfft`
//! points, density scaling P(f_k) = 2|Σ w x e^{−i2πkn/N}|² / (fs Σ w²) (no
//! doubling at k = 0 and N/2). Only the bins in the band are needed, so the DFT
//! is summed directly at those bins: exact, and no FFT dependency.

use super::MetricsError;

/// Which window the PSD is estimated with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PsdWindow {
    /// The thesis's force window (lgnc's parameters): one transform of the windowed record.
    Force {
        /// Length of the unit part from the first sample, s; keep it fixed across designs.
        length_s: f64,
        /// Trailing cosine taper as a fraction of `length_s`.
        taper_fraction: f64,
    },
    /// Peterson & Bass: Welch, periodic Hamming segments of `nfft` points, 50 % overlap, no detrending.
    WelchHamming,
}

/// Band, transform length and window of the band-limited PSD.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PsdOptions {
    /// Band [low, high] in Hz, both ends included.
    pub band_hz: [f64; 2],
    /// Minimum transform length (Welch segment length), samples.
    pub nfft: usize,
    /// The window.
    pub window: PsdWindow,
}

impl Default for PsdOptions {
    /// Thesis band 4–10 Hz, 4096 points, a 2 s force window with a 10 % taper (lgnc's choice).
    fn default() -> Self {
        PsdOptions {
            band_hz: [4.0, 10.0],
            nfft: 4096,
            window: PsdWindow::Force {
                length_s: 2.0,
                taper_fraction: 0.1,
            },
        }
    }
}

/// A one-sided PSD on the bins of a band.
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Bin frequencies f_k = k · fs / N, Hz.
    pub freq_hz: Vec<f64>,
    /// Density at each bin, (input unit)²/Hz.
    pub density: Vec<f64>,
    /// Bin spacing fs / N, Hz.
    pub df_hz: f64,
}

/// The force window: 1 for n < `unit`, a cosine taper over the next `taper` samples.
pub fn force_window(unit: usize, taper: usize) -> Vec<f64> {
    let mut w = vec![1.0; unit];
    w.extend(
        (0..taper).map(|i| 0.5 * (1.0 + (std::f64::consts::PI * i as f64 / taper as f64).cos())),
    );
    w
}

/// The periodic ("DFT-even") Hamming window of `m` points, as SciPy's default.
pub fn hamming(m: usize) -> Vec<f64> {
    (0..m)
        .map(|i| 0.54 - 0.46 * (2.0 * std::f64::consts::PI * i as f64 / m as f64).cos())
        .collect()
}

/// Bins k of an N-point transform at fs with f_k in `band_hz`, checked against Nyquist.
fn band_bins(
    band_hz: [f64; 2],
    fs_hz: f64,
    n: usize,
) -> Result<std::ops::RangeInclusive<usize>, MetricsError> {
    let [lo, hi] = band_hz;
    if !(lo >= 0.0 && lo <= hi && hi <= fs_hz / 2.0) {
        return Err(MetricsError::BadOption {
            name: "psd.band_hz",
            reason: format!(
                "the band [{lo}, {hi}] Hz must satisfy 0 ≤ low ≤ high ≤ fs/2 = {} Hz",
                fs_hz / 2.0
            ),
        });
    }
    let f = |k: usize| k as f64 * fs_hz / n as f64;
    let first = (0..=n / 2).find(|&k| f(k) >= lo);
    let last = (0..=n / 2).rev().find(|&k| f(k) <= hi);
    match (first, last) {
        (Some(a), Some(b)) if a <= b => Ok(a..=b),
        _ => Err(MetricsError::BadOption {
            name: "psd.band_hz",
            reason: format!(
                "no frequency bin of the {n}-point transform (spacing {} Hz) falls in [{lo}, {hi}] Hz",
                fs_hz / n as f64
            ),
        }),
    }
}

/// The N twiddles e^{i2πm/N} as (sin, cos): advanced by complex multiplication
/// and reset from the exact angle every 64 entries, so rounding cannot build up.
fn twiddles(n: usize) -> Vec<(f64, f64)> {
    const RESYNC: usize = 64;
    let step = 2.0 * std::f64::consts::PI / n as f64;
    let (ws, wc) = step.sin_cos();
    let mut t = Vec::with_capacity(n);
    for start in (0..n).step_by(RESYNC) {
        let (mut s, mut c) = (step * start as f64).sin_cos();
        for _ in start..(start + RESYNC).min(n) {
            t.push((s, c));
            (c, s) = (c * wc - s * ws, s * wc + c * ws);
        }
    }
    t
}

/// |X_k|² of the N-point DFT of `xw` (zero-padded) at each bin of `bins`.
fn dft_power(xw: &[f64], n: usize, bins: std::ops::RangeInclusive<usize>) -> Vec<f64> {
    let twiddle = twiddles(n);
    bins.map(|k| {
        let k = k % n;
        let (mut re, mut im) = (0.0, 0.0);
        let mut m = 0usize;
        for &v in xw {
            let (s, c) = twiddle[m];
            re += v * c;
            im -= v * s;
            m += k;
            if m >= n {
                m -= n;
            }
        }
        re * re + im * im
    })
    .collect()
}

/// One-sided density at `bins` of the windowed record `x · w` (w as long as x, or shorter).
fn density_at(
    x: &[f64],
    w: &[f64],
    fs_hz: f64,
    n: usize,
    bins: std::ops::RangeInclusive<usize>,
) -> Vec<f64> {
    let xw: Vec<f64> = x.iter().zip(w).map(|(a, b)| a * b).collect();
    let s2: f64 = w.iter().map(|v| v * v).sum();
    let ks: Vec<usize> = bins.clone().collect();
    dft_power(&xw, n, bins)
        .into_iter()
        .zip(ks)
        .map(|(p, k)| {
            let one_sided = if k == 0 || 2 * k == n { 1.0 } else { 2.0 };
            one_sided * p / (fs_hz * s2)
        })
        .collect()
}

/// The one-sided PSD of `x` (sampled at `fs_hz`) on the bins of `opts.band_hz`.
pub fn spectrum(x: &[f64], fs_hz: f64, opts: &PsdOptions) -> Result<Spectrum, MetricsError> {
    if opts.nfft < 2 {
        return Err(MetricsError::BadOption {
            name: "psd.nfft",
            reason: format!("{} points is too few for a spectrum", opts.nfft),
        });
    }
    match opts.window {
        PsdWindow::Force {
            length_s,
            taper_fraction,
        } => {
            if !(length_s > 0.0 && length_s.is_finite() && (0.0..=1.0).contains(&taper_fraction)) {
                return Err(MetricsError::BadOption {
                    name: "psd.window",
                    reason: format!(
                        "the force window needs length_s > 0 and 0 ≤ taper_fraction ≤ 1 \
                         (got {length_s} s, {taper_fraction})"
                    ),
                });
            }
            let unit = (length_s * fs_hz).round() as usize;
            let taper = (taper_fraction * length_s * fs_hz).round() as usize;
            if unit + taper > x.len() || unit == 0 {
                return Err(MetricsError::RecordShorterThanWindow {
                    record_s: x.len() as f64 / fs_hz,
                    window_s: (unit + taper).max(1) as f64 / fs_hz,
                });
            }
            let w = force_window(unit, taper);
            // lgnc's choice: the transform grows to cover the window rather than cut it.
            let n = opts.nfft.max(w.len());
            let bins = band_bins(opts.band_hz, fs_hz, n)?;
            Ok(Spectrum {
                freq_hz: bins.clone().map(|k| k as f64 * fs_hz / n as f64).collect(),
                density: density_at(&x[..w.len()], &w, fs_hz, n, bins),
                df_hz: fs_hz / n as f64,
            })
        }
        PsdWindow::WelchHamming => {
            let n = opts.nfft;
            let bins = band_bins(opts.band_hz, fs_hz, n)?;
            // A record shorter than a segment is one zero-padded Hamming segment of its length.
            let seg = n.min(x.len());
            if seg < 2 {
                return Err(MetricsError::TooShort {
                    samples: x.len(),
                    min: 2,
                    why: "Welch PSD segment",
                });
            }
            let w = hamming(seg);
            let hop = seg - seg / 2;
            let count = (x.len() - seg) / hop + 1;
            let mut sum = vec![0.0; bins.clone().count()];
            for s in 0..count {
                let d = density_at(&x[s * hop..s * hop + seg], &w, fs_hz, n, bins.clone());
                sum.iter_mut().zip(d).for_each(|(a, b)| *a += b);
            }
            Ok(Spectrum {
                freq_hz: bins.map(|k| k as f64 * fs_hz / n as f64).collect(),
                density: sum.into_iter().map(|v| v / count as f64).collect(),
                df_hz: fs_hz / n as f64,
            })
        }
    }
}

/// The band-limited PSD: the mean density over the bins of the band.
pub fn band_limited(x: &[f64], fs_hz: f64, opts: &PsdOptions) -> Result<f64, MetricsError> {
    let s = spectrum(x, fs_hz, opts)?;
    Ok(s.density.iter().sum::<f64>() / s.density.len() as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn direct_dft_matches_the_definition() {
        let x = [1.0, -2.0, 0.5, 3.0, 0.0, 1.5];
        let n = 8;
        let p = dft_power(&x, n, 0..=4);
        for (k, pk) in p.iter().enumerate() {
            let (mut re, mut im) = (0.0, 0.0);
            for (i, v) in x.iter().enumerate() {
                let th = -2.0 * std::f64::consts::PI * (k * i) as f64 / n as f64;
                re += v * th.cos();
                im += v * th.sin();
            }
            assert!((pk - (re * re + im * im)).abs() < 1e-12);
        }
    }

    #[test]
    fn twiddles_are_accurate() {
        let n = 5000;
        let t = twiddles(n);
        assert_eq!(t.len(), n);
        for (m, (s, c)) in t.iter().enumerate() {
            let (es, ec) = (2.0 * std::f64::consts::PI * m as f64 / n as f64).sin_cos();
            assert!((s - es).abs() < 1e-14 && (c - ec).abs() < 1e-14, "m = {m}");
        }
    }

    #[test]
    fn force_window_tapers_to_zero() {
        let w = force_window(4, 4);
        assert_eq!(&w[..5], &[1.0, 1.0, 1.0, 1.0, 1.0]);
        assert!((w[6] - 0.5).abs() < 1e-15 && w[7] > 0.0 && w[7] < 0.2);
    }

    #[test]
    fn bad_bands_are_errors() {
        let x = vec![0.0; 4096];
        let mut o = PsdOptions {
            window: PsdWindow::WelchHamming,
            ..PsdOptions::default()
        };
        o.band_hz = [10.0, 4.0];
        assert!(matches!(
            spectrum(&x, 1000.0, &o),
            Err(MetricsError::BadOption { .. })
        ));
        o.band_hz = [4.0, 4.1];
        assert!(spectrum(&x, 1000.0, &o).is_err());
    }
}
