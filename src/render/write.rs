//! Bytes → files on disk, the one way lgnc writes a file.
//!
//! What is at the path decides how it is written:
//!
//! - nothing, or a regular file: a temporary file in the same directory
//!   takes the bytes, gets the old file's permissions, and is renamed over
//!   the path, so a reader sees the old file or the new one, never half;
//! - a symbolic link: followed (to any depth, relative links from the
//!   link's directory) and its target replaced as above; the link stays;
//! - a FIFO or a character or block device: opened and written through
//!   (`/dev/null`, `/dev/stdout`, a named pipe), never replaced;
//! - a directory: refused ([`WriteError::IsDirectory`], exit 2).
//!
//! [`write_files`] writes several files all or nothing: every temporary
//! file is written before any is renamed, and a failure removes the
//! temporaries and puts back the files already replaced. The temporary
//! files never survive a failure.

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::diag::Diagnostic;
use crate::driver::errors::{self, Failure};

/// A file that could not be written, and why.
#[derive(Debug)]
pub enum WriteError {
    /// The path names a directory (or a link to one).
    IsDirectory { path: PathBuf },
    /// The operating system refused a step.
    Io { path: PathBuf, source: io::Error },
}

impl WriteError {
    /// The path the caller asked to write.
    pub fn path(&self) -> &Path {
        match self {
            WriteError::IsDirectory { path } | WriteError::Io { path, .. } => path,
        }
    }

    /// E0770 for a directory, E0759 with the system's reason otherwise; both exit 2.
    pub fn to_failure(&self) -> Failure {
        match self {
            WriteError::IsDirectory { path } => Failure::usage(
                errors::unlocated(
                    "E0770",
                    "output path is a directory",
                    format!("`{}` is a directory", path.display()),
                )
                .with_hint("name a file to write; lgnc never replaces a directory"),
            ),
            WriteError::Io { path, source } => errors::unwritable(path, source),
        }
    }

    /// The diagnostic of [`WriteError::to_failure`].
    pub fn to_diagnostic(&self) -> Diagnostic {
        *self.to_failure().diagnostic
    }
}

impl std::fmt::Display for WriteError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            WriteError::IsDirectory { path } => write!(f, "`{}` is a directory", path.display()),
            WriteError::Io { path, source } => {
                write!(f, "cannot write `{}`: {source}", path.display())
            }
        }
    }
}

impl std::error::Error for WriteError {}

/// Writes `bytes` to `path` (see the module documentation).
pub fn write_file(path: &Path, bytes: impl AsRef<[u8]>) -> Result<(), WriteError> {
    write_files(&[(path.to_path_buf(), bytes.as_ref())])
}

/// Writes `files` into `dir`, creating it (and its missing parents, and
/// the subdirectories of names such as `case4/metrics.json`) when needed,
/// all or nothing; on failure the directories it created are removed again.
pub fn write_into_dir<S: AsRef<[u8]>>(dir: &Path, files: &[(String, S)]) -> Result<(), WriteError> {
    let mut created = Vec::new();
    let subdirs = files
        .iter()
        .filter_map(|(name, _)| Path::new(name).parent())
        .filter(|p| !p.as_os_str().is_empty());
    for d in std::iter::once(dir.to_path_buf()).chain(subdirs.map(|p| dir.join(p))) {
        match create_dirs(&d) {
            Ok(c) => created.extend(c),
            Err(source) => {
                for d in created.iter().rev() {
                    let _ = fs::remove_dir(d);
                }
                return Err(WriteError::Io { path: d, source });
            }
        }
    }
    let list: Vec<(PathBuf, &[u8])> = files
        .iter()
        .map(|(name, text)| (dir.join(name), text.as_ref()))
        .collect();
    write_files(&list).inspect_err(|_| {
        // Innermost first; `remove_dir` leaves a directory that is not empty.
        for d in created.iter().rev() {
            let _ = fs::remove_dir(d);
        }
    })
}

/// Writes every file or none: each regular destination is staged as a
/// temporary file first, then all are renamed; a failure at any step
/// removes the temporaries, restores the files already replaced, and names
/// the file that failed. Devices and FIFOs are written last, through.
pub fn write_files(files: &[(PathBuf, &[u8])]) -> Result<(), WriteError> {
    let mut plans = Vec::with_capacity(files.len());
    for (path, bytes) in files {
        plans.push((path, *bytes, classify(path)?));
    }
    let mut staged: Vec<Staged> = Vec::new();
    for (path, bytes, plan) in &plans {
        if let Plan::Replace {
            target,
            permissions,
        } = plan
        {
            match stage(target, bytes, permissions.as_ref()) {
                Ok(temp) => staged.push(Staged {
                    temp,
                    target: target.clone(),
                    path: (*path).clone(),
                    backup: None,
                    existed: permissions.is_some(),
                }),
                Err(source) => {
                    discard(&staged);
                    return Err(WriteError::Io {
                        path: (*path).clone(),
                        source,
                    });
                }
            }
        }
    }
    commit(&mut staged)?;
    for (path, bytes, plan) in &plans {
        if let Plan::Through { target } = plan {
            write_through(target, bytes).map_err(|source| WriteError::Io {
                path: (*path).clone(),
                source,
            })?;
        }
    }
    Ok(())
}

