//! Expressions as canonical text: the parentheses the author wrote, spaces
//! around infix operators except `^`, units written compactly.

use crate::ast::*;

/// An expression.
pub fn expr(e: &Expr) -> String {
    match &e.kind {
        ExprKind::Quantity(n, u) => quantity(n, u.as_ref(), ""),
        ExprKind::Imaginary(n, u) => quantity(n, u.as_ref(), "j"),
        ExprKind::Bool(b) => b.to_string(),
        ExprKind::Str(s) => string_lit(s),
        ExprKind::Path(segs) => segs
            .iter()
            .map(|s| s.name.as_str())
            .collect::<Vec<_>>()
            .join("."),
        ExprKind::Call(c, args) => {
            let a: Vec<String> = args
                .iter()
                .map(|a| match &a.name {
                    Some(n) => format!("{} = {}", n.name, value(&a.value)),
                    None => value(&a.value),
                })
                .collect();
            format!("{}({})", c.name, a.join(", "))
        }
        ExprKind::Unary(op, x) => {
            let sign = if *op == UnOp::Neg { "-" } else { "+" };
            let operand = expr(x);
            // `- -3`, not `--3`: `--` is the series operator, and a space keeps
            // the tree (no parentheses are added).
            if operand.starts_with(['-', '+']) {
                format!("{sign} {operand}")
            } else {
                format!("{sign}{operand}")
            }
        }
        ExprKind::Chain(first, rest) => {
            // One pass over the operands, so that a long chain costs neither
            // stack nor quadratic copying.
            let mut s = String::new();
            let mut prev = &**first;
            for (op, x) in rest {
                if *op == BinOp::Pow {
                    // `(2 m)^2`: without parentheses `2 m^2` would read as the unit m².
                    match &prev.kind {
                        ExprKind::Quantity(_, Some(_)) | ExprKind::Imaginary(..) => {
                            s.push('(');
                            s.push_str(&expr(prev));
                            s.push(')');
                        }
                        _ => s.push_str(&expr(prev)),
                    }
                    s.push('^');
                } else {
                    s.push_str(&expr(prev));
                    s.push(' ');
                    s.push_str(op.symbol());
                    s.push(' ');
                }
                prev = x;
            }
            s.push_str(&expr(prev));
            s
        }
        ExprKind::Compare(ops, cmps) => {
            let mut s = expr(&ops[0]);
            for (o, c) in ops[1..].iter().zip(cmps) {
                s.push_str(&format!(" {} {}", c.symbol(), expr(o)));
            }
            s
        }
        ExprKind::Paren(x) => format!("({})", expr(x)),
        ExprKind::Tuple(items) => format!(
            "({})",
            items.iter().map(expr).collect::<Vec<_>>().join(", ")
        ),
        ExprKind::List(items) => format!(
            "[{}]",
            items.iter().map(value).collect::<Vec<_>>().join(", ")
        ),
    }
}

fn quantity(n: &Number, u: Option<&Unit>, suffix: &str) -> String {
    match u {
        Some(u) => format!("{}{suffix} {}", n.text, unit(u)),
        None => format!("{}{suffix}", n.text),
    }
}

/// A unit: `N*s^2/m^2`.
pub fn unit(u: &Unit) -> String {
    let mut s = String::new();
    for (i, f) in u.factors.iter().enumerate() {
        if i > 0 {
            s.push(if f.divide { '/' } else { '*' });
        }
        s.push_str(&f.name);
        if f.power != 1 {
            s.push_str(&format!("^{}", f.power));
        }
    }
    s
}

/// A type: `stiffness`, `N*s^2/m^2`.
pub fn type_expr(t: &TypeExpr) -> String {
    let mut s = String::new();
    for (i, f) in t.factors.iter().enumerate() {
        if i > 0 {
            s.push(if f.divide { '/' } else { '*' });
        }
        s.push_str(&f.name.name);
        if f.power != 1 {
            s.push_str(&format!("^{}", f.power));
        }
    }
    s
}

