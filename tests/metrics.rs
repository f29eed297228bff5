//! Comfort and strut metrics against closed forms, an independent integration,
//! the ISO 2631-5 oracle values of `tests/reference/metrics-tyre-oleo.md`
//! §1 and §7, SciPy (`tests/oracles/metrics.py`, skipped loudly without it,
//! required under `LGNC_REQUIRE_ORACLES`) and the thesis's Table 6.2.

mod common;

use std::path::Path;

use common::Rng;
use lgnc::metrics::{
    self, dri, iso2631, jerk, psd, ComfortOptions, JerkMethod, MetricsError, PsdOptions, PsdWindow,
    StationMetrics, StationSeries, G_M_S2,
};

const WN: f64 = dri::OMEGA_N_RAD_S;
const ZETA: f64 = dri::ZETA;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// Free response of δ̈ + 2ζωδ̇ + ω²δ = 0 from (δ, δ̇) after time t.
fn free(x0: [f64; 2], t: f64) -> [f64; 2] {
    let (s, wd) = (ZETA * WN, WN * (1.0 - ZETA * ZETA).sqrt());
    let e = (-s * t).exp();
    let (sn, c) = (wd * t).sin_cos();
    [
        e * (x0[0] * (c + s / wd * sn) + x0[1] * sn / wd),
        e * (-x0[0] * WN * WN / wd * sn + x0[1] * (c - s / wd * sn)),
    ]
}

/// Closed-form δ(t) of the SDOF under a half-sine a = A sin(πt/T) on [0, T], zero after.
fn half_sine_response(amp: f64, dur: f64, t: f64) -> f64 {
    let om = std::f64::consts::PI / dur;
    let den = (WN * WN - om * om).powi(2) + (2.0 * ZETA * WN * om).powi(2);
    let (p_s, p_c) = (
        amp * (WN * WN - om * om) / den,
        -amp * 2.0 * ZETA * WN * om / den,
    );
    let forced = |t: f64| {
        let (sn, c) = (om * t).sin_cos();
        [p_s * sn + p_c * c, om * (p_s * c - p_c * sn)]
    };
    let during = |t: f64| {
        let p0 = forced(0.0);
        let h = free([-p0[0], -p0[1]], t);
        let p = forced(t);
        [h[0] + p[0], h[1] + p[1]]
    };
    if t <= dur {
        during(t)[0]
    } else {
        free(during(dur), t - dur)[0]
    }
}

fn sample(f: impl Fn(f64) -> f64, fs: f64, dur: f64) -> Vec<f64> {
    let n = (dur * fs).round() as usize;
    (0..=n).map(|i| f(i as f64 / fs)).collect()
}

fn half_sine(amp: f64, dur: f64) -> impl Fn(f64) -> f64 {
    move |t| {
        if t <= dur {
            amp * (std::f64::consts::PI * t / dur).sin()
        } else {
            0.0
        }
    }
}

// ---------------------------------------------------------------- DRI

#[test]
fn dri_of_a_step_is_the_closed_form_overshoot() {
    // A step held from t = 0 peaks at t = π/ω_d with δ = a/ω² (1 + e^{−ζπ/√(1−ζ²)}).
    let overshoot = 1.0 + (-ZETA * std::f64::consts::PI / (1.0 - ZETA * ZETA).sqrt()).exp();
    for (a, fs) in [(G_M_S2, 1000.0), (3.0 * G_M_S2, 1234.5), (0.5, 2000.0)] {
        let d = dri::dri(&vec![a; (0.5 * fs) as usize], fs);
        assert!(rel(d.compression, overshoot * a / G_M_S2) < 1e-12, "{d:?}");
    }
    // Reference §2: 1.48575 · a/g (5 decimals).
    assert!((overshoot - 1.48575).abs() < 5e-6);
    // Downward: the same number as tension, no compression.
    let d = dri::dri(&vec![-G_M_S2; 1000], 1000.0);
    assert!(d.compression == 0.0 && rel(d.tension, overshoot) < 1e-12);
}

