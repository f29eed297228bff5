//! The airframe's frequency responses ([`Frf`], Figure 4.3) → CSV and a
//! linear SVG plot, one curve per station with its rigid level dashed.

use std::fmt::Write;

use crate::airframe::frf::Frf;

/// CSV: frequency, then each station's magnitude and rigid level.
pub fn frf_csv(frf: &Frf) -> String {
    let mut s = String::from("frequency_hz");
    for n in &frf.stations {
        let _ = write!(s, ",{n}_m_s2,{n}_rigid_m_s2");
    }
    s.push('\n');
    for (k, f) in frf.freq_hz.iter().enumerate() {
        let _ = write!(s, "{f}");
        for (i, _) in frf.stations.iter().enumerate() {
            let _ = write!(s, ",{},{}", frf.magnitude[i][k], frf.rigid[i]);
        }
        s.push('\n');
    }
    s
}

/// A linear plot: one curve per station, its rigid level dashed.
pub fn frf_svg(frf: &Frf, title: &str) -> String {
    let (w, h, left, right, top, bottom) = (900.0, 520.0, 70.0, 160.0, 40.0, 50.0);
    let fmax = frf.freq_hz.iter().copied().fold(0.0, f64::max).max(1e-9);
    let fmin = frf.freq_hz.first().copied().unwrap_or(0.0).min(0.0);
    let amax = frf
        .magnitude
        .iter()
        .flatten()
        .chain(frf.rigid.iter())
        .map(|v| v.abs())
        .fold(0.0, f64::max)
        .max(1e-9)
        * 1.05;
    let px = |f: f64| left + (f - fmin) / (fmax - fmin) * (w - left - right);
    let py = |a: f64| h - bottom - a / amax * (h - top - bottom);
    let colours = [
        "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b",
    ];
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="13">"#
    );
    let _ = writeln!(s, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = writeln!(
        s,
        r#"<text x="{left}" y="24" font-size="15">{}</text>"#,
        title.replace('&', "&amp;").replace('<', "&lt;")
    );
    let (x0, x1, y0, y1) = (px(fmin), px(fmax), py(0.0), py(amax));
    let _ = writeln!(
        s,
        r##"<rect x="{x0}" y="{y1}" width="{}" height="{}" fill="none" stroke="#333"/>"##,
        x1 - x0,
        y0 - y1
    );
    let step = nice_step(fmax - fmin);
    let mut f = (fmin / step).ceil() * step;
    while f <= fmax + 1e-9 {
        let x = px(f);
        let _ = writeln!(
            s,
            r##"<line x1="{x:.1}" y1="{y0}" x2="{x:.1}" y2="{y1}" stroke="#ddd"/><text x="{x:.1}" y="{}" text-anchor="middle">{}</text>"##,
            y0 + 18.0,
            trim(f)
        );
        f += step;
    }
    let astep = nice_step(amax);
    let mut a = 0.0;
    while a <= amax + 1e-9 {
        let y = py(a);
        let _ = writeln!(
            s,
            r##"<line x1="{x0}" y1="{y:.1}" x2="{x1}" y2="{y:.1}" stroke="#ddd"/><text x="{}" y="{:.1}" text-anchor="end">{}</text>"##,
            x0 - 6.0,
            y + 4.0,
            trim(a)
        );
        a += astep;
    }
    let _ = writeln!(
        s,
        r#"<text x="{}" y="{}" text-anchor="middle">frequency (Hz)</text>"#,
        0.5 * (x0 + x1),
        h - 12.0
    );
    let _ = writeln!(
        s,
        r#"<text x="18" y="{}" transform="rotate(-90 18 {})" text-anchor="middle">vertical acceleration (m/s²)</text>"#,
        0.5 * (y0 + y1),
        0.5 * (y0 + y1)
    );
    for (i, name) in frf.stations.iter().enumerate() {
        let c = colours[i % colours.len()];
        let pts: Vec<String> = frf
            .freq_hz
            .iter()
            .zip(&frf.magnitude[i])
            .map(|(f, a)| format!("{:.2},{:.2}", px(*f), py(*a)))
            .collect();
        let _ = writeln!(
            s,
            r#"<polyline fill="none" stroke="{c}" stroke-width="1.6" points="{}"/>"#,
            pts.join(" ")
        );
        let yr = py(frf.rigid[i].abs());
        let _ = writeln!(
            s,
            r#"<line x1="{x0}" y1="{yr:.1}" x2="{x1}" y2="{yr:.1}" stroke="{c}" stroke-dasharray="6 4"/>"#
        );
        let ly = top + 20.0 + 36.0 * i as f64;
        let _ = writeln!(
            s,
            r#"<line x1="{}" y1="{ly}" x2="{}" y2="{ly}" stroke="{c}" stroke-width="2"/><text x="{}" y="{}">{name}</text>"#,
            x1 + 12.0,
            x1 + 36.0,
            x1 + 42.0,
            ly + 4.0
        );
        let _ = writeln!(
            s,
            r#"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="{c}" stroke-dasharray="6 4"/><text x="{}" y="{}">rigid {:.2}</text>"#,
            x1 + 12.0,
            ly + 16.0,
            x1 + 36.0,
            ly + 16.0,
            x1 + 42.0,
            ly + 20.0,
            frf.rigid[i]
        );
    }
    s.push_str("</svg>\n");
    s
}

fn nice_step(range: f64) -> f64 {
    let raw = range / 8.0;
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|s| *s >= raw)
        .unwrap_or(10.0 * p)
}

fn trim(v: f64) -> String {
    let t = format!("{v:.3}");
    t.trim_end_matches('0').trim_end_matches('.').to_string()
}
