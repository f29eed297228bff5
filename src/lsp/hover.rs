//! Hover text (Markdown): for a network or target its admittance (symbolic in
//! the parameters, and numeric with poles, zeros and the positive-realness
//! verdict when every parameter has a value), for a constant its SI value and
//! dimension, for tyres, gears and airframes their key data, and for the
//! key of a landing case's, drop test's or study's field what it means.

use lsp_types as lsp;

use super::convert;
use super::definition::{params, symbol_at, Symbol, ELEMENTS};
use super::state::Analysis;
use crate::algebra::{Poly, Rational, Root, DISPLAY_CANCEL_TOL};
use crate::model::{ItemDef, ItemId, Model, NetworkId, ParamDef};
use crate::units::{describe, si_unit, Dim};
use crate::{network, pr};

/// The hover for the name at `offset`, if it names something.
pub fn hover(a: &Analysis, offset: usize) -> Option<lsp::Hover> {
    if let Some(h) = field_hover(a, offset) {
        return Some(h);
    }
    let (sym, word) = symbol_at(a, offset)?;
    let model = &a.comp.model;
    let text = match sym {
        Symbol::Item(id) => item_text(model, id),
        Symbol::Param(id, i) => {
            let p = params(&model.item(id).def).get(i)?;
            let mut s = format!("```lgn\n{}\n```\n", param_sig(p));
            s.push_str(&format!(
                "parameter of `{}`: {}\n",
                model.item(id).name,
                describe(p.dim)
            ));
            push_doc(&mut s, &p.doc);
            s
        }
        Symbol::Module(m) => {
            let module = model.module(m);
            let items: Vec<String> = module
                .items
                .iter()
                .map(|(n, id)| format!("`{n}` ({})", model.item(*id).def.kind().noun()))
                .collect();
            format!("module `{}`\n\n{}\n", module.name, items.join(", "))
        }
        Symbol::Unit(u) => {
            // `mm` resolves to the metre with its prefix folded into the factor.
            let written = a.text().get(word.clone()).unwrap_or(u.name);
            let prefixed = if written == u.name {
                ""
            } else {
                " with an SI prefix"
            };
            format!(
                "unit `{written}`: {}{prefixed}\n\n1 {written} = {} {} ({})\n",
                u.description,
                num(u.factor),
                si_unit(u.dim),
                describe(u.dim)
            )
        }
        Symbol::Kind(k) => format!(
            "quantity kind `{}`: {}, in {}\n",
            k.name,
            describe(k.dim),
            k.unit
        ),
        Symbol::Element(i) => {
            let (_, sig, what) = ELEMENTS[i];
            format!("```lgn\n{sig}\n```\n{what}\n")
        }
    };
    Some(lsp::Hover {
        contents: lsp::HoverContents::Markup(lsp::MarkupContent {
            kind: lsp::MarkupKind::Markdown,
            value: text,
        }),
        range: Some(convert::range(a.text(), word.start, word.end)),
    })
}

/// A number with 6 significant digits, in plain or scientific notation.
fn num(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-3..1e6).contains(&a) {
        let s = format!(
            "{:.*}",
            (5 - a.log10().floor().max(-3.0) as i32).max(0) as usize,
            x
        );
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        };
        if s == "-0" {
            "0".into()
        } else {
            s
        }
    } else {
        format!("{x:.5e}")
    }
}

fn with_unit(v: f64, dim: Option<Dim>) -> String {
    match dim.map(si_unit) {
        Some(u) if !u.is_empty() => format!("{} {u}", num(v)),
        _ => num(v),
    }
}

fn param_sig(p: &ParamDef) -> String {
    match p.default {
        Some(d) => format!("{}: {} = {}", p.name, p.kind, with_unit(d, Some(p.dim))),
        None => format!("{}: {}", p.name, p.kind),
    }
}

fn push_doc(s: &mut String, doc: &[String]) {
    if !doc.is_empty() {
        s.push('\n');
        for line in doc {
            s.push_str(line.trim());
            s.push('\n');
        }
    }
}

