//! Expressions: name lookup, units to SI, dimension inference and checks.
//!
//! A number written without a unit has no dimension of its own: in sums and
//! comparisons it takes the other side's, in products it is a pure number,
//! and where a field or parameter expects a dimension it is read in SI.

use super::error::{dim_text, expected, mismatch, unit_hint};
use super::Checker;
use crate::ast;
use crate::diag::{did_you_mean, Diagnostic};
use crate::model::*;
use crate::source::Span;
use crate::syntax;
use crate::units::{self, kind_by_name, lookup_unit, Dim};

/// What names an expression may use besides module items.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Ctx<'a> {
    /// Constants only.
    Const,
    /// The parameters of a network.
    Params(&'a [ParamDef]),
    /// A target's parameters and the Laplace variable `s`.
    Target(&'a [ParamDef]),
    /// Beam section coordinates (`eta`, `x`, ...).
    Section,
    /// A study's design variables, and its metrics when `metrics` is set.
    Study {
        vars: &'a [DesignVar],
        metrics: bool,
    },
}

/// Where an expression is checked.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Scope<'a> {
    pub module: ModuleId,
    pub ctx: Ctx<'a>,
}

impl Checker<'_> {
    /// Expands grouped parameters and checks kinds and defaults.
    pub fn params(&mut self, params: &[ast::Param], module: ModuleId) -> Option<Vec<ParamDef>> {
        let mut out: Vec<ParamDef> = Vec::new();
        let mut ok = true;
        for p in params {
            let Some((dim, kind)) = self.type_dim(&p.ty) else {
                ok = false;
                continue;
            };
            let default = match &p.default {
                Some(e) => {
                    let scope = Scope {
                        module,
                        ctx: Ctx::Const,
                    };
                    let checked = self.expr(e, &scope);
                    let v = checked.and_then(|c| {
                        self.expect_dim(
                            &c,
                            dim,
                            &format!(
                                "the default of `{}`",
                                p.names.first().map(|n| n.name.as_str()).unwrap_or("")
                            ),
                            p.ty.span,
                        )?;
                        self.constant(&c)
                    });
                    if v.is_none() {
                        ok = false;
                    }
                    v
                }
                None => None,
            };
            for n in &p.names {
                if let Some(prev) = out.iter().find(|q| q.name == n.name) {
                    self.report(super::error::duplicate(&n.name, n.span, prev.span));
                    ok = false;
                    continue;
                }
                if n.name == "s" {
                    self.report(
                        Diagnostic::error(
                            "E0102",
                            "duplicate definition",
                            n.span,
                            "`s` is the Laplace variable",
                        )
                        .with_hint("choose another parameter name"),
                    );
                    ok = false;
                }
                out.push(ParamDef {
                    name: n.name.clone(),
                    span: n.span,
                    doc: p.doc.clone(),
                    kind: kind.clone(),
                    dim,
                    default,
                });
            }
        }
        ok.then_some(out)
    }

    /// The dimension of a parameter type: a kind name or a unit expression.
    pub fn type_dim(&mut self, ty: &ast::TypeExpr) -> Option<(Dim, String)> {
        // The canonical text (as `lgnc fmt` writes it), not the source text.
        let text = crate::fmt::type_text(ty);
        if let [f] = ty.factors.as_slice() {
            if f.power == 1 && !f.divide {
                if let Some(k) = kind_by_name(&f.name.name) {
                    return Some((k.dim, k.name.to_string()));
                }
            }
        }
        let mut dim = Dim::ONE;
        for f in &ty.factors {
            let base = match kind_by_name(&f.name.name) {
                _ if f.name.name == "1" => Dim::ONE,
                Some(k) => k.dim,
                None => match lookup_unit(&f.name.name) {
                    Some(u) => u.dim,
                    None => {
                        let names = units::KINDS.iter().map(|k| k.name);
                        let mut d = Diagnostic::error(
                            "E0112",
                            "unknown quantity kind",
                            f.name.span,
                            format!("`{}` is neither a quantity kind nor a unit", f.name.name),
                        );
                        d = match did_you_mean(&f.name.name, names) {
                            Some(s) => d.with_hint(format!("did you mean `{s}`?")),
                            None => d.with_hint(
                                "use a kind such as stiffness, damping, inertance, force, length, mass, or a unit such as N*s^2/m^2",
                            ),
                        };
                        self.report(d);
                        return None;
                    }
                },
            };
            let p = if f.divide { -f.power } else { f.power };
            let Some(d) = base.powi(p).and_then(|b| dim.times(b)) else {
                self.report(Diagnostic::error(
                    "E0011",
                    "unit power out of range",
                    f.name.span,
                    "the power overflows",
                ));
                return None;
            };
            dim = d;
        }
        Some((dim, text))
    }

    /// Reports E0200 unless `e` has dimension `want` (numbers without unit pass).
    pub fn expect_dim(&mut self, e: &Expr, want: Dim, what: &str, context: Span) -> Option<()> {
        match e.dim {
            Some(d) if d != want => {
                self.report(expected(what, want, d, e.span, context));
                None
            }
            _ => Some(()),
        }
    }

    /// The value of a constant expression (E0122 if it uses variables, E0202 if not finite).
    pub fn constant(&mut self, e: &Expr) -> Option<f64> {
        match e.constant() {
            Some(v) if v.is_finite() => Some(v),
            Some(v) => {
                self.report(
                    Diagnostic::error(
                        "E0202",
                        "non-finite value",
                        e.span,
                        format!("this evaluates to {v}"),
                    )
                    .with_hint("check for a division by zero or an overflow"),
                );
                None
            }
            None => {
                self.report(
                    Diagnostic::error("E0122", "invalid value", e.span, "expected a constant")
                        .with_note("this value must be known when the file is checked"),
                );
                None
            }
        }
    }

    /// Checks an expression that must be a plain quantity.
    pub fn expr(&mut self, e: &ast::Expr, scope: &Scope<'_>) -> Option<Expr> {
        let span = e.span;
        match &e.kind {
            ast::ExprKind::Quantity(n, unit) => {
                let (v, dim) = self.quantity(n.value, unit.as_ref(), scope)?;
                Some(Expr::number(v, dim, span))
            }
            ast::ExprKind::Paren(inner) => self.expr(inner, scope).map(|x| Expr { span, ..x }),
            ast::ExprKind::Unary(op, inner) => {
                let x = self.expr(inner, scope)?;
                Some(match op {
                    ast::UnOp::Pos => Expr { span, ..x },
                    ast::UnOp::Neg => Expr {
                        dim: x.dim,
                        kind: ExprKind::Neg(Box::new(x)),
                        span,
                    },
                })
            }
            ast::ExprKind::Chain(first, rest) => self.chain(first, rest, span, scope),
            ast::ExprKind::Path(segs) => self.name(segs, scope),
            ast::ExprKind::Call(callee, args) => self.call(callee, args, span, scope),
            ast::ExprKind::Compare(..) => {
                self.report(
                    Diagnostic::error(
                        "E0122",
                        "invalid value",
                        span,
                        "a comparison is not a value",
                    )
                    .with_hint("comparisons belong in `subject to` constraints"),
                );
                None
            }
            ast::ExprKind::Imaginary(..) => {
                self.report(
                    Diagnostic::error(
                        "E0122",
                        "invalid value",
                        span,
                        "an imaginary number is not a value here",
                    )
                    .with_hint(
                        "imaginary numbers are used only for the poles and zeros of `zpk(...)`",
                    ),
                );
                None
            }
            other => {
                let what = match other {
                    ast::ExprKind::Bool(_) => "a boolean",
                    ast::ExprKind::Str(_) => "a string",
                    ast::ExprKind::Tuple(_) => "a tuple",
                    _ => "a list",
                };
                self.report(Diagnostic::error(
                    "E0122",
                    "invalid value",
                    span,
                    format!("expected a quantity, found {what}"),
                ));
                None
            }
        }
    }

    /// A number with an optional unit, converted to SI.
    pub fn quantity(
        &mut self,
        value: f64,
        unit: Option<&ast::Unit>,
        scope: &Scope<'_>,
    ) -> Option<(f64, Option<Dim>)> {
        let Some(unit) = unit else {
            return Some((value, None));
        };
        let factors = unit
            .factors
            .iter()
            .map(|f| (f.name.as_str(), f.power, f.divide));
        match units::resolve_factors(factors) {
            Ok(scale) => {
                let v = value * scale.factor;
                if !v.is_finite() {
                    self.report(Diagnostic::error(
                        "E0003",
                        "invalid number",
                        unit.span,
                        "the value overflows in SI units",
                    ));
                    return None;
                }
                Some((v, Some(scale.dim)))
            }
            Err(units::UnitError::Unknown(i)) => {
                let f = &unit.factors[i];
                let mut d = Diagnostic::error(
                    "E0010",
                    "unknown unit",
                    f.span,
                    format!("`{}` is not a unit", f.name),
                );
                if self.name_exists(&f.name, scope) {
                    let before: Vec<String> = unit.factors[..i]
                        .iter()
                        .enumerate()
                        .map(|(j, g)| {
                            let op = if j == 0 {
                                ""
                            } else if g.divide {
                                "/"
                            } else {
                                "*"
                            };
                            let pw = if g.power == 1 {
                                String::new()
                            } else {
                                format!("^{}", g.power)
                            };
                            format!("{op}{}{pw}", g.name)
                        })
                        .collect();
                    let op = if f.divide { "/" } else { "*" };
                    d = d.with_hint(format!(
                        "`{}` is a name; a unit is written without spaces, an operator with them: `{value} {} {op} {}`",
                        f.name,
                        before.concat(),
                        f.name
                    ));
                } else if let Some(s) = units::suggest_unit(&f.name) {
                    d = d.with_hint(format!("did you mean `{s}`?"));
                } else if let Some(s) = did_you_mean(&f.name, units::UNITS.iter().map(|u| u.name)) {
                    d = d.with_hint(format!("did you mean `{s}`?"));
                } else {
                    d = d.with_hint("units are SI (m, kg, s, N, Pa, Hz, rad) with prefixes, and deg, in, ft, lbf, lbm, g0");
                }
                self.report(d);
                None
            }
            Err(units::UnitError::Overflow(i)) => {
                self.report(Diagnostic::error(
                    "E0011",
                    "unit power out of range",
                    unit.factors[i].span,
                    "the power overflows",
                ));
                None
            }
        }
    }

    fn name_exists(&self, name: &str, scope: &Scope<'_>) -> bool {
        let params: &[ParamDef] = match scope.ctx {
            Ctx::Params(p) | Ctx::Target(p) => p,
            _ => &[],
        };
        params.iter().any(|p| p.name == name)
            || matches!(scope.ctx, Ctx::Study { vars, .. } if vars.iter().any(|v| v.name == name))
            || self.model.module(scope.module).lookup(name).is_some()
    }

    /// A chain of infix operators, folded without recursion over its
    /// operands: left to right for `+ - * /`, right to left for `^`.
    fn chain(
        &mut self,
        first: &ast::Expr,
        rest: &[(ast::BinOp, ast::Expr)],
        span: Span,
        scope: &Scope<'_>,
    ) -> Option<Expr> {
        let Some(&(last_op, _)) = rest.last() else {
            return self.expr(first, scope);
        };
        if matches!(last_op, ast::BinOp::Parallel | ast::BinOp::Series) {
            self.report(
                Diagnostic::error(
                    "E0122",
                    "invalid value",
                    span,
                    format!("`{}` joins networks, not quantities", last_op.symbol()),
                )
                .with_hint(
                    "a network is expected only where a network belongs, e.g. `strut = ...`",
                ),
            );
            return None;
        }
        if last_op == ast::BinOp::Pow {
            return self.power_chain(first, rest, scope);
        }
        let mut acc = self.expr(first, scope);
        // Whether the operands so far are only `s` and unit-less numbers, and
        // whether `s` is among them, kept as the chain grows rather than
        // recomputed over the whole prefix (`unify` asks at every `+`).
        let mut acc_pure = acc.as_ref().map_or((false, false), pure_s_parts);
        for (i, (op, b)) in rest.iter().enumerate() {
            let y = self.expr(b, scope);
            let y_pure = y.as_ref().map_or((false, false), pure_s_parts);
            let at = ast::Expr::chain_prefix_span(first, rest, i + 1);
            let pure = |(w, s): (bool, bool)| w && s;
            acc = match (acc, y) {
                (Some(x), Some(y)) => self.arith(*op, x, y, at, (pure(acc_pure), pure(y_pure))),
                _ => None,
            };
            acc_pure = (acc_pure.0 && y_pure.0, acc_pure.1 || y_pure.1);
        }
        acc
    }

    /// `x op y` for `+ - * /` at `span`, with its dimension; `pure` says
    /// whether each side is made only of `s` and unit-less numbers.
    fn arith(
        &mut self,
        op: ast::BinOp,
        x: Expr,
        y: Expr,
        span: Span,
        pure: (bool, bool),
    ) -> Option<Expr> {
        let (aop, dim) = match op {
            ast::BinOp::Add | ast::BinOp::Sub => {
                let dim = self.unify_pure(op.symbol(), &x, &y, pure)?;
                let aop = if op == ast::BinOp::Add {
                    ArithOp::Add
                } else {
                    ArithOp::Sub
                };
                (aop, dim)
            }
            _ => {
                let dim = match (x.dim, y.dim) {
                    (None, None) => None,
                    (a, b) => {
                        let (a, b) = (a.unwrap_or(Dim::ONE), b.unwrap_or(Dim::ONE));
                        let d = if op == ast::BinOp::Mul {
                            a.times(b)
                        } else {
                            a.per(b)
                        };
                        match d {
                            Some(d) => Some(d),
                            None => {
                                self.report(Diagnostic::error(
                                    "E0011",
                                    "unit power out of range",
                                    span,
                                    "the dimension overflows",
                                ));
                                return None;
                            }
                        }
                    }
                };
                let aop = if op == ast::BinOp::Mul {
                    ArithOp::Mul
                } else {
                    ArithOp::Div
                };
                (aop, dim)
            }
        };
        Some(Expr::arith(x, aop, y, dim, span))
    }

    /// `a ^ b ^ … ^ z`, grouped from the right. A power of constants whose
    /// exponent is itself a power is folded to its value, so that a tower
    /// of numbers is one number; a tower of variables deeper than
    /// [`syntax::MAX_EXPR_DEPTH`] is refused (E0790).
    fn power_chain(
        &mut self,
        first: &ast::Expr,
        rest: &[(ast::BinOp, ast::Expr)],
        scope: &Scope<'_>,
    ) -> Option<Expr> {
        let operands: Vec<Option<Expr>> = std::iter::once(first)
            .chain(rest.iter().map(|(_, x)| x))
            .map(|x| self.expr(x, scope))
            .collect();
        let last_span = rest.last().map_or(first.span, |(_, x)| x.span);
        let mut iter = operands.into_iter().rev();
        let mut acc = iter.next().flatten();
        // `a ^ b` keeps its form; in a longer chain every exponent is itself
        // a power, so a power of two numbers is folded to its value.
        let fold = rest.len() >= 2;
        let mut tower = 0usize;
        for x in iter {
            acc = match (x, acc) {
                (Some(x), Some(y)) => {
                    let span = x.span.join(last_span);
                    let dim = self.power_dim(&x, &y)?;
                    match (&x.kind, &y.kind) {
                        (ExprKind::Number(a), ExprKind::Number(b)) if fold => {
                            Some(Expr::number(a.powf(*b), dim, span))
                        }
                        _ => {
                            tower += 1;
                            if tower > syntax::MAX_EXPR_DEPTH {
                                self.report(syntax::too_deep(span, tower));
                                return None;
                            }
                            Some(Expr {
                                kind: ExprKind::Pow(Box::new(x), Box::new(y)),
                                dim,
                                span,
                            })
                        }
                    }
                }
                _ => None,
            };
        }
        acc
    }

    /// The dimension of `x ^ y`.
    fn power_dim(&mut self, x: &Expr, y: &Expr) -> Option<Option<Dim>> {
        if let Some(d) = y.dim {
            if !d.is_one() {
                self.report(
                    Diagnostic::error(
                        "E0201",
                        "non-dimensionless exponent",
                        y.span,
                        format!("this exponent is {}", dim_text(Some(d))),
                    )
                    .with_note("exponents must be dimensionless numbers"),
                );
                return None;
            }
        }
        match x.dim {
            None => Some(None),
            Some(d) if d.is_one() => Some(Some(d)),
            Some(d) => {
                let n = y.constant().filter(|n| n.fract() == 0.0 && n.abs() <= 12.0);
                match n {
                    Some(n) => match d.powi(n as i32) {
                        Some(p) => Some(Some(p)),
                        None => {
                            self.report(Diagnostic::error(
                                "E0011",
                                "unit power out of range",
                                y.span,
                                "the dimension overflows",
                            ));
                            None
                        }
                    },
                    None => {
                        self.report(
                            Diagnostic::error("E0011", "unit power out of range", y.span, "expected a constant integer power")
                                .with_secondary(x.span, format!("because this is {}", dim_text(Some(d))))
                                .with_note("a dimensioned quantity may be raised only to integer powers between -12 and 12"),
                        );
                        None
                    }
                }
            }
        }
    }

    /// The common dimension of two operands of `+`, `-` or a comparison.
    pub fn unify(&mut self, op: &str, x: &Expr, y: &Expr) -> Option<Option<Dim>> {
        self.unify_pure(op, x, y, (is_pure_s(x), is_pure_s(y)))
    }

    /// [`Self::unify`] with [`is_pure_s`] of each side already known.
    fn unify_pure(
        &mut self,
        op: &str,
        x: &Expr,
        y: &Expr,
        pure: (bool, bool),
    ) -> Option<Option<Dim>> {
        // `s^2 + s + 1` has implicit unit-less coefficients: a side made only of
        // `s` and unit-less numbers adapts like a number without unit.
        let time_power = |d: Option<Dim>| d.is_none_or(|d| d.m == 0 && d.l == 0);
        match pure {
            (true, true) => return Some(x.dim),
            (true, false) if time_power(y.dim) => return Some(y.dim.or(x.dim)),
            (false, true) if time_power(x.dim) => return Some(x.dim.or(y.dim)),
            _ => {}
        }
        match (x.dim, y.dim) {
            (Some(a), Some(b)) if a != b => {
                self.report(mismatch(op, (x.span, a), (y.span, b)));
                None
            }
            (a, b) => Some(a.or(b)),
        }
    }

    fn name(&mut self, segs: &[ast::Ident], scope: &Scope<'_>) -> Option<Expr> {
        let first = segs.first()?;
        let span = segs.iter().fold(first.span, |a, b| a.join(b.span));
        if segs.len() > 1 {
            self.report(
                Diagnostic::error(
                    "E0101",
                    "unknown name",
                    span,
                    format!("`{}` is not a value", self.sources.snippet(span)),
                )
                .with_hint("dotted paths are used only in `with` overrides"),
            );
            return None;
        }
        let name = first.name.as_str();
        let var = |kind, dim| {
            Some(Expr {
                kind,
                dim: Some(dim),
                span,
            })
        };
        match scope.ctx {
            Ctx::Params(ps) | Ctx::Target(ps) => {
                if let Some(i) = ps.iter().position(|p| p.name == name) {
                    return var(ExprKind::Param(i), ps[i].dim);
                }
                if matches!(scope.ctx, Ctx::Target(_)) && name == "s" {
                    return var(ExprKind::Var(Var::S), Dim::RATE);
                }
            }
            Ctx::Section => {
                if let Some(v) = SectionVar::ALL.iter().find(|v| v.name() == name) {
                    return var(ExprKind::Var(Var::Section(*v)), v.dim());
                }
            }
            Ctx::Study { vars, metrics } => {
                if let Some(i) = vars.iter().position(|v| v.name == name) {
                    return Some(Expr {
                        kind: ExprKind::Var(Var::Design(i)),
                        dim: vars[i].dim,
                        span,
                    });
                }
                if metrics {
                    if let Some((m, d)) = Metric::by_name(name) {
                        return var(ExprKind::Var(Var::Metric(m)), d);
                    }
                }
            }
            Ctx::Const => {}
        }
        let found = self.model.module(scope.module).lookup(name);
        if name == "pi" && found.is_none() {
            // π is a pure number: like a number written without a unit.
            return Some(Expr::number(std::f64::consts::PI, None, span));
        }
        if let Some(id) = found {
            return match self.model.item(id).def.kind() {
                ItemKindName::Const => {
                    let (v, dim) = self.const_value(id)?;
                    Some(Expr::number(v, dim, span))
                }
                ItemKindName::Network => {
                    self.report(
                        Diagnostic::error(
                            "E0106",
                            "wrong kind of item",
                            span,
                            format!("`{name}` is a network, not a value"),
                        )
                        .with_secondary(self.model.item(id).name_span, "defined here"),
                    );
                    None
                }
                k => {
                    self.report(
                        Diagnostic::error(
                            "E0106",
                            "wrong kind of item",
                            span,
                            format!("`{name}` is a {}, not a value", k.keyword()),
                        )
                        .with_secondary(self.model.item(id).name_span, "defined here"),
                    );
                    None
                }
            };
        }
        self.unknown_name(first, scope, "value");
        None
    }

    /// Reports E0101 with the closest name in scope.
    pub fn unknown_name(&mut self, name: &ast::Ident, scope: &Scope<'_>, what: &str) {
        let mut candidates: Vec<String> = Vec::new();
        match scope.ctx {
            Ctx::Params(ps) | Ctx::Target(ps) => {
                candidates.extend(ps.iter().map(|p| p.name.clone()))
            }
            Ctx::Section => candidates.extend(SectionVar::ALL.iter().map(|v| v.name().to_string())),
            Ctx::Study { vars, metrics } => {
                candidates.extend(vars.iter().map(|v| v.name.clone()));
                if metrics {
                    candidates.extend(Metric::ALL.iter().map(|(_, n, _)| n.to_string()));
                }
            }
            Ctx::Const => {}
        }
        let m = self.model.module(scope.module);
        candidates.extend(m.items.keys().cloned());
        candidates.extend(m.imports.keys().cloned());
        let mut d = Diagnostic::error(
            "E0101",
            "unknown name",
            name.span,
            format!("no {what} named `{}`", name.name),
        );
        if units::lookup_unit(&name.name).is_some() && scope_has_no(&candidates, &name.name) {
            d = d
                .with_note(format!(
                    "`{}` is a unit; here it is read as a name, because of the spaces around it",
                    name.name
                ))
                .with_hint(
                    "write a unit right after its number, without spaces: `1e5 N/m`, `25 N*s/m`",
                );
        } else if let Some(m) = crate::resolve::stdlib_item(&name.name) {
            d = d.with_hint(format!(
                "`{}` is in the stdlib: add `use {m}::{};`",
                name.name, name.name
            ));
        } else if let Some(s) = did_you_mean(&name.name, candidates.iter().map(String::as_str)) {
            d = d.with_hint(format!("did you mean `{s}`?"));
        } else if matches!(scope.ctx, Ctx::Study { metrics: true, .. }) {
            d = d.with_note(format!(
                "metrics available here: {}",
                Metric::ALL
                    .iter()
                    .map(|(_, n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        } else if name.name == "s" {
            d = d.with_note("`s` (the Laplace variable) is available only in targets");
        }
        self.report(d);
    }

    fn call(
        &mut self,
        callee: &ast::Ident,
        args: &[ast::Arg],
        span: Span,
        scope: &Scope<'_>,
    ) -> Option<Expr> {
        let Some(f) = Func::by_name(&callee.name) else {
            let is_network = matches!(
                callee.name.as_str(),
                "spring"
                    | "damper"
                    | "inerter"
                    | "lever"
                    | "orifice"
                    | "gas_spring"
                    | "recoil_orifice"
                    | "friction"
                    | "seal_friction"
                    | "bearing_friction"
            ) || self
                .model
                .module(scope.module)
                .lookup(&callee.name)
                .is_some_and(|id| self.model.item(id).def.kind() == ItemKindName::Network);
            if is_network {
                self.report(
                    Diagnostic::error("E0122", "invalid value", span, "expected a quantity, found a network")
                        .with_note("networks may appear where a network is expected: a network body, `strut = ...`"),
                );
            } else {
                let mut d = Diagnostic::error(
                    "E0101",
                    "unknown name",
                    callee.span,
                    format!("no function named `{}`", callee.name),
                );
                let fns = [
                    "exp", "ln", "log", "log10", "sqrt", "sin", "cos", "tan", "abs", "min", "max",
                ];
                if let Some(s) = did_you_mean(&callee.name, fns) {
                    d = d.with_hint(format!("did you mean `{s}`?"));
                } else {
                    d = d.with_note(format!("functions: {}", fns.join(", ")));
                }
                self.report(d);
            }
            return None;
        };
        if args.len() != f.arity() || args.iter().any(|a| a.name.is_some()) {
            self.report(Diagnostic::error(
                "E0110",
                "wrong number of arguments",
                span,
                format!(
                    "`{}` takes {} positional argument(s)",
                    callee.name,
                    f.arity()
                ),
            ));
            return None;
        }
        let mut checked = Vec::new();
        for a in args {
            checked.push(self.expr(&a.value.expr, scope)?);
        }
        let dim = match f {
            Func::Sqrt => match checked[0].dim {
                None => None,
                Some(d) => match d.sqrt() {
                    Some(r) => Some(r),
                    None => {
                        self.report(
                            Diagnostic::error("E0201", "non-dimensionless exponent", checked[0].span, format!("this is {}", dim_text(Some(d))))
                                .with_note("the square root of a quantity needs even powers of every base unit"),
                        );
                        return None;
                    }
                },
            },
            Func::Abs => checked[0].dim,
            Func::Min | Func::Max => self.unify(&callee.name, &checked[0], &checked[1])?,
            _ => {
                if let Some(d) = checked[0].dim.filter(|d| !d.is_one()) {
                    self.report(
                        Diagnostic::error(
                            "E0201",
                            "non-dimensionless exponent",
                            checked[0].span,
                            format!("this is {}", dim_text(Some(d))),
                        )
                        .with_note(format!("`{}` takes a dimensionless argument", callee.name))
                        .with_hint(format!("divide by a reference value in {}", unit_hint(d))),
                    );
                    return None;
                }
                checked[0].dim.map(|_| Dim::ONE)
            }
        };
        Some(Expr {
            kind: ExprKind::Call(f, checked),
            dim,
            span,
        })
    }
}

/// Whether an expression is built only from `s` and numbers without units.
pub(crate) fn is_pure_s(e: &Expr) -> bool {
    let (only, seen_s) = pure_s_parts(e);
    only && seen_s
}

/// Whether `e` is built only from `s` and numbers without units, and whether
/// it mentions `s`: the two halves of [`is_pure_s`].
fn pure_s_parts(e: &Expr) -> (bool, bool) {
    fn walk(e: &Expr, seen_s: &mut bool) -> bool {
        match &e.kind {
            ExprKind::Var(Var::S) => {
                *seen_s = true;
                true
            }
            ExprKind::Number(_) => e.dim.is_none(),
            ExprKind::Neg(a) => walk(a, seen_s),
            ExprKind::Chain(first, rest) => {
                walk(first, seen_s) && rest.iter().all(|(_, x)| walk(x, seen_s))
            }
            ExprKind::Pow(a, b) => walk(a, seen_s) && b.dim.is_none_or(|d| d.is_one()),
            _ => false,
        }
    }
    let mut seen_s = false;
    let only = walk(e, &mut seen_s);
    (only, seen_s)
}

/// Whether `name` is none of the names in scope.
fn scope_has_no(candidates: &[String], name: &str) -> bool {
    !candidates.iter().any(|c| c == name)
}
