//! Airframes: materials, beam components with section-property
//! expressions in `eta`, `x`, `y`, `z`, `c` and `R`, point masses, stations,
//! mass configurations, and the plain modal form.

use super::fields::Fields;
use super::{Checker, Ctx, Scope};
use crate::ast;
use crate::diag::Diagnostic;
use crate::model::*;
use crate::units::Dim;

impl Checker<'_> {
    /// Checks an airframe item.
    pub fn airframe(&mut self, b: &ast::BlockItem, module: ModuleId) -> Option<AirframeDef> {
        let mut f = Fields::new(&b.body, format!("airframe `{}`", b.name.name), b.name.span);
        let mut ok = true;
        let damping = match f.take(self, "damping") {
            Some(x) => self.bounded(&x.value, Dim::ONE, "`damping`", module, 0.0, Some(1.0)),
            None => Some(0.05),
        };
        let mut materials = Vec::new();
        for m in f.blocks("material") {
            match self.material(m, module) {
                Some(x) => materials.push(x),
                None => ok = false,
            }
        }
        let beam_blocks = f.blocks("beam");
        let beam_names: Vec<String> = beam_blocks
            .iter()
            .filter_map(|x| x.name.as_ref().map(|n| n.name.clone()))
            .collect();
        let mut beams = Vec::new();
        for bb in &beam_blocks {
            match self.beam(bb, module, &materials, &beam_names) {
                Some(x) => beams.push(x),
                None => ok = false,
            }
        }
        let mut masses = Vec::new();
        for m in f.blocks("mass") {
            match self.point_mass(m, module, &beam_names) {
                Some(x) => masses.push(x),
                None => ok = false,
            }
        }
        let mut stations = Vec::new();
        for s in f.blocks("station") {
            let Some(name) = self.block_name(s) else {
                ok = false;
                continue;
            };
            let mut sf = Fields::new(&s.body, format!("station `{}`", name.name), name.span);
            let at = sf
                .require(self, "at", "(2 m, 0 m, 1.85 m)")
                .and_then(|x| self.point(&x.value, "`at`", module, false));
            sf.finish(self);
            match at {
                Some(at_m) => stations.push(Station {
                    name: name.name.clone(),
                    span: name.span,
                    at_m,
                }),
                None => ok = false,
            }
        }
        let mut configs = Vec::new();
        for c in f.blocks("config") {
            let Some(name) = self.block_name(c) else {
                ok = false;
                continue;
            };
            let mut cf = Fields::new(&c.body, format!("config `{}`", name.name), name.span);
            let total = match cf.take(self, "total_mass") {
                Some(x) => self
                    .bounded(&x.value, Dim::MASS, "`total_mass`", module, 0.0, None)
                    .map(Some),
                None => Some(None),
            };
            let passengers = match cf.take(self, "passengers") {
                Some(x) => self.count_value(&x.value, "`passengers`", 0, module),
                None => Some(0),
            };
            cf.finish(self);
            match (total, passengers) {
                (Some(total_mass_kg), Some(passengers)) => configs.push(MassConfig {
                    name: name.name.clone(),
                    span: name.span,
                    total_mass_kg,
                    passengers,
                }),
                _ => ok = false,
            }
        }
        let modal_blocks = f.blocks("modal");
        let modal = match modal_blocks.first() {
            Some(m) => self.modal(m, module).map(Some),
            None => Some(None),
        };
        f.finish(self);
        let modal = modal?;
        if beam_blocks.is_empty() && modal_blocks.is_empty() {
            self.report(
                Diagnostic::error("E0121", "missing field", b.name.span, format!("airframe `{}` has neither beams nor a modal block", b.name.name))
                    .with_hint("describe a stick model with `beam NAME { ... }` blocks, or give `modal { ... }`"),
            );
            return None;
        }
        for list in [
            stations
                .iter()
                .map(|s| (s.name.as_str(), s.span))
                .collect::<Vec<_>>(),
            configs.iter().map(|s| (s.name.as_str(), s.span)).collect(),
            materials
                .iter()
                .map(|s| (s.name.as_str(), s.span))
                .collect(),
            beams.iter().map(|s| (s.name.as_str(), s.span)).collect(),
        ] {
            for (i, (n, span)) in list.iter().enumerate() {
                if let Some((_, first)) = list[..i].iter().find(|(m, _)| m == n) {
                    self.report(super::error::duplicate(n, *span, *first));
                    ok = false;
                }
            }
        }
        if !ok {
            return None;
        }
        Some(AirframeDef {
            damping: damping?,
            materials,
            beams,
            masses,
            stations,
            configs,
            modal,
        })
    }

    fn block_name<'b>(&mut self, b: &'b ast::SubBlock) -> Option<&'b ast::Ident> {
        if b.name.is_none() {
            self.report(
                Diagnostic::error(
                    "E0121",
                    "missing field",
                    b.kind.span,
                    format!("a `{}` block needs a name", b.kind.name),
                )
                .with_hint(format!("write `{} NAME {{ ... }}`", b.kind.name)),
            );
        }
        b.name.as_ref()
    }

    fn material(&mut self, m: &ast::SubBlock, module: ModuleId) -> Option<Material> {
        let name = self.block_name(m)?;
        let mut f = Fields::new(&m.body, format!("material `{}`", name.name), name.span);
        let e = f.require(self, "E", "71.7 GPa").and_then(|x| {
            self.bounded(
                &x.value,
                Dim::PRESSURE,
                "`E`",
                module,
                f64::MIN_POSITIVE,
                None,
            )
        });
        let g = f.require(self, "G", "26.9 GPa").and_then(|x| {
            self.bounded(
                &x.value,
                Dim::PRESSURE,
                "`G`",
                module,
                f64::MIN_POSITIVE,
                None,
            )
        });
        let nu = f
            .require(self, "nu", "0.33")
            .and_then(|x| self.bounded(&x.value, Dim::ONE, "`nu`", module, -1.0, Some(0.5)));
        f.finish(self);
        Some(Material {
            name: name.name.clone(),
            span: name.span,
            youngs_modulus_pa: e?,
            shear_modulus_pa: g?,
            poisson_ratio: nu?,
        })
    }

    fn section_expr(
        &mut self,
        f: &mut Fields<'_>,
        key: &'static str,
        dim: Dim,
        module: ModuleId,
        required: Option<&str>,
    ) -> Option<Option<Expr>> {
        let field = match required {
            Some(example) => f.require(self, key, example),
            None => f.take(self, key),
        };
        let Some(field) = field else {
            return if required.is_some() { None } else { Some(None) };
        };
        self.no_clauses(&field.value)?;
        let scope = Scope {
            module,
            ctx: Ctx::Section,
        };
        let e = self.expr(&field.value.expr, &scope)?;
        self.expect_dim(&e, dim, &format!("`{key}`"), field.key.span)?;
        Some(Some(e))
    }

    /// `[(eta, value), ...]` or an expression, for chords and radii.
    fn profile(
        &mut self,
        f: &mut Fields<'_>,
        key: &'static str,
        module: ModuleId,
    ) -> Option<Option<Profile>> {
        let Some(field) = f.take(self, key) else {
            return Some(None);
        };
        let ast::ExprKind::List(items) = &field.value.expr.kind else {
            self.no_clauses(&field.value)?;
            let scope = Scope {
                module,
                ctx: Ctx::Section,
            };
            let e = self.expr(&field.value.expr, &scope)?;
            self.expect_dim(&e, Dim::LENGTH, &format!("`{key}`"), field.key.span)?;
            return Some(Some(Profile::Expr(e)));
        };
        let scope = Scope {
            module,
            ctx: Ctx::Const,
        };
        let mut table: Vec<(f64, f64)> = Vec::new();
        for it in items {
            self.no_clauses(it)?;
            let ast::ExprKind::Tuple(parts) = &it.expr.kind else {
                self.report(Diagnostic::error(
                    "E0122",
                    "invalid value",
                    it.span,
                    format!("a `{key}` table entry is (eta, length)"),
                ));
                return None;
            };
            if parts.len() != 2 {
                self.report(Diagnostic::error(
                    "E0122",
                    "invalid value",
                    it.span,
                    format!("a `{key}` table entry is (eta, length)"),
                ));
                return None;
            }
            let eta = self.expr(&parts[0], &scope)?;
            self.expect_dim(&eta, Dim::ONE, "eta", it.span)?;
            let v = self.expr(&parts[1], &scope)?;
            self.expect_dim(&v, Dim::LENGTH, &format!("`{key}`"), it.span)?;
            let (eta, v) = (self.constant(&eta)?, self.constant(&v)?);
            let increasing = table.last().is_none_or(|(e, _)| eta > *e);
            if !(0.0..=1.0).contains(&eta) || !increasing || v < 0.0 {
                self.report(
                    Diagnostic::error(
                        "E0203",
                        "value out of range",
                        it.span,
                        "eta must increase from 0 to 1 and values be non-negative",
                    )
                    .with_note(format!("eta = {eta}, value = {v}")),
                );
                return None;
            }
            table.push((eta, v));
        }
        if table.len() < 2
            || table.first().is_some_and(|p| p.0 != 0.0)
            || table.last().is_some_and(|p| p.0 != 1.0)
        {
            self.report(Diagnostic::error(
                "E0122",
                "invalid value",
                field.value.span,
                format!("a `{key}` table must run from eta = 0 to eta = 1"),
            ));
            return None;
        }
        Some(Some(Profile::Table(table)))
    }

    fn beam(
        &mut self,
        b: &ast::SubBlock,
        module: ModuleId,
        materials: &[Material],
        beams: &[String],
    ) -> Option<Beam> {
        let name = self.block_name(b)?;
        let mut f = Fields::new(&b.body, format!("beam `{}`", name.name), name.span);
        let material = f.require(self, "material", "al7075").and_then(|x| {
            let w = self.word(&x.value, "`material`")?;
            match materials.iter().position(|m| m.name == w.name) {
                Some(i) => Some(i),
                None => {
                    self.report(
                        Diagnostic::error("E0101", "unknown name", w.span, format!("no material named `{}`", w.name))
                            .with_hint("declare it in the airframe with `material NAME { E = ...; G = ...; nu = ...; }`"),
                    );
                    None
                }
            }
        });
        let points = f
            .require(self, "points", "[(0 m, 0 m, 1 m), (38.7 m, 0 m, 2 m)]")
            .and_then(|x| {
                self.no_clauses(&x.value)?;
                let ast::ExprKind::List(items) = &x.value.expr.kind else {
                    self.report(Diagnostic::error(
                        "E0122",
                        "invalid value",
                        x.value.span,
                        "`points` must be a list of (x, y, z) points",
                    ));
                    return None;
                };
                let mut out = Vec::new();
                for it in items {
                    out.push(self.point(it, "a beam point", module, false)?);
                }
                if out.len() < 2 {
                    self.report(Diagnostic::error(
                        "E0122",
                        "invalid value",
                        x.value.span,
                        "a beam needs at least two points",
                    ));
                    return None;
                }
                Some(out)
            });
        let nodes = f
            .require(self, "nodes", "64")
            .and_then(|x| self.count_value(&x.value, "`nodes`", 2, module));
        let mirror = match f.take(self, "mirror") {
            Some(x) => self.bool_value(&x.value, "`mirror`"),
            None => Some(false),
        };
        let izz = self.section_expr(
            &mut f,
            "Izz",
            Dim::SECOND_MOMENT,
            module,
            Some("0.0022 m^4"),
        );
        let iyy = self.section_expr(&mut f, "Iyy", Dim::SECOND_MOMENT, module, Some("0.022 m^4"));
        let torsion =
            self.section_expr(&mut f, "J", Dim::SECOND_MOMENT, module, Some("0.0077 m^4"));
        let area = self.section_expr(&mut f, "A", Dim::AREA, module, Some("0.5 m^2"));
        let chord = self.profile(&mut f, "chord", module);
        let radius = self.profile(&mut f, "radius", module);
        let mass = match f.take(self, "mass") {
            Some(x) => self
                .bounded(&x.value, Dim::MASS, "`mass`", module, 0.0, None)
                .map(Some),
            None => Some(None),
        };
        let distribute = match f.take(self, "distribute") {
            Some(x) => self
                .word(&x.value, "`distribute`")
                .and_then(|w| match w.name.as_str() {
                    "area" => Some(Distribution::Area),
                    "volume" => Some(Distribution::Volume),
                    "length" => Some(Distribution::Length),
                    _ => {
                        self.report(Diagnostic::error(
                            "E0122",
                            "invalid value",
                            w.span,
                            "`distribute` is `area`, `volume` or `length`",
                        ));
                        None
                    }
                }),
            None => Some(Distribution::Length),
        };
        let connect = match f.take(self, "connect") {
            Some(x) => self.word(&x.value, "`connect`").and_then(|w| {
                if beams.contains(&w.name) && w.name != name.name {
                    Some(Some(w.name.clone()))
                } else {
                    self.report(Diagnostic::error(
                        "E0101",
                        "unknown name",
                        w.span,
                        format!("no other beam named `{}` in this airframe", w.name),
                    ));
                    None
                }
            }),
            None => Some(None),
        };
        f.finish(self);
        Some(Beam {
            name: name.name.clone(),
            span: name.span,
            material: material?,
            points_m: points?,
            nodes: nodes?,
            mirror: mirror?,
            izz: izz??,
            iyy: iyy??,
            torsion: torsion??,
            area: area??,
            chord: chord?,
            radius: radius?,
            mass_kg: mass?,
            distribute: distribute?,
            connect: connect?,
        })
    }

    fn point_mass(
        &mut self,
        m: &ast::SubBlock,
        module: ModuleId,
        beams: &[String],
    ) -> Option<PointMass> {
        let name = self.block_name(m)?;
        let mut f = Fields::new(&m.body, format!("mass `{}`", name.name), name.span);
        let at = f
            .require(self, "at", "(14 m, 5.44 m, 0 m)")
            .and_then(|x| self.point(&x.value, "`at`", module, false));
        let mass = f
            .require(self, "mass", "2177 kg")
            .and_then(|x| self.bounded(&x.value, Dim::MASS, "`mass`", module, 0.0, None));
        let inertia = match f.take(self, "inertia") {
            Some(x) => self
                .tuple_of(&x.value, &[3, 6], Dim::INERTIA, "`inertia`", module)
                .map(|v| {
                    let mut out = [0.0; 6];
                    out[..v.len()].copy_from_slice(&v);
                    out
                }),
            None => Some([0.0; 6]),
        };
        let attach = match f.take(self, "attach") {
            Some(x) => self.word(&x.value, "`attach`").and_then(|w| {
                if beams.contains(&w.name) {
                    Some(Some(w.name.clone()))
                } else {
                    self.report(Diagnostic::error(
                        "E0101",
                        "unknown name",
                        w.span,
                        format!("no beam named `{}` in this airframe", w.name),
                    ));
                    None
                }
            }),
            None => Some(None),
        };
        let mirror = match f.take(self, "mirror") {
            Some(x) => self.bool_value(&x.value, "`mirror`"),
            None => Some(false),
        };
        f.finish(self);
        Some(PointMass {
            name: name.name.clone(),
            span: name.span,
            at_m: at?,
            mass_kg: mass?,
            inertia: inertia?,
            attach: attach?,
            mirror: mirror?,
        })
    }

    /// The JSON file of a modal airframe, read relative to the working
    /// directory (docs/airframe.md) and confined, like every file a model
    /// names, to the project root and its allowed roots (E0104; E0500 when
    /// it is missing). The canonical path is what the airframe then reads.
    fn modal_file(
        &mut self,
        module: ModuleId,
        text: &str,
        span: crate::source::Span,
    ) -> Option<std::path::PathBuf> {
        let path = std::path::PathBuf::from(text);
        let roots = self.loaded[module.0 as usize].allowed_roots.clone();
        let stdlib = crate::resolve::stdlib_dir();
        if let Err(d) =
            crate::resolve::check_inside(&path, &roots, stdlib.as_deref(), span, "E0500")
        {
            let mut d = *d;
            if d.code == "E0500" {
                d.hint = Some("a modal file is read relative to the working directory".into());
            }
            self.report(d);
            return None;
        }
        Some(path.canonicalize().unwrap_or(path))
    }

    fn modal(&mut self, m: &ast::SubBlock, module: ModuleId) -> Option<ModalAirframe> {
        let mut f = Fields::new(&m.body, "`modal`".to_string(), m.kind.span);
        let mass = f.require(self, "mass", "58740 kg").and_then(|x| {
            self.bounded(
                &x.value,
                Dim::MASS,
                "`mass`",
                module,
                f64::MIN_POSITIVE,
                None,
            )
        });
        let cg = f
            .require(self, "cg", "(17.81 m, 0 m, 1.5 m)")
            .and_then(|x| self.point(&x.value, "`cg`", module, false));
        let inertia = f
            .require(
                self,
                "inertia",
                "(1e6 kg*m^2, 2.903e6 kg*m^2, 3.5e6 kg*m^2)",
            )
            .and_then(|x| {
                self.tuple_of(&x.value, &[3, 6], Dim::INERTIA, "`inertia`", module)
                    .map(|v| {
                        let mut out = [0.0; 6];
                        out[..v.len()].copy_from_slice(&v);
                        out
                    })
            });
        let file = match f.take(self, "file") {
            Some(x) => self
                .string_value(&x.value, "`file`")
                .and_then(|s| self.modal_file(module, &s, x.value.span))
                .map(Some),
            None => Some(None),
        };
        let mut points: Vec<(String, [f64; 3])> = Vec::new();
        let mut ok = true;
        for p in f.blocks("point") {
            let Some(name) = self.block_name(p) else {
                ok = false;
                continue;
            };
            let mut pf = Fields::new(&p.body, format!("point `{}`", name.name), name.span);
            let at = pf
                .require(self, "at", "(2 m, 0 m, 1.85 m)")
                .and_then(|x| self.point(&x.value, "`at`", module, false));
            pf.finish(self);
            match at {
                Some(at) => points.push((name.name.clone(), at)),
                None => ok = false,
            }
        }
        let mut modes = Vec::new();
        for md in f.blocks("mode") {
            let mut mf = Fields::new(&md.body, "`mode`".to_string(), md.kind.span);
            let freq = mf.require(self, "frequency", "1.99 Hz").and_then(|x| {
                self.bounded(
                    &x.value,
                    Dim::RATE,
                    "`frequency`",
                    module,
                    f64::MIN_POSITIVE,
                    None,
                )
            });
            let damping = match mf.take(self, "damping") {
                Some(x) => self.bounded(&x.value, Dim::ONE, "`damping`", module, 0.0, Some(1.0)),
                None => Some(0.05),
            };
            let mut shape = vec![[0.0; 3]; points.len()];
            for sb in mf.blocks("shape") {
                let mut sf = Fields::new(&sb.body, "`shape`".to_string(), sb.kind.span);
                for (i, (pname, _)) in points.iter().enumerate() {
                    let key: &'static str = Box::leak(pname.clone().into_boxed_str());
                    if let Some(x) = sf.take(self, key) {
                        match self.tuple_of(
                            &x.value,
                            &[3],
                            Dim::ONE,
                            "a mode-shape translation",
                            module,
                        ) {
                            Some(v) => shape[i] = [v[0], v[1], v[2]],
                            None => ok = false,
                        }
                    }
                }
                sf.finish(self);
            }
            mf.finish(self);
            match (freq, damping) {
                (Some(frequency_hz), Some(damping)) => modes.push(Mode {
                    frequency_hz,
                    damping,
                    shape,
                }),
                _ => ok = false,
            }
        }
        f.finish(self);
        if !ok {
            return None;
        }
        Some(ModalAirframe {
            mass_kg: mass?,
            cg_m: cg?,
            inertia: inertia?,
            points,
            modes,
            file: file?,
        })
    }
}
