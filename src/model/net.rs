//! Checked networks: elements, series/parallel compositions, instances of
//! named networks, levers and netlists.

use super::{Expr, ItemId, NetworkId};
use crate::source::Span;
use crate::units::Dim;

/// A parameter of a network or target.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamDef {
    pub name: String,
    pub span: Span,
    pub doc: Vec<String>,
    /// The kind name as written (`stiffness`), or the unit expression.
    pub kind: String,
    pub dim: Dim,
    /// The default value in SI units.
    pub default: Option<f64>,
}

/// A two-terminal network.
#[derive(Debug, Clone, PartialEq)]
pub struct Net {
    pub kind: NetKind,
    pub span: Span,
}

/// The kinds of network node.
#[derive(Debug, Clone, PartialEq)]
pub enum NetKind {
    /// A linear spring of stiffness k: admittance k/s.
    Spring(Expr),
    /// A linear damper of coefficient c: admittance c.
    Damper(Expr),
    /// An inerter of inertance b: admittance b s.
    Inerter(Expr),
    /// An orifice: F = C0 |v| v (nonlinear).
    Orifice(Expr),
    /// A polytropic gas spring: F = F0 (1 − x/stroke)^−γ (nonlinear).
    GasSpring { f0: Expr, gamma: Expr, stroke: Expr },
    /// A nonlinear loss of an oleo beyond the thesis's law (see [`Loss`]).
    Loss(Loss, Expr),
    /// A network seen through a lever of ratio n: admittance n² Q.
    Lever { ratio: Expr, inner: Box<Net> },
    /// Impedances add.
    Series(Vec<Net>),
    /// Admittances add.
    Parallel(Vec<Net>),
    /// A named network with every argument given (defaults filled in).
    Instance { network: NetworkId, args: Vec<Expr> },
    /// Elements between named nodes.
    Netlist(Netlist),
}

/// The oleo's losses beyond the orifice (Currey 1988, ch. 5; Milwitzky &
/// Cook, NACA Report 1154), each nonlinear, with one value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Loss {
    /// `recoil_orifice(Cr)`: F = Cr |v| v in extension (v < 0) only, the
    /// recoil valve's extra restriction beside an `orifice(C0)`.
    RecoilOrifice,
    /// `friction(Ff)`: F = Ff tanh(v / v_ε), constant (Coulomb) friction.
    Friction,
    /// `seal_friction(mu)`: F = μ F_gas tanh(v / v_ε), seal friction in
    /// proportion to the force of the gas springs in parallel with it.
    SealFriction,
    /// `bearing_friction(mu)`: F = μ (N_upper + N_lower) tanh(v / v_ε), the
    /// friction of the strut's bearings under the normal loads that the
    /// transverse force at the axle puts on them; the gear must declare
    /// its `bearings`.
    BearingFriction,
}

impl Loss {
    /// Every loss with its element name, its value's dimension and kind text.
    pub const ALL: [(Loss, &'static str); 4] = [
        (Loss::RecoilOrifice, "recoil_orifice"),
        (Loss::Friction, "friction"),
        (Loss::SealFriction, "seal_friction"),
        (Loss::BearingFriction, "bearing_friction"),
    ];

    /// The element's name in `.lgn` files.
    pub fn name(self) -> &'static str {
        match self {
            Loss::RecoilOrifice => "recoil_orifice",
            Loss::Friction => "friction",
            Loss::SealFriction => "seal_friction",
            Loss::BearingFriction => "bearing_friction",
        }
    }

    /// How its value is named in messages.
    pub fn value_name(self) -> &'static str {
        match self {
            Loss::RecoilOrifice => "the coefficient Cr of a recoil orifice",
            Loss::Friction => "the force of a friction",
            Loss::SealFriction => "the coefficient of a seal friction",
            Loss::BearingFriction => "the coefficient of a bearing friction",
        }
    }
}

impl Net {
    /// Whether the network contains a nonlinear element (orifice, gas spring).
    /// Each named network is looked into once, however often it is used.
    pub fn is_nonlinear(&self, model: &super::Model) -> bool {
        self.nonlinear_in(model, &mut std::collections::HashMap::new())
    }

