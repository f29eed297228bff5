//! A mode shape → an SVG of its top (x–y) and side (x–z) views: the
//! undeformed stick model dashed in grey, the deformed one in red, scaled
//! so the largest translation is 8 % of the aircraft's length; each view
//! with axes in metres and a scale bar, a legend column on the right.
//!
//! Invariants: both views share one scale, equal on both axes of a view, and
//! every drawn line (deformed or not) lies inside its view's panel
//! (`panel-0`, `panel-1`), as do the axes, ticks and scale bar.

use super::axis;
use super::svg::{text_width, Anchor, LineStyle, Svg};
use crate::airframe::analysis::{Analysis, Mode};

/// Largest translation drawn, as a fraction of the model's length.
const AMPLITUDE: f64 = 0.08;
/// Plot width and the tallest view, pixels.
const PLOT_W: f64 = 760.0;
const MAX_VIEW_H: f64 = 560.0;
/// Margins inside a panel: left (ticks, axis title), right, top (title), bottom.
const MARGIN: (f64, f64, f64, f64) = (80.0, 24.0, 34.0, 62.0);
const LEFT: f64 = 20.0;
const LEGEND_W: f64 = 250.0;

const UNDEFORMED: LineStyle = LineStyle {
    colour: "#8a8a8a",
    width: 1.6,
    dash: "6 4",
};
const DEFORMED: LineStyle = LineStyle {
    colour: "#d62728",
    width: 2.4,
    dash: "",
};

/// One element as its (start, end) points.
type Segment = ([f64; 3], [f64; 3]);

/// The model's lines, undeformed then deformed.
type Lines = (Vec<Segment>, Vec<Segment>);

fn lines(a: &Analysis, mode: &Mode) -> (Lines, f64) {
    let s = &a.mesh.structure;
    let (lo, hi) = extent(s.nodes.iter().copied());
    let length = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-9);
    let umax = mode
        .nodes
        .iter()
        .map(|u| (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt())
        .fold(0.0, f64::max);
    let amp = if umax > 0.0 {
        AMPLITUDE * length / umax
    } else {
        0.0
    };
    let moved = |n: usize| {
        let (p, u) = (s.nodes[n], mode.nodes[n]);
        [p[0] + amp * u[0], p[1] + amp * u[1], p[2] + amp * u[2]]
    };
    let undeformed = s
        .elements
        .iter()
        .map(|e| (s.nodes[e.nodes[0]], s.nodes[e.nodes[1]]))
        .collect();
    let deformed = s
        .elements
        .iter()
        .map(|e| (moved(e.nodes[0]), moved(e.nodes[1])))
        .collect();
    ((undeformed, deformed), amp)
}

