//! `lgnc lsp`: a Language Server over stdio. LSP messages → the compiler's
//! library (`compile`, `fmt`, `network`, `pr`) → diagnostics, hovers,
//! definitions, symbols, edits and completions.
//!
//! Invariant: no message ends the server except `exit`; a request that cannot
//! be answered gets an LSP error. The loop is synchronous: `didChange` marks a
//! document dirty and its diagnostics are published once edits pause for
//! [`DEBOUNCE`]; a request on a dirty document analyses it first.

mod completion;
pub mod convert;
mod definition;
mod fields;
mod hover;
mod state;
mod symbols;
pub mod transport;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::{Duration, Instant};

use lsp_server::{ErrorCode, Message, Notification, Request, Response};
use lsp_types as lsp;
use serde_json::Value;

pub use state::{Analysis, Document, Documents};

/// How long edits must pause before diagnostics are re-published.
pub const DEBOUNCE: Duration = Duration::from_millis(150);

/// The server's state and message handlers, independent of the transport.
#[derive(Debug, Default)]
pub struct Server {
    /// The open documents.
    pub docs: Documents,
    /// Documents whose diagnostics wait for the debounce.
    dirty: Vec<String>,
    deadline: Option<Instant>,
    shutdown: bool,
}

/// What handling one message produced.
#[derive(Debug, Default)]
pub struct Outcome {
    /// Responses and notifications to send, in order.
    pub messages: Vec<Message>,
    /// `exit` was received; the value is the process's exit code.
    pub exit: Option<i32>,
}

/// What the server offers, sent in the `initialize` result.
pub fn capabilities() -> lsp::ServerCapabilities {
    lsp::ServerCapabilities {
        position_encoding: Some(lsp::PositionEncodingKind::UTF16),
        text_document_sync: Some(lsp::TextDocumentSyncCapability::Options(
            lsp::TextDocumentSyncOptions {
                open_close: Some(true),
                change: Some(lsp::TextDocumentSyncKind::INCREMENTAL),
                save: Some(lsp::TextDocumentSyncSaveOptions::Supported(true)),
                ..Default::default()
            },
        )),
        hover_provider: Some(lsp::HoverProviderCapability::Simple(true)),
        definition_provider: Some(lsp::OneOf::Left(true)),
        document_symbol_provider: Some(lsp::OneOf::Left(true)),
        document_formatting_provider: Some(lsp::OneOf::Left(true)),
        completion_provider: Some(lsp::CompletionOptions {
            trigger_characters: Some(vec![":".into(), ".".into()]),
            ..Default::default()
        }),
        ..Default::default()
    }
}

/// Runs the server on stdin/stdout until `exit` or the end of stdin;
/// returns the exit code. A reader thread frames stdin
/// ([`transport::Reader`]); bad frames are answered and skipped.
pub fn run_stdio() -> Result<i32, String> {
    let (tx, rx) = std::sync::mpsc::channel::<transport::Frame>();
    std::thread::spawn(move || {
        let mut reader = transport::Reader::new(std::io::stdin().lock());
        while let Some(frame) = reader.next_frame() {
            if tx.send(frame).is_err() {
                return;
            }
        }
    });
    let mut stdout = std::io::stdout().lock();
    Ok(serve(&rx, &mut stdout))
}

