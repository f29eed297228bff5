//! A small SVG writer for the plots: shapes and text in pixel coordinates →
//! one SVG document on a white background, with the line styles of curves.
//!
//! Invariant: every style of [`curve_style`] has a WCAG contrast of at least
//! 3 : 1 against white, and the first [`PALETTE`]`.len()` styles differ
//! pairwise in colour and in dash pattern or width (widths repeat every 10
//! styles and dashes every 6, so both only every 30). Parts that a test reads are
//! wrapped in groups with ids (`curve-P-I`, `legend-P`, `plot-P`, `xticks-P`,
//! `yticks-P`, `xlabel-P`, `ylabel-P`, `colorbar-P`, `panel-P`), which a
//! renderer keeps. Text is `font-family="sans-serif"`; no font is embedded.

use std::fmt::Write;

/// Curve colours, each at least 3 : 1 against white (Tableau 10, the light
/// ones darkened, then six more), enough for Figure 5.5's fifteen curves.
pub const PALETTE: [&str; 16] = [
    "#1f77b4", "#c45a00", "#238b21", "#d62728", "#9467bd", "#8c564b", "#b8388f", "#0f7f8c",
    "#6b6b00", "#1b2a7a", "#5e3c99", "#a6611a", "#e7298a", "#35978f", "#7f3b08", "#666699",
];

/// Line widths, cycled: the first five narrowing steeply,
/// so a curve on top of an earlier one leaves it visible at both sides.
const WIDTHS: [f64; 10] = [3.6, 2.8, 2.2, 1.8, 1.5, 3.0, 2.5, 2.0, 1.6, 1.3];

/// Dash patterns, cycled (solid first).
const DASHES: [&str; 6] = ["", "9 4", "2 3", "12 4 2 4", "5 5", "14 3 2 3 2 3"];

/// How one curve is stroked.
#[derive(Debug, Clone, PartialEq)]
pub struct LineStyle {
    pub colour: &'static str,
    pub width: f64,
    pub dash: &'static str,
}

/// The style of the `i`th curve of a chart.
pub fn curve_style(i: usize) -> LineStyle {
    LineStyle {
        colour: PALETTE[i % PALETTE.len()],
        width: WIDTHS[i % WIDTHS.len()],
        dash: DASHES[i % DASHES.len()],
    }
}

/// Text anchoring.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Anchor {
    Start,
    Middle,
    End,
}

impl Anchor {
    fn as_str(self) -> &'static str {
        match self {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        }
    }
}

/// An SVG document being written.
pub struct Svg {
    out: String,
}