/// The hover text of an item.
pub fn item_text(model: &Model, id: ItemId) -> String {
    let item = model.item(id);
    let kw = item.def.kind().keyword();
    let sig = match params(&item.def) {
        [] => format!("{kw} {}", item.name),
        ps => {
            let list: Vec<String> = ps.iter().map(param_sig).collect();
            format!("{kw} {}({})", item.name, list.join(", "))
        }
    };
    let mut s = format!("```lgn\n{sig}\n```\n");
    s.push_str(&format!("in `{}`\n", model.module(item.module).name));
    push_doc(&mut s, &item.doc);
    s.push('\n');
    match &item.def {
        ItemDef::Const(c) => {
            s.push_str(&format!(
                "= {} ({})\n",
                with_unit(c.value, c.dim),
                c.dim.map_or_else(|| "dimensionless".to_string(), describe)
            ));
        }
        ItemDef::Network(n) => {
            let id = NetworkId::unchecked(id);
            if !n.params.is_empty() {
                if let Some(sym) = network::symbolic_admittance(model, id) {
                    s.push_str(&format!("Q(s) = {}\n\n", sym.text()));
                }
            }
            if n.body.is_nonlinear(model) {
                s.push_str("nonlinear (orifice or gas spring): a force law, no admittance\n");
            } else {
                rational_text(&mut s, network::network_admittance(model, id, &[]));
            }
        }
        ItemDef::Target(t) => rational_text(&mut s, network::target_rational(t, &[])),
        ItemDef::Tyre(t) => {
            let d = &t.data;
            s.push_str(&format!(
                "- unloaded radius {} m, width {} m, aspect ratio {}\n",
                num(d.unloaded_radius_m),
                num(d.width_m),
                num(d.aspect_ratio)
            ));
            if let Some(b) = d.bottoming_radius_m {
                s.push_str(&format!("- bottoming radius {} m\n", num(b)));
            }
            s.push_str(&format!(
                "- vertical damping {} N*s/m, friction μ {}…{}\n",
                num(d.vertical_damping_n_s_per_m),
                num(d.umin),
                num(d.umax)
            ));
            if let Some(f) = &t.file {
                s.push_str(&format!("- from `{}`\n", f.display()));
            }
        }
        ItemDef::Gear(g) => {
            s.push_str(&format!(
                "- attached at ({}, {}, {}) m{}\n- stroke {} m\n- masses: body {} kg, piston {} kg, axle {} kg\n- {} tyre(s), wheel mass {} kg\n",
                num(g.attach_m[0]),
                num(g.attach_m[1]),
                num(g.attach_m[2]),
                if g.mirror { ", mirrored left/right" } else { "" },
                num(g.stroke_m),
                num(g.masses.body_kg),
                num(g.masses.piston_kg),
                num(g.masses.axle_kg),
                g.tyres.len(),
                num(g.wheel_mass_kg)
            ));
        }
        ItemDef::Airframe(f) => {
            let mass: f64 = f.masses.iter().map(|m| m.mass_kg).sum();
            s.push_str(&format!(
                "- {} beam(s), {} point mass(es) totalling {} kg\n- structural damping ratio {}\n",
                f.beams.len(),
                f.masses.len(),
                num(mass),
                num(f.damping)
            ));
            if !f.configs.is_empty() {
                let names: Vec<&str> = f.configs.iter().map(|c| c.name.as_str()).collect();
                s.push_str(&format!("- mass configurations: {}\n", names.join(", ")));
            }
            if f.modal.is_some() {
                s.push_str("- modes given directly\n");
            }
        }
        ItemDef::Aircraft(ac) => {
            let gears: Vec<&str> = ac
                .gears
                .iter()
                .map(|g| model.item(*g).name.as_str())
                .collect();
            s.push_str(&format!(
                "- airframe `{}`, gears {}\n",
                model.item(ac.airframe).name,
                gears.join(", ")
            ));
        }
        ItemDef::Landing(l) => {
            s.push_str(&format!(
                "- mass {} kg, sink rate {} m/s, forward speed {} m/s\n",
                num(l.mass_kg),
                num(l.sink_m_s),
                num(l.forward_m_s)
            ));
        }
        ItemDef::DropTest(d) => {
            let lift = match d.lift {
                crate::model::RigLift::Force => "as a force",
                crate::model::RigLift::EffectiveMass { .. } => "by an effective mass",
            };
            s.push_str(&format!(
                "- gear `{}`, mass {} kg, impact {} m/s (drop height {} m), lift {} {lift}\n",
                model.item(d.gear).name,
                num(d.mass_kg),
                num(d.sink_m_s),
                num(d.height_m),
                num(d.lift_ratio),
            ));
        }
        ItemDef::Road(_) | ItemDef::Study(_) => {}
        ItemDef::Invalid(_) => s.push_str("(this item has errors)\n"),
    }
    s
}

/// The numeric admittance with poles, zeros and PR verdict, or why there is none.
/// The highest degree whose poles, zeros and certificate a hover computes.
const HOVER_MAX_DEGREE: usize = 64;

