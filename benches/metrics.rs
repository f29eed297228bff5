//! Benchmarks of the comfort metrics on one station's 3 s record at 1 kHz
//! (a 3 g, 50 ms pulse with a 6.5 Hz ring): the whole station and each part.
//! Run with `cargo bench --bench metrics`.

use criterion::{criterion_group, criterion_main, Criterion};
use lgnc::metrics::{self, dri, iso2631, psd, ComfortOptions, PsdOptions, StationSeries, G_M_S2};
use std::hint::black_box;

fn record() -> Vec<f64> {
    (0..3001)
        .map(|i| {
            let t = i as f64 / 1000.0;
            let pulse = if t < 0.05 {
                3.0 * (std::f64::consts::PI * t / 0.05).sin()
            } else {
                0.0
            };
            let ring = 0.5 * (2.0 * std::f64::consts::PI * 6.5 * t).sin() * (-t / 0.5).exp();
            G_M_S2 * (pulse + ring * (1.0 - (-t / 0.02).exp()))
        })
        .collect()
}

fn benches(c: &mut Criterion) {
    let z = record();
    let zero = vec![0.0; z.len()];
    let s = StationSeries {
        fs_hz: 1000.0,
        accel_m_s2: [&zero, &zero, &z],
    };
    let o = ComfortOptions::default();
    c.bench_function("station_metrics_3s_1khz", |b| {
        b.iter(|| metrics::station_metrics(black_box(&s), &o))
    });
    c.bench_function("dri_3s_1khz", |b| {
        b.iter(|| dri::dri(black_box(&z), 1000.0))
    });
    c.bench_function("iso2631_preprocess_and_lumbar_z_3s_1khz", |b| {
        b.iter(|| {
            let a = iso2631::preprocess(black_box(&z), 1000.0, Some(80.0)).expect("valid");
            iso2631::lumbar_z(&a)
        })
    });
    let zg: Vec<f64> = z.iter().map(|v| v / G_M_S2).collect();
    c.bench_function("bl_psd_force_window_3s_1khz", |b| {
        b.iter(|| psd::band_limited(black_box(&zg), 1000.0, &PsdOptions::default()))
    });
}

criterion_group!(metrics_benches, benches);
criterion_main!(metrics_benches);
