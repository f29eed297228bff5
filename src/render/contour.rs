//! SVG panels for a two-variable sweep, as Figure 5.1 shows the OP DOE: a
//! [`SweepReport`] and its [`Space`] → cost, peak force, DRI and stroke
//! efficiency over the grid, each a coloured map with contour lines, a
//! colour bar with its unit, infeasible points crossed out in grey and the
//! lowest cost circled, with a legend below the panels saying so.
//!
//! Invariants: the axes carry the variables' units (SI-prefixed, kN for
//! newtons), tick labels have at most four significant digits, and the
//! legend and colour bars lie outside every plot area.

use super::axis::{self, Display, Quantity};
use super::svg::{text_width, Anchor, Svg};
use crate::optimise::{Space, SweepReport};

/// The panels: (metric name or `cost`, title, quantity of the values).
pub const PANELS: [(&str, &str); 4] = [
    ("cost", "cost (Eq. 3.36)"),
    ("peak_force", "peak force"),
    ("dri", "DRI"),
    ("stroke_efficiency", "stroke efficiency"),
];

/// The quantity of a panel's values.
fn panel_quantity(key: &str) -> Quantity {
    match key {
        "peak_force" => Quantity::Force,
        "stroke_efficiency" => Quantity::Percent,
        _ => Quantity::Dimensionless,
    }
}

/// Contour levels per panel.
const LEVELS: usize = 8;

/// Canvas and one panel's plot area, pixels.
const CANVAS: (f64, f64) = (1340.0, 1120.0);
const PLOT: (f64, f64) = (420.0, 340.0);
const CELL: (f64, f64) = (670.0, 480.0);
const ORIGIN: (f64, f64) = (105.0, 90.0);

const OPTIMUM: &str = "#d62728";
const INFEASIBLE: &str = "#c8c8c8";

/// Renders the four panels; the sweep must have two variables. `units` are
/// the variables' SI units as lgnc spells them (`N`, `N*s^2/m^2`, or empty).
pub fn sweep_svg(report: &SweepReport, space: &Space, units: &[String]) -> Result<String, String> {
    if report.shape.len() != 2 || space.vars.len() < 2 {
        return Err("contour plots need a sweep over exactly two variables".into());
    }
    let mut svg = Svg::new(CANVAS.0, CANVAS.1);
    let (nx, ny) = (report.shape[0], report.shape[1]);
    let title = format!("{}: {} × {} grid", report.name, nx, ny);
    svg.bold(ORIGIN.0, 34.0, 24.0, Anchor::Start, &title);
    let best = (0..report.points.len())
        .filter_map(|i| value(report, i, "cost").map(|c| (i, c)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i);
    let unit = |k: usize| units.get(k).cloned().unwrap_or_default();
    let axes = [var_axis(space, 0, &unit(0)), var_axis(space, 1, &unit(1))];
    for (p, (key, label)) in PANELS.iter().enumerate() {
        let x0 = ORIGIN.0 + CELL.0 * (p % 2) as f64;
        let y0 = ORIGIN.1 + CELL.1 * (p / 2) as f64;
        let vals: Vec<Option<f64>> = (0..report.points.len())
            .map(|i| value(report, i, key))
            .collect();
        let panel = PanelCtx {
            p,
            area: (x0, y0, PLOT.0, PLOT.1),
            grid: Grid::new(nx, ny),
        };
        svg.text(x0, y0 - 10.0, 18.0, Anchor::Start, label);
        panel.cells(&mut svg, &vals, best);
        panel.axes(&mut svg, &axes);
        panel.colour_bar(&mut svg, &vals, label, &panel_quantity(key));
    }
    legend(&mut svg);
    Ok(svg.finish())
}

/// The SI units of a study's design variables, as [`sweep_svg`] takes them.
pub fn variable_units(study: &crate::model::StudyDef) -> Vec<String> {
    study
        .vars
        .iter()
        .map(|v| v.dim.map(crate::units::si_unit).unwrap_or_default())
        .collect()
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
fn ramp(t: f64) -> String {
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
    format!(
        "#{:02x}{:02x}{:02x}",
        mix(a.0, b.0),
        mix(a.1, b.1),
        mix(a.2, b.2)
    )
}

/// One design variable's axis: its title, display unit and the space.
struct VarAxis<'a> {
    title: String,
    display: Display,
    space: &'a Space,
    k: usize,
}

fn var_axis<'a>(space: &'a Space, k: usize, unit: &str) -> VarAxis<'a> {
    let v = &space.vars[k];
    let q = if unit.is_empty() {
        Quantity::Dimensionless
    } else {
        Quantity::Si(unit.to_string())
    };
    VarAxis {
        title: v.name.clone(),
        display: axis::display(&q, v.lo.abs().max(v.hi.abs())),
        space,
        k,
    }
}

