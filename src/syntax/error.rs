//! pest errors → diagnostics worded for people: "expected `;` or an operator,
//! found `network`", pointing at the farthest place the parser reached.

use pest::error::{Error, ErrorVariant, InputLocation};

use super::Rule;
use crate::diag::Diagnostic;
use crate::source::{FileId, Span};

/// What a rule means to a user, or `None` for rules that should not be named.
pub fn describe_rule(rule: Rule) -> Option<&'static str> {
    Some(match rule {
        Rule::ident | Rule::path => "a name",
        Rule::field_key => "a field name",
        Rule::number | Rule::quantity => "a number",
        Rule::imaginary => "an imaginary number",
        Rule::unit | Rule::unit_name | Rule::unit_factor => "a unit",
        Rule::unit_power => "an integer power",
        Rule::string | Rule::string_inner => "a string",
        Rule::boolean => "`true` or `false`",
        Rule::expr | Rule::value | Rule::call | Rule::group | Rule::tuple_comma | Rule::list => {
            "an expression"
        }
        Rule::op_le
        | Rule::op_ge
        | Rule::op_lt
        | Rule::op_gt
        | Rule::op_par
        | Rule::op_ser
        | Rule::op_add
        | Rule::op_sub
        | Rule::op_mul
        | Rule::op_div
        | Rule::op_pow => "an operator",
        Rule::op_neg | Rule::op_pos => "an expression",
        Rule::item => "an item (`network`, `target`, `gear`, ...)",
        Rule::use_item => "`use`",
        Rule::const_item => "`const`",
        Rule::network_item => "`network`",
        Rule::target_item => "`target`",
        Rule::tyre_item => "`tyre`",
        Rule::road_item => "`road`",
        Rule::block_item | Rule::block_kind => "an item (`network`, `target`, `gear`, ...)",
        Rule::params => "parameters",
        Rule::param => "a parameter",
        Rule::type_expr | Rule::type_factor | Rule::type_one => "a quantity kind or unit",
        Rule::type_op => "`*` or `/`",
        Rule::target_kind => "`admittance` or `impedance`",
        Rule::netlist => "`between`",
        Rule::edge => "a netlist element",
        Rule::node_ref | Rule::node_pair => "a node name",
        Rule::block => "`{`",
        Rule::entry | Rule::field | Rule::sub_block => "a field",
        Rule::vary => "`vary`",
        Rule::vary_start => "`start`",
        Rule::vary_points => "`points`",
        Rule::vary_log => "`log`",
        Rule::subject_to => "`subject to`",
        Rule::minimize => "`minimize`",
        Rule::at_clause => "`at`",
        Rule::with_clause => "`with`",
        Rule::override_ => "an override",
        Rule::arg | Rule::named_arg => "an argument",
        Rule::use_glob => "`*`",
        Rule::use_list | Rule::use_name => "a name",
        Rule::module_path => "a module path",
        Rule::doc => "a doc comment",
        _ => return None,
    })
}

fn describe_token(tok: &str) -> String {
    format!("`{tok}`")
}

