//! The output of `--shard K/N` runs: a header line, one line per point or
//! start streamed as results finish, an `end` line once complete.
//!
//! With `-o FILE` the lines go through a [`Journal`] (`.FILE.lgnc-partial`,
//! renamed to FILE when the shard is complete), so a killed run leaves its
//! finished lines behind and `--resume` continues from them. Within a study
//! the lines are written in index order as a contiguous prefix completes,
//! so a partial file always holds the first points of its slice and a
//! resumed file is byte for byte the file an uninterrupted run writes.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use crate::driver::errors::{self, Failure};
use crate::optimise::{parse_shard, ShardHeader, ShardLine};
use crate::render::{Journal, WriteError};

/// The test hook that stops a shard after this many new lines, as a kill
/// would (`LGNC_TEST_ABORT_AFTER=k`; exit 137, nothing committed).
const ABORT_HOOK: &str = "LGNC_TEST_ABORT_AFTER";

enum Out {
    File(Journal),
    Stdout,
}

/// Where a shard's lines go, shared by the worker threads.
pub(crate) struct ShardWriter {
    out: Mutex<Option<Out>>,
    /// Result lines in the output (resumed and new).
    lines: AtomicUsize,
    /// New lines this process wrote.
    new_lines: AtomicUsize,
    failed: Mutex<Option<WriteError>>,
    abort_after: Option<usize>,
}

/// What `open` found.
pub(crate) enum Opened {
    /// Write (or continue writing): the lines already there.
    Run(ShardWriter, Vec<ShardLine>),
    /// `--resume` of a shard whose file is already complete.
    Complete,
}

fn refuse_resume(path: &Path, why: String) -> Failure {
    Failure::input(
        errors::unlocated("E0772", "cannot resume the shard", why).with_hint(format!(
            "rerun without --resume to start the shard over (it replaces `{}`)",
            path.display()
        )),
    )
}

impl ShardWriter {
    fn new(out: Out, done: usize) -> ShardWriter {
        ShardWriter {
            out: Mutex::new(Some(out)),
            lines: AtomicUsize::new(done),
            new_lines: AtomicUsize::new(0),
            failed: Mutex::new(None),
            abort_after: std::env::var(ABORT_HOOK).ok().and_then(|v| v.parse().ok()),
        }
    }

    /// Opens the output of a shard with this header: stdout, a fresh file,
    /// or (`resume`) the partial file a killed run left.
    pub(crate) fn open(
        output: Option<&Path>,
        resume: bool,
        header: &ShardHeader,
    ) -> Result<Opened, Failure> {
        let head = line_text(&ShardLine::Header(header.clone()));
        let Some(path) = output else {
            if resume {
                return Err(errors::usage(
                    "--resume continues a shard file: give it with -o FILE",
                ));
            }
            let w = ShardWriter::new(Out::Stdout, 0);
            w.append(&head);
            return Ok(Opened::Run(w, Vec::new()));
        };
        let fail = |e: WriteError| e.to_failure();
        if resume {
            if let Some((mut journal, text)) = Journal::resume(path).map_err(fail)? {
                let kept = match parse_shard(&text) {
                    // Killed before its header was whole: start over.
                    Err(_) => None,
                    Ok(p) if p.header != *header => {
                        return Err(refuse_resume(path, mismatch(path, &p.header, header)))
                    }
                    Ok(p) => Some(p),
                };
                let Some(p) = kept else {
                    journal.keep(0).map_err(fail)?;
                    let w = ShardWriter::new(Out::File(journal), 0);
                    w.append(&head);
                    return Ok(Opened::Run(w, Vec::new()));
                };
                if let Some((n, why)) = &p.bad_line {
                    super::output::warn(format!(
                        "resuming `{}`: dropped line {n} of the partial file and what follows \
                         ({why}); those points are computed again",
                        path.display()
                    ));
                }
                journal.keep(p.valid_bytes).map_err(fail)?;
                if p.end.is_some() {
                    // Killed between its last line and the rename.
                    journal.commit().map_err(fail)?;
                    return Ok(Opened::Complete);
                }
                let done = p.lines.len();
                return Ok(Opened::Run(
                    ShardWriter::new(Out::File(journal), done),
                    p.lines,
                ));
            }
            if let Ok(text) = std::fs::read_to_string(path) {
                match parse_shard(&text) {
                    Ok(p) if p.header == *header && p.end.is_some() => return Ok(Opened::Complete),
                    Ok(p) if p.header != *header => {
                        return Err(refuse_resume(path, mismatch(path, &p.header, header)))
                    }
                    _ => {}
                }
            }
        }
        let journal = Journal::create(path).map_err(fail)?;
        let w = ShardWriter::new(Out::File(journal), 0);
        w.append(&head);
        Ok(Opened::Run(w, Vec::new()))
    }

