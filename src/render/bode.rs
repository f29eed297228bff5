//! SVG rendering of a [`Bode`] with plotters: magnitude over phase on a
//! shared logarithmic frequency axis, a legend column on the right, poles
//! (×) and zeros (○) marked on the magnitude curves at their natural
//! frequencies. Text is `font-family="sans-serif"`, so no font is embedded.

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::bode::{interpolate, Bode, Root};

/// Canvas size in pixels with the narrowest legend column.
pub const SIZE: (u32, u32) = (1200, 860);

/// Narrowest legend column, pixels.
const LEGEND_W: u32 = 230;

/// Legend column width: wide enough for the longest name.
fn legend_width(bode: &Bode) -> u32 {
    let longest = bode
        .series
        .iter()
        .map(|s| s.name.chars().count())
        .max()
        .unwrap_or(0) as u32;
    LEGEND_W.max(75 + 11 * longest)
}

/// Deepest part of a notch shown below the highest magnitude, dB.
const MAX_SPAN_DB: f64 = 100.0;

/// A palette that stays distinguishable for ten curves (Tableau 10).
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// The colour of the `i`th curve.
fn colour(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Renders the diagram as an SVG document; `title` heads it.
pub fn render_svg(bode: &Bode, title: &str) -> Result<String, String> {
    let mut out = String::new();
    {
        let legend = legend_width(bode);
        let size = (SIZE.0 - LEGEND_W + legend, SIZE.1);
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        draw(&root, bode, title).map_err(|e| format!("plotting failed: {e}"))?;
        root.present()
            .map_err(|e| format!("plotting failed: {e}"))?;
    }
    Ok(out)
}

type Fallible = Result<(), Box<dyn std::error::Error>>;

/// Axis ranges: (magnitude dB, phase deg).
fn ranges(bode: &Bode) -> ((f64, f64), (f64, f64)) {
    let finite = |v: &f64| v.is_finite();
    let mags = bode.series.iter().flat_map(|s| s.magnitude_db.iter());
    let (lo, hi) = mags
        .filter(|v| finite(v))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let mag = if lo.is_finite() {
        let top = (hi / 10.0).ceil() * 10.0;
        let bottom = ((lo / 10.0).floor() * 10.0).max(top - MAX_SPAN_DB);
        let (bottom, top) = if top - bottom < 20.0 {
            let mid = ((top + bottom) / 20.0).round() * 10.0;
            (mid - 10.0, mid + 10.0)
        } else {
            (bottom, top)
        };
        // A little room so that the end ticks are inside and labelled.
        let pad = 0.02 * (top - bottom);
        (bottom - pad, top + pad)
    } else {
        (-20.0, 20.0)
    };
    let phases = bode.series.iter().flat_map(|s| s.phase_deg.iter());
    let (lo, hi) = phases
        .filter(|v| finite(v))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let phase = if lo.is_finite() {
        // The slack keeps −90.000000001° from widening the range by 45°.
        let bottom = ((lo + 1e-6) / 45.0).floor() * 45.0;
        let top = ((hi - 1e-6) / 45.0).ceil() * 45.0;
        let (bottom, top) = if top - bottom < 90.0 {
            let mid = (top + bottom) / 2.0;
            (mid - 45.0, mid + 45.0)
        } else {
            (bottom, top)
        };
        (bottom - 10.0, top + 10.0)
    } else {
        (-90.0, 90.0)
    };
    (mag, phase)
}

/// A frequency tick label: `0.1`, `1`, `10`, `1000`.
fn hz_label(v: &f64) -> String {
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

/// Minor (2…9 × 10ⁿ) and decade frequencies inside `[from, to]`.
fn log_grid_lines(from: f64, to: f64) -> (Vec<f64>, Vec<f64>) {
    let mut minor = Vec::new();
    let mut major = Vec::new();
    let mut e = from.log10().floor() as i32;
    while 10f64.powi(e) <= to * (1.0 + 1e-12) {
        let d = 10f64.powi(e);
        if d >= from * (1.0 - 1e-12) {
            major.push(d);
        }
        for m in 2..10 {
            let f = d * m as f64;
            if f > from && f < to {
                minor.push(f);
            }
        }
        e += 1;
    }
    (minor, major)
}

fn draw(root: &DrawingArea<SVGBackend<'_>, Shift>, bode: &Bode, title: &str) -> Fallible {
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 26).into_font())?;
    let (width, _) = root.dim_in_pixel();
    let (plots, legend) = root.split_horizontally(width - legend_width(bode));
    let (_, height) = plots.dim_in_pixel();
    let (upper, lower) = plots.split_vertically((height as f64 * 0.6) as u32);
    let f0 = *bode.frequency_hz.first().ok_or("no frequencies")?;
    let f1 = *bode.frequency_hz.last().ok_or("no frequencies")?;
    let (mag_range, phase_range) = ranges(bode);
    let (minor, major) = log_grid_lines(f0, f1);
    let axis_font = ("sans-serif", 22).into_font();
    let tick_font = ("sans-serif", 17).into_font();

    let mesh_bold = BLACK.mix(0.25);
    let mesh_light = BLACK.mix(0.07);

    // Magnitude panel.
    let mag_step = if mag_range.1 - mag_range.0 > 80.0 {
        20.0
    } else {
        10.0
    };
    let x_axis = || {
        (f0..f1)
            .log_scale()
            .with_key_points(major.clone())
            .with_light_points(minor.clone())
    };
    let mut mag = ChartBuilder::on(&upper)
        .margin_left(10)
        .margin_right(30)
        .margin_top(10)
        .margin_bottom(5)
        .x_label_area_size(32)
        .y_label_area_size(85)
        .build_cartesian_2d(
            x_axis(),
            Ticks::new(
                mag_range,
                multiples(mag_range, mag_step),
                multiples(mag_range, mag_step / 2.0),
            ),
        )?;
    mag.configure_mesh()
        .bold_line_style(mesh_bold)
        .light_line_style(mesh_light)
        .x_label_formatter(&hz_label)
        .y_label_formatter(&|v| format!("{v:.0}"))
        .y_desc("Magnitude, dB (20 log₁₀ |Q|, Q in kg/s)")
        .axis_desc_style(axis_font.clone())
        .label_style(tick_font.clone())
        .draw()?;
    let clamp = |v: f64| {
        if v.is_nan() {
            mag_range.0
        } else {
            v.clamp(mag_range.0, mag_range.1)
        }
    };
    for (i, s) in bode.series.iter().enumerate() {
        let c = colour(i);
        mag.draw_series(LineSeries::new(
            bode.frequency_hz
                .iter()
                .zip(&s.magnitude_db)
                .map(|(f, m)| (*f, clamp(*m))),
            c.stroke_width(2),
        ))?;
    }
    // Markers over all curves, so that none hides under a later line.
    for (i, s) in bode.series.iter().enumerate() {
        let c = colour(i);
        let at = |r: &Root| -> Option<(f64, f64)> {
            let f = r.frequency_hz;
            (f >= f0 && f <= f1)
                .then(|| interpolate(&bode.frequency_hz, &s.magnitude_db, f))
                .flatten()
                .map(|m| (f, clamp(m)))
        };
        let poles: Vec<(f64, f64)> = s.poles.iter().filter_map(at).collect();
        let zeros: Vec<(f64, f64)> = s.zeros.iter().filter_map(at).collect();
        mag.draw_series(
            poles
                .into_iter()
                .map(|p| Cross::new(p, 7, c.stroke_width(3))),
        )?;
        mag.draw_series(
            zeros
                .into_iter()
                .map(|p| Circle::new(p, 7, c.stroke_width(3))),
        )?;
    }

    // Phase panel.
    let span = phase_range.1 - phase_range.0;
    let step = if span > 800.0 {
        180.0
    } else if span > 400.0 {
        90.0
    } else {
        45.0
    };
    let mut ph = ChartBuilder::on(&lower)
        .margin_left(10)
        .margin_right(30)
        .margin_top(10)
        .margin_bottom(10)
        .x_label_area_size(60)
        .y_label_area_size(85)
        .build_cartesian_2d(
            x_axis(),
            Ticks::new(phase_range, multiples(phase_range, step), Vec::new()),
        )?;
    ph.configure_mesh()
        .bold_line_style(mesh_bold)
        .light_line_style(mesh_light)
        .x_label_formatter(&hz_label)
        .y_label_formatter(&|v| format!("{v:.0}"))
        .x_desc("Frequency, Hz")
        .y_desc("Phase, deg")
        .axis_desc_style(axis_font)
        .label_style(tick_font)
        .draw()?;
    for (i, s) in bode.series.iter().enumerate() {
        ph.draw_series(LineSeries::new(
            bode.frequency_hz
                .iter()
                .zip(&s.phase_deg)
                .map(|(f, p)| (*f, p.clamp(phase_range.0, phase_range.1))),
            colour(i).stroke_width(2),
        ))?;
    }

    draw_legend(&legend, bode)?;
    Ok(())
}