/// Builds the E0001 diagnostic for a pest error on `text[offset..]`.
pub fn syntax_error(file: FileId, text: &str, offset: usize, err: &Error<Rule>) -> Diagnostic {
    let mut pos = match err.location {
        InputLocation::Pos(p) => p,
        InputLocation::Span((s, _)) => s,
    };
    let mut expected: Vec<String> = Vec::new();
    // Attempts that expected only single characters come from inside a
    // lookahead (e.g. the end of a keyword); the classic error is better then.
    let rest = &text[offset.min(text.len())..];
    let useful = err.parse_attempts().filter(|a| {
        let word_continuation = a.expected_tokens().iter().all(|t| {
            let t = t.to_string();
            is_char_range(&t) || t == "_"
        });
        let next_is_word = rest[a.max_position.min(rest.len())..]
            .chars()
            .next()
            .is_some_and(|c| c.is_alphanumeric() || c == '_');
        !word_continuation || next_is_word
    });
    if let Some(attempts) = useful {
        if attempts.max_position >= pos {
            pos = attempts.max_position;
            for stack in attempts.call_stacks() {
                let rule = stack.deepest.get_rule().copied().or(stack.parent);
                if let Some(d) = rule.and_then(describe_rule) {
                    expected.push(d.to_string());
                }
            }
            for tok in attempts.expected_tokens() {
                let t = tok.to_string();
                let noise = t == "BUILTIN_RULE"
                    || t.trim().is_empty()
                    || t == "\u{FEFF}"
                    || t.starts_with("//")
                    || t.starts_with("/*");
                if noise || is_char_range(&t) || t == "_" {
                    continue;
                }
                expected.push(describe_token(&t));
            }
        }
    }
    if expected.is_empty() {
        if let ErrorVariant::ParsingError { positives, .. } = &err.variant {
            expected.extend(
                positives
                    .iter()
                    .filter_map(|r| describe_rule(*r))
                    .map(str::to_string),
            );
        }
    }
    expected.sort();
    expected.dedup();
    let operand_tokens = ["`(`", "`[`", "`\"`", "`+`", "`-`", "`.`"];
    if expected
        .iter()
        .filter(|e| operand_tokens.contains(&e.as_str()))
        .count()
        >= 2
    {
        expected.push("an expression".to_string());
    }
    if expected.iter().any(|e| e == "an expression") {
        let operand = [
            "a name",
            "a number",
            "a string",
            "an imaginary number",
            "`true` or `false`",
            "`true`",
            "`false`",
        ];
        expected
            .retain(|e| !operand.contains(&e.as_str()) && !operand_tokens.contains(&e.as_str()));
        expected.sort();
        expected.dedup();
    }
    drop_covered(&mut expected);
    let mut abs = (offset + pos).min(text.len());
    let (found, mut end) = found_token(text, abs);
    // A missing `;` belongs right after the previous token, not on the next line.
    if expected.iter().any(|e| e == "`;`") {
        let prev = previous_token_end(text, abs);
        if prev < abs && text[prev..abs].contains('\n') {
            expected = vec!["`;`".to_string()];
            abs = prev;
            end = prev;
        }
    }
    let wanted = join_alternatives(&expected);
    let label = if wanted.is_empty() {
        format!("unexpected {found}")
    } else {
        format!("expected {wanted}")
    };
    let mut diag = Diagnostic::error("E0001", "syntax error", Span::new(file, abs, end), label);
    if !wanted.is_empty() {
        diag = diag.with_note(format!("found {found}"));
    }
    if let Some(h) = hint_for(text, abs, &expected) {
        diag = diag.with_hint(h);
    } else if let Some(k) = keyword_for(&found, &expected) {
        diag = diag.with_hint(format!("did you mean `{k}`?"));
    }
    if let Some(open) = unclosed_item_brace(text, abs) {
        diag = diag
            .with_secondary(Span::new(file, open, open + 1), "this `{` is never closed")
            .with_hint("close the block with `}` before the next item");
    }
    diag
}

/// Drops an alternative that another one already names: "`admittance`"
/// beside "`admittance` or `impedance`".
fn drop_covered(expected: &mut Vec<String>) {
    let parts = |e: &str| -> Vec<String> {
        e.split(" or ")
            .flat_map(|p| p.split(", "))
            .map(|p| p.trim().to_string())
            .collect()
    };
    let wider: Vec<Vec<String>> = expected
        .iter()
        .map(|e| parts(e))
        .filter(|p| p.len() > 1)
        .collect();
    expected.retain(|e| !wider.iter().any(|w| w.len() > 1 && w.contains(e)));
}

/// The keyword a misspelt word at an error most likely meant, among the
/// expected keywords (`netwrk` → `network`).
fn keyword_for(found: &str, expected: &[String]) -> Option<&'static str> {
    let word = found.strip_prefix('`')?.strip_suffix('`')?;
    if !word.chars().all(|c| c.is_alphanumeric() || c == '_') {
        return None;
    }
    const IN_ITEMS: [&str; 4] = ["admittance", "impedance", "minimize", "vary"];
    let wanted: Vec<&'static str> = super::ITEM_KEYWORDS
        .iter()
        .chain(&IN_ITEMS)
        .copied()
        .filter(|k| expected.iter().any(|e| e.contains(&format!("`{k}`"))))
        .collect();
    crate::diag::did_you_mean(word, wanted.iter().copied())
        .and_then(|s| wanted.iter().copied().find(|k| *k == s))
        .filter(|k| *k != word)
}

/// The `{` of an item block still open at `pos` when `pos` starts a line
/// with an item keyword: the block was never closed, and the parser read
/// the next item as one of its fields.
fn unclosed_item_brace(text: &str, pos: usize) -> Option<usize> {
    let line_start = text[..pos].rfind('\n').map_or(0, |i| i + 1);
    let first = text[line_start..]
        .split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .next()?;
    if !super::ITEM_KEYWORDS.contains(&first) {
        return None;
    }
    let mut open: Vec<usize> = Vec::new();
    let b = text.as_bytes();
    let (mut i, mut in_string) = (0, false);
    while i < line_start {
        match b[i] {
            b'"' => in_string = !in_string,
            b'\\' if in_string => i += 1,
            b'/' if !in_string && b.get(i + 1) == Some(&b'/') => {
                while i < line_start && b[i] != b'\n' {
                    i += 1;
                }
            }
            b'{' if !in_string => open.push(i),
            b'}' if !in_string => {
                open.pop();
            }
            _ => {}
        }
        i += 1;
    }
    open.first().copied()
}

