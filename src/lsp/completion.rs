//! Completion: after `use std::…::` the stdlib's modules and a loaded
//! module's items; elsewhere keywords, built-in elements, quantity kinds,
//! units and the names in scope (items, imports, the enclosing item's
//! parameters and fields), filtered by the word typed so far.

use lsp_types as lsp;

use super::definition::{params, ELEMENTS};
use super::state::Analysis;
use crate::units::{KINDS, UNITS};

/// The language's keywords.
pub const KEYWORDS: &[&str] = &[
    "use",
    "const",
    "network",
    "target",
    "tyre",
    "road",
    "airframe",
    "gear",
    "aircraft",
    "landing",
    "drop_test",
    "study",
    "admittance",
    "impedance",
    "as",
    "at",
    "with",
    "from",
    "to",
    "between",
    "vary",
    "in",
    "start",
    "points",
    "log",
    "subject",
    "minimise",
    "true",
    "false",
];

/// Completions at `offset` of the buffer.
pub fn complete(a: &Analysis, offset: usize) -> Vec<lsp::CompletionItem> {
    let text = a.text();
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = &before[before.rfind('\n').map_or(0, |i| i + 1)..];
    let prefix_start = line
        .char_indices()
        .rev()
        .take_while(|(_, c)| c.is_alphanumeric() || *c == '_')
        .last()
        .map_or(line.len(), |(i, _)| i);
    let prefix = &line[prefix_start..];
    let head = line[..prefix_start].trim_start();
    let mut out = Vec::new();
    if let Some(path) = head.strip_prefix("use ").map(str::trim) {
        if let Some(path) = path.strip_suffix("::") {
            module_members(a, path, &mut out);
            out.retain(|c| c.label.starts_with(prefix));
            return out;
        }
    }
    let mut add = |label: &str, kind, detail: Option<String>| {
        if label.starts_with(prefix) && !out.iter().any(|c: &lsp::CompletionItem| c.label == label)
        {
            out.push(lsp::CompletionItem {
                label: label.to_string(),
                kind: Some(kind),
                detail,
                ..Default::default()
            });
        }
    };
    if let Some((_, item)) = a.item_at(offset) {
        for (field, doc) in super::fields::fields(item.def.kind()) {
            add(field, lsp::CompletionItemKind::FIELD, Some(doc.to_string()));
        }
        if item.def.kind() == crate::model::ItemKindName::Study {
            for word in ["worst", "mean", "weighted"] {
                add(
                    word,
                    lsp::CompletionItemKind::ENUM_MEMBER,
                    Some("aggregate of the cases' costs".into()),
                );
            }
        }
        for p in params(&item.def) {
            add(
                &p.name,
                lsp::CompletionItemKind::VARIABLE,
                Some(p.kind.clone()),
            );
        }
    }
    let model = &a.comp.model;
    let scope = a.module().into_iter().flat_map(|m| {
        m.items
            .iter()
            .chain(m.imports.iter().map(|(n, (id, _))| (n, id)))
    });
    for (name, id) in scope {
        let kind = match model.item(*id).def.kind() {
            crate::model::ItemKindName::Const => lsp::CompletionItemKind::CONSTANT,
            crate::model::ItemKindName::Network | crate::model::ItemKindName::Target => {
                lsp::CompletionItemKind::FUNCTION
            }
            _ => lsp::CompletionItemKind::STRUCT,
        };
        add(
            name,
            kind,
            Some(model.item(*id).def.kind().keyword().to_string()),
        );
    }
    for (name, sig, _) in ELEMENTS {
        add(
            name,
            lsp::CompletionItemKind::CONSTRUCTOR,
            Some(sig.to_string()),
        );
    }
    for kw in KEYWORDS {
        add(kw, lsp::CompletionItemKind::KEYWORD, None);
    }
    for k in KINDS {
        add(
            k.name,
            lsp::CompletionItemKind::TYPE_PARAMETER,
            Some(format!("kind, in {}", k.unit)),
        );
    }
    for u in UNITS {
        add(
            u.name,
            lsp::CompletionItemKind::UNIT,
            Some(u.description.to_string()),
        );
    }
    out
}

/// Submodules and items of the module `std::…` named by `path`.
fn module_members(a: &Analysis, path: &str, out: &mut Vec<lsp::CompletionItem>) {
    let segs: Vec<&str> = path.split("::").map(str::trim).collect();
    if segs.first() != Some(&"std") || segs.iter().any(|s| s.is_empty()) {
        return;
    }
    if let Some(mut dir) = crate::resolve::stdlib_dir() {
        dir.extend(&segs[1..]);
        if let Ok(rd) = std::fs::read_dir(&dir) {
            let mut names: Vec<String> = rd
                .flatten()
                .filter_map(|e| {
                    let p = e.path();
                    let stem = p.file_stem()?.to_str()?.to_string();
                    let module =
                        (p.is_file() && p.extension().is_some_and(|x| x == "lgn") && stem != "mod")
                            || p.join("mod.lgn").is_file();
                    module.then_some(stem)
                })
                .collect();
            names.sort();
            for n in names {
                out.push(lsp::CompletionItem {
                    label: n,
                    kind: Some(lsp::CompletionItemKind::MODULE),
                    ..Default::default()
                });
            }
        }
    }
    let model = &a.comp.model;
    if let Some(m) = model.modules.iter().find(|m| m.name == path) {
        for (name, id) in &m.items {
            out.push(lsp::CompletionItem {
                label: name.clone(),
                kind: Some(lsp::CompletionItemKind::STRUCT),
                detail: Some(model.item(*id).def.kind().keyword().to_string()),
                ..Default::default()
            });
        }
    }
    out.push(lsp::CompletionItem {
        label: "*".into(),
        kind: Some(lsp::CompletionItemKind::KEYWORD),
        detail: Some("every item of the module".into()),
        ..Default::default()
    });
}