impl VarAxis<'_> {
    /// (normalised position, label) of ticks over the variable's bounds.
    fn ticks(&self) -> Vec<(f64, String)> {
        let v = &self.space.vars[self.k];
        let f = self.display.factor;
        axis::ticks(v.lo * f, v.hi * f)
            .into_iter()
            .map(|(t, l)| {
                let mut x = vec![v.lo; self.space.vars.len()];
                x[self.k] = t / f;
                (self.space.to_unit(&x)[self.k], l)
            })
            .collect()
    }

    fn label(&self) -> String {
        format!("{}, {}", self.title, self.display.unit)
    }
}

/// Grid points at normalised positions, each the centre of a cell.
struct Grid {
    nx: usize,
    ny: usize,
    ux: Vec<f64>,
    uy: Vec<f64>,
    hx: f64,
    hy: f64,
}

impl Grid {
    fn new(nx: usize, ny: usize) -> Grid {
        let cell = |n: usize| if n > 1 { 0.5 / (n - 1) as f64 } else { 0.5 };
        Grid {
            nx,
            ny,
            ux: crate::optimise::grid_axis(nx),
            uy: crate::optimise::grid_axis(ny),
            hx: cell(nx),
            hy: cell(ny),
        }
    }
}

/// One panel being drawn: its index, plot area and grid.
struct PanelCtx {
    p: usize,
    area: (f64, f64, f64, f64),
    grid: Grid,
}

impl PanelCtx {
    /// Pixel position of normalised (u, v).
    fn at(&self, u: f64, v: f64) -> (f64, f64) {
        let (x0, y0, w, h) = self.area;
        let g = &self.grid;
        (
            x0 + (u + g.hx) / (1.0 + 2.0 * g.hx) * w,
            y0 + h - (v + g.hy) / (1.0 + 2.0 * g.hy) * h,
        )
    }

    /// Coloured cells, crosses, contour lines and the optimum's circle.
    fn cells(&self, svg: &mut Svg, vals: &[Option<f64>], best: Option<usize>) {
        let g = &self.grid;
        let (lo, hi) = bounds(vals);
        let span = if hi > lo { hi - lo } else { 1.0 };
        svg.open(&format!("map-{}", self.p));
        for (i, &u) in g.ux.iter().enumerate() {
            for (j, &v) in g.uy.iter().enumerate() {
                let (a, b) = (self.at(u - g.hx, v + g.hy), self.at(u + g.hx, v - g.hy));
                let fill =
                    vals[i * g.ny + j].map_or(INFEASIBLE.to_string(), |x| ramp((x - lo) / span));
                svg.rect(a.0, a.1, b.0 - a.0 + 0.5, b.1 - a.1 + 0.5, &fill, "none");
                if vals[i * g.ny + j].is_none() {
                    svg.cross(self.at(u, v), 5.0, "#555555", 1.5);
                }
            }
        }
        svg.close();
        svg.open(&format!("contours-{}", self.p));
        if lo.is_finite() && hi > lo {
            for l in 1..LEVELS {
                let level = lo + span * l as f64 / LEVELS as f64;
                for (a, b) in marching_squares(vals, g.nx, g.ny, level) {
                    let pa = self.at(lerp_axis(&g.ux, a.0), lerp_axis(&g.uy, a.1));
                    let pb = self.at(lerp_axis(&g.ux, b.0), lerp_axis(&g.uy, b.1));
                    svg.line(pa, pb, "white", 3.0);
                    svg.line(pa, pb, "#111111", 1.2);
                }
            }
        }
        svg.close();
        if let Some(b) = best {
            svg.open(&format!("optimum-{}", self.p));
            optimum_marker(svg, self.at(g.ux[b / g.ny], g.uy[b % g.ny]));
            svg.close();
        }
    }

