//! The synthesised network: a series/parallel tree whose leaves are springs,
//! dampers, inerters or netlist sections (a Brune cycle with a lever), and
//! its two renderings, `.lgn` text and a flat node/edge graph.

use serde::Serialize;

use crate::model::{Edge as ModelEdge, EdgeKind, Expr, Net, NetKind, Netlist, NodeId};
pub use crate::network::graph::{Edge, Graph};
use crate::source::Span;
use crate::units::Dim;

/// A synthesised mechanical network (values in SI).
#[derive(Debug, Clone, PartialEq)]
pub enum Tree {
    /// Spring of stiffness k (N/m): Q = k/s.
    Spring(f64),
    /// Damper of coefficient c (N·s/m): Q = c.
    Damper(f64),
    /// Inerter of inertance b (kg): Q = b s.
    Inerter(f64),
    /// Impedances add.
    Series(Vec<Tree>),
    /// Admittances add.
    Parallel(Vec<Tree>),
    /// A section that is not series/parallel, between its nodes 0 and 1.
    Section(Box<Section>),
}

/// A netlist section: sub-networks between numbered nodes (0 and 1 are its
/// terminals) and levers.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// Number of nodes, terminals included.
    pub nodes: usize,
    /// (network, from, to).
    pub edges: Vec<(Tree, usize, usize)>,
    /// (ratio, primary pair, secondary pair): primary relative velocity is
    /// `ratio` times the secondary's.
    pub levers: Vec<(f64, [usize; 4])>,
}

/// Element counts by kind.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct Counts {
    pub springs: usize,
    pub dampers: usize,
    pub inerters: usize,
    pub levers: usize,
}

impl Counts {
    /// Springs, dampers and inerters (levers excluded).
    pub fn elements(&self) -> usize {
        self.springs + self.dampers + self.inerters
    }

    /// Every part, levers included (what `auto` minimises).
    pub fn total(&self) -> usize {
        self.elements() + self.levers
    }
}

/// One element of the flat list, in SI.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ElementValue {
    pub kind: &'static str,
    pub value: f64,
}

impl Tree {
    /// A series chain, flattening nested chains; one part is itself.
    pub fn series(parts: Vec<Tree>) -> Tree {
        Tree::join(parts, true)
    }

    /// A parallel group, flattening nested groups; one part is itself.
    pub fn parallel(parts: Vec<Tree>) -> Tree {
        Tree::join(parts, false)
    }

    fn join(parts: Vec<Tree>, series: bool) -> Tree {
        let mut flat = Vec::new();
        for p in parts {
            match p {
                Tree::Series(v) if series => flat.extend(v),
                Tree::Parallel(v) if !series => flat.extend(v),
                other => flat.push(other),
            }
        }
        if flat.len() == 1 {
            return flat.remove(0);
        }
        if series {
            Tree::Series(flat)
        } else {
            Tree::Parallel(flat)
        }
    }

    /// Element counts by kind.
    pub fn counts(&self) -> Counts {
        let mut c = Counts::default();
        self.visit(&mut |t| match t {
            Tree::Spring(_) => c.springs += 1,
            Tree::Damper(_) => c.dampers += 1,
            Tree::Inerter(_) => c.inerters += 1,
            Tree::Section(s) => c.levers += s.levers.len(),
            _ => {}
        });
        c
    }

    /// The springs, dampers and inerters in order of appearance.
    pub fn elements(&self) -> Vec<ElementValue> {
        let mut out = Vec::new();
        self.visit(&mut |t| {
            if let Some((kind, value)) = t.leaf() {
                out.push(ElementValue { kind, value });
            }
        });
        out
    }

    /// Whether every element value and lever ratio is positive and finite.
    pub fn all_positive(&self) -> bool {
        let mut ok = true;
        self.visit(&mut |t| {
            if let Some((_, v)) = t.leaf() {
                ok &= v.is_finite() && v > 0.0;
            }
            if let Tree::Section(s) = t {
                ok &= s.levers.iter().all(|(r, _)| r.is_finite() && *r > 0.0);
            }
        });
        ok
    }

