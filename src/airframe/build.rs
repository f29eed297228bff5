//! From a checked [`AirframeDef`] to a [`Structure`]: nodes along each
//! beam's elastic axis, elements with section properties evaluated at their
//! midpoints, mirrored copies, rigid root connections, and the frames the
//! mass build-up needs.

use super::beam::Section;
use super::error::AirframeError;
use super::geom::{self, M3, V3};
use super::structure::{Component, Element, Structure};
use crate::model::{AirframeDef, Beam, Env, Expr, Profile, SectionVar, Var};

/// What a component is, inferred from its geometry (used for fuel, passengers,
/// partial flexibility and mode names).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Role {
    Fuselage,
    Wing,
    HorizontalTail,
    VerticalTail,
    Other,
}

impl Role {
    pub fn noun(self) -> &'static str {
        match self {
            Role::Fuselage => "fuselage",
            Role::Wing => "wing",
            Role::HorizontalTail => "horizontal tail",
            Role::VerticalTail => "vertical tail",
            Role::Other => "component",
        }
    }
}

/// The chord fraction of the elastic axis of lifting surfaces (Section 3.4, Figure 3.4).
pub const ELASTIC_AXIS_CHORD: f64 = 0.40;

/// One side of one beam as built.
#[derive(Debug, Clone)]
pub struct BuiltBeam {
    pub beam: usize,
    pub component: usize,
    pub role: Role,
    /// Nodes root to tip.
    pub nodes: Vec<usize>,
    /// Arc length of each node from the root.
    pub arc: Vec<f64>,
    /// −1 for the mirror image.
    pub side: i8,
}

/// A stick model before masses are hung on it.
#[derive(Debug, Clone)]
pub struct Mesh {
    pub structure: Structure,
    pub beams: Vec<BuiltBeam>,
    pub roles: Vec<Role>,
}

/// Section coordinates at a point of a beam.
struct SectionEnv {
    eta: f64,
    at: V3,
    chord: Option<f64>,
    radius: Option<f64>,
}

impl Env for SectionEnv {
    fn var(&self, v: &Var) -> Option<f64> {
        match v {
            Var::Section(SectionVar::Eta) => Some(self.eta),
            Var::Section(SectionVar::X) => Some(self.at[0]),
            Var::Section(SectionVar::Y) => Some(self.at[1]),
            Var::Section(SectionVar::Z) => Some(self.at[2]),
            Var::Section(SectionVar::Chord) => self.chord,
            Var::Section(SectionVar::Radius) => self.radius,
            _ => None,
        }
    }
}

/// The polyline of a beam with arc-length lookups.
pub struct Axis<'a> {
    pub beam: &'a Beam,
    cum: Vec<f64>,
    /// Coordinate (0, 1, 2) along which eta runs: the one the beam spans most.
    dominant: usize,
}