#[test]
fn dri_of_a_ramp_to_hold_is_exact_for_piecewise_linear_input() {
    // a rises linearly over 30 ms then holds: exactly piecewise linear at knots on samples,
    // so the result is the closed form to rounding at any rate.
    let (amp, rise) = (2.0 * G_M_S2, 0.03);
    let a = |t: f64| amp * (t / rise).min(1.0);
    let at = |fs: f64| dri::dri(&sample(a, fs, 1.0), fs).compression;
    // The closed form: ramp response during [0, rise], free response about δ_s = amp/ω² after.
    let w2 = WN * WN;
    let slope = amp / rise;
    let ramp = |t: f64| {
        let p = [slope * t / w2 - 2.0 * ZETA * slope / (WN * w2), slope / w2];
        let p0 = [-2.0 * ZETA * slope / (WN * w2), slope / w2];
        let h = free([-p0[0], -p0[1]], t);
        [h[0] + p[0], h[1] + p[1]]
    };
    let end = ramp(rise);
    let exact = (0..200_000)
        .map(|i| {
            let x = free([end[0] - amp / w2, end[1]], i as f64 * 1e-6);
            x[0] + amp / w2
        })
        .fold(f64::MIN, f64::max)
        * w2
        / G_M_S2;
    for fs in [1000.0, 5000.0] {
        assert!(rel(at(fs), exact) < 1e-9, "fs {fs}: {} vs {exact}", at(fs));
    }
}

#[test]
fn dri_of_half_sines_matches_the_closed_form_and_the_reference_table() {
    // Reference §2 table: 1 g half-sine of duration T, DRI (compression) and DRI⁻ (tension).
    let table = [
        (0.01, 0.2456, 0.1193),
        (0.05, 1.0443, 0.5072),
        (0.1, 1.3372, 0.5880),
        (0.2, 1.1771, 0.1958),
        (0.5, 1.0122, 0.0797),
    ];
    let fs = 20_000.0;
    for (dur, comp, tens) in table {
        let x = sample(half_sine(G_M_S2, dur), fs, dur + 1.0);
        let d = dri::dri(&x, fs);
        let dense: Vec<f64> = (0..((dur + 1.0) * 1e5) as usize)
            .map(|i| half_sine_response(G_M_S2, dur, i as f64 * 1e-5))
            .collect();
        let scale = WN * WN / G_M_S2;
        let max = dense.iter().copied().fold(0.0, f64::max) * scale;
        let min = -dense.iter().copied().fold(0.0, f64::min) * scale;
        // Linear interpolation of the sine between samples: relative error ~ (πh/T)²/12.
        assert!(rel(d.compression, max) < 5e-5, "T {dur}: {d:?} vs {max}");
        assert!(rel(d.tension, min) < 5e-5, "T {dur}: {d:?} vs {min}");
        assert!((d.compression - comp).abs() < 6e-5, "T {dur}: {d:?}");
        assert!((d.tension - tens).abs() < 6e-5, "T {dur}: {d:?}");
    }
}

