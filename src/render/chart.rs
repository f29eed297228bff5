//! Line charts: a [`Figure`] of stacked panels of named curves in SI values →
//! one SVG document, each axis in engineering units ([`super::axis`]), the
//! legend in a column right of the plots.
//!
//! Invariants: the legend column lies right of every plot area, so no legend
//! covers data; every vertex drawn lies inside its plot area (values outside
//! a fixed range are clamped to its edge); curve `i` of a panel has
//! [`curve_style`]`(i)`.

use super::axis::{self, Display, Quantity};
use super::svg::{curve_style, text_width, Anchor, Svg};

/// One axis: its title (the unit is appended), quantity and scale.
#[derive(Debug, Clone)]
pub struct Axis {
    pub title: String,
    pub quantity: Quantity,
    /// Logarithmic (decades labelled); values must be positive.
    pub log: bool,
    /// A fixed range in SI values, else the data's, padded.
    pub range: Option<(f64, f64)>,
    /// A fixed tick step in display units, else a 1–2–5 step.
    pub step: Option<f64>,
}

impl Axis {
    /// A linear axis over the data.
    pub fn new(title: &str, quantity: Quantity) -> Axis {
        Axis {
            title: title.to_string(),
            quantity,
            log: false,
            range: None,
            step: None,
        }
    }
}

/// A marker drawn on a curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MarkerKind {
    Cross,
    Circle,
}

/// One named curve in SI values, with markers at (x, y).
#[derive(Debug, Clone)]
pub struct Curve {
    pub name: String,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub markers: Vec<(f64, f64, MarkerKind)>,
}

impl Curve {
    pub fn new(name: &str, x: Vec<f64>, y: Vec<f64>) -> Curve {
        Curve {
            name: name.to_string(),
            x,
            y,
            markers: Vec::new(),
        }
    }
}

/// One plot area with its axes and curves; `legend` lists its curves.
#[derive(Debug, Clone)]
pub struct Panel {
    pub title: String,
    pub x: Axis,
    pub y: Axis,
    pub curves: Vec<Curve>,
    pub legend: bool,
}

/// Stacked panels under a title, with marker keys and notes in the legend
/// column of the first panel.
#[derive(Debug, Clone)]
pub struct Figure {
    pub title: String,
    pub panels: Vec<Panel>,
    pub keys: Vec<(MarkerKind, String)>,
    pub notes: Vec<String>,
    /// Plot area width and each panel's plot height, pixels.
    pub plot_size: (f64, f64),
}

const LEFT: f64 = 100.0;
const TOP: f64 = 44.0;
const PANEL_TITLE: f64 = 28.0;
const BELOW: f64 = 62.0;
const TICK_FONT: f64 = 15.0;
const LABEL_FONT: f64 = 17.0;
const LEGEND_FONT: f64 = 15.0;
const ROW: f64 = 24.0;

/// The mapping of one axis from SI values to pixels.
struct Scale {
    display: Display,
    log: bool,
    lo: f64,
    hi: f64,
    px: (f64, f64),
}

impl Scale {
    fn new(axis: &Axis, values: &[f64], px: (f64, f64)) -> Scale {
        let finite = values.iter().copied().filter(|v| v.is_finite());
        let finite: Vec<f64> = if axis.log {
            finite.filter(|v| *v > 0.0).collect()
        } else {
            finite.collect()
        };
        let (dlo, dhi) = match axis.range {
            Some(r) => r,
            None => finite
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                    (a.min(*v), b.max(*v))
                }),
        };
        let (dlo, dhi) = if dlo.is_finite() {
            (dlo, dhi)
        } else {
            (0.0, 1.0)
        };
        let display = axis::display(&axis.quantity, dlo.abs().max(dhi.abs()));
        let (mut lo, mut hi) = (dlo * display.factor, dhi * display.factor);
        if axis.log {
            (lo, hi) = (lo.max(1e-300).log10(), hi.max(1e-300).log10());
        }
        if hi - lo <= 1e-12 * (1.0 + hi.abs()) {
            let d = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
            (lo, hi) = (lo - d, hi + d);
        } else if axis.range.is_none() && !axis.log {
            let pad = 0.04 * (hi - lo);
            (lo, hi) = (lo - pad, hi + pad);
        }
        Scale {
            display,
            log: axis.log,
            lo,
            hi,
            px,
        }
    }

    /// Pixel position of an SI value, clamped to the axis.
    fn map(&self, v: f64) -> f64 {
        let d = v * self.display.factor;
        let t = if self.log { d.max(1e-300).log10() } else { d };
        let f = ((t - self.lo) / (self.hi - self.lo)).clamp(0.0, 1.0);
        let f = if f.is_nan() { 0.0 } else { f };
        self.px.0 + f * (self.px.1 - self.px.0)
    }

    /// (pixel, label, major) of the ticks and grid lines.
    fn ticks(&self, step: Option<f64>) -> Vec<(f64, String, bool)> {
        let at = |t: f64| self.px.0 + (t - self.lo) / (self.hi - self.lo) * (self.px.1 - self.px.0);
        if self.log {
            return log_ticks(self.lo, self.hi)
                .into_iter()
                .map(|(t, l, major)| (at(t), l, major))
                .collect();
        }
        let step = step.unwrap_or_else(|| axis::nice_step(self.hi - self.lo));
        axis::multiples(self.lo, self.hi, step)
            .into_iter()
            .map(|v| (at(v), axis::label(v, step), true))
            .collect()
    }
}

