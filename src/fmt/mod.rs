//! Canonical formatting: [`crate::ast::File`] + comments → text. Idempotent:
//! formatting formatted text changes nothing. Comments are kept; a comment
//! inside an expression moves to the line before the statement.

mod expr;

use crate::ast::*;
use crate::diag::{render_human, RenderStyle, Sink};
use crate::source::{SourceMap, Span};
use crate::syntax::comments::{self, Comment};

/// A parameter type as canonical text (`N*s^2/m^2`).
pub fn type_text(t: &TypeExpr) -> String {
    expr::type_expr(t)
}

/// Lines longer than this are broken where the printer knows how.
pub const WIDTH: usize = 100;

/// Formats a source text; on syntax errors returns the rendered diagnostics.
pub fn format_source(name: &str, text: &str) -> Result<String, String> {
    let mut map = SourceMap::new();
    format_in(&mut map, name, text).map_err(|diags| render_human(&diags, &map, RenderStyle::Plain))
}

/// Formats a source text added to `map`; on syntax errors returns them.
pub fn format_in(
    map: &mut SourceMap,
    name: &str,
    text: &str,
) -> Result<String, Vec<crate::diag::Diagnostic>> {
    let file = map.add(name, None, text.to_string());
    let mut sink = Sink::new();
    let ast = crate::syntax::parse(file, text, &mut sink);
    if sink.has_errors() {
        return Err(sink.into_sorted());
    }
    Ok(format_file(&ast, text))
}

/// Formats a parsed file whose source is `text`.
pub fn format_file(file: &File, text: &str) -> String {
    let mut p = Printer {
        out: String::new(),
        text,
        comments: comments::scan(text),
        next: 0,
        indent: 0,
    };
    let mut prev: Option<&Item> = None;
    for item in &file.items {
        if let Some(prev) = prev {
            let both_short = is_one_liner(prev) && is_one_liner(item) && same_kind(prev, item);
            if !both_short || p.blank_between(prev.span.end as usize, item.span.start as usize) {
                p.out.push('\n');
            }
        }
        // Comments inside a one-line item move to the line before it.
        p.comments_before(item_head(item));
        p.item(item);
        p.trailing(item.span.end as usize);
        prev = Some(item);
    }
    p.comments_before(usize::MAX);
    let mut out = p.out.trim_end().to_string();
    out.push('\n');
    if out.trim().is_empty() {
        return String::new();
    }
    out
}

/// Where an item's own text ends: its body's `{` for block items, else its end.
fn item_head(item: &Item) -> usize {
    let pos = match &item.kind {
        ItemKind::Block(b) => b.body.span.start,
        ItemKind::Tyre(p) | ItemKind::Road(p) => match &p.body {
            PropBody::Block(b) => b.span.start,
            PropBody::File(_) => item.span.end,
        },
        ItemKind::Network(n) => match &n.body {
            NetworkBody::Netlist(nl) => nl.span.start,
            NetworkBody::Expr(_) => item.span.end,
        },
        _ => item.span.end,
    };
    pos as usize
}

fn is_one_liner(item: &Item) -> bool {
    item.doc.is_empty() && matches!(item.kind, ItemKind::Use(_) | ItemKind::Const(_))
}

fn same_kind(a: &Item, b: &Item) -> bool {
    std::mem::discriminant(&a.kind) == std::mem::discriminant(&b.kind)
}

pub(crate) struct Printer<'t> {
    out: String,
    text: &'t str,
    comments: Vec<Comment>,
    next: usize,
    indent: usize,
}

