//! Parsed modules → [`Model`]: name resolution across files, parameter kinds
//! and defaults, units converted to SI, dimensions checked, block fields
//! validated against each item kind's schema, cycles between networks found.
//!
//! Invariant: the model holds a valid definition for every item that had no
//! error; an item with errors becomes [`ItemDef::Invalid`], and references to
//! it are not reported again.

mod airframe;
mod blocks;
mod cases;
mod drop;
mod error;
mod expr;
mod fields;
mod net;
mod records;
mod study;
mod target;

use std::collections::HashMap;

use crate::ast;
use crate::diag::{Diagnostic, Sink};
use crate::model::*;
use crate::resolve::Loaded;
use crate::source::{SourceMap, Span};
use crate::units::Dim;

/// Deepest chain of named networks using one another (`N0` uses `N1`,
/// which uses `N2`, …) before E0792.
pub const MAX_NETWORK_NESTING: usize = 256;

pub(crate) use expr::{Ctx, Scope};

/// A network on the cycle-search stack: index, its dependencies, next dependency.
type Frame = (usize, Vec<(ItemId, Span)>, usize);

/// The result of a constant's evaluation.
#[derive(Debug, Clone, Copy)]
enum ConstState {
    Pending,
    Done(f64, Option<Dim>),
    Failed,
}

/// State shared by the checks of one compilation.
pub(crate) struct Checker<'a> {
    pub sources: &'a mut SourceMap,
    pub loaded: &'a [Loaded],
    pub model: Model,
    pub sink: &'a mut Sink,
    /// For each item: (module index, item index in that module's AST).
    origin: Vec<(usize, usize)>,
    /// Parameters of networks and targets, known before their bodies are checked.
    pub sigs: HashMap<ItemId, Vec<ParamDef>>,
    consts: HashMap<ItemId, ConstState>,
}

/// Checks every loaded module; `roots` are indices into `loaded`.
pub fn check(
    sources: &mut SourceMap,
    loaded: &[Loaded],
    roots: &[usize],
    sink: &mut Sink,
) -> Model {
    let mut c = Checker {
        sources,
        loaded,
        model: Model::default(),
        sink,
        origin: Vec::new(),
        sigs: HashMap::new(),
        consts: HashMap::new(),
    };
    c.collect_items();
    c.model.roots = roots.iter().map(|&r| ModuleId(r as u32)).collect();
    c.resolve_imports();
    c.collect_signatures();
    let order = [
        ItemKindName::Const,
        ItemKindName::Network,
        ItemKindName::Target,
        ItemKindName::Tyre,
        ItemKindName::Road,
        ItemKindName::Airframe,
        ItemKindName::Landing,
        ItemKindName::Gear,
        ItemKindName::Aircraft,
        ItemKindName::DropTest,
        ItemKindName::Study,
    ];
    for kind in order {
        for i in 0..c.model.items.len() {
            let id = ItemId(i as u32);
            if c.model.item(id).def.kind() == kind {
                c.check_item(id);
            }
        }
    }
    c.find_network_cycles();
    c.invalidate_dangling();
    c.model
}

fn kind_of(kind: &ast::ItemKind) -> Option<ItemKindName> {
    Some(match kind {
        ast::ItemKind::Use(_) => return None,
        ast::ItemKind::Const(_) => ItemKindName::Const,
        ast::ItemKind::Network(_) => ItemKindName::Network,
        ast::ItemKind::Target(_) => ItemKindName::Target,
        ast::ItemKind::Tyre(_) => ItemKindName::Tyre,
        ast::ItemKind::Road(_) => ItemKindName::Road,
        ast::ItemKind::Block(b) => match b.kind {
            ast::BlockKind::Airframe => ItemKindName::Airframe,
            ast::BlockKind::Gear => ItemKindName::Gear,
            ast::BlockKind::Aircraft => ItemKindName::Aircraft,
            ast::BlockKind::Landing => ItemKindName::Landing,
            ast::BlockKind::DropTest => ItemKindName::DropTest,
            ast::BlockKind::Study => ItemKindName::Study,
        },
    })
}