/// A file written line by line as results arrive, committed at the end.
///
/// The lines go to `.NAME.lgnc-partial` beside the target (links followed),
/// written through to the operating system after each
/// ([`Journal::append`]); [`Journal::commit`] syncs it and renames it over
/// the target as [`write_file`] replaces a file. A run that dies leaves the
/// partial file and never a half-written target; a rerun may
/// [`Journal::resume`] it. A FIFO or device target (`/dev/stdout`) is
/// written through instead and cannot be resumed.
pub struct Journal {
    file: fs::File,
    /// The file being written (the partial file, or the device).
    at: PathBuf,
    /// The path as the caller gave it (for errors).
    path: PathBuf,
    /// Where the partial file is renamed to; `None` for a device.
    target: Option<(PathBuf, Option<fs::Permissions>)>,
}

impl Journal {
    /// Starts writing `path` afresh (an old partial file is replaced).
    pub fn create(path: &Path) -> Result<Journal, WriteError> {
        let io_err = |source| WriteError::Io {
            path: path.to_path_buf(),
            source,
        };
        match classify(path)? {
            Plan::Through { target } => {
                let file = fs::OpenOptions::new()
                    .write(true)
                    .open(&target)
                    .map_err(io_err)?;
                Ok(Journal {
                    file,
                    at: target,
                    path: path.to_path_buf(),
                    target: None,
                })
            }
            Plan::Replace {
                target,
                permissions,
            } => {
                let at = partial_of(&target);
                let file = fs::File::create(&at).map_err(io_err)?;
                Ok(Journal {
                    file,
                    at,
                    path: path.to_path_buf(),
                    target: Some((target, permissions)),
                })
            }
        }
    }

    /// The partial file a killed run left for `path`, with its text; `None`
    /// when there is none (or `path` is a device).
    pub fn resume(path: &Path) -> Result<Option<(Journal, String)>, WriteError> {
        let io_err = |source| WriteError::Io {
            path: path.to_path_buf(),
            source,
        };
        let Plan::Replace {
            target,
            permissions,
        } = classify(path)?
        else {
            return Ok(None);
        };
        let at = partial_of(&target);
        let text = match fs::read(&at) {
            Ok(bytes) => String::from_utf8_lossy(&bytes).into_owned(),
            Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(io_err(e)),
        };
        let file = fs::OpenOptions::new()
            .write(true)
            .open(&at)
            .map_err(io_err)?;
        let journal = Journal {
            file,
            at,
            path: path.to_path_buf(),
            target: Some((target, permissions)),
        };
        Ok(Some((journal, text)))
    }

    /// Keeps the first `bytes` of a resumed file and appends after them.
    pub fn keep(&mut self, bytes: usize) -> Result<(), WriteError> {
        use std::io::Seek;
        let r = self.file.set_len(bytes as u64).and_then(|()| {
            self.file
                .seek(io::SeekFrom::Start(bytes as u64))
                .map(|_| ())
        });
        r.map_err(|source| self.error(source))
    }

    /// Appends `text` and hands it to the operating system, so that it
    /// survives the process being killed.
    pub fn append(&mut self, text: &str) -> Result<(), WriteError> {
        let r = self
            .file
            .write_all(text.as_bytes())
            .and_then(|()| self.file.flush());
        r.map_err(|source| self.error(source))
    }

    /// Syncs the file and renames it over the target (keeping the replaced
    /// file's permissions).
    pub fn commit(self) -> Result<(), WriteError> {
        let result = (|| {
            self.file.sync_all()?;
            if let Some((target, permissions)) = &self.target {
                if let Some(p) = permissions {
                    fs::set_permissions(&self.at, p.clone())?;
                }
                fs::rename(&self.at, target)?;
            }
            Ok(())
        })();
        result.map_err(|source| self.error(source))
    }

    fn error(&self, source: io::Error) -> WriteError {
        WriteError::Io {
            path: self.path.clone(),
            source,
        }
    }

    /// The file being written (for messages: where a killed run's lines are).
    pub fn partial_path(&self) -> &Path {
        &self.at
    }
}

