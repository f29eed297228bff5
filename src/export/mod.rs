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
//! - [`Graph`] serialises (serde) as the graph itself, in JSON (`lgnc export --format json`):
//!   `{"terminals":[a,b],"edges":[{"kind":"spring","value":v,"from":n1,"to":n2},
//!   {"kind":"lever","ratio":r,"primary":[p1,p2],"secondary":[s1,s2]}]}`
//!   (values SI; node names are strings, unique ignoring case).

pub mod spice;

use std::collections::HashSet;

use crate::model::*;
use crate::network::{self, NetError};

pub use crate::network::graph::{Edge, Graph};

pub use crate::network::{element_count, MAX_ELEMENTS};

/// Flattens a network item with its parameters bound to `values` (SI, in
/// parameter order; missing values take the defaults); refused with
/// [`NetError::TooLarge`] when it would have more than [`MAX_ELEMENTS`].
pub fn flatten(model: &Model, id: NetworkId, values: &[Option<f64>]) -> Result<Graph, NetError> {
    let def = model.get(id);
    let bound = network::bind(&def.params, values)?;
    let elements = element_count(model, &def.body);
    if elements > MAX_ELEMENTS {
        return Err(NetError::TooLarge {
            elements,
            limit: MAX_ELEMENTS,
        });
    }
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
            NetKind::Orifice(_) | NetKind::GasSpring { .. } | NetKind::Loss(..) => {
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
                let def = self.model.get(*network);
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
        let v = serde_json::to_value(&g).expect("json");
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
