//! Export of networks to other tools.
//!
//! Every export starts from the same flattening: a network item at given
//! parameter values becomes a [`Graph`] of springs, dampers, inerters and
//! ideal levers between named nodes. Series/parallel expressions get internal
//! nodes, instances of named networks are expanded (their arguments
//! evaluated), netlists keep their node names (prefixed inside instances), and
//! `lever(n, net)` becomes a netlist lever with `net` on the primary side, the
//! side that moves n times as fast as the terminals.
//!
//! - [`spice`]: the electrical analogue as a SPICE netlist (mobility analogy).
//! - [`Graph::to_json`]: the graph itself, as JSON:
//!   `{"terminals":[a,b],"edges":[{"kind":"spring","value":v,"from":n1,"to":n2},
//!   {"kind":"lever","ratio":r,"primary":[p1,p2],"secondary":[s1,s2]}]}`
//!   (values SI; node names are strings, unique ignoring case).

pub mod spice;

use std::collections::HashSet;

use serde::{Deserialize, Serialize};

use crate::algebra::C64;
use crate::model::*;
use crate::network::{self, NetError};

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
        let index = |i: usize| (i != ground).then_some(if i < ground { i } else { i - 1 });
        let n = nodes.len() - 1;
        let size = n + levers.len();
        let zero = C64::new(0.0, 0.0);
        let mut a = vec![vec![zero; size]; size];
        let mut rhs = vec![zero; size];
        for (i, j, y) in &elements {
            let (i, j) = (index(*i), index(*j));
            if let Some(i) = i {
                a[i][i] += y;
            }
            if let Some(j) = j {
                a[j][j] += y;
            }
            if let (Some(i), Some(j)) = (i, j) {
                a[i][j] -= y;
                a[j][i] -= y;
            }
        }
        for (k, (r, [p0, p1, s0, s1])) in levers.iter().enumerate() {
            let k = n + k;
            for (node, c) in [(*p0, 1.0), (*p1, -1.0), (*s0, -r), (*s1, *r)] {
                if let Some(i) = index(node) {
                    a[i][k] += c;
                    a[k][i] += c;
                }
            }
        }
        let input = index(at(&self.terminals[0]))?;
        rhs[input] = C64::new(1.0, 0.0);
        for col in 0..size {
            let p = (col..size).max_by(|&x, &y| a[x][col].norm().total_cmp(&a[y][col].norm()))?;
            if a[p][col].norm() == 0.0 {
                return None;
            }
            a.swap(col, p);
            rhs.swap(col, p);
            let (top, rest) = a.split_at_mut(col + 1);
            let pivot_row = &top[col];
            for (k, row) in rest.iter_mut().enumerate() {
                let f = row[col] / pivot_row[col];
                if f.norm() == 0.0 {
                    continue;
                }
                for (x, p) in row[col..].iter_mut().zip(&pivot_row[col..]) {
                    *x -= f * p;
                }
                let t = f * rhs[col];
                rhs[col + 1 + k] -= t;
            }
        }
        let mut x = vec![zero; size];
        for r in (0..size).rev() {
            let mut acc = rhs[r];
            for c in r + 1..size {
                acc -= a[r][c] * x[c];
            }
            x[r] = acc / a[r][r];
        }
        let q = C64::new(1.0, 0.0) / x[input];
        (q.re.is_finite() && q.im.is_finite()).then_some(q)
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

    /// The graph as a JSON document (pretty-printed).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|_| "{}".to_string())
    }
}

/// Flattens a network item with its parameters bound to `values` (SI, in
/// parameter order; missing values take the defaults).
pub fn flatten(model: &Model, id: ItemId, values: &[Option<f64>]) -> Result<Graph, NetError> {
    let def = model.network(id).ok_or(NetError::Invalid)?;
    let bound = network::bind(&def.params, values)?;
    let mut b = Builder {
        model,
        edges: Vec::new(),
        used: HashSet::new(),
        counter: 0,
    };
    let terminals = match &def.body.kind {
        NetKind::Netlist(nl) => [
            b.fresh(&nl.nodes[nl.terminals[0].0 as usize].0),
            b.fresh(&nl.nodes[nl.terminals[1].0 as usize].0),
        ],
        _ => [b.fresh("a"), b.fresh("b")],
    };
    b.net(&def.body, &bound, &terminals[0], &terminals[1], "")?;
    Ok(Graph {
        terminals,
        edges: b.edges,
    })
}

/// Parameter values of the network being expanded.
struct Values<'a>(&'a [f64]);

impl Env for Values<'_> {
    fn param(&self, i: usize) -> Option<f64> {
        self.0.get(i).copied()
    }
}

fn value(e: &Expr, values: &[f64]) -> Result<f64, NetError> {
    match e.eval(&Values(values)) {
        Some(v) if v.is_finite() => Ok(v),
        Some(_) => Err(NetError::NotFinite { span: e.span }),
        None => Err(NetError::Unbound {
            name: "a parameter".into(),
        }),
    }
}

struct Builder<'m> {
    model: &'m Model,
    edges: Vec<Edge>,
    /// Node names in use, lower-cased (SPICE ignores case).
    used: HashSet<String>,
    /// Counter for internal node names.
    counter: usize,
}