    /// Multiplies spring, damper and inerter values (for magnitude scaling).
    pub fn map_values(&mut self, f: &dyn Fn(&'static str, f64) -> f64) {
        match self {
            Tree::Spring(v) => *v = f("spring", *v),
            Tree::Damper(v) => *v = f("damper", *v),
            Tree::Inerter(v) => *v = f("inerter", *v),
            Tree::Series(p) | Tree::Parallel(p) => p.iter_mut().for_each(|t| t.map_values(f)),
            Tree::Section(s) => s.edges.iter_mut().for_each(|(t, _, _)| t.map_values(f)),
        }
    }

    fn leaf(&self) -> Option<(&'static str, f64)> {
        match self {
            Tree::Spring(v) => Some(("spring", *v)),
            Tree::Damper(v) => Some(("damper", *v)),
            Tree::Inerter(v) => Some(("inerter", *v)),
            _ => None,
        }
    }

    fn visit(&self, f: &mut dyn FnMut(&Tree)) {
        f(self);
        match self {
            Tree::Series(p) | Tree::Parallel(p) => p.iter().for_each(|t| t.visit(f)),
            Tree::Section(s) => s.edges.iter().for_each(|(t, _, _)| t.visit(f)),
            _ => {}
        }
    }

    fn has_section(&self) -> bool {
        let mut found = false;
        self.visit(&mut |t| found |= matches!(t, Tree::Section(_)));
        found
    }

    /// The `.lgn` expression of a series/parallel tree (no sections).
    fn expr(&self, top: bool) -> String {
        match self {
            Tree::Spring(v) => format!("spring({} N/m)", num(*v)),
            Tree::Damper(v) => format!("damper({} N*s/m)", num(*v)),
            Tree::Inerter(v) => format!("inerter({} kg)", num(*v)),
            Tree::Series(p) | Tree::Parallel(p) => {
                let op = if matches!(self, Tree::Series(_)) {
                    " -- "
                } else {
                    " || "
                };
                let inner: Vec<String> = p.iter().map(|t| t.expr(false)).collect();
                let joined = inner.join(op);
                if top {
                    joined
                } else {
                    format!("({joined})")
                }
            }
            Tree::Section(_) => String::from("<section>"),
        }
    }

    /// The flat graph between terminals `a` and `b`.
    pub fn graph(&self) -> Graph {
        let mut g = Flat {
            next: 0,
            edges: Vec::new(),
        };
        g.place(self, "a".to_string(), "b".to_string());
        Graph {
            terminals: ["a".to_string(), "b".to_string()],
            edges: g.edges,
        }
    }

    /// The network in the model's own network type, with SI numbers and no
    /// spans, for the network algebra: the series/parallel tree as it is, or,
    /// when it holds a section, the whole network as one netlist between
    /// `a` and `b` (the structure [`Tree::to_lgn`] writes, so that the
    /// algebra sees exactly what a user of the written file gets).
    pub fn to_net(&self) -> Net {
        if !self.has_section() {
            return self.sp_net();
        }
        let mut nodes: Vec<(String, Span)> = Vec::new();
        let mut node = |name: &str| -> NodeId {
            match nodes.iter().position(|(n, _)| n == name) {
                Some(i) => NodeId(i as u32),
                None => {
                    nodes.push((name.to_string(), Span::DETACHED));
                    NodeId(nodes.len() as u32 - 1)
                }
            }
        };
        let terminals = [node("a"), node("b")];
        let mut edges = Vec::new();
        for e in self.graph().edges {
            let mut element = |leaf: Tree, from: String, to: String| {
                let (a, b) = (node(&from), node(&to));
                EdgeKind::Element(Box::new(leaf.sp_net()), a, b)
            };
            let kind = match e {
                Edge::Spring { value, from, to } => element(Tree::Spring(value), from, to),
                Edge::Damper { value, from, to } => element(Tree::Damper(value), from, to),
                Edge::Inerter { value, from, to } => element(Tree::Inerter(value), from, to),
                Edge::Lever {
                    ratio,
                    primary,
                    secondary,
                } => EdgeKind::Lever {
                    ratio: si(ratio, Dim::ONE),
                    primary: [node(&primary[0]), node(&primary[1])],
                    secondary: [node(&secondary[0]), node(&secondary[1])],
                },
            };
            edges.push(ModelEdge {
                kind,
                span: Span::DETACHED,
            });
        }
        detached(NetKind::Netlist(Netlist {
            nodes,
            terminals,
            edges,
        }))
    }

    /// A tree without sections as series/parallel network nodes.
    fn sp_net(&self) -> Net {
        match self {
            Tree::Spring(k) => detached(NetKind::Spring(si(*k, Dim::STIFFNESS))),
            Tree::Damper(c) => detached(NetKind::Damper(si(*c, Dim::DAMPING))),
            Tree::Inerter(b) => detached(NetKind::Inerter(si(*b, Dim::MASS))),
            Tree::Series(parts) => {
                detached(NetKind::Series(parts.iter().map(Tree::sp_net).collect()))
            }
            Tree::Parallel(parts) => {
                detached(NetKind::Parallel(parts.iter().map(Tree::sp_net).collect()))
            }
            Tree::Section(_) => self.to_net(),
        }
    }

    /// A `.lgn` network definition named `name`, with doc lines `doc`.
    pub fn to_lgn(&self, name: &str, doc: &[String]) -> String {
        let mut out = String::new();
        for d in doc {
            out.push_str(&format!("/// {d}\n"));
        }
        if !self.has_section() {
            out.push_str(&format!("network {name} = {};\n", self.expr(true)));
            return out;
        }
        out.push_str(&format!("network {name} between a, b {{\n"));
        for e in self.graph().edges {
            match e {
                Edge::Spring { value, from, to } => {
                    out.push_str(&element_line(Tree::Spring(value), &from, &to))
                }
                Edge::Damper { value, from, to } => {
                    out.push_str(&element_line(Tree::Damper(value), &from, &to))
                }
                Edge::Inerter { value, from, to } => {
                    out.push_str(&element_line(Tree::Inerter(value), &from, &to))
                }
                Edge::Lever {
                    ratio,
                    primary,
                    secondary,
                } => out.push_str(&format!(
                    "    lever({}) from ({}, {}) to ({}, {});\n",
                    num(ratio),
                    primary[0],
                    primary[1],
                    secondary[0],
                    secondary[1]
                )),
            }
        }
        out.push_str("}\n");
        out
    }
}

/// Shortest round-trip decimal text of a value (exact on re-reading).
fn num(v: f64) -> String {
    format!("{v:e}")
}

struct Flat {
    next: usize,
    edges: Vec<Edge>,
}

impl Flat {
    fn fresh(&mut self) -> String {
        self.next += 1;
        format!("n{}", self.next)
    }

