//! `lgnc cluster slurm FILE --study NAME --tasks N`: the Slurm job array
//! that runs a study's shards, and the dependent job that merges them (and,
//! for a `grid(LOCAL)` study, runs the refinement after the merged grid).
//!
//! Input: a checked study. Output: `array.sbatch`, `merge.sbatch` and
//! `submit.sh` in one directory, written all or nothing. Invariant: the
//! scripts name the binary, the file and the directory by absolute paths,
//! fix N in the script (a rerun of one index sees `SLURM_ARRAY_TASK_COUNT`
//! = 1), and run every shard with `--resume`, so a requeued or rerun task
//! continues from the lines its killed run wrote.

use std::path::{Path, PathBuf};

use super::{CompileArgs, Face, EXIT_INPUT, EXIT_OK, EXIT_USAGE};
use crate::compile_paths;
use crate::driver::errors;
use crate::model::{Method, StudyDef};
use crate::render::write::write_into_dir;

/// Arguments of `lgnc cluster`.
#[derive(Debug, clap::Args)]
pub struct ClusterArgs {
    #[command(subcommand)]
    pub scheduler: Scheduler,
}

/// The schedulers `lgnc cluster` writes jobs for.
#[derive(Debug, clap::Subcommand)]
pub enum Scheduler {
    /// A Slurm job array of `--shard K/N` runs and a dependent merge job.
    Slurm(SlurmArgs),
}

/// Arguments of `lgnc cluster slurm`.
#[derive(Debug, clap::Args)]
pub struct SlurmArgs {
    /// The file defining the study.
    pub file: PathBuf,
    /// The study to run: a sweep, a grid refinement or a multi-start.
    #[arg(long, value_name = "NAME")]
    pub study: String,
    /// Array tasks (shards), N.
    #[arg(long, value_name = "N")]
    pub tasks: usize,
    /// CPUs per task (each task simulates this many points at a time).
    #[arg(long, value_name = "C", default_value_t = 1)]
    pub cpus_per_task: usize,
    /// Wall-time limit per task (Slurm's `--time`).
    #[arg(long, value_name = "TIME", default_value = "01:00:00")]
    pub time: String,
    /// The partition to submit to (default: the cluster's default).
    #[arg(long, value_name = "NAME")]
    pub partition: Option<String>,
    /// Where the scripts, shards, logs and merged result go [default: slurm-STUDY].
    #[arg(long, value_name = "DIR")]
    pub dir: Option<PathBuf>,
    #[command(flatten)]
    pub compile: CompileArgs,
}

/// Runs `lgnc cluster`.
pub fn run(args: ClusterArgs) -> u8 {
    match args.scheduler {
        Scheduler::Slurm(a) => run_slurm(a),
    }
}

fn run_slurm(args: SlurmArgs) -> u8 {
    let mut face = Face::new(&args.compile, false);
    let code = match slurm(&args, &mut face) {
        Ok(code) | Err(code) => code,
    };
    face.finish(code)
}

/// What the array runs for a study.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Plan {
    /// `lgnc sweep --shard`, merged.
    Sweep,
    /// `lgnc sweep --shard`, merged, then `lgnc opt --from`.
    SweepThenRefine,
    /// `lgnc opt --shard` of a multi-start, merged.
    Starts,
}

fn plan_of(study: &StudyDef) -> Option<Plan> {
    let grid = super::study::is_grid(study);
    match &study.method {
        Method::MultiStart { .. } => Some(Plan::Starts),
        Method::GridRefine(_) if grid => Some(Plan::SweepThenRefine),
        _ if grid => Some(Plan::Sweep),
        _ => None,
    }
}

fn slurm(args: &SlurmArgs, face: &mut Face) -> Result<u8, u8> {
    let raise = super::output::raise;
    let fail = |code: u8, m: String| super::output::fail(code, m);
    errors::require_file(&args.file).map_err(raise)?;
    if args.tasks == 0 || args.cpus_per_task == 0 {
        return Err(fail(
            EXIT_USAGE,
            "--tasks and --cpus-per-task must be at least 1".into(),
        ));
    }
    let compilation = compile_paths(std::slice::from_ref(&args.file));
    face.report(&compilation.diagnostics, &compilation.sources);
    if compilation.has_errors() {
        return Err(EXIT_INPUT);
    }
    let model = &compilation.model;
    let id =
        crate::driver::find_item(model, &args.study, crate::driver::Want::STUDY).map_err(raise)?;
    let Some(study) = model.id::<StudyDef>(id).map(|i| model.get(i)) else {
        return Err(fail(EXIT_USAGE, format!("`{}` is not a study", args.study)));
    };
    let Some(plan) = plan_of(study) else {
        return Err(fail(
            EXIT_USAGE,
            format!(
                "`{}` is a single search and cannot be sliced; run it with `lgnc opt -j N` on one node",
                args.study
            ),
        ));
    };
    let absolute = |p: &Path| -> Result<PathBuf, u8> {
        std::path::absolute(p).map_err(|e| raise(errors::unreadable(p, e)))
    };
    let dir = args
        .dir
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("slurm-{}", args.study)));
    let paths = Paths {
        exe: std::env::current_exe()
            .and_then(|p| p.canonicalize())
            .map_err(|e| raise(errors::unreadable(Path::new("lgnc"), e)))?,
        file: absolute(&args.file)?,
        dir: absolute(&dir)?,
        workdir: absolute(Path::new("."))?,
    };
    // `#SBATCH` lines are not shell words: their paths cannot be quoted.
    for d in [&paths.dir, &paths.workdir] {
        if d.display().to_string().contains(char::is_whitespace) {
            return Err(fail(
                EXIT_USAGE,
                format!("`{}` has a space, which an `#SBATCH` line cannot hold; choose another --dir or working directory", d.display()),
            ));
        }
    }
    let files = vec![
        ("array.sbatch".to_string(), array_script(args, plan, &paths)),
        ("merge.sbatch".to_string(), merge_script(args, plan, &paths)),
        ("submit.sh".to_string(), submit_script(&paths)),
    ];
    write_into_dir(&paths.dir, &files).map_err(|e| raise(e.to_failure()))?;
    outln!(
        "wrote {}/{{array.sbatch,merge.sbatch,submit.sh}}: {} tasks of `{}`; submit with `bash {}/submit.sh`",
        dir.display(),
        args.tasks,
        args.study,
        dir.display()
    );
    Ok(EXIT_OK)
}

