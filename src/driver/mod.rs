//! The driver: files or text → a checked [`Model`] with its diagnostics,
//! and the lookups the faces (`cli`, `lsp`) need between the front end and
//! the numeric back end.
//!
//! It reads as the list of stages: [`resolve::load`] (parse and follow
//! imports) → [`check::check`] (the typed model) →
//! [`crate::elaborate::elaborate`] (every model refusal of a later stage,
//! located) → [`certify_targets`]
//! (positive-realness of every bound target). Then [`lookup`] finds the
//! item a command names (a located `Diagnostic` with a did-you-mean when it
//! is missing), [`sets`] turns `--set name=value` text into SI values, and
//! [`point`] puts a study at one design point for the simulator. Nothing
//! here prints; every failure is a [`Diagnostic`].

pub mod analysis;
pub mod errors;
pub mod lookup;
pub mod point;
pub mod provenance;
pub mod sets;
pub mod simulate;
pub mod synth;

pub use analysis::{bind_item, Bound};
pub use lookup::{find_item, only_item, Want};
pub use point::{design_point, DesignPoint, PointSource};
pub use sets::{bind_sets, constant_value, parse_sets, Assignment};

use std::path::PathBuf;

use crate::diag::{Diagnostic, Sink};
use crate::model::Model;
use crate::resolve::{LoadOptions, RootSource};
use crate::source::SourceMap;
use crate::{ast, check, model, network, pr, resolve, syntax};

/// The result of compiling some files: sources, model and diagnostics.
#[derive(Debug)]
pub struct Compilation {
    pub sources: SourceMap,
    pub model: Model,
    pub diagnostics: Vec<Diagnostic>,
}

impl Compilation {
    /// Whether any error was reported.
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }
}

/// Compiles root files (and what they import).
pub fn compile_paths(paths: &[PathBuf]) -> Compilation {
    let roots: Vec<RootSource> = paths.iter().cloned().map(RootSource::Path).collect();
    compile(&roots, LoadOptions::default())
}

/// Compiles one source text, e.g. an editor buffer; `path` locates relative imports.
pub fn compile_text(name: &str, text: String, path: Option<PathBuf>) -> Compilation {
    let roots = [RootSource::Text {
        name: name.to_string(),
        path,
        text,
    }];
    compile(&roots, LoadOptions::default())
}

/// Compiles the given roots.
pub fn compile(roots: &[RootSource], opts: LoadOptions) -> Compilation {
    let mut sources = SourceMap::new();
    let mut sink = Sink::new();
    let (loaded, root_ids) = resolve::load(&mut sources, roots, opts, &mut sink);
    let model = check::check(&mut sources, &loaded, &root_ids, &mut sink);
    finish(sources, model, sink)
}

/// The stages after checking, while nothing has failed: elaboration (every
/// model refusal of a later stage, located) and positive-realness.
fn finish(sources: SourceMap, model: Model, mut sink: Sink) -> Compilation {
    if !sink.has_errors() {
        crate::elaborate::elaborate(&model, &mut sink);
    }
    if !sink.has_errors() {
        certify_targets(&model, &mut sink);
    }
    Compilation {
        sources,
        model,
        diagnostics: sink.into_sorted(),
    }
}

/// Checks that every target whose parameters all have values is positive-real
/// (E0300 at the target's expression otherwise).
pub fn certify_targets(model: &Model, sink: &mut Sink) {
    for item in &model.items {
        let model::ItemDef::Target(t) = &item.def else {
            continue;
        };
        let Ok(q) = network::target_rational(t, &[]) else {
            continue;
        };
        if let Err(e) = pr::certify(&q) {
            sink.push(not_positive_real(
                &q,
                &e,
                t.expr_span,
                item.name_span,
                &item.name,
            ));
        }
    }
}

/// E0300 for the target `name` whose function `q` (written at `span`) is
/// not positive-real: the fact `e` as label and note, its structural cause
/// where one is known, and a hint. One builder for `check` and `synth`.
pub fn not_positive_real(
    q: &crate::algebra::Rational,
    e: &pr::PrError,
    span: crate::source::Span,
    name_span: crate::source::Span,
    name: &str,
) -> Diagnostic {
    let (label, note) = pr::describe(e);
    let hint = match e {
        pr::PrError::NegativeRealPart { .. } => {
            "a passive network dissipates energy at every frequency; raise the damping terms or move the zeros"
        }
        pr::PrError::DegreeDifference { .. } => {
            "springs, dampers and inerters give admittances whose degrees differ by at most one"
        }
        _ => "a passive admittance has no poles or zeros in the right half-plane, and simple jω-axis poles with positive residues",
    };
    let mut d = Diagnostic::error("E0300", "target is not positive-real", span, label);
    if name_span != span {
        d = d.with_secondary(name_span, format!("target `{name}`"));
    }
    d = d.with_note(note);
    if matches!(e, pr::PrError::NegativeRealPart { .. }) {
        if let Some(cause) = pr::structural_cause(q) {
            d = d.with_note(pr::describe(&cause).1);
        }
    }
    d.with_hint(hint)
}