    fn place(&mut self, t: &Tree, from: String, to: String) {
        match t {
            Tree::Series(parts) => {
                let mut at = from;
                for (i, p) in parts.iter().enumerate() {
                    let next = if i + 1 == parts.len() {
                        to.clone()
                    } else {
                        self.fresh()
                    };
                    self.place(p, at, next.clone());
                    at = next;
                }
            }
            Tree::Parallel(parts) => {
                for p in parts {
                    self.place(p, from.clone(), to.clone());
                }
            }
            Tree::Section(s) => {
                let mut names: Vec<String> = vec![from, to];
                for _ in 2..s.nodes {
                    names.push(self.fresh());
                }
                for (sub, i, j) in &s.edges {
                    self.place(sub, names[*i].clone(), names[*j].clone());
                }
                for (ratio, [p1, p2, q1, q2]) in &s.levers {
                    self.edges.push(Edge::Lever {
                        ratio: *ratio,
                        primary: [names[*p1].clone(), names[*p2].clone()],
                        secondary: [names[*q1].clone(), names[*q2].clone()],
                    });
                }
            }
            leaf => match *leaf {
                Tree::Spring(value) => self.edges.push(Edge::Spring { value, from, to }),
                Tree::Damper(value) => self.edges.push(Edge::Damper { value, from, to }),
                Tree::Inerter(value) => self.edges.push(Edge::Inerter { value, from, to }),
                _ => {}
            },
        }
    }
}

fn detached(kind: NetKind) -> Net {
    Net {
        kind,
        span: Span::DETACHED,
    }
}

fn si(v: f64, dim: Dim) -> Expr {
    Expr::number(v, Some(dim), Span::DETACHED)
}

/// A netlist line of the `.lgn` text: one element between two nodes.
fn element_line(t: Tree, from: &str, to: &str) -> String {
    format!("    {} from {from} to {to};\n", t.expr(true))
}