impl Printer<'_> {
    fn pad(&mut self) {
        for _ in 0..self.indent {
            self.out.push_str("    ");
        }
    }

    fn line(&mut self, s: &str) {
        self.pad();
        self.out.push_str(s);
        self.out.push('\n');
    }

    fn blank_between(&self, a: usize, b: usize) -> bool {
        let (a, b) = (a.min(self.text.len()), b.min(self.text.len()));
        if a >= b {
            return false;
        }
        // A blank line is a whole line of whitespace between two newlines.
        let segments: Vec<&str> = self.text[a..b].split('\n').collect();
        segments.len() > 2
            && segments[1..segments.len() - 1]
                .iter()
                .any(|l| l.trim().is_empty())
    }

    /// Emits, on their own lines, the comments that start before `pos`.
    fn comments_before(&mut self, pos: usize) {
        let mut last_end = None;
        while let Some(c) = self.comments.get(self.next) {
            if c.start >= pos {
                break;
            }
            let c = c.clone();
            self.next += 1;
            if !self.out.is_empty() && !self.out.ends_with('\n') {
                self.out.push('\n');
            }
            last_end = Some(c.end);
            // Keep one blank line before a comment that had one.
            if c.own_line
                && self.had_blank_before(c.start)
                && !self.out.is_empty()
                && !self.out.ends_with("\n\n")
                && !self.out.ends_with("{\n")
            {
                self.out.push('\n');
            }
            for (i, l) in c.text.lines().enumerate() {
                if i == 0 {
                    self.pad();
                }
                self.out.push_str(l.trim_end());
                self.out.push('\n');
            }
        }
        // Keep one blank line between a comment and the node after it.
        if let Some(end) = last_end {
            if pos != usize::MAX && self.blank_between(end, pos) {
                self.out.push('\n');
            }
        }
    }

    fn had_blank_before(&self, pos: usize) -> bool {
        let before = &self.text[..pos.min(self.text.len())];
        let mut lines = before.rsplit('\n');
        lines.next();
        lines.next().is_some_and(|l| l.trim().is_empty()) && before.contains('\n')
    }

    /// Appends comments that start on the same source line as `end` to the last line.
    fn trailing(&mut self, end: usize) {
        while let Some(c) = self.comments.get(self.next) {
            let between = self.text.get(end.min(c.start)..c.start).unwrap_or("\n");
            // Only separators may stand between a node and its trailing comment.
            let separators_only = between
                .chars()
                .all(|ch| ch.is_whitespace() || ch == ',' || ch == ';');
            if c.start < end
                || c.own_line
                || !separators_only
                || between.contains('\n')
                || c.text.contains('\n')
            {
                break;
            }
            let c = c.clone();
            self.next += 1;
            if self.out.ends_with('\n') {
                self.out.pop();
            }
            self.out.push(' ');
            self.out.push_str(&c.text);
            self.out.push('\n');
        }
    }

    fn docs(&mut self, doc: &[String]) {
        for d in doc {
            if d.is_empty() {
                self.line("///");
            } else {
                self.line(&format!("/// {d}"));
            }
        }
    }

    fn item(&mut self, item: &Item) {
        self.docs(&item.doc);
        match &item.kind {
            ItemKind::Use(u) => {
                let src = match &u.source {
                    UseSource::Module(segs) => segs
                        .iter()
                        .map(|s| s.name.as_str())
                        .collect::<Vec<_>>()
                        .join("::"),
                    UseSource::File(s) => expr::string_lit(&s.value),
                };
                let names = match &u.names {
                    UseNames::Path => String::new(),
                    UseNames::Glob(_) => "::*".to_string(),
                    UseNames::List(names) => {
                        let list: Vec<String> = names
                            .iter()
                            .map(|n| match &n.alias {
                                Some(a) => format!("{} as {}", n.name.name, a.name),
                                None => n.name.name.clone(),
                            })
                            .collect();
                        format!("::{{{}}}", list.join(", "))
                    }
                };
                self.line(&format!("use {src}{names};"));
            }
            ItemKind::Const(c) => {
                let ty =
                    c.ty.as_ref()
                        .map(|t| format!(": {}", expr::type_expr(t)))
                        .unwrap_or_default();
                let v = expr::value(&c.value);
                self.line(&format!("const {}{ty} = {v};", c.name.name));
            }
            ItemKind::Network(n) => {
                let head = format!("network {}", n.name.name);
                match &n.body {
                    NetworkBody::Expr(e) => {
                        let body = expr::expr(e);
                        let long_tail = match expr::broken_call(e, self.indent) {
                            Some(b) => format!(" = {b};"),
                            None => format!(" =\n    {body};"),
                        };
                        self.signature(&head, &n.params, &format!(" = {body};"), &long_tail);
                    }
                    NetworkBody::Netlist(nl) => {
                        let tail = format!(
                            " between {}, {} {{",
                            nl.terminals[0].name, nl.terminals[1].name
                        );
                        self.signature(&head, &n.params, &tail, &tail);
                        self.indent += 1;
                        let mut prev: Option<Span> = None;
                        for e in &nl.edges {
                            if let Some(p) = prev {
                                if self.blank_between(p.end as usize, e.span.start as usize) {
                                    self.out.push('\n');
                                }
                            }
                            self.comments_before(e.span.end as usize);
                            self.docs(&e.doc);
                            let line = format!(
                                "{} from {} to {};",
                                expr::expr(&e.element),
                                node_ref(&e.from),
                                node_ref(&e.to)
                            );
                            self.line(&line);
                            self.trailing(e.span.end as usize);
                            prev = Some(e.span);
                        }
                        self.comments_before(nl.span.end.saturating_sub(1) as usize);
                        self.indent -= 1;
                        self.line("}");
                    }
                }
            }
            ItemKind::Target(t) => {
                let kind = match t.kind {
                    TargetKind::Admittance => "admittance",
                    TargetKind::Impedance => "impedance",
                };
                let body = expr::expr(&t.expr);
                let head = format!("target {}", t.name.name);
                self.signature(
                    &head,
                    &t.params,
                    &format!(" = {kind} {body};"),
                    &format!(" =\n    {kind} {body};"),
                );
            }
            ItemKind::Tyre(p) | ItemKind::Road(p) => {
                let kw = if matches!(item.kind, ItemKind::Tyre(_)) {
                    "tyre"
                } else {
                    "road"
                };
                match &p.body {
                    PropBody::File(s) => self.line(&format!(
                        "{kw} {} = {};",
                        p.name.name,
                        expr::string_lit(&s.value)
                    )),
                    PropBody::Block(b) => {
                        self.line(&format!("{kw} {} {{", p.name.name));
                        self.block_body(b);
                        self.line("}");
                    }
                }
            }
            ItemKind::Block(b) => {
                self.line(&format!("{} {} {{", b.kind.keyword(), b.name.name));
                self.block_body(&b.body);
                self.line("}");
            }
        }
    }

    /// Prints `head(params)tail`, breaking parameters one per line when long or documented.
    fn signature(&mut self, head: &str, params: &[Param], tail: &str, long_tail: &str) {
        let plist: Vec<String> = params.iter().map(expr::param).collect();
        let has_docs = params.iter().any(|p| !p.doc.is_empty());
        let sig = if params.is_empty() {
            head.to_string()
        } else {
            format!("{head}({})", plist.join(", "))
        };
        let one = format!("{sig}{tail}");
        let pad = self.indent * 4;
        if !has_docs && !one.contains('\n') && pad + one.len() <= WIDTH {
            self.line(&one);
            return;
        }
        if !has_docs && pad + sig.len() <= WIDTH {
            for l in format!("{sig}{long_tail}").lines() {
                self.line(l);
            }
            return;
        }
        self.line(&format!("{head}("));
        self.indent += 1;
        for p in params {
            self.comments_before(p.span.end as usize);
            self.docs(&p.doc);
            self.line(&format!("{},", expr::param(p)));
            self.trailing(p.span.end as usize);
        }
        self.indent -= 1;
        let close = format!("){tail}");
        if pad + close.len() <= WIDTH && !close.contains('\n') {
            self.line(&close);
        } else {
            for l in format!("){long_tail}").lines() {
                self.line(l);
            }
        }
    }

    fn block_body(&mut self, b: &Block) {
        self.indent += 1;
        let mut prev: Option<Span> = None;
        for e in &b.entries {
            if let Some(p) = prev {
                if self.blank_between(p.end as usize, e.span.start as usize) {
                    self.out.push('\n');
                }
            }
            let head = match &e.kind {
                EntryKind::Block(b) => b.body.span.start,
                _ => e.span.end,
            };
            self.comments_before(head as usize);
            self.docs(&e.doc);
            self.entry(e);
            self.trailing(e.span.end as usize);
            prev = Some(e.span);
        }
        self.comments_before(b.span.end.saturating_sub(1) as usize);
        self.indent -= 1;
    }

    fn entry(&mut self, e: &Entry) {
        match &e.kind {
            EntryKind::Field(f) => {
                let v = expr::value(&f.value);
                let one = format!("{} = {v};", f.key.name);
                if self.indent * 4 + one.len() <= WIDTH {
                    self.line(&one);
                } else if let Some((open, close, items)) = expr::list_items(&f.value) {
                    self.line(&format!("{} = {open}", f.key.name));
                    self.indent += 1;
                    for it in items {
                        self.line(&format!("{it},"));
                    }
                    self.indent -= 1;
                    self.line(&format!("{close}{};", expr::value_suffix(&f.value)));
                } else if let Some(b) = expr::broken_value(&f.value, self.indent) {
                    self.pad();
                    self.out.push_str(&format!("{} = {b};\n", f.key.name));
                } else {
                    self.line(&one);
                }
            }
            EntryKind::Block(b) => {
                let name = b
                    .name
                    .as_ref()
                    .map(|n| format!(" {}", n.name))
                    .unwrap_or_default();
                self.line(&format!("{}{name} {{", b.kind.name));
                self.block_body(&b.body);
                self.line("}");
            }
            EntryKind::Vary(v) => {
                let names: Vec<&str> = v.names.iter().map(|n| n.name.as_str()).collect();
                let mut s = format!(
                    "vary {} in {} .. {}",
                    names.join(", "),
                    expr::expr(&v.lo),
                    expr::expr(&v.hi)
                );
                if let Some(st) = &v.start {
                    s.push_str(&format!(" start {}", expr::expr(st)));
                }
                if let Some(p) = &v.points {
                    s.push_str(&format!(" points {}", expr::expr(p)));
                }
                if v.log.is_some() {
                    s.push_str(" log");
                }
                s.push(';');
                self.line(&s);
            }
            EntryKind::SubjectTo(x) => self.line(&format!("subject to {};", expr::expr(x))),
            EntryKind::Minimize(x) => self.line(&format!("minimize {};", expr::expr(x))),
        }
    }
}

fn node_ref(n: &NodeRef) -> String {
    match n {
        NodeRef::Node(i) => i.name.clone(),
        NodeRef::Pair(a, b, _) => format!("({}, {})", a.name, b.name),
    }
}
