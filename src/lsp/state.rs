//! Open documents and their latest analysis: each buffer is compiled as a
//! root with every other open buffer overlaid on the file system, so that an
//! unsaved edit of an imported file is seen by the files that import it.

use std::collections::{BTreeMap, HashMap};
use std::path::PathBuf;

use lsp_types as lsp;

use super::convert;
use crate::ast;
use crate::diag::Sink;
use crate::model::{Item, ItemId, Module, ModuleId};
use crate::resolve::{LoadOptions, RootSource};
use crate::source::FileId;
use crate::Compilation;

/// One compiled buffer.
#[derive(Debug)]
pub struct Analysis {
    /// The compilation with the buffer as its root.
    pub comp: Compilation,
    /// The buffer's file in `comp.sources`.
    pub file: FileId,
    /// The buffer's module in `comp.model`.
    pub module: ModuleId,
    /// The buffer parsed on its own (spans in `file`), for symbols and `use` paths.
    pub ast: ast::File,
}

impl Analysis {
    /// The buffer's text as compiled.
    pub fn text(&self) -> &str {
        self.comp
            .sources
            .get(self.file)
            .map_or("", |f| f.text.as_str())
    }

    /// The buffer's module.
    pub fn module(&self) -> Option<&Module> {
        self.comp.model.modules.get(self.module.0 as usize)
    }

    /// The item of the buffer whose span contains `offset`.
    pub fn item_at(&self, offset: usize) -> Option<(ItemId, &Item)> {
        self.comp
            .model
            .items
            .iter()
            .enumerate()
            .find_map(|(i, it)| {
                let inside = it.module == self.module
                    && it.span.file == self.file
                    && it.span.range().contains(&offset);
                inside.then_some((ItemId(i as u32), it))
            })
    }

    /// The URI of a file of the compilation (the buffer's own URI for it).
    pub fn uri_of(&self, own: &lsp::Uri, file: FileId) -> Option<lsp::Uri> {
        if file == self.file {
            return Some(own.clone());
        }
        let path = self.comp.sources.get(file)?.path.as_ref()?;
        convert::path_to_uri(&path.canonicalize().unwrap_or_else(|_| path.clone()))
    }

    /// The `use` item of the buffer that loads `file` directly, if any.
    pub fn import_span(&self, file: FileId) -> Option<crate::source::Span> {
        let target = self.comp.sources.get(file)?;
        let canonical = target.path.as_ref().and_then(|p| p.canonicalize().ok());
        let module_name = self
            .comp
            .model
            .modules
            .iter()
            .find(|m| m.file == file)
            .map(|m| m.name.as_str());
        let dir = self
            .comp
            .sources
            .get(self.file)
            .and_then(|f| f.path.as_ref())
            .and_then(|p| p.parent().map(std::path::Path::to_path_buf));
        self.ast.items.iter().find_map(|it| {
            let ast::ItemKind::Use(u) = &it.kind else {
                return None;
            };
            let hit = match &u.source {
                ast::UseSource::File(lit) => {
                    let p = dir.as_ref()?.join(&lit.value).canonicalize().ok();
                    p.is_some() && p == canonical
                }
                ast::UseSource::Module(segs) => {
                    let names: Vec<&str> = segs.iter().map(|s| s.name.as_str()).collect();
                    // `use std::a::b;` may name module `std::a::b` or item `b` of `std::a`.
                    let full = names.join("::");
                    let parent = names[..names.len().saturating_sub(1)].join("::");
                    module_name.is_some_and(|m| m == full || m == parent)
                }
            };
            hit.then_some(it.span)
        })
    }

    /// Canonical paths of every file the compilation read besides the buffer.
    pub fn dependencies(&self) -> Vec<PathBuf> {
        self.comp
            .sources
            .ids()
            .filter(|&id| id != self.file)
            .filter_map(|id| {
                self.comp
                    .sources
                    .file(id)
                    .path
                    .as_ref()?
                    .canonicalize()
                    .ok()
            })
            .collect()
    }
}