/// The message loop: handles frames in order, answers bad ones, drops
/// requests the client cancelled before they were reached, and publishes
/// debounced diagnostics. Returns at `exit` or when stdin ends.
fn serve(rx: &std::sync::mpsc::Receiver<transport::Frame>, out: &mut impl std::io::Write) -> i32 {
    use std::sync::mpsc::RecvTimeoutError;
    let mut server = Server::default();
    let mut queue: std::collections::VecDeque<transport::Frame> = Default::default();
    let mut cancelled: std::collections::HashSet<lsp_server::RequestId> = Default::default();
    loop {
        if queue.is_empty() {
            let wait = server.deadline.map_or(Duration::from_secs(3600), |d| {
                d.saturating_duration_since(Instant::now())
            });
            match rx.recv_timeout(wait) {
                Ok(f) => queue.push_back(f),
                Err(RecvTimeoutError::Timeout) => {}
                Err(RecvTimeoutError::Disconnected) => return 1,
            }
        }
        // What has already arrived: a `$/cancelRequest` among it cancels a
        // request queued before it.
        queue.extend(rx.try_iter());
        for f in &queue {
            if let transport::Frame::Message(Message::Notification(n)) = f {
                if let Some(id) = cancel_id(n) {
                    cancelled.insert(id);
                }
            }
        }
        let mut sent = Vec::new();
        match queue.pop_front() {
            Some(transport::Frame::Bad(response, why)) => {
                if transport::write_value(out, &response).is_err() {
                    return 1;
                }
                sent.push(log_message(&format!("lgnc: skipped a bad message: {why}")));
            }
            Some(transport::Frame::Message(Message::Request(r))) if cancelled.remove(&r.id) => {
                sent.push(Message::Response(Response::new_err(
                    r.id,
                    ErrorCode::RequestCanceled as i32,
                    "cancelled".into(),
                )));
            }
            Some(transport::Frame::Message(m)) => {
                let o = server.handle(m);
                sent.extend(o.messages);
                if let Some(code) = o.exit {
                    for m in &sent {
                        let _ = transport::write_message(out, m);
                    }
                    return code;
                }
            }
            None => {}
        }
        // Also after a message, so that a stream of requests cannot starve it.
        sent.extend(server.tick(Instant::now()).messages);
        for m in &sent {
            if transport::write_message(out, m).is_err() {
                return 1;
            }
        }
    }
}

/// The id a `$/cancelRequest` names.
fn cancel_id(n: &Notification) -> Option<lsp_server::RequestId> {
    if n.method != "$/cancelRequest" {
        return None;
    }
    let p: lsp::CancelParams = serde_json::from_value(n.params.clone()).ok()?;
    Some(match p.id {
        lsp::NumberOrString::Number(i) => i.into(),
        lsp::NumberOrString::String(s) => s.into(),
    })
}

impl Server {
    /// Handles one message from the client.
    pub fn handle(&mut self, msg: Message) -> Outcome {
        let mut out = Outcome::default();
        match msg {
            Message::Request(req) => {
                let resp = self.request(req, &mut out);
                out.messages.push(Message::Response(resp));
            }
            Message::Notification(n) => {
                if n.method == "exit" {
                    out.exit = Some(if self.shutdown { 0 } else { 1 });
                    return out;
                }
                // A panic here would lose the document; the state stays usable.
                let r = catch_unwind(AssertUnwindSafe(|| self.notification(n, &mut out)));
                if r.is_err() {
                    out.messages
                        .push(log_message("lgnc: internal error handling a notification"));
                }
            }
            Message::Response(_) => {}
        }
        out
    }

    /// Publishes diagnostics of dirty documents once the debounce has passed.
    pub fn tick(&mut self, now: Instant) -> Outcome {
        let mut out = Outcome::default();
        if self.deadline.is_some_and(|d| now >= d) {
            self.deadline = None;
            for key in std::mem::take(&mut self.dirty) {
                self.publish(&key, &mut out);
            }
        }
        out
    }

    /// When [`Server::tick`] should next be called.
    pub fn deadline(&self) -> Option<Instant> {
        self.deadline
    }

    fn request(&mut self, req: Request, out: &mut Outcome) -> Response {
        let id = req.id.clone();
        if self.shutdown {
            return Response::new_err(
                id,
                ErrorCode::InvalidRequest as i32,
                "the server is shutting down".into(),
            );
        }
        if req.method == "shutdown" {
            self.shutdown = true;
            return Response::new_ok(id, Value::Null);
        }
        let r = catch_unwind(AssertUnwindSafe(|| self.answer(&req, out)));
        match r {
            Ok(Ok(v)) => Response::new_ok(id, v),
            Ok(Err((code, msg))) => Response::new_err(id, code as i32, msg),
            Err(_) => Response::new_err(
                id,
                ErrorCode::InternalError as i32,
                format!("internal error answering {}", req.method),
            ),
        }
    }