/// The partial file of a journal for `target`: `.NAME.lgnc-partial`.
fn partial_of(target: &Path) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    target.with_file_name(format!(".{name}.lgnc-partial"))
}

/// How one destination is written.
enum Plan {
    /// Temporary file + rename onto `target` (the path with links
    /// followed); `permissions` of the file being replaced, if any.
    Replace {
        target: PathBuf,
        permissions: Option<fs::Permissions>,
    },
    /// Opened and written in place (a FIFO or device).
    Through { target: PathBuf },
}

/// A temporary file waiting to be renamed over its target.
struct Staged {
    temp: PathBuf,
    target: PathBuf,
    /// The path as the caller gave it (for the error).
    path: PathBuf,
    /// A hard link to the replaced file, to put it back on failure.
    backup: Option<PathBuf>,
    /// Whether a file was there before.
    existed: bool,
}

/// What is at `path`, links followed.
fn classify(path: &Path) -> Result<Plan, WriteError> {
    let io_err = |source| WriteError::Io {
        path: path.to_path_buf(),
        source,
    };
    let target = follow_links(path).map_err(io_err)?;
    match fs::metadata(&target) {
        Err(e) if e.kind() == io::ErrorKind::NotFound => Ok(Plan::Replace {
            target,
            permissions: None,
        }),
        Err(e) => Err(io_err(e)),
        Ok(m) if m.is_dir() => Err(WriteError::IsDirectory {
            path: path.to_path_buf(),
        }),
        Ok(m) if m.is_file() => Ok(Plan::Replace {
            target,
            permissions: Some(m.permissions()),
        }),
        Ok(_) => Ok(Plan::Through { target }),
    }
}

/// `path` with symbolic links in its last component followed; a dangling
/// link gives the path it points to (which the write then creates).
fn follow_links(path: &Path) -> io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    // As the kernel does (ELOOP), give up after 40 links.
    for _ in 0..40 {
        match fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let to = fs::read_link(&p)?;
                p = match p.parent() {
                    Some(dir) if to.is_relative() => dir.join(to),
                    _ => to,
                };
            }
            _ => return Ok(p),
        }
    }
    Err(io::Error::other("too many levels of symbolic links"))
}

/// Distinguishes temporary files of one process.
static SEQUENCE: AtomicUsize = AtomicUsize::new(0);

/// A fresh hidden name beside `target`: `.NAME.lgnc-KIND-PID-N`.
fn sibling(target: &Path, kind: &str) -> PathBuf {
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let n = SEQUENCE.fetch_add(1, Ordering::Relaxed);
    target.with_file_name(format!(".{name}.lgnc-{kind}-{}-{n}", std::process::id()))
}