    fn nonlinear_in(
        &self,
        model: &super::Model,
        seen: &mut std::collections::HashMap<ItemId, bool>,
    ) -> bool {
        match &self.kind {
            NetKind::Orifice(_) | NetKind::GasSpring { .. } | NetKind::Loss(..) => true,
            NetKind::Spring(_) | NetKind::Damper(_) | NetKind::Inerter(_) => false,
            NetKind::Lever { inner, .. } => inner.nonlinear_in(model, seen),
            NetKind::Series(v) | NetKind::Parallel(v) => {
                v.iter().any(|n| n.nonlinear_in(model, seen))
            }
            NetKind::Instance { network, .. } => {
                if let Some(&known) = seen.get(&network.item()) {
                    return known;
                }
                let known = model
                    .network(*network)
                    .is_some_and(|n| n.body.nonlinear_in(model, seen));
                seen.insert(network.item(), known);
                known
            }
            NetKind::Netlist(nl) => nl.edges.iter().any(|e| match &e.kind {
                EdgeKind::Element(n, _, _) => n.nonlinear_in(model, seen),
                EdgeKind::Lever { .. } => false,
            }),
        }
    }
}

impl Net {
    /// The named networks this network instances, each with the span of the
    /// instance, in written order (walked with a stack, not recursion).
    pub fn instances(&self) -> Vec<(NetworkId, Span)> {
        let mut out = Vec::new();
        let mut stack = vec![self];
        while let Some(net) = stack.pop() {
            match &net.kind {
                NetKind::Instance { network, .. } => out.push((*network, net.span)),
                NetKind::Lever { inner, .. } => stack.push(inner),
                NetKind::Series(v) | NetKind::Parallel(v) => stack.extend(v.iter().rev()),
                NetKind::Netlist(nl) => {
                    stack.extend(nl.edges.iter().rev().filter_map(|e| match &e.kind {
                        EdgeKind::Element(n, _, _) => Some(&**n),
                        EdgeKind::Lever { .. } => None,
                    }))
                }
                NetKind::Spring(_)
                | NetKind::Damper(_)
                | NetKind::Inerter(_)
                | NetKind::Orifice(_)
                | NetKind::GasSpring { .. }
                | NetKind::Loss(..) => {}
            }
        }
        out
    }
}

/// Index of a node in [`Netlist::nodes`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(pub u32);

/// Elements between named nodes, with two terminals.
#[derive(Debug, Clone, PartialEq)]
pub struct Netlist {
    /// Node names with the span of their first use.
    pub nodes: Vec<(String, Span)>,
    pub terminals: [NodeId; 2],
    pub edges: Vec<Edge>,
}

/// One element of a netlist.
#[derive(Debug, Clone, PartialEq)]
pub struct Edge {
    pub kind: EdgeKind,
    pub span: Span,
}

/// A two-terminal element, or a lever between two node pairs.
#[derive(Debug, Clone, PartialEq)]
pub enum EdgeKind {
    /// A two-terminal network from `from` to `to`.
    Element(Box<Net>, NodeId, NodeId),
    /// An ideal lever (transformer): the primary pair's relative velocity is
    /// `ratio` times the secondary pair's.
    Lever {
        ratio: Expr,
        primary: [NodeId; 2],
        secondary: [NodeId; 2],
    },
}

/// A checked network item.
#[derive(Debug, Clone, PartialEq)]
pub struct NetworkDef {
    pub params: Vec<ParamDef>,
    pub body: Net,
}

/// Whether a target gives the admittance F/V or the impedance V/F.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TargetKind {
    Admittance,
    Impedance,
}

/// A checked target: a rational function of `s` with parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct TargetDef {
    pub params: Vec<ParamDef>,
    pub kind: TargetKind,
    pub body: TargetBody,
    /// The span of the expression (diagnostics about positive-realness point here).
    pub expr_span: Span,
}

/// How a target is written.
#[derive(Debug, Clone, PartialEq)]
pub enum TargetBody {
    /// An expression in `s` (polynomial, factored or rational).
    Rational(RationalExpr),
    /// Zeros, poles (complex entries stand for conjugate pairs) and a gain.
    Zpk {
        zeros: Vec<(Expr, Expr)>,
        poles: Vec<(Expr, Expr)>,
        gain: Expr,
    },
}

/// An expression in `s`: arithmetic over `s`, parameters and numbers.
pub type RationalExpr = Expr;