    /// Answers a request with a JSON result or an error.
    fn answer(&mut self, req: &Request, out: &mut Outcome) -> Result<Value, (ErrorCode, String)> {
        fn params<P: serde::de::DeserializeOwned>(req: &Request) -> Result<P, (ErrorCode, String)> {
            serde_json::from_value(req.params.clone())
                .map_err(|e| (ErrorCode::InvalidParams, format!("invalid params: {e}")))
        }
        fn json<T: serde::Serialize>(v: T) -> Result<Value, (ErrorCode, String)> {
            serde_json::to_value(v).map_err(|e| (ErrorCode::InternalError, e.to_string()))
        }
        match req.method.as_str() {
            "initialize" => Ok(serde_json::json!({
                "capabilities": json(capabilities())?,
                "serverInfo": { "name": "lgnc", "version": env!("CARGO_PKG_VERSION") },
            })),
            "textDocument/hover" => {
                let p: lsp::HoverParams = params(req)?;
                let pos = p.text_document_position_params;
                let (a, offset) = self.at(&pos, out)?;
                json(hover::hover(a, offset))
            }
            "textDocument/definition" => {
                let p: lsp::GotoDefinitionParams = params(req)?;
                let pos = p.text_document_position_params;
                let uri = pos.text_document.uri.clone();
                let (a, offset) = self.at(&pos, out)?;
                json(
                    definition::definition(a, &uri, offset)
                        .map(lsp::GotoDefinitionResponse::Scalar),
                )
            }
            "textDocument/documentSymbol" => {
                let p: lsp::DocumentSymbolParams = params(req)?;
                let a = self.analysis(&p.text_document.uri, out)?;
                json(lsp::DocumentSymbolResponse::Nested(symbols::symbols(a)))
            }
            "textDocument/formatting" => {
                let p: lsp::DocumentFormattingParams = params(req)?;
                let key = p.text_document.uri.as_str().to_string();
                let doc = self.docs.docs.get(&key).ok_or_else(|| not_open(&key))?;
                let name = doc.path.as_deref().map(crate::resolve::display_name);
                match crate::fmt::format_source(name.as_deref().unwrap_or(&key), &doc.text) {
                    Ok(t) if t == doc.text => json(Vec::<lsp::TextEdit>::new()),
                    Ok(t) => json(vec![lsp::TextEdit::new(convert::whole(&doc.text), t)]),
                    Err(_) => Err((
                        ErrorCode::RequestFailed,
                        "the file has syntax errors; fix them to format it".into(),
                    )),
                }
            }
            "textDocument/completion" => {
                let p: lsp::CompletionParams = params(req)?;
                let (a, offset) = self.at(&p.text_document_position, out)?;
                json(lsp::CompletionResponse::Array(completion::complete(
                    a, offset,
                )))
            }
            m => Err((
                ErrorCode::MethodNotFound,
                format!("unsupported request {m}"),
            )),
        }
    }

    /// The up-to-date analysis of an open document (publishing its
    /// diagnostics if the analysis was stale).
    fn analysis(
        &mut self,
        uri: &lsp::Uri,
        out: &mut Outcome,
    ) -> Result<&Analysis, (ErrorCode, String)> {
        let key = uri.as_str().to_string();
        let stale = self
            .docs
            .docs
            .get(&key)
            .ok_or_else(|| not_open(&key))?
            .analysis
            .is_none();
        if stale {
            self.dirty.retain(|k| *k != key);
            self.publish(&key, out);
        }
        self.docs.ensure(&key).ok_or_else(|| not_open(&key))
    }

