//! Targets: rational functions of `s` (polynomial, factored, or
//! `zpk(zeros = [...], poles = [...], gain = ...)`), dimension-checked as an
//! admittance (N·s/m) or impedance (m/(N·s)).

use super::{Checker, Ctx, Scope};
use crate::ast;
use crate::diag::Diagnostic;
use crate::model::*;
use crate::units::{describe, Dim};

impl Checker<'_> {
    /// Checks a target item.
    pub fn target(
        &mut self,
        id: ItemId,
        t: &ast::TargetItem,
        module: ModuleId,
    ) -> Option<TargetDef> {
        let params = self.sigs.get(&id)?.clone();
        let kind = match t.kind {
            ast::TargetKind::Admittance => TargetKind::Admittance,
            ast::TargetKind::Impedance => TargetKind::Impedance,
        };
        let scope = Scope {
            module,
            ctx: Ctx::Target(&params),
        };
        let body = self.target_body(&t.expr, kind, &scope)?;
        Some(TargetDef {
            params,
            kind,
            body,
            expr_span: t.expr.span,
        })
    }

    /// Checks a target expression (also used for `--expr`).
    pub fn target_body(
        &mut self,
        e: &ast::Expr,
        kind: TargetKind,
        scope: &Scope<'_>,
    ) -> Option<TargetBody> {
        let want = match kind {
            TargetKind::Admittance => Dim::ADMITTANCE,
            TargetKind::Impedance => Dim::IMPEDANCE,
        };
        if let ast::ExprKind::Call(c, args) = &e.kind {
            if c.name == "zpk" {
                return self.zpk(e, args, want, scope);
            }
        }
        let x = self.expr(e, scope)?;
        self.rational_only(&x)?;
        match x.dim {
            Some(d)
                if d != want
                    && !(d.is_one() && has_free_number(&x))
                    && !super::expr::is_pure_s(&x) =>
            {
                self.report(
                    Diagnostic::error("E0200", "dimension mismatch", e.span, format!("this is {}", describe(d)))
                        .with_note(format!("the target is declared {}", target_text(kind)))
                        .with_hint("check the units of the coefficients; numbers written without a unit are read in SI"),
                );
                None
            }
            _ => Some(TargetBody::Rational(x)),
        }
    }

    /// Refuses functions of `s` and non-integer or variable powers of `s`.
    fn rational_only(&mut self, e: &Expr) -> Option<()> {
        let has_s = |x: &Expr| x.uses(&|k| matches!(k, ExprKind::Var(Var::S)));
        match &e.kind {
            ExprKind::Call(_, args) if args.iter().any(has_s) => {
                self.report(
                    Diagnostic::error(
                        "E0301",
                        "invalid target",
                        e.span,
                        "a function of `s` is not rational",
                    )
                    .with_note("targets are ratios of polynomials in s"),
                );
                None
            }
            ExprKind::Pow(base, exp) => {
                if has_s(exp) {
                    self.report(Diagnostic::error(
                        "E0301",
                        "invalid target",
                        exp.span,
                        "the power of `s` must be a constant",
                    ));
                    return None;
                }
                if has_s(base)
                    && !exp
                        .constant()
                        .is_some_and(|n| n.fract() == 0.0 && n.abs() <= 64.0)
                {
                    self.report(
                        Diagnostic::error(
                            "E0301",
                            "invalid target",
                            exp.span,
                            "expected an integer power",
                        )
                        .with_note(
                            "powers of expressions in s must be integers between -64 and 64",
                        ),
                    );
                    return None;
                }
                self.rational_only(base)
            }
            ExprKind::Neg(a) => self.rational_only(a),
            ExprKind::Chain(first, rest) => {
                self.rational_only(first)?;
                rest.iter().try_for_each(|(_, x)| self.rational_only(x))
            }
            _ => Some(()),
        }
    }

    fn zpk(
        &mut self,
        e: &ast::Expr,
        args: &[ast::Arg],
        want: Dim,
        scope: &Scope<'_>,
    ) -> Option<TargetBody> {
        let mut zeros = None;
        let mut poles = None;
        let mut gain = None;
        for a in args {
            let Some(name) = &a.name else {
                self.report(
                    Diagnostic::error(
                        "E0111",
                        "unknown argument",
                        a.value.span,
                        "zpk takes named arguments",
                    )
                    .with_hint("write `zpk(zeros = [...], poles = [...], gain = ...)`"),
                );
                return None;
            };
            match name.name.as_str() {
                "zeros" => zeros = Some(self.roots(&a.value.expr, scope)?),
                "poles" => poles = Some(self.roots(&a.value.expr, scope)?),
                "gain" => gain = Some(self.expr(&a.value.expr, scope)?),
                other => {
                    self.report(
                        Diagnostic::error(
                            "E0111",
                            "unknown argument",
                            name.span,
                            format!("zpk has no argument `{other}`"),
                        )
                        .with_note("zpk takes zeros, poles and gain"),
                    );
                    return None;
                }
            }
        }
        let zeros = zeros.unwrap_or_default();
        let poles = poles.unwrap_or_default();
        let gain = gain.unwrap_or_else(|| Expr::number(1.0, None, e.span));
        // Q = K ∏(s − z)/∏(s − p) has dimension K · T^(np − nz).
        let order = |v: &Vec<(Expr, Expr)>| {
            v.iter()
                .map(|(_, im)| if im.constant() == Some(0.0) { 1 } else { 2 })
                .sum::<i32>()
        };
        let excess = order(&poles) - order(&zeros);
        if let Some(gd) = gain.dim {
            let expected = Dim::TIME.powi(-excess).and_then(|t| want.times(t));
            if let Some(x) = expected {
                if gd != x {
                    self.report(
                        Diagnostic::error("E0200", "dimension mismatch", gain.span, format!("this is {}", describe(gd)))
                            .with_note(format!(
                                "with {} more poles than zeros the gain must be {} for the target to be {}",
                                excess,
                                describe(x),
                                if want == Dim::ADMITTANCE { "an admittance (N*s/m)" } else { "an impedance (m/(N*s))" }
                            ))
                            .with_hint(format!("write the gain in {}", super::error::unit_hint(x))),
                    );
                    return None;
                }
            }
        }
        Some(TargetBody::Zpk { zeros, poles, gain })
    }

    /// A list of poles or zeros: real numbers or `re + im j` for conjugate pairs.
    fn roots(&mut self, e: &ast::Expr, scope: &Scope<'_>) -> Option<Vec<(Expr, Expr)>> {
        let ast::ExprKind::List(items) = &e.kind else {
            self.report(Diagnostic::error(
                "E0122",
                "invalid value",
                e.span,
                "expected a list of roots, e.g. `[-1, -2 + 3j]`",
            ));
            return None;
        };
        let mut out = Vec::new();
        for v in items {
            let (re, im) = self.complex(&v.expr, scope)?;
            for part in [&re, &im] {
                self.expect_dim(part, Dim::RATE, "a pole or zero", e.span)?;
            }
            out.push((re, im));
        }
        Some(out)
    }

    /// Splits `a + bj` into real and imaginary expressions.
    fn complex(&mut self, e: &ast::Expr, scope: &Scope<'_>) -> Option<(Expr, Expr)> {
        let zero = |span| Expr::number(0.0, None, span);
        match &e.kind {
            ast::ExprKind::Imaginary(n, unit) => {
                let (v, dim) = self.quantity(n.value, unit.as_ref(), scope)?;
                Some((zero(e.span), Expr::number(v, dim, e.span)))
            }
            ast::ExprKind::Paren(inner) => self.complex(inner, scope),
            ast::ExprKind::Unary(ast::UnOp::Neg, inner) => {
                let (re, im) = self.complex(inner, scope)?;
                let neg = |x: Expr| Expr {
                    dim: x.dim,
                    span: x.span,
                    kind: ExprKind::Neg(Box::new(x)),
                };
                Some((neg(re), neg(im)))
            }
            ast::ExprKind::Chain(first, rest)
                if rest
                    .iter()
                    .all(|(op, _)| matches!(op, ast::BinOp::Add | ast::BinOp::Sub)) =>
            {
                let (mut re, mut im) = self.complex(first, scope)?;
                for (i, (op, b)) in rest.iter().enumerate() {
                    let (br, bi) = self.complex(b, scope)?;
                    let aop = if *op == ast::BinOp::Add {
                        ArithOp::Add
                    } else {
                        ArithOp::Sub
                    };
                    let span = ast::Expr::chain_prefix_span(first, rest, i + 1);
                    let join = |x: Expr, y: Expr| {
                        let dim = x.dim.or(y.dim);
                        Expr::arith(x, aop, y, dim, span)
                    };
                    (re, im) = (join(re, br), join(im, bi));
                }
                Some((re, im))
            }
            _ => {
                let re = self.expr(e, scope)?;
                Some((re, zero(e.span)))
            }
        }
    }
}

/// Whether the checked expression contains a number without a dimension of
/// its own (written without a unit, or a constant defined so), outside exponents.
fn has_free_number(e: &Expr) -> bool {
    match &e.kind {
        ExprKind::Number(_) => e.dim.is_none(),
        ExprKind::Neg(a) => has_free_number(a),
        ExprKind::Pow(a, _) => has_free_number(a),
        ExprKind::Chain(first, rest) => {
            has_free_number(first) || rest.iter().any(|(_, x)| has_free_number(x))
        }
        ExprKind::Call(_, args) => args.iter().any(has_free_number),
        _ => false,
    }
}

/// "an admittance (N*s/m)" or "an impedance (m/(N*s))".
fn target_text(kind: TargetKind) -> &'static str {
    match kind {
        TargetKind::Admittance => "an admittance F/V, in N*s/m (kg/s)",
        TargetKind::Impedance => "an impedance V/F, in m/(N*s) (s/kg)",
    }
}
