//! Network expressions: elements, `||` and `--`, levers, instances of named
//! networks (arity, named arguments, defaults, kinds) and netlists.

use std::collections::HashMap;

use super::{Checker, Ctx, Scope};
use crate::ast;
use crate::diag::{did_you_mean, Diagnostic};
use crate::model::*;
use crate::source::Span;
use crate::units::Dim;

/// A built-in element: its parameters (name, dimension, kind text).
struct Builtin {
    name: &'static str,
    params: &'static [(&'static str, Dim, &'static str)],
}

const BUILTINS: &[Builtin] = &[
    Builtin {
        name: "spring",
        params: &[("k", Dim::STIFFNESS, "a stiffness")],
    },
    Builtin {
        name: "damper",
        params: &[("c", Dim::DAMPING, "a damping coefficient")],
    },
    Builtin {
        name: "inerter",
        params: &[("b", Dim::MASS, "an inertance")],
    },
    Builtin {
        name: "orifice",
        params: &[("C0", Dim::QUADRATIC_DAMPING, "an orifice coefficient")],
    },
    Builtin {
        name: "gas_spring",
        params: &[
            ("F0", Dim::FORCE, "a force"),
            ("gamma", Dim::ONE, "a polytropic exponent"),
            ("stroke", Dim::LENGTH, "a stroke"),
        ],
    },
    Builtin {
        name: "lever",
        params: &[("ratio", Dim::ONE, "a lever ratio")],
    },
    Builtin {
        name: "recoil_orifice",
        params: &[("Cr", Dim::QUADRATIC_DAMPING, "an orifice coefficient")],
    },
    Builtin {
        name: "friction",
        params: &[("Ff", Dim::FORCE, "a friction force")],
    },
    Builtin {
        name: "seal_friction",
        params: &[("mu", Dim::ONE, "a friction coefficient")],
    },
    Builtin {
        name: "bearing_friction",
        params: &[("mu", Dim::ONE, "a friction coefficient")],
    },
];

