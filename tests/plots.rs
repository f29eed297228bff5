//! Every plot the examples produce, rendered to PNG with resvg and checked
//! from the render tree (issue 20, item 2): text inside the canvas, tick
//! labels of at most four significant digits, axis titles ending in an
//! engineering unit, legends disjoint from the plot areas and from every
//! data vertex and segment, curve colours with a WCAG contrast of at least
//! 3 : 1 on white and curves of one panel differing in colour and in dash
//! pattern or width (by more than 0.1 px), colour bars with units and the
//! optimum in the legend of contour plots, and mode-shape geometry inside
//! its panels with axes, a scale bar and the undeformed shape.
//!
//! The renderer reads the groups with ids that `src/render/svg.rs` writes
//! (`curve-P-I`, `legend-P`, `plot-P`, …). Text is laid out with the DejaVu
//! Sans shipped in `tests/data/fonts/`, mapped to `sans-serif`; a text
//! node without glyphs fails. `LGNC_PLOT_PNG_DIR=DIR` keeps the PNGs.

mod common;
use common::lgnc;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use resvg::tiny_skia::{self, Point};
use resvg::usvg::{self, Node, Tree};

/// Units an axis title or colour bar label may end in.
const UNITS: [&str; 15] = [
    "s",
    "N",
    "kN",
    "MN",
    "mm",
    "m",
    "g",
    "Hz",
    "dB re 1 N·s/m",
    "deg",
    "%",
    "dimensionless",
    "kN·s²/m²",
    "N·s/m",
    "kN·s/m",
];

/// Distance in px within which two points count as touching.
const EPS: f32 = 0.5;

fn temp_dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("lgnc-plots-{}", std::process::id()));
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn run(args: &[&str]) {
    let (code, out, err) = lgnc(args);
    assert_eq!(code, 0, "lgnc {args:?}: {out}\n{err}");
}

fn options() -> usvg::Options<'static> {
    let mut opt = usvg::Options::default();
    let font = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fonts/DejaVuSans.ttf");
    let db = opt.fontdb_mut();
    db.load_font_data(std::fs::read(&font).expect("the shipped font is there"));
    db.set_sans_serif_family("DejaVu Sans");
    opt
}

/// A drawn element and the id of its nearest enclosing group with one.
enum Item {
    Text {
        owner: String,
        text: String,
        bbox: tiny_skia::Rect,
        glyphs: bool,
    },
    Path {
        owner: String,
        stroke: Option<Style>,
        subpaths: Vec<Vec<Point>>,
    },
}

#[derive(Debug, Clone, PartialEq)]
struct Style {
    rgb: (u8, u8, u8),
    width: f32,
    dash: Vec<f32>,
}

fn collect(g: &usvg::Group, owner: &str, out: &mut Vec<Item>) {
    for node in g.children() {
        match node {
            Node::Group(c) => {
                let id = if c.id().is_empty() { owner } else { c.id() };
                collect(c, id, out);
            }
            Node::Path(p) => out.push(path_item(p, owner)),
            Node::Text(t) => out.push(Item::Text {
                owner: owner.to_string(),
                text: t.chunks().iter().map(|c| c.text()).collect(),
                bbox: t.abs_bounding_box(),
                glyphs: t.flattened().has_children(),
            }),
            Node::Image(_) => {}
        }
    }
}

