//! The language server's stdio transport: bytes → framed JSON-RPC messages,
//! and messages → framed bytes. `lsp-server`'s own reader thread ends at the
//! first bad frame; this one answers what it can and goes on while stdin is
//! open.
//!
//! Framing: headers (`Name: value` lines ending in `\r\n`, `Content-Length`
//! required, others ignored), an empty line, then exactly that many bytes of
//! UTF-8 JSON. Invariant: every frame read gives one [`Frame`]; a bad one
//! is reported with the JSON-RPC error it deserves (−32700 for a body that
//! is not JSON, −32600 for JSON that is not a message) and the reader
//! resynchronises at the next `Content-Length` header. Only the end of the
//! input ends the stream.

use std::io::{BufRead, Write};

use lsp_server::{ErrorCode, Message};
use serde_json::Value;

/// The largest body accepted (64 MiB): a larger Content-Length is treated as
/// a bad header, so a hostile frame cannot make the server allocate it.
pub const MAX_BODY: usize = 64 << 20;

/// What one frame of the input was.
#[derive(Debug)]
pub enum Frame {
    /// A well-formed message.
    Message(Message),
    /// A frame that could not be used: the JSON-RPC error response to send
    /// (id null unless the body named one), and what was wrong, for the log.
    Bad(Value, String),
}

/// Reads frames from `input` until it ends.
pub struct Reader<R> {
    input: R,
    /// After a line that is not a header: skip further such lines quietly
    /// until a header block starts (one error per run of garbage).
    resyncing: bool,
}

impl<R: BufRead> Reader<R> {
    pub fn new(input: R) -> Reader<R> {
        Reader {
            input,
            resyncing: false,
        }
    }

    /// The next frame, or `None` at the end of the input.
    pub fn next_frame(&mut self) -> Option<Frame> {
        let length = match self.headers()? {
            Ok(n) => n,
            Err(why) => return Some(bad(None, ErrorCode::ParseError, why)),
        };
        let mut body = vec![0u8; length];
        if self.input.read_exact(&mut body).is_err() {
            // The input ended inside the body: nothing left to answer.
            return None;
        }
        Some(parse(&body))
    }

    /// Reads a header block: `Ok(length)`, `Err(why)` for a block without a
    /// usable Content-Length (the reader is then past it), `None` at the end.
    fn headers(&mut self) -> Option<Result<usize, String>> {
        let mut length: Option<Result<usize, String>> = None;
        let mut any = false;
        loop {
            let mut line = Vec::new();
            let n = self.input.read_until(b'\n', &mut line).ok()?;
            if n == 0 {
                return None;
            }
            let text = String::from_utf8_lossy(&line);
            let text = text.trim_end_matches(['\r', '\n']);
            if text.is_empty() {
                if !any {
                    continue; // stray blank lines between frames
                }
                return Some(length.unwrap_or_else(|| Err("no Content-Length header".into())));
            }
            let header = text.split_once(':').filter(|(name, _)| is_token(name));
            let Some((name, value)) = header else {
                if std::mem::replace(&mut self.resyncing, true) || any {
                    // Inside a run of garbage (or a block gone bad): skip.
                    any = false;
                    length = None;
                    continue;
                }
                return Some(Err(format!("`{}` is not a header", clip(text))));
            };
            any = true;
            self.resyncing = false;
            if name.trim().eq_ignore_ascii_case("content-length") {
                length = Some(
                    value
                        .trim()
                        .parse::<usize>()
                        .ok()
                        .filter(|&n| n <= MAX_BODY)
                        .ok_or_else(|| format!("bad Content-Length `{}`", clip(value.trim()))),
                );
            }
        }
    }
}

/// A body as a message, or the JSON-RPC error it deserves.
fn parse(body: &[u8]) -> Frame {
    let Ok(text) = std::str::from_utf8(body) else {
        return bad(None, ErrorCode::ParseError, "the body is not UTF-8".into());
    };
    let value: Value = match serde_json::from_str(text) {
        Ok(v) => v,
        Err(e) => {
            return bad(
                None,
                ErrorCode::ParseError,
                format!("the body is not JSON: {e}"),
            )
        }
    };
    let id = value
        .get("id")
        .filter(|v| v.is_number() || v.is_string())
        .cloned();
    match serde_json::from_value::<Message>(value) {
        Ok(m) => Frame::Message(m),
        Err(e) => bad(
            id,
            ErrorCode::InvalidRequest,
            format!("not a JSON-RPC message: {e}"),
        ),
    }
}

fn bad(id: Option<Value>, code: ErrorCode, why: String) -> Frame {
    // JSON-RPC: an error about a message whose id cannot be read has id null.
    let response = serde_json::json!({
        "jsonrpc": "2.0",
        "id": id.unwrap_or(Value::Null),
        "error": { "code": code as i32, "message": why },
    });
    Frame::Bad(response, why)
}

/// A header name: letters, digits and `-` (so that a line of JSON is not
/// taken for a header).
fn is_token(name: &str) -> bool {
    !name.is_empty() && name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'-')
}

fn clip(s: &str) -> String {
    s.chars().take(40).collect()
}

/// Writes one message with its header; `Err` when the client has gone.
pub fn write_message(out: &mut impl Write, msg: &Message) -> std::io::Result<()> {
    let mut body = serde_json::to_value(msg).map_err(std::io::Error::other)?;
    if let Value::Object(m) = &mut body {
        m.insert("jsonrpc".into(), "2.0".into());
    }
    write_value(out, &body)
}

/// Writes one JSON-RPC document with its header.
pub fn write_value(out: &mut impl Write, body: &Value) -> std::io::Result<()> {
    let text = body.to_string();
    write!(out, "Content-Length: {}\r\n\r\n{text}", text.len())?;
    out.flush()
}
