//! `--shard K/N`, `lgnc merge`, `--resume` and `lgnc opt --from` over real
//! (short, rigid) simulations: for every split tested, the merged document
//! is the single run's, byte for byte; a killed shard resumed is the shard
//! an uninterrupted run writes; incomplete and inconsistent sets are refused.

mod common;

use std::path::{Path, PathBuf};

use common::{lgnc, Rng};

const FILE: &str = "tests/opt/rigid_studies.lgn";

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("lgnc-shards-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn path_str(p: &Path) -> String {
    p.display().to_string()
}

fn run_ok(args: &[&str]) -> String {
    let (code, out, err) = lgnc(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    out
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// The single run's JSON document of `study` (`cmd` = sweep or opt).
fn direct(dir: &Path, cmd: &str, study: &str) -> String {
    let out = dir.join(format!("{study}-direct.json"));
    run_ok(&[
        cmd,
        FILE,
        "--study",
        study,
        "--format",
        "json",
        "-j",
        "2",
        "-q",
        "-o",
        &path_str(&out),
    ]);
    read(&out)
}

/// Shard `k/n` of `study` into `dir`; its path.
fn shard(dir: &Path, cmd: &str, study: &str, k: usize, n: usize) -> PathBuf {
    let out = dir.join(format!("{study}-{k}-of-{n}.jsonl"));
    let s = format!("{k}/{n}");
    run_ok(&[
        cmd,
        FILE,
        "--study",
        study,
        "--shard",
        &s,
        "-j",
        "1",
        "-q",
        "-o",
        &path_str(&out),
    ]);
    out
}

fn merge(files: &[PathBuf], out: &Path) -> (i32, String) {
    let mut args = vec!["merge".to_string()];
    args.extend(files.iter().map(|f| path_str(f)));
    args.extend(["-o".to_string(), path_str(out)]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (code, _, err) = lgnc(&args);
    (code, err)
}

/// A seeded shuffle (Fisher–Yates).
fn shuffled<T>(mut v: Vec<T>, rng: &mut Rng) -> Vec<T> {
    for i in (1..v.len()).rev() {
        let j = ((rng.next() * (i + 1) as f64) as usize).min(i);
        v.swap(i, j);
    }
    v
}

/// The property: for every N (slices of different sizes, empty slices once
/// N exceeds the points, N = 64) and both study kinds that shard, the
/// shards given in a random order merge into the single run's bytes.
#[test]
fn every_split_merges_into_the_single_run_byte_for_byte() {
    let splits = [1, 2, 3, 4, 5, 7, 9, 10, 16, 64];
    let mut rng = Rng(2026);
    // op_grid: 9 grid points; op_multi5: 5 starts.
    for (cmd, study) in [("sweep", "op_grid"), ("opt", "op_multi5")] {
        let dir = scratch(study);
        let want = direct(&dir, cmd, study);
        for n in splits {
            let files: Vec<PathBuf> = (1..=n).map(|k| shard(&dir, cmd, study, k, n)).collect();
            let order = shuffled(files, &mut rng);
            let out = dir.join(format!("merged-{n}.json"));
            let (code, err) = merge(&order, &out);
            assert_eq!(code, 0, "{study} N={n}: {err}");
            assert!(
                read(&out) == want,
                "{study}: the merge of {n} shards differs from the single run"
            );
        }
    }
}

#[test]
fn incomplete_or_foreign_sets_are_refused() {
    let dir = scratch("refused");
    let parts: Vec<PathBuf> = (1..=3)
        .map(|k| shard(&dir, "sweep", "op_grid", k, 3))
        .collect();
    let out = dir.join("m.json");
    let (code, err) = merge(&parts[..2], &out);
    assert_eq!(code, 1);
    assert!(err.contains("shard 3/3 is missing"), "{err}");
    let (code, err) = merge(&[parts[0].clone(), parts[0].clone()], &out);
    assert_eq!(code, 1);
    assert!(err.contains("given twice"), "{err}");
    // A shard of another split: N differs.
    let other = shard(&dir, "sweep", "op_grid", 2, 2);
    let (code, err) = merge(&[parts[0].clone(), other], &out);
    assert_eq!(code, 1);
    assert!(err.contains("shard counts"), "{err}");
    // Another study file or options, another build: the header says so.
    for (field, what) in [("study_hash", "study hash"), ("build", "builds")] {
        let forged = dir.join(format!("forged-{field}.jsonl"));
        let text =
            read(&parts[2]).replacen(&format!("\"{field}\":\""), &format!("\"{field}\":\"x"), 1);
        std::fs::write(&forged, text).expect("write");
        let (code, err) = merge(&[parts[0].clone(), parts[1].clone(), forged], &out);
        assert_eq!(code, 1);
        assert!(err.contains(what), "{field}: {err}");
    }
    // A file that is not a shard, and a shard without its end line.
    let plain = dir.join("plain.json");
    std::fs::write(&plain, "{\"studies\": []}\n").expect("write");
    let (code, err) = merge(&[plain], &out);
    assert_eq!(code, 1);
    assert!(err.contains("not a shard header"), "{err}");
    let text = read(&parts[2]);
    let cut = dir.join("cut.jsonl");
    let body: Vec<&str> = text.lines().collect();
    std::fs::write(&cut, body[..body.len() - 1].join("\n") + "\n").expect("write");
    let (code, err) = merge(&[parts[0].clone(), parts[1].clone(), cut], &out);
    assert_eq!(code, 1);
    assert!(
        err.contains("interrupted") && err.contains("--resume"),
        "{err}"
    );
    assert!(!out.exists(), "a refused merge writes nothing");
}

/// Runs shard `k/n` of `study` until the test hook stops it after `after`
/// lines, as a kill would; the partial file is left.
fn killed(dir: &Path, cmd: &str, study: &str, k: usize, n: usize, after: usize) -> PathBuf {
    let out = dir.join(format!("{study}-{k}-of-{n}.jsonl"));
    let s = format!("{k}/{n}");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_lgnc"))
        .args([cmd, FILE, "--study", study, "--shard", &s, "-j", "2", "-q"])
        .args(["-o", &path_str(&out)])
        .env("LGNC_TEST_ABORT_AFTER", after.to_string())
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("lgnc runs");
    assert_eq!(
        status.status.code(),
        Some(137),
        "{study}: the hook stops the run"
    );
    assert!(!out.exists(), "a killed shard leaves no output file");
    out
}

fn partial_of(out: &Path) -> PathBuf {
    let name = out.file_name().expect("name").to_string_lossy();
    out.with_file_name(format!(".{name}.lgnc-partial"))
}

fn resume(cmd: &str, study: &str, k: usize, n: usize, out: &Path) -> (i32, String) {
    let s = format!("{k}/{n}");
    let (code, _, err) = lgnc(&[
        cmd,
        FILE,
        "--study",
        study,
        "--shard",
        &s,
        "--resume",
        "-q",
        "-o",
        &path_str(out),
    ]);
    (code, err)
}

#[test]
fn a_killed_shard_resumes_to_the_uninterrupted_file() {
    for (cmd, study) in [("sweep", "op_grid"), ("opt", "op_multi5")] {
        let clean = scratch(&format!("clean-{study}"));
        let want = read(&shard(&clean, cmd, study, 1, 1));
        let dir = scratch(&format!("killed-{study}"));
        let out = killed(&dir, cmd, study, 1, 1, 2);
        let partial = partial_of(&out);
        assert_eq!(read(&partial).lines().count(), 3, "header and two lines");
        let (code, err) = resume(cmd, study, 1, 1, &out);
        assert_eq!(code, 0, "{err}");
        assert!(read(&out) == want, "{study}: resumed shard differs");
        assert!(!partial.exists());
        // Resuming a complete shard does nothing.
        let (code, err) = resume(cmd, study, 1, 1, &out);
        assert_eq!(code, 0, "{err}");
        assert!(err.contains("already complete"), "{err}");

        // A last line cut mid-way (the kill came during a write) is dropped
        // and its point computed again.
        std::fs::remove_file(&out).expect("remove");
        let out = killed(&dir, cmd, study, 1, 1, 3);
        let partial = partial_of(&out);
        let text = read(&partial);
        std::fs::write(&partial, &text[..text.len() - 40]).expect("cut");
        let (code, err) = resume(cmd, study, 1, 1, &out);
        assert_eq!(code, 0, "{err}");
        assert!(err.contains("dropped line 4"), "{err}");
        assert!(
            read(&out) == want,
            "{study}: resumed after a cut line differs"
        );
    }
}

#[test]
fn a_partial_file_of_another_run_is_not_resumed() {
    let dir = scratch("foreign-partial");
    let out = killed(&dir, "sweep", "op_grid", 1, 2, 1);
    let (code, err) = resume("sweep", "op_grid", 2, 2, &out);
    assert_eq!(code, 1);
    assert!(
        err.contains("E0772") && err.contains("another shard"),
        "{err}"
    );
    assert!(
        partial_of(&out).exists(),
        "a refused resume keeps the partial file"
    );
    // Without --resume the shard starts over.
    let s = "1/2";
    run_ok(&[
        "sweep",
        FILE,
        "--study",
        "op_grid",
        "--shard",
        s,
        "-q",
        "-o",
        &path_str(&out),
    ]);
    assert!(!partial_of(&out).exists());
    let (code, _, err) = lgnc(&[
        "sweep", FILE, "--study", "op_grid", "--shard", s, "--resume",
    ]);
    assert_eq!(code, 2, "--resume needs -o: {err}");
}

#[test]
fn a_sharded_grid_refined_with_from_is_the_single_run() {
    let dir = scratch("from");
    let want = direct(&dir, "opt", "op_refine");
    let parts: Vec<PathBuf> = (1..=4)
        .map(|k| shard(&dir, "sweep", "op_refine", k, 4))
        .collect();
    let merged = dir.join("grid.json");
    let (code, err) = merge(&parts, &merged);
    assert_eq!(code, 0, "{err}");
    let out = dir.join("refined.json");
    run_ok(&[
        "opt",
        FILE,
        "--study",
        "op_refine",
        "--from",
        &path_str(&merged),
        "--format",
        "json",
        "-q",
        "-o",
        &path_str(&out),
    ]);
    assert!(
        read(&out) == want,
        "the refinement after a sharded grid differs"
    );

    // A grid that is not the study's is refused.
    let other = dir.join("other.json");
    let text = read(&merged).replacen("8000.0", "8000.5", 1);
    std::fs::write(&other, text).expect("write");
    let (code, _, err) = lgnc(&[
        "opt",
        FILE,
        "--study",
        "op_refine",
        "--from",
        &path_str(&other),
        "-q",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("E0773") && err.contains("point 0"), "{err}");
    // A single search cannot be sharded; the message says what to do.
    let (code, _, err) = lgnc(&["opt", FILE, "--study", "op_refine", "--shard", "1/2", "-q"]);
    assert_eq!(code, 2);
    assert!(err.contains("--from"), "{err}");
}

#[test]
fn cluster_slurm_writes_an_array_that_fixes_n_and_resumes() {
    let dir = scratch("cluster");
    let d = path_str(&dir.join("jobs"));
    run_ok(&[
        "cluster",
        "slurm",
        FILE,
        "--study",
        "op_refine",
        "--tasks",
        "5",
        "--cpus-per-task",
        "2",
        "--dir",
        &d,
    ]);
    let array = read(&dir.join("jobs/array.sbatch"));
    for want in [
        "#SBATCH --array=1-5",
        "#SBATCH --cpus-per-task=2",
        "N=5\n",
        "--resume",
        " sweep ",
    ] {
        assert!(
            array.contains(want),
            "array.sbatch lacks `{want}`:\n{array}"
        );
    }
    assert!(
        !array.contains("N=$SLURM_ARRAY_TASK_COUNT") && !array.contains("N=${SLURM_ARRAY"),
        "N must not come from Slurm (1 on a rerun of one index)"
    );
    let merge = read(&dir.join("jobs/merge.sbatch"));
    assert!(
        merge.contains(" merge ") && merge.contains("--from"),
        "{merge}"
    );
    let submit = read(&dir.join("jobs/submit.sh"));
    assert!(submit.contains("--dependency=afterok:"), "{submit}");
    // A single search cannot be sliced.
    let (code, _, err) = lgnc(&[
        "cluster", "slurm", FILE, "--study", "op_c0", "--tasks", "2", "--dir", &d,
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("single search"), "{err}");
}
