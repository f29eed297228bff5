//! A mode shape drawn in top (x–y) and side (x–z) views: the undeformed
//! stick model in grey, the deformed one in colour, scaled so the largest
//! translation is 8 % of the aircraft's length.

use std::fmt::Write;

use crate::airframe::analysis::{Analysis, Mode};

/// The SVG document of one mode (`number` counts from 1).
pub fn mode_shape(a: &Analysis, mode: &Mode, number: usize) -> String {
    let s = &a.mesh.structure;
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in &s.nodes {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let length = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-9);
    let umax = mode
        .nodes
        .iter()
        .map(|u| (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt())
        .fold(0.0, f64::max);
    let amp = if umax > 0.0 {
        0.08 * length / umax
    } else {
        0.0
    };
    let (w, view_h, pad) = (900.0, 420.0, 40.0);
    let scale = (w - 2.0 * pad) / length;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="14">"#,
        h = 2.0 * view_h + 40.0
    );
    let _ = writeln!(
        out,
        r#"<text x="{pad}" y="24">Mode {number}: {:.3} Hz, {}</text>"#,
        mode.frequency_hz,
        escape(&mode.description)
    );
    // (horizontal axis, vertical axis, title, top of the view)
    let views = [
        (0usize, 1usize, "top view (x, y)", 40.0),
        (0, 2, "side view (x, z)", 40.0 + view_h),
    ];
    for (hx, vy, title, top) in views {
        let mid = 0.5 * (lo[vy] + hi[vy]);
        let px = |p: f64| pad + (p - lo[0]) * scale;
        let py = |p: f64| top + view_h / 2.0 - (p - mid) * scale;
        let _ = writeln!(out, r#"<text x="{pad}" y="{}">{title}</text>"#, top + 18.0);
        for (colour, k) in [("#bbbbbb", 0.0), ("#d62728", amp)] {
            for e in &s.elements {
                let [a0, b0] = e.nodes;
                let pa = s.nodes[a0];
                let pb = s.nodes[b0];
                let (ua, ub) = (mode.nodes[a0], mode.nodes[b0]);
                let _ = writeln!(
                    out,
                    r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{colour}" stroke-width="2"/>"#,
                    px(pa[hx] + k * ua[hx]),
                    py(pa[vy] + k * ua[vy]),
                    px(pb[hx] + k * ub[hx]),
                    py(pb[vy] + k * ub[vy]),
                );
            }
        }
    }
    out.push_str("</svg>\n");
    out
}

fn escape(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