    /// The analysis and byte offset of a text-document position.
    fn at(
        &mut self,
        pos: &lsp::TextDocumentPositionParams,
        out: &mut Outcome,
    ) -> Result<(&Analysis, usize), (ErrorCode, String)> {
        let a = self.analysis(&pos.text_document.uri, out)?;
        let offset = convert::offset(a.text(), pos.position).ok_or_else(|| {
            (
                ErrorCode::InvalidParams,
                format!("line {} is past the end of the document", pos.position.line),
            )
        })?;
        Ok((a, offset))
    }

    fn notification(&mut self, n: Notification, out: &mut Outcome) {
        match n.method.as_str() {
            "textDocument/didOpen" => {
                let Ok(p) = serde_json::from_value::<lsp::DidOpenTextDocumentParams>(n.params)
                else {
                    return;
                };
                let d = p.text_document;
                let key = d.uri.as_str().to_string();
                self.docs
                    .docs
                    .insert(key.clone(), Document::new(d.uri, d.text, d.version));
                self.publish(&key, out);
                self.mark_dependents(&key);
            }
            "textDocument/didChange" => {
                let Ok(p) = serde_json::from_value::<lsp::DidChangeTextDocumentParams>(n.params)
                else {
                    return;
                };
                let key = p.text_document.uri.as_str().to_string();
                let Some(doc) = self.docs.docs.get_mut(&key) else {
                    return;
                };
                for c in &p.content_changes {
                    convert::apply_change(&mut doc.text, c);
                }
                doc.version = p.text_document.version;
                doc.analysis = None;
                self.mark(&key);
                self.mark_dependents(&key);
            }
            "textDocument/didSave" => {
                let Ok(p) = serde_json::from_value::<lsp::DidSaveTextDocumentParams>(n.params)
                else {
                    return;
                };
                let key = p.text_document.uri.as_str().to_string();
                if let (Some(doc), Some(text)) = (self.docs.docs.get_mut(&key), p.text) {
                    doc.text = text;
                    doc.analysis = None;
                }
                if self.docs.docs.contains_key(&key) {
                    self.dirty.retain(|k| *k != key);
                    self.publish(&key, out);
                }
            }
            "textDocument/didClose" => {
                let Ok(p) = serde_json::from_value::<lsp::DidCloseTextDocumentParams>(n.params)
                else {
                    return;
                };
                let key = p.text_document.uri.as_str().to_string();
                // Files that imported it now read it from disk again.
                self.mark_dependents(&key);
                self.docs.docs.remove(&key);
                self.dirty.retain(|k| *k != key);
                out.messages
                    .push(publish_message(p.text_document.uri, Vec::new(), None));
            }
            _ => {}
        }
    }

    fn mark(&mut self, key: &str) {
        if !self.dirty.iter().any(|k| k == key) {
            self.dirty.push(key.to_string());
        }
        self.deadline = Some(Instant::now() + DEBOUNCE);
    }

    /// Re-analyses, after the debounce, open files that import `key`.
    fn mark_dependents(&mut self, key: &str) {
        for dep in self.docs.dependents(key) {
            if let Some(d) = self.docs.docs.get_mut(&dep) {
                d.analysis = None;
            }
            self.mark(&dep);
        }
    }

    /// Analyses a document (if stale) and publishes its diagnostics.
    fn publish(&mut self, key: &str, out: &mut Outcome) {
        if self.docs.ensure(key).is_none() {
            return;
        }
        let Some(doc) = self.docs.docs.get(key) else {
            return;
        };
        let Some(a) = doc.analysis.as_ref() else {
            return;
        };
        let uri = doc.uri.clone();
        let fallback = lsp::Range::default();
        let diags = a
            .comp
            .diagnostics
            .iter()
            .filter(|d| {
                // An open imported file shows its own errors.
                let file = d.primary.span.file;
                file == a.file
                    || a.comp
                        .sources
                        .get(file)
                        .and_then(|f| f.path.as_ref()?.canonicalize().ok())
                        .is_none_or(|p| !self.docs.is_open_path(&p))
            })
            .map(|d| {
                // An error in an imported file shows on the `use` that loads it.
                let at = a
                    .import_span(d.primary.span.file)
                    .and_then(|s| convert::span_range(&a.comp.sources, s))
                    .unwrap_or(fallback);
                convert::diagnostic(d, &a.comp.sources, a.file, at, &|f| a.uri_of(&uri, f))
            })
            .collect();
        out.messages
            .push(publish_message(uri, diags, Some(doc.version)));
    }
}

