//! Files → parsed modules: reads the root files, follows `use` imports to the
//! stdlib (`use std::layouts::...`) and to relative files (`use "lib.lgn"`),
//! and parses each file once.
//!
//! Invariant: every module is loaded at most once (import cycles are fine),
//! and no file named by a model (import, tyre, road) is read from outside
//! the project root, the allowed roots of `lgnc.toml` or the stdlib without
//! an E0104 diagnostic — judged on the canonical path, so a symbolic link
//! cannot lead out.

pub mod config;
pub mod embedded;
mod paths;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

pub use embedded::stdlib_item;
pub use paths::{display_name, project_root, stdlib_dir};

use crate::ast;
use crate::diag::{Diagnostic, Sink};
use crate::source::{FileId, SourceMap, Span};
use crate::syntax;

/// One parsed file and what its imports resolved to.
#[derive(Debug, Clone)]
pub struct Loaded {
    pub file: FileId,
    /// `std::layouts` for stdlib modules, the display name otherwise.
    pub name: String,
    pub ast: ast::File,
    /// The directory relative paths in this file start from.
    pub dir: PathBuf,
    /// Whether the file belongs to the stdlib.
    pub is_std: bool,
    /// The directories that relative paths in this file may not leave: the
    /// project root first, then the allowed roots of its `lgnc.toml` (for
    /// stdlib files, the stdlib).
    pub allowed_roots: Vec<PathBuf>,
    /// For each `use` item (by index in `ast.items`): the module it names, and
    /// the item named by the path's last segment when that is not a module.
    pub imports: Vec<Import>,
}

/// A resolved `use`.
#[derive(Debug, Clone)]
pub struct Import {
    pub item_index: usize,
    /// Index into the loaded modules.
    pub module: usize,
    /// `use std::layouts::L2;`: the single item named by the last segment.
    pub single: Option<ast::Ident>,
}

/// Where roots and imports are looked for.
#[derive(Debug, Clone)]
pub struct LoadOptions {
    pub stdlib: Option<PathBuf>,
    /// The project root; `None` derives it from the first root file.
    pub root: Option<PathBuf>,
    /// Texts that replace files on disk, by canonical path (an editor's
    /// unsaved buffers), so that an import sees what the user is typing.
    pub overlay: HashMap<PathBuf, String>,
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions {
            stdlib: stdlib_dir(),
            root: None,
            overlay: HashMap::new(),
        }
    }
}

/// A root: a file on disk, or text with a name (editor buffers, `--expr`).
#[derive(Debug, Clone)]
pub enum RootSource {
    Path(PathBuf),
    Text {
        name: String,
        path: Option<PathBuf>,
        text: String,
    },
}

struct Loader<'a> {
    sources: &'a mut SourceMap,
    sink: &'a mut Sink,
    opts: LoadOptions,
    /// The project root and the extra roots of its `lgnc.toml`.
    roots: Vec<PathBuf>,
    modules: Vec<Loaded>,
    /// Canonical paths of loaded modules, parallel to `modules`.
    keys: Vec<Option<PathBuf>>,
}

/// Loads the roots and everything they import. Returns the modules (roots
/// first, in order) and the indices of the roots.
pub fn load(
    sources: &mut SourceMap,
    roots: &[RootSource],
    opts: LoadOptions,
    sink: &mut Sink,
) -> (Vec<Loaded>, Vec<usize>) {
    let root = opts.root.clone().unwrap_or_else(|| match roots.first() {
        Some(RootSource::Path(p)) => project_root(p),
        Some(RootSource::Text { path: Some(p), .. }) => project_root(p),
        _ => std::env::current_dir().unwrap_or_default(),
    });
    let extra = config::allowed_roots(&root, sources, sink);
    let allowed = std::iter::once(root).chain(extra).collect();
    let mut loader = Loader {
        sources,
        sink,
        opts,
        roots: allowed,
        modules: Vec::new(),
        keys: Vec::new(),
    };
    let mut root_ids = Vec::new();
    for r in roots {
        let idx = match r {
            RootSource::Path(p) => loader.load_path(p, false, None, None),
            RootSource::Text { name, path, text } => {
                let key = path.as_ref().and_then(|p| p.canonicalize().ok());
                let dir = path
                    .as_ref()
                    .and_then(|p| p.parent().map(Path::to_path_buf))
                    .unwrap_or_else(|| std::env::current_dir().unwrap_or_default());
                Some(loader.add_text(
                    name.clone(),
                    path.clone(),
                    key,
                    text.clone(),
                    dir,
                    false,
                    name.clone(),
                ))
            }
        };
        if let Some(i) = idx {
            root_ids.push(i);
        }
    }
    let mut next = 0;
    while next < loader.modules.len() {
        loader.resolve_imports(next);
        next += 1;
    }
    (loader.modules, root_ids)
}

