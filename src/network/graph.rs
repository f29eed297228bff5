//! The flat network graph: springs, dampers, inerters and ideal levers
//! between named nodes — the one graph type of lgnc, which `export`
//! flattens networks into (SPICE, JSON) and `synth` renders its trees as —
//! and its complex nodal analysis at s = jω.
//!
//! Invariant: values are SI; a graph is read-only once built (node indices
//! are the order of first appearance, terminals first).

use std::collections::HashSet;

use serde::{Deserialize, Serialize};

use crate::algebra::C64;

/// A flattened linear network: elements and levers between named nodes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Graph {
    /// The two terminals; the admittance is seen between them.
    pub terminals: [String; 2],
    pub edges: Vec<Edge>,
}

/// One element of a [`Graph`]; values in SI.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Edge {
    /// Stiffness k (N/m): admittance k/s.
    Spring {
        value: f64,
        from: String,
        to: String,
    },
    /// Damping c (N·s/m): admittance c.
    Damper {
        value: f64,
        from: String,
        to: String,
    },
    /// Inertance b (kg): admittance b s.
    Inerter {
        value: f64,
        from: String,
        to: String,
    },
    /// An ideal lever: the primary pair's relative velocity is `ratio` times
    /// the secondary pair's, and power is conserved.
    Lever {
        ratio: f64,
        primary: [String; 2],
        secondary: [String; 2],
    },
}

impl Graph {
    /// The node names in order of first appearance (terminals first).
    pub fn nodes(&self) -> Vec<String> {
        let mut seen = HashSet::new();
        let mut out = Vec::new();
        let mut add = |n: &String| {
            if seen.insert(n.clone()) {
                out.push(n.clone());
            }
        };
        self.terminals.iter().for_each(&mut add);
        for e in &self.edges {
            match e {
                Edge::Spring { from, to, .. }
                | Edge::Damper { from, to, .. }
                | Edge::Inerter { from, to, .. } => {
                    add(from);
                    add(to);
                }
                Edge::Lever {
                    primary, secondary, ..
                } => primary.iter().chain(secondary).for_each(&mut add),
            }
        }
        out
    }

    /// The admittance F/V at s = jω by complex nodal analysis: node
    /// velocities relative to the second terminal plus one force per lever,
    /// Gaussian elimination with partial pivoting. A part of the graph that
    /// reaches the terminals only through levers is tied to the second
    /// terminal (which moves no force). `None` when the equations are singular
    /// or the result is not finite.
    ///
    /// This is independent of the rational admittance of
    /// [`crate::network`], and robust where forming the rational loses
    /// accuracy; it serves as a check and to choose the SPICE scale.
    pub fn admittance_jw(&self, omega: f64) -> Option<C64> {
        let nodes = self.nodes();
        let index_of: std::collections::HashMap<&str, usize> = nodes
            .iter()
            .enumerate()
            .map(|(i, n)| (n.as_str(), i))
            .collect();
        let at = |n: &String| index_of.get(n.as_str()).copied().unwrap_or(0);
        let ground = at(&self.terminals[1]);
        let s = C64::new(0.0, omega);
        let mut elements: Vec<(usize, usize, C64)> = Vec::new();
        let mut levers: Vec<(f64, [usize; 4])> = Vec::new();
        let mut parent: Vec<usize> = (0..nodes.len()).collect();
        fn root(p: &[usize], mut i: usize) -> usize {
            while p[i] != i {
                i = p[i];
            }
            i
        }
        let join = |p: &mut Vec<usize>, a: usize, b: usize| {
            let (ra, rb) = (root(p, a), root(p, b));
            p[ra] = rb;
        };
        for e in &self.edges {
            let (y, from, to) = match e {
                Edge::Spring { value, from, to } => (C64::new(*value, 0.0) / s, from, to),
                Edge::Damper { value, from, to } => (C64::new(*value, 0.0), from, to),
                Edge::Inerter { value, from, to } => (s * *value, from, to),
                Edge::Lever {
                    ratio,
                    primary,
                    secondary,
                } => {
                    let q = [
                        at(&primary[0]),
                        at(&primary[1]),
                        at(&secondary[0]),
                        at(&secondary[1]),
                    ];
                    join(&mut parent, q[0], q[1]);
                    join(&mut parent, q[2], q[3]);
                    levers.push((*ratio, q));
                    continue;
                }
            };
            if y.norm() != 0.0 {
                let (a, b) = (at(from), at(to));
                join(&mut parent, a, b);
                elements.push((a, b, y));
            }
        }
        join(&mut parent, at(&self.terminals[0]), ground);
        let grounded = root(&parent, ground);
        let mut tied = HashSet::new();
        for i in 0..nodes.len() {
            let r = root(&parent, i);
            if r != grounded && tied.insert(r) {
                elements.push((i, ground, C64::new(1.0, 0.0)));
            }
        }
        super::nodal::Nodal {
            nodes: nodes.len(),
            reference: ground,
            input: at(&self.terminals[0]),
            branches: elements,
            levers: &levers,
        }
        .admittance()
    }

    /// Frequencies (rad/s) where pairs of elements cross over: k/c, c/b and
    /// √(k/b) over every spring, damper and inerter (levers ignored); a
    /// rough guide to where the poles and zeros lie.
    pub fn corner_frequencies(&self) -> Vec<f64> {
        let (mut k, mut c, mut b) = (Vec::new(), Vec::new(), Vec::new());
        for e in &self.edges {
            match e {
                Edge::Spring { value, .. } if *value > 0.0 => k.push(*value),
                Edge::Damper { value, .. } if *value > 0.0 => c.push(*value),
                Edge::Inerter { value, .. } if *value > 0.0 => b.push(*value),
                _ => {}
            }
        }
        let mut out = Vec::new();
        for x in &k {
            out.extend(c.iter().map(|y| x / y));
            out.extend(b.iter().map(|y| (x / y).sqrt()));
        }
        for x in &c {
            out.extend(b.iter().map(|y| x / y));
        }
        out.retain(|w| w.is_finite() && *w > 0.0);
        out
    }
}