/// A linear axis with given bold (labelled) and light key points.
/// (`WithKeyPoints` over `RangedCoordf64` has no value formatter, so
/// `configure_mesh` rejects it.)
struct Ticks {
    inner: RangedCoordf64,
    bold: Vec<f64>,
    light: Vec<f64>,
}

impl Ticks {
    fn new(range: (f64, f64), bold: Vec<f64>, light: Vec<f64>) -> Ticks {
        Ticks {
            inner: (range.0..range.1).into(),
            bold,
            light,
        }
    }
}

impl Ranged for Ticks {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
}

/// Multiples of `step` inside `range`.
fn multiples(range: (f64, f64), step: f64) -> Vec<f64> {
    let lo = (range.0 / step - 1e-9).ceil() as i64;
    let hi = (range.1 / step + 1e-9).floor() as i64;
    (lo..=hi).map(|k| k as f64 * step).collect()
}

/// The legend column: one line per curve, then the marker key.
fn draw_legend(area: &DrawingArea<SVGBackend<'_>, Shift>, bode: &Bode) -> Fallible {
    let font = ("sans-serif", 19).into_font();
    let x0 = 10;
    let (_, height) = area.dim_in_pixel();
    let n = bode.series.len().max(1) as i32;
    let row = ((height as i32 - 300) / n).clamp(8, 30);
    let font = if row < 22 {
        ("sans-serif", (row as f64 * 0.8).max(7.0)).into_font()
    } else {
        font
    };
    let mut y = 30;
    area.draw(&Text::new(
        "Networks",
        (x0, y),
        ("sans-serif", 19).into_font().style(FontStyle::Bold),
    ))?;
    y += 34;
    for (i, s) in bode.series.iter().enumerate() {
        let c = colour(i);
        area.draw(&PathElement::new(
            vec![(x0, y), (x0 + 40, y)],
            c.stroke_width(3),
        ))?;
        area.draw(&Text::new(
            s.name.clone(),
            (x0 + 52, y - row / 3),
            font.clone(),
        ))?;
        y += row;
    }
    let font = ("sans-serif", 19).into_font();
    y += 20;
    area.draw(&Text::new(
        "Markers",
        (x0, y),
        font.clone().style(FontStyle::Bold),
    ))?;
    y += 34;
    area.draw(&Cross::new((x0 + 20, y), 7, BLACK.stroke_width(3)))?;
    area.draw(&Text::new("pole, |p|/2π", (x0 + 52, y - 10), font.clone()))?;
    y += 30;
    area.draw(&Circle::new((x0 + 20, y), 7, BLACK.stroke_width(3)))?;
    area.draw(&Text::new("zero, |z|/2π", (x0 + 52, y - 10), font))?;
    let small = ("sans-serif", 15).into_font().color(&BLACK.mix(0.7));
    y += 28;
    for line in [
        "at the natural frequency, in Hz,",
        "on the magnitude curve; roots",
        "at 0 Hz or out of range are",
        "not marked",
    ] {
        area.draw(&Text::new(line, (x0, y), small.clone()))?;
        y += 19;
    }
    Ok(())
}
