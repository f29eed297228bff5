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