/// A parameter group: `k1, k2: stiffness = 1e6 N/m`.
pub fn param(p: &Param) -> String {
    let names: Vec<&str> = p.names.iter().map(|n| n.name.as_str()).collect();
    let default = p
        .default
        .as_ref()
        .map(|d| format!(" = {}", expr(d)))
        .unwrap_or_default();
    format!("{}: {}{default}", names.join(", "), type_expr(&p.ty))
}

/// A value with its `at` and `with` clauses.
pub fn value(v: &Value) -> String {
    format!("{}{}", expr(&v.expr), value_suffix(v))
}

/// The `at` / `with` clauses of a value, with a leading space.
pub fn value_suffix(v: &Value) -> String {
    let mut s = String::new();
    if let Some((k, e)) = &v.at {
        s.push_str(&format!(" at {} = {}", k.name, expr(e)));
    }
    if !v.with.is_empty() {
        let o: Vec<String> = v
            .with
            .iter()
            .map(|o| {
                let path: Vec<&str> = o.path.iter().map(|p| p.name.as_str()).collect();
                format!("{} = {}", path.join("."), expr(&o.value))
            })
            .collect();
        s.push_str(&format!(" with {}", o.join(", ")));
    }
    s
}

/// The brackets and items of a list or tuple value, for one-per-line printing.
pub fn list_items(v: &Value) -> Option<(char, char, Vec<String>)> {
    match &v.expr.kind {
        ExprKind::List(items) if !items.is_empty() => {
            Some(('[', ']', items.iter().map(value).collect()))
        }
        ExprKind::Tuple(items) => Some(('(', ')', items.iter().map(expr).collect())),
        _ => None,
    }
}

/// A string literal with escapes.
pub fn string_lit(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// A call broken one argument per line, for calls that do not fit on one
/// line: `name(\n    arg,\n    ...\n)` at `indent` levels (4 spaces each).
/// Arguments that still do not fit are broken the same way. `None` if `e` is
/// not a call with arguments.
pub fn broken_call(e: &Expr, indent: usize) -> Option<String> {
    let ExprKind::Call(c, args) = &e.kind else {
        return None;
    };
    if args.is_empty() {
        return None;
    }
    let pad = "    ".repeat(indent + 1);
    let mut s = format!("{}(\n", c.name);
    for a in args {
        let head = match &a.name {
            Some(n) => format!("{} = ", n.name),
            None => String::new(),
        };
        let one = format!("{head}{}", value(&a.value));
        let text = if pad.len() + one.len() + 1 > super::WIDTH
            && a.value.at.is_none()
            && a.value.with.is_empty()
        {
            match broken_call(&a.value.expr, indent + 1) {
                Some(b) => format!("{head}{b}"),
                None => one,
            }
        } else {
            one
        };
        s.push_str(&format!("{pad}{text},\n"));
    }
    s.push_str(&"    ".repeat(indent));
    s.push(')');
    Some(s)
}

/// A value broken at its call (or at the call of its last `with` override)
/// when it does not fit on one line.
pub fn broken_value(v: &Value, indent: usize) -> Option<String> {
    if let Some(last) = v.with.last() {
        let b = broken_call(&last.value, indent)?;
        let mut s = expr(&v.expr);
        if let Some((k, e)) = &v.at {
            s.push_str(&format!(" at {} = {}", k.name, expr(e)));
        }
        let others: Vec<String> = v.with[..v.with.len() - 1]
            .iter()
            .map(|o| {
                format!(
                    "{} = {}",
                    o.path
                        .iter()
                        .map(|p| p.name.as_str())
                        .collect::<Vec<_>>()
                        .join("."),
                    expr(&o.value)
                )
            })
            .collect();
        let path = last
            .path
            .iter()
            .map(|p| p.name.as_str())
            .collect::<Vec<_>>()
            .join(".");
        let mut parts = others;
        parts.push(format!("{path} = {b}"));
        s.push_str(&format!(" with {}", parts.join(", ")));
        return Some(s);
    }
    if v.at.is_some() {
        return None;
    }
    broken_call(&v.expr, indent)
}