/// Decades (labelled) and 2…9 × 10ⁿ (grid only) between log10 bounds.
fn log_ticks(lo: f64, hi: f64) -> Vec<(f64, String, bool)> {
    let mut out = Vec::new();
    let mut e = lo.floor() as i32;
    while (e as f64) <= hi + 1e-9 {
        let d = 10f64.powi(e);
        if e as f64 >= lo - 1e-9 {
            let decimals = (-e).max(0) as usize;
            out.push((e as f64, format!("{d:.decimals$}"), true));
        }
        for m in 2..10 {
            let t = (d * m as f64).log10();
            if t > lo && t < hi {
                out.push((t, String::new(), false));
            }
        }
        e += 1;
    }
    out
}

/// Legend column width for the longest entry of the figure.
fn legend_width(fig: &Figure) -> f64 {
    let names = fig
        .panels
        .iter()
        .flat_map(|p| p.curves.iter().map(|c| &c.name));
    let keys = fig.keys.iter().map(|k| &k.1).chain(&fig.notes);
    let longest = names
        .chain(keys)
        .map(|t| text_width(t, LEGEND_FONT))
        .fold(0.0, f64::max);
    (longest + 80.0).max(170.0)
}

/// A figure of one panel, with a legend, at the standard plot size.
pub fn one_panel(title: &str, x: Axis, y: Axis, curves: Vec<Curve>) -> String {
    render(&Figure {
        title: title.to_string(),
        panels: vec![Panel {
            title: String::new(),
            x,
            y,
            curves,
            legend: true,
        }],
        keys: Vec::new(),
        notes: Vec::new(),
        plot_size: (720.0, 420.0),
    })
}

/// The figure as an SVG document.
pub fn render(fig: &Figure) -> String {
    let (pw, ph) = fig.plot_size;
    let lw = legend_width(fig);
    let w = LEFT + pw + 30.0 + lw;
    let panel_h = PANEL_TITLE + ph + BELOW;
    let h = TOP + panel_h * fig.panels.len().max(1) as f64;
    let mut svg = Svg::new(w, h);
    svg.bold(LEFT, 28.0, 20.0, Anchor::Start, &fig.title);
    for (p, panel) in fig.panels.iter().enumerate() {
        let top = TOP + panel_h * p as f64 + PANEL_TITLE;
        let area = (LEFT, top, pw, ph);
        draw_panel(&mut svg, p, panel, area);
        let lx = LEFT + pw + 30.0;
        if panel.legend || (p == 0 && !fig.keys.is_empty()) {
            let keys: &[(MarkerKind, String)] = if p == 0 { &fig.keys } else { &[] };
            let notes: &[String] = if p == 0 { &fig.notes } else { &[] };
            draw_legend(&mut svg, p, panel, keys, notes, (lx, top, lw - 10.0));
        }
    }
    svg.finish()
}

