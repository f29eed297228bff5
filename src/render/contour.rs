//! SVG panels for a two-variable sweep, as Figure 5.1 shows the OP DOE: cost,
//! peak force, DRI and stroke efficiency over the grid, each as a coloured
//! map with contour lines, infeasible points crossed out in grey and the
//! lowest cost marked.

use plotters::prelude::*;

use crate::optimise::{Space, SweepReport};

/// The panels: (metric name or `cost`, title).
pub const PANELS: [(&str, &str); 4] = [
    ("cost", "cost (Eq. 3.36)"),
    ("peak_force", "peak force [N]"),
    ("dri", "DRI"),
    ("stroke_efficiency", "stroke efficiency"),
];

/// Contour levels per panel.
const LEVELS: usize = 8;

type Fallible = Result<(), Box<dyn std::error::Error>>;

/// Renders the four panels; the sweep must have two variables.
pub fn sweep_svg(report: &SweepReport, space: &Space) -> Result<String, String> {
    if report.shape.len() != 2 {
        return Err("contour plots need a sweep over exactly two variables".into());
    }
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (1200, 1000)).into_drawing_area();
        draw(&root, report, space).map_err(|e| format!("plotting failed: {e}"))?;
        root.present()
            .map_err(|e| format!("plotting failed: {e}"))?;
    }
    Ok(out)
}

fn value(report: &SweepReport, i: usize, key: &str) -> Option<f64> {
    let p = &report.points[i];
    let v = if key == "cost" {
        p.cost
    } else {
        p.metric_named(key)
    };
    v.filter(|v| v.is_finite() && p.cost.is_some())
}

/// A perceptually ordered blue → yellow ramp (viridis stops).
fn ramp(t: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 5] = [
        (68, 1, 84),
        (59, 82, 139),
        (33, 145, 140),
        (94, 201, 98),
        (253, 231, 37),
    ];
    let t = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (t.floor() as usize).min(STOPS.len() - 2);
    let f = t - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + f * (b as f64 - a as f64)).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

fn draw(
    root: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    report: &SweepReport,
    space: &Space,
) -> Fallible {
    root.fill(&WHITE)?;
    let (nx, ny) = (report.shape[0], report.shape[1]);
    let best = (0..report.points.len())
        .filter_map(|i| value(report, i, "cost").map(|c| (i, c)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i);
    let title = format!("{}: {} × {} grid", report.name, nx, ny);
    let root = root.titled(&title, ("sans-serif", 26))?;
    let panels = root.split_evenly((2, 2));
    // Grid point (i, j) sits at normalised (u_i, u_j); the last variable varies fastest.
    let axis = |n: usize| crate::optimise::grid_axis(n);
    let (ux, uy) = (axis(nx), axis(ny));
    let cell = |n: usize| if n > 1 { 0.5 / (n - 1) as f64 } else { 0.5 };
    let (hx, hy) = (cell(nx), cell(ny));
    for (area, (key, label)) in panels.iter().zip(PANELS) {
        let vals: Vec<Option<f64>> = (0..report.points.len())
            .map(|i| value(report, i, key))
            .collect();
        let (lo, hi) = vals
            .iter()
            .flatten()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(*v), b.max(*v))
            });
        let fmt_axis = |var: usize| {
            move |u: &f64| {
                let mut x = vec![0.0; 2];
                x[var] = *u;
                let phys = space.to_physical(&x)[var];
                format!("{phys:.3e}")
            }
        };
        let mut chart = ChartBuilder::on(area)
            .caption(label, ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(-hx..1.0 + hx, -hy..1.0 + hy)?;
        let xf = fmt_axis(0);
        let yf = fmt_axis(1);
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(report.variables[0].as_str())
            .y_desc(report.variables[1].as_str())
            .x_labels(5)
            .y_labels(5)
            .x_label_formatter(&xf)
            .y_label_formatter(&yf)
            .draw()?;
        let span = if hi > lo { hi - lo } else { 1.0 };
        for (i, &xi) in ux.iter().enumerate() {
            for (j, &yj) in uy.iter().enumerate() {
                let k = i * ny + j;
                let (x0, x1) = (xi - hx, xi + hx);
                let (y0, y1) = (yj - hy, yj + hy);
                match vals[k] {
                    Some(v) => {
                        chart.draw_series(std::iter::once(Rectangle::new(
                            [(x0, y0), (x1, y1)],
                            ramp((v - lo) / span).filled(),
                        )))?;
                    }
                    None => {
                        chart.draw_series(std::iter::once(Rectangle::new(
                            [(x0, y0), (x1, y1)],
                            RGBColor(200, 200, 200).filled(),
                        )))?;
                        chart.draw_series(std::iter::once(Cross::new(
                            (xi, yj),
                            4,
                            RGBColor(120, 120, 120),
                        )))?;
                    }
                }
            }
        }
        if lo.is_finite() && hi > lo {
            for l in 1..LEVELS {
                let level = lo + span * l as f64 / LEVELS as f64;
                let segs = marching_squares(&vals, nx, ny, level);
                chart.draw_series(segs.into_iter().map(|(a, b)| {
                    let p = |(gi, gj): (f64, f64)| (lerp_axis(&ux, gi), lerp_axis(&uy, gj));
                    PathElement::new(vec![p(a), p(b)], BLACK.stroke_width(1))
                }))?;
            }
        }
        if let Some(b) = best {
            let (i, j) = (b / ny, b % ny);
            chart.draw_series(std::iter::once(Circle::new(
                (ux[i], uy[j]),
                7,
                RED.stroke_width(3),
            )))?;
        }
        chart.draw_series(std::iter::once(Text::new(
            format!("{lo:.4} .. {hi:.4}"),
            (-hx, 1.0 + hy * 0.3),
            ("sans-serif", 14),
        )))?;
    }
    Ok(())
}

