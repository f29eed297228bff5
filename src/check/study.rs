//! Studies: design variables (`vary`), constraints (`subject to`), the
//! objective (`minimize`), the aircraft with `with` overrides, the landing
//! case, the method and the simulation settings.

use super::fields::Fields;
use super::{Checker, Ctx, Scope};
use crate::ast;
use crate::diag::{did_you_mean, Diagnostic};
use crate::model::*;
use crate::source::Span;
use crate::units::Dim;

impl Checker<'_> {
    /// An optional integrator field that must lie in the open range
    /// (0, `max`) (or be positive without `max`): the integrator cannot run
    /// with a zero tolerance or duration, nor with a tolerance of 1 or more.
    fn open_range(
        &mut self,
        f: &mut Fields<'_>,
        key: &'static str,
        dim: Dim,
        module: ModuleId,
        max: Option<f64>,
    ) -> Option<Option<f64>> {
        let Some(x) = f.take(self, key) else {
            return Some(None);
        };
        let v = self.quantity_value(&x.value, dim, &format!("`{key}`"), module)?;
        if v > 0.0 && max.is_none_or(|m| v < m) {
            return Some(Some(v));
        }
        let range = match max {
            Some(m) => format!("greater than 0 and less than {m}"),
            None => "greater than 0".to_string(),
        };
        let hint = match key {
            "tolerance" => "the integrator's relative and absolute tolerance; 1e-3 is the thesis's (Table 3.17)",
            _ => "the simulated time after touchdown; 0.7 s is the thesis's",
        };
        self.report(
            Diagnostic::error(
                "E0203",
                "value out of range",
                x.value.span,
                format!("`{key}` is {v} {}", crate::units::si_unit(dim))
                    .trim_end()
                    .to_string(),
            )
            .with_note(format!("`{key}` must be {range}"))
            .with_hint(hint),
        );
        None
    }

    /// Checks a study item.
    pub fn study(&mut self, id: ItemId, b: &ast::BlockItem, module: ModuleId) -> Option<StudyDef> {
        let mut f = Fields::new(&b.body, format!("study `{}`", b.name.name), b.name.span);
        let statements = f.statements();
        let mut ok = true;
        let mut vars: Vec<DesignVar> = Vec::new();
        for e in &statements {
            if let ast::EntryKind::Vary(v) = &e.kind {
                if self.vary(v, module, &mut vars).is_none() {
                    ok = false;
                    // Declare the names anyway, so that later uses are not reported as unknown.
                    for n in &v.names {
                        if !vars.iter().any(|x| x.name == n.name) {
                            vars.push(DesignVar {
                                name: n.name.clone(),
                                span: n.span,
                                dim: None,
                                lo: 0.0,
                                hi: 1.0,
                                start: None,
                                points: None,
                                log: false,
                            });
                        }
                    }
                }
            }
        }
        let vscope = Scope {
            module,
            ctx: Ctx::Study {
                vars: &vars,
                metrics: false,
            },
        };
        let mscope = Scope {
            module,
            ctx: Ctx::Study {
                vars: &vars,
                metrics: true,
            },
        };
        let mut constraints = Vec::new();
        let mut objective = None;
        for e in &statements {
            match &e.kind {
                ast::EntryKind::SubjectTo(x) => match self.constraint(x, &mscope) {
                    Some(c) => constraints.push(c),
                    None => ok = false,
                },
                ast::EntryKind::Minimize(x) => {
                    if objective.is_some() {
                        self.report(Diagnostic::error(
                            "E0102",
                            "duplicate definition",
                            x.span,
                            "a study has one objective",
                        ));
                        ok = false;
                        continue;
                    }
                    match self.expr(x, &mscope) {
                        Some(c) if c.dim.is_none_or(|d| d.is_one()) => objective = Some(c),
                        Some(c) => {
                            self.report(
                                Diagnostic::error("E0200", "dimension mismatch", c.span, format!("the cost is {}", super::error::dim_text(c.dim)))
                                    .with_note("a cost must be dimensionless")
                                    .with_hint("divide each term by a reference value, e.g. `peak_force / 58740 N` as in Eq. 3.36"),
                            );
                            ok = false;
                        }
                        None => ok = false,
                    }
                }
                _ => {}
            }
        }
        let subject = self.subject(&mut f, &vscope);
        let aircraft = match &subject {
            Some(Subject::Landing { aircraft, .. }) => Some(aircraft),
            _ => None,
        };
        let records = {
            let rig = match &subject {
                Some(Subject::Drop(r)) => Some(r),
                _ => None,
            };
            self.records(id, &mut f, rig, module)
        };
        let has_records = records.as_ref().is_some_and(|r| !r.is_empty());
        let method_field = f.take(self, "method");
        let method = match method_field {
            Some(x) => self.method(&x.value, module),
            None if has_records => Some(Method::LeastSquares(SearchOptions::least_squares())),
            None => Some(if vars.is_empty() {
                Method::Simulate
            } else if objective.is_none() && vars.iter().all(|v| v.points.is_some()) {
                Method::Grid
            } else {
                Method::PatternSearch(SearchOptions::default())
            }),
        };
        let is_drop = b
            .body
            .entries
            .iter()
            .any(|e| matches!(&e.kind, ast::EntryKind::Field(x) if x.key.name == "rig"));
        if is_drop {
            self.airframe_fields_in_drop(&mut f);
        }
        let flexibility = match f.take(self, "flexibility") {
            Some(x) => self.flexibility(&x.value),
            None => Some(Flexibility::Full),
        };
        let opt =
            |c: &mut Self, f: &mut Fields<'_>, key: &'static str, dim: Dim| match f.take(c, key) {
                Some(x) => c
                    .bounded(&x.value, dim, &format!("`{key}`"), module, 0.0, None)
                    .map(Some),
                None => Some(None),
            };
        let cutoff = opt(self, &mut f, "cutoff", Dim::RATE);
        let tolerance = self.open_range(&mut f, "tolerance", Dim::ONE, module, Some(1.0));
        let duration = self.open_range(&mut f, "duration", Dim::TIME, module, None);
        let preload = match f.take(self, "static_stroke") {
            Some(x) => self.static_stroke(&x.value, aircraft, module).map(Some),
            None => Some(None),
        };
        f.finish(self);
        if let Some(s) = &subject {
            let overrides = match s {
                Subject::Landing { aircraft, .. } => &aircraft.overrides,
                Subject::Drop(r) => &r.overrides,
            };
            self.warn_unused_vars(&vars, overrides, &constraints, objective.as_ref());
        }
        let method = method?;
        if let Some(m) = &method_field {
            ok &= self
                .method_fits(&method, &vars, m.value.span, b.name.span)
                .is_some();
            ok &= self
                .fit_method(&method, has_records, m.value.span)
                .is_some();
        }
        if !ok {
            return None;
        }
        Some(StudyDef {
            subject: subject?,
            vars,
            constraints,
            objective,
            method,
            flexibility: flexibility?,
            // Frequencies are stored in Hz for the airframe stage.
            cutoff_hz: cutoff?,
            tolerance: tolerance?,
            duration_s: duration?,
            preload: preload?,
            records: records?,
        })
    }

    /// `static_stroke = 0.85;` (a fraction of the stroke) or `= 0.42 m`,
    /// optionally `at gear = mlg` or `at gear = [mlg, nlg]`; a length must
    /// be shorter than the stroke of every gear it applies to.
    fn static_stroke(
        &mut self,
        v: &ast::Value,
        aircraft: Option<&AircraftRef>,
        module: ModuleId,
    ) -> Option<Preload> {
        self.no_with(v)?;
        let scope = Scope {
            module,
            ctx: Ctx::Const,
        };
        let e = self.expr(&v.expr, &scope)?;
        let x = self.constant(&e)?;
        // Resolve the gears first: a length is checked against their strokes.
        let gears = match (&v.at, aircraft) {
            (Some((key, list)), Some(a)) => self.preload_gears(key, list, a)?,
            // The aircraft's own error is reported; the names cannot be resolved.
            (Some(_), None) => return None,
            (None, _) => Vec::new(),
        };
        let is_length = match e.dim {
            None => false,
            Some(d) if d.is_one() => false,
            Some(d) if d == Dim::LENGTH => true,
            Some(d) => {
                self.report(
                    Diagnostic::error(
                        "E0200",
                        "dimension mismatch",
                        e.span,
                        format!(
                            "expected a fraction of the stroke or a length, found {}",
                            crate::units::describe(d)
                        ),
                    )
                    .with_note("`static_stroke` is a fraction of the stroke (no unit) or a length")
                    .with_hint("write e.g. `0.85` or `0.42 m`"),
                );
                return None;
            }
        };
        if !is_length {
            if !(x > 0.0 && x < 1.0) {
                self.report(
                    Diagnostic::error(
                        "E0203",
                        "value out of range",
                        e.span,
                        format!("`static_stroke` is {x} of the stroke"),
                    )
                    .with_note("without a unit, a static stroke is a fraction of the total stroke: 0 < x < 1")
                    .with_hint("write e.g. `0.85` (Currey: 0.8 to 0.9), or a length such as `0.42 m`"),
                );
                return None;
            }
            return Some(Preload {
                static_stroke: StaticStroke::Fraction(x),
                gears,
            });
        }
        // The shortest stroke among the gears it applies to.
        let shortest = aircraft.and_then(|a| {
            let def = self.model.get(a.aircraft);
            def.gears
                .iter()
                .filter(|g| gears.is_empty() || gears.contains(g))
                .filter_map(|&g| match &self.model.item(g).def {
                    ItemDef::Gear(gd) => Some((self.model.name(g).to_string(), gd.stroke_m)),
                    _ => None,
                })
                .min_by(|a, b| a.1.total_cmp(&b.1))
        });
        let bad = x <= 0.0 || shortest.as_ref().is_some_and(|(_, s)| x >= *s);
        if bad {
            let mut d = Diagnostic::error(
                "E0203",
                "value out of range",
                e.span,
                format!("`static_stroke` is {x} m"),
            );
            d = match &shortest {
                Some((name, s)) if x > 0.0 => d
                    .with_note(format!(
                        "gear `{name}` has a stroke of {s} m; a static stroke must be shorter"
                    ))
                    .with_hint(format!(
                        "write a length below {s} m, or a fraction such as `0.85`"
                    )),
                _ => d
                    .with_note("a static stroke given as a length must be positive")
                    .with_hint("write a positive length, or a fraction such as `0.85`"),
            };
            self.report(d);
            return None;
        }
        Some(Preload {
            static_stroke: StaticStroke::LengthM(x),
            gears,
        })
    }

    /// The gears of `at gear = mlg` or `at gear = [mlg, nlg]`, by name among
    /// the aircraft's gears.
    fn preload_gears(
        &mut self,
        key: &ast::Ident,
        list: &ast::Expr,
        a: &AircraftRef,
    ) -> Option<Vec<GearId>> {
        if key.name != "gear" {
            self.report(
                Diagnostic::error(
                    "E0122",
                    "invalid value",
                    key.span,
                    format!("`at {}` has no meaning for `static_stroke`", key.name),
                )
                .with_hint("name the gears it applies to: `static_stroke = 0.85 at gear = mlg;`"),
            );
            return None;
        }
        let all = self.model.get(a.aircraft).gears.clone();
        let names: Vec<String> = all
            .iter()
            .map(|g| self.model.item(*g).name.clone())
            .collect();
        let exprs: Vec<&ast::Expr> = match &list.kind {
            ast::ExprKind::List(vs) => vs.iter().map(|v| &v.expr).collect(),
            _ => vec![list],
        };
        if exprs.is_empty() {
            self.report(
                Diagnostic::error("E0122", "invalid value", list.span, "this names no gear")
                    .with_note(format!(
                        "the gears of the aircraft are: {}",
                        names.join(", ")
                    )),
            );
            return None;
        }
        let mut out: Vec<GearId> = Vec::new();
        let mut ok = true;
        for e in exprs {
            let ident = match &e.kind {
                ast::ExprKind::Path(segs) if segs.len() == 1 => &segs[0],
                _ => {
                    self.report(
                        Diagnostic::error("E0122", "invalid value", e.span, "expected a gear name")
                            .with_note(format!(
                                "the gears of the aircraft are: {}",
                                names.join(", ")
                            )),
                    );
                    ok = false;
                    continue;
                }
            };
            match names.iter().position(|n| *n == ident.name) {
                Some(i) if out.contains(&all[i]) => {
                    self.report(Diagnostic::error(
                        "E0122",
                        "invalid value",
                        ident.span,
                        format!("gear `{}` is named twice", ident.name),
                    ));
                    ok = false;
                }
                Some(i) => out.push(all[i]),
                None => {
                    let aircraft = self.model.item(a.aircraft).name.clone();
                    let mut d = Diagnostic::error(
                        "E0122",
                        "invalid value",
                        ident.span,
                        format!("`{aircraft}` has no gear `{}`", ident.name),
                    );
                    d = match did_you_mean(&ident.name, names.iter().map(String::as_str)) {
                        Some(s) => d.with_hint(format!("did you mean `{s}`?")),
                        None => d.with_note(format!("its gears are: {}", names.join(", "))),
                    };
                    self.report(d);
                    ok = false;
                }
            }
        }
        ok.then_some(out)
    }

    fn warn_unused_vars(
        &mut self,
        vars: &[DesignVar],
        overrides: &[GearOverride],
        constraints: &[Constraint],
        objective: Option<&Expr>,
    ) {
        for (i, v) in vars.iter().enumerate() {
            let is_v = |k: &ExprKind| matches!(k, ExprKind::Var(Var::Design(j)) if *j == i);
            let used = overrides.iter().any(|o| net_uses(&o.strut, &is_v))
                || constraints
                    .iter()
                    .any(|c| c.operands.iter().any(|e| e.uses(&is_v)))
                || objective.is_some_and(|e| e.uses(&is_v));
            if !used {
                self.report(
                    Diagnostic::warning(
                        "W0001",
                        "unused design variable",
                        v.span,
                        format!("`{}` is varied but never used", v.name),
                    )
                    .with_hint(format!(
                        "pass `{}` to the strut in `with ...`, or remove it",
                        v.name
                    )),
                );
            }
        }
    }

    fn vary(&mut self, v: &ast::Vary, module: ModuleId, vars: &mut Vec<DesignVar>) -> Option<()> {
        let scope = Scope {
            module,
            ctx: Ctx::Const,
        };
        let lo = self.expr(&v.lo, &scope);
        let hi = self.expr(&v.hi, &scope);
        let (lo, hi) = (lo?, hi?);
        let dim = self.unify("..", &lo, &hi)?;
        let (lov, hiv) = (self.constant(&lo)?, self.constant(&hi)?);
        if lov >= hiv {
            self.report(
                Diagnostic::error(
                    "E0203",
                    "value out of range",
                    v.hi.span,
                    "the upper bound is not above the lower bound",
                )
                .with_secondary(v.lo.span, "lower bound")
                .with_note(format!("{lov} .. {hiv} (SI)")),
            );
            return None;
        }
        if let (Some(span), true) = (v.log, lov <= 0.0) {
            self.report(
                Diagnostic::error(
                    "E0203",
                    "value out of range",
                    span,
                    "a log-scaled variable needs a positive lower bound",
                )
                .with_secondary(v.lo.span, format!("this is {lov}")),
            );
            return None;
        }
        let start = match &v.start {
            Some(s) => {
                let e = self.expr(s, &scope)?;
                if let Some(d) = dim {
                    self.expect_dim(&e, d, "the start value", v.lo.span)?;
                }
                let x = self.constant(&e)?;
                if x < lov || x > hiv {
                    self.report(
                        Diagnostic::error(
                            "E0203",
                            "value out of range",
                            s.span,
                            "the start lies outside the bounds",
                        )
                        .with_note(format!("{x} is not in {lov} .. {hiv}")),
                    );
                    return None;
                }
                Some(x)
            }
            None => None,
        };
        let points = match &v.points {
            Some(p) => {
                let e = self.expr(p, &scope)?;
                let n = self.constant(&e)?;
                if n.fract() != 0.0
                    || !(2.0..=100_000.0).contains(&n)
                    || e.dim.is_some_and(|d| !d.is_one())
                {
                    self.report(Diagnostic::error(
                        "E0003",
                        "invalid number",
                        p.span,
                        "`points` must be a whole number from 2 to 100000",
                    ));
                    return None;
                }
                Some(n as usize)
            }
            None => None,
        };
        for n in &v.names {
            if let Some(prev) = vars.iter().find(|x| x.name == n.name) {
                self.report(super::error::duplicate(&n.name, n.span, prev.span));
                return None;
            }
            vars.push(DesignVar {
                name: n.name.clone(),
                span: n.span,
                dim,
                lo: lov,
                hi: hiv,
                start,
                points,
                log: v.log.is_some(),
            });
        }
        Some(())
    }

    fn constraint(&mut self, e: &ast::Expr, scope: &Scope<'_>) -> Option<Constraint> {
        let ast::ExprKind::Compare(operands, ops) = &e.kind else {
            self.report(
                Diagnostic::error("E0122", "invalid value", e.span, "expected a comparison")
                    .with_hint(
                        "write e.g. `subject to 598410 N/m <= 1 / (1/k1 + 1/k2) <= 673211 N/m;`",
                    ),
            );
            return None;
        };
        let mut checked = Vec::new();
        for o in operands {
            checked.push(self.expr(o, scope)?);
        }
        for (i, op) in ops.iter().enumerate() {
            let sym = match op {
                ast::CmpOp::Le => "<=",
                ast::CmpOp::Lt => "<",
                ast::CmpOp::Ge => ">=",
                ast::CmpOp::Gt => ">",
            };
            self.unify(sym, &checked[i], &checked[i + 1])?;
        }
        if !checked.iter().any(|c| c.constant().is_none()) {
            self.report(Diagnostic::error(
                "E0122",
                "invalid value",
                e.span,
                "this constraint uses no design variable or metric",
            ));
            return None;
        }
        let ops = ops
            .iter()
            .map(|o| match o {
                ast::CmpOp::Le => CmpOp::Le,
                ast::CmpOp::Lt => CmpOp::Lt,
                ast::CmpOp::Ge => CmpOp::Ge,
                ast::CmpOp::Gt => CmpOp::Gt,
            })
            .collect();
        Some(Constraint {
            operands: checked,
            ops,
            span: e.span,
        })
    }

    /// The name before `with` of a study's `aircraft` or `rig` (`expected`
    /// says what it should be); no `at` clause.
    fn subject_name<'v>(&mut self, v: &'v ast::Value, expected: &str) -> Option<&'v ast::Ident> {
        if let Some((k, _)) = &v.at {
            self.report(Diagnostic::error(
                "E0122",
                "invalid value",
                k.span,
                "`at` has no meaning here",
            ));
            return None;
        }
        let ast::ExprKind::Path(segs) = &v.expr.kind else {
            self.report(Diagnostic::error(
                "E0122",
                "invalid value",
                v.expr.span,
                format!("expected {expected}"),
            ));
            return None;
        };
        segs.first()
    }

    /// `a220_300 with mlg.strut = L2(c1, b1), nlg.strut = ...`
    fn aircraft_ref(&mut self, v: &ast::Value, scope: &Scope<'_>) -> Option<AircraftRef> {
        let ident = self.subject_name(v, "an aircraft name")?;
        let id = self.item_ref(ident, scope.module)?;
        let ItemDef::Aircraft(def) = &self.model.item(id).def else {
            return None;
        };
        let gears = def.gears.clone();
        let overrides = self.overrides(v, &ident.name, &gears, scope)?;
        Some(AircraftRef {
            aircraft: id,
            overrides,
            span: v.span,
        })
    }

    /// What the study simulates: `aircraft` and `case` (or `cases`), or
    /// `rig` (a drop test) alone.
    fn subject(&mut self, f: &mut Fields<'_>, scope: &Scope<'_>) -> Option<Subject> {
        let Some(rig) = f.take(self, "rig") else {
            let aircraft = f
                .require(self, "aircraft", "a220_300")
                .and_then(|x| self.aircraft_ref(&x.value, scope));
            let (cases, aggregate) = self.study_cases(f, scope.module)?;
            return Some(Subject::Landing {
                aircraft: aircraft?,
                cases,
                aggregate,
            });
        };
        let mut ok = true;
        for key in ["aircraft", "case", "cases", "aggregate"] {
            if let Some(x) = f.take(self, key) {
                self.report(
                    Diagnostic::error(
                        "E0122",
                        "invalid value",
                        x.key.span,
                        format!("a drop-test study has no `{key}`"),
                    )
                    .with_secondary(rig.key.span, "the study drops this rig")
                    .with_note(
                        "a study simulates either an aircraft in a landing case or a drop-test rig",
                    )
                    .with_hint(format!(
                        "remove `{key}`, or make a separate study for the landing"
                    )),
                );
                ok = false;
            }
        }
        let r = self.rig_ref(&rig.value, scope);
        ok.then_some(Subject::Drop(r?))
    }

    /// `rig = mlg_rig with mlg.strut = …`.
    fn rig_ref(&mut self, v: &ast::Value, scope: &Scope<'_>) -> Option<RigRef> {
        let ident = self.subject_name(v, "the name of a drop test")?;
        let rig: DropTestId = self.item_ref(ident, scope.module)?;
        let gears = [self.model.get(rig).gear];
        let overrides = self.overrides(v, &ident.name, &gears, scope)?;
        Some(RigRef {
            rig,
            overrides,
            span: v.span,
        })
    }

    /// A drop-test study's fields that only an airframe gives meaning to.
    fn airframe_fields_in_drop(&mut self, f: &mut Fields<'_>) {
        for key in ["flexibility", "cutoff", "static_stroke"] {
            if let Some(x) = f.take(self, key) {
                self.report(
                    Diagnostic::error(
                        "E0122",
                        "invalid value",
                        x.key.span,
                        format!("`{key}` has no meaning in a drop-test study"),
                    )
                    .with_note("the rig's carriage is a rigid mass that moves only vertically; the gear's strut, masses and tyres are the model")
                    .with_hint(format!("remove `{key}`")),
                );
            }
        }
    }

    /// `with gear.strut = …` clauses of a study's aircraft or rig
    /// `owner`, whose gears are `gears`.
    fn overrides(
        &mut self,
        v: &ast::Value,
        owner: &str,
        gears: &[GearId],
        scope: &Scope<'_>,
    ) -> Option<Vec<GearOverride>> {
        let mut overrides: Vec<GearOverride> = Vec::new();
        let mut ok = true;
        for o in &v.with {
            let names: Vec<&str> = gears
                .iter()
                .map(|g| self.model.item(*g).name.as_str())
                .collect();
            let gear = o.path.first().and_then(|g| {
                gears
                    .iter()
                    .copied()
                    .find(|id| self.model.item(*id).name == g.name)
            });
            let Some(gear) = gear else {
                let g = o.path.first().map(|g| g.name.as_str()).unwrap_or("");
                let mut d = Diagnostic::error(
                    "E0123",
                    "invalid override",
                    o.path.first().map(|g| g.span).unwrap_or(o.span),
                    format!("`{owner}` has no gear `{g}`"),
                );
                d = match did_you_mean(g, names.iter().copied()) {
                    Some(s) => d.with_hint(format!("did you mean `{s}`?")),
                    None => d.with_note(format!("its gears are: {}", names.join(", "))),
                };
                self.report(d);
                ok = false;
                continue;
            };
            match o.path.get(1).map(|f| f.name.as_str()) {
                Some("strut") if o.path.len() == 2 => {}
                _ => {
                    let at = o.path.get(1).map(|f| f.span).unwrap_or(o.span);
                    self.report(
                        Diagnostic::error(
                            "E0123",
                            "invalid override",
                            at,
                            "only a gear's `strut` can be overridden",
                        )
                        .with_hint(format!(
                            "write `with {}.strut = ...`",
                            self.model.item(gear).name
                        )),
                    );
                    ok = false;
                    continue;
                }
            }
            if let Some(prev) = overrides.iter().find(|x| x.gear == gear) {
                self.report(
                    Diagnostic::error(
                        "E0123",
                        "invalid override",
                        o.span,
                        "this strut is overridden twice",
                    )
                    .with_secondary(prev.span, "first overridden here"),
                );
                ok = false;
                continue;
            }
            match self.net(&o.value, scope) {
                Some(strut) => overrides.push(GearOverride {
                    gear,
                    strut,
                    span: o.span,
                }),
                None => ok = false,
            }
        }
        ok.then_some(overrides)
    }

    fn method(&mut self, v: &ast::Value, module: ModuleId) -> Option<Method> {
        self.no_clauses(v)?;
        self.method_expr(&v.expr, module)
    }

    fn method_expr(&mut self, e: &ast::Expr, module: ModuleId) -> Option<Method> {
        const NAMES: [&str; 6] = [
            "simulate",
            "grid",
            "nelder_mead",
            "pattern_search",
            "multistart",
            "least_squares",
        ];
        let (name, args): (&ast::Ident, &[ast::Arg]) = match &e.kind {
            ast::ExprKind::Path(segs) if segs.len() == 1 => (&segs[0], &[]),
            ast::ExprKind::Call(c, args) => (c, args.as_slice()),
            _ => {
                self.report(Diagnostic::error(
                    "E0122",
                    "invalid value",
                    e.span,
                    "expected a method such as `pattern_search`",
                ));
                return None;
            }
        };
        let scope = Scope {
            module,
            ctx: Ctx::Const,
        };
        let num = |c: &mut Self, a: &ast::Arg| -> Option<f64> {
            let x = c.expr(&a.value.expr, &scope)?;
            c.expect_dim(&x, Dim::ONE, "a method option", name.span)?;
            c.constant(&x)
        };
        match name.name.as_str() {
            "grid" if args.len() == 1 && args[0].name.is_none() => {
                let inner = self.method_expr(&args[0].value.expr, module)?;
                if !matches!(inner, Method::NelderMead(_) | Method::PatternSearch(_)) {
                    self.report(Diagnostic::error(
                        "E0122",
                        "invalid value",
                        args[0].value.span,
                        "the refining method must be nelder_mead or pattern_search",
                    ));
                    return None;
                }
                Some(Method::GridRefine(Box::new(inner)))
            }
            "simulate" | "grid" if args.is_empty() => Some(if name.name == "grid" {
                Method::Grid
            } else {
                Method::Simulate
            }),
            "simulate" | "grid" => {
                self.report(
                    Diagnostic::error(
                        "E0110",
                        "wrong number of arguments",
                        e.span,
                        format!("invalid arguments for `{}`", name.name),
                    )
                    .with_hint("`simulate` takes none; `grid` takes at most a refining method: `grid(pattern_search)`"),
                );
                None
            }
            "nelder_mead" | "pattern_search" | "least_squares" => {
                let mut o = if name.name == "least_squares" {
                    SearchOptions::least_squares()
                } else {
                    SearchOptions::default()
                };
                for a in args {
                    let key = a.name.as_ref().map(|n| n.name.as_str()).unwrap_or("");
                    let v = num(self, a)?;
                    match key {
                        "tol_x" if v > 0.0 => o.tol_x = v,
                        "tol_fun" if v > 0.0 => o.tol_fun = v,
                        "max_iterations" if v >= 1.0 && v.fract() == 0.0 => {
                            o.max_iterations = Some(v as usize)
                        }
                        "poll_batch"
                            if name.name == "pattern_search" && v >= 1.0 && v.fract() == 0.0 =>
                        {
                            o.poll_batch = Some(v as usize)
                        }
                        _ => {
                            let mut note = String::from(
                                "options: tol_x = positive, tol_fun = positive, max_iterations = whole number",
                            );
                            if name.name == "pattern_search" {
                                note.push_str(", poll_batch = whole number");
                            }
                            let mut d = Diagnostic::error(
                                "E0111",
                                "unknown argument",
                                a.value.span,
                                format!("invalid option for `{}`", name.name),
                            )
                            .with_note(note);
                            if key == "poll_batch" && name.name == "nelder_mead" {
                                d = d.with_hint("`poll_batch` is an option of `pattern_search`: Nelder–Mead has no poll set and tries one point at a time");
                            }
                            self.report(d);
                            return None;
                        }
                    }
                }
                Some(match name.name.as_str() {
                    "nelder_mead" => Method::NelderMead(o),
                    "least_squares" => Method::LeastSquares(o),
                    _ => Method::PatternSearch(o),
                })
            }
            "multistart" => {
                let Some(first) = args.first().filter(|a| a.name.is_none()) else {
                    self.report(
                        Diagnostic::error(
                            "E0110",
                            "wrong number of arguments",
                            e.span,
                            "multistart needs the local method first",
                        )
                        .with_hint("write `multistart(pattern_search, starts = 32, seed = 1)`"),
                    );
                    return None;
                };
                let inner = self.method_expr(&first.value.expr, module)?;
                if !matches!(inner, Method::NelderMead(_) | Method::PatternSearch(_)) {
                    self.report(Diagnostic::error(
                        "E0122",
                        "invalid value",
                        first.value.span,
                        "the local method must be nelder_mead or pattern_search",
                    ));
                    return None;
                }
                let mut starts = 16;
                let mut seed = 0;
                for a in &args[1..] {
                    let key = a.name.as_ref().map(|n| n.name.as_str()).unwrap_or("");
                    let v = num(self, a)?;
                    match key {
                        "starts" if v >= 1.0 && v.fract() == 0.0 && v <= 1e6 => starts = v as usize,
                        "seed" if v >= 0.0 && v.fract() == 0.0 && v < 9.0e15 => seed = v as u64,
                        _ => {
                            self.report(
                                Diagnostic::error(
                                    "E0111",
                                    "unknown argument",
                                    a.value.span,
                                    "invalid option for `multistart`",
                                )
                                .with_note(
                                    "options: starts = whole number >= 1, seed = whole number >= 0",
                                ),
                            );
                            return None;
                        }
                    }
                }
                Some(Method::MultiStart {
                    inner: Box::new(inner),
                    starts,
                    seed,
                })
            }
            other => {
                let mut d = Diagnostic::error(
                    "E0101",
                    "unknown name",
                    name.span,
                    format!("no method named `{other}`"),
                );
                d = match did_you_mean(other, NAMES) {
                    Some(s) => d.with_hint(format!("did you mean `{s}`?")),
                    None => d.with_note(format!("methods: {}", NAMES.join(", "))),
                };
                self.report(d);
                None
            }
        }
    }

    /// `least_squares` exactly when the study has `record`s.
    fn fit_method(&mut self, method: &Method, records: bool, at: Span) -> Option<()> {
        let is_lsq = matches!(method, Method::LeastSquares(_));
        if is_lsq == records {
            return Some(());
        }
        let (label, hint) = if records {
            (
                "a study with records is a calibration: its method is `least_squares`",
                "remove `method`, or write `method = least_squares;`",
            )
        } else {
            (
                "`least_squares` fits measured records, and this study has none",
                "add a `record NAME { file = \"…\"; channels = [...]; }` block, or choose another method",
            )
        };
        self.report(Diagnostic::error("E0122", "invalid value", at, label).with_hint(hint));
        None
    }

    fn method_fits(
        &mut self,
        method: &Method,
        vars: &[DesignVar],
        at: crate::source::Span,
        name: crate::source::Span,
    ) -> Option<()> {
        match method {
            Method::Simulate if !vars.is_empty() => {
                self.report(
                    Diagnostic::error(
                        "E0122",
                        "invalid value",
                        at,
                        "a single simulation cannot vary parameters",
                    )
                    .with_secondary(vars[0].span, "varied here")
                    .with_hint("use `method = grid` for a sweep or an optimiser"),
                );
                None
            }
            Method::Grid | Method::GridRefine(_) => {
                match vars.iter().find(|v| v.points.is_none()) {
                    Some(v) => {
                        self.report(
                            Diagnostic::error(
                                "E0121",
                                "missing field",
                                v.span,
                                format!("`{}` has no grid size", v.name),
                            )
                            .with_hint("add `points 25` to the `vary` statement"),
                        );
                        None
                    }
                    None if vars.is_empty() => {
                        self.report(Diagnostic::error(
                            "E0121",
                            "missing field",
                            name,
                            "a grid needs `vary` statements",
                        ));
                        None
                    }
                    None => Some(()),
                }
            }
            Method::NelderMead(_) | Method::PatternSearch(_) | Method::MultiStart { .. }
                if vars.is_empty() =>
            {
                self.report(Diagnostic::error(
                    "E0121",
                    "missing field",
                    name,
                    "an optimisation needs `vary` statements",
                ));
                None
            }
            _ => Some(()),
        }
    }

    fn flexibility(&mut self, v: &ast::Value) -> Option<Flexibility> {
        self.no_clauses(v)?;
        let text = match &v.expr.kind {
            ast::ExprKind::Str(s) => s.clone(),
            ast::ExprKind::Path(segs) if segs.len() == 1 => segs[0].name.clone(),
            _ => String::new(),
        };
        Some(match Flexibility::parse(&text) {
            Some(f) => f,
            None => {
                self.report(
                    Diagnostic::error(
                        "E0122",
                        "invalid value",
                        v.span,
                        "unknown flexibility level",
                    )
                    .with_note("levels: rigid, wings, wings_and_fuselage, full"),
                );
                return None;
            }
        })
    }
}

/// Whether any expression of a network satisfies `pred`.
fn net_uses(net: &Net, pred: &dyn Fn(&ExprKind) -> bool) -> bool {
    match &net.kind {
        NetKind::Spring(e)
        | NetKind::Damper(e)
        | NetKind::Inerter(e)
        | NetKind::Orifice(e)
        | NetKind::Loss(_, e) => e.uses(pred),
        NetKind::GasSpring { f0, gamma, stroke } => {
            f0.uses(pred) || gamma.uses(pred) || stroke.uses(pred)
        }
        NetKind::Lever { ratio, inner } => ratio.uses(pred) || net_uses(inner, pred),
        NetKind::Series(v) | NetKind::Parallel(v) => v.iter().any(|n| net_uses(n, pred)),
        NetKind::Instance { args, .. } => args.iter().any(|e| e.uses(pred)),
        NetKind::Netlist(nl) => nl.edges.iter().any(|e| match &e.kind {
            EdgeKind::Element(n, _, _) => net_uses(n, pred),
            EdgeKind::Lever { ratio, .. } => ratio.uses(pred),
        }),
    }
}
