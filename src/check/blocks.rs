//! Tyres, roads, gears, aircraft and landing cases: block schemas.

use std::path::PathBuf;

use super::fields::Fields;
use super::{Checker, Ctx, Scope};
use crate::adams;
use crate::ast;
use crate::diag::{Diagnostic, Sink};
use crate::model::*;
use crate::source::{FileId, Span};
use crate::units::Dim;

impl Checker<'_> {
    /// Reads a property file named by a string literal, relative to the item's file.
    pub(super) fn property_file(
        &mut self,
        id: ItemId,
        lit: &ast::StringLit,
    ) -> Option<(FileId, PathBuf)> {
        let loaded = self.loaded_of(id);
        let path = loaded.dir.join(&lit.value);
        let roots = loaded.allowed_roots.clone();
        let stdlib = crate::resolve::stdlib_dir();
        if let Err(d) =
            crate::resolve::check_inside(&path, &roots, stdlib.as_deref(), lit.span, "E0500")
        {
            self.report(*d);
            return None;
        }
        let canon = path.canonicalize().unwrap_or(path.clone());
        if let Some(f) = self.sources.find_path(&canon) {
            return Some((f, canon));
        }
        match std::fs::read_to_string(&canon) {
            Ok(text) => {
                let name = crate::resolve::display_name(&canon);
                Some((self.sources.add(name, Some(canon.clone()), text), canon))
            }
            Err(e) => {
                self.report(
                    Diagnostic::error(
                        "E0500",
                        "cannot read file",
                        lit.span,
                        format!("cannot read `{}`", lit.value),
                    )
                    .with_note(e.to_string()),
                );
                None
            }
        }
    }

    fn read_with<T>(
        &mut self,
        file: FileId,
        read: fn(FileId, &str, &mut Sink) -> Option<T>,
    ) -> Option<T> {
        let text = self.sources.file(file).text.clone();
        read(file, &text, self.sink)
    }

    /// Checks a tyre item.
    pub fn tyre(&mut self, id: ItemId, p: &ast::PropItem) -> Option<TyreDef> {
        let module = self.model.item(id).module;
        match &p.body {
            ast::PropBody::File(lit) => {
                let (file, path) = self.property_file(id, lit)?;
                let mut data = self.read_with(file, adams::read_tyre)?;
                if data.name.is_empty() {
                    data.name = lit.value.clone();
                }
                Some(TyreDef {
                    data,
                    file: Some(path),
                })
            }
            ast::PropBody::Block(b) => {
                let mut f = Fields::new(b, format!("tyre `{}`", p.name.name), p.name.span);
                let base = match f.take(self, "from") {
                    Some(field) => {
                        let s = self.string_value(&field.value, "`from`")?;
                        let lit = ast::StringLit {
                            value: s,
                            span: field.value.span,
                        };
                        let (file, path) = self.property_file(id, &lit)?;
                        Some((self.read_with(file, adams::read_tyre)?, path))
                    }
                    None => None,
                };
                let (mut t, file) = match base {
                    Some((t, path)) => (t, Some(path)),
                    None => (empty_tyre(&p.name.name), None),
                };
                let inline = file.is_none();
                let mut ok = true;
                let mut num = |c: &mut Self,
                               f: &mut Fields<'_>,
                               key: &'static str,
                               dim: Dim,
                               slot: &mut f64,
                               example: &str| {
                    let field = if inline {
                        f.require(c, key, example)
                    } else {
                        f.take(c, key)
                    };
                    if let Some(field) = field {
                        match c.bounded(&field.value, dim, &format!("`{key}`"), module, 0.0, None) {
                            Some(v) => *slot = v,
                            None => ok = false,
                        }
                    } else if inline {
                        ok = false;
                    }
                };
                num(
                    self,
                    &mut f,
                    "unloaded_radius",
                    Dim::LENGTH,
                    &mut t.unloaded_radius_m,
                    "0.5334 m",
                );
                num(
                    self,
                    &mut f,
                    "width",
                    Dim::LENGTH,
                    &mut t.width_m,
                    "0.381 m",
                );
                num(
                    self,
                    &mut f,
                    "vertical_damping",
                    Dim::DAMPING,
                    &mut t.vertical_damping_n_s_per_m,
                    "1557 N*s/m",
                );
                num(self, &mut f, "cslip", Dim::FORCE, &mut t.cslip_n, "77755 N");
                num(self, &mut f, "umax", Dim::ONE, &mut t.umax, "0.8");
                num(self, &mut f, "umin", Dim::ONE, &mut t.umin, "0.2");
                let mut opt = |c: &mut Self,
                               f: &mut Fields<'_>,
                               key: &'static str,
                               dim: Dim,
                               slot: &mut f64| {
                    if let Some(field) = f.take(c, key) {
                        match c.bounded(&field.value, dim, &format!("`{key}`"), module, 0.0, None) {
                            Some(v) => *slot = v,
                            None => ok = false,
                        }
                    }
                };
                opt(self, &mut f, "aspect_ratio", Dim::ONE, &mut t.aspect_ratio);
                opt(
                    self,
                    &mut f,
                    "relaxation_length",
                    Dim::LENGTH,
                    &mut t.relaxation_length_m,
                );
                opt(
                    self,
                    &mut f,
                    "rolling_resistance",
                    Dim::ONE,
                    &mut t.rolling_resistance,
                );
                opt(self, &mut f, "calpha", Dim::FORCE, &mut t.calpha_n_per_rad);
                opt(
                    self,
                    &mut f,
                    "rr_defl_factor",
                    Dim::ONE,
                    &mut t.rr_defl_factor,
                );
                if let Some(field) = f.take(self, "bottoming_radius") {
                    t.bottoming_radius_m = self.bounded(
                        &field.value,
                        Dim::LENGTH,
                        "`bottoming_radius`",
                        module,
                        0.0,
                        None,
                    );
                    ok &= t.bottoming_radius_m.is_some();
                }
                let curve = if inline {
                    f.require(self, "curve", "[(0 in, 0 lbf), (1 in, 8000 lbf)]")
                } else {
                    f.take(self, "curve")
                };
                if let Some(field) = curve {
                    match self.curve(&field.value, module) {
                        Some(c) => t.air_curve = c,
                        None => ok = false,
                    }
                } else if inline {
                    ok = false;
                }
                f.finish(self);
                if t.umin > t.umax {
                    self.report(
                        Diagnostic::error(
                            "E0203",
                            "value out of range",
                            field_span(b, "umin").unwrap_or(p.name.span),
                            "`umin` exceeds `umax`",
                        )
                        .with_secondary(field_span(b, "umax").unwrap_or(p.name.span), "`umax` is given here")
                        .with_note(format!("umin = {}, umax = {}: friction falls from umax at no slip to umin at full slip", t.umin, t.umax)),
                    );
                    ok = false;
                }
                ok.then_some(TyreDef { data: t, file })
            }
        }
    }

    /// `[(pen, force), ...]` with increasing penetration.
    fn curve(&mut self, v: &ast::Value, module: ModuleId) -> Option<Vec<(f64, f64)>> {
        let ast::ExprKind::List(items) = &v.expr.kind else {
            self.report(Diagnostic::error(
                "E0122",
                "invalid value",
                v.span,
                "`curve` must be a list of (penetration, force) pairs",
            ));
            return None;
        };
        let mut out: Vec<(f64, f64)> = Vec::new();
        for it in items {
            self.no_clauses(it)?;
            let parts = match &it.expr.kind {
                ast::ExprKind::Tuple(p) if p.len() == 2 => p,
                _ => {
                    self.report(Diagnostic::error(
                        "E0122",
                        "invalid value",
                        it.span,
                        "a curve point is (penetration, force)",
                    ));
                    return None;
                }
            };
            let scope = Scope {
                module,
                ctx: Ctx::Const,
            };
            let value = |c: &mut Self, e: &ast::Expr, dim: Dim, what: &str| {
                let x = c.expr(e, &scope)?;
                c.expect_dim(&x, dim, what, Span::DETACHED)?;
                c.constant(&x)
            };
            let pen = value(self, &parts[0], Dim::LENGTH, "a curve penetration");
            let force = value(self, &parts[1], Dim::FORCE, "a curve force");
            let (pen, force) = (pen?, force?);
            if let Some(&(last, _)) = out.last() {
                if pen <= last {
                    self.report(
                        Diagnostic::error(
                            "E0203",
                            "value out of range",
                            it.span,
                            "penetrations must increase along the curve",
                        )
                        .with_note(format!("{pen} m follows {last} m")),
                    );
                    return None;
                }
            }
            out.push((pen, force));
        }
        if out.len() < 2 {
            self.report(Diagnostic::error(
                "E0122",
                "invalid value",
                v.span,
                "`curve` needs at least two points",
            ));
            return None;
        }
        Some(out)
    }

    /// Checks a road item.
    pub fn road(&mut self, id: ItemId, p: &ast::PropItem) -> Option<RoadDef> {
        let module = self.model.item(id).module;
        match &p.body {
            ast::PropBody::File(lit) => {
                let (file, path) = self.property_file(id, lit)?;
                let data = self.read_with(file, adams::read_road)?;
                Some(RoadDef::File { data, path })
            }
            ast::PropBody::Block(b) => {
                let mut f = Fields::new(b, format!("road `{}`", p.name.name), p.name.span);
                let mu = f
                    .require(self, "mu", "1.0")
                    .and_then(|x| self.bounded(&x.value, Dim::ONE, "`mu`", module, 0.0, None));
                let z = match f.take(self, "height") {
                    Some(x) => self.quantity_value(&x.value, Dim::LENGTH, "`height`", module),
                    None => Some(0.0),
                };
                f.finish(self);
                Some(RoadDef::Flat { z_m: z?, mu: mu? })
            }
        }
    }

    /// Checks a gear item.
    pub fn gear(&mut self, b: &ast::BlockItem, module: ModuleId) -> Option<GearDef> {
        let mut f = Fields::new(&b.body, format!("gear `{}`", b.name.name), b.name.span);
        let attach = f
            .require(self, "attach", "(18.74 m, 3.36 m)")
            .and_then(|x| self.point(&x.value, "`attach`", module, true));
        let mirror = match f.take(self, "mirror") {
            Some(x) => self.bool_value(&x.value, "`mirror`"),
            None => Some(false),
        };
        let role = match f.take(self, "role") {
            Some(x) => self.gear_role(&x.value).map(Some),
            None => Some(None),
        };
        let stroke = f.require(self, "stroke", "0.5 m").and_then(|x| {
            self.bounded(
                &x.value,
                Dim::LENGTH,
                "`stroke`",
                module,
                f64::MIN_POSITIVE,
                None,
            )
        });
        let stiff = f
            .require(self, "attachment_stiffness", "1e5 N*m/deg")
            .and_then(|x| {
                self.bounded(
                    &x.value,
                    Dim::ROTATIONAL_STIFFNESS,
                    "`attachment_stiffness`",
                    module,
                    0.0,
                    None,
                )
            });
        let wheel_inertia = f
            .require(self, "wheel_inertia", "14.72 kg*m^2")
            .and_then(|x| {
                self.bounded(&x.value, Dim::INERTIA, "`wheel_inertia`", module, 0.0, None)
            });
        let wheel_mass = f
            .require(self, "wheel_mass", "126.9 kg")
            .and_then(|x| self.bounded(&x.value, Dim::MASS, "`wheel_mass`", module, 0.0, None));
        let masses = self.triple_block(
            &mut f,
            "masses",
            ["body", "piston", "axle"],
            Dim::MASS,
            module,
            true,
        );
        let lengths = self.triple_block(
            &mut f,
            "lengths",
            ["body", "piston", "axle"],
            Dim::LENGTH,
            module,
            false,
        );
        let bearings = self.bearings_block(&mut f, stroke, module);
        let tyres = f
            .require(self, "tyres", "[mlg at y = 3.81 m, mlg at y = 2.92 m]")
            .and_then(|x| self.tyre_list(&x.value, module));
        let strut_field = f.require(self, "strut", "oleo(F0 = 10805 N, C0 = 25294 N*s^2/m^2)");
        let strut = strut_field.and_then(|x| {
            self.no_clauses(&x.value)?;
            let scope = Scope {
                module,
                ctx: Ctx::Const,
            };
            self.net(&x.value.expr, &scope)
        });
        f.finish(self);
        let masses = masses??;
        Some(GearDef {
            attach_m: attach?,
            mirror: mirror?,
            role: role?,
            stroke_m: stroke?,
            attachment_stiffness: stiff?,
            masses: GearMasses {
                body_kg: masses[0],
                piston_kg: masses[1],
                axle_kg: masses[2],
            },
            lengths: lengths?.map(|l| GearLengths {
                body_m: l[0],
                piston_m: l[1],
                axle_m: l[2],
            }),
            bearings: bearings?,
            tyres: tyres?,
            wheel_inertia_kg_m2: wheel_inertia?,
            wheel_mass_kg: wheel_mass?,
            strut: strut?,
            strut_span: strut_field.map(|x| x.value.span).unwrap_or(b.name.span),
        })
    }

    /// A sub-block with three named quantities. Outer `None`: error; inner `None`: absent.
    /// `bearings { lower = 0.6 m; upper = 0.95 m; }`: the strut's bearings
    /// above the axle at full extension, the lower (the cylinder's) beyond
    /// the stroke so that the axle never reaches it, the upper (the
    /// piston's) above the lower (E0203).
    fn bearings_block(
        &mut self,
        f: &mut Fields<'_>,
        stroke: Option<f64>,
        module: ModuleId,
    ) -> Option<Option<Bearings>> {
        let blocks = f.blocks("bearings");
        let Some(first) = blocks.first() else {
            return Some(None);
        };
        for extra in blocks.iter().skip(1) {
            self.report(super::error::duplicate(
                "bearings",
                extra.kind.span,
                first.kind.span,
            ));
        }
        let mut inner = Fields::new(&first.body, "`bearings`".into(), first.kind.span);
        let mut get = |c: &mut Self, key: &'static str, ex: &str| {
            let x = inner.require(c, key, ex)?;
            let v = c.bounded(
                &x.value,
                Dim::LENGTH,
                &format!("`{key}`"),
                module,
                f64::MIN_POSITIVE,
                None,
            )?;
            Some((v, x.value.span))
        };
        let lower = get(self, "lower", "0.6 m");
        let upper = get(self, "upper", "0.95 m");
        inner.finish(self);
        let ((lower_m, lspan), (upper_m, uspan)) = (lower?, upper?);
        let range = |c: &mut Self, span: Span, msg: String, note: &str, hint: &str| {
            c.report(
                Diagnostic::error("E0203", "value out of range", span, msg)
                    .with_note(note.to_string())
                    .with_hint(hint.to_string()),
            );
        };
        if let Some(st) = stroke.filter(|st| lower_m <= *st) {
            range(
                self,
                lspan,
                format!("the lower bearing is {lower_m} m above the axle, within the stroke of {st} m"),
                "`lower` is the cylinder's bearing above the axle at full extension; the axle rises by the stroke towards it",
                "the lower bearing must lie more than the stroke above the axle",
            );
            return None;
        }
        if upper_m <= lower_m {
            range(
                self,
                uspan,
                format!("the upper bearing ({upper_m} m) is not above the lower one ({lower_m} m)"),
                "`upper` is the piston's bearing above the axle; the bearings are `upper − lower` apart at full extension",
                "give `upper` greater than `lower`",
            );
            return None;
        }
        Some(Some(Bearings { lower_m, upper_m }))
    }

    fn triple_block(
        &mut self,
        f: &mut Fields<'_>,
        kind: &'static str,
        keys: [&'static str; 3],
        dim: Dim,
        module: ModuleId,
        required: bool,
    ) -> Option<Option<[f64; 3]>> {
        let blocks = f.blocks(kind);
        let Some(first) = blocks.first() else {
            if required {
                self.report(
                    Diagnostic::error(
                        "E0121",
                        "missing field",
                        f.name_span,
                        format!("{} has no `{kind}` block", f.what),
                    )
                    .with_hint(format!(
                        "add `{kind} {{ {} = ...; {} = ...; {} = ...; }}`",
                        keys[0], keys[1], keys[2]
                    )),
                );
                return None;
            }
            return Some(None);
        };
        for extra in blocks.iter().skip(1) {
            self.report(super::error::duplicate(
                kind,
                extra.kind.span,
                first.kind.span,
            ));
        }
        let mut inner = Fields::new(&first.body, format!("`{kind}`"), first.kind.span);
        let mut out = [0.0; 3];
        let mut ok = true;
        for (i, k) in keys.iter().enumerate() {
            match inner
                .require(self, k, "...")
                .and_then(|x| self.bounded(&x.value, dim, &format!("`{k}`"), module, 0.0, None))
            {
                Some(v) => out[i] = v,
                None => ok = false,
            }
        }
        inner.finish(self);
        ok.then_some(Some(out))
    }

    /// `[tyre at y = 3.81 m, ...]`.
    fn tyre_list(&mut self, v: &ast::Value, module: ModuleId) -> Option<Vec<TyrePlacement>> {
        self.no_clauses(v)?;
        let ast::ExprKind::List(items) = &v.expr.kind else {
            self.report(Diagnostic::error(
                "E0122",
                "invalid value",
                v.span,
                "`tyres` must be a list such as [mlg at y = 3.81 m]",
            ));
            return None;
        };
        let mut out = Vec::new();
        let mut ok = true;
        for it in items {
            let Some((key, at)) = &it.at else {
                self.report(
                    Diagnostic::error(
                        "E0122",
                        "invalid value",
                        it.span,
                        "each tyre needs a lateral position",
                    )
                    .with_hint("write `tyre_name at y = 3.81 m`"),
                );
                ok = false;
                continue;
            };
            if key.name != "y" {
                self.report(Diagnostic::error(
                    "E0120",
                    "unknown field",
                    key.span,
                    format!("tyres are placed `at y = ...`, not `at {} = ...`", key.name),
                ));
                ok = false;
                continue;
            }
            let ast::ExprKind::Path(segs) = &it.expr.kind else {
                self.report(Diagnostic::error(
                    "E0122",
                    "invalid value",
                    it.expr.span,
                    "expected a tyre name",
                ));
                ok = false;
                continue;
            };
            let Some(tyre) = segs.first().and_then(|s| self.item_ref(s, module)) else {
                ok = false;
                continue;
            };
            let scope = Scope {
                module,
                ctx: Ctx::Const,
            };
            let y = self.expr(at, &scope).and_then(|e| {
                self.expect_dim(&e, Dim::LENGTH, "a tyre position", Span::DETACHED)?;
                self.constant(&e)
            });
            match y {
                Some(y_m) => out.push(TyrePlacement {
                    tyre,
                    y_m,
                    span: it.span,
                }),
                None => ok = false,
            }
        }
        if out.is_empty() && ok {
            self.report(Diagnostic::error(
                "E0122",
                "invalid value",
                v.span,
                "a gear needs at least one tyre",
            ));
            return None;
        }
        ok.then_some(out)
    }

    /// Checks an aircraft item.
    pub fn aircraft(&mut self, b: &ast::BlockItem, module: ModuleId) -> Option<AircraftDef> {
        let mut f = Fields::new(&b.body, format!("aircraft `{}`", b.name.name), b.name.span);
        let airframe = f
            .require(self, "airframe", "a220_300_airframe")
            .and_then(|x| {
                let w = self.word(&x.value, "`airframe`")?;
                self.item_ref(w, module)
            });
        let gears_field = f.require(self, "gears", "[nlg, mlg]");
        let gears = gears_field.and_then(|x| {
            self.no_clauses(&x.value)?;
            let ast::ExprKind::List(items) = &x.value.expr.kind else {
                self.report(Diagnostic::error(
                    "E0122",
                    "invalid value",
                    x.value.span,
                    "`gears` must be a list of gear names",
                ));
                return None;
            };
            let mut out = Vec::new();
            for it in items {
                let w = self.word(it, "a gear")?;
                out.push(self.item_ref(w, module)?);
            }
            Some(out)
        });
        let road = match f.take(self, "road") {
            Some(x) => {
                let w = self.word(&x.value, "`road`");
                w.and_then(|w| self.item_ref(w, module)).map(Some)
            }
            None => Some(None),
        };
        f.finish(self);
        let gears = gears?;
        let roles = self.gear_roles(&gears, gears_field.map_or(b.name.span, |x| x.value.span));
        Some(AircraftDef {
            airframe: airframe?,
            gears,
            roles: roles?,
            road: road?,
        })
    }

    /// `role = main | nose | tail;` (E0730 for any other value).
    fn gear_role(&mut self, v: &ast::Value) -> Option<GearRole> {
        self.no_clauses(v)?;
        let word = match &v.expr.kind {
            ast::ExprKind::Path(segs) if segs.len() == 1 => Some(segs[0].name.as_str()),
            _ => None,
        };
        if let Some(role) = word.and_then(GearRole::by_name) {
            return Some(role);
        }
        let names = GearRole::ALL.map(|(_, n)| n);
        let mut d = Diagnostic::error("E0730", "unknown gear role", v.span, "not a gear role")
            .with_note(format!("roles: {}", names.join(", ")));
        let quoted = match &v.expr.kind {
            ast::ExprKind::Str(s) => GearRole::by_name(s).map(|r| r.name()),
            _ => None,
        };
        let close = word.and_then(|w| crate::diag::did_you_mean(w, names));
        d = match (quoted, close) {
            (Some(r), _) => d.with_hint(format!("write the role without quotes: `role = {r};`")),
            (None, Some(r)) => d.with_hint(format!("did you mean `{r}`?")),
            (None, None) => d.with_hint("write `role = main;`, `role = nose;` or `role = tail;`"),
        };
        self.report(d);
        None
    }

    /// The role of each gear of an aircraft (stated, or by the default rule
    /// among these gears); E0731 at `at` when none is `main`. `None` when a
    /// gear has errors of its own (already reported).
    fn gear_roles(&mut self, gears: &[GearId], at: Span) -> Option<Vec<GearRole>> {
        let mut roles = Vec::with_capacity(gears.len());
        for &g in gears {
            let ItemDef::Gear(gd) = &self.model.item(g).def else {
                return None;
            };
            roles.push(GearRole::resolve(
                gd.role,
                gd.mirror,
                gd.attach_m[1],
                gears.len(),
            ));
        }
        if !roles.is_empty() && !roles.contains(&GearRole::Main) {
            let names: Vec<String> = gears
                .iter()
                .zip(&roles)
                .map(|(g, r)| format!("`{}` is {r}", self.model.item(*g).name))
                .collect();
            self.report(
                Diagnostic::error(
                    "E0731",
                    "aircraft has no main gear",
                    at,
                    "no gear here is a main gear",
                )
                .with_note(names.join(", "))
                .with_note("a landing's peak force, stroke efficiency and cost sum the main gears")
                .with_hint(
                    "state `role = main;` in the block of the gear that carries the landing",
                ),
            );
            return None;
        }
        Some(roles)
    }

    /// Checks a landing case.
    pub fn landing(&mut self, b: &ast::BlockItem, module: ModuleId) -> Option<LandingDef> {
        let mut f = Fields::new(
            &b.body,
            format!("landing case `{}`", b.name.name),
            b.name.span,
        );
        let req =
            |c: &mut Self, f: &mut Fields<'_>, key: &'static str, dim: Dim, ex: &str, min: f64| {
                f.require(c, key, ex)
                    .and_then(|x| c.bounded(&x.value, dim, &format!("`{key}`"), module, min, None))
            };
        let mass = req(
            self,
            &mut f,
            "mass",
            Dim::MASS,
            "58740 kg",
            f64::MIN_POSITIVE,
        );
        let forward = req(self, &mut f, "forward", Dim::VELOCITY, "70 m/s", 0.0);
        let sink = req(self, &mut f, "sink", Dim::VELOCITY, "3.05 m/s", 0.0);
        let opt =
            |c: &mut Self, f: &mut Fields<'_>, key: &'static str, dim: Dim| match f.take(c, key) {
                Some(x) => c.quantity_value(&x.value, dim, &format!("`{key}`"), module),
                None => Some(0.0),
            };
        for key in ["pitch", "roll", "yaw"] {
            let field = b.body.entries.iter().find_map(|e| match &e.kind {
                ast::EntryKind::Field(x) if x.key.name == key => Some(x),
                _ => None,
            });
            if let Some(x) = field {
                if let ast::ExprKind::Quantity(n, None) = &x.value.expr.kind {
                    if n.value != 0.0 {
                        self.report(
                            Diagnostic::warning(
                                "W0002",
                                "angle without unit",
                                x.value.span,
                                format!(
                                    "read as {} rad = {:.1} deg",
                                    n.value,
                                    n.value.to_degrees()
                                ),
                            )
                            .with_hint(format!(
                                "write `{} deg`, or `{} rad` if radians are meant",
                                n.text, n.text
                            )),
                        );
                    }
                }
            }
        }
        let lateral = opt(self, &mut f, "lateral", Dim::VELOCITY);
        let pitch = opt(self, &mut f, "pitch", Dim::ONE);
        let roll = opt(self, &mut f, "roll", Dim::ONE);
        let yaw = opt(self, &mut f, "yaw", Dim::ONE);
        let config = match f.take(self, "config") {
            Some(x) => self
                .string_value(&x.value, "`config`")
                .map(|c| Some((c, x.value.span))),
            None => Some(None),
        };
        let (config, config_span) = match config {
            Some(Some((c, span))) => (Some(Some(c)), Some(span)),
            Some(None) => (Some(None), None),
            None => (None, None),
        };
        let reserve_energy = match f.take(self, "reserve_energy") {
            Some(x) => self.bool_value(&x.value, "`reserve_energy`"),
            None => Some(false),
        };
        f.finish(self);
        Some(LandingDef {
            reserve_energy: reserve_energy?,
            mass_kg: mass?,
            forward_m_s: forward?,
            sink_m_s: sink?,
            lateral_m_s: lateral?,
            pitch_rad: pitch?,
            roll_rad: roll?,
            yaw_rad: yaw?,
            config: config?,
            config_span,
        })
    }
}

fn empty_tyre(name: &str) -> adams::Tyre {
    adams::Tyre {
        name: name.to_string(),
        property_file_format: "AIR_BASIC".to_string(),
        function_name: "TYR1500".to_string(),
        unloaded_radius_m: 0.0,
        width_m: 0.0,
        aspect_ratio: 0.0,
        bottoming_radius_m: None,
        vertical_damping_n_s_per_m: 0.0,
        relaxation_length_m: 0.0,
        rolling_resistance: 0.0,
        cslip_n: 0.0,
        calpha_n_per_rad: 0.0,
        umax: 0.0,
        umin: 0.0,
        rr_defl_factor: 0.0,
        air_curve: Vec::new(),
    }
}

/// The span of a field's value in a block, if the field is there.
fn field_span(b: &ast::Block, key: &str) -> Option<Span> {
    b.entries.iter().find_map(|e| match &e.kind {
        ast::EntryKind::Field(f) if f.key.name == key => Some(f.value.span),
        _ => None,
    })
}
