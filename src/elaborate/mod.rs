//! Elaboration at check time: the checked [`Model`] → located diagnostics
//! for every refusal a later stage would make for a model reason, so that a
//! file `lgnc check` accepts is a file the rest of the tool chain runs.
//!
//! It evaluates, without integrating anything or solving the airframe's
//! eigenproblem:
//! - every element value however it is reached (literal, constant, network
//!   parameter, default, instance argument, study override) over the box of
//!   the study's design variables by interval arithmetic
//!   ([`interval`]): a value negative or non-finite for every point is an
//!   error at the place it is written (E0203, E0202), with the element as a
//!   secondary label; a design variable used directly as an element value
//!   whose bound makes it negative is an error at the variable; a value that
//!   can turn negative only for some combinations is a warning (W0700), as
//!   is a strut that a zero element in series disconnects (W0701);
//! - the admittance of every network whose parameters all have values
//!   (finite, E0701; a singular netlist, E0702; a nonlinear one needs a
//!   force law, E0716; a state space with a right-half-plane pole, which
//!   rounding can give a network of high degree, W0702) and the rational
//!   function of
//!   every target (a zero denominator, E0700);
//! - for every study, the gears as the simulator builds them at the study's
//!   start point: the landing case's mass configuration (E0710), gear
//!   lengths and tyres (E0711, E0712), the strut's simulation form
//!   (E0713), a preloaded strut's structure (E0714), and the flexibility a
//!   modal-form airframe offers (E0715).
//!
//! Invariant: elaboration only reads the model and reports; a model it
//! accepts gives the simulator no set-up error of its own.

pub mod interval;

use std::collections::HashSet;

use crate::diag::{Diagnostic, Sink};
use crate::lower::LowerError;
use crate::model::{
    AircraftId, AirframeDef, DesignVar, EdgeKind, Expr, ExprKind, GearId, GearRole, Item, ItemDef,
    ItemId, LandingId, Model, Net, NetKind, NetworkDef, NetworkId, ParamDef, StudyDef, StudyId,
    Subject, TargetDef, Var,
};
use crate::network::NetError;
use crate::source::Span;
use crate::units::{si_unit, Dim};
use interval::{Interval, IntervalEnv};

/// Elaborates every item of `model`, reporting into `sink`.
pub fn elaborate(model: &Model, sink: &mut Sink) {
    let mut e = Elaborator::new(model);
    for (i, item) in model.items.iter().enumerate() {
        let id = ItemId(i as u32);
        match &item.def {
            ItemDef::Network(n) => e.network_item(NetworkId::unchecked(id), n),
            ItemDef::Target(t) => e.target_item(t),
            ItemDef::Gear(g) => e.net(&g.strut, &Scope::EMPTY),
            ItemDef::Study(sd) => e.study_item(item, sd),
            _ => {}
        }
    }
    sink.extend(e.diags);
}

/// Elaborates study `id` as `sd` says it runs (e.g. with `lgnc sim
/// --case` or `--flexibility` applied), returning the diagnostics.
pub fn check_study(model: &Model, id: StudyId, sd: &StudyDef) -> Vec<Diagnostic> {
    let mut e = Elaborator::new(model);
    e.study_item(model.item(id), sd);
    e.diags
}

/// Checks the element values of network `id` with its parameters bound to
/// `values` (SI, in parameter order, each with the span where it is written,
/// e.g. a `--set` on the command line; `None` takes the default).
pub fn check_bound_network(
    model: &Model,
    id: NetworkId,
    values: &[Option<(f64, Span)>],
) -> Vec<Diagnostic> {
    let mut e = Elaborator::new(model);
    {
        let def = model.get(id);
        let bindings: Vec<Binding> = def
            .params
            .iter()
            .enumerate()
            .map(|(i, p)| match values.get(i).copied().flatten() {
                Some((v, span)) => Binding::fixed(Some(v), span),
                None => Binding::fixed(p.default, p.span),
            })
            .collect();
        e.net(&def.body, &Scope::params(&bindings));
    }
    e.diags
}

/// What is known of one parameter's value where a network is used.
#[derive(Debug, Clone)]
struct Binding {
    /// `None`: no value here (a parameter of the definition being checked).
    value: Option<Interval>,
    /// Where the value is written (the argument, the default, a `--set`).
    origin: Span,
    /// The design variable the parameter is, when it is one directly.
    direct: Option<usize>,
    /// Whether the value depends on design variables.
    varies: bool,
}

impl Binding {
    fn fixed(v: Option<f64>, origin: Span) -> Binding {
        Binding {
            value: v.map(Interval::point),
            origin,
            direct: None,
            varies: false,
        }
    }
}

/// The parameters and design variables in scope of a network expression.
#[derive(Clone, Copy)]
struct Scope<'a> {
    params: &'a [Binding],
    vars: &'a [DesignVar],
}