impl Checker<'_> {
    /// The AST of an item.
    pub fn ast(&self, id: ItemId) -> &ast::Item {
        let (m, i) = self.origin[id.0 as usize];
        &self.loaded[m].ast.items[i]
    }

    /// The loaded module an item comes from.
    pub fn loaded_of(&self, id: ItemId) -> &Loaded {
        &self.loaded[self.origin[id.0 as usize].0]
    }

    pub fn report(&mut self, d: Diagnostic) {
        self.sink.push(d);
    }

    fn collect_items(&mut self) {
        for (mi, m) in self.loaded.iter().enumerate() {
            let mut module = Module {
                name: m.name.clone(),
                file: m.file,
                items: Default::default(),
                imports: Default::default(),
            };
            for (ii, item) in m.ast.items.iter().enumerate() {
                let (Some(name), Some(kind)) = (item.kind.name(), kind_of(&item.kind)) else {
                    continue;
                };
                if let Some(prev) = module.items.get(&name.name) {
                    let prev_span = self.model.item(*prev).name_span;
                    self.sink
                        .push(error::duplicate(&name.name, name.span, prev_span));
                    continue;
                }
                let id = ItemId(self.model.items.len() as u32);
                self.model.items.push(Item {
                    name: name.name.clone(),
                    name_span: name.span,
                    span: item.span,
                    doc: item.doc.clone(),
                    module: ModuleId(mi as u32),
                    def: ItemDef::Invalid(kind),
                });
                self.origin.push((mi, ii));
                module.items.insert(name.name.clone(), id);
            }
            self.model.modules.push(module);
        }
    }

    fn resolve_imports(&mut self) {
        for (mi, m) in self.loaded.iter().enumerate() {
            for imp in &m.imports {
                let ast::ItemKind::Use(u) = &m.ast.items[imp.item_index].kind else {
                    continue;
                };
                let use_span = m.ast.items[imp.item_index].span;
                let target = self.model.modules[imp.module].clone();
                let bring = |c: &mut Self, name: &ast::Ident, alias: Option<&ast::Ident>| {
                    let Some(&id) = target.items.get(&name.name) else {
                        let mut d = Diagnostic::error(
                            "E0107",
                            "name not exported",
                            name.span,
                            format!("`{}` has no item `{}`", target.name, name.name),
                        );
                        if let Some(s) = crate::diag::did_you_mean(
                            &name.name,
                            target.items.keys().map(String::as_str),
                        ) {
                            d = d.with_hint(format!("did you mean `{s}`?"));
                        }
                        c.sink.push(d);
                        return;
                    };
                    let local = alias.unwrap_or(name);
                    c.add_import(mi, &local.name, id, local.span, true);
                };
                match (&imp.single, &u.names) {
                    (Some(single), _) => bring(self, single, None),
                    (None, ast::UseNames::List(names)) => {
                        for n in names {
                            bring(self, &n.name, n.alias.as_ref());
                        }
                    }
                    (None, ast::UseNames::Glob(_) | ast::UseNames::Path) => {
                        for (name, &id) in &target.items {
                            self.add_import(mi, name, id, use_span, false);
                        }
                    }
                }
            }
        }
    }

    /// Adds `name → id` to a module's imports. Explicit imports that clash
    /// with another name are errors; glob imports yield to local items.
    fn add_import(&mut self, module: usize, name: &str, id: ItemId, span: Span, explicit: bool) {
        let m = &self.model.modules[module];
        if let Some(&local) = m.items.get(name) {
            if explicit && local != id {
                let prev = self.model.item(local).name_span;
                self.sink.push(error::duplicate(name, span, prev));
            }
            return;
        }
        if let Some(&(prev, prev_span)) = m.imports.get(name) {
            if prev != id && explicit {
                self.sink.push(error::duplicate(name, span, prev_span));
            }
            if !explicit {
                if prev != id {
                    // Two globs bring different items of one name: the first is kept.
                    let (a, b) = (self.model.item(prev), self.model.item(id));
                    let (ma, mb) = (
                        self.model.module(a.module).name.clone(),
                        self.model.module(b.module).name.clone(),
                    );
                    self.sink.push(
                        Diagnostic::warning(
                            "W0003",
                            "ambiguous glob import",
                            span,
                            format!("`{name}` is also in `{mb}`"),
                        )
                        .with_secondary(prev_span, format!("`{name}` from `{ma}` is the one used"))
                        .with_hint(format!(
                            "import it by name, e.g. `use {mb}::{{{name} as {name}_2}};`"
                        )),
                    );
                }
                return;
            }
        }
        self.model.modules[module]
            .imports
            .insert(name.to_string(), (id, span));
    }

    fn collect_signatures(&mut self) {
        for i in 0..self.model.items.len() {
            let id = ItemId(i as u32);
            let params = match &self.ast(id).kind {
                ast::ItemKind::Network(n) => Some(n.params.clone()),
                ast::ItemKind::Target(t) => Some(t.params.clone()),
                _ => None,
            };
            if let Some(params) = params {
                let module = self.model.item(id).module;
                if let Some(sig) = self.params(&params, module) {
                    self.sigs.insert(id, sig);
                }
            }
        }
    }

    fn check_item(&mut self, id: ItemId) {
        let item = self.ast(id).clone();
        let module = self.model.item(id).module;
        let def = match &item.kind {
            ast::ItemKind::Use(_) => return,
            ast::ItemKind::Const(_) => {
                self.const_value(id);
                return;
            }
            ast::ItemKind::Network(n) => self.network(id, n, module).map(ItemDef::Network),
            ast::ItemKind::Target(t) => self.target(id, t, module).map(ItemDef::Target),
            ast::ItemKind::Tyre(p) => self.tyre(id, p).map(ItemDef::Tyre),
            ast::ItemKind::Road(p) => self.road(id, p).map(ItemDef::Road),
            ast::ItemKind::Block(b) => match b.kind {
                ast::BlockKind::Airframe => self.airframe(b, module).map(ItemDef::Airframe),
                ast::BlockKind::Gear => self.gear(b, module).map(ItemDef::Gear),
                ast::BlockKind::Aircraft => self.aircraft(b, module).map(ItemDef::Aircraft),
                ast::BlockKind::Landing => self.landing(b, module).map(ItemDef::Landing),
                ast::BlockKind::DropTest => self.drop_test(b, module).map(ItemDef::DropTest),
                ast::BlockKind::Study => self.study(id, b, module).map(ItemDef::Study),
            },
        };
        if let Some(def) = def {
            self.model.items[id.0 as usize].def = def;
        }
    }

    /// Evaluates, deepest first, the constants that constant `id` names
    /// (and the ones they name), with an explicit stack: a chain of
    /// definitions written in reverse order (`const c0 = c1 + 1; const c1 =
    /// c2 + 1; …`) is then evaluated one link at a time instead of by a
    /// recursion as deep as the chain. A cycle is reported (E0105) at the
    /// constant the walk meets again, as the evaluation in source order
    /// would meet it; that constant's own value is still checked, for its
    /// other errors.
    fn consts_it_needs_first(&mut self, id: ItemId) {
        // (constant, whether its dependencies have been pushed already)
        let mut stack = vec![(id, false)];
        let mut expanded: std::collections::HashSet<ItemId> = Default::default();
        let mut finished: std::collections::HashSet<ItemId> = Default::default();
        while let Some((c, deps_pushed)) = stack.pop() {
            if deps_pushed {
                finished.insert(c);
                if c == id {
                    continue;
                }
                if matches!(self.consts.get(&c), Some(ConstState::Failed)) {
                    // Closed a cycle: checked for its other errors, still failed.
                    self.const_body(c);
                } else {
                    self.const_value(c);
                }
                continue;
            }
            if c != id && self.consts.contains_key(&c) {
                continue;
            }
            if !expanded.insert(c) {
                if !finished.contains(&c) {
                    // `c` is on the current path: a cycle closes here.
                    self.cyclic(c);
                }
                continue;
            }
            stack.push((c, true));
            let deps = self.const_refs(c);
            stack.extend(deps.into_iter().rev().map(|d| (d, false)));
        }
    }

    /// The constants constant `id`'s value names, in source order.
    fn const_refs(&self, id: ItemId) -> Vec<ItemId> {
        let ast::ItemKind::Const(c) = &self.ast(id).kind else {
            return Vec::new();
        };
        let module = self.model.module(self.model.item(id).module);
        let mut paths: Vec<&ast::Ident> = Vec::new();
        let mut todo: Vec<&ast::Expr> = Vec::new();
        c.value.exprs(&mut |e| todo.push(e));
        while let Some(e) = todo.pop() {
            match &e.kind {
                ast::ExprKind::Path(segs) if segs.len() == 1 => paths.push(&segs[0]),
                ast::ExprKind::Unary(_, x) | ast::ExprKind::Paren(x) => todo.push(x),
                ast::ExprKind::Chain(first, rest) => {
                    todo.push(first);
                    todo.extend(rest.iter().map(|(_, x)| x));
                }
                ast::ExprKind::Compare(xs, _) | ast::ExprKind::Tuple(xs) => todo.extend(xs),
                ast::ExprKind::Call(_, args) => {
                    for a in args {
                        a.value.exprs(&mut |x| todo.push(x));
                    }
                }
                ast::ExprKind::List(values) => {
                    for v in values {
                        v.exprs(&mut |x| todo.push(x));
                    }
                }
                _ => {}
            }
        }
        paths.sort_by_key(|p| p.span.start);
        let mut out: Vec<ItemId> = Vec::new();
        let mut seen = std::collections::HashSet::new();
        for p in paths {
            if let Some(dep) = module.lookup(&p.name) {
                if self.ast_kind_is_const(dep) == Some(true) && seen.insert(dep) {
                    out.push(dep);
                }
            }
        }
        out
    }

    /// Whether item `id` is a constant (`None` when it has no syntax here).
    fn ast_kind_is_const(&self, id: ItemId) -> Option<bool> {
        let (m, i) = *self.origin.get(id.0 as usize)?;
        let item = self.loaded.get(m)?.ast.items.get(i)?;
        Some(matches!(item.kind, ast::ItemKind::Const(_)))
    }

    /// The value of a constant, evaluated once; cycles are reported.
    pub fn const_value(&mut self, id: ItemId) -> Option<(f64, Option<Dim>)> {
        match self.consts.get(&id).copied() {
            Some(ConstState::Done(v, d)) => return Some((v, d)),
            Some(ConstState::Failed) => return None,
            Some(ConstState::Pending) => {
                self.cyclic(id);
                return None;
            }
            None => {}
        }
        self.consts_it_needs_first(id);
        match self.consts.get(&id).copied() {
            Some(ConstState::Done(v, d)) => return Some((v, d)),
            Some(ConstState::Failed) => {
                // A cycle through `id` itself: its value is still checked.
                self.const_body(id);
                return None;
            }
            _ => {}
        }
        self.consts.insert(id, ConstState::Pending);
        let result = self.const_body(id);
        if matches!(self.consts.get(&id), Some(ConstState::Failed)) {
            return None;
        }
        match result {
            Some((v, d)) => {
                self.consts.insert(id, ConstState::Done(v, d));
                self.model.items[id.0 as usize].def = ItemDef::Const(ConstDef { value: v, dim: d });
                Some((v, d))
            }
            None => {
                self.consts.insert(id, ConstState::Failed);
                None
            }
        }
    }

    /// E0105 at constant `id`, which depends on itself; it is marked failed.
    fn cyclic(&mut self, id: ItemId) {
        let item = self.model.item(id);
        self.sink.push(
            Diagnostic::error(
                "E0105",
                "cyclic definition",
                item.name_span,
                format!("`{}` depends on itself", item.name),
            )
            .with_hint("a constant cannot be defined in terms of itself"),
        );
        self.consts.insert(id, ConstState::Failed);
    }

    /// Checks the value of constant `id` (its state is managed by the caller).
    fn const_body(&mut self, id: ItemId) -> Option<(f64, Option<Dim>)> {
        let ast::ItemKind::Const(c) = self.ast(id).kind.clone() else {
            return None;
        };
        let module = self.model.item(id).module;
        let scope = Scope {
            module,
            ctx: Ctx::Const,
        };
        let result = self.expr(&c.value.expr, &scope).and_then(|e| {
            let want = match &c.ty {
                Some(t) => Some(self.type_dim(t)?),
                None => None,
            };
            if let Some((dim, _)) = want {
                self.expect_dim(
                    &e,
                    dim,
                    &format!("the constant `{}`", c.name.name),
                    c.name.span,
                )?;
            }
            let dim = want.map(|(d, _)| d).or(e.dim);
            let v = self.constant(&e)?;
            Some((v, dim))
        });
        result
    }

    fn find_network_cycles(&mut self) {
        let n = self.model.items.len();
        // 0 = unvisited, 1 = on the stack, 2 = done.
        let mut state = vec![0u8; n];
        let mut reported = false;
        let mut cyclic: Vec<usize> = Vec::new();
        for start in 0..n {
            if state[start] != 0 || self.model.network(ItemId(start as u32)).is_none() {
                continue;
            }
            let mut stack: Vec<Frame> = Vec::new();
            let deps = self.instance_deps(ItemId(start as u32));
            stack.push((start, deps, 0));
            state[start] = 1;
            while let Some(top) = stack.len().checked_sub(1) {
                let (node, pos) = (stack[top].0, stack[top].2);
                if pos < stack[top].1.len() {
                    let (dep, span) = stack[top].1[pos];
                    stack[top].2 += 1;
                    let d = dep.0 as usize;
                    if state[d] == 1 && !reported {
                        let members: Vec<usize> = stack
                            .iter()
                            .map(|(i, _, _)| *i)
                            .skip_while(|i| *i != d)
                            .collect();
                        let cycle: Vec<String> = members
                            .iter()
                            .map(|i| self.model.items[*i].name.clone())
                            .collect();
                        cyclic.extend(members);
                        let from = self.model.items[node].name.clone();
                        self.sink.push(
                            Diagnostic::error(
                                "E0105",
                                "cyclic definition",
                                span,
                                format!("`{from}` uses `{}` here", self.model.items[d].name),
                            )
                            .with_secondary(self.model.items[d].name_span, "which is defined here")
                            .with_note(format!(
                                "cycle: {} -> {}",
                                cycle.join(" -> "),
                                self.model.items[d].name
                            ))
                            .with_hint("a network cannot contain itself; break the cycle"),
                        );
                        reported = true;
                    } else if state[d] == 0 {
                        state[d] = 1;
                        let deps = self.instance_deps(dep);
                        stack.push((d, deps, 0));
                    }
                } else {
                    state[node] = 2;
                    stack.pop();
                }
            }
        }
        // A cyclic network has no finite admittance: its definition is invalid.
        for i in cyclic {
            self.model.items[i].def = ItemDef::Invalid(ItemKindName::Network);
        }
        self.limit_network_nesting();
    }

    /// E0792 for a named network that uses others nested more than
    /// [`MAX_NETWORK_NESTING`] deep (`N0` uses `N1`, which uses `N2`, …);
    /// it and every network using it become invalid, so that no later stage
    /// recurses along such a chain. Depths are found in one post-order walk
    /// with an explicit stack (the model is a DAG once cycles are removed).
    fn limit_network_nesting(&mut self) {
        let n = self.model.items.len();
        let mut depth: Vec<usize> = vec![0; n];
        let mut visiting = vec![false; n];
        let mut over: Vec<usize> = Vec::new();
        for start in 0..n {
            if depth[start] != 0 || self.model.network(ItemId(start as u32)).is_none() {
                continue;
            }
            // (network, its dependencies, whether they were pushed)
            let mut stack = vec![(start, false)];
            while let Some((node, pushed)) = stack.pop() {
                let deps = self.instance_deps(ItemId(node as u32));
                if pushed {
                    let below = deps
                        .iter()
                        .map(|(d, _)| depth[d.0 as usize])
                        .max()
                        .unwrap_or(0);
                    depth[node] = below + 1;
                    if depth[node] == MAX_NETWORK_NESTING + 1 {
                        over.push(node);
                    }
                    continue;
                }
                if depth[node] != 0 || visiting[node] {
                    // Done, or on the path: a second cycle, reported or not,
                    // must not loop the walk.
                    continue;
                }
                visiting[node] = true;
                stack.push((node, true));
                for (d, _) in deps {
                    if depth[d.0 as usize] == 0 && self.model.network(d).is_some() {
                        stack.push((d.0 as usize, false));
                    }
                }
            }
        }
        for &i in &over {
            let item = &self.model.items[i];
            self.sink.push(
                Diagnostic::error(
                    "E0792",
                    "networks nest too deeply",
                    item.name_span,
                    format!(
                        "`{}` uses named networks nested {} levels deep",
                        item.name,
                        MAX_NETWORK_NESTING + 1
                    ),
                )
                .with_note(format!(
                    "a named network may use others (which use others, ...) at most {MAX_NETWORK_NESTING} levels deep"
                ))
                .with_hint("write a few levels of the chain as one network"),
            );
        }
        for (i, d) in depth.iter().enumerate() {
            if *d > MAX_NETWORK_NESTING {
                self.model.items[i].def = ItemDef::Invalid(ItemKindName::Network);
            }
        }
    }

    /// Restores the invariant of [`crate::model::Id`]: an item that refers
    /// (directly or through others) to an item whose definition had errors
    /// is marked invalid too. Its errors are already reported; this only
    /// keeps later stages from meeting an id with no definition.
    fn invalidate_dangling(&mut self) {
        let items = &mut self.model.items;
        let mut users: Vec<Vec<usize>> = vec![Vec::new(); items.len()];
        for (i, it) in items.iter().enumerate() {
            for r in it.def.references() {
                users[r.0 as usize].push(i);
            }
        }
        let mut stack: Vec<usize> = (0..items.len())
            .filter(|&i| matches!(items[i].def, ItemDef::Invalid(_)))
            .collect();
        while let Some(i) = stack.pop() {
            for &u in &users[i] {
                if !matches!(items[u].def, ItemDef::Invalid(_)) {
                    items[u].def = ItemDef::Invalid(items[u].def.kind());
                    stack.push(u);
                }
            }
        }
    }

    fn instance_deps(&self, id: ItemId) -> Vec<(ItemId, Span)> {
        fn walk(net: &Net, out: &mut Vec<(ItemId, Span)>) {
            match &net.kind {
                NetKind::Instance { network, .. } => out.push((network.item(), net.span)),
                NetKind::Lever { inner, .. } => walk(inner, out),
                NetKind::Series(v) | NetKind::Parallel(v) => v.iter().for_each(|n| walk(n, out)),
                NetKind::Netlist(nl) => {
                    for e in &nl.edges {
                        if let EdgeKind::Element(n, _, _) = &e.kind {
                            walk(n, out);
                        }
                    }
                }
                _ => {}
            }
        }
        let mut out = Vec::new();
        if let Some(n) = self.model.network(id) {
            walk(&n.body, &mut out);
        }
        out
    }
}