/// One panel: frame, grid, ticks, axis titles, curves, markers.
fn draw_panel(svg: &mut Svg, p: usize, panel: &Panel, (x0, y0, pw, ph): (f64, f64, f64, f64)) {
    let xs: Vec<f64> = panel
        .curves
        .iter()
        .flat_map(|c| c.x.iter().copied())
        .collect();
    let ys: Vec<f64> = panel
        .curves
        .iter()
        .flat_map(|c| c.y.iter().copied())
        .collect();
    let sx = Scale::new(&panel.x, &xs, (x0, x0 + pw));
    let sy = Scale::new(&panel.y, &ys, (y0 + ph, y0));
    if !panel.title.is_empty() {
        svg.text(x0, y0 - 9.0, LABEL_FONT, Anchor::Start, &panel.title);
    }
    let xt = sx.ticks(panel.x.step);
    let yt = sy.ticks(panel.y.step);
    for (t, _, major) in &xt {
        let c = if *major { "#d0d0d0" } else { "#ececec" };
        svg.line((*t, y0), (*t, y0 + ph), c, 1.0);
    }
    for (t, _, major) in &yt {
        let c = if *major { "#d0d0d0" } else { "#ececec" };
        svg.line((x0, *t), (x0 + pw, *t), c, 1.0);
    }
    svg.open(&format!("plot-{p}"));
    svg.rect(x0, y0, pw, ph, "none", "#444444");
    svg.close();
    svg.open(&format!("xticks-{p}"));
    for (t, l, _) in xt.iter().filter(|t| !t.1.is_empty()) {
        svg.line((*t, y0 + ph), (*t, y0 + ph + 5.0), "#444444", 1.0);
        svg.text(*t, y0 + ph + 21.0, TICK_FONT, Anchor::Middle, l);
    }
    svg.close();
    svg.open(&format!("yticks-{p}"));
    for (t, l, _) in yt.iter().filter(|t| !t.1.is_empty()) {
        svg.line((x0 - 5.0, *t), (x0, *t), "#444444", 1.0);
        svg.text(x0 - 8.0, *t + 5.0, TICK_FONT, Anchor::End, l);
    }
    svg.close();
    svg.open(&format!("xlabel-{p}"));
    let xl = format!("{}, {}", panel.x.title, sx.display.unit);
    svg.text(
        x0 + pw / 2.0,
        y0 + ph + 46.0,
        LABEL_FONT,
        Anchor::Middle,
        &xl,
    );
    svg.close();
    svg.open(&format!("ylabel-{p}"));
    let yl = format!("{}, {}", panel.y.title, sy.display.unit);
    svg.text_up(x0 - 72.0, y0 + ph / 2.0, LABEL_FONT, &yl);
    svg.close();
    draw_curves(svg, p, panel, &sx, &sy);
}

fn draw_curves(svg: &mut Svg, p: usize, panel: &Panel, sx: &Scale, sy: &Scale) {
    for (i, c) in panel.curves.iter().enumerate() {
        let pts: Vec<(f64, f64)> =
            c.x.iter()
                .zip(&c.y)
                .filter(|(x, y)| x.is_finite() && !y.is_nan() && (!sx.log || **x > 0.0))
                .map(|(x, y)| (sx.map(*x), sy.map(*y)))
                .collect();
        svg.open(&format!("curve-{p}-{i}"));
        svg.polyline(&pts, &curve_style(i));
        svg.close();
    }
    // Markers over all curves, so that none hides under a later line.
    for (i, c) in panel.curves.iter().enumerate() {
        let colour = curve_style(i).colour;
        svg.open(&format!("markers-{p}-{i}"));
        for (x, y, kind) in &c.markers {
            let at = (sx.map(*x), sy.map(*y));
            marker(svg, at, *kind, colour);
        }
        svg.close();
    }
}

fn marker(svg: &mut Svg, at: (f64, f64), kind: MarkerKind, colour: &str) {
    match kind {
        MarkerKind::Cross => svg.cross(at, 6.0, colour, 2.5),
        MarkerKind::Circle => svg.circle(at, 6.0, colour, 2.5),
    }
}

/// The legend of panel `p` in the column at (x, y), `w` wide, framed.
fn draw_legend(
    svg: &mut Svg,
    p: usize,
    panel: &Panel,
    keys: &[(MarkerKind, String)],
    notes: &[String],
    (x, y, w): (f64, f64, f64),
) {
    let curves = if panel.legend { panel.curves.len() } else { 0 };
    let rows = curves + keys.len() + notes.len();
    let h = 12.0 + ROW * rows as f64;
    svg.open(&format!("legend-{p}"));
    svg.rect(x, y, w, h, "white", "#888888");
    let mut row_y = y + 6.0 + ROW / 2.0;
    for (i, c) in panel.curves.iter().enumerate().take(curves) {
        let s = curve_style(i);
        svg.polyline(&[(x + 10.0, row_y), (x + 52.0, row_y)], &s);
        svg.text(x + 60.0, row_y + 5.0, LEGEND_FONT, Anchor::Start, &c.name);
        row_y += ROW;
    }
    for (kind, text) in keys {
        marker(svg, (x + 31.0, row_y), *kind, "#222222");
        svg.text(x + 60.0, row_y + 5.0, LEGEND_FONT, Anchor::Start, text);
        row_y += ROW;
    }
    for note in notes {
        svg.text(x + 10.0, row_y + 5.0, 13.0, Anchor::Start, note);
        row_y += ROW;
    }
    svg.close();
}