fn not_open(key: &str) -> (ErrorCode, String) {
    (
        ErrorCode::InvalidParams,
        format!("the document {key} is not open"),
    )
}

fn publish_message(
    uri: lsp::Uri,
    diagnostics: Vec<lsp::Diagnostic>,
    version: Option<i32>,
) -> Message {
    Message::Notification(Notification::new(
        "textDocument/publishDiagnostics".into(),
        lsp::PublishDiagnosticsParams {
            uri,
            diagnostics,
            version,
        },
    ))
}

fn log_message(text: &str) -> Message {
    Message::Notification(Notification::new(
        "window/logMessage".into(),
        lsp::LogMessageParams {
            typ: lsp::MessageType::ERROR,
            message: text.to_string(),
        },
    ))
}

#[cfg(test)]
mod transport_tests {
    use super::transport::{Frame, Reader};
    use super::*;

    fn frames(text: &str) -> std::sync::mpsc::Receiver<Frame> {
        let (tx, rx) = std::sync::mpsc::channel();
        let mut reader = Reader::new(text.as_bytes());
        while let Some(f) = reader.next_frame() {
            tx.send(f).expect("open");
        }
        rx
    }

    fn framed(v: Value) -> String {
        let body = v.to_string();
        format!("Content-Length: {}\r\n\r\n{body}", body.len())
    }

    /// The answers `serve` writes, parsed.
    fn answers(out: &[u8]) -> Vec<Value> {
        let text = String::from_utf8_lossy(out);
        let rx = frames(&text);
        rx.try_iter()
            .filter_map(|f| match f {
                Frame::Message(m) => serde_json::to_value(m).ok(),
                Frame::Bad(v, _) => Some(v),
            })
            .collect()
    }

    #[test]
    fn a_request_cancelled_before_it_is_reached_is_answered_as_cancelled() {
        let symbols = |id: i64| {
            serde_json::json!({"jsonrpc": "2.0", "id": id, "method": "textDocument/documentSymbol",
                "params": {"textDocument": {"uri": "file:///none.lgn"}}})
        };
        let input = [
            framed(symbols(1)),
            framed(symbols(2)),
            framed(serde_json::json!({"jsonrpc": "2.0", "method": "$/cancelRequest", "params": {"id": 2}})),
            framed(serde_json::json!({"jsonrpc": "2.0", "method": "exit"})),
        ]
        .concat();
        let rx = frames(&input);
        let mut out = Vec::new();
        serve(&rx, &mut out);
        let got = answers(&out);
        let by_id = |id: i64| {
            got.iter()
                .find(|m| m["id"] == serde_json::json!(id))
                .unwrap_or_else(|| panic!("no answer to {id}: {got:?}"))
        };
        // 1 is answered (the document is not open: an error, but not −32800).
        assert_ne!(by_id(1)["error"]["code"], serde_json::json!(-32800));
        assert_eq!(by_id(2)["error"]["code"], serde_json::json!(-32800));
    }

    #[test]
    fn garbage_is_one_error_and_the_next_frame_is_read() {
        let good = framed(serde_json::json!({"jsonrpc": "2.0", "method": "initialized"}));
        let input = format!("garbage\r\nmore garbage\r\n{good}Content-Length: 99999999999\r\n\r\n");
        let rx = frames(&input);
        let got: Vec<Frame> = rx.try_iter().collect();
        assert!(matches!(got[0], Frame::Bad(..)), "{got:?}");
        assert!(matches!(got[1], Frame::Message(_)), "{got:?}");
        assert!(
            matches!(got[2], Frame::Bad(..)),
            "a huge Content-Length: {got:?}"
        );
        assert_eq!(got.len(), 3, "{got:?}");
    }
}