/// What `--expr` text is read as.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExprMode {
    /// A network when it uses elements, `||` or `--`; a target otherwise.
    Auto,
    Network,
    Target,
}

/// The name the `--expr` item gets in the model.
pub const EXPR_ITEM: &str = "expr";

/// Compiles a command-line expression as an item named [`EXPR_ITEM`], in the
/// scope of `context` (a file) or, without one, of `std::layouts` and
/// `std::struts`.
pub fn compile_expr(
    expr: &str,
    context: Option<PathBuf>,
    mode: ExprMode,
    sets: &[String],
) -> Compilation {
    let roots = match context {
        Some(p) => vec![RootSource::Path(p)],
        None => vec![RootSource::Text {
            name: "<prelude>".to_string(),
            path: None,
            text: "use std::layouts::*;\nuse std::struts::*;\n".to_string(),
        }],
    };
    let mut sources = SourceMap::new();
    let mut sink = Sink::new();
    let (mut loaded, root_ids) =
        resolve::load(&mut sources, &roots, LoadOptions::default(), &mut sink);
    // `--set` values become constants in the expression's scope.
    match sets::parse_sets(&mut sources, sets) {
        Ok(assignments) => {
            if let Some(&root) = root_ids.first() {
                for a in assignments {
                    let span = a.name.span.join(a.value.span);
                    loaded[root].ast.items.push(ast::Item {
                        doc: Vec::new(),
                        kind: ast::ItemKind::Const(ast::ConstItem {
                            name: a.name,
                            ty: None,
                            value: ast::Value {
                                span: a.value.span,
                                expr: a.value,
                                at: None,
                                with: Vec::new(),
                            },
                        }),
                        span,
                    });
                }
            }
        }
        Err(d) => sink.extend(d),
    }
    let file = sources.add("<expr>", None, expr.to_string());
    match syntax::parse_expr(file, expr) {
        Ok(e) => {
            let network = match mode {
                ExprMode::Network => true,
                ExprMode::Target => false,
                ExprMode::Auto => looks_like_network(&e),
            };
            let name = ast::Ident {
                name: EXPR_ITEM.to_string(),
                span: e.span,
            };
            let kind = if network {
                ast::ItemKind::Network(ast::NetworkItem {
                    name,
                    params: Vec::new(),
                    body: ast::NetworkBody::Expr(e.clone()),
                })
            } else {
                ast::ItemKind::Target(ast::TargetItem {
                    name,
                    params: Vec::new(),
                    kind: ast::TargetKind::Admittance,
                    kind_span: e.span,
                    expr: e.clone(),
                })
            };
            if let Some(&root) = root_ids.first() {
                loaded[root].ast.items.push(ast::Item {
                    doc: Vec::new(),
                    kind,
                    span: e.span,
                });
            }
        }
        Err(diags) => sink.extend(diags),
    }
    let model = check::check(&mut sources, &loaded, &root_ids, &mut sink);
    finish(sources, model, sink)
}

/// Whether an expression is written as a network (elements, `||`, `--`, levers).
fn looks_like_network(e: &ast::Expr) -> bool {
    fn mentions_s(e: &ast::Expr) -> bool {
        match &e.kind {
            ast::ExprKind::Path(p) => p.len() == 1 && p[0].name == "s",
            ast::ExprKind::Paren(a) | ast::ExprKind::Unary(_, a) => mentions_s(a),
            ast::ExprKind::Chain(first, rest) => {
                mentions_s(first) || rest.iter().any(|(_, x)| mentions_s(x))
            }
            ast::ExprKind::Call(_, args) => args.iter().any(|a| mentions_s(&a.value.expr)),
            _ => false,
        }
    }
    // Networks are calls (not of functions such as exp), names, `||` and `--`,
    // and never mention the Laplace variable `s`.
    let shaped = match &e.kind {
        ast::ExprKind::Chain(_, rest) => rest
            .first()
            .is_some_and(|(op, _)| matches!(op, ast::BinOp::Parallel | ast::BinOp::Series)),
        ast::ExprKind::Call(c, _) => model::Func::by_name(&c.name).is_none(),
        ast::ExprKind::Path(p) => p.len() == 1,
        ast::ExprKind::Paren(inner) => looks_like_network(inner),
        _ => false,
    };
    shaped && !mentions_s(e)
}
