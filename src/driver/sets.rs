//! `--set name=value` text → SI values for named slots (a network's
//! parameters, a study's design variables): repeatable or comma-separated
//! (`--set c1=411,b1=4963`); a bare number is SI, a unit may follow
//! (`--set k1=1.5e6N/m`). Each assignment becomes its own `<set>` source,
//! so that an unknown name (E0753, with a did-you-mean) or a bad value
//! (E0754) is a diagnostic pointing into the command line.

use super::errors::Failure;
use crate::ast;
use crate::diag::{did_you_mean, Diagnostic};
use crate::model::ParamDef;
use crate::source::{SourceMap, Span};
use crate::units::Dim;

/// One name a `--set` may give a value to, with its dimension when known.
#[derive(Debug, Clone, Copy)]
pub struct Slot<'a> {
    pub name: &'a str,
    pub dim: Option<Dim>,
}

impl<'a> Slot<'a> {
    /// The slots of a network's or target's parameters.
    pub fn params(params: &'a [ParamDef]) -> Vec<Slot<'a>> {
        params
            .iter()
            .map(|p| Slot {
                name: &p.name,
                dim: Some(p.dim),
            })
            .collect()
    }
}

/// Matches `--set` assignments to `slots` (values in SI, dimensions
/// checked); `what` names the slots in messages ("parameter"). An unknown
/// name is a usage error (exit 2), a bad value an input error (exit 1).
pub fn bind_sets(
    sources: &mut SourceMap,
    slots: &[Slot<'_>],
    sets: &[String],
    what: &str,
) -> Result<Vec<Option<f64>>, Failure> {
    let values = bind_sets_at(sources, slots, sets, what)?;
    Ok(values.into_iter().map(|v| v.map(|(x, _)| x)).collect())
}

/// [`bind_sets`] with the span of each value given, for later warnings.
pub fn bind_sets_at(
    sources: &mut SourceMap,
    slots: &[Slot<'_>],
    sets: &[String],
    what: &str,
) -> Result<Vec<Option<(f64, Span)>>, Failure> {
    let assignments = parse_sets(sources, sets).map_err(|mut d| Failure::usage(d.remove(0)))?;
    let mut values = vec![None; slots.len()];
    for a in assignments {
        let Some(i) = slots.iter().position(|p| p.name == a.name.name) else {
            return Err(Failure::usage(unknown_name(&a, slots, what)));
        };
        values[i] = Some((value_of(&a, slots[i])?, a.value.span));
    }
    Ok(values)
}

/// E0753: a `--set` name that is not one of the slots.
fn unknown_name(a: &Assignment, slots: &[Slot<'_>], what: &str) -> Diagnostic {
    let names: Vec<&str> = slots.iter().map(|s| s.name).collect();
    let mut d = Diagnostic::error(
        "E0753",
        format!("no {what} named `{}`", a.name.name),
        a.name.span,
        format!("not a {what} here"),
    );
    if let Some(s) = did_you_mean(&a.name.name, names.iter().copied()) {
        d = d.with_hint(format!("did you mean `{s}`?"));
    }
    if names.is_empty() {
        d.with_note(format!("there is no {what} to set"))
    } else {
        d.with_note(format!("{what}s: {}", names.join(", ")))
    }
}

/// The SI value of one assignment, or E0754 at its value.
fn value_of(a: &Assignment, slot: Slot<'_>) -> Result<f64, Failure> {
    let bad = |label: String| {
        Failure::input(Diagnostic::error(
            "E0754",
            format!("invalid value for `{}`", a.name.name),
            a.value.span,
            label,
        ))
    };
    let (v, dim) = constant_value(&a.value).map_err(bad)?;
    if let (Some(d), Some(want)) = (dim, slot.dim) {
        if d != want {
            return Err(bad(format!(
                "expected {}, found {}",
                crate::units::describe(want),
                crate::units::describe(d)
            )));
        }
    }
    if !v.is_finite() {
        return Err(bad("the value is not finite".to_string()));
    }
    Ok(v)
}

/// One parsed assignment.
#[derive(Debug, Clone)]
pub struct Assignment {
    pub name: ast::Ident,
    pub value: ast::Expr,
}

/// Splits at commas outside brackets.
fn split_top_level(text: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut depth = 0i32;
    let mut start = 0;
    for (i, c) in text.char_indices() {
        match c {
            '(' | '[' => depth += 1,
            ')' | ']' => depth -= 1,
            ',' if depth == 0 => {
                out.push((start, &text[start..i]));
                start = i + 1;
            }
            _ => {}
        }
    }
    out.push((start, &text[start..]));
    out
}

/// Parses every `--set` argument; each becomes its own `<set>` source.
pub fn parse_sets(
    sources: &mut SourceMap,
    args: &[String],
) -> Result<Vec<Assignment>, Vec<Diagnostic>> {
    let mut out = Vec::new();
    let mut errors = Vec::new();
    for arg in args {
        for (_, part) in split_top_level(arg) {
            if part.trim().is_empty() {
                continue;
            }
            let file = sources.add("<set>", None, part.to_string());
            match crate::syntax::parse_set(file, part) {
                Ok((name, value)) => out.push(Assignment { name, value }),
                Err(d) => errors.extend(d),
            }
        }
    }
    if errors.is_empty() {
        Ok(out)
    } else {
        Err(errors)
    }
}

/// The SI value and dimension of a constant `--set` expression (numbers with
/// units, `pi`, `+ - * / ^` and parentheses).
pub fn constant_value(e: &ast::Expr) -> Result<(f64, Option<crate::units::Dim>), String> {
    use crate::units::resolve_factors;
    match &e.kind {
        ast::ExprKind::Quantity(n, None) => Ok((n.value, None)),
        ast::ExprKind::Quantity(n, Some(u)) => {
            let s = resolve_factors(
                u.factors
                    .iter()
                    .map(|f| (f.name.as_str(), f.power, f.divide)),
            )
            .map_err(|_| format!("unknown unit in `{}`", n.text))?;
            Ok((n.value * s.factor, Some(s.dim)))
        }
        ast::ExprKind::Path(p) if p.len() == 1 && p[0].name == "pi" => {
            Ok((std::f64::consts::PI, None))
        }
        ast::ExprKind::Paren(x) | ast::ExprKind::Unary(ast::UnOp::Pos, x) => constant_value(x),
        ast::ExprKind::Unary(ast::UnOp::Neg, x) => constant_value(x).map(|(v, d)| (-v, d)),
        ast::ExprKind::Chain(first, rest) => {
            // Folded without recursion over the operands: from the left,
            // or from the right for `^`.
            if rest.first().is_some_and(|(op, _)| op.right_assoc()) {
                let mut values = vec![constant_value(first)?];
                for (_, x) in rest {
                    values.push(constant_value(x)?);
                }
                let mut acc = values.pop().ok_or("empty expression")?;
                while let Some(x) = values.pop() {
                    acc = combine(ast::BinOp::Pow, x, acc)?;
                }
                Ok(acc)
            } else {
                let mut acc = constant_value(first)?;
                for (op, x) in rest {
                    acc = combine(*op, acc, constant_value(x)?)?;
                }
                Ok(acc)
            }
        }
        _ => Err("expected a number with an optional unit".into()),
    }
}

/// Combines two optional dimensions with `f` (a missing one is dimensionless).
fn both(
    a: Option<Dim>,
    b: Option<Dim>,
    f: impl Fn(Dim, Dim) -> Option<Dim>,
) -> Result<Option<Dim>, String> {
    Ok(match (a, b) {
        (None, None) => None,
        (a, b) => {
            Some(f(a.unwrap_or(Dim::ONE), b.unwrap_or(Dim::ONE)).ok_or("unit power out of range")?)
        }
    })
}

/// `x op y` of two constant values with their dimensions.
fn combine(
    op: ast::BinOp,
    (x, dx): (f64, Option<Dim>),
    (y, dy): (f64, Option<Dim>),
) -> Result<(f64, Option<Dim>), String> {
    match op {
        ast::BinOp::Add | ast::BinOp::Sub => {
            if let (Some(p), Some(q)) = (dx, dy) {
                if p != q {
                    return Err("adds quantities of different dimensions".into());
                }
            }
            let v = if op == ast::BinOp::Add { x + y } else { x - y };
            Ok((v, dx.or(dy)))
        }
        ast::BinOp::Mul => Ok((x * y, both(dx, dy, |p, q| p.times(q))?)),
        ast::BinOp::Div => Ok((x / y, both(dx, dy, |p, q| p.per(q))?)),
        ast::BinOp::Pow => {
            let d = match dx {
                Some(d) if !d.is_one() => Some(
                    d.powi(y as i32)
                        .filter(|_| y.fract() == 0.0)
                        .ok_or("a dimensioned value needs an integer power")?,
                ),
                d => d,
            };
            Ok((x.powf(y), d))
        }
        _ => Err("networks are not values".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_commas_outside_brackets() {
        let parts: Vec<&str> = split_top_level("c1=411,b1=f(1, 2),x=3")
            .into_iter()
            .map(|p| p.1)
            .collect();
        assert_eq!(parts, ["c1=411", "b1=f(1, 2)", "x=3"]);
    }

    #[test]
    fn parses_units() {
        let mut sources = SourceMap::new();
        let a = parse_sets(&mut sources, &["k1=1.5e6N/m,c1=411".to_string()]).expect("valid");
        assert_eq!(a.len(), 2);
        assert_eq!(a[0].name.name, "k1");
        assert!(
            matches!(&a[0].value.kind, ast::ExprKind::Quantity(n, Some(_)) if n.value == 1.5e6)
        );
    }
}