fn rational_text(s: &mut String, q: Result<Rational, network::NetError>) {
    let q = match q {
        Ok(q) => q.reduce_s().monic(),
        Err(network::NetError::Unbound { name }) => {
            s.push_str(&format!(
                "poles, zeros and positive-realness need a value for `{name}`\n"
            ));
            return;
        }
        Err(network::NetError::Nonlinear { .. }) => {
            s.push_str("nonlinear (orifice or gas spring): a force law, no admittance\n");
            return;
        }
        Err(e @ network::NetError::DegreeTooHigh { .. }) => {
            s.push_str(&format!("the admittance is not formed: {e}\n"));
            return;
        }
        Err(_) => {
            s.push_str("the admittance could not be formed\n");
            return;
        }
    };
    // A hover answers at once: past this degree the roots and the exact
    // certificate take long enough to hold up the editor's other requests.
    let degree = q.num.degree().max(q.den.degree()).unwrap_or(0);
    if degree > HOVER_MAX_DEGREE {
        s.push_str(&format!(
            "Q(s) = ({}) / ({})  [N*s/m]\n\n",
            poly(&q.num),
            poly(&q.den)
        ));
        s.push_str(&format!(
            "- degree {degree}: poles, zeros and positive-realness are left to `lgnc admittance`\n"
        ));
        return;
    }
    // The certificate is of the exact function; the text shows it with
    // near pole–zero pairs cancelled (`pr::shown`).
    let cert = pr::certify(&q);
    let shown = pr::shown(&q, cert.as_ref().ok());
    s.push_str(&format!(
        "Q(s) = ({}) / ({})  [N*s/m]\n\n",
        poly(&shown.q.num),
        poly(&shown.q.den)
    ));
    if shown.cancelled > 0 {
        s.push_str(&format!(
            "- shown with {} pole–zero {} cancelled (within {:.0e} relative; the farthest {:.1e} apart)\n",
            shown.cancelled,
            if shown.cancelled == 1 { "pair" } else { "pairs" },
            DISPLAY_CANCEL_TOL,
            shown.largest
        ));
    }
    let (poles, zeros) = (&shown.poles, &shown.zeros);
    let roots = |title: &str, r: &[Root]| {
        let shown: Vec<String> = r
            .iter()
            .map(|r| r.z)
            .filter(|z| z.im >= 0.0)
            .map(|z| {
                if z.im == 0.0 {
                    num(z.re)
                } else {
                    format!("{} ± {}j", num(z.re), num(z.im))
                }
            })
            .collect();
        if shown.is_empty() {
            format!("- {title}: none\n")
        } else {
            format!("- {title}: {}\n", shown.join(", "))
        }
    };
    s.push_str(&roots("poles", poles));
    s.push_str(&roots("zeros", zeros));
    match cert {
        Ok(_) => s.push_str("- positive-real: yes\n"),
        Err(e) => {
            let (label, note) = pr::describe(&e);
            s.push_str(&format!("- positive-real: no ({label}; {note})\n"));
        }
    }
}

/// A polynomial in s, highest power first.
fn poly(p: &Poly) -> String {
    let mut out = String::new();
    for (i, c) in p.coeffs().iter().enumerate().rev() {
        if *c == 0.0 {
            continue;
        }
        let mag = num(c.abs());
        let term = match i {
            0 => mag,
            1 if mag == "1" => "s".to_string(),
            1 => format!("{mag} s"),
            _ if mag == "1" => format!("s^{i}"),
            _ => format!("{mag} s^{i}"),
        };
        if out.is_empty() {
            if *c < 0.0 {
                out.push('-');
            }
        } else {
            out.push_str(if *c < 0.0 { " - " } else { " + " });
        }
        out.push_str(&term);
    }
    if out.is_empty() {
        "0".into()
    } else {
        out
    }
}

/// The hover of a field key (`cases = ...`) in a landing case, drop test
/// or study.
fn field_hover(a: &Analysis, offset: usize) -> Option<lsp::Hover> {
    let word = super::definition::word_at(a.text(), offset)?;
    let after = a.text()[word.end..].trim_start();
    if !after.starts_with('=') || after.starts_with("==") {
        return None;
    }
    let (_, item) = a.item_at(offset)?;
    let kind = item.def.kind();
    let name = &a.text()[word.clone()];
    let doc = super::fields::field_doc(kind, name)?;
    Some(lsp::Hover {
        contents: lsp::HoverContents::Markup(lsp::MarkupContent {
            kind: lsp::MarkupKind::Markdown,
            value: format!("field `{name}` of a {}: {doc}\n", kind.noun()),
        }),
        range: Some(convert::range(a.text(), word.start, word.end)),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_keep_six_significant_digits() {
        assert_eq!(num(633610.0), "633610");
        assert_eq!(num(2.5e6), "2.50000e6");
        assert_eq!(num(50.0), "50");
        assert_eq!(num(0.123456789), "0.123457");
        assert_eq!(num(-20.0), "-20");
        assert_eq!(num(0.0), "0");
        assert_eq!(num(1.5e-7), "1.50000e-7");
        assert_eq!(poly(&Poly::new(vec![1000.0, 50.0])), "50 s + 1000");
        assert_eq!(poly(&Poly::new(vec![0.0, 1.0])), "s");
    }
}