impl Loader<'_> {
    #[allow(clippy::too_many_arguments)]
    fn add_text(
        &mut self,
        name: String,
        path: Option<PathBuf>,
        key: Option<PathBuf>,
        text: String,
        dir: PathBuf,
        is_std: bool,
        module_name: String,
    ) -> usize {
        let file = self.sources.add(name, path, text);
        let text = self.sources.file(file).text.clone();
        let ast = syntax::parse(file, &text, self.sink);
        let allowed_roots = if is_std {
            self.opts.stdlib.clone().into_iter().collect()
        } else {
            self.roots.clone()
        };
        self.modules.push(Loaded {
            file,
            name: module_name,
            ast,
            dir,
            is_std,
            allowed_roots,
            imports: Vec::new(),
        });
        self.keys.push(key);
        self.modules.len() - 1
    }

    /// Loads a file (once), reporting I/O errors at `at`.
    fn load_path(
        &mut self,
        path: &Path,
        is_std: bool,
        module_name: Option<String>,
        at: Option<Span>,
    ) -> Option<usize> {
        let key = path.canonicalize().ok();
        if let Some(k) = &key {
            if let Some(i) = self.keys.iter().position(|x| x.as_ref() == Some(k)) {
                return Some(i);
            }
        }
        let overlaid = key.as_ref().and_then(|k| self.opts.overlay.get(k)).cloned();
        // Read what was checked: the canonical path, not the link.
        let read_from = key.as_deref().unwrap_or(path);
        let text = match overlaid.map_or_else(|| std::fs::read_to_string(read_from), Ok) {
            Ok(t) => t,
            Err(e) => {
                let span = at.unwrap_or(Span::DETACHED);
                self.sink.push(
                    Diagnostic::error(
                        "E0500",
                        "cannot read file",
                        span,
                        format!("cannot read `{}`", path.display()),
                    )
                    .with_note(e.to_string()),
                );
                return None;
            }
        };
        let name = display_name(path);
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let module_name = module_name.unwrap_or_else(|| name.clone());
        Some(self.add_text(
            name,
            Some(path.to_path_buf()),
            key,
            text,
            dir,
            is_std,
            module_name,
        ))
    }

    fn resolve_imports(&mut self, index: usize) {
        let uses: Vec<(usize, ast::UseItem, Span)> = self.modules[index]
            .ast
            .items
            .iter()
            .enumerate()
            .filter_map(|(i, it)| match &it.kind {
                ast::ItemKind::Use(u) => Some((i, u.clone(), it.span)),
                _ => None,
            })
            .collect();
        for (item_index, u, span) in uses {
            let resolved = match &u.source {
                ast::UseSource::File(s) => self.import_file(index, s).map(|m| (m, None)),
                ast::UseSource::Module(segs) => self.import_module(segs, &u.names, span),
            };
            if let Some((module, single)) = resolved {
                self.modules[index].imports.push(Import {
                    item_index,
                    module,
                    single,
                });
            }
        }
    }

    fn import_file(&mut self, from: usize, lit: &ast::StringLit) -> Option<usize> {
        let dir = self.modules[from].dir.clone();
        let is_std = self.modules[from].is_std;
        let path = dir.join(&lit.value);
        let allowed = self.modules[from].allowed_roots.clone();
        if !self.inside(&path, &allowed, lit.span) {
            return None;
        }
        self.load_path(&path, is_std, None, Some(lit.span))
    }

    /// Checks that `path` lies under `roots` (or the stdlib), reporting E0104.
    fn inside(&mut self, path: &Path, roots: &[PathBuf], span: Span) -> bool {
        match check_inside(path, roots, self.opts.stdlib.as_deref(), span, "E0103") {
            Ok(()) => true,
            Err(d) => {
                self.sink.push(*d);
                false
            }
        }
    }

    fn import_module(
        &mut self,
        segs: &[ast::Ident],
        names: &ast::UseNames,
        span: Span,
    ) -> Option<(usize, Option<ast::Ident>)> {
        let first = segs.first()?;
        if first.name != "std" {
            let s = segs.iter().fold(first.span, |a, b| a.join(b.span));
            self.sink.push(
                Diagnostic::error(
                    "E0103",
                    "module not found",
                    s,
                    "module paths start with `std`",
                )
                .with_hint("import a file of this project with `use \"path/file.lgn\";`"),
            );
            return None;
        }
        let Some(std_dir) = self.opts.stdlib.clone() else {
            self.sink.push(
                Diagnostic::error(
                    "E0103",
                    "module not found",
                    first.span,
                    "the stdlib directory was not found",
                )
                .with_hint("set LGNC_STDLIB to the stdlib directory"),
            );
            return None;
        };
        let rest: Vec<&str> = segs[1..].iter().map(|s| s.name.as_str()).collect();
        if let Some(p) = module_file(&std_dir, &rest) {
            let name = module_name(&rest);
            return self
                .load_path(&p, true, Some(name), Some(span))
                .map(|m| (m, None));
        }
        // `use std::layouts::L2;`: the last segment names an item of the parent module.
        if matches!(names, ast::UseNames::Path) && rest.len() >= 2 {
            let parent = &rest[..rest.len() - 1];
            if let Some(p) = module_file(&std_dir, parent) {
                let name = module_name(parent);
                let single = segs.last().cloned();
                return self
                    .load_path(&p, true, Some(name), Some(span))
                    .map(|m| (m, single));
            }
        }
        let s = segs.iter().fold(first.span, |a, b| a.join(b.span));
        let available = paths::stdlib_modules(&std_dir);
        let wanted = rest.join("::");
        let mut d = Diagnostic::error(
            "E0103",
            "module not found",
            s,
            format!("no module `std::{wanted}`"),
        );
        if let Some(m) = crate::diag::did_you_mean(&wanted, available.iter().map(String::as_str)) {
            d = d.with_hint(format!("did you mean `std::{m}`?"));
        } else if !available.is_empty() {
            d = d.with_note(format!(
                "the stdlib has: {}",
                available
                    .iter()
                    .map(|m| format!("std::{m}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
        self.sink.push(d);
        None
    }
}

fn module_name(segs: &[&str]) -> String {
    if segs.is_empty() {
        "std".to_string()
    } else {
        format!("std::{}", segs.join("::"))
    }
}

/// `stdlib/a/b.lgn` or `stdlib/a/b/mod.lgn` for `std::a::b`.
fn module_file(std_dir: &Path, segs: &[&str]) -> Option<PathBuf> {
    if segs.is_empty() || segs.iter().any(|s| s.is_empty()) {
        return None;
    }
    let mut p = std_dir.to_path_buf();
    for s in segs {
        p.push(s);
    }
    let file = p.with_extension("lgn");
    if file.is_file() {
        return Some(file);
    }
    let m = p.join("mod.lgn");
    m.is_file().then_some(m)
}

/// Checks that `path` lies under one of `roots` (the project root first,
/// then the allowed roots of `lgnc.toml`) or the stdlib (E0104 otherwise)
/// and that it exists (E0103, or E0500 with `missing_code = "E0500"`).
///
/// A path that exists is judged by its canonical form against the canonical
/// roots, so that a symbolic link inside the project cannot lead out of it;
/// a path that does not exist, by its lexical form.
pub fn check_inside(
    path: &Path,
    roots: &[PathBuf],
    stdlib: Option<&Path>,
    span: Span,
    missing_code: &'static str,
) -> Result<(), Box<Diagnostic>> {
    let lexical_roots: Vec<PathBuf> = roots
        .iter()
        .map(PathBuf::as_path)
        .chain(stdlib)
        .map(lexical_absolute)
        .collect();
    let canon_roots: Vec<PathBuf> = lexical_roots
        .iter()
        .filter_map(|r| r.canonicalize().ok())
        .collect();
    let lexical = lexical_absolute(path);
    let canonical = path.canonicalize().ok();
    let inside = match &canonical {
        Some(c) => canon_roots.iter().any(|r| c.starts_with(r)),
        None => lexical_roots
            .iter()
            .chain(&canon_roots)
            .any(|r| lexical.starts_with(r)),
    };
    if !inside {
        let through_link = lexical_roots
            .iter()
            .chain(&canon_roots)
            .any(|r| lexical.starts_with(r));
        let label = if through_link {
            "this path leads outside the project root through a symbolic link"
        } else {
            "this path leads outside the project root"
        };
        let mut d = Diagnostic::error("E0104", "import outside the project", span, label);
        if let (true, Some(c)) = (through_link, &canonical) {
            d = d.with_note(format!("it resolves to `{}`", c.display()));
        }
        if let Some((root, extra)) = roots.split_first() {
            let shown = |p: &Path| {
                let s = display_name(p);
                if s.is_empty() {
                    ".".to_string()
                } else {
                    s
                }
            };
            let mut note = format!(
                "files may be read only under the project root `{}`",
                shown(root)
            );
            for r in extra {
                note.push_str(&format!(", `{}`", shown(r)));
            }
            note.push_str(" and the stdlib");
            d = d.with_note(note);
        }
        return Err(Box::new(d.with_hint(
            "move the file into the project, or name its directory in `allowed_roots` under `[paths]` in the project's lgnc.toml",
        )));
    }
    if !path.is_file() {
        let (title, hint) = if missing_code == "E0500" {
            (
                "cannot read file",
                "paths are relative to the directory of the file that names them",
            )
        } else {
            (
                "module not found",
                "relative imports start from the directory of the importing file",
            )
        };
        return Err(Box::new(
            Diagnostic::error(
                missing_code,
                title,
                span,
                format!("no file `{}`", display_name(path)),
            )
            .with_hint(hint),
        ));
    }
    Ok(())
}

/// An absolute path with `.` and `..` resolved without touching the file system.
fn lexical_absolute(path: &Path) -> PathBuf {
    let abs = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir().unwrap_or_default().join(path)
    };
    let mut out = PathBuf::new();
    for c in abs.components() {
        match c {
            std::path::Component::ParentDir => {
                out.pop();
            }
            std::path::Component::CurDir => {}
            other => out.push(other),
        }
    }
    out
}
