//! Where the stdlib and the project root are, and how file names are shown.

use std::path::{Path, PathBuf};

/// The stdlib directory: `$LGNC_STDLIB`, or the stdlib embedded in this
/// binary, written once into a cache directory ([`super::embedded`]).
pub fn stdlib_dir() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("LGNC_STDLIB") {
        return Some(PathBuf::from(p));
    }
    static EMBEDDED: std::sync::OnceLock<Option<PathBuf>> = std::sync::OnceLock::new();
    EMBEDDED
        .get_or_init(|| super::embedded::materialise().map(|d| d.canonicalize().unwrap_or(d)))
        .clone()
}

/// The project root of a file: the nearest ancestor holding `lgnc.toml`,
/// `Cargo.toml` or `.git`, else the file's own directory.
pub fn project_root(file: &Path) -> PathBuf {
    let abs = file.canonicalize().unwrap_or_else(|_| file.to_path_buf());
    let start = abs.parent().map(Path::to_path_buf).unwrap_or_default();
    let mut dir = Some(start.as_path());
    while let Some(d) = dir {
        if ["lgnc.toml", "Cargo.toml", ".git"]
            .iter()
            .any(|m| d.join(m).exists())
        {
            return d.to_path_buf();
        }
        dir = d.parent();
    }
    start
}

/// A path as shown in diagnostics: `std/…` inside the stdlib, relative to
/// the current directory when inside it.
pub fn display_name(path: &Path) -> String {
    let abs = path.canonicalize().ok();
    let std_dir = stdlib_dir().and_then(|d| d.canonicalize().ok());
    if let (Some(std_dir), Some(abs)) = (&std_dir, &abs) {
        if let Ok(rel) = abs.strip_prefix(std_dir) {
            return format!("std/{}", rel.display());
        }
    }
    let cwd = std::env::current_dir()
        .ok()
        .and_then(|c| c.canonicalize().ok());
    if let (Some(cwd), Some(abs)) = (cwd, abs) {
        if let Ok(rel) = abs.strip_prefix(&cwd) {
            return rel.display().to_string();
        }
    }
    path.display().to_string()
}

/// Module names (`layouts`, `tyres`) available under the stdlib directory.
pub fn stdlib_modules(std_dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let Ok(rd) = std::fs::read_dir(std_dir) else {
        return out;
    };
    for e in rd.flatten() {
        let p = e.path();
        let Some(stem) = p.file_stem().and_then(|s| s.to_str()) else {
            continue;
        };
        let module_file = p.is_file() && p.extension().is_some_and(|x| x == "lgn");
        if module_file || (p.is_dir() && p.join("mod.lgn").is_file()) {
            out.push(stem.to_string());
        }
    }
    out.sort();
    out
}
