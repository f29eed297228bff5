//! `lgnc.toml` at the project root → the extra directories files may be
//! read from.
//!
//! ```toml
//! [paths]
//! # Model libraries kept outside the project (on purpose, e.g. behind a
//! # symbolic link); relative to the project root.
//! allowed_roots = ["../libs"]
//! ```
//!
//! A malformed file is E0771 at the offending text; an allowed root that
//! does not exist is W0770 (nothing can be read from it). Other tables are
//! ignored, so `lgnc.toml` stays free to hold settings of later versions.

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::diag::{Diagnostic, Sink};
use crate::source::{SourceMap, Span};

/// The name of the project file.
pub const PROJECT_FILE: &str = "lgnc.toml";

#[derive(Debug, Default, Deserialize)]
struct ProjectFile {
    #[serde(default)]
    paths: Option<PathsTable>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct PathsTable {
    #[serde(default)]
    allowed_roots: Vec<toml::Spanned<String>>,
}

/// The extra allowed roots named by `root/lgnc.toml` (absolute; the project
/// root itself is not among them). Problems with the file go to `sink`,
/// located in it.
pub fn allowed_roots(root: &Path, sources: &mut SourceMap, sink: &mut Sink) -> Vec<PathBuf> {
    let path = root.join(PROJECT_FILE);
    let Ok(text) = std::fs::read_to_string(&path) else {
        // No project file (or an unreadable one, which marks the root all the same).
        return Vec::new();
    };
    let parsed = toml::from_str::<ProjectFile>(&text);
    if parsed.as_ref().is_ok_and(|p| p.paths.is_none()) {
        return Vec::new();
    }
    let file = sources.add(super::display_name(&path), Some(path.clone()), text);
    let config = match parsed {
        Ok(c) => c,
        Err(e) => {
            let span = e
                .span()
                .map_or(Span::new(file, 0, 0), |r| Span::new(file, r.start, r.end));
            sink.push(
                Diagnostic::error(
                    "E0771",
                    "invalid lgnc.toml",
                    span,
                    e.message().to_string(),
                )
                .with_hint("`[paths] allowed_roots = [\"../libs\"]` names directories, relative to the project root, that files may also be read from"),
            );
            return Vec::new();
        }
    };
    let mut out = Vec::new();
    for entry in config.paths.unwrap_or_default().allowed_roots {
        let span = Span::new(file, entry.span().start, entry.span().end);
        let dir = root.join(entry.get_ref());
        if dir.is_dir() {
            out.push(dir);
        } else {
            sink.push(
                Diagnostic::warning(
                    "W0770",
                    "allowed root not found",
                    span,
                    format!("no directory `{}`", entry.get_ref()),
                )
                .with_note(format!(
                    "allowed roots are relative to the project root `{}`, the directory holding lgnc.toml",
                    shown(root)
                ))
                .with_hint("create the directory or remove the entry"),
            );
        }
    }
    out
}

/// A directory as diagnostics show it (`.` for the current one).
fn shown(dir: &Path) -> String {
    let s = super::display_name(dir);
    if s.is_empty() {
        ".".to_string()
    } else {
        s
    }
}