impl Svg {
    /// A `w` × `h` pixel document with a white background.
    pub fn new(w: f64, h: f64) -> Svg {
        let mut out = String::new();
        let _ = writeln!(
            out,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif">"#
        );
        let _ = writeln!(out, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
        Svg { out }
    }

    /// Opens a group with `id`.
    pub fn open(&mut self, id: &str) {
        let _ = writeln!(self.out, r#"<g id="{}">"#, escape(id));
    }

    /// Closes the innermost group.
    pub fn close(&mut self) {
        self.out.push_str("</g>\n");
    }

    /// Text at (x, y) (the baseline), `size` pixels; `bold` for headings.
    pub fn text(&mut self, x: f64, y: f64, size: f64, anchor: Anchor, text: &str) {
        let _ = writeln!(
            self.out,
            r#"<text x="{x:.1}" y="{y:.1}" font-size="{size}" text-anchor="{}">{}</text>"#,
            anchor.as_str(),
            escape(text)
        );
    }

    /// Bold text.
    pub fn bold(&mut self, x: f64, y: f64, size: f64, anchor: Anchor, text: &str) {
        let _ = writeln!(
            self.out,
            r#"<text x="{x:.1}" y="{y:.1}" font-size="{size}" font-weight="bold" text-anchor="{}">{}</text>"#,
            anchor.as_str(),
            escape(text)
        );
    }

    /// Text turned 90° anticlockwise about (x, y), centred there.
    pub fn text_up(&mut self, x: f64, y: f64, size: f64, text: &str) {
        let _ = writeln!(
            self.out,
            r#"<text x="{x:.1}" y="{y:.1}" font-size="{size}" text-anchor="middle" transform="rotate(-90 {x:.1} {y:.1})">{}</text>"#,
            escape(text)
        );
    }

    /// A straight line.
    pub fn line(&mut self, a: (f64, f64), b: (f64, f64), colour: &str, width: f64) {
        let _ = writeln!(
            self.out,
            r#"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{colour}" stroke-width="{width}"/>"#,
            a.0, a.1, b.0, b.1
        );
    }

    /// An open polyline in `style`.
    pub fn polyline(&mut self, pts: &[(f64, f64)], style: &LineStyle) {
        if pts.len() < 2 {
            return;
        }
        let p: Vec<String> = pts.iter().map(|(x, y)| format!("{x:.2},{y:.2}")).collect();
        let dash = if style.dash.is_empty() {
            String::new()
        } else {
            format!(r#" stroke-dasharray="{}""#, style.dash)
        };
        let _ = writeln!(
            self.out,
            r#"<polyline fill="none" stroke="{}" stroke-width="{}" stroke-linejoin="round"{dash} points="{}"/>"#,
            style.colour,
            style.width,
            p.join(" ")
        );
    }

    /// A rectangle; `fill` or `stroke` may be `none`.
    pub fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, fill: &str, stroke: &str) {
        let _ = writeln!(
            self.out,
            r#"<rect x="{x:.2}" y="{y:.2}" width="{:.2}" height="{:.2}" fill="{fill}" stroke="{stroke}"/>"#,
            w.max(0.0),
            h.max(0.0)
        );
    }

    /// A circle outline.
    pub fn circle(&mut self, c: (f64, f64), r: f64, colour: &str, width: f64) {
        let _ = writeln!(
            self.out,
            r#"<circle cx="{:.2}" cy="{:.2}" r="{r}" fill="none" stroke="{colour}" stroke-width="{width}"/>"#,
            c.0, c.1
        );
    }

    /// A × of half-size `r`.
    pub fn cross(&mut self, c: (f64, f64), r: f64, colour: &str, width: f64) {
        self.line((c.0 - r, c.1 - r), (c.0 + r, c.1 + r), colour, width);
        self.line((c.0 - r, c.1 + r), (c.0 + r, c.1 - r), colour, width);
    }

    /// The finished document.
    pub fn finish(mut self) -> String {
        self.out.push_str("</svg>\n");
        self.out
    }
}

/// `&`, `<` and `>` escaped for SVG text and attributes.
pub fn escape(t: &str) -> String {
    t.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Approximate width in pixels of `text` at `size` pixels (DejaVu Sans
/// averages 0.6 em per character).
pub fn text_width(text: &str, size: f64) -> f64 {
    0.6 * size * text.chars().count() as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    fn luminance(hex: &str) -> f64 {
        let c = |i: usize| {
            let v = u8::from_str_radix(&hex[i..i + 2], 16).expect("hex") as f64 / 255.0;
            if v <= 0.03928 {
                v / 12.92
            } else {
                ((v + 0.055) / 1.055).powf(2.4)
            }
        };
        0.2126 * c(1) + 0.7152 * c(3) + 0.0722 * c(5)
    }

    #[test]
    fn every_colour_contrasts_three_to_one_with_white() {
        for c in PALETTE {
            let ratio = 1.05 / (luminance(c) + 0.05);
            assert!(ratio >= 3.0, "{c}: {ratio:.2}");
        }
    }

    #[test]
    fn the_first_styles_differ_in_colour_and_in_dash_or_width() {
        for i in 0..PALETTE.len() {
            for j in 0..i {
                let (a, b) = (curve_style(i), curve_style(j));
                assert_ne!(a.colour, b.colour);
                assert!(a.dash != b.dash || (a.width - b.width).abs() > 0.1);
            }
        }
    }
}