impl Builder<'_> {
    /// A new node name based on `want`, unique ignoring case.
    fn fresh(&mut self, want: &str) -> String {
        let base: String = want
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '_' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        let base = if base.is_empty() {
            "n".to_string()
        } else {
            base
        };
        let mut name = base.clone();
        let mut k = 2;
        while !self.used.insert(name.to_ascii_lowercase()) {
            name = format!("{base}_{k}");
            k += 1;
        }
        name
    }

    /// A new internal node under `prefix`.
    fn internal(&mut self, prefix: &str) -> String {
        self.counter += 1;
        let want = format!("{prefix}x{}", self.counter);
        self.fresh(&want)
    }

    /// Adds `net` (whose parameters have `values`) between `from` and `to`.
    fn net(
        &mut self,
        net: &Net,
        values: &[f64],
        from: &str,
        to: &str,
        prefix: &str,
    ) -> Result<(), NetError> {
        let (from_s, to_s) = (from.to_string(), to.to_string());
        match &net.kind {
            NetKind::Spring(k) => self.edges.push(Edge::Spring {
                value: value(k, values)?,
                from: from_s,
                to: to_s,
            }),
            NetKind::Damper(c) => self.edges.push(Edge::Damper {
                value: value(c, values)?,
                from: from_s,
                to: to_s,
            }),
            NetKind::Inerter(b) => self.edges.push(Edge::Inerter {
                value: value(b, values)?,
                from: from_s,
                to: to_s,
            }),
            NetKind::Orifice(_) | NetKind::GasSpring { .. } => {
                return Err(NetError::Nonlinear { span: net.span })
            }
            NetKind::Lever { ratio, inner } => {
                // The inner network moves `ratio` times as fast as the terminals.
                let r = value(ratio, values)?;
                let m = self.internal(prefix);
                self.edges.push(Edge::Lever {
                    ratio: r,
                    primary: [m.clone(), to_s.clone()],
                    secondary: [from_s, to_s],
                });
                self.net(inner, values, &m, to, prefix)?;
            }
            NetKind::Parallel(parts) => {
                for p in parts {
                    self.net(p, values, from, to, prefix)?;
                }
            }
            NetKind::Series(parts) => {
                let mut left = from_s;
                for (i, p) in parts.iter().enumerate() {
                    let right = if i + 1 == parts.len() {
                        to_s.clone()
                    } else {
                        self.internal(prefix)
                    };
                    self.net(p, values, &left, &right, prefix)?;
                    left = right;
                }
            }
            NetKind::Instance { network, args } => {
                let def = self.model.network(*network).ok_or(NetError::Invalid)?;
                let given: Vec<Option<f64>> = args
                    .iter()
                    .map(|a| value(a, values).map(Some))
                    .collect::<Result<_, _>>()?;
                let bound = network::bind(&def.params, &given)?;
                let inner_prefix = format!("{prefix}{}_", self.model.item(*network).name);
                self.net(&def.body, &bound, from, to, &inner_prefix)?;
            }
            NetKind::Netlist(nl) => {
                let mut names: Vec<String> = Vec::with_capacity(nl.nodes.len());
                for (i, (n, _)) in nl.nodes.iter().enumerate() {
                    names.push(if i == nl.terminals[0].0 as usize {
                        from_s.clone()
                    } else if i == nl.terminals[1].0 as usize {
                        to_s.clone()
                    } else {
                        self.fresh(&format!("{prefix}{n}"))
                    });
                }
                let at = |n: NodeId| names[n.0 as usize].clone();
                for e in &nl.edges {
                    match &e.kind {
                        EdgeKind::Element(inner, i, j) => {
                            let (i, j) = (at(*i), at(*j));
                            self.net(inner, values, &i, &j, prefix)?;
                        }
                        EdgeKind::Lever {
                            ratio,
                            primary,
                            secondary,
                        } => self.edges.push(Edge::Lever {
                            ratio: value(ratio, values)?,
                            primary: [at(primary[0]), at(primary[1])],
                            secondary: [at(secondary[0]), at(secondary[1])],
                        }),
                    }
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_shape() {
        let g = Graph {
            terminals: ["a".into(), "b".into()],
            edges: vec![
                Edge::Spring {
                    value: 2.0,
                    from: "a".into(),
                    to: "b".into(),
                },
                Edge::Lever {
                    ratio: 2.0,
                    primary: ["m".into(), "b".into()],
                    secondary: ["a".into(), "b".into()],
                },
            ],
        };
        let v: serde_json::Value = serde_json::from_str(&g.to_json()).expect("json");
        assert_eq!(v["terminals"], serde_json::json!(["a", "b"]));
        assert_eq!(
            v["edges"][0],
            serde_json::json!({"kind": "spring", "value": 2.0, "from": "a", "to": "b"})
        );
        assert_eq!(
            v["edges"][1],
            serde_json::json!({"kind": "lever", "ratio": 2.0, "primary": ["m", "b"], "secondary": ["a", "b"]})
        );
        assert_eq!(g.nodes(), vec!["a", "b", "m"]);
    }
}
