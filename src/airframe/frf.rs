//! Acceleration frequency responses of the free airframe to forces at
//! named points (Section 4.2, Figure 4.3), from a [`ModalBasis`]: the rigid
//! body (heave, pitch, roll about the CG) plus the flexible modes with
//! their damping, and the rigid-airframe level of Eq. 4.1.

use std::fmt::Write;

use num_complex::Complex64;

use super::geom::{self, V3};
use super::modal::ModalBasis;

/// Eq. 4.1: vertical acceleration at `x_ref` of a rigid aircraft under a
/// vertical force `f` at `x_f` (heave plus pitch about the CG).
pub fn eq_4_1(f: f64, mass: f64, x_cg: f64, x_f: f64, iyy: f64, x_ref: f64) -> f64 {
    f * (1.0 / mass + (x_cg - x_f) * (x_cg - x_ref) / iyy)
}

/// Rigid-body acceleration (m/s², global) at `at` under forces `(point, force)`.
pub fn rigid_acceleration(b: &ModalBasis, forces: &[(V3, V3)], at: V3) -> V3 {
    let mut f = [0.0; 3];
    let mut moment = [0.0; 3];
    for (p, force) in forces {
        f = geom::add(f, *force);
        moment = geom::add(moment, geom::cross(geom::sub(*p, b.cg_m), *force));
    }
    // I α = M through the inertia's Cholesky factor (it is positive
    // definite for any real airframe; a degenerate one gets no rotation).
    let inertia = nalgebra::Matrix3::from_fn(|i, j| b.inertia[i][j]);
    let alpha = inertia
        .cholesky()
        .map(|c| c.solve(&nalgebra::Vector3::from(moment)).into())
        .unwrap_or([0.0; 3]);
    geom::add(
        geom::scale(f, 1.0 / b.mass_kg),
        geom::cross(alpha, geom::sub(at, b.cg_m)),
    )
}

/// Complex vertical acceleration at point `s` (index into the basis points)
/// for vertical forces `(point index, N)` at frequency `f_hz`.
pub fn vertical(b: &ModalBasis, forces: &[(usize, f64)], s: usize, f_hz: f64) -> Complex64 {
    let loads: Vec<(V3, V3)> = forces
        .iter()
        .map(|&(i, fz)| (b.points[i].at_m, [0.0, 0.0, fz]))
        .collect();
    let mut a = Complex64::new(rigid_acceleration(b, &loads, b.points[s].at_m)[2], 0.0);
    let w = 2.0 * std::f64::consts::PI * f_hz;
    for m in &b.modes {
        let wr = 2.0 * std::f64::consts::PI * m.frequency_hz;
        let gen: f64 = forces.iter().map(|&(i, fz)| m.shape[i][2] * fz).sum();
        let den = Complex64::new(wr * wr - w * w, 2.0 * m.damping * wr * w);
        a += Complex64::new(-w * w * m.shape[s][2] * gen, 0.0) / den;
    }
    a
}

/// Magnitudes (m/s²) at each station over a frequency grid, and the rigid level.
#[derive(Debug, Clone)]
pub struct Frf {
    pub freq_hz: Vec<f64>,
    pub stations: Vec<String>,
    /// `[station][frequency]`.
    pub magnitude: Vec<Vec<f64>>,
    /// Rigid-airframe acceleration per station.
    pub rigid: Vec<f64>,
}

/// The vertical-acceleration FRF at `stations` for forces at `force_points`.
pub fn compute(
    b: &ModalBasis,
    forces: &[(usize, f64)],
    stations: &[usize],
    freq_hz: &[f64],
) -> Frf {
    let rigid_b = b.rigid();
    Frf {
        freq_hz: freq_hz.to_vec(),
        stations: stations.iter().map(|&s| b.points[s].name.clone()).collect(),
        magnitude: stations
            .iter()
            .map(|&s| {
                freq_hz
                    .iter()
                    .map(|&f| vertical(b, forces, s, f).norm())
                    .collect()
            })
            .collect(),
        rigid: stations
            .iter()
            .map(|&s| vertical(&rigid_b, forces, s, 1.0).re)
            .collect(),
    }
}

impl Frf {
    /// CSV: frequency, then each station's magnitude and rigid level.
    pub fn csv(&self) -> String {
        let mut s = String::from("frequency_hz");
        for n in &self.stations {
            let _ = write!(s, ",{n}_m_s2,{n}_rigid_m_s2");
        }
        s.push('\n');
        for (k, f) in self.freq_hz.iter().enumerate() {
            let _ = write!(s, "{f}");
            for (i, _) in self.stations.iter().enumerate() {
                let _ = write!(s, ",{},{}", self.magnitude[i][k], self.rigid[i]);
            }
            s.push('\n');
        }
        s
    }

    /// A linear plot: one curve per station, its rigid level dashed.
    pub fn svg(&self, title: &str) -> String {
        let (w, h, left, right, top, bottom) = (900.0, 520.0, 70.0, 160.0, 40.0, 50.0);
        let fmax = self.freq_hz.iter().copied().fold(0.0, f64::max).max(1e-9);
        let fmin = self.freq_hz.first().copied().unwrap_or(0.0).min(0.0);
        let amax = self
            .magnitude
            .iter()
            .flatten()
            .chain(self.rigid.iter())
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
        for (i, name) in self.stations.iter().enumerate() {
            let c = colours[i % colours.len()];
            let pts: Vec<String> = self
                .freq_hz
                .iter()
                .zip(&self.magnitude[i])
                .map(|(f, a)| format!("{:.2},{:.2}", px(*f), py(*a)))
                .collect();
            let _ = writeln!(
                s,
                r#"<polyline fill="none" stroke="{c}" stroke-width="1.6" points="{}"/>"#,
                pts.join(" ")
            );
            let yr = py(self.rigid[i].abs());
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
                self.rigid[i]
            );
        }
        s.push_str("</svg>\n");
        s
    }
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