/// Absolute paths the scripts name.
struct Paths {
    exe: PathBuf,
    file: PathBuf,
    dir: PathBuf,
    /// Where the study file's relative imports and data are read from.
    workdir: PathBuf,
}

/// A word for the shell, in single quotes.
fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

fn q(p: &Path) -> String {
    quote(&p.display().to_string())
}

fn shard_glob(args: &SlurmArgs, p: &Paths) -> String {
    format!(
        "{}/shards/{}-*-of-{}.jsonl",
        q(&p.dir),
        quote(&args.study),
        args.tasks
    )
}

fn array_script(args: &SlurmArgs, plan: Plan, p: &Paths) -> String {
    let command = match plan {
        Plan::Starts => "opt",
        Plan::Sweep | Plan::SweepThenRefine => "sweep",
    };
    let n = args.tasks;
    let partition = args
        .partition
        .as_ref()
        .map(|name| format!("#SBATCH --partition={name}\n"))
        .unwrap_or_default();
    format!(
        "#!/bin/bash\n\
         # Shards of study `{study}`, written by `lgnc cluster slurm` ({build}).\n\
         # Task K runs shard K/{n}; a task that is killed or requeued continues from\n\
         # its partial file (--resume). Rerun one task with `sbatch --array=K array.sbatch`.\n\
         #SBATCH --job-name=lgnc-{study}\n\
         #SBATCH --array=1-{n}\n\
         #SBATCH --cpus-per-task={cpus}\n\
         #SBATCH --time={time}\n\
         {partition}\
         #SBATCH --requeue\n\
         #SBATCH --chdir={workdir}\n\
         #SBATCH --output={raw_dir}/logs/%x-%a.out\n\
         set -euo pipefail\n\
         # N is fixed here: a rerun of one index sees SLURM_ARRAY_TASK_COUNT=1.\n\
         N={n}\n\
         K=$SLURM_ARRAY_TASK_ID\n\
         exec {exe} {command} {file} --study {qstudy} \\\n    \
         --shard \"$K/$N\" -j \"${{SLURM_CPUS_PER_TASK:-1}}\" --quiet --resume \\\n    \
         -o {dir}/shards/{qstudy}-\"$K\"-of-\"$N\".jsonl\n",
        study = args.study,
        qstudy = quote(&args.study),
        build = crate::driver::provenance::build_id(),
        cpus = args.cpus_per_task,
        time = args.time,
        workdir = p.workdir.display(),
        dir = q(&p.dir),
        raw_dir = p.dir.display(),
        exe = q(&p.exe),
        file = q(&p.file),
    )
}

fn merge_script(args: &SlurmArgs, plan: Plan, p: &Paths) -> String {
    let study = quote(&args.study);
    let result = format!("{}/{study}.json", q(&p.dir));
    let run = match plan {
        Plan::Sweep | Plan::Starts => {
            format!("{} merge {} -o {result}\n", q(&p.exe), shard_glob(args, p))
        }
        Plan::SweepThenRefine => {
            let grid = format!("{}/{study}-grid.json", q(&p.dir));
            format!(
                "{exe} merge {glob} -o {grid}\n\
                 # The local refinement from the merged grid's best point.\n\
                 {exe} opt {file} --study {study} --from {grid} --format json --quiet \\\n    \
                 -j \"${{SLURM_CPUS_PER_TASK:-1}}\" -o {result}\n",
                exe = q(&p.exe),
                glob = shard_glob(args, p),
                file = q(&p.file),
            )
        }
    };
    format!(
        "#!/bin/bash\n\
         # Merges the shards of study `{name}` (run after array.sbatch, afterok).\n\
         #SBATCH --job-name=lgnc-{name}-merge\n\
         #SBATCH --cpus-per-task={cpus}\n\
         #SBATCH --time={time}\n\
         #SBATCH --chdir={workdir}\n\
         #SBATCH --output={dir}/logs/%x.out\n\
         set -euo pipefail\n\
         {run}",
        name = args.study,
        cpus = args.cpus_per_task,
        time = args.time,
        workdir = p.workdir.display(),
        dir = p.dir.display(),
    )
}

fn submit_script(p: &Paths) -> String {
    format!(
        "#!/bin/bash\n\
         # Submits the array and the merge job that waits for all of it (afterok):\n\
         # a failed task leaves the merge pending (DependencyNeverSatisfied);\n\
         # rerun that task, then `sbatch merge.sbatch`.\n\
         set -euo pipefail\n\
         cd {dir}\n\
         mkdir -p logs shards\n\
         array=$(sbatch --parsable array.sbatch)\n\
         merge=$(sbatch --parsable --dependency=afterok:\"${{array%%;*}}\" merge.sbatch)\n\
         echo \"array $array, merge $merge\"\n",
        dir = q(&p.dir),
    )
}