impl Scope<'_> {
    const EMPTY: Scope<'static> = Scope {
        params: &[],
        vars: &[],
    };

    fn params(params: &[Binding]) -> Scope<'_> {
        Scope { params, vars: &[] }
    }

    /// Whether `e` uses a parameter without a value here.
    fn uses_free(&self, e: &Expr) -> bool {
        e.uses(&|k| {
            matches!(k, ExprKind::Param(i) if self.params.get(*i).is_none_or(|b| b.value.is_none()))
        })
    }

    /// Whether `e` depends on a design variable.
    fn varies(&self, e: &Expr) -> bool {
        e.uses(&|k| match k {
            ExprKind::Var(Var::Design(_)) => true,
            ExprKind::Param(i) => self.params.get(*i).is_some_and(|b| b.varies),
            _ => false,
        })
    }
}

impl IntervalEnv for Scope<'_> {
    fn param(&self, index: usize) -> Interval {
        self.params
            .get(index)
            .and_then(|b| b.value)
            .unwrap_or(Interval::everything(true))
    }

    fn var(&self, var: &Var) -> Interval {
        match var {
            Var::Design(k) => self
                .vars
                .get(*k)
                .map_or(Interval::everything(true), |v| Interval::new(v.lo, v.hi)),
            _ => Interval::everything(true),
        }
    }
}

/// One element value to check: what it is and what it must be.
struct Element<'a> {
    what: &'static str,
    expr: &'a Expr,
    /// A lever ratio or a gas spring's stroke must be positive, not only ≥ 0.
    positive: bool,
}

