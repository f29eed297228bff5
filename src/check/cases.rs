//! A landing study's cases: `case = c` or `cases = [c1, c2, …]` (the
//! landing envelope), and `aggregate = worst | mean | weighted(w1, …)`,
//! which combines the cases' costs. Output: the case ids in written order,
//! at least one and none twice, and an [`Aggregate`] with one finite,
//! non-negative weight per case (not all zero) when weighted.

use super::fields::Fields;
use super::{Checker, Ctx, Scope};
use crate::ast;
use crate::diag::Diagnostic;
use crate::model::{Aggregate, LandingId, ModuleId};
use crate::source::Span;
use crate::units::Dim;

impl Checker<'_> {
    /// The study's cases and their aggregate.
    pub(super) fn study_cases(
        &mut self,
        f: &mut Fields<'_>,
        module: ModuleId,
    ) -> Option<(Vec<LandingId>, Aggregate)> {
        let one = f.take(self, "case");
        let many = f.take(self, "cases");
        let aggregate = f.take(self, "aggregate");
        let (cases, span) = match (one, many) {
            (Some(a), Some(b)) => {
                self.report(
                    Diagnostic::error(
                        "E0122",
                        "invalid value",
                        b.key.span,
                        "a study has `case` or `cases`, not both",
                    )
                    .with_secondary(a.key.span, "the study's case is given here")
                    .with_hint("list every case in `cases = [...]` and remove `case`"),
                );
                return None;
            }
            (Some(a), None) => {
                let w = self.word(&a.value, "`case`")?;
                (vec![self.item_ref(w, module)?], a.value.span)
            }
            (None, Some(b)) => (self.case_list(&b.value, module)?, b.value.span),
            (None, None) => {
                f.require(self, "case", "case4");
                return None;
            }
        };
        let aggregate = match aggregate {
            None => Aggregate::Worst,
            Some(x) => self.aggregate(&x.value, cases.len(), span, module)?,
        };
        Some((cases, aggregate))
    }

    /// `[case3, case4]`: landing cases, at least one, none twice.
    fn case_list(&mut self, v: &ast::Value, module: ModuleId) -> Option<Vec<LandingId>> {
        let items = self.list(
            v,
            "`cases` must be a list of landing cases",
            Some("write `cases = [case3, case4];`"),
        )?;
        if items.is_empty() {
            self.report(
                Diagnostic::error("E0122", "invalid value", v.span, "`cases` is empty")
                    .with_hint("list at least one landing case, e.g. `cases = [case4];`"),
            );
            return None;
        }
        let mut out: Vec<(LandingId, Span)> = Vec::new();
        let mut ok = true;
        for item in items {
            let Some(id) = self
                .word(item, "a case of `cases`")
                .and_then(|w| self.item_ref::<crate::model::LandingDef>(w, module))
            else {
                ok = false;
                continue;
            };
            if let Some((_, first)) = out.iter().find(|(c, _)| *c == id) {
                self.report(
                    Diagnostic::error(
                        "E0122",
                        "invalid value",
                        item.span,
                        "this case is listed twice",
                    )
                    .with_secondary(*first, "first listed here")
                    .with_hint(
                        "remove one of them; to count a case more, use `aggregate = weighted(...)`",
                    ),
                );
                ok = false;
                continue;
            }
            out.push((id, item.span));
        }
        ok.then(|| out.into_iter().map(|(c, _)| c).collect())
    }

    /// `worst`, `mean` or `weighted(w1, …)` with one weight per case.
    fn aggregate(
        &mut self,
        v: &ast::Value,
        n: usize,
        cases: Span,
        module: ModuleId,
    ) -> Option<Aggregate> {
        self.no_clauses(v)?;
        let (name, args): (&ast::Ident, &[ast::Arg]) = match &v.expr.kind {
            ast::ExprKind::Path(segs) if segs.len() == 1 => (&segs[0], &[]),
            ast::ExprKind::Call(c, args) => (c, args.as_slice()),
            _ => return self.bad_aggregate(v.span, None),
        };
        let aggregate = match (name.name.as_str(), args.is_empty()) {
            ("worst", true) => Aggregate::Worst,
            ("mean", true) => Aggregate::Mean,
            ("weighted", false) => Aggregate::Weighted(self.weights(args, n, v.span, module)?),
            _ => return self.bad_aggregate(v.span, Some(&name.name)),
        };
        if n == 1 {
            self.report(
                Diagnostic::warning(
                    "W0004",
                    "aggregate of one case",
                    v.span,
                    "the study has one case: its cost is that case's",
                )
                .with_secondary(cases, "the only case")
                .with_hint("list more cases in `cases = [...]`, or remove `aggregate`"),
            );
        }
        Some(aggregate)
    }

    fn bad_aggregate(&mut self, span: Span, name: Option<&str>) -> Option<Aggregate> {
        let mut d = Diagnostic::error(
            "E0122",
            "invalid value",
            span,
            "`aggregate` must be `worst`, `mean` or `weighted(w1, w2, …)`",
        )
        .with_note("it combines the costs of the study's cases into one");
        if let Some(s) =
            name.and_then(|n| crate::diag::did_you_mean(n, ["worst", "mean", "weighted"]))
        {
            d = d.with_hint(format!("did you mean `{s}`?"));
        }
        self.report(d);
        None
    }

    /// One dimensionless weight ≥ 0 per case, not all zero.
    fn weights(
        &mut self,
        args: &[ast::Arg],
        n: usize,
        span: Span,
        module: ModuleId,
    ) -> Option<Vec<f64>> {
        if args.len() != n {
            self.report(
                Diagnostic::error(
                    "E0122",
                    "invalid value",
                    span,
                    format!("{} weights for {n} cases", args.len()),
                )
                .with_hint("give one weight per case, in the order of `cases`"),
            );
            return None;
        }
        let scope = Scope {
            module,
            ctx: Ctx::Const,
        };
        let mut out = Vec::with_capacity(n);
        for a in args {
            let x = self.expr(&a.value.expr, &scope)?;
            self.expect_dim(&x, Dim::ONE, "a weight", a.value.span)?;
            let w = self.constant(&x)?;
            if !(w.is_finite() && w >= 0.0) {
                self.report(
                    Diagnostic::error(
                        "E0203",
                        "value out of range",
                        a.value.span,
                        format!("the weight is {w}"),
                    )
                    .with_note("weights must be finite and not negative")
                    .with_hint(
                        "a case of weight 0 is only constrained; it adds nothing to the cost",
                    ),
                );
                return None;
            }
            out.push(w);
        }
        if out.iter().all(|w| *w == 0.0) {
            self.report(
                Diagnostic::error("E0203", "value out of range", span, "every weight is 0")
                    .with_note("the weighted cost would be 0 / 0")
                    .with_hint("give at least one case a positive weight"),
            );
            return None;
        }
        Some(out)
    }
}
