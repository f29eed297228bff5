//! What the name under the cursor refers to, and where it is defined: items
//! of this file, items imported from other files and the stdlib, modules
//! named in `use`, parameters of the enclosing network or target, units,
//! quantity kinds and built-in elements.

use lsp_types as lsp;

use super::convert;
use super::state::Analysis;
use crate::ast;
use crate::model::{ItemDef, ItemId, ModuleId, ParamDef};
use crate::source::Span;
use crate::units::{self, Kind, UnitDef};

/// Built-in elements with their parameters, for hover and completion.
pub const ELEMENTS: &[(&str, &str, &str)] = &[
    (
        "spring",
        "spring(k: stiffness)",
        "a linear spring: admittance k/s",
    ),
    (
        "damper",
        "damper(c: damping)",
        "a linear damper: admittance c",
    ),
    (
        "inerter",
        "inerter(b: inertance)",
        "an inerter: admittance b s",
    ),
    (
        "orifice",
        "orifice(C0: quadratic_damping)",
        "an orifice: F = C0 |v| v (nonlinear)",
    ),
    (
        "gas_spring",
        "gas_spring(F0: force, gamma: dimensionless, stroke: length)",
        "a polytropic gas spring: F = F0 (1 − x/stroke)^−γ (nonlinear)",
    ),
    (
        "recoil_orifice",
        "recoil_orifice(Cr: quadratic_damping)",
        "a recoil valve's extra restriction: F = Cr |v| v in extension only (nonlinear)",
    ),
    (
        "friction",
        "friction(Ff: force)",
        "constant (Coulomb) friction: F = Ff tanh(v/v_ε) (nonlinear)",
    ),
    (
        "seal_friction",
        "seal_friction(mu: dimensionless)",
        "seal friction in proportion to the parallel gas springs' force: F = μ F_gas tanh(v/v_ε) (nonlinear)",
    ),
    (
        "bearing_friction",
        "bearing_friction(mu: dimensionless)",
        "bearing friction under the normal loads of the transverse force at the axle: F = μ (N_upper + N_lower) tanh(v/v_ε); the gear declares its `bearings` (nonlinear)",
    ),
    (
        "lever",
        "lever(ratio: ratio) { ... }",
        "a network seen through a lever of ratio n: admittance n² Q",
    ),
];