/// An open buffer.
#[derive(Debug)]
pub struct Document {
    pub uri: lsp::Uri,
    /// The buffer's current text (edits applied).
    pub text: String,
    /// The client's version of `text`.
    pub version: i32,
    /// The file on disk, for `file://` URIs.
    pub path: Option<PathBuf>,
    /// Canonical `path`, the overlay key.
    pub key: Option<PathBuf>,
    /// The analysis of `text`, or `None` when it changed since.
    pub analysis: Option<Analysis>,
    /// Canonical paths the last analysis read (for re-publishing dependents).
    pub deps: Vec<PathBuf>,
}

impl Document {
    /// A document opened with `text`.
    pub fn new(uri: lsp::Uri, text: String, version: i32) -> Document {
        let path = convert::uri_to_path(&uri);
        let key = path.as_ref().and_then(|p| p.canonicalize().ok());
        Document {
            uri,
            text,
            version,
            path,
            key,
            analysis: None,
            deps: Vec::new(),
        }
    }
}

/// Compiles `text` (the buffer at `path`) with `overlay` over the file system.
pub fn analyse(
    uri: &lsp::Uri,
    text: &str,
    path: Option<PathBuf>,
    overlay: HashMap<PathBuf, String>,
) -> Analysis {
    let name = path
        .as_deref()
        .map(crate::resolve::display_name)
        .unwrap_or_else(|| uri.as_str().to_string());
    let roots = [RootSource::Text {
        name,
        path,
        text: text.to_string(),
    }];
    let opts = LoadOptions {
        overlay,
        ..LoadOptions::default()
    };
    let comp = crate::compile(&roots, opts);
    // The root is always the first module loaded and the first file added.
    let module = comp.model.roots.first().copied().unwrap_or(ModuleId(0));
    let file = comp
        .model
        .modules
        .get(module.0 as usize)
        .map_or(FileId(0), |m| m.file);
    let mut sink = Sink::new();
    let ast = crate::syntax::parse(file, text, &mut sink);
    Analysis {
        comp,
        file,
        module,
        ast,
    }
}

/// Every open document, by URI text.
#[derive(Debug, Default)]
pub struct Documents {
    /// Keyed by the URI's text.
    pub docs: BTreeMap<String, Document>,
}

impl Documents {
    /// The texts of open documents other than `except`, by canonical path.
    pub fn overlay(&self, except: &str) -> HashMap<PathBuf, String> {
        self.docs
            .iter()
            .filter(|(k, _)| k.as_str() != except)
            .filter_map(|(_, d)| Some((d.key.clone()?, d.text.clone())))
            .collect()
    }

    /// Analyses a document if its text changed since its last analysis.
    pub fn ensure(&mut self, key: &str) -> Option<&Analysis> {
        let stale = self.docs.get(key)?.analysis.is_none();
        if stale {
            let overlay = self.overlay(key);
            let d = self.docs.get_mut(key)?;
            let a = analyse(&d.uri, &d.text, d.path.clone(), overlay);
            d.deps = a.dependencies();
            d.analysis = Some(a);
        }
        self.docs.get(key)?.analysis.as_ref()
    }

    /// Open documents (other than `key`) whose last analysis read `key`'s file.
    pub fn dependents(&self, key: &str) -> Vec<String> {
        let Some(path) = self.docs.get(key).and_then(|d| d.key.clone()) else {
            return Vec::new();
        };
        self.docs
            .iter()
            .filter(|(k, d)| k.as_str() != key && d.deps.contains(&path))
            .map(|(k, _)| k.clone())
            .collect()
    }

    /// Whether an open document has this canonical path.
    pub fn is_open_path(&self, path: &std::path::Path) -> bool {
        self.docs.values().any(|d| d.key.as_deref() == Some(path))
    }
}