/// Writes `bytes` to a new temporary file beside `target`; it is removed
/// again when any step fails.
fn stage(
    target: &Path,
    bytes: &[u8],
    permissions: Option<&fs::Permissions>,
) -> io::Result<PathBuf> {
    let temp = loop {
        let t = sibling(target, "tmp");
        match fs::OpenOptions::new().write(true).create_new(true).open(&t) {
            Ok(f) => break (t, f),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    };
    let (path, mut file) = temp;
    let result = (|| {
        file.write_all(bytes)?;
        file.sync_all()?;
        drop(file);
        if let Some(p) = permissions {
            fs::set_permissions(&path, p.clone())?;
        }
        Ok(())
    })();
    match result {
        Ok(()) => Ok(path),
        Err(e) => {
            let _ = fs::remove_file(&path);
            Err(e)
        }
    }
}

/// Renames every staged file over its target; on a failure puts back what
/// was replaced and removes the rest.
fn commit(staged: &mut [Staged]) -> Result<(), WriteError> {
    for i in 0..staged.len() {
        let s = &mut staged[i];
        if s.existed {
            // Without hard links (some file systems) the old file cannot be
            // put back, but the write still goes ahead.
            let b = sibling(&s.target, "old");
            s.backup = fs::hard_link(&s.target, &b).is_ok().then_some(b);
        }
        if let Err(source) = fs::rename(&s.temp, &s.target) {
            let path = s.path.clone();
            roll_back(&staged[..i]);
            discard(&staged[i..]);
            return Err(WriteError::Io { path, source });
        }
    }
    for s in staged.iter() {
        if let Some(b) = &s.backup {
            let _ = fs::remove_file(b);
        }
    }
    Ok(())
}

/// Undoes committed renames: the old file back, or the new one removed.
fn roll_back(done: &[Staged]) {
    for s in done {
        match &s.backup {
            Some(b) => {
                let _ = fs::rename(b, &s.target);
            }
            None if !s.existed => {
                let _ = fs::remove_file(&s.target);
            }
            None => {}
        }
    }
}

/// Removes the temporary files (and backups) of entries not committed.
fn discard(staged: &[Staged]) {
    for s in staged {
        let _ = fs::remove_file(&s.temp);
        if let Some(b) = &s.backup {
            let _ = fs::remove_file(b);
        }
    }
}

/// Opens a FIFO or device and writes the bytes to it.
fn write_through(target: &Path, bytes: &[u8]) -> io::Result<()> {
    let mut f = fs::OpenOptions::new().write(true).open(target)?;
    f.write_all(bytes)?;
    f.flush()
}

/// Creates `dir` and its missing ancestors; returns those it created,
/// outermost first.
fn create_dirs(dir: &Path) -> io::Result<Vec<PathBuf>> {
    let mut missing = Vec::new();
    let mut d = Some(dir);
    while let Some(p) = d.filter(|p| !p.as_os_str().is_empty()) {
        if fs::symlink_metadata(p).is_ok() {
            break;
        }
        missing.push(p.to_path_buf());
        d = p.parent();
    }
    missing.reverse();
    fs::create_dir_all(dir)?;
    Ok(missing)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("lgnc-write-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).expect("scratch dir");
        d
    }

    fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .expect("dir")
            .map(|e| e.expect("entry").file_name().to_string_lossy().to_string())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_journal_is_the_target_only_once_committed() {
        let d = scratch("journal");
        let p = d.join("s.jsonl");
        let mut j = Journal::create(&p).expect("create");
        j.append("one\n").expect("append");
        j.append("two, cut").expect("append");
        assert!(!p.exists(), "nothing at the target before the commit");
        drop(j);
        let (mut j, text) = Journal::resume(&p)
            .expect("resume")
            .expect("a partial file");
        assert_eq!(text, "one\ntwo, cut");
        j.keep(4).expect("keep");
        j.append("two\n").expect("append");
        j.commit().expect("commit");
        assert_eq!(fs::read_to_string(&p).expect("read"), "one\ntwo\n");
        assert_eq!(entries(&d), ["s.jsonl"]);
        assert!(Journal::resume(&p).expect("resume").is_none());
    }

    #[test]
    fn a_new_file_and_a_replaced_one() {
        let d = scratch("plain");
        let p = d.join("a.txt");
        write_file(&p, "one").expect("write");
        write_file(&p, "two").expect("rewrite");
        assert_eq!(fs::read_to_string(&p).expect("read"), "two");
        assert_eq!(entries(&d), ["a.txt"]);
    }

    #[test]
    fn a_directory_is_refused_and_nothing_is_left() {
        let d = scratch("dir");
        fs::create_dir(d.join("out")).expect("mkdir");
        let e = write_file(&d.join("out"), "x").expect_err("a directory");
        assert!(matches!(e, WriteError::IsDirectory { .. }), "{e}");
        assert_eq!(e.to_failure().exit, 2);
        assert_eq!(entries(&d), ["out"]);
    }

    #[test]
    fn all_or_nothing_rolls_back_earlier_files() {
        let d = scratch("batch");
        fs::write(d.join("a"), "old a").expect("seed");
        // The last destination's directory does not exist: staging fails
        // after the first temporary file is written.
        let files: Vec<(PathBuf, &[u8])> = vec![
            (d.join("a"), b"new a"),
            (d.join("b"), b"new b"),
            (d.join("missing/c"), b"new c"),
        ];
        let e = write_files(&files).expect_err("missing directory");
        assert_eq!(e.path(), d.join("missing/c"));
        assert_eq!(entries(&d), ["a"]);
        assert_eq!(fs::read_to_string(d.join("a")).expect("read"), "old a");
    }

    #[test]
    fn a_created_directory_is_removed_on_failure() {
        let d = scratch("mkdir");
        let out = d.join("x/y");
        // `g` is both a file and the directory of `g/h`: nothing is written.
        let files = vec![("g".to_string(), "1"), ("g/h".to_string(), "2")];
        assert!(write_into_dir(&out, &files).is_err());
        assert_eq!(entries(&d), Vec::<String>::new());
    }

    #[test]
    fn names_with_a_directory_are_written_into_it() {
        let d = scratch("subdir");
        let files = vec![("f".to_string(), "1"), ("case4/g".to_string(), "2")];
        write_into_dir(&d, &files).expect("written");
        assert_eq!(fs::read_to_string(d.join("case4/g")).expect("read"), "2");
        assert_eq!(fs::read_to_string(d.join("f")).expect("read"), "1");
    }
}