    fn append(&self, text: &str) {
        let mut out = self.out.lock().unwrap_or_else(|e| e.into_inner());
        let r = match out.as_mut() {
            Some(Out::File(j)) => j.append(text),
            Some(Out::Stdout) => {
                // Through the face: captured under `--message-format json`.
                super::output::write_out(format_args!("{text}"));
                Ok(())
            }
            None => Ok(()),
        };
        if let Err(e) = r {
            *out = None;
            let mut failed = self.failed.lock().unwrap_or_else(|e| e.into_inner());
            failed.get_or_insert(e);
        }
    }

    /// Writes one result line.
    fn append_result(&self, text: &str) {
        self.append(text);
        self.lines.fetch_add(1, Ordering::SeqCst);
        let n = self.new_lines.fetch_add(1, Ordering::SeqCst) + 1;
        if self.abort_after == Some(n) {
            eprintln!("{ABORT_HOOK}={n}: stopping as a killed run would");
            std::process::exit(137);
        }
    }

    /// Appends the `end` line and commits the file.
    pub(crate) fn finish(self) -> Result<(), Failure> {
        let lines = self.lines.load(Ordering::SeqCst);
        self.append(&line_text(&ShardLine::End { lines }));
        let failed = self.failed.lock().unwrap_or_else(|e| e.into_inner()).take();
        if let Some(e) = failed {
            return Err(e.to_failure());
        }
        let out = self.out.lock().unwrap_or_else(|e| e.into_inner()).take();
        match out {
            Some(Out::File(j)) => j.commit().map_err(|e| e.to_failure()),
            _ => Ok(()),
        }
    }

    /// A write that failed while the shard ran, if any.
    pub(crate) fn failure(&self) -> Option<Failure> {
        let failed = self.failed.lock().unwrap_or_else(|e| e.into_inner());
        failed.as_ref().map(WriteError::to_failure)
    }

    /// Where the unfinished lines are (for the message after Ctrl-C).
    pub(crate) fn partial_path(&self) -> Option<String> {
        let out = self.out.lock().unwrap_or_else(|e| e.into_inner());
        match out.as_ref() {
            Some(Out::File(j)) => Some(j.partial_path().display().to_string()),
            _ => None,
        }
    }
}

/// Why a partial file's header is not this run's.
fn mismatch(path: &Path, old: &ShardHeader, new: &ShardHeader) -> String {
    let what = if old.study_hash != new.study_hash {
        "the study files or options changed (study hash)"
    } else if old.build != new.build {
        "it was written by another lgnc build"
    } else if (old.k, old.n) != (new.k, new.n) {
        "it is another shard"
    } else if old.cpu != new.cpu {
        "it was computed on a machine with another SIMD path"
    } else {
        "its studies differ"
    };
    format!(
        "the partial file of `{}` belongs to another run: {what}",
        path.display()
    )
}

/// One line of JSON and its newline.
fn line_text(line: &ShardLine) -> String {
    // A shard line is plain data (strings, numbers, maps): it serialises.
    let mut s = serde_json::to_string(line).unwrap_or_default();
    s.push('\n');
    s
}

/// The lines of one study, written in the order of their positions as each
/// contiguous run of them completes.
pub(crate) struct OrderedLines<'w> {
    writer: &'w ShardWriter,
    /// The next position to write, and finished lines waiting for it.
    state: Mutex<(usize, BTreeMap<usize, String>)>,
}

impl<'w> OrderedLines<'w> {
    pub(crate) fn new(writer: &'w ShardWriter) -> OrderedLines<'w> {
        OrderedLines {
            writer,
            state: Mutex::new((0, BTreeMap::new())),
        }
    }

    /// The line at position `pos` (0-based among this study's new lines) is
    /// finished.
    pub(crate) fn put(&self, pos: usize, line: &ShardLine) {
        let text = line_text(line);
        let mut state = self.state.lock().unwrap_or_else(|e| e.into_inner());
        state.1.insert(pos, text);
        loop {
            let next = state.0;
            let Some(text) = state.1.remove(&next) else {
                break;
            };
            self.writer.append_result(&text);
            state.0 += 1;
        }
    }
}

/// The indices of `study`'s lines already in a resumed file.
pub(crate) fn done_indices(done: &[ShardLine], study: &str) -> BTreeSet<usize> {
    done.iter()
        .filter_map(|l| match l {
            ShardLine::Point {
                study: s, index, ..
            }
            | ShardLine::Start {
                study: s, index, ..
            } if s == study => Some(*index),
            _ => None,
        })
        .collect()
}