impl<'a> Axis<'a> {
    pub fn new(beam: &'a Beam) -> Axis<'a> {
        let p = &beam.points_m;
        let mut cum = vec![0.0];
        for w in p.windows(2) {
            let last = cum.last().copied().unwrap_or(0.0);
            cum.push(last + geom::norm(geom::sub(w[1], w[0])));
        }
        let d = geom::sub(p[p.len() - 1], p[0]);
        let dominant = (0..3)
            .max_by(|&a, &b| d[a].abs().total_cmp(&d[b].abs()))
            .unwrap_or(0);
        Axis {
            beam,
            cum,
            dominant,
        }
    }

    pub fn length(&self) -> f64 {
        self.cum.last().copied().unwrap_or(0.0)
    }

    /// The point at arc length `s` (clamped).
    pub fn at(&self, s: f64) -> V3 {
        let p = &self.beam.points_m;
        let s = s.clamp(0.0, self.length());
        let k = self.cum.partition_point(|c| *c <= s).clamp(1, p.len() - 1) - 1;
        let seg = self.cum[k + 1] - self.cum[k];
        let t = if seg > 0.0 {
            (s - self.cum[k]) / seg
        } else {
            0.0
        };
        geom::add(p[k], geom::scale(geom::sub(p[k + 1], p[k]), t))
    }

    /// The unit tangent at arc length `s`.
    pub fn tangent(&self, s: f64) -> V3 {
        let p = &self.beam.points_m;
        let k = self.cum.partition_point(|c| *c <= s).clamp(1, p.len() - 1) - 1;
        geom::unit(geom::sub(p[k + 1], p[k]))
    }

    /// eta of a point: its fraction of the root-to-tip extent along the
    /// dominant coordinate (global y for wings, as Eq. 3.15 defines it).
    pub fn eta(&self, at: V3) -> f64 {
        let p = &self.beam.points_m;
        let (a, b) = (p[0][self.dominant], p[p.len() - 1][self.dominant]);
        ((at[self.dominant] - a) / (b - a)).clamp(0.0, 1.0)
    }

    /// The dominant coordinate (0 = x, 1 = y, 2 = z).
    pub fn dominant(&self) -> usize {
        self.dominant
    }

    fn profile(&self, p: &Option<Profile>, eta: f64, at: V3) -> Option<f64> {
        match p {
            None => None,
            Some(Profile::Table(t)) => Some(interpolate(t, eta)),
            Some(Profile::Expr(e)) => e.eval(&SectionEnv {
                eta,
                at,
                chord: None,
                radius: None,
            }),
        }
    }

    /// The local chord at arc length `s`, if the beam has one.
    pub fn chord(&self, s: f64) -> Option<f64> {
        let at = self.at(s);
        self.profile(&self.beam.chord, self.eta(at), at)
    }

    /// The local radius at arc length `s`, if the beam has one.
    pub fn radius(&self, s: f64) -> Option<f64> {
        let at = self.at(s);
        self.profile(&self.beam.radius, self.eta(at), at)
    }

    /// Evaluates a section expression at arc length `s`.
    pub fn eval(&self, e: &Expr, s: f64, what: &str) -> Result<f64, AirframeError> {
        let at = self.at(s);
        let env = SectionEnv {
            eta: self.eta(at),
            at,
            chord: self.chord(s),
            radius: self.radius(s),
        };
        let bad = |why: &str| AirframeError::Section {
            beam: self.beam.name.clone(),
            what: format!("`{what}` {why} at eta = {:.3}", env.eta),
        };
        match e.eval(&env) {
            None => Err(bad("uses `c` or `R` without a `chord` or `radius`")),
            Some(v) if !v.is_finite() => Err(bad("is not finite")),
            Some(v) if v <= 0.0 => Err(bad(&format!("is {v:e}, not positive"))),
            Some(v) => Ok(v),
        }
    }
}

/// Linear interpolation in a table of increasing x.
pub fn interpolate(t: &[(f64, f64)], x: f64) -> f64 {
    let k = t.partition_point(|p| p.0 <= x).clamp(1, t.len().max(2) - 1);
    if t.len() < 2 {
        return t.first().map(|p| p.1).unwrap_or(0.0);
    }
    let (a, b) = (t[k - 1], t[k]);
    let w = if b.0 > a.0 {
        ((x - a.0) / (b.0 - a.0)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    a.1 + w * (b.1 - a.1)
}

/// Local axes of an element along `x1`: z′ is global x made perpendicular to
/// the element (the chord direction) for lifting surfaces, global z for beams
/// along x (the fuselage); y′ = z′ × x′.
pub fn frame(x1: V3) -> M3 {
    let reference = if x1[0].abs() > 0.7 {
        [0.0, 0.0, 1.0]
    } else {
        [1.0, 0.0, 0.0]
    };
    let z = geom::unit(geom::sub(
        reference,
        geom::scale(x1, geom::dot(reference, x1)),
    ));
    let y = geom::cross(z, x1);
    [x1, y, z]
}

/// Arc lengths of the nodes of a beam: its points, plus interior nodes
/// spread over the segments by length, every interval split `refine` times.
fn node_arcs(axis: &Axis<'_>, nodes: usize, refine: usize) -> Vec<f64> {
    let segs = axis.cum.len() - 1;
    let total = axis.length();
    let interior = nodes.saturating_sub(segs + 1);
    // Largest-remainder split of the interior nodes over the segments.
    let want: Vec<f64> = (0..segs)
        .map(|k| interior as f64 * (axis.cum[k + 1] - axis.cum[k]) / total)
        .collect();
    let mut count: Vec<usize> = want.iter().map(|w| w.floor() as usize).collect();
    let mut left = interior - count.iter().sum::<usize>();
    let mut order: Vec<usize> = (0..segs).collect();
    order.sort_by(|&a, &b| (want[b] - want[b].floor()).total_cmp(&(want[a] - want[a].floor())));
    for k in order {
        if left == 0 {
            break;
        }
        count[k] += 1;
        left -= 1;
    }
    let mut arcs = vec![0.0];
    for (k, c) in count.iter().enumerate() {
        let intervals = (c + 1) * refine.max(1);
        let (a, b) = (axis.cum[k], axis.cum[k + 1]);
        for i in 1..=intervals {
            arcs.push(a + (b - a) * i as f64 / intervals as f64);
        }
    }
    arcs
}

/// Roles from geometry: the beam without `connect` is the fuselage; the
/// mirrored beam of largest span is the wing; other mirrored beams are
/// horizontal tails, and unmirrored ones rising in z vertical tails.
pub fn roles(def: &AirframeDef) -> Vec<Role> {
    let span = |b: &Beam| {
        let p = &b.points_m;
        (p[p.len() - 1][1] - p[0][1]).abs()
    };
    let wing = def
        .beams
        .iter()
        .enumerate()
        .filter(|(_, b)| b.mirror)
        .max_by(|a, b| span(a.1).total_cmp(&span(b.1)))
        .map(|(i, _)| i);
    def.beams
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let axis = Axis::new(b);
            if b.connect.is_none() && axis.dominant() == 0 {
                Role::Fuselage
            } else if Some(i) == wing {
                Role::Wing
            } else if b.mirror {
                Role::HorizontalTail
            } else if axis.dominant() == 2 {
                Role::VerticalTail
            } else {
                Role::Other
            }
        })
        .collect()
}

/// Builds the beams (both sides of mirrored ones) and their root connections.
pub fn mesh(def: &AirframeDef, refine: usize) -> Result<Mesh, AirframeError> {
    let roles = roles(def);
    let mut s = Structure::default();
    let mut built: Vec<BuiltBeam> = Vec::new();
    for (bi, b) in def.beams.iter().enumerate() {
        let axis = Axis::new(b);
        if axis.length() <= 0.0 {
            return Err(AirframeError::Section {
                beam: b.name.clone(),
                what: "its points have zero length".into(),
            });
        }
        let mat = &def.materials[b.material];
        let arcs = node_arcs(&axis, b.nodes, refine);
        // Sections at element midpoints, evaluated on the declared side.
        let mut sections = Vec::new();
        for w in arcs.windows(2) {
            let mid = 0.5 * (w[0] + w[1]);
            sections.push(Section {
                ea: mat.youngs_modulus_pa * axis.eval(&b.area, mid, "A")?,
                gj: mat.shear_modulus_pa * axis.eval(&b.torsion, mid, "J")?,
                ei_y: mat.youngs_modulus_pa * axis.eval(&b.iyy, mid, "Iyy")?,
                ei_z: mat.youngs_modulus_pa * axis.eval(&b.izz, mid, "Izz")?,
            });
        }
        let sides: &[i8] = if b.mirror { &[1, -1] } else { &[1] };
        for &side in sides {
            let comp = s.components.len();
            s.components.push(Component {
                name: if side < 0 {
                    format!("{}.left", b.name)
                } else if b.mirror {
                    format!("{}.right", b.name)
                } else {
                    b.name.clone()
                },
                side,
            });
            let place = |p: V3| if side < 0 { geom::mirror(p) } else { p };
            let nodes: Vec<usize> = arcs
                .iter()
                .map(|&a| s.add_node(place(axis.at(a)), comp))
                .collect();
            for (k, sec) in sections.iter().enumerate() {
                let (n0, n1) = (nodes[k], nodes[k + 1]);
                let x1 = geom::unit(geom::sub(s.nodes[n1], s.nodes[n0]));
                s.elements.push(Element {
                    nodes: [n0, n1],
                    frame: frame(x1),
                    section: *sec,
                    component: comp,
                });
            }
            built.push(BuiltBeam {
                beam: bi,
                component: comp,
                role: roles[bi],
                nodes,
                arc: arcs.clone(),
                side,
            });
        }
    }
    // Roots tied to the nearest node of the beam they connect to (same side).
    for i in 0..built.len() {
        let b = &def.beams[built[i].beam];
        let Some(parent) = &b.connect else { continue };
        let Some(pi) = def.beams.iter().position(|x| &x.name == parent) else {
            continue;
        };
        let side = built[i].side;
        let target = built
            .iter()
            .filter(|x| x.beam == pi)
            .find(|x| x.side == side || !def.beams[pi].mirror)
            .map(|x| x.nodes.clone())
            .unwrap_or_default();
        let root = built[i].nodes[0];
        if let Some(m) = nearest(&s, &target, s.nodes[root]) {
            s.tie(root, m);
        }
    }
    Ok(Mesh {
        structure: s,
        beams: built,
        roles,
    })
}

/// The node of `among` nearest to `p`.
pub fn nearest(s: &Structure, among: &[usize], p: V3) -> Option<usize> {
    among.iter().copied().min_by(|&a, &b| {
        geom::norm(geom::sub(s.nodes[a], p)).total_cmp(&geom::norm(geom::sub(s.nodes[b], p)))
    })
}