fn extent(points: impl Iterator<Item = [f64; 3]>) -> ([f64; 3], [f64; 3]) {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in points {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    for k in 0..3 {
        if !lo[k].is_finite() {
            (lo[k], hi[k]) = (0.0, 1.0);
        }
        if hi[k] - lo[k] < 1e-9 {
            (lo[k], hi[k]) = (lo[k] - 0.5, hi[k] + 0.5);
        }
    }
    (lo, hi)
}

/// One view: axes (horizontal, vertical) and its data bounds, padded.
struct View {
    h: usize,
    v: usize,
    lo: (f64, f64),
    hi: (f64, f64),
    title: &'static str,
}

/// The SVG document of one mode (`number` counts from 1).
pub fn mode_shape(a: &Analysis, mode: &Mode, number: usize) -> String {
    let ((undeformed, deformed), amp) = lines(a, mode);
    let all = undeformed
        .iter()
        .chain(&deformed)
        .flat_map(|(p, q)| [*p, *q]);
    let (lo, hi) = extent(all);
    let pad = |k: usize| 0.04 * (hi[0] - lo[0]).max(hi[k] - lo[k]);
    let view = |h: usize, v: usize, title| View {
        h,
        v,
        lo: (lo[h] - pad(h), lo[v] - pad(v)),
        hi: (hi[h] + pad(h), hi[v] + pad(v)),
        title,
    };
    let views = [
        view(0, 1, "top view (x, y)"),
        view(0, 2, "side view (x, z)"),
    ];
    // One scale for both views, metres → pixels, equal on both axes.
    let scale = views
        .iter()
        .map(|w| (PLOT_W / (w.hi.0 - w.lo.0)).min(MAX_VIEW_H / (w.hi.1 - w.lo.1)))
        .fold(f64::INFINITY, f64::min);
    let heights: Vec<f64> = views
        .iter()
        .map(|w| (w.hi.1 - w.lo.1) * scale + MARGIN.2 + MARGIN.3)
        .collect();
    let plot_w = views
        .iter()
        .map(|w| (w.hi.0 - w.lo.0) * scale)
        .fold(0.0, f64::max);
    let panel_w = plot_w.max(300.0) + MARGIN.0 + MARGIN.1;
    let (w, h) = (
        LEFT + panel_w + LEGEND_W,
        50.0 + heights.iter().sum::<f64>() + 10.0,
    );
    let mut svg = Svg::new(w, h);
    let title = format!(
        "Mode {number}: {:.3} Hz, {}",
        mode.frequency_hz, mode.description
    );
    svg.bold(LEFT, 30.0, 18.0, Anchor::Start, &title);
    let mut top = 50.0;
    for (p, v) in views.iter().enumerate() {
        let panel = (LEFT, top, panel_w, heights[p]);
        draw_view(&mut svg, p, v, panel, scale, (&undeformed, &deformed));
        top += heights[p];
    }
    legend(&mut svg, (LEFT + panel_w + 14.0, 50.0), number, amp);
    svg.finish()
}

/// A view's panel: frame, axes with ticks in metres, both shapes, scale bar.
fn draw_view(
    svg: &mut Svg,
    p: usize,
    v: &View,
    (x, y, w, h): (f64, f64, f64, f64),
    scale: f64,
    (undeformed, deformed): (&[Segment], &[Segment]),
) {
    let (x0, y1) = (x + MARGIN.0, y + h - MARGIN.3);
    let px = |m: f64| x0 + (m - v.lo.0) * scale;
    let py = |m: f64| y1 - (m - v.lo.1) * scale;
    let (x1, y0) = (px(v.hi.0), py(v.hi.1));
    svg.open(&format!("panel-{p}"));
    svg.rect(x, y, w, h, "none", "#bbbbbb");
    svg.close();
    svg.text(x0, y + 22.0, 16.0, Anchor::Start, v.title);
    svg.open(&format!("plot-{p}"));
    svg.rect(x0, y0, x1 - x0, y1 - y0, "none", "#444444");
    svg.close();
    svg.open(&format!("xticks-{p}"));
    for (t, l) in axis::ticks(v.lo.0, v.hi.0) {
        svg.line((px(t), y1), (px(t), y1 + 5.0), "#444444", 1.0);
        svg.text(px(t), y1 + 20.0, 14.0, Anchor::Middle, &l);
    }
    svg.close();
    svg.open(&format!("yticks-{p}"));
    for (t, l) in axis::ticks(v.lo.1, v.hi.1) {
        svg.line((x0 - 5.0, py(t)), (x0, py(t)), "#444444", 1.0);
        svg.text(x0 - 8.0, py(t) + 5.0, 14.0, Anchor::End, &l);
    }
    svg.close();
    let names = ["x", "y", "z"];
    svg.open(&format!("xlabel-{p}"));
    svg.text(
        (x0 + x1) / 2.0,
        y1 + 42.0,
        15.0,
        Anchor::Middle,
        &format!("{}, m", names[v.h]),
    );
    svg.close();
    svg.open(&format!("ylabel-{p}"));
    svg.text_up(
        x0 - 52.0,
        (y0 + y1) / 2.0,
        15.0,
        &format!("{}, m", names[v.v]),
    );
    svg.close();
    svg.open(&format!("shape-{p}"));
    for (style, set) in [(&UNDEFORMED, undeformed), (&DEFORMED, deformed)] {
        for (a, b) in set {
            let pts = [(px(a[v.h]), py(a[v.v])), (px(b[v.h]), py(b[v.v]))];
            svg.polyline(&pts, style);
        }
    }
    svg.close();
    scale_bar(svg, p, (x1, y1), (x1 - x0, scale));
}

/// A bar of a round length below the plot's right end, beside the x title.
fn scale_bar(svg: &mut Svg, p: usize, (x1, y1): (f64, f64), (plot_w, scale): (f64, f64)) {
    let len = axis::nice_step(0.9 * plot_w / scale);
    let (bx, by) = (x1 - len * scale, y1 + 38.0);
    svg.open(&format!("scale-{p}"));
    svg.line((bx, by), (bx + len * scale, by), "#222222", 3.0);
    svg.line((bx, by - 5.0), (bx, by + 5.0), "#222222", 1.5);
    svg.line(
        (bx + len * scale, by - 5.0),
        (bx + len * scale, by + 5.0),
        "#222222",
        1.5,
    );
    let l = format!("{} m", axis::label(len, len));
    svg.text(bx - 8.0, by + 5.0, 14.0, Anchor::End, &l);
    svg.close();
}

fn legend(svg: &mut Svg, (x, y): (f64, f64), number: usize, amp: f64) {
    let rows = [
        (Some(&UNDEFORMED), "undeformed".to_string()),
        (Some(&DEFORMED), format!("mode {number}, deformed")),
        (None, format!("translations × {}", round3(amp))),
        (None, "(largest = 8 % of the length)".to_string()),
    ];
    let w = rows
        .iter()
        .map(|r| text_width(&r.1, 14.0))
        .fold(0.0, f64::max)
        + 70.0;
    svg.open("legend-0");
    svg.rect(
        x,
        y,
        w.min(LEGEND_W - 20.0),
        12.0 + 24.0 * rows.len() as f64,
        "white",
        "#888888",
    );
    for (i, (style, text)) in rows.iter().enumerate() {
        let ry = y + 18.0 + 24.0 * i as f64;
        if let Some(s) = style {
            svg.polyline(&[(x + 10.0, ry), (x + 50.0, ry)], s);
            svg.text(x + 58.0, ry + 5.0, 14.0, Anchor::Start, text);
        } else {
            svg.text(x + 10.0, ry + 5.0, 13.0, Anchor::Start, text);
        }
    }
    svg.close();
}

/// A factor to three significant digits.
fn round3(v: f64) -> String {
    if v <= 0.0 || !v.is_finite() {
        return "0".into();
    }
    let e = v.log10().floor();
    let step = 10f64.powf(e - 2.0);
    axis::label((v / step).round() * step, step)
}