/// Position along an axis at fractional grid index `g`.
fn lerp_axis(axis: &[f64], g: f64) -> f64 {
    let i = (g.floor() as usize).min(axis.len().saturating_sub(2));
    if axis.len() < 2 {
        return axis.first().copied().unwrap_or(0.5);
    }
    axis[i] + (g - i as f64) * (axis[i + 1] - axis[i])
}

/// Contour segments at `level` in fractional grid indices (i, j), by
/// marching squares; cells touching a missing value are skipped.
pub fn marching_squares(
    vals: &[Option<f64>],
    nx: usize,
    ny: usize,
    level: f64,
) -> Vec<((f64, f64), (f64, f64))> {
    let mut segs = Vec::new();
    if nx < 2 || ny < 2 {
        return segs;
    }
    for i in 0..nx - 1 {
        for j in 0..ny - 1 {
            let corner = |di: usize, dj: usize| vals[(i + di) * ny + j + dj];
            let (Some(a), Some(b), Some(c), Some(d)) =
                (corner(0, 0), corner(1, 0), corner(1, 1), corner(0, 1))
            else {
                continue;
            };
            // Corners counter-clockwise: a (i, j), b (i+1, j), c (i+1, j+1), d (i, j+1).
            let pts = [(0.0, 0.0, a), (1.0, 0.0, b), (1.0, 1.0, c), (0.0, 1.0, d)];
            let mut cuts = Vec::new();
            for e in 0..4 {
                let (x0, y0, v0) = pts[e];
                let (x1, y1, v1) = pts[(e + 1) % 4];
                if (v0 < level) != (v1 < level) {
                    let t = (level - v0) / (v1 - v0);
                    cuts.push((i as f64 + x0 + t * (x1 - x0), j as f64 + y0 + t * (y1 - y0)));
                }
            }
            // Two cuts: one segment; four (a saddle): pair them by edge order.
            for pair in cuts.chunks(2) {
                if let [p, q] = pair {
                    segs.push((*p, *q));
                }
            }
        }
    }
    segs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plane_gives_a_straight_contour_through_the_right_cells() {
        // v = i on a 3 × 3 grid: the level 0.5 crosses every cell row between i = 0 and 1.
        let vals: Vec<Option<f64>> = (0..9).map(|k| Some((k / 3) as f64)).collect();
        let segs = marching_squares(&vals, 3, 3, 0.5);
        assert_eq!(segs.len(), 2);
        for (p, q) in segs {
            assert!((p.0 - 0.5).abs() < 1e-12 && (q.0 - 0.5).abs() < 1e-12);
        }
    }

    #[test]
    fn missing_values_leave_gaps() {
        let mut vals: Vec<Option<f64>> = (0..9).map(|k| Some((k / 3) as f64)).collect();
        vals[1] = None;
        assert_eq!(marching_squares(&vals, 3, 3, 0.5).len(), 0);
    }
}