fn path_item(p: &usvg::Path, owner: &str) -> Item {
    let stroke = p.stroke().and_then(|s| match s.paint() {
        usvg::Paint::Color(c) => Some(Style {
            rgb: (c.red, c.green, c.blue),
            width: s.width().get(),
            dash: s.dasharray().map(|d| d.to_vec()).unwrap_or_default(),
        }),
        _ => None,
    });
    let ts = p.abs_transform();
    let mut subpaths: Vec<Vec<Point>> = Vec::new();
    for seg in p.data().segments() {
        use tiny_skia::PathSegment as S;
        let pt = match seg {
            S::MoveTo(a) => {
                subpaths.push(Vec::new());
                a
            }
            S::LineTo(a) | S::QuadTo(_, a) | S::CubicTo(_, _, a) => a,
            S::Close => match subpaths.last().and_then(|s| s.first()) {
                Some(first) => *first,
                None => continue,
            },
        };
        let mut q = [pt];
        ts.map_points(&mut q);
        if let Some(s) = subpaths.last_mut() {
            s.push(q[0]);
        }
    }
    Item::Path {
        owner: owner.to_string(),
        stroke,
        subpaths,
    }
}

/// A path as (owning group id, stroke, subpaths in canvas pixels).
type DrawnPath<'a> = (&'a str, Option<&'a Style>, &'a Vec<Vec<Point>>);

/// One rendered plot: its size and drawn items.
struct Plot {
    name: String,
    size: (f32, f32),
    items: Vec<Item>,
}

fn load(path: &Path, png_dir: &Path) -> Plot {
    let text = std::fs::read_to_string(path).expect("svg written");
    let tree = Tree::from_str(&text, &options()).expect("usvg parses the plot");
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height()).expect("pixmap");
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    let name = path
        .file_stem()
        .and_then(|s| s.to_str())
        .expect("name")
        .to_string();
    pixmap
        .save_png(png_dir.join(format!("{name}.png")))
        .expect("png written");
    let mut items = Vec::new();
    collect(tree.root(), "", &mut items);
    Plot {
        name,
        size: (tree.size().width(), tree.size().height()),
        items,
    }
}

impl Plot {
    fn texts(&self, prefix: &str) -> Vec<(&str, &str, tiny_skia::Rect)> {
        self.items
            .iter()
            .filter_map(|i| match i {
                Item::Text {
                    owner, text, bbox, ..
                } if owner.starts_with(prefix) => Some((owner.as_str(), text.as_str(), *bbox)),
                _ => None,
            })
            .collect()
    }

    /// Stroked paths of groups whose id starts with `prefix`.
    fn paths(&self, prefix: &str) -> Vec<DrawnPath<'_>> {
        self.items
            .iter()
            .filter_map(|i| match i {
                Item::Path {
                    owner,
                    stroke,
                    subpaths,
                } if owner.starts_with(prefix) => Some((owner.as_str(), stroke.as_ref(), subpaths)),
                _ => None,
            })
            .collect()
    }

    /// The bounding box of everything drawn in group `id`.
    fn group_box(&self, id: &str) -> Option<tiny_skia::Rect> {
        let mut r: Option<(f32, f32, f32, f32)> = None;
        let mut add = |x0: f32, y0: f32, x1: f32, y1: f32| {
            r = Some(match r {
                None => (x0, y0, x1, y1),
                Some(a) => (a.0.min(x0), a.1.min(y0), a.2.max(x1), a.3.max(y1)),
            });
        };
        for (_, _, b) in self.texts(id).into_iter().filter(|t| t.0 == id) {
            add(b.left(), b.top(), b.right(), b.bottom());
        }
        for (_, _, subs) in self.paths(id).into_iter().filter(|p| p.0 == id) {
            for p in subs.iter().flatten() {
                add(p.x, p.y, p.x, p.y);
            }
        }
        r.and_then(|(x0, y0, x1, y1)| tiny_skia::Rect::from_ltrb(x0, y0, x1, y1))
    }

    fn ids(&self, prefix: &str) -> Vec<String> {
        let mut ids: Vec<String> = self
            .items
            .iter()
            .map(|i| match i {
                Item::Text { owner, .. } | Item::Path { owner, .. } => owner.clone(),
            })
            .filter(|o| o.starts_with(prefix))
            .collect();
        ids.sort();
        ids.dedup();
        ids
    }
}