impl Checker<'_> {
    /// Checks a network item.
    pub fn network(
        &mut self,
        id: ItemId,
        n: &ast::NetworkItem,
        module: ModuleId,
    ) -> Option<NetworkDef> {
        let params = self.sigs.get(&id)?.clone();
        let scope = Scope {
            module,
            ctx: Ctx::Params(&params),
        };
        let body = match &n.body {
            ast::NetworkBody::Expr(e) => self.net(e, &scope)?,
            ast::NetworkBody::Netlist(nl) => Net {
                kind: NetKind::Netlist(self.netlist(nl, &scope)?),
                span: nl.span,
            },
        };
        Some(NetworkDef { params, body })
    }

    /// Checks an expression that must be a network.
    pub fn net(&mut self, e: &ast::Expr, scope: &Scope<'_>) -> Option<Net> {
        let span = e.span;
        match &e.kind {
            ast::ExprKind::Paren(inner) => self.net(inner, scope).map(|n| Net { span, ..n }),
            ast::ExprKind::Chain(first, rest)
                if rest.first().is_some_and(|(op, _)| {
                    matches!(op, ast::BinOp::Parallel | ast::BinOp::Series)
                }) =>
            {
                // The parser puts one operator in a network chain (E0004
                // otherwise); a bracketed part stays one part.
                let parallel = rest[0].0 == ast::BinOp::Parallel;
                let mut parts = Vec::with_capacity(rest.len() + 1);
                let mut ok = true;
                for side in std::iter::once(&**first).chain(rest.iter().map(|(_, x)| x)) {
                    match self.net(side, scope) {
                        Some(n) => parts.push(n),
                        None => ok = false,
                    }
                }
                if !ok {
                    return None;
                }
                let kind = if parallel {
                    NetKind::Parallel(parts)
                } else {
                    NetKind::Series(parts)
                };
                Some(Net { kind, span })
            }
            ast::ExprKind::Call(callee, args) => self.net_call(callee, args, span, scope),
            ast::ExprKind::Path(segs) if segs.len() == 1 => {
                self.net_call(&segs[0], &[], span, scope)
            }
            _ => {
                let mut d = Diagnostic::error("E0122", "invalid value", span, "expected a network");
                d = d.with_hint("build networks from spring(k), damper(c), inerter(b), `||` (parallel) and `--` (series)");
                self.report(d);
                None
            }
        }
    }

    fn net_call(
        &mut self,
        callee: &ast::Ident,
        args: &[ast::Arg],
        span: Span,
        scope: &Scope<'_>,
    ) -> Option<Net> {
        if let Some(b) = BUILTINS.iter().find(|b| b.name == callee.name) {
            return self.builtin(b, callee, args, span, scope);
        }
        let Some(id) = self.model.module(scope.module).lookup(&callee.name) else {
            if let Ctx::Params(ps) = scope.ctx {
                if ps.iter().any(|p| p.name == callee.name) {
                    self.report(
                        Diagnostic::error(
                            "E0122",
                            "invalid value",
                            span,
                            format!("`{}` is a parameter, not a network", callee.name),
                        )
                        .with_hint(format!(
                            "use it as an element value, e.g. `spring({})`",
                            callee.name
                        )),
                    );
                    return None;
                }
            }
            let mut d = Diagnostic::error(
                "E0101",
                "unknown name",
                callee.span,
                format!("no network named `{}`", callee.name),
            );
            let m = self.model.module(scope.module);
            let mut names: Vec<&str> = BUILTINS.iter().map(|b| b.name).collect();
            names.extend(m.items.keys().map(String::as_str));
            names.extend(m.imports.keys().map(String::as_str));
            if let Some(s) = did_you_mean(&callee.name, names) {
                d = d.with_hint(format!("did you mean `{s}`?"));
            } else {
                d = d.with_hint("elements are spring, damper, inerter, lever, orifice, gas_spring, recoil_orifice, friction, seal_friction and bearing_friction; other networks must be defined or imported with `use`");
            }
            self.report(d);
            return None;
        };
        let kind = self.model.item(id).def.kind();
        if kind != ItemKindName::Network {
            let mut d = Diagnostic::error(
                "E0106",
                "wrong kind of item",
                callee.span,
                format!("`{}` is a {}, not a network", callee.name, kind.keyword()),
            )
            .with_secondary(self.model.item(id).name_span, "defined here");
            if kind == ItemKindName::Target {
                d = d.with_hint(format!(
                    "realise the target as a network with `lgnc synth FILE {}`",
                    callee.name
                ));
            }
            self.report(d);
            return None;
        }
        let params = self.sigs.get(&id)?.clone();
        let args = self.bind_args(
            &callee.name,
            &params,
            args,
            span,
            self.model.item(id).name_span,
            scope,
        )?;
        Some(Net {
            kind: NetKind::Instance {
                network: crate::model::Id::unchecked(id),
                args,
            },
            span,
        })
    }

    /// Matches positional and named arguments to parameters, filling defaults.
    fn bind_args(
        &mut self,
        callee: &str,
        params: &[ParamDef],
        args: &[ast::Arg],
        span: Span,
        def_span: Span,
        scope: &Scope<'_>,
    ) -> Option<Vec<Expr>> {
        let mut bound: Vec<Option<Expr>> = vec![None; params.len()];
        let mut given_at: Vec<Option<Span>> = vec![None; params.len()];
        let mut ok = true;
        let mut positional = 0;
        for a in args {
            let index = match &a.name {
                Some(n) => match params.iter().position(|p| p.name == n.name) {
                    Some(i) => i,
                    None => {
                        let mut d = Diagnostic::error(
                            "E0111",
                            "unknown argument",
                            n.span,
                            format!("`{callee}` has no parameter `{}`", n.name),
                        );
                        if let Some(s) =
                            did_you_mean(&n.name, params.iter().map(|p| p.name.as_str()))
                        {
                            d = d.with_hint(format!("did you mean `{s}`?"));
                        } else {
                            d = d.with_note(format!(
                                "parameters: {}",
                                params
                                    .iter()
                                    .map(|p| p.name.as_str())
                                    .collect::<Vec<_>>()
                                    .join(", ")
                            ));
                        }
                        self.report(
                            d.with_secondary(def_span, format!("`{callee}` is defined here")),
                        );
                        ok = false;
                        continue;
                    }
                },
                None => {
                    let i = positional;
                    positional += 1;
                    if i >= params.len() {
                        self.report(
                            Diagnostic::error(
                                "E0110",
                                "wrong number of arguments",
                                a.value.span,
                                format!(
                                    "`{callee}` takes {} argument(s); this is argument {}",
                                    params.len(),
                                    i + 1
                                ),
                            )
                            .with_secondary(def_span, format!("`{callee}` is defined here")),
                        );
                        ok = false;
                        continue;
                    }
                    i
                }
            };
            if let Some(first) = given_at[index] {
                self.report(
                    Diagnostic::error(
                        "E0111",
                        "argument given twice",
                        a.value.span,
                        format!("parameter `{}` is given again here", params[index].name),
                    )
                    .with_secondary(first, "first given here"),
                );
                ok = false;
                continue;
            }
            given_at[index] = Some(a.value.span);
            let p = &params[index];
            let what = if p.span.is_detached() {
                format!("the {} argument of `{callee}`", p.name)
            } else {
                format!("parameter `{}` of `{callee}`", p.name)
            };
            let checked = self
                .expr(&a.value.expr, scope)
                .filter(|e| self.expect_dim(e, p.dim, &what, p.span).is_some());
            match checked {
                Some(e) => bound[index] = Some(e),
                None => {
                    // Given but wrong: not "missing" too.
                    bound[index] = Some(Expr::number(0.0, None, a.value.span));
                    ok = false;
                }
            }
        }
        let mut out = Vec::new();
        let mut missing = Vec::new();
        for (i, b) in bound.into_iter().enumerate() {
            match b {
                Some(e) => out.push(e),
                None => match params[i].default {
                    Some(v) => out.push(Expr::number(v, Some(params[i].dim), Span::DETACHED)),
                    None => missing.push(params[i].name.clone()),
                },
            }
        }
        if !missing.is_empty() {
            let list = missing
                .iter()
                .map(|m| format!("`{m}`"))
                .collect::<Vec<_>>()
                .join(", ");
            self.report(
                Diagnostic::error(
                    "E0110",
                    "wrong number of arguments",
                    span,
                    format!("missing {list}"),
                )
                .with_secondary(def_span, format!("`{callee}` is defined here"))
                .with_hint(format!(
                    "give every parameter without a default, e.g. `{callee}({} = ...)`",
                    missing[0]
                )),
            );
            return None;
        }
        ok.then_some(out)
    }

    fn builtin(
        &mut self,
        b: &Builtin,
        callee: &ast::Ident,
        args: &[ast::Arg],
        span: Span,
        scope: &Scope<'_>,
    ) -> Option<Net> {
        let is_lever = b.name == "lever";
        // A lever in a series/parallel expression takes the network it scales last.
        let (value_args, inner) = if is_lever && args.len() == 2 && args[1].name.is_none() {
            (&args[..1], Some(&args[1]))
        } else {
            (args, None)
        };
        let params: Vec<ParamDef> = b
            .params
            .iter()
            .map(|(n, d, k)| ParamDef {
                name: n.to_string(),
                span: Span::DETACHED,
                doc: Vec::new(),
                kind: k.to_string(),
                dim: *d,
                default: None,
            })
            .collect();
        let mut vals = self.bind_args(
            &callee.name,
            &params,
            value_args,
            span,
            Span::DETACHED,
            scope,
        )?;
        for v in &vals {
            if let Some(c) = v.constant() {
                if c < 0.0 || (is_lever && c == 0.0) {
                    self.report(
                        Diagnostic::error(
                            "E0203",
                            "value out of range",
                            v.span,
                            format!("{} must not be negative", b.params[0].2),
                        )
                        .with_note(format!("`{}` is {c}", callee.name))
                        .with_hint("passive elements have non-negative values"),
                    );
                    return None;
                }
            }
        }
        let kind = match b.name {
            "spring" => NetKind::Spring(vals.remove(0)),
            "damper" => NetKind::Damper(vals.remove(0)),
            "inerter" => NetKind::Inerter(vals.remove(0)),
            "orifice" => NetKind::Orifice(vals.remove(0)),
            name @ ("recoil_orifice" | "friction" | "seal_friction" | "bearing_friction") => {
                let loss = Loss::ALL
                    .iter()
                    .find(|(_, n)| *n == name)
                    .map(|(l, _)| *l)?;
                NetKind::Loss(loss, vals.remove(0))
            }
            "gas_spring" => {
                let stroke = vals.remove(2);
                let gamma = vals.remove(1);
                NetKind::GasSpring {
                    f0: vals.remove(0),
                    gamma,
                    stroke,
                }
            }
            _ => {
                let Some(inner) = inner else {
                    self.report(
                        Diagnostic::error(
                            "E0110",
                            "wrong number of arguments",
                            span,
                            "`lever(ratio, network)` needs the network it scales",
                        )
                        .with_hint("in a netlist, write `lever(ratio) from (a, b) to (c, d);`"),
                    );
                    return None;
                };
                let inner = self.net(&inner.value.expr, scope)?;
                self.lever_underflow(&vals[0]);
                NetKind::Lever {
                    ratio: vals.remove(0),
                    inner: Box::new(inner),
                }
            }
        };
        Some(Net { kind, span })
    }

    /// W0781 when a constant lever ratio is so small that its square (the
    /// factor on the admittance it scales) underflows to 0: the lever would
    /// silently be an open circuit.
    fn lever_underflow(&mut self, ratio: &Expr) {
        if let Some(r) = ratio.constant() {
            if r > 0.0 && r * r == 0.0 {
                self.report(
                    Diagnostic::warning(
                        "W0781",
                        "lever ratio underflows",
                        ratio.span,
                        "this ratio squared underflows to 0",
                    )
                    .with_note(format!(
                        "the lever scales admittance by ratio² = ({r:e})², which is 0 in \
                         64-bit floating point, so the lever is an open circuit"
                    ))
                    .with_hint("use a ratio above about 1.5e-162, or remove the lever if no force is meant to pass"),
                );
            }
        }
    }

    fn netlist(&mut self, nl: &ast::Netlist, scope: &Scope<'_>) -> Option<Netlist> {
        let mut nodes: Vec<(String, Span)> = Vec::new();
        let mut index: HashMap<String, NodeId> = HashMap::new();
        let mut node = |name: &ast::Ident, nodes: &mut Vec<(String, Span)>| -> NodeId {
            *index.entry(name.name.clone()).or_insert_with(|| {
                nodes.push((name.name.clone(), name.span));
                NodeId(nodes.len() as u32 - 1)
            })
        };
        let [ta, tb] = &nl.terminals;
        if ta.name == tb.name {
            self.report(
                Diagnostic::error(
                    "E0124",
                    "invalid network",
                    tb.span,
                    "both terminals are the same node",
                )
                .with_hint("a two-terminal network needs two distinct terminals"),
            );
            return None;
        }
        let terminals = [node(ta, &mut nodes), node(tb, &mut nodes)];
        let mut edges = Vec::new();
        let mut ok = true;
        for e in &nl.edges {
            let is_lever =
                matches!(&e.element.kind, ast::ExprKind::Call(c, _) if c.name == "lever");
            match (&e.from, &e.to) {
                (ast::NodeRef::Node(a), ast::NodeRef::Node(b)) if !is_lever => {
                    let Some(element) = self.net(&e.element, scope) else {
                        ok = false;
                        continue;
                    };
                    if a.name == b.name {
                        self.report(
                            Diagnostic::error(
                                "E0124",
                                "invalid network",
                                e.to.span(),
                                "this element connects a node to itself",
                            )
                            .with_hint("an element must join two different nodes"),
                        );
                        ok = false;
                        continue;
                    }
                    let (na, nb) = (node(a, &mut nodes), node(b, &mut nodes));
                    edges.push(Edge {
                        kind: EdgeKind::Element(Box::new(element), na, nb),
                        span: e.span,
                    });
                }
                (ast::NodeRef::Pair(a1, a2, _), ast::NodeRef::Pair(b1, b2, _)) if is_lever => {
                    let ast::ExprKind::Call(_, args) = &e.element.kind else {
                        continue;
                    };
                    if args.len() != 1 {
                        self.report(Diagnostic::error(
                            "E0110",
                            "wrong number of arguments",
                            e.element.span,
                            "a netlist lever takes only its ratio: `lever(2) from (a, b) to (c, d)`",
                        ));
                        ok = false;
                        continue;
                    }
                    let Some(ratio) = self.expr(&args[0].value.expr, scope) else {
                        ok = false;
                        continue;
                    };
                    if self
                        .expect_dim(&ratio, Dim::ONE, "a lever ratio", e.element.span)
                        .is_none()
                    {
                        ok = false;
                        continue;
                    }
                    if ratio.constant().is_some_and(|r| r <= 0.0) {
                        self.report(
                            Diagnostic::error(
                                "E0203",
                                "value out of range",
                                ratio.span,
                                "a lever ratio must be positive",
                            )
                            .with_hint("swap the primary and secondary pairs to reverse the lever"),
                        );
                        ok = false;
                        continue;
                    }
                    self.lever_underflow(&ratio);
                    let primary = [node(a1, &mut nodes), node(a2, &mut nodes)];
                    let secondary = [node(b1, &mut nodes), node(b2, &mut nodes)];
                    edges.push(Edge {
                        kind: EdgeKind::Lever {
                            ratio,
                            primary,
                            secondary,
                        },
                        span: e.span,
                    });
                }
                _ => {
                    let msg = if is_lever {
                        "a lever connects a node pair to a node pair: `lever(r) from (a, b) to (c, d)`"
                    } else {
                        "an element connects two nodes: `spring(k) from a to b`"
                    };
                    self.report(Diagnostic::error("E0124", "invalid network", e.span, msg));
                    ok = false;
                }
            }
        }
        if !ok {
            return None;
        }
        // Every internal node needs two connections and every terminal one; else it dangles.
        let mut degree = vec![0usize; nodes.len()];
        for e in &edges {
            match &e.kind {
                EdgeKind::Element(_, a, b) => {
                    degree[a.0 as usize] += 1;
                    degree[b.0 as usize] += 1;
                }
                EdgeKind::Lever {
                    primary, secondary, ..
                } => {
                    for n in primary.iter().chain(secondary) {
                        degree[n.0 as usize] += 1;
                    }
                }
            }
        }
        for (i, (name, span)) in nodes.iter().enumerate() {
            let need = if terminals.contains(&NodeId(i as u32)) {
                1
            } else {
                2
            };
            if degree[i] < need {
                self.report(
                    Diagnostic::error(
                        "E0124",
                        "invalid network",
                        *span,
                        format!(
                            "node `{name}` is connected to only {} element(s)",
                            degree[i]
                        ),
                    )
                    .with_note(
                        "an internal node needs at least two elements and a terminal at least one",
                    )
                    .with_hint("check the spelling of the node names"),
                );
                ok = false;
            }
        }
        // Every node must be reachable from the first terminal (a lever couples its four nodes).
        if ok {
            let mut parent: Vec<usize> = (0..nodes.len()).collect();
            fn root(p: &mut [usize], mut i: usize) -> usize {
                while p[i] != i {
                    p[i] = p[p[i]];
                    i = p[i];
                }
                i
            }
            let join = |a: NodeId, b: NodeId, p: &mut Vec<usize>| {
                let (ra, rb) = (root(p, a.0 as usize), root(p, b.0 as usize));
                p[ra] = rb;
            };
            for e in &edges {
                match &e.kind {
                    EdgeKind::Element(_, a, b) => join(*a, *b, &mut parent),
                    EdgeKind::Lever {
                        primary, secondary, ..
                    } => {
                        join(primary[0], primary[1], &mut parent);
                        join(primary[0], secondary[0], &mut parent);
                        join(secondary[0], secondary[1], &mut parent);
                    }
                }
            }
            let home = root(&mut parent, terminals[0].0 as usize);
            for (i, (name, span)) in nodes.iter().enumerate() {
                if root(&mut parent, i) != home {
                    self.report(
                        Diagnostic::error(
                            "E0124",
                            "invalid network",
                            *span,
                            format!(
                                "node `{name}` is not connected to terminal `{}`",
                                nodes[terminals[0].0 as usize].0
                            ),
                        )
                        .with_note("a netlist must be one connected two-terminal network")
                        .with_hint("connect the separate part, or remove it"),
                    );
                    ok = false;
                    break;
                }
            }
        }
        ok.then_some(Netlist {
            nodes,
            terminals,
            edges,
        })
    }
}