struct Elaborator<'m> {
    model: &'m Model,
    diags: Vec<Diagnostic>,
    /// (code, primary span) of what was reported, so that a value reached by
    /// several paths is reported once.
    seen: HashSet<(&'static str, Span)>,
    /// Stick models already built, by aircraft and mass configuration (the
    /// studies of a file share them; the flexibility and struts do not
    /// change the masses), with the failure if any.
    built: Vec<(AircraftId, Option<&'m str>, Option<String>)>,
    /// Instances already checked: (network, design variables, bindings).
    /// Checking one again with the same bindings can only repeat what was
    /// reported, so a shared network is walked once per distinct use and
    /// elaboration stays linear in the DAG of instances.
    walked: HashSet<InstanceKey>,
}

/// What the diagnostics of an instance's body depend on: the network, the
/// design variables in scope (by address: one study's list) and, for each
/// parameter, its interval, where it is written, and how it varies.
type InstanceKey = (
    NetworkId,
    usize,
    Vec<(Option<(u64, u64, bool)>, Span, Option<usize>, bool)>,
);

impl<'m> Elaborator<'m> {
    fn new(model: &'m Model) -> Elaborator<'m> {
        Elaborator {
            model,
            diags: Vec::new(),
            seen: HashSet::new(),
            built: Vec::new(),
            walked: HashSet::new(),
        }
    }

    fn push(&mut self, code: &'static str, span: Span, d: Diagnostic) {
        if self.seen.insert((code, span)) {
            self.diags.push(d);
        }
    }

    fn network_item(&mut self, id: NetworkId, n: &NetworkDef) {
        let bindings: Vec<Binding> = n
            .params
            .iter()
            .map(|p| Binding::fixed(p.default, p.span))
            .collect();
        let before = self.diags.len();
        self.net(&n.body, &Scope::params(&bindings));
        let bound = n.params.iter().all(|p| p.default.is_some());
        if self.diags.len() != before || !bound {
            return;
        }
        if n.body.is_nonlinear(self.model) {
            self.force_law(n);
        } else {
            self.admittance(id, n);
        }
    }

    /// A network with nonlinear elements has a simulation form only as a
    /// force law: its nonlinear elements in parallel with the rest.
    fn force_law(&mut self, n: &NetworkDef) {
        // The force law lists every element: a nonlinear network built by
        // reusing named networks is refused before it is expanded.
        let elements = crate::network::element_count(self.model, &n.body);
        if elements > crate::network::MAX_ELEMENTS {
            let span = n.body.span;
            let d = Diagnostic::error(
                "E0791",
                "network too large to expand",
                span,
                format!("this network expands to {elements} elements"),
            )
            .with_note(format!(
                "a nonlinear network is simulated by its force law, which lists every element of every use of its named networks; the limit is {}",
                crate::network::MAX_ELEMENTS
            ))
            .with_hint("reuse fewer copies of the named networks, or scale one element instead of repeating it");
            self.push("E0791", span, d);
            return;
        }
        let values: Vec<f64> = n.params.iter().filter_map(|p| p.default).collect();
        if crate::lower::force_law(self.model, &n.body, &values).is_some() {
            return;
        }
        let span = n.body.span;
        let d = Diagnostic::error(
            "E0716",
            "network has no simulation form",
            span,
            "this network joins a nonlinear element (orifice, gas spring) in series",
        )
        .with_note("a network with nonlinear elements is simulated by its force law, which exists only when they are in parallel (`||`) with each other and with the linear part; it has no admittance either")
        .with_hint("put the orifice and the gas spring in parallel, as `std::struts::oleo` does");
        self.push("E0716", span, d);
    }

    /// E0701 at a network's body: `label` says what overflows, `note` why.
    fn overflow(&mut self, span: Span, label: &str, note: &str) {
        let d = Diagnostic::error("E0701", "admittance is not finite", span, label)
            .with_note(note)
            .with_hint("scale the element values to the magnitudes of a real strut");
        self.push("E0701", span, d);
    }

    /// The admittance of a network whose parameters all have values.
    fn admittance(&mut self, id: NetworkId, n: &NetworkDef) {
        match crate::network::network_admittance(self.model, id, &[]) {
            // `lower` takes the cancelled form to a state space (its poles
            // and residues): finite coefficients can still overflow there.
            Ok(q) if q.num.is_finite() && q.den.is_finite() => {
                match crate::lower::state_space(&q.cancel()) {
                    Ok(_) => {}
                    Err(LowerError::Unstable { pole }) => {
                        let d = unlowerable(n.body.span, pole);
                        self.push("W0702", n.body.span, d);
                    }
                    Err(_) => self.overflow(n.body.span, "the state space of this network overflows f64",
                        "each element value and the admittance's coefficients are finite, but its poles or residues are not"),
                }
            }
            Ok(_) => self.overflow(n.body.span, "the admittance of this network overflows f64",
                "each element value is finite, but their products (a lever's ratio squared times the network it scales, or a long chain) exceed 1.8e308"),
            Err(NetError::NotFinite { span }) => self.push(
                "E0202",
                span,
                Diagnostic::error("E0202", "non-finite value", span, "this value is not finite")
                    .with_hint("element values must be finite numbers"),
            ),
            Err(NetError::DegreeTooHigh { .. }) if self.uses_too_high_a_degree(&n.body) => {
                // Reported at the network it uses, where the degree first passes.
            }
            Err(NetError::DegreeTooHigh { degree, limit }) => self.push(
                "E0793",
                n.body.span,
                Diagnostic::error(
                    "E0793",
                    "admittance degree too high",
                    n.body.span,
                    format!("the admittance of this network reaches degree {degree} in s"),
                )
                .with_note(format!("an admittance may have degree at most {limit} in s (numerator and denominator); a real strut has one state per spring or inerter"))
                .with_hint("look for named networks nested inside one another many times"),
            ),
            Err(NetError::Singular { span }) => self.push(
                "E0702",
                span,
                Diagnostic::error(
                    "E0702",
                    "singular netlist",
                    span,
                    "the nodal equations of this netlist are singular",
                )
                .with_note("a part of the netlist floats: no element path fixes its velocity relative to the terminals")
                .with_hint("connect every node to the terminals through an element, or remove it"),
            ),
            Err(_) => {}
        }
    }

    /// Whether a named network that `net` uses (directly) has an admittance
    /// past the degree limit itself.
    fn uses_too_high_a_degree(&self, net: &Net) -> bool {
        let mut used: Vec<NetworkId> = Vec::new();
        let mut todo = vec![net];
        while let Some(n) = todo.pop() {
            match &n.kind {
                NetKind::Instance { network, .. } if !used.contains(network) => used.push(*network),
                NetKind::Lever { inner, .. } => todo.push(inner),
                NetKind::Series(v) | NetKind::Parallel(v) => todo.extend(v),
                NetKind::Netlist(nl) => {
                    todo.extend(nl.edges.iter().filter_map(|e| match &e.kind {
                        EdgeKind::Element(inner, _, _) => Some(&**inner),
                        EdgeKind::Lever { .. } => None,
                    }))
                }
                _ => {}
            }
        }
        used.into_iter().any(|id| {
            matches!(
                crate::network::network_admittance(self.model, id, &[]),
                Err(NetError::DegreeTooHigh { .. })
            )
        })
    }

    fn target_item(&mut self, t: &TargetDef) {
        if !t.params.iter().all(|p| p.default.is_some()) {
            return;
        }
        let (code, span, d) = match crate::network::target_rational(t, &[]) {
            Ok(q) if !q.den.is_zero() && q.num.is_finite() && q.den.is_finite() => return,
            Ok(q) if q.den.is_zero() => ("E0700", t.expr_span, zero_denominator(t.expr_span)),
            Ok(_) => (
                "E0202",
                t.expr_span,
                Diagnostic::error(
                    "E0202",
                    "non-finite value",
                    t.expr_span,
                    "a coefficient of this target is not finite",
                )
                .with_hint("write the target's coefficients as finite numbers"),
            ),
            Err(NetError::Singular { span }) => ("E0700", span, zero_denominator(span)),
            Err(NetError::NotFinite { span }) => (
                "E0202",
                span,
                Diagnostic::error(
                    "E0202",
                    "non-finite value",
                    span,
                    "this value is not finite",
                )
                .with_hint("write the target's coefficients as finite numbers"),
            ),
            Err(_) => return,
        };
        self.push(code, span, d);
    }

    /// Checks every element value of `net` in `sc`.
    fn net(&mut self, net: &Net, sc: &Scope<'_>) {
        let el = |what, expr, positive| Element {
            what,
            expr,
            positive,
        };
        match &net.kind {
            NetKind::Spring(k) => self.value(el("the stiffness of a spring", k, false), sc),
            NetKind::Damper(c) => {
                self.value(el("the damping coefficient of a damper", c, false), sc)
            }
            NetKind::Inerter(b) => self.value(el("the inertance of an inerter", b, false), sc),
            NetKind::Orifice(c) => self.value(el("the coefficient C0 of an orifice", c, false), sc),
            NetKind::Loss(l, c) => self.value(el(l.value_name(), c, false), sc),
            NetKind::GasSpring { f0, gamma, stroke } => {
                self.value(el("the preload F0 of a gas spring", f0, false), sc);
                self.value(
                    el("the polytropic exponent of a gas spring", gamma, false),
                    sc,
                );
                self.value(el("the stroke of a gas spring", stroke, true), sc);
            }
            NetKind::Lever { ratio, inner } => {
                self.value(el("the ratio of a lever", ratio, true), sc);
                self.net(inner, sc);
            }
            NetKind::Series(parts) | NetKind::Parallel(parts) => {
                for p in parts {
                    self.net(p, sc);
                }
            }
            NetKind::Instance { network, args } => self.instance(*network, args, sc),
            NetKind::Netlist(nl) => {
                for edge in &nl.edges {
                    match &edge.kind {
                        EdgeKind::Element(n, _, _) => self.net(n, sc),
                        EdgeKind::Lever { ratio, .. } => {
                            self.value(el("the ratio of a lever", ratio, true), sc)
                        }
                    }
                }
            }
        }
    }

    fn instance(&mut self, network: NetworkId, args: &[Expr], sc: &Scope<'_>) {
        let def = self.model.get(network);
        let bindings: Vec<Binding> = def
            .params
            .iter()
            .zip(args)
            .map(|(p, a)| bind(p, a, sc))
            .collect();
        let key: InstanceKey = (
            network,
            sc.vars.as_ptr() as usize,
            bindings
                .iter()
                .map(|b| {
                    let v = b
                        .value
                        .map(|i| (i.lo.to_bits(), i.hi.to_bits(), i.maybe_non_finite));
                    (v, b.origin, b.direct, b.varies)
                })
                .collect(),
        );
        if !self.walked.insert(key) {
            return;
        }
        self.net(
            &def.body,
            &Scope {
                params: &bindings,
                vars: sc.vars,
            },
        );
    }

    fn value(&mut self, el: Element<'_>, sc: &Scope<'_>) {
        if sc.uses_free(el.expr) {
            return;
        }
        let iv = interval::eval(el.expr, sc);
        let direct = match &el.expr.kind {
            ExprKind::Var(Var::Design(k)) => Some((*k, None)),
            ExprKind::Param(i) => sc.params[*i].direct.map(|k| (k, Some(&sc.params[*i]))),
            _ => None,
        };
        if !sc.varies(el.expr) {
            self.fixed_value(&el, iv, sc);
        } else if let Some((k, _)) = direct {
            self.direct_variable(&el, &sc.vars[k]);
        } else {
            self.varying_value(&el, iv, sc);
        }
    }

    /// A value that is one number (or NaN) for every design point.
    fn fixed_value(&mut self, el: &Element<'_>, iv: Interval, sc: &Scope<'_>) {
        let (primary, secondary) = self.place(el, sc);
        let unit = unit_of(el.expr.dim);
        let d = if iv.maybe_non_finite {
            Diagnostic::error(
                "E0202",
                "non-finite value",
                primary,
                format!("{} is not a finite number", el.what),
            )
            .with_hint("element values must be finite; look for a division by zero, a root or logarithm of a negative number, or an overflow")
        } else if iv.lo < 0.0 || (el.positive && iv.lo == 0.0) {
            Diagnostic::error(
                "E0203",
                "value out of range",
                primary,
                format!("{} is {}{unit} here", el.what, iv.lo),
            )
            .with_note(format!("{} must be {}", el.what, need(el.positive)))
            .with_hint(
                "passive elements have non-negative values; a zero element is an absent branch",
            )
        } else {
            return;
        };
        let code = if iv.maybe_non_finite {
            "E0202"
        } else {
            "E0203"
        };
        let d = with_use(d, primary, secondary, el.what);
        self.push(code, primary, d);
    }

    /// A design variable used directly as an element value: its bounds must
    /// keep the element passive.
    fn direct_variable(&mut self, el: &Element<'_>, v: &DesignVar) {
        let bad = |x: f64| x < 0.0 || (el.positive && x == 0.0);
        if !bad(v.lo) {
            return;
        }
        let unit = unit_of(el.expr.dim);
        let d = Diagnostic::error(
            "E0203",
            "value out of range",
            v.span,
            format!(
                "the lower bound {}{unit} of `{}` makes {} {}",
                v.lo,
                v.name,
                el.what,
                if v.lo == 0.0 { "zero" } else { "negative" }
            ),
        )
        .with_secondary(el.expr.span, format!("`{}` is {} here", v.name, el.what))
        .with_note(format!(
            "{} must be {} at every design point",
            el.what,
            need(el.positive)
        ))
        .with_hint(format!(
            "raise the lower bound of `{}` to a value the element can take",
            v.name
        ));
        self.push("E0203", v.span, d);
    }

    /// A value computed from design variables, known only as an interval.
    fn varying_value(&mut self, el: &Element<'_>, iv: Interval, sc: &Scope<'_>) {
        let (primary, secondary) = self.place(el, sc);
        let bad_everywhere = iv.hi < 0.0 || (el.positive && iv.hi <= 0.0);
        let d = if bad_everywhere && !iv.maybe_non_finite {
            let d = Diagnostic::error(
                "E0203",
                "value out of range",
                primary,
                format!("{} is negative at every design point", el.what),
            )
            .with_note(format!(
                "over the study's `vary` box it lies between {} and {}{}",
                iv.lo,
                iv.hi,
                unit_of(el.expr.dim)
            ))
            .with_hint("change the bounds of the design variables or the expression");
            ("E0203", d)
        } else if iv.lo < 0.0 || (el.positive && iv.lo <= 0.0) || iv.maybe_non_finite {
            let what = if iv.maybe_non_finite {
                "may be negative or not finite"
            } else {
                "may be negative"
            };
            let d = Diagnostic::warning(
                "W0700",
                "element value may leave its range",
                primary,
                format!("{} {what} for some design points", el.what),
            )
            .with_note(
                "such design points are infeasible: lgnc does not simulate an active element",
            )
            .with_hint(
                "bound the design variables so that the value stays passive everywhere in the box",
            );
            ("W0700", d)
        } else {
            return;
        };
        let (code, d) = d;
        let d = with_use(d, primary, secondary, el.what);
        self.push(code, primary, d);
    }

    /// Where a value's diagnostic points: the place the value is written
    /// (an argument, a default, a `--set`) when the element takes a
    /// parameter as it is, else the element's own expression; and the
    /// element's expression as the use site when they differ.
    fn place(&self, el: &Element<'_>, sc: &Scope<'_>) -> (Span, Option<Span>) {
        match &el.expr.kind {
            ExprKind::Param(i) if !sc.params[*i].origin.is_detached() => {
                (sc.params[*i].origin, Some(el.expr.span))
            }
            _ => (el.expr.span, None),
        }
    }

    fn study_item(&mut self, item: &Item, sd: &StudyDef) {
        let vars = &sd.vars;
        // A gear is built only from values that passed: a negative element
        // (E0203) would also show as an unstable strut (E0713).
        let before = self.diags.iter().filter(|d| d.is_error()).count();
        for ov in sd.overrides() {
            self.net(&ov.strut, &Scope { params: &[], vars });
        }
        let (aircraft, cases) = match &sd.subject {
            Subject::Landing {
                aircraft, cases, ..
            } => (aircraft.aircraft, cases),
            // A rig's leg is the main gear of its assembly.
            Subject::Drop(r) => {
                let gear = self.model.get(r.rig).gear;
                if self.diags.iter().filter(|d| d.is_error()).count() == before {
                    self.gears(item, sd, &[(gear, GearRole::Main)]);
                }
                return;
            }
        };
        let ac = self.aircraft(aircraft);
        for &case in cases {
            self.mass_config(item, case, ac.1);
        }
        self.scored_weights(item, sd);
        self.modal_flexibility(item, sd, ac.1);
        if self.diags.iter().filter(|d| d.is_error()).count() == before {
            for &case in cases {
                self.stick_model(item, sd, aircraft, case);
            }
            self.gears(item, sd, &ac.0);
        }
    }

    /// A weighted aggregate gives some case it counts a positive weight:
    /// reserve-energy cases, only checked beside others, count for nothing
    /// (E0203).
    fn scored_weights(&mut self, item: &Item, sd: &StudyDef) {
        let crate::model::Aggregate::Weighted(w) = sd.aggregate() else {
            return;
        };
        let reserve: Vec<bool> = sd
            .cases()
            .iter()
            .map(|c| self.model.get(*c).reserve_energy)
            .collect();
        let counted = crate::model::Aggregate::scored(&reserve);
        if w.iter().zip(&counted).any(|(w, c)| *c && *w > 0.0) {
            return;
        }
        let d = Diagnostic::error(
            "E0203",
            "value out of range",
            item.name_span,
            format!("every case of study `{}` with a positive weight is a reserve-energy case", item.name),
        )
        .with_note("beside other cases, a reserve-energy case (`reserve_energy = true`) is only checked: it adds nothing to the cost")
        .with_hint("give one of the other cases a positive weight");
        self.push("E0203", item.name_span, d);
    }

    /// The study's stick-model airframe builds in its case's configuration
    /// (E0717): what is left at run time is the eigen-solution.
    fn stick_model(&mut self, item: &Item, sd: &StudyDef, aircraft: AircraftId, case: LandingId) {
        let model: &'m Model = self.model;
        let config = model.get(case).config.as_deref();
        let known = self.built.iter().find(|b| b.0 == aircraft && b.1 == config);
        let failure = match known {
            Some(b) => b.2.clone(),
            None => {
                let r = crate::airframe::check_aircraft(model, aircraft, config, sd.flexibility);
                let failure = r.err().map(|e| e.to_string());
                self.built.push((aircraft, config, failure.clone()));
                failure
            }
        };
        let Some(e) = failure else {
            return;
        };
        let airframe = self.model.item(self.model.get(aircraft).airframe);
        let span = airframe.name_span;
        let d = Diagnostic::error(
            "E0717",
            "airframe cannot be built",
            span,
            format!("the stick model of `{}` cannot be assembled", airframe.name),
        )
        .with_secondary(item.name_span, format!("study `{}` uses it", item.name))
        .with_note(e)
        .with_hint("`lgnc modes` on the aircraft shows the same failure with the configuration");
        self.push("E0717", span, d);
    }

    /// The aircraft's gears and airframe.
    fn aircraft(&self, aircraft: AircraftId) -> (Vec<(GearId, GearRole)>, &'m AirframeDef) {
        let model: &'m Model = self.model;
        let ac = model.get(aircraft);
        let gears = ac.gears.iter().copied().zip(ac.roles.iter().copied());
        (gears.collect(), model.get(ac.airframe))
    }

    /// The landing case's mass configuration exists in a stick-model airframe.
    fn mass_config(&mut self, item: &Item, case_id: LandingId, af: &AirframeDef) {
        let (case, l) = (self.model.item(case_id), self.model.get(case_id));
        let Some(name) = &l.config else {
            return;
        };
        if af.modal.is_some() || af.configs.iter().any(|c| &c.name == name) {
            return;
        }
        let known: Vec<&str> = af.configs.iter().map(|c| c.name.as_str()).collect();
        let span = l.config_span.unwrap_or(case.name_span);
        let mut d = Diagnostic::error(
            "E0710",
            "unknown mass configuration",
            span,
            format!("the airframe has no mass configuration `{name}`"),
        )
        .with_secondary(
            item.name_span,
            format!("study `{}` lands in this case", item.name),
        );
        d = match crate::diag::did_you_mean(name, known.iter().copied()) {
            Some(s) => d.with_hint(format!("did you mean `{s}`?")),
            None => d,
        };
        d = d.with_note(if known.is_empty() {
            "the airframe defines no `config` blocks".to_string()
        } else {
            format!("its configurations are: {}", known.join(", "))
        });
        self.push("E0710", span, d);
    }

    /// Every gear as the simulator builds it, with the struts at the study's
    /// start point.
    fn gears(&mut self, item: &Item, sd: &StudyDef, gears: &[(GearId, GearRole)]) {
        let start = start_point(sd);
        let bound = crate::optimise::bind_design(sd, &start);
        for (gid, role) in gears {
            let (g, gd) = (self.model.item(*gid), self.model.get(*gid));
            let ov = bound.overrides().iter().find(|o| o.gear == *gid);
            let (net, strut_span) = match ov {
                Some(o) => (&o.strut, o.span),
                None => (&gd.strut, gd.strut_span),
            };
            match crate::gear::gears(self.model, &g.name, gd, *role, net) {
                // A negative element reported anywhere (E0203) may be what
                // made the strut unstable: that error says it first.
                Err(crate::gear::GearError::Strut {
                    source: crate::gear::StrutError::Unstable(_),
                    ..
                }) if self.diags.iter().any(|d| d.code == "E0203") => {}
                Err(e) => {
                    let d = gear_diagnostic(&e, g, strut_span, item);
                    self.push(d.code, d.primary.span, d);
                }
                Ok(built) => {
                    self.disconnected(net, strut_span, g);
                    let preloaded = sd.preload.as_ref().is_some_and(|p| p.applies_to(*gid));
                    if let (true, Some(first)) = (preloaded, built.first()) {
                        self.preloadable(&first.strut, strut_span, g, item);
                    }
                }
            }
        }
    }

    /// A linear strut whose admittance is identically zero: a zero element
    /// in series opens it (a zero element is allowed: an absent branch).
    fn disconnected(&mut self, net: &Net, span: Span, g: &Item) {
        if net.is_nonlinear(self.model) {
            return;
        }
        let Ok(q) = crate::network::admittance(self.model, net, &[]) else {
            return;
        };
        if !q.is_zero() {
            return;
        }
        let d = Diagnostic::warning(
            "W0701",
            "strut transmits no force",
            span,
            format!("the admittance of the strut of gear `{}` is zero", g.name),
        )
        .with_note("an element of value zero in series opens the whole strut, so the gear strokes freely to its stops")
        .with_hint("a zero element is an absent branch: put it in parallel, or give it a value");
        self.push("W0701", span, d);
    }

    /// A strut that a study's `static_stroke` preloads must be preloadable
    /// for a structural reason the design point cannot change: no gas spring
    /// (whose F0 already is the preload) and a spring that carries a steady
    /// load. Whether the spring reaches the static stroke depends on the
    /// point and stays a run-time infeasibility.
    fn preloadable(&mut self, strut: &crate::gear::Strut, span: Span, g: &Item, study: &Item) {
        let (label, hint) = if strut.has_gas_spring() {
            (
                format!("the strut of gear `{}` has a gas spring, whose F0 already preloads it", g.name),
                "set F0 for the static stroke instead, or leave this gear out with `static_stroke = ... at gear = ...`",
            )
        } else if strut.static_stiffness_n_m <= 0.0 {
            (
                format!("the strut of gear `{}` has no static stiffness: no spring carries a steady load", g.name),
                "add a spring in parallel, or leave this gear out with `static_stroke = ... at gear = ...`",
            )
        } else {
            return;
        };
        let d = Diagnostic::error("E0714", "strut cannot be preloaded", span, label)
            .with_secondary(
                study.name_span,
                format!("study `{}` preloads it to its `static_stroke`", study.name),
            )
            .with_hint(hint);
        self.push("E0714", span, d);
    }

    /// A modal-form airframe's modes carry no component labels, so only the
    /// rigid body or every mode can be selected.
    fn modal_flexibility(&mut self, item: &Item, sd: &StudyDef, af: &AirframeDef) {
        use crate::model::Flexibility as F;
        if af.modal.is_none() || matches!(sd.flexibility, F::Rigid | F::Full) {
            return;
        }
        let d = Diagnostic::error(
            "E0715",
            "flexibility not available",
            item.name_span,
            "this study selects the wings or the wings and fuselage of a modal-form airframe",
        )
        .with_note("a modal-form airframe gives its modes directly, without the component labels a stick model's modes carry")
        .with_hint("use `flexibility = rigid;` or `flexibility = full;`, or a stick-model airframe");
        self.push("E0715", item.name_span, d);
    }
}

/// The study's start point: each variable's `start`, else the middle of its
/// range in the search's normalised coordinates (the geometric mean for
/// `log` variables), as the optimiser starts.
pub fn start_point(sd: &StudyDef) -> Vec<f64> {
    let space = crate::optimise::StudyProblem::new(sd).space;
    let mid = space.to_physical(&vec![0.5; sd.vars.len()]);
    sd.vars
        .iter()
        .zip(mid)
        .map(|(v, m)| v.start.unwrap_or(m))
        .collect()
}

/// The binding of parameter `p` to argument `a` evaluated in `sc`.
fn bind(p: &ParamDef, a: &Expr, sc: &Scope<'_>) -> Binding {
    if let ExprKind::Param(i) = a.kind {
        if let Some(b) = sc.params.get(i) {
            return b.clone();
        }
    }
    let origin = if a.span.is_detached() { p.span } else { a.span };
    let direct = match a.kind {
        ExprKind::Var(Var::Design(k)) => Some(k),
        _ => None,
    };
    Binding {
        value: (!sc.uses_free(a)).then(|| interval::eval(a, sc)),
        origin,
        direct,
        varies: sc.varies(a),
    }
}

fn need(positive: bool) -> &'static str {
    if positive {
        "positive"
    } else {
        "zero or positive"
    }
}

fn unit_of(dim: Option<Dim>) -> String {
    match dim {
        Some(d) if d != Dim::ONE => format!(" {}", si_unit(d)),
        _ => String::new(),
    }
}

fn with_use(d: Diagnostic, primary: Span, secondary: Option<Span>, what: &str) -> Diagnostic {
    match secondary {
        Some(s) if s != primary && !s.is_detached() => {
            d.with_secondary(s, format!("used here as {what}"))
        }
        _ => d,
    }
}

fn zero_denominator(span: Span) -> Diagnostic {
    Diagnostic::error(
        "E0700",
        "target has a zero denominator",
        span,
        "this denominator is identically zero",
    )
    .with_note("a rational admittance needs a denominator that is not the zero polynomial (here its terms cancel)")
    .with_hint("check the signs and coefficients of the denominator")
}

/// A gear the simulator could not build, as a located diagnostic.
fn gear_diagnostic(
    e: &crate::gear::GearError,
    g: &Item,
    strut_span: Span,
    study: &Item,
) -> Diagnostic {
    use crate::gear::GearError as G;
    let used = format!("study `{}` simulates this gear", study.name);
    let d = match e {
        G::NoLengths(_) => Diagnostic::error(
            "E0711",
            "gear cannot be simulated",
            g.name_span,
            format!("gear `{}` has no `lengths` block", g.name),
        )
        .with_note("the simulator needs the body and piston lengths to place the axle")
        .with_hint("add `lengths { body = ...; piston = ...; axle = ...; }` to the gear"),
        G::NoTyres(_) => Diagnostic::error(
            "E0712",
            "gear cannot be simulated",
            g.name_span,
            format!("gear `{}` has no tyres", g.name),
        )
        .with_hint("add a `tyre = ...;` to the gear"),
        G::BadMass(_) => Diagnostic::error(
            "E0712",
            "gear cannot be simulated",
            g.name_span,
            e.to_string(),
        )
        .with_hint("give the gear positive masses, lengths and wheel inertia"),
        G::Strut { source, .. } => strut_diagnostic(source, strut_span),
        G::NoBearings(_) => Diagnostic::error(
            "E0718",
            "gear has no bearings",
            strut_span,
            "this strut has a bearing friction, but the gear declares no bearings",
        )
        .with_secondary(g.name_span, format!("gear `{}` has no `bearings` block", g.name))
        .with_note("the bearings' normal loads come from the transverse force at the axle and the bearings' places")
        .with_hint("add `bearings { lower = ...; upper = ...; }` (above the axle at full extension) to the gear, or use friction(Ff)"),
    };
    d.with_secondary(study.name_span, used)
}

/// Why a passive network's state space can have an unstable pole.
const UNSTABLE_NOTE: &str = "a passive network has no pole in the right half-plane: its admittance's coefficients, formed from the element values, lost the digits that place its poles (a network of high degree, or element values spread over many decades)";
const UNSTABLE_HINT: &str =
    "simplify the network, or synthesise it by another method (`lgnc synth --method`)";

/// A pole as engineers read it: s = re ± im j (rad/s).
pub fn pole_text(p: crate::algebra::C64) -> String {
    if p.im == 0.0 {
        format!("s = {:.4e} rad/s", p.re)
    } else {
        format!("s = {:.4e} ± {:.4e}j rad/s", p.re, p.im.abs())
    }
}

/// W0702: a network whose admittance is exact but whose state space is not.
fn unlowerable(span: Span, pole: crate::algebra::C64) -> Diagnostic {
    Diagnostic::warning(
        "W0702",
        "network cannot be lowered",
        span,
        format!("the state space of this network has a pole in the right half-plane, at {}", pole_text(pole)),
    )
    .with_note(format!("{UNSTABLE_NOTE}; its admittance, Bode plot and positive-realness check are exact, but it cannot be simulated or lowered"))
    .with_hint(UNSTABLE_HINT)
}

fn strut_diagnostic(e: &crate::gear::StrutError, span: Span) -> Diagnostic {
    use crate::gear::StrutError as S;
    let (label, hint) = match e {
        S::NonlinearSeries => (
            "this strut joins a nonlinear element (orifice, gas spring) in series",
            "the simulator has a force law only for nonlinear elements in parallel (`||`) with each other and with linear ones: put the orifice and gas spring in parallel",
        ),
        S::TooImproper(_) => (
            "this strut's admittance grows faster than an inerter's",
            "the admittance's numerator degree may exceed its denominator's by at most one",
        ),
        S::NotFinite => (
            "this strut's state space has non-finite entries",
            "scale the element values to the magnitudes of a real strut",
        ),
        S::Admittance(_) => (
            "the admittance of this strut cannot be formed",
            "every parameter of the strut needs a value, and its netlist must be connected",
        ),
        S::Unstable(pole) => {
            let label = format!("this strut's state space has a pole in the right half-plane, at {}", pole_text(*pole));
            return Diagnostic::error("E0713", "strut cannot be simulated", span, label)
                .with_note(UNSTABLE_NOTE)
                .with_hint(UNSTABLE_HINT);
        }
        S::SealWithoutGas => (
            "this strut has a seal friction but no gas spring in parallel with it",
            "a seal friction is a fraction of the gas springs' force: put it in parallel with a gas_spring, or use friction(Ff) for a constant friction",
        ),
    };
    Diagnostic::error("E0713", "strut cannot be simulated", span, label).with_hint(hint)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algebra::C64;

    /// No shipped or randomly built network reaches W0702 (see the
    /// CHANGELOG), so the two diagnostics are pinned here: code, the pole
    /// as engineers read it, why, and what to do.
    #[test]
    fn unstable_lowering_diagnostics_name_the_pole() {
        let pole = C64::new(29.8, -8.5);
        let w = unlowerable(Span::DETACHED, pole);
        assert_eq!(
            (w.code, w.severity),
            ("W0702", crate::diag::Severity::Warning)
        );
        assert!(
            w.primary
                .message
                .ends_with("s = 2.9800e1 ± 8.5000e0j rad/s"),
            "{}",
            w.primary.message
        );
        assert!(w.notes[0].contains("cannot be simulated") && w.hint.is_some());
        let e = strut_diagnostic(
            &crate::gear::StrutError::Unstable(C64::new(3.0, 0.0)),
            Span::DETACHED,
        );
        assert_eq!(
            (e.code, e.severity),
            ("E0713", crate::diag::Severity::Error)
        );
        assert!(
            e.primary.message.ends_with("at s = 3.0000e0 rad/s"),
            "{}",
            e.primary.message
        );
        assert_eq!(e.hint.as_deref(), Some(UNSTABLE_HINT));
    }
}
