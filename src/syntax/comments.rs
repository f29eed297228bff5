//! Finds the plain comments of a file (doc comments are in the syntax tree):
//! the formatter puts each back before the node it preceded, and the parser
//! reports a block comment that is never closed.

/// One `//` or `/* */` comment.
#[derive(Debug, Clone, PartialEq)]
pub struct Comment {
    pub start: usize,
    pub end: usize,
    pub text: String,
    /// Whether only whitespace precedes it on its line.
    pub own_line: bool,
    /// False for a block comment that runs to the end of the file unclosed.
    pub closed: bool,
}

/// Every plain comment, in order, skipping strings and doc comments.
pub fn scan(text: &str) -> Vec<Comment> {
    let bytes = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        match bytes[i] {
            b'"' => {
                i += 1;
                while i < bytes.len() && bytes[i] != b'"' && bytes[i] != b'\n' {
                    i += if bytes[i] == b'\\' { 2 } else { 1 };
                }
                i += 1;
            }
            b'/' if bytes.get(i + 1) == Some(&b'/') => {
                let start = i;
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
                let body = &text[start..i];
                let is_doc = body.starts_with("///") && !body.starts_with("////");
                if !is_doc {
                    out.push(Comment {
                        start,
                        end: i,
                        text: body.trim_end().to_string(),
                        own_line: own_line(text, start),
                        closed: true,
                    });
                }
            }
            b'/' if bytes.get(i + 1) == Some(&b'*') => {
                let start = i;
                let mut depth = 0;
                while i + 1 < bytes.len() {
                    if bytes[i] == b'/' && bytes[i + 1] == b'*' {
                        depth += 1;
                        i += 2;
                    } else if bytes[i] == b'*' && bytes[i + 1] == b'/' {
                        depth -= 1;
                        i += 2;
                        if depth == 0 {
                            break;
                        }
                    } else {
                        i += 1;
                    }
                }
                // An unterminated comment runs to the end of the file.
                let end = if depth > 0 {
                    bytes.len()
                } else {
                    i.min(bytes.len())
                };
                out.push(Comment {
                    start,
                    end,
                    text: text[start..end].to_string(),
                    own_line: own_line(text, start),
                    closed: depth == 0,
                });
            }
            _ => i += 1,
        }
    }
    out
}

fn own_line(text: &str, pos: usize) -> bool {
    let line_start = text[..pos].rfind('\n').map(|i| i + 1).unwrap_or(0);
    text[line_start..pos].trim().is_empty()
}
