//! `lgnc lsp`: the language server on stdin/stdout (see `docs/editors.md`).

use super::{EXIT_OK, EXIT_USAGE};
use crate::diag::{render_human, RenderStyle};
use crate::source::SourceMap;

/// Arguments of `lgnc lsp`.
#[derive(Debug, clap::Args)]
pub struct LspArgs {
    /// Accepted for editors that pass it; stdio is the only transport.
    #[arg(long)]
    pub stdio: bool,
}

/// Runs the server until the client sends `exit`.
pub fn run(_args: LspArgs) -> u8 {
    match crate::lsp::run_stdio() {
        Ok(0) => EXIT_OK,
        // `exit` without `shutdown` first: the LSP asks for exit code 1.
        Ok(_) => super::EXIT_INPUT,
        Err(e) => {
            let d = crate::driver::errors::unlocated(
                "E0769",
                "the language server stopped",
                format!("lgnc lsp: {e}"),
            );
            let text = render_human(&[d], &SourceMap::new(), RenderStyle::Plain);
            eprint!("{text}");
            EXIT_USAGE
        }
    }
}
