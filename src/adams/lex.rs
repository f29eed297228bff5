//! Tokens of a property-file line: comment stripping, keys, and numbers.
//!
//! Numbers are `[+-] digits [. digits] [(e|E|d|D) [+-] digits]`; only finite
//! f64 values are numbers, so `inf`, `NaN` and `1e999` never get through.

/// What a whitespace-separated token is.
pub(super) enum Token {
    /// A finite number.
    Num(f64),
    /// Written as a number, but not finite as an f64 (`1e999`).
    Overflow,
    /// Anything else.
    Word,
}

/// The line up to a `$` that is not inside quotes.
pub(super) fn strip_comment(line: &str) -> &str {
    let mut quote = None;
    for (i, c) in line.char_indices() {
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None if c == '\'' || c == '"' => quote = Some(c),
            None if c == '$' => return line.get(..i).unwrap_or(line),
            None => {}
        }
    }
    line
}

/// Whether `s` is a valid key or section name: ASCII letters, digits, `_`.
pub(super) fn is_key(s: &str) -> bool {
    !s.is_empty() && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// Classifies a token; accepts Fortran-style `D` exponents (`1.0D+05`).
pub(super) fn classify(tok: &str) -> Token {
    if !number_syntax(tok) {
        return Token::Word;
    }
    match tok.replace(['d', 'D'], "e").parse::<f64>() {
        Ok(v) if v.is_finite() => Token::Num(v),
        Ok(_) => Token::Overflow,
        Err(_) => Token::Word,
    }
}

/// `[+-] digits [. digits] [(e|E|d|D) [+-] digits]`, with at least one
/// mantissa digit on either side of the point.
fn number_syntax(s: &str) -> bool {
    let mut it = s.bytes().peekable();
    let digits = |it: &mut std::iter::Peekable<std::str::Bytes<'_>>| {
        let mut n = 0;
        while it.next_if(u8::is_ascii_digit).is_some() {
            n += 1;
        }
        n
    };
    it.next_if(|b| matches!(b, b'+' | b'-'));
    let mut mantissa = digits(&mut it);
    if it.next_if_eq(&b'.').is_some() {
        mantissa += digits(&mut it);
    }
    if mantissa == 0 {
        return false;
    }
    if it
        .next_if(|b| matches!(b, b'e' | b'E' | b'd' | b'D'))
        .is_some()
    {
        it.next_if(|b| matches!(b, b'+' | b'-'));
        if digits(&mut it) == 0 {
            return false;
        }
    }
    it.next().is_none()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_recognised() {
        for ok in ["0", "-1.5", "+.5", "1.", "1e3", "1.0D+05", "2E-3"] {
            assert!(number_syntax(ok), "{ok}");
        }
        for bad in [
            "", ".", "-", "e5", "1e", "1e+", "inf", "NaN", "1.2.3", "0x10", "1_000",
        ] {
            assert!(!number_syntax(bad), "{bad}");
        }
        assert!(matches!(classify("1e999"), Token::Overflow));
    }

    #[test]
    fn comments_stop_at_dollar_outside_quotes() {
        assert_eq!(strip_comment("A = 1 $ note"), "A = 1 ");
        assert_eq!(strip_comment("A = '$5' $ x"), "A = '$5' ");
        assert_eq!(strip_comment("$----units"), "");
    }
}