/// What a name refers to.
#[derive(Debug, Clone)]
pub enum Symbol {
    Item(ItemId),
    /// Parameter `index` of a network or target item.
    Param(ItemId, usize),
    Module(ModuleId),
    Unit(UnitDef),
    Kind(&'static Kind),
    Element(usize),
}

/// The identifier (letters, digits, `_`) around `offset`, as a byte range.
pub fn word_at(text: &str, offset: usize) -> Option<std::ops::Range<usize>> {
    let is_word = |c: char| c.is_alphanumeric() || c == '_';
    let offset = offset.min(text.len());
    if !text.is_char_boundary(offset) {
        return None;
    }
    let start = text[..offset]
        .char_indices()
        .rev()
        .take_while(|(_, c)| is_word(*c))
        .last()
        .map_or(offset, |(i, _)| i);
    let end = text[offset..]
        .char_indices()
        .find(|(_, c)| !is_word(*c))
        .map_or(text.len(), |(i, _)| offset + i);
    let word = &text[start..end];
    let first = word.chars().next()?;
    (first.is_alphabetic() || first == '_').then_some(start..end)
}

fn contains(span: Span, offset: usize) -> bool {
    span.start as usize <= offset && offset <= span.end as usize
}

/// Resolves the name at `offset` of the buffer.
pub fn symbol_at(a: &Analysis, offset: usize) -> Option<(Symbol, std::ops::Range<usize>)> {
    if let Some(found) = in_use_item(a, offset) {
        return Some(found);
    }
    let word = word_at(a.text(), offset)?;
    let name = &a.text()[word.clone()];
    if let Some((id, item)) = a.item_at(offset) {
        if let Some(i) = params(&item.def).iter().position(|p| p.name == name) {
            return Some((Symbol::Param(id, i), word));
        }
        if item.name_span.range() == word {
            return Some((Symbol::Item(id), word));
        }
    }
    if let Some(id) = a.module().and_then(|m| m.lookup(name)) {
        return Some((Symbol::Item(id), word));
    }
    // `a220_300 with mlg.strut = ...`: a gear of an aircraft, not in scope itself.
    let model = &a.comp.model;
    let gear = model.items.iter().find_map(|it| match &it.def {
        ItemDef::Aircraft(ac) => ac
            .gears
            .iter()
            .copied()
            .find(|g| model.item(*g).name == name),
        _ => None,
    });
    if let Some(g) = gear {
        return Some((Symbol::Item(g.item()), word));
    }
    if let Some(i) = ELEMENTS.iter().position(|(n, _, _)| *n == name) {
        return Some((Symbol::Element(i), word));
    }
    if let Some(k) = units::kind_by_name(name) {
        return Some((Symbol::Kind(k), word));
    }
    if let Some(u) = units::lookup_unit(name) {
        return Some((Symbol::Unit(u), word));
    }
    None
}

/// Parameters of a network or target.
pub fn params(def: &ItemDef) -> &[ParamDef] {
    match def {
        ItemDef::Network(n) => &n.params,
        ItemDef::Target(t) => &t.params,
        _ => &[],
    }
}

/// Names in a `use` item: module path segments, imported names, file paths.
fn in_use_item(a: &Analysis, offset: usize) -> Option<(Symbol, std::ops::Range<usize>)> {
    let model = &a.comp.model;
    let item = a.ast.items.iter().find(|it| contains(it.span, offset))?;
    let ast::ItemKind::Use(u) = &item.kind else {
        return None;
    };
    let module_named = |name: &str| {
        model
            .modules
            .iter()
            .position(|m| m.name == name)
            .map(|i| ModuleId(i as u32))
    };
    match &u.source {
        ast::UseSource::File(lit) if contains(lit.span, offset) => {
            // Relative imports start from the buffer's directory.
            let own = a.comp.sources.get(a.file)?.path.as_ref()?;
            let wanted = own.parent()?.join(&lit.value).canonicalize().ok()?;
            let i = model.modules.iter().position(|m| {
                a.comp
                    .sources
                    .get(m.file)
                    .and_then(|f| f.path.as_ref()?.canonicalize().ok())
                    .is_some_and(|p| p == wanted)
            })?;
            Some((Symbol::Module(ModuleId(i as u32)), lit.span.range()))
        }
        ast::UseSource::File(_) => None,
        ast::UseSource::Module(segs) => {
            let path = |n: usize| {
                let names: Vec<&str> = segs[..n].iter().map(|s| s.name.as_str()).collect();
                names.join("::")
            };
            if let Some(i) = segs.iter().position(|s| contains(s.span, offset)) {
                let seg = &segs[i];
                if let Some(m) = module_named(&path(i + 1)) {
                    return Some((Symbol::Module(m), seg.span.range()));
                }
                let parent = module_named(&path(i))?;
                let id = model.module(parent).items.get(&seg.name)?;
                return Some((Symbol::Item(*id), seg.span.range()));
            }
            let ast::UseNames::List(names) = &u.names else {
                return None;
            };
            let m = module_named(&path(segs.len()))?;
            let n = names.iter().find(|n| {
                contains(n.name.span, offset)
                    || n.alias.as_ref().is_some_and(|x| contains(x.span, offset))
            })?;
            let id = model.module(m).items.get(&n.name.name)?;
            let span = match &n.alias {
                Some(x) if contains(x.span, offset) => x.span,
                _ => n.name.span,
            };
            Some((Symbol::Item(*id), span.range()))
        }
    }
}

/// Where the symbol at `offset` is defined.
pub fn definition(a: &Analysis, own: &lsp::Uri, offset: usize) -> Option<lsp::Location> {
    let (sym, _) = symbol_at(a, offset)?;
    let model = &a.comp.model;
    let span = match sym {
        Symbol::Item(id) => model.item(id).name_span,
        Symbol::Param(id, i) => params(&model.item(id).def).get(i)?.span,
        Symbol::Module(m) => {
            let file = model.module(m).file;
            Span::new(file, 0, 0)
        }
        Symbol::Unit(_) | Symbol::Kind(_) | Symbol::Element(_) => return None,
    };
    let uri = a.uri_of(own, span.file)?;
    let range = convert::span_range(&a.comp.sources, span)?;
    Some(lsp::Location::new(uri, range))
}
