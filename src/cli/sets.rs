//! `--set name=value` assignments: repeatable or comma-separated
//! (`--set c1=411,b1=4963`); a bare number is SI, a unit may follow
//! (`--set k1=1.5e6N/m`).

use crate::ast;
use crate::diag::Diagnostic;
use crate::source::SourceMap;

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
    use crate::units::{resolve_factors, Dim};
    fn both(
        a: Option<Dim>,
        b: Option<Dim>,
        f: impl Fn(Dim, Dim) -> Option<Dim>,
    ) -> Result<Option<Dim>, String> {
        Ok(match (a, b) {
            (None, None) => None,
            (a, b) => Some(
                f(a.unwrap_or(Dim::ONE), b.unwrap_or(Dim::ONE)).ok_or("unit power out of range")?,
            ),
        })
    }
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
        ast::ExprKind::Binary(op, a, b) => {
            let ((x, dx), (y, dy)) = (constant_value(a)?, constant_value(b)?);
            match op {
                ast::BinOp::Add | ast::BinOp::Sub => {
                    if let (Some(p), Some(q)) = (dx, dy) {
                        if p != q {
                            return Err("adds quantities of different dimensions".into());
                        }
                    }
                    let v = if *op == ast::BinOp::Add { x + y } else { x - y };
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
        _ => Err("expected a number with an optional unit".into()),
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