#[test]
fn dri_matches_an_independent_rk4_integration() {
    // A smooth touchdown-like pulse with a structural ring; RK4 on the exact a(t).
    let a = |t: f64| {
        let env = 1.0 - (-t / 0.02).exp();
        G_M_S2
            * (2.5 * env * (-t / 0.25).exp()
                + 0.8 * (2.0 * std::f64::consts::PI * 7.0 * t).sin() * (-t / 0.4).exp() * env)
    };
    let f = |t: f64, x: [f64; 2]| [x[1], a(t) - 2.0 * ZETA * WN * x[1] - WN * WN * x[0]];
    let h = 2e-6;
    let (mut x, mut max) = ([0.0f64, 0.0f64], 0.0f64);
    let mut min = 0.0f64;
    for i in 0..(1.5 / h) as usize {
        let t = i as f64 * h;
        let k1 = f(t, x);
        let k2 = f(
            t + h / 2.0,
            [x[0] + h / 2.0 * k1[0], x[1] + h / 2.0 * k1[1]],
        );
        let k3 = f(
            t + h / 2.0,
            [x[0] + h / 2.0 * k2[0], x[1] + h / 2.0 * k2[1]],
        );
        let k4 = f(t + h, [x[0] + h * k3[0], x[1] + h * k3[1]]);
        for j in 0..2 {
            x[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
        max = max.max(x[0]);
        min = min.min(x[0]);
    }
    let scale = WN * WN / G_M_S2;
    let fs = 10_000.0;
    let d = dri::dri(&sample(a, fs, 1.5), fs);
    assert!(
        rel(d.compression, max * scale) < 2e-5,
        "{d:?} vs {}",
        max * scale
    );
    assert!(
        rel(d.tension, -min * scale) < 2e-5,
        "{d:?} vs {}",
        -min * scale
    );
}

#[test]
fn dri_of_a_short_pulse_follows_the_velocity_change_rule() {
    // Reference §2 / STANAG note: DRI/ΔV → 3.95996 per m/s for pulses ≪ 30 ms.
    let fs = 100_000.0;
    let dv = 2.0;
    let mut a = vec![0.0; 10_000];
    // A 0.5 ms triangle of area dv, knots on samples (exactly piecewise-linear input).
    let peak = 2.0 * dv / 5e-4;
    for (i, v) in a.iter_mut().enumerate().take(52).skip(1) {
        *v = peak * (1.0 - (i as f64 - 26.0).abs() / 25.0);
    }
    let area: f64 = a.windows(2).map(|w| 0.5 * (w[0] + w[1]) / fs).sum();
    let d = dri::dri(&a, fs);
    assert!((area - dv).abs() < 1e-9, "area {area}");
    assert!(
        rel(d.compression / dv, 3.95996) < 2e-3,
        "{}",
        d.compression / dv
    );
}

// ---------------------------------------------------------------- ISO 2631-5

/// Chrono's ISO 2631-5 test signal (reference §1.2): 160 Hz, 2 s, m/s².
fn chrono_standard_signal() -> Vec<f64> {
    (0..=320)
        .map(|k| {
            let t = k as f64 / 160.0;
            if t <= 0.05 {
                40.0 * t
            } else if t <= 0.2 {
                2.0
            } else if t <= 0.4 {
                -20.0 * t + 6.0
            } else if t <= 0.5 {
                -2.0
            } else if t <= 0.55 {
                40.0 * t - 22.0
            } else {
                0.0
            }
        })
        .collect()
}

/// (global max, global min, max for t > 0.5 s) of a 160 Hz series.
fn extremes(y: &[f64]) -> (f64, f64, f64) {
    let max = y.iter().copied().fold(f64::MIN, f64::max);
    let min = y.iter().copied().fold(f64::MAX, f64::min);
    let late = y[81..].iter().copied().fold(f64::MIN, f64::max);
    (max, min, late)
}

#[test]
fn vertical_lumbar_model_matches_the_chrono_oracle() {
    let (max, min, late) = extremes(&iso2631::lumbar_z(&chrono_standard_signal()));
    // Chrono's expected values, ±10 % (ISO 8041 error limits).
    for (v, want) in [(max, 1.661), (min, -1.512), (late, 0.308)] {
        assert!(rel(v, want) < 0.10, "{v} vs {want}");
    }
    // The reference's re-implementation of the same constants (4 digits).
    for (v, want) in [(max, 1.6512), (min, -1.4886), (late, 0.3130)] {
        assert!((v - want).abs() < 1e-4, "{v} vs {want}");
    }
}

#[test]
fn horizontal_lumbar_model_matches_the_chrono_oracle() {
    let (max, min, late) = extremes(&iso2631::lumbar_xy(&chrono_standard_signal()));
    for (v, want) in [(max, 3.02534), (min, -4.04804), (late, 2.06517)] {
        assert!((v - want).abs() < 1e-5, "{v} vs {want}");
    }
}

#[test]
fn vertical_lumbar_model_matches_the_reference_half_sines_and_bias() {
    // Reference §1.2 table: half-sine at 160 Hz from t = 0, peak and min A_lz in m/s².
    // Its "1 g" is 9.81 m/s² (with 9.80665 the peaks are 8.9515, 9.1040, 33.416, 33.301:
    // the network is nonlinear, so the unit matters).
    let pulse = |g: f64, dur: f64| sample(half_sine(g * 9.81, dur), 160.0, 2.0);
    let peak = |y: Vec<f64>| y.into_iter().fold(f64::MIN, f64::max);
    for (g, dur, want) in [
        (1.0, 0.1, 8.9551),
        (1.0, 0.2, 9.1076),
        (3.0, 0.1, 33.433),
        (3.0, 0.2, 33.314),
    ] {
        let got = peak(iso2631::lumbar_z(&pulse(g, dur)));
        assert!(rel(got, want) < 2e-4, "{g} g {dur} s: {got} vs {want}");
    }
    let min = iso2631::lumbar_z(&pulse(1.0, 0.1))
        .into_iter()
        .fold(f64::MAX, f64::min);
    assert!((min - -1.2317).abs() < 2e-4, "{min}");
    // Zero input: first sample −0.0015430, steady state −0.021589 (reference §1.1).
    let zero = iso2631::lumbar_z(&[0.0; 2000]);
    assert!((zero[0] - -0.0015430).abs() < 1e-7, "{}", zero[0]);
    assert!((zero[1999] - -0.021589).abs() < 1e-6, "{}", zero[1999]);
    // The network is nonlinear: steps of 1 and 9.81 m/s² settle at 0.691 and 9.25.
    for (a, want) in [(1.0, 0.691), (9.81, 9.25)] {
        let y = iso2631::lumbar_z(&vec![a; 3000]);
        assert!((y[2999] - want).abs() < 5e-3, "{a}: {}", y[2999]);
    }
}

#[test]
fn preprocessing_leaves_a_slow_pulse_nearly_unchanged() {
    // 80 Hz zero-phase low-pass on a smooth 10 Hz sin² pulse at 1 kHz, then 160 Hz.
    let fs = 1000.0;
    let pulse = |t: f64| {
        G_M_S2
            * if t < 0.1 {
                (std::f64::consts::PI * t / 0.1).sin().powi(2)
            } else {
                0.0
            }
    };
    let x = sample(pulse, fs, 2.0);
    let r = iso2631::preprocess(&x, fs, Some(80.0)).expect("valid");
    assert_eq!(r.len(), 321);
    let direct = sample(pulse, 160.0, 2.0);
    let worst = r
        .iter()
        .zip(&direct)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    // |H(f)|² of the 2nd-order Butterworth at ≤ 20 Hz is 1 − (f/80)⁴ ≥ 0.996.
    assert!(worst < 5e-3 * G_M_S2, "{worst}");
    assert!(worst > 0.0);
    assert!(matches!(
        iso2631::preprocess(&x, 150.0, Some(80.0)),
        Err(MetricsError::BadOption { .. })
    ));
}

// ---------------------------------------------------------------- PSD

fn force(length_s: f64, taper_fraction: f64, band_hz: [f64; 2], nfft: usize) -> PsdOptions {
    PsdOptions {
        band_hz,
        nfft,
        window: PsdWindow::Force {
            length_s,
            taper_fraction,
        },
    }
}

#[test]
fn an_on_bin_sinusoid_puts_its_mean_square_in_one_bin() {
    // fs = 1024 Hz, N = 4096 (4 s), 6 Hz = bin 24; an untapered window as long as the record.
    let (fs, amp) = (1024.0, 0.7);
    let x: Vec<f64> = (0..4096)
        .map(|n| amp * (2.0 * std::f64::consts::PI * 6.0 * n as f64 / fs).sin())
        .collect();
    let o = force(4.0, 0.0, [4.0, 10.0], 4096);
    let s = psd::spectrum(&x, fs, &o).expect("valid");
    assert_eq!(s.freq_hz.len(), 25); // bins 16..=40
    let power: f64 = s.density.iter().sum::<f64>() * s.df_hz;
    assert!(rel(power, amp * amp / 2.0) < 1e-12, "{power}");
    let at6 = s.freq_hz.iter().position(|&f| f == 6.0).expect("6 Hz bin");
    assert!(rel(s.density[at6] * s.df_hz, amp * amp / 2.0) < 1e-12);
    let bl = psd::band_limited(&x, fs, &o).expect("valid");
    assert!(rel(bl, amp * amp / 2.0 / s.df_hz / 25.0) < 1e-12);
    // Out of band it contributes nothing.
    let out = psd::band_limited(&x, fs, &force(4.0, 0.0, [10.0, 20.0], 4096)).expect("valid");
    assert!(out < 1e-25, "{out}");
}

#[test]
fn force_window_psd_satisfies_parseval() {
    // Σ P(f_k) Δf over 0..fs/2 = Σ (w x)² / Σ w² for the density scaling.
    let mut rng = Rng(2631);
    let fs = 500.0;
    let x: Vec<f64> = (0..1500).map(|_| rng.next() - 0.3).collect();
    for (nfft, taper) in [(1024, 0.1), (2048, 0.25), (256, 0.0)] {
        let o = force(2.0, taper, [0.0, fs / 2.0], nfft);
        let s = psd::spectrum(&x, fs, &o).expect("valid");
        let w = psd::force_window(1000, (taper * 1000.0_f64).round() as usize);
        let energy: f64 = x.iter().zip(&w).map(|(a, b)| (a * b).powi(2)).sum::<f64>()
            / w.iter().map(|v| v * v).sum::<f64>();
        let total: f64 = s.density.iter().sum::<f64>() * s.df_hz;
        assert!(
            rel(total, energy) < 1e-11,
            "nfft {nfft}: {total} vs {energy}"
        );
    }
}

#[test]
fn welch_psd_satisfies_parseval_for_one_segment() {
    let mut rng = Rng(4096);
    let fs = 256.0;
    let x: Vec<f64> = (0..512).map(|_| rng.next()).collect();
    let o = PsdOptions {
        band_hz: [0.0, 128.0],
        nfft: 512,
        window: PsdWindow::WelchHamming,
    };
    let s = psd::spectrum(&x, fs, &o).expect("valid");
    let w = psd::hamming(512);
    let energy: f64 = x.iter().zip(&w).map(|(a, b)| (a * b).powi(2)).sum::<f64>()
        / w.iter().map(|v| v * v).sum::<f64>();
    assert!(rel(s.density.iter().sum::<f64>() * s.df_hz, energy) < 1e-11);
}

#[test]
fn psd_rejects_a_record_shorter_than_its_window() {
    let x = vec![0.0; 1500];
    let e = psd::band_limited(&x, 1000.0, &PsdOptions::default()).expect_err("2.2 s window");
    assert!(
        matches!(e, MetricsError::RecordShorterThanWindow { .. }),
        "{e}"
    );
    assert!(psd::band_limited(&x, 1000.0, &force(1.0, 0.1, [4.0, 10.0], 4096)).is_ok());
    assert!(psd::band_limited(&x, 1000.0, &force(-1.0, 0.1, [4.0, 10.0], 4096)).is_err());
}

// ---------------------------------------------------------------- jerk

/// Zero until t0, a linear rise to `peak` over `rise`, a plateau, a linear fall.
fn trapezoid(t0: f64, rise: f64, peak: f64) -> impl Fn(f64) -> f64 {
    move |t| {
        let u = t - t0;
        if u <= 0.0 {
            0.0
        } else if u <= rise {
            peak * u / rise
        } else if u <= rise + 0.1 {
            peak
        } else {
            (peak * (1.0 - (u - rise - 0.1) / rise)).max(0.0)
        }
    }
}

#[test]
fn jerk_of_a_ramp_pulse_has_the_exact_rise_time() {
    // Binary-exact times (fs = 1024 Hz), so the peak sample is the first plateau sample.
    let (fs, t0, rise, peak) = (1024.0, 0.125, 0.0625, 3.0);
    let a = sample(trapezoid(t0, rise, peak), fs, 1.0);
    let on = |m| jerk::onset(&a, fs, m).expect("valid").expect("rises");
    let o = on(JerkMethod::Slope1090);
    assert!(
        (o.t10_s - (t0 + 0.1 * rise)).abs() < 1e-12 && (o.t90_s - (t0 + 0.9 * rise)).abs() < 1e-12
    );
    assert!(rel(o.rise_time_s, rise) < 1e-10 && rel(o.jerk_g_per_s, peak / rise) < 1e-10);
    assert!(rel(on(JerkMethod::Plain1090).rise_time_s, 0.8 * rise) < 1e-10);
    assert!(rel(on(JerkMethod::PeakFromTen).rise_time_s, 0.9 * rise) < 1e-10);
    assert!(rel(on(JerkMethod::PeakFromTouchdown).rise_time_s, t0 + rise) < 1e-10);
    // Off-sample knots: linear interpolation still finds the crossings inside the ramp.
    let a = sample(trapezoid(0.1003, 0.0417, 2.0), fs, 1.0);
    let o = jerk::onset(&a, fs, JerkMethod::Slope1090)
        .expect("valid")
        .expect("rises");
    assert!(rel(o.rise_time_s, 0.0417) < 1e-9, "{o:?}");
}

// ---------------------------------------------------------------- strut

#[test]
fn stroke_efficiency_of_rectangle_and_triangle() {
    let s: Vec<f64> = (0..=100).map(|i| 0.005 * i as f64).collect();
    let rect = vec![2.0e5; s.len()];
    let tri: Vec<f64> = s.iter().map(|x| 8.0e5 * x).collect();
    assert!((metrics::stroke_efficiency(&s, &rect) - 1.0).abs() < 1e-12);
    assert!((metrics::stroke_efficiency(&s, &tri) - 0.5).abs() < 1e-12);
    // A full landing history: compression, then rebound; only the compression counts.
    let mut s2 = s.clone();
    s2.extend(s.iter().rev().skip(1));
    let mut f2 = tri.clone();
    f2.extend(tri.iter().rev().skip(1).map(|f| 0.5 * f));
    assert!((metrics::stroke_efficiency(&s2, &f2) - 0.5).abs() < 1e-12);
}

#[test]
fn cost_reproduces_table_6_2() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/reference/thesis-tables.toml");
    let Ok(text) = std::fs::read_to_string(&path) else {
        panic!("the reference data in tests/reference/ is part of the repository")
    };
    let tables: toml::Value = text.parse().expect("valid TOML");
    let rows = tables["table_6_2"]["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 10);
    for r in rows {
        let num = |k: &str| {
            r[k].as_float()
                .or(r[k].as_integer().map(|i| i as f64))
                .expect(k)
        };
        let cost = metrics::cost_eq_3_36(num("max_force"), num("dri"), num("stroke_efficiency"));
        // Printed to 4 significant digits; the reference notes every row within 0.005.
        assert!(
            (cost - num("cost")).abs() < 5e-3,
            "{}: {cost} vs {}",
            r["layout"],
            num("cost")
        );
    }
}

// ---------------------------------------------------------------- stations

fn series<'a>(fs: f64, z: &'a [f64], zero: &'a [f64]) -> StationSeries<'a> {
    StationSeries {
        fs_hz: fs,
        accel_m_s2: [zero, zero, z],
    }
}

#[test]
fn station_metrics_of_a_half_sine() {
    let fs = 1000.0;
    let z = sample(half_sine(G_M_S2, 0.1), fs, 3.0);
    let zero = vec![0.0; z.len()];
    let m = metrics::station_metrics(&series(fs, &z, &zero), &ComfortOptions::default())
        .expect("valid");
    // DRI 1.3372 (reference §2); peak 1 g; lumbar ≈ 0.913 g at 160 Hz (reference §1.2).
    assert!((m.dri - 1.3372).abs() < 2e-4, "{m:?}");
    assert!((m.peak_seat_accel_g - 1.0).abs() < 1e-12, "{m:?}");
    assert!(rel(m.peak_lumbar_accel_g, 8.9551 / G_M_S2) < 1e-2, "{m:?}");
    // Rise of a half-sine: t10, t90 at asin(0.1), asin(0.9) of π t / T.
    let (t10, t90) = (
        0.1f64.asin() * 0.1 / std::f64::consts::PI,
        0.9f64.asin() * 0.1 / std::f64::consts::PI,
    );
    assert!(rel(m.avg_jerk_g_per_s, 0.8 / (t90 - t10)) < 1e-3, "{m:?}");
    assert!(m.bl_psd_g2_per_hz > 0.0 && m.bl_psd_g2_per_hz.is_finite());
}

#[test]
fn station_metrics_report_bad_records() {
    let ok = vec![0.0; 3000];
    let o = ComfortOptions::default();
    let run = |fs: f64, x: &[f64], y: &[f64], z: &[f64]| {
        metrics::station_metrics(
            &StationSeries {
                fs_hz: fs,
                accel_m_s2: [x, y, z],
            },
            &o,
        )
    };
    assert!(matches!(
        run(1000.0, &[], &[], &[]),
        Err(MetricsError::TooShort { .. })
    ));
    assert!(matches!(
        run(f64::NAN, &ok, &ok, &ok),
        Err(MetricsError::BadSampleRate { .. })
    ));
    assert!(matches!(
        run(0.0, &ok, &ok, &ok),
        Err(MetricsError::BadSampleRate { .. })
    ));
    assert!(matches!(
        run(1000.0, &ok[1..], &ok, &ok),
        Err(MetricsError::LengthMismatch { .. })
    ));
    let mut bad = ok.clone();
    bad[17] = f64::INFINITY;
    assert_eq!(
        run(1000.0, &ok, &bad, &ok),
        Err(MetricsError::NonFinite {
            channel: "y",
            index: 17,
            value: f64::INFINITY
        })
    );
    // A quiet record is valid: no onset, so no jerk; nothing is NaN.
    let m = run(1000.0, &ok, &ok, &ok).expect("valid");
    assert_eq!(m.avg_jerk_g_per_s, 0.0);
    assert_eq!(m.dri, 0.0);
    assert!(m.peak_lumbar_accel_g < 0.0 && m.bl_psd_g2_per_hz == 0.0);
    // Too short for the default 2.2 s force window.
    assert!(matches!(
        run(3000.0, &ok, &ok, &ok),
        Err(MetricsError::RecordShorterThanWindow { .. })
    ));
}

#[test]
fn mean_over_stations_is_the_arithmetic_mean() {
    let m = |k: f64| StationMetrics {
        dri: k,
        peak_seat_accel_g: 2.0 * k,
        peak_lumbar_accel_g: 3.0 * k,
        bl_psd_g2_per_hz: 4.0 * k,
        avg_jerk_g_per_s: 5.0 * k,
    };
    let mean = metrics::mean_over_stations(&[m(1.0), m(2.0), m(6.0)]);
    assert_eq!(mean, m(3.0));
}

// ---------------------------------------------------------------- SciPy oracle

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

#[test]
fn filters_resampling_dri_and_psd_match_scipy() {
    // A touchdown-like record: a 2.5 g pulse, a 6.5 Hz structural ring, broadband noise.
    let fs = 1000.0;
    let mut rng = Rng(160);
    let z: Vec<f64> = (0..10_000)
        .map(|i| {
            let t = i as f64 / fs;
            let env = 1.0 - (-t / 0.015).exp();
            G_M_S2
                * (2.5 * env * (-t / 0.2).exp()
                    + 0.6 * env * (-t / 0.8).exp() * (2.0 * std::f64::consts::PI * 6.5 * t).sin()
                    + 0.05 * (rng.next() - 0.5))
        })
        .collect();
    let z_g: Vec<f64> = z.iter().map(|v| v / G_M_S2).collect();
    let r160 = iso2631::preprocess(&z, fs, Some(80.0)).expect("valid");
    let (unit, taper) = (2000, 200);
    let input = serde_json::json!({
        "fs": fs, "signal": z, "cutoff": 80.0, "n160": r160.len(),
        "psd_signal_g": z_g, "nfft": 4096, "band": [4.0, 10.0],
        "force_unit": unit, "force_taper": taper,
    });
    let Some(sp) = common::python_oracle("metrics.py", &input, "SciPy (metrics)") else {
        return;
    };
    let close = |a: &[f64], b: &[f64], tol: f64, what: &str| {
        assert_eq!(a.len(), b.len(), "{what} lengths");
        let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let worst = a
            .iter()
            .zip(b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(
            worst <= tol * scale,
            "{what}: worst difference {worst} (scale {scale})"
        );
    };
    close(
        &r160,
        &floats(&sp["resampled_160"]),
        1e-12,
        "filtfilt + 160 Hz",
    );
    close(
        &iso2631::lumbar_xy(&r160),
        &floats(&sp["lumbar_xy"]),
        1e-12,
        "x/y model",
    );
    // The published 7-digit coefficients are the FOH discretisation of the SDOF; their
    // rounding near the unit circle moves the DC gain to 0.99991, hence 1e-4 of the peak.
    close(
        &iso2631::lumbar_xy(&r160),
        &floats(&sp["lumbar_xy_foh"]),
        2e-4,
        "x/y model against its FOH derivation",
    );
    // lsim interpolates the input linearly, as lgnc does: the sampled responses agree.
    close(
        &dri::spinal_compression_m(&z, fs),
        &floats(&sp["compression"]),
        1e-8,
        "spinal compression",
    );
    let welch = PsdOptions {
        band_hz: [4.0, 10.0],
        nfft: 4096,
        window: PsdWindow::WelchHamming,
    };
    close(
        &psd::spectrum(&z_g, fs, &welch).expect("valid").density,
        &floats(&sp["welch_density"]),
        1e-10,
        "Welch",
    );
    let force = force(2.0, 0.1, [4.0, 10.0], 4096);
    close(
        &psd::spectrum(&z_g, fs, &force).expect("valid").density,
        &floats(&sp["force_density"]),
        1e-10,
        "force window",
    );
    let bl = psd::band_limited(&z_g, fs, &force).expect("valid");
    assert!(rel(bl, sp["force_bl"].as_f64().expect("number")) < 1e-10);
    let bl = psd::band_limited(&z_g, fs, &welch).expect("valid");
    assert!(rel(bl, sp["welch_bl"].as_f64().expect("number")) < 1e-10);
}