    /// Frame, ticks and titles of both variables.
    fn axes(&self, svg: &mut Svg, axes: &[VarAxis<'_>; 2]) {
        let (x0, y0, w, h) = self.area;
        let p = self.p;
        svg.open(&format!("plot-{p}"));
        svg.rect(x0, y0, w, h, "none", "#444444");
        svg.close();
        svg.open(&format!("xticks-{p}"));
        for (u, l) in axes[0].ticks() {
            let (x, _) = self.at(u, 0.0);
            svg.line((x, y0 + h), (x, y0 + h + 6.0), "#444444", 1.0);
            svg.text(x, y0 + h + 22.0, 15.0, Anchor::Middle, &l);
        }
        svg.close();
        svg.open(&format!("yticks-{p}"));
        for (v, l) in axes[1].ticks() {
            let (_, y) = self.at(0.0, v);
            svg.line((x0 - 6.0, y), (x0, y), "#444444", 1.0);
            svg.text(x0 - 9.0, y + 5.0, 15.0, Anchor::End, &l);
        }
        svg.close();
        svg.open(&format!("xlabel-{p}"));
        svg.text(
            x0 + w / 2.0,
            y0 + h + 46.0,
            16.0,
            Anchor::Middle,
            &axes[0].label(),
        );
        svg.close();
        svg.open(&format!("ylabel-{p}"));
        svg.text_up(x0 - 68.0, y0 + h / 2.0, 16.0, &axes[1].label());
        svg.close();
    }

    /// The colour bar right of the plot: the ramp, ticks, and a label with the unit.
    fn colour_bar(&self, svg: &mut Svg, vals: &[Option<f64>], title: &str, q: &Quantity) {
        let (x0, y0, w, h) = self.area;
        let (lo, hi) = bounds(vals);
        let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) };
        let d = axis::display(q, lo.abs().max(hi.abs()));
        let (dlo, dhi) = (lo * d.factor, hi * d.factor);
        let bx = x0 + w + 22.0;
        const STEPS: usize = 48;
        svg.open(&format!("colorbar-{}", self.p));
        for k in 0..STEPS {
            let t = (k as f64 + 0.5) / STEPS as f64;
            let y = y0 + h - (k + 1) as f64 * h / STEPS as f64;
            svg.rect(bx, y, 18.0, h / STEPS as f64 + 0.5, &ramp(t), "none");
        }
        svg.rect(bx, y0, 18.0, h, "none", "#444444");
        let ticks = if dhi > dlo {
            axis::ticks(dlo, dhi)
        } else {
            vec![(dlo, axis::label(dlo, 1e-3_f64.max(dlo.abs() / 100.0)))]
        };
        for (t, l) in ticks {
            let f = if dhi > dlo {
                (t - dlo) / (dhi - dlo)
            } else {
                0.5
            };
            let y = y0 + h - f * h;
            svg.line((bx + 18.0, y), (bx + 23.0, y), "#444444", 1.0);
            svg.text(bx + 26.0, y + 5.0, 14.0, Anchor::Start, &l);
        }
        svg.close();
        svg.open(&format!("colorbar-label-{}", self.p));
        let t = format!("{}, {}", title.split(" (").next().unwrap_or(title), d.unit);
        svg.text_up(bx + 92.0, y0 + h / 2.0, 15.0, &t);
        svg.close();
    }
}

/// The lowest cost's mark: a red ring with a white halo.
fn optimum_marker(svg: &mut Svg, c: (f64, f64)) {
    svg.circle(c, 8.0, "white", 5.0);
    svg.circle(c, 8.0, OPTIMUM, 2.5);
}

/// Lowest and highest present value.
fn bounds(vals: &[Option<f64>]) -> (f64, f64) {
    vals.iter()
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        })
}

/// The key below the panels: optimum, infeasible points, contour lines.
fn legend(svg: &mut Svg) {
    let entries = [
        "lowest feasible cost (the optimum of the grid)",
        "infeasible point (no cost)",
        "contour line, 7 levels evenly between the extremes",
    ];
    let width = entries
        .iter()
        .map(|e| text_width(e, 15.0))
        .fold(0.0, f64::max)
        + 60.0;
    let (x, y) = (ORIGIN.0, CANVAS.1 - 108.0);
    svg.open("legend-0");
    svg.rect(x, y, width, 96.0, "white", "#888888");
    optimum_marker(svg, (x + 24.0, y + 20.0));
    svg.text(x + 48.0, y + 25.0, 15.0, Anchor::Start, entries[0]);
    svg.rect(x + 14.0, y + 38.0, 20.0, 20.0, INFEASIBLE, "none");
    svg.cross((x + 24.0, y + 48.0), 5.0, "#555555", 1.5);
    svg.text(x + 48.0, y + 53.0, 15.0, Anchor::Start, entries[1]);
    svg.line((x + 10.0, y + 76.0), (x + 38.0, y + 76.0), "#111111", 1.2);
    svg.text(x + 48.0, y + 81.0, 15.0, Anchor::Start, entries[2]);
    svg.close();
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
