//! A real scheduler: a single-node Slurm cluster (`tests/slurm/cluster.sh`)
//! runs the job arrays `lgnc cluster slurm` writes — a sweep, a multi-start
//! and a grid refinement, three shards each — and their dependent merge
//! jobs; each merged result must equal the direct run byte for byte. Then
//! one array task is killed on purpose (the `LGNC_TEST_ABORT_AFTER` hook),
//! the dependent merge is seen never to run, the task is rerun (it resumes
//! from its partial file) and the merge run again.
//!
//! Needs root and Debian's `slurmctld slurmd munge slurm-client` (`.ci/run`
//! installs them); skipped loudly without them, a failure under
//! `LGNC_REQUIRE_ORACLES`.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use common::lgnc;

const FILE: &str = "tests/opt/rigid_studies.lgn";

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// Stops the cluster however the test ends.
struct Cluster {
    state: PathBuf,
    conf: String,
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let _ = Command::new("bash")
            .arg(root().join("tests/slurm/cluster.sh"))
            .arg("stop")
            .arg(&self.state)
            .status();
        let _ = std::fs::remove_dir_all(&self.state);
    }
}

impl Cluster {
    /// Runs a shell command with the cluster's client environment; its stdout.
    fn sh(&self, script: &str, env: &[(&str, &str)]) -> String {
        let out = Command::new("bash")
            .arg("-c")
            .arg(script)
            .env("SLURM_CONF", &self.conf)
            .env("PATH", path_with_sbin())
            .envs(env.iter().copied())
            .current_dir(root())
            .output()
            .expect("bash runs");
        assert!(
            out.status.success(),
            "`{script}` failed: {}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stdout).trim().to_string()
    }

    fn harness(&self, args: &str) -> String {
        self.sh(&format!("bash tests/slurm/cluster.sh {args}"), &[])
    }

    fn wait(&self, jobs: &[&str]) {
        let ids: Vec<&str> = jobs
            .iter()
            .map(|j| j.split(';').next().unwrap_or(j))
            .collect();
        self.harness(&format!(
            "wait {} 240 {}",
            self.state.display(),
            ids.join(" ")
        ));
    }

    /// `ID STATE REASON EXITCODE` lines of a job or its array tasks.
    fn state(&self, job: &str) -> String {
        self.harness(&format!("state {} {job}", self.state.display()))
    }
}

fn path_with_sbin() -> String {
    format!(
        "{}:/usr/sbin:/sbin",
        std::env::var("PATH").unwrap_or_default()
    )
}

/// Whether the Slurm daemons and clients are installed and we are root.
fn available() -> Result<(), String> {
    for tool in ["sbatch", "slurmctld", "slurmd", "munged", "scontrol"] {
        let found = Command::new("bash")
            .args(["-c", &format!("command -v {tool}")])
            .env("PATH", path_with_sbin())
            .output()
            .is_ok_and(|o| o.status.success());
        if !found {
            return Err(format!("`{tool}` is not installed"));
        }
    }
    let uid = Command::new("id")
        .arg("-u")
        .output()
        .map_err(|e| e.to_string())?;
    if String::from_utf8_lossy(&uid.stdout).trim() != "0" {
        return Err("slurmd must run as root".into());
    }
    Ok(())
}

fn direct(dir: &Path, cmd: &str, study: &str) -> String {
    let out = dir.join(format!("{study}-direct.json"));
    let o = out.display().to_string();
    let (code, _, err) = lgnc(&[
        cmd, FILE, "--study", study, "--format", "json", "-q", "-o", &o,
    ]);
    assert_eq!(code, 0, "{err}");
    read(&out)
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn job_arrays_on_a_real_slurm_merge_into_the_single_run() {
    if let Err(why) = available() {
        eprintln!("SKIPPED: the Slurm test: {why}");
        assert!(
            std::env::var_os("LGNC_REQUIRE_ORACLES").is_none(),
            "the Slurm test is required when LGNC_REQUIRE_ORACLES is set ({why})"
        );
        return;
    }
    let t0 = std::time::Instant::now();
    // Short: munge's socket path must stay under 108 bytes.
    let state = PathBuf::from(format!("/tmp/lgnc-slurm-{}", std::process::id()));
    let work = std::env::temp_dir().join(format!("lgnc-slurm-work-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&work);
    std::fs::create_dir_all(&work).expect("work dir");
    let cluster = Cluster {
        conf: state.join("slurm.conf").display().to_string(),
        state,
    };
    cluster.harness(&format!("start {}", cluster.state.display()));
    let env = cluster.harness(&format!("env {}", cluster.state.display()));
    assert!(env.contains(&cluster.conf), "{env}");

    // Three studies, three shards each, submitted together.
    let studies = [
        ("sweep", "op_grid"),
        ("opt", "op_multi5"),
        ("opt", "op_refine"),
    ];
    let mut jobs = Vec::new();
    for (cmd, study) in studies {
        let want = direct(&work, cmd, study);
        let dir = work.join(study);
        let d = dir.display().to_string();
        let (code, _, err) = lgnc(&[
            "cluster", "slurm", FILE, "--study", study, "--tasks", "3", "--time", "00:10:00",
            "--dir", &d,
        ]);
        assert_eq!(code, 0, "{err}");
        let submitted = cluster.sh(&format!("bash {d}/submit.sh"), &[]);
        let ids: Vec<String> = submitted
            .trim_start_matches("array ")
            .split(", merge ")
            .map(str::to_string)
            .collect();
        assert_eq!(ids.len(), 2, "{submitted}");
        jobs.push((study, dir, want, ids));
    }
    for (study, dir, want, ids) in &jobs {
        cluster.wait(&[&ids[0], &ids[1]]);
        let merged = dir.join(format!("{study}.json"));
        assert!(
            merged.exists() && read(&merged) == *want,
            "{study}: the merged result of the Slurm array differs from the direct run\n{}",
            cluster.state(&ids[1])
        );
    }
    eprintln!(
        "slurm: three arrays merged in {:.1} s",
        t0.elapsed().as_secs_f64()
    );

    // Kill task 2 of the sweep's array after one line, with a merge waiting on it.
    let (study, dir, want, _) = &jobs[0];
    let d = dir.display().to_string();
    let shard2 = dir.join(format!("shards/{study}-2-of-3.jsonl"));
    let clean2 = read(&shard2);
    std::fs::remove_file(&shard2).expect("remove shard 2");
    std::fs::remove_file(dir.join(format!("{study}.json"))).expect("remove result");
    let killed = cluster.sh(
        &format!("cd {d} && sbatch --parsable --array=2 array.sbatch"),
        &[("LGNC_TEST_ABORT_AFTER", "1")],
    );
    let merge = cluster.sh(
        &format!("cd {d} && sbatch --parsable --dependency=afterok:{killed} merge.sbatch"),
        &[],
    );
    cluster.wait(&[&killed, &merge]);
    let s = cluster.state(&killed);
    assert!(s.contains("FAILED"), "the killed task: {s}");
    let m = cluster.state(&merge);
    assert!(
        m.contains("DependencyNeverSatisfied"),
        "the merge must not run: {m}"
    );
    cluster.sh(&format!("scancel {merge}"), &[]);
    let partial = dir.join(format!("shards/.{study}-2-of-3.jsonl.lgnc-partial"));
    assert_eq!(read(&partial).lines().count(), 2, "header and one line");
    assert!(!shard2.exists(), "a killed task leaves no shard file");

    // Rerun that index: it resumes; then merge again.
    let rerun = cluster.sh(
        &format!("cd {d} && sbatch --parsable --array=2 array.sbatch"),
        &[],
    );
    cluster.wait(&[&rerun]);
    assert!(
        cluster.state(&rerun).contains("COMPLETED"),
        "{}",
        cluster.state(&rerun)
    );
    assert!(
        read(&shard2) == clean2,
        "the resumed shard differs from the first run's"
    );
    let merge = cluster.sh(&format!("cd {d} && sbatch --parsable merge.sbatch"), &[]);
    cluster.wait(&[&merge]);
    let merged = dir.join(format!("{study}.json"));
    assert!(
        read(&merged) == *want,
        "after the rerun the merged result differs from the direct run"
    );
    eprintln!("slurm: done in {:.1} s", t0.elapsed().as_secs_f64());
    let _ = std::fs::remove_dir_all(&work);
}
