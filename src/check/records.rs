//! A calibration study's `record NAME { file = "…"; channels = ["…", …];
//! columns = [("…", UNIT), …]; time = ("…", UNIT); weights = [...]; t0 = …
//! s; rig = …; }` blocks → [`FitRecord`]s in SI units under the channels'
//! names, the files read under the project-root rule of every file
//! reference.
//!
//! Invariant: a record that checks names only channels the simulation of
//! its rig writes and its file has, with a finite value in every cell read
//! and a regular time column ([`crate::record`]).

use super::fields::Fields;
use super::Checker;
use crate::ast;
use crate::diag::{did_you_mean, Diagnostic};
use crate::model::*;
use crate::units::Dim;

/// The series `lgnc sim` writes per gear, as `<gear>.<series>` columns.
pub const GEAR_SERIES: [&str; 7] = [
    "stroke_m",
    "strut_force_n",
    "attach_force_z_n",
    "tyre_fz_n",
    "tyre_fx_n",
    "wheel_speed_rad_s",
    "angle_deg",
];

impl Checker<'_> {
    /// The `record` blocks of study `id`; `rig` is the study's rig (records
    /// belong to drop-test studies).
    pub fn records(
        &mut self,
        id: ItemId,
        f: &mut Fields<'_>,
        rig: Option<&RigRef>,
        module: ModuleId,
    ) -> Option<Vec<FitRecord>> {
        let blocks = f.blocks("record");
        let mut out = Vec::new();
        let mut ok = true;
        for b in blocks {
            let Some(rig) = rig else {
                self.report(
                    Diagnostic::error(
                        "E0122",
                        "invalid value",
                        b.kind.span,
                        "a `record` belongs to a drop-test study",
                    )
                    .with_note("a calibration fits a rig's strut to the records of its drop tests")
                    .with_hint("write `rig = NAME with GEAR.strut = ...;` in place of `aircraft` and `case`"),
                );
                return None;
            };
            match self.record(id, b, rig, module) {
                Some(r) => out.push(r),
                None => ok = false,
            }
        }
        ok.then_some(out)
    }

    fn record(
        &mut self,
        id: ItemId,
        b: &ast::SubBlock,
        study_rig: &RigRef,
        module: ModuleId,
    ) -> Option<FitRecord> {
        let name = b.name.as_ref().map_or("record", |n| n.name.as_str());
        let span = b.name.as_ref().map_or(b.kind.span, |n| n.span);
        let mut f = Fields::new(&b.body, format!("record `{name}`"), span);
        let file = f.require(self, "file", "\"mlg_drop.csv\"").and_then(|x| {
            let s = self.string_value(&x.value, "`file`")?;
            Some((s, x.value.span))
        });
        let channels = f
            .require(
                self,
                "channels",
                "[\"mlg.strut_force_n\", \"mlg.stroke_m\"]",
            )
            .and_then(|x| self.channel_list(&x.value));
        let weights = f.take(self, "weights").map(|x| {
            let w = self.weight_list(&x.value, module);
            (w, x.value.span)
        });
        let time = match f.take(self, "time") {
            Some(x) => self
                .no_clauses(&x.value)
                .and_then(|_| self.column_unit(&x.value.expr, Dim::TIME, 1.0, "`time`", module)),
            None => Some((crate::record::TIME_COLUMN.to_string(), 1.0)),
        };
        let columns = f.take(self, "columns");
        let t0 = match f.take(self, "t0") {
            Some(x) => self.quantity_value(&x.value, Dim::TIME, "`t0`", module),
            None => Some(0.0),
        };
        let rig = match f.take(self, "rig") {
            Some(x) => {
                let w = self.word(&x.value, "`rig`")?;
                let r: DropTestId = self.item_ref(w, module)?;
                self.same_gear(r, study_rig, x.value.span)?;
                Some(r)
            }
            None => None,
        };
        f.finish(self);
        let (file, file_span) = file?;
        let channels = channels?;
        let weights = match weights {
            None => vec![1.0; channels.len()],
            Some((w, wspan)) => {
                let w = w?;
                if w.len() != channels.len() {
                    self.report(Diagnostic::error(
                        "E0122",
                        "invalid value",
                        wspan,
                        format!("{} weights for {} channels", w.len(), channels.len()),
                    ));
                    return None;
                }
                w
            }
        };
        let gear = self
            .model
            .name(self.model.get(rig.unwrap_or(study_rig.rig)).gear)
            .to_string();
        self.simulated_channels(&channels, &gear)?;
        let (time_col, time_scale) = time?;
        // The file's column and the factor to SI of each channel.
        let columns: Vec<(String, crate::source::Span, f64)> = match columns {
            None => channels.iter().map(|(c, s)| (c.clone(), *s, 1.0)).collect(),
            Some(x) => self.column_list(&x.value, &channels, module)?,
        };
        let lit = ast::StringLit {
            value: file,
            span: file_span,
        };
        let (fid, path) = self.property_file(id, &lit)?;
        let text = self.sources.file(fid).text.clone();
        let header = crate::record::header(fid, &text, &time_col, self.sink)?;
        for (c, cspan, _) in &columns {
            if !header.columns.iter().any(|(h, _)| h == c) {
                let names = header.columns.iter().map(|(h, _)| h.as_str());
                let mut d = Diagnostic::error(
                    "E0412",
                    "unknown channel",
                    *cspan,
                    format!("the record has no column `{c}`"),
                );
                if let Some(s) = did_you_mean(c, names) {
                    d = d.with_hint(format!("did you mean `{s}`?"));
                }
                self.report(d.with_secondary(header.columns[0].1, "the record's header"));
                return None;
            }
        }
        let wanted: Vec<&str> = columns.iter().map(|(c, _, _)| c.as_str()).collect();
        let mut data = crate::record::read(fid, &text, &time_col, &wanted, self.sink)?;
        // In SI, under the channels' names.
        for t in &mut data.time_s {
            *t *= time_scale;
        }
        for ((name, values), ((channel, _), (_, _, k))) in
            data.channels.iter_mut().zip(channels.iter().zip(&columns))
        {
            *name = channel.clone();
            for v in values.iter_mut() {
                *v *= k;
            }
        }
        Some(FitRecord {
            name: name.to_string(),
            span,
            path,
            rig,
            t0_s: t0?,
            data,
            weights,
        })
    }

    /// The items of a list value, or E0122 with `message` (and `hint`).
    pub(super) fn list<'v>(
        &mut self,
        v: &'v ast::Value,
        message: &str,
        hint: Option<&str>,
    ) -> Option<&'v [ast::Value]> {
        self.no_clauses(v)?;
        if let ast::ExprKind::List(items) = &v.expr.kind {
            return Some(items);
        }
        let mut d = Diagnostic::error("E0122", "invalid value", v.span, message);
        if let Some(h) = hint {
            d = d.with_hint(h);
        }
        self.report(d);
        None
    }

    /// `["mlg.strut_force_n", …]`: at least one, no repeats.
    fn channel_list(&mut self, v: &ast::Value) -> Option<Vec<(String, crate::source::Span)>> {
        let items = self.list(
            v,
            "`channels` must be a list of column names",
            Some("write `channels = [\"mlg.strut_force_n\", \"mlg.stroke_m\"];`"),
        )?;
        let mut out: Vec<(String, crate::source::Span)> = Vec::new();
        for item in items {
            let s = self.string_value(item, "a channel")?;
            if out.iter().any(|(c, _)| *c == s) {
                self.report(Diagnostic::error(
                    "E0122",
                    "invalid value",
                    item.span,
                    format!("channel `{s}` is named twice"),
                ));
                return None;
            }
            out.push((s, item.span));
        }
        if out.is_empty() {
            self.report(Diagnostic::error(
                "E0122",
                "invalid value",
                v.span,
                "a record fits at least one channel",
            ));
            return None;
        }
        Some(out)
    }

    /// `("Load [kN]", 1 kN)`: a column and the size of its unit, of
    /// dimension `dim`; the factor to the channel's unit, whose SI size is
    /// `si` (1, or π/180 for a channel in degrees).
    fn column_unit(
        &mut self,
        e: &ast::Expr,
        dim: Dim,
        si: f64,
        what: &str,
        module: ModuleId,
    ) -> Option<(String, f64)> {
        let parts = match &e.kind {
            ast::ExprKind::Tuple(items) if items.len() == 2 => items,
            _ => {
                self.report(
                    Diagnostic::error("E0122", "invalid value", e.span, format!("{what} must be a (column, unit) pair"))
                        .with_hint("write e.g. `(\"Load [kN]\", 1 kN)`: the column's name and one of its units"),
                );
                return None;
            }
        };
        let ast::ExprKind::Str(name) = &parts[0].kind else {
            self.report(Diagnostic::error(
                "E0122",
                "invalid value",
                parts[0].span,
                "the column's name must be a string in double quotes",
            ));
            return None;
        };
        let scope = super::Scope {
            module,
            ctx: super::Ctx::Const,
        };
        let q = self.expr(&parts[1], &scope)?;
        self.expect_dim(&q, dim, what, crate::source::Span::DETACHED)?;
        let k = self.constant(&q)?;
        if !(k > 0.0 && k.is_finite()) {
            self.report(Diagnostic::error(
                "E0203",
                "value out of range",
                parts[1].span,
                "a unit's size must be positive",
            ));
            return None;
        }
        Some((name.clone(), k / si))
    }

    /// `columns = [("Load [kN]", 1 kN), …]`: one per channel.
    fn column_list(
        &mut self,
        v: &ast::Value,
        channels: &[(String, crate::source::Span)],
        module: ModuleId,
    ) -> Option<Vec<(String, crate::source::Span, f64)>> {
        let items = self.list(v, "`columns` must be a list of (column, unit) pairs", None)?;
        if items.len() != channels.len() {
            self.report(Diagnostic::error(
                "E0122",
                "invalid value",
                v.span,
                format!("{} columns for {} channels", items.len(), channels.len()),
            ));
            return None;
        }
        let mut out = Vec::new();
        for (item, (channel, _)) in items.iter().zip(channels) {
            let (dim, si) = channel_unit(channel);
            let (name, k) = self.column_unit(
                &item.expr,
                dim,
                si,
                &format!("the column of `{channel}`"),
                module,
            )?;
            out.push((name, item.span, k));
        }
        Some(out)
    }

    /// `[1, 0.5]`: non-negative numbers.
    fn weight_list(&mut self, v: &ast::Value, module: ModuleId) -> Option<Vec<f64>> {
        let items = self.list(v, "`weights` must be a list of numbers", None)?;
        items
            .iter()
            .map(|x| self.bounded(x, Dim::ONE, "a weight", module, 0.0, None))
            .collect()
    }

    /// Every channel is a series the rig's simulation writes.
    fn simulated_channels(
        &mut self,
        channels: &[(String, crate::source::Span)],
        gear: &str,
    ) -> Option<()> {
        let known: Vec<String> = GEAR_SERIES.iter().map(|s| format!("{gear}.{s}")).collect();
        for (c, span) in channels {
            if known.contains(c) {
                continue;
            }
            let mut d = Diagnostic::error(
                "E0412",
                "unknown channel",
                *span,
                format!("the simulation of this rig writes no channel `{c}`"),
            );
            d = match did_you_mean(c, known.iter().map(String::as_str)) {
                Some(s) => d.with_hint(format!("did you mean `{s}`?")),
                None => d.with_note(format!("its channels are: {}", known.join(", "))),
            };
            self.report(d);
            return None;
        }
        Some(())
    }

    /// A record's own rig drops the study's gear (the override applies to it).
    fn same_gear(
        &mut self,
        r: DropTestId,
        study: &RigRef,
        span: crate::source::Span,
    ) -> Option<()> {
        let (a, b) = (self.model.get(r).gear, self.model.get(study.rig).gear);
        if a == b {
            return Some(());
        }
        self.report(
            Diagnostic::error(
                "E0122",
                "invalid value",
                span,
                format!(
                    "rig `{}` drops gear `{}`, the study's rig gear `{}`",
                    self.model.name(r),
                    self.model.name(a),
                    self.model.name(b)
                ),
            )
            .with_note("a calibration fits one gear's strut to every record"),
        );
        None
    }
}

/// The dimension of a simulated channel and its unit's SI size.
fn channel_unit(channel: &str) -> (Dim, f64) {
    match channel.rsplit_once('.').map_or("", |(_, s)| s) {
        "stroke_m" => (Dim::LENGTH, 1.0),
        "wheel_speed_rad_s" => (Dim::RATE, 1.0),
        "angle_deg" => (Dim::ONE, std::f64::consts::PI / 180.0),
        _ => (Dim::FORCE, 1.0),
    }
}