/// Whether segment a–b meets rectangle r (Liang–Barsky clipping).
fn segment_meets(a: Point, b: Point, r: &tiny_skia::Rect) -> bool {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    for (p, q) in [
        (-dx, a.x - r.left()),
        (dx, r.right() - a.x),
        (-dy, a.y - r.top()),
        (dy, r.bottom() - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return false;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    t0 <= t1
}

fn contains(r: &tiny_skia::Rect, q: Point) -> bool {
    q.x > r.left() && q.x < r.right() && q.y > r.top() && q.y < r.bottom()
}

fn overlaps(a: &tiny_skia::Rect, b: &tiny_skia::Rect) -> bool {
    a.left() < b.right() - EPS
        && b.left() < a.right() - EPS
        && a.top() < b.bottom() - EPS
        && b.top() < a.bottom() - EPS
}

fn inside(inner: &tiny_skia::Rect, outer: &tiny_skia::Rect, tol: f32) -> bool {
    inner.left() >= outer.left() - tol
        && inner.top() >= outer.top() - tol
        && inner.right() <= outer.right() + tol
        && inner.bottom() <= outer.bottom() + tol
}

fn luminance((r, g, b): (u8, u8, u8)) -> f64 {
    let c = |v: u8| {
        let v = v as f64 / 255.0;
        if v <= 0.03928 {
            v / 12.92
        } else {
            ((v + 0.055) / 1.055).powf(2.4)
        }
    };
    0.2126 * c(r) + 0.7152 * c(g) + 0.0722 * c(b)
}

/// WCAG contrast of a colour against white.
fn contrast_on_white(rgb: (u8, u8, u8)) -> f64 {
    1.05 / (luminance(rgb) + 0.05)
}

fn significant_digits(s: &str) -> Option<usize> {
    let t = s.trim().trim_start_matches(['-', '−']);
    if t.contains(['e', 'E']) || t.parse::<f64>().is_err() {
        return None;
    }
    let digits: String = t.chars().filter(|c| c.is_ascii_digit()).collect();
    let d = digits.trim_start_matches('0');
    Some(if t.contains('.') {
        d.len().max(1)
    } else {
        d.trim_end_matches('0').len().max(1)
    })
}

/// Text: inside the canvas, laid out with glyphs; tick labels short
/// numbers not overlapping each other; titles ending in a unit.
fn check_text(p: &Plot, bad: &mut Vec<String>) {
    let canvas = tiny_skia::Rect::from_xywh(0.0, 0.0, p.size.0, p.size.1).expect("canvas");
    for i in &p.items {
        if let Item::Text {
            text, bbox, glyphs, ..
        } = i
        {
            if !glyphs {
                bad.push(format!("`{text}` has no glyphs (font missing?)"));
            }
            if !inside(bbox, &canvas, 0.0) {
                bad.push(format!("`{text}` leaves the canvas: {bbox:?}"));
            }
        }
    }
    for prefix in ["xticks-", "yticks-", "colorbar-"] {
        for id in p
            .ids(prefix)
            .iter()
            .filter(|i| !i.starts_with("colorbar-label"))
        {
            let labels: Vec<_> = p.texts(id).into_iter().filter(|t| t.0 == id).collect();
            for (_, t, _) in &labels {
                match significant_digits(t) {
                    Some(n) if n <= 4 => {}
                    _ => bad.push(format!("{id}: tick label `{t}` is not a ≤ 4-digit number")),
                }
            }
            for (k, a) in labels.iter().enumerate() {
                for b in &labels[..k] {
                    if overlaps(&a.2, &b.2) {
                        bad.push(format!("{id}: tick labels `{}` and `{}` overlap", a.1, b.1));
                    }
                }
            }
        }
    }
    for prefix in ["xticks-", "yticks-", "xlabel-", "ylabel-"] {
        if p.texts(prefix).is_empty() {
            bad.push(format!("no {prefix}* text"));
        }
    }
    for prefix in ["xlabel-", "ylabel-", "colorbar-label-"] {
        for (id, t, _) in p.texts(prefix) {
            let unit = t.rsplit_once(", ").map(|(_, u)| u).unwrap_or("");
            if !UNITS.contains(&unit) {
                bad.push(format!("{id}: `{t}` does not end in an allowed unit"));
            }
        }
    }
}

/// Legends: outside every plot area, and no data vertex or segment in them.
fn check_legends(p: &Plot, bad: &mut Vec<String>) {
    let legends = p.ids("legend-");
    if legends.is_empty() {
        bad.push("no legend".into());
    }
    let plots: Vec<_> = p
        .ids("plot-")
        .iter()
        .filter_map(|i| p.group_box(i))
        .collect();
    let data: Vec<_> = [
        "curve-",
        "shape-",
        "contours-",
        "map-",
        "markers-",
        "optimum-",
    ]
    .iter()
    .flat_map(|pre| p.paths(pre))
    .collect();
    for id in legends {
        let Some(r) = p.group_box(&id) else {
            bad.push(format!("{id} is empty"));
            continue;
        };
        for a in &plots {
            if overlaps(&r, a) {
                bad.push(format!("{id} overlaps a plot area"));
            }
        }
        for (owner, _, subs) in &data {
            let hit = subs.iter().any(|s| {
                s.iter().any(|q| contains(&r, *q))
                    || s.windows(2).any(|w| segment_meets(w[0], w[1], &r))
            });
            if hit {
                bad.push(format!("{id} covers data of {owner}"));
            }
        }
    }
}

/// Curves: contrast on white, and each panel's curves pairwise distinct in
/// colour and in dash or width.
fn check_curves(p: &Plot, bad: &mut Vec<String>) {
    let mut panels: BTreeMap<String, Vec<(String, Style)>> = BTreeMap::new();
    for (owner, style, _) in p.paths("curve-") {
        let Some(s) = style else {
            bad.push(format!("{owner} is not stroked"));
            continue;
        };
        if contrast_on_white(s.rgb) < 3.0 {
            bad.push(format!("{owner}: {:?} contrasts < 3 : 1", s.rgb));
        }
        let panel = owner.rsplit_once('-').map(|x| x.0).unwrap_or(owner);
        panels
            .entry(panel.to_string())
            .or_default()
            .push((owner.to_string(), s.clone()));
    }
    for curves in panels.values() {
        for (k, (a, sa)) in curves.iter().enumerate() {
            for (b, sb) in &curves[..k] {
                let styled = sa.dash != sb.dash || (sa.width - sb.width).abs() > 0.1;
                if sa.rgb == sb.rgb || !styled {
                    bad.push(format!("{a} and {b} look alike: {sa:?} {sb:?}"));
                }
            }
        }
    }
}

/// Contour plots: a colour bar with ticks and a unit per panel, and the
/// optimum's marker (its colour) in the legend beside text naming it.
fn check_contours(p: &Plot, bad: &mut Vec<String>) {
    for plot in p.ids("plot-") {
        let k = &plot["plot-".len()..];
        if p.texts(&format!("colorbar-{k}"))
            .iter()
            .all(|t| t.0 != format!("colorbar-{k}"))
        {
            bad.push(format!("panel {k} has no colour bar ticks"));
        }
        if p.texts(&format!("colorbar-label-{k}")).is_empty() {
            bad.push(format!("panel {k} has no colour bar label"));
        }
    }
    let marker: Vec<_> = p
        .paths("optimum-")
        .into_iter()
        .filter_map(|x| x.1.cloned())
        .collect();
    let legend = p.paths("legend-");
    let keyed = marker
        .iter()
        .filter(|m| m.rgb != (255, 255, 255))
        .all(|m| legend.iter().any(|l| l.1 == Some(m)));
    let named = p.texts("legend-").iter().any(|t| t.1.contains("optimum"));
    if marker.is_empty() || !keyed || !named {
        bad.push("the optimum marker is not in the legend".into());
    }
}

/// Mode shapes: each panel holds its geometry, axes, ticks and scale bar;
/// both the undeformed (dashed) and deformed (solid) shapes are drawn.
fn check_mode_shape(p: &Plot, bad: &mut Vec<String>) {
    let panels = p.ids("panel-");
    if panels.len() != 2 {
        bad.push(format!("{} panels, not 2", panels.len()));
    }
    for id in panels {
        let k = &id["panel-".len()..];
        let Some(frame) = p.group_box(&id) else {
            continue;
        };
        for part in [
            "shape", "plot", "xticks", "yticks", "xlabel", "ylabel", "scale",
        ] {
            match p.group_box(&format!("{part}-{k}")) {
                Some(b) if inside(&b, &frame, 0.0) => {}
                Some(b) => bad.push(format!("{part}-{k} leaves {id}: {b:?} vs {frame:?}")),
                None => bad.push(format!("{id} has no {part}")),
            }
        }
        let styles: Vec<_> = p
            .paths(&format!("shape-{k}"))
            .into_iter()
            .filter_map(|x| x.1)
            .collect();
        let dashed = styles.iter().any(|s| !s.dash.is_empty());
        let solid = styles.iter().any(|s| s.dash.is_empty());
        if !(dashed && solid) {
            bad.push(format!(
                "{id}: undeformed (dashed) and deformed (solid) not both drawn"
            ));
        }
        if !p
            .texts(&format!("scale-{k}"))
            .iter()
            .any(|t| t.1.ends_with(" m"))
        {
            bad.push(format!("{id}: the scale bar has no length in m"));
        }
    }
}

/// Every data curve's vertices inside its panel's plot area.
fn check_data_inside(p: &Plot, bad: &mut Vec<String>) {
    for (owner, _, subs) in p.paths("curve-") {
        let k = owner["curve-".len()..].split('-').next().unwrap_or("");
        let Some(area) = p.group_box(&format!("plot-{k}")) else {
            bad.push(format!("{owner} has no plot area"));
            continue;
        };
        let out = subs
            .iter()
            .flatten()
            .filter(|q| {
                !inside(
                    &tiny_skia::Rect::from_xywh(q.x, q.y, 0.0, 0.0).unwrap_or(area),
                    &area,
                    EPS,
                )
            })
            .count();
        if out > 0 {
            bad.push(format!("{owner}: {out} vertices outside plot-{k}"));
        }
    }
}

fn check(path: &Path, png_dir: &Path) -> Vec<String> {
    let p = load(path, png_dir);
    let mut bad = Vec::new();
    check_text(&p, &mut bad);
    check_legends(&p, &mut bad);
    if !p.ids("panel-").is_empty() {
        check_mode_shape(&p, &mut bad);
    } else if !p.ids("colorbar-").is_empty() || p.name.starts_with("sweep") {
        check_contours(&p, &mut bad);
    } else {
        check_curves(&p, &mut bad);
        check_data_inside(&p, &mut bad);
        if p.paths("curve-").is_empty() {
            bad.push("no curves".into());
        }
    }
    bad.into_iter()
        .map(|b| format!("{}: {b}", p.name))
        .collect()
}

/// Produces every plot the examples produce; returns their paths.
fn produce(dir: &Path) -> Vec<PathBuf> {
    let s = |p: &Path| p.to_str().expect("utf-8").to_string();
    let sim = dir.join("sim");
    run(&["sim", "examples/tail_down_op.lgn", "-o", &s(&sim)]);
    let sweep = dir.join("sweep.svg");
    run(&[
        "sweep",
        "tests/opt/rigid_studies.lgn",
        "--study",
        "op_grid",
        "--plot",
        &s(&sweep),
        "-q",
    ]);
    let bode = dir.join("bode.svg");
    let mut args = vec!["bode", "examples/layouts.lgn"];
    args.extend([
        "L1_opt", "L2_opt", "L3_opt", "L4_opt", "L5_opt", "L6_opt", "L6_2_opt", "L7_opt",
        "Syn1_opt",
    ]);
    let b = s(&bode);
    args.extend(["-o", &b]);
    run(&args);
    let mode = dir.join("mode1.svg");
    run(&[
        "modes",
        "stdlib/a220_300.lgn",
        "--config",
        "OEM",
        "--cutoff",
        "5Hz",
        "--svg",
        &s(&mode),
        "--mode",
        "1",
    ]);
    let frf = dir.join("frf.svg");
    run(&[
        "frf",
        "stdlib/a220_300.lgn",
        "--config",
        "MLM",
        "--cutoff",
        "30Hz",
        "--points",
        "101",
        "-o",
        &s(&frf),
    ]);
    let calib = dir.join("calibration.svg");
    run(&[
        "opt",
        "examples/calibration/fit_mlg.lgn",
        "--study",
        "fit_mlg",
        "--plot",
        &s(&calib),
        "-q",
    ]);
    let mut out: Vec<PathBuf> = ["stroke", "force", "force_stroke", "accelerations"]
        .iter()
        .map(|n| sim.join(format!("{n}.svg")))
        .collect();
    out.extend([sweep, bode, mode, frf, calib]);
    // The figures of `lgnc report examples/thesis` committed under docs/.
    let figures = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/figures");
    for f in [
        "fig-4-1-mlg-force.svg",
        "fig-4-2-cockpit.svg",
        "fig-4-3-frf.svg",
        "fig-5-1-op-doe.svg",
        "fig-5-5-candidates.svg",
        "fig-6-1-syn1.svg",
    ] {
        out.push(figures.join(f));
    }
    out
}

#[test]
fn every_example_plot_meets_the_criteria() {
    let dir = temp_dir();
    let png_dir = std::env::var_os("LGNC_PLOT_PNG_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| dir.join("png"));
    std::fs::create_dir_all(&png_dir).expect("png dir");
    let plots = produce(&dir);
    let bad: Vec<String> = plots.iter().flat_map(|p| check(p, &png_dir)).collect();
    assert!(
        bad.is_empty(),
        "{} problems:\n{}",
        bad.len(),
        bad.join("\n")
    );
}

#[test]
fn the_checks_catch_what_they_look_for() {
    // A legend over a curve, a 7-digit tick, a unitless axis and a pale curve.
    let svg = r##"<svg xmlns="http://www.w3.org/2000/svg" width="200" height="100" font-family="sans-serif">
<g id="plot-0"><rect x="10" y="10" width="100" height="80" fill="none" stroke="#444"/></g>
<g id="curve-0-0"><polyline fill="none" stroke="#ffff00" stroke-width="2" points="10,50 110,50"/></g>
<g id="curve-0-1"><polyline fill="none" stroke="#ffff00" stroke-width="2" points="10,60 110,60"/></g>
<g id="legend-0"><rect x="60" y="40" width="40" height="30" fill="white" stroke="#888"/></g>
<g id="yticks-0"><text x="5" y="20" font-size="8">500000.0</text></g>
<g id="xlabel-0"><text x="40" y="98" font-size="8">force</text></g>
</svg>"##;
    let dir = temp_dir();
    let path = dir.join("bad.svg");
    std::fs::write(&path, svg).expect("written");
    let bad = check(&path, &dir);
    let has = |s: &str| bad.iter().any(|b| b.contains(s));
    assert!(has("overlaps a plot area"), "{bad:?}");
    assert!(has("covers data of curve-0-0"), "{bad:?}");
    assert!(has("`500000.0` is not"), "{bad:?}");
    assert!(has("does not end in an allowed unit"), "{bad:?}");
    assert!(has("contrasts < 3 : 1"), "{bad:?}");
    assert!(has("look alike"), "{bad:?}");
    assert!(has("no xticks-* text"), "{bad:?}");
}