/// The token at `pos` as shown to the user, and its end.
fn found_token(text: &str, pos: usize) -> (String, usize) {
    let rest = &text[pos..];
    let Some(c) = rest.chars().next() else {
        return ("the end of the file".to_string(), pos);
    };
    let len = if c.is_alphanumeric() || c == '_' {
        rest.find(|ch: char| !(ch.is_alphanumeric() || ch == '_' || ch == '.'))
            .unwrap_or(rest.len())
    } else if c == '\n' || c == '\r' {
        return ("the end of the line".to_string(), pos);
    } else {
        c.len_utf8()
    };
    (format!("`{}`", &rest[..len]), pos + len)
}

fn join_alternatives(items: &[String]) -> String {
    match items.len() {
        0 => String::new(),
        1 => items[0].clone(),
        n if n <= 8 => format!("{} or {}", items[..n - 1].join(", "), items[n - 1]),
        _ => format!(
            "{}, ... ({} alternatives)",
            items[..6].join(", "),
            items.len()
        ),
    }
}

/// A hint for common mistakes, judged from the surrounding text.
fn hint_for(text: &str, pos: usize, expected: &[String]) -> Option<String> {
    let before = text[..pos].trim_end();
    let rest = &text[pos..];
    if rest.starts_with("==") || (rest.starts_with('=') && before.ends_with('=')) {
        return Some(
            "constraints compare with `<=`, `<`, `>=` or `>`; there is no `==`".to_string(),
        );
    }
    if expected.iter().any(|e| e == "`;`") {
        return Some("end the item or field with `;`".to_string());
    }
    if let Some(fixed) = dotted_unit(text, pos) {
        return Some(format!("units multiply with `*`: write `{fixed}`"));
    }
    if before.ends_with("||") || before.ends_with("--") {
        return Some("`||` and `--` join two networks, e.g. `spring(k) || damper(c)`".to_string());
    }
    None
}

/// `N.s/m` at a `.` between two letters after a number: the unit as it
/// should be written (`N*s/m`).
fn dotted_unit(text: &str, pos: usize) -> Option<String> {
    let rest = &text[pos..];
    if !rest.starts_with('.') {
        return None;
    }
    let unit_char = |c: char| c.is_alphanumeric() || matches!(c, '.' | '/' | '*' | '^' | 'µ');
    let start = text[..pos]
        .char_indices()
        .rev()
        .take_while(|(_, c)| unit_char(*c) && *c != '.')
        .last()
        .map(|(i, _)| i)?;
    let end = pos + rest.find(|c: char| !unit_char(c)).unwrap_or(rest.len());
    let word = &text[start..end];
    let before = text[..start].trim_end();
    let after_number = before.ends_with(|c: char| c.is_ascii_digit());
    let letters_around =
        text[..pos].ends_with(char::is_alphabetic) && rest[1..].starts_with(char::is_alphabetic);
    (after_number && letters_around && word.starts_with(char::is_alphabetic))
        .then(|| word.replace('.', "*"))
}

/// Whether a displayed pest token is a character range such as `a..z`.
fn is_char_range(t: &str) -> bool {
    let chars: Vec<char> = t.chars().collect();
    chars.len() == 4 && chars[1] == '.' && chars[2] == '.'
}

/// The end of the last token before `pos`, skipping whitespace and line comments backwards.
fn previous_token_end(text: &str, pos: usize) -> usize {
    let mut end = pos;
    loop {
        end = text[..end].trim_end().len();
        let line_start = text[..end].rfind('\n').map(|i| i + 1).unwrap_or(0);
        match find_line_comment(&text[line_start..end]) {
            Some(i) => end = line_start + i,
            None => return end,
        }
    }
}

/// Where a `//` comment starts in a line, outside strings.
fn find_line_comment(line: &str) -> Option<usize> {
    let b = line.as_bytes();
    let mut in_string = false;
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'"' => in_string = !in_string,
            b'\\' if in_string => i += 1,
            b'/' if !in_string && b.get(i + 1) == Some(&b'/') => return Some(i),
            _ => {}
        }
        i += 1;
    }
    None
}
