//! Document symbols: the buffer's items (from its own parse, so a file with
//! check errors still has an outline), with parameters, named sub-blocks and
//! fields as children.

use lsp_types as lsp;

use super::convert;
use super::state::Analysis;
use crate::ast;
use crate::source::Span;

/// The outline of the buffer.
pub fn symbols(a: &Analysis) -> Vec<lsp::DocumentSymbol> {
    let text = a.text();
    a.ast
        .items
        .iter()
        .filter_map(|it| {
            let name = it.kind.name()?;
            let (kind, children) = match &it.kind {
                ast::ItemKind::Use(_) => return None,
                ast::ItemKind::Const(_) => (lsp::SymbolKind::CONSTANT, Vec::new()),
                ast::ItemKind::Network(n) => (lsp::SymbolKind::FUNCTION, params(text, &n.params)),
                ast::ItemKind::Target(t) => (lsp::SymbolKind::INTERFACE, params(text, &t.params)),
                ast::ItemKind::Tyre(p) | ast::ItemKind::Road(p) => {
                    let children = match &p.body {
                        ast::PropBody::Block(b) => block(text, b),
                        ast::PropBody::File(_) => Vec::new(),
                    };
                    (lsp::SymbolKind::STRUCT, children)
                }
                ast::ItemKind::Block(b) => {
                    let kind = match b.kind {
                        ast::BlockKind::Study => lsp::SymbolKind::EVENT,
                        ast::BlockKind::Landing => lsp::SymbolKind::OBJECT,
                        _ => lsp::SymbolKind::STRUCT,
                    };
                    (kind, block(text, &b.body))
                }
            };
            Some(symbol(
                text,
                &name.name,
                kind,
                it.span,
                name.span,
                children,
                Some(keyword(it)),
            ))
        })
        .collect()
}

/// The keyword of an item, shown beside its name.
fn keyword(item: &ast::Item) -> String {
    match &item.kind {
        ast::ItemKind::Use(_) => "use",
        ast::ItemKind::Const(_) => "const",
        ast::ItemKind::Network(_) => "network",
        ast::ItemKind::Target(_) => "target",
        ast::ItemKind::Tyre(_) => "tyre",
        ast::ItemKind::Road(_) => "road",
        ast::ItemKind::Block(b) => b.kind.keyword(),
    }
    .to_string()
}

fn params(text: &str, ps: &[ast::Param]) -> Vec<lsp::DocumentSymbol> {
    ps.iter()
        .flat_map(|p| {
            p.names.iter().map(move |n| {
                let detail = crate::fmt::type_text(&p.ty);
                symbol(
                    text,
                    &n.name,
                    lsp::SymbolKind::VARIABLE,
                    p.span,
                    n.span,
                    Vec::new(),
                    Some(detail),
                )
            })
        })
        .collect()
}

fn block(text: &str, b: &ast::Block) -> Vec<lsp::DocumentSymbol> {
    b.entries
        .iter()
        .filter_map(|e| match &e.kind {
            ast::EntryKind::Field(f) => Some(symbol(
                text,
                &f.key.name,
                lsp::SymbolKind::FIELD,
                e.span,
                f.key.span,
                Vec::new(),
                None,
            )),
            ast::EntryKind::Block(sb) => {
                let (name, sel) = match &sb.name {
                    Some(n) => (format!("{} {}", sb.kind.name, n.name), n.span),
                    None => (sb.kind.name.clone(), sb.kind.span),
                };
                Some(symbol(
                    text,
                    &name,
                    lsp::SymbolKind::OBJECT,
                    e.span,
                    sel,
                    block(text, &sb.body),
                    None,
                ))
            }
            ast::EntryKind::Vary(v) => {
                let names: Vec<&str> = v.names.iter().map(|n| n.name.as_str()).collect();
                let sel = v.names.first().map_or(e.span, |n| n.span);
                Some(symbol(
                    text,
                    &names.join(", "),
                    lsp::SymbolKind::VARIABLE,
                    e.span,
                    sel,
                    Vec::new(),
                    Some("vary".into()),
                ))
            }
            ast::EntryKind::SubjectTo(_) | ast::EntryKind::Minimize(_) => None,
        })
        .collect()
}

#[allow(deprecated)] // `DocumentSymbol::deprecated` must be set even though it is deprecated
fn symbol(
    text: &str,
    name: &str,
    kind: lsp::SymbolKind,
    span: Span,
    selection: Span,
    children: Vec<lsp::DocumentSymbol>,
    detail: Option<String>,
) -> lsp::DocumentSymbol {
    let range = convert::range(text, span.start as usize, span.end as usize);
    let mut selection_range =
        convert::range(text, selection.start as usize, selection.end as usize);
    // The selection must lie inside the range.
    if selection_range.start < range.start || selection_range.end > range.end {
        selection_range = range;
    }
    lsp::DocumentSymbol {
        name: if name.is_empty() {
            "?".into()
        } else {
            name.to_string()
        },
        detail,
        kind,
        tags: None,
        deprecated: None,
        range,
        selection_range,
        children: (!children.is_empty()).then_some(children),
    }
}
