//! The stdlib inside the binary: its files, embedded at build time
//! (`build.rs`), written once into a cache directory that `std::…` imports,
//! tyre files and editors' go-to-definition then read like any file.
//!
//! Input: the embedded table. Output: a directory holding exactly those
//! files. Invariant: the directory's name carries a hash of the contents,
//! it is filled under a temporary name and renamed into place only when
//! complete, so concurrent processes (a job array starting at once) and
//! different lgnc versions never see a half-written or foreign stdlib.

use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};

mod table {
    include!(concat!(env!("OUT_DIR"), "/stdlib.rs"));
}

/// The embedded files: (path relative to the stdlib root, bytes).
pub fn files() -> &'static [(&'static str, &'static [u8])] {
    table::FILES
}

/// The stdlib module (`std::cases`) whose file declares an item `name`, by
/// a line `landing name {`, `network name(…)`, …; the first in file order.
pub fn stdlib_item(name: &str) -> Option<String> {
    let declares = |line: &str| {
        let mut words = line.split_whitespace();
        let (Some(kind), Some(rest)) = (words.next(), words.next()) else {
            return false;
        };
        let declared = rest
            .split(|c: char| !(c.is_alphanumeric() || c == '_'))
            .next();
        kind != "use" && crate::syntax::ITEM_KEYWORDS.contains(&kind) && declared == Some(name)
    };
    files().iter().find_map(|(path, bytes)| {
        let module = path.strip_suffix(".lgn")?;
        let module = module.strip_suffix("/mod").unwrap_or(module);
        let text = std::str::from_utf8(bytes).ok()?;
        text.lines()
            .any(declares)
            .then(|| format!("std::{}", module.replace('/', "::")))
    })
}

/// Marks a complete directory.
const COMPLETE: &str = ".lgnc-complete";

/// The first 16 hex digits of a hash of the embedded names and bytes.
fn tag() -> String {
    let mut h = Sha256::new();
    for (name, bytes) in files() {
        h.update((name.len() as u64).to_le_bytes());
        h.update(name.as_bytes());
        h.update((bytes.len() as u64).to_le_bytes());
        h.update(bytes);
    }
    h.finalize()
        .iter()
        .take(8)
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// Where caches go: `$XDG_CACHE_HOME`, `$HOME/.cache`, then the temporary
/// directory.
fn bases() -> Vec<PathBuf> {
    let mut v = Vec::new();
    if let Some(x) = std::env::var_os("XDG_CACHE_HOME").filter(|x| !x.is_empty()) {
        v.push(PathBuf::from(x));
    }
    if let Some(h) = std::env::var_os("HOME").filter(|h| !h.is_empty()) {
        v.push(PathBuf::from(h).join(".cache"));
    }
    v.push(std::env::temp_dir());
    v
}

/// The directory holding the embedded stdlib, written on first use; `None`
/// when no cache location can be written.
pub fn materialise() -> Option<PathBuf> {
    let name = format!("stdlib-{}", tag());
    bases()
        .into_iter()
        .find_map(|b| materialise_in(&b.join("lgnc"), &name).ok())
}

fn materialise_in(base: &Path, name: &str) -> io::Result<PathBuf> {
    let dir = base.join(name);
    if dir.join(COMPLETE).is_file() {
        return Ok(dir);
    }
    fs::create_dir_all(base)?;
    let temp = base.join(format!(".{name}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&temp);
    let written = write_all(&temp);
    if let Err(e) = written {
        let _ = fs::remove_dir_all(&temp);
        return Err(e);
    }
    match fs::rename(&temp, &dir) {
        Ok(()) => Ok(dir),
        // Another process put it there first.
        Err(_) if dir.join(COMPLETE).is_file() => {
            let _ = fs::remove_dir_all(&temp);
            Ok(dir)
        }
        Err(e) => {
            let _ = fs::remove_dir_all(&temp);
            Err(e)
        }
    }
}

/// Writes every embedded file under `root` (read-only), then the marker.
fn write_all(root: &Path) -> io::Result<()> {
    for (rel, bytes) in files() {
        let p = root.join(rel);
        if let Some(parent) = p.parent() {
            fs::create_dir_all(parent)?;
        }
        fs::write(&p, bytes)?;
        let mut perm = fs::metadata(&p)?.permissions();
        perm.set_readonly(true);
        fs::set_permissions(&p, perm)?;
    }
    fs::write(root.join(COMPLETE), tag())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_stdlib_is_the_source_tree_s() {
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("stdlib");
        assert!(files().iter().any(|(n, _)| *n == "layouts.lgn"));
        assert!(files().iter().any(|(n, _)| *n == "tyres/mod.lgn"));
        for (rel, bytes) in files() {
            let on_disk = fs::read(src.join(rel)).expect("the source file");
            assert_eq!(on_disk.as_slice(), *bytes, "{rel}");
        }
    }

    #[test]
    fn it_is_written_once_and_completely() {
        let base = std::env::temp_dir().join(format!("lgnc-embed-{}", std::process::id()));
        let _ = fs::remove_dir_all(&base);
        let a = materialise_in(&base, "stdlib-x").expect("first");
        let b = materialise_in(&base, "stdlib-x").expect("again");
        assert_eq!(a, b);
        for (rel, bytes) in files() {
            assert_eq!(fs::read(a.join(rel)).expect("file"), *bytes, "{rel}");
        }
        let names: Vec<String> = fs::read_dir(&base)
            .expect("base")
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, ["stdlib-x"], "no temporary directory is left");
        // Read-only files: make them writable to clean up.
        for (rel, _) in files() {
            let p = a.join(rel);
            let mut perm = fs::metadata(&p).expect("meta").permissions();
            #[allow(clippy::permissions_set_readonly_false)]
            perm.set_readonly(false);
            let _ = fs::set_permissions(&p, perm);
        }
        let _ = fs::remove_dir_all(&base);
    }
}
