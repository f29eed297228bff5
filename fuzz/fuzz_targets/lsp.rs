//! The language server on arbitrary bytes: the stdio transport frames them
//! (`lgnc::lsp::transport::Reader`), and every well-formed message goes to
//! the server's handlers in process. Must never panic or hang; a bad frame
//! must be answered, never end the stream early.

#![no_main]

use lgnc::lsp::transport::{Frame, Reader};
use lgnc::lsp::Server;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let mut reader = Reader::new(data);
    let mut server = Server::default();
    while let Some(frame) = reader.next_frame() {
        match frame {
            Frame::Message(m) => {
                let out = server.handle(m);
                if out.exit.is_some() {
                    return;
                }
            }
            Frame::Bad(response, _) => assert!(response.get("error").is_some()),
        }
    }
});
