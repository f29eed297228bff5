//! `lgnc opt` and `lgnc sweep`: run a file's studies — optimisations or grids
//! — in parallel over design points, with progress on stderr, results as a
//! table or JSON, `--shard K/N` slices as JSON lines for `lgnc merge`, and
//! Ctrl-C keeping the best result so far.

use std::collections::BTreeSet;
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

use indicatif::{ProgressBar, ProgressStyle};

use super::shard::{self, Opened, OrderedLines, ShardWriter};
use super::{CompileArgs, Face, OutputFormat, EXIT_INPUT, EXIT_NUMERIC, EXIT_OK, EXIT_USAGE};
use crate::compile_paths;
use crate::model::{Method, Model, StudyDef, StudyId};
use crate::optimise::{
    aggregate_starts, full_factorial, latin_hypercube, multi_start_with, on_bounds, run_study_from,
    Evaluator, OptReport, PointReport, RunReport, Shard, ShardHeader, ShardLine, ShardStudy,
    ShardUnit, StudyObjective, StudyProblem, SweepReport, SHARD_FORMAT,
};
use crate::render::write_file;

/// Exit code after Ctrl-C (128 + SIGINT), once the partial result is written.
pub const EXIT_INTERRUPTED: u8 = 130;

/// Arguments of `lgnc opt` and `lgnc sweep`.
#[derive(Debug, clap::Args)]
pub struct StudyArgs {
    /// The file defining the studies.
    pub file: PathBuf,
    /// Run only these studies (repeatable); default: every fitting study of the file.
    #[arg(long = "study", value_name = "NAME")]
    pub studies: Vec<String>,
    /// Parallel simulations [default: the number of cores].
    #[arg(short = 'j', long = "jobs", value_name = "N")]
    pub jobs: Option<usize>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = OutputFormat::Text)]
    pub format: OutputFormat,
    /// Write the result here (JSON, or JSON lines with --shard) instead of stdout.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Run the K-th of N deterministic slices (grid points, or multi-start
    /// starts) and write JSON lines for `lgnc merge`.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<Shard>,
    /// With --shard and -o: continue a killed shard from the lines its
    /// partial file holds.
    #[arg(long, requires = "shard")]
    pub resume: bool,
    /// `lgnc opt`, grid studies: take the grid's results from this merged
    /// sweep (`lgnc merge` of `lgnc sweep --shard` runs) and run only the
    /// local refinement.
    #[arg(long, value_name = "MERGED.json", conflicts_with = "shard")]
    pub from: Option<PathBuf>,
    /// No progress bars.
    #[arg(short, long)]
    pub quiet: bool,
    /// Sweeps: write every point as CSV here.
    #[arg(long, value_name = "FILE.csv")]
    pub csv: Option<PathBuf>,
    /// Two-variable sweeps: write the four contour panels (Figure 5.1) here.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Write a self-contained HTML report (index.html: the tables, and the
    /// contour panels of two-variable sweeps inline) into this directory.
    #[arg(long, value_name = "DIR", conflicts_with = "shard")]
    pub html: Option<PathBuf>,
    #[command(flatten)]
    pub compile: CompileArgs,
}

/// Which command runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Opt,
    Sweep,
}

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Whether Ctrl-C was pressed during this run.
pub(crate) fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

fn fail(code: u8, msg: impl std::fmt::Display) -> u8 {
    super::output::fail(code, msg)
}

/// Runs `lgnc opt` or `lgnc sweep`.
pub fn run(args: StudyArgs, mode: Mode) -> u8 {
    let mut face = Face::new(
        &args.compile,
        args.format == OutputFormat::Json && args.shard.is_none(),
    );
    let code = match execute(&args, mode, &mut face) {
        Ok(code) | Err(code) => code,
    };
    face.finish(code)
}

fn execute(args: &StudyArgs, mode: Mode, face: &mut Face) -> Result<u8, u8> {
    crate::driver::errors::require_file(&args.file).map_err(super::output::raise)?;
    if mode == Mode::Opt && args.csv.is_some() {
        return Err(fail(EXIT_USAGE, "--csv belongs to `lgnc sweep`"));
    }
    if mode == Mode::Sweep && args.from.is_some() {
        return Err(fail(
            EXIT_USAGE,
            "--from belongs to `lgnc opt`: it runs a grid study's refinement after a sharded sweep",
        ));
    }
    if args.shard.is_some() && (args.csv.is_some() || args.plot.is_some()) {
        return Err(fail(
            EXIT_USAGE,
            "a shard has part of the points: plot or tabulate after `lgnc merge`",
        ));
    }
    let compilation = compile_paths(std::slice::from_ref(&args.file));
    face.report(&compilation.diagnostics, &compilation.sources);
    if compilation.has_errors() {
        return Err(EXIT_INPUT);
    }
    let model = &compilation.model;
    let studies = select(model, &args.studies, mode)?;
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    if jobs == 0 {
        return Err(fail(EXIT_USAGE, "-j must be at least 1"));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .build()
        .map_err(|e| fail(EXIT_USAGE, format!("cannot start {jobs} threads: {e}")))?;
    // A second Ctrl-C (or a failure to install the handler) falls back to the default.
    let _ = ctrlc::set_handler(|| {
        if INTERRUPTED.swap(true, Ordering::SeqCst) {
            std::process::exit(EXIT_INTERRUPTED as i32);
        }
        eprintln!("\ninterrupted: finishing the running simulations and writing the best so far");
    });
    let calibrations = studies
        .iter()
        .any(|(_, _, s)| matches!(s.method, Method::LeastSquares(_)));
    if mode == Mode::Opt && args.plot.is_some() && !calibrations {
        return Err(fail(
            EXIT_USAGE,
            "--plot belongs to `lgnc sweep`, and to `lgnc opt` of a calibration",
        ));
    }
    if calibrations {
        return calibrate(args, mode, model, &studies, &pool);
    }
    let show = !args.quiet && std::io::stderr().is_terminal();
    if let Some(shard) = args.shard {
        let run = ShardRun {
            args,
            mode,
            shard,
            show,
            pool: &pool,
        };
        return run.execute(&compilation, &studies);
    }
    let grids = match &args.from {
        Some(path) => super::study_from::read_grids(path)?,
        None => Vec::new(),
    };

    let mut opts = Vec::new();
    let mut sweeps = Vec::new();
    let mut bases = crate::optimise::BasisCache::default();
    for (id, name, study) in &studies {
        let problem = StudyProblem::new(study);
        let sim =
            crate::optimise::simulator(model, *id, &mut bases).map_err(|m| fail(EXIT_INPUT, m))?;
        let bar = progress(show, name);
        let tick = || bar.inc(1);
        let objective = StudyObjective::new(&problem, sim.as_ref(), &INTERRUPTED, &tick);
        let from = match &args.from {
            Some(path) => Some(super::study_from::grid_of(
                path, &grids, name, study, &problem, &objective,
            )?),
            None => None,
        };
        pool.install(|| match mode {
            Mode::Sweep => sweeps.push(sweep(name, study, &problem, &objective, &bar)),
            Mode::Opt => match &study.method {
                Method::MultiStart { .. } => {
                    opts.push(starts(name, study, &problem, &objective, &bar));
                }
                _ => opts.push(single(name, study, &problem, &objective, from)),
            },
        });
        bar.finish_and_clear();
    }
    let interrupted = INTERRUPTED.load(Ordering::SeqCst);
    for r in &mut opts {
        r.interrupted = interrupted;
    }
    for r in &mut sweeps {
        r.interrupted = interrupted;
    }
    write_outputs(args, &studies, &opts, &sweeps)?;
    let all_failed = opts.iter().any(|r| r.best.is_none())
        || sweeps
            .iter()
            .any(|s| s.points.iter().all(|p| p.cost.is_none()));
    Ok(if interrupted {
        EXIT_INTERRUPTED
    } else if all_failed {
        fail(
            EXIT_NUMERIC,
            "a study found no feasible point (see the reasons in its history)",
        )
    } else {
        EXIT_OK
    })
}

/// `lgnc opt` of calibration studies: each fitted, reported, and with
/// `--plot`, its measured and fitted records drawn.
fn calibrate(
    args: &StudyArgs,
    mode: Mode,
    model: &crate::model::Model,
    studies: &Selected<'_>,
    pool: &rayon::ThreadPool,
) -> Result<u8, u8> {
    if mode == Mode::Sweep || args.shard.is_some() || args.from.is_some() {
        return Err(fail(
            EXIT_USAGE,
            "a calibration runs with `lgnc opt` alone: no sweep, shard or --from",
        ));
    }
    if let Some((_, name, _)) = studies
        .iter()
        .find(|(_, _, s)| !matches!(s.method, Method::LeastSquares(_)))
    {
        return Err(fail(
            EXIT_USAGE,
            format!("`{name}` is not a calibration: select the calibrations with --study"),
        ));
    }
    let mut runs = Vec::new();
    for (_, name, study) in studies {
        let c = pool
            .install(|| crate::optimise::calibrate(model, study))
            .map_err(|m| fail(EXIT_NUMERIC, format!("study `{name}`: {m}")))?;
        runs.push((name.clone(), c));
    }
    if let (Some(svg), Some((_, c))) = (&args.plot, runs.first()) {
        let text = super::calibrate::overlay_svg(c).map_err(|m| fail(EXIT_NUMERIC, m))?;
        write_file(svg, &text).map_err(|e| super::output::raise(e.to_failure()))?;
    }
    let text = match args.format {
        OutputFormat::Json => super::calibrate::json(&runs),
        OutputFormat::Text => runs
            .iter()
            .zip(studies)
            .map(|((n, c), (_, _, s))| super::calibrate::text(n, s, c))
            .collect::<Vec<_>>()
            .join("\n"),
    };
    match &args.output {
        Some(p) => write_file(p, &text).map_err(|e| super::output::raise(e.to_failure()))?,
        None => out!("{text}"),
    }
    Ok(EXIT_OK)
}

/// One `--shard K/N` run: the header, the lines streamed into the shard's
/// file (resumed from a partial one with `--resume`), the `end` line.
struct ShardRun<'a> {
    args: &'a StudyArgs,
    mode: Mode,
    shard: Shard,
    show: bool,
    pool: &'a rayon::ThreadPool,
}

impl ShardRun<'_> {
    fn execute(&self, compilation: &crate::Compilation, studies: &Selected<'_>) -> Result<u8, u8> {
        if self.mode == Mode::Opt {
            if let Some((_, name, _)) = studies
                .iter()
                .find(|(_, _, s)| !matches!(s.method, Method::MultiStart { .. }))
            {
                return Err(fail(
                    EXIT_USAGE,
                    format!(
                        "`{name}` is a single search and cannot be sliced: shard multi-start \
                         studies (select them with --study), shard a grid study's grid with \
                         `lgnc sweep --shard` and refine the merged grid with `lgnc opt --from`"
                    ),
                ));
            }
        }
        let header = self.header(compilation, studies);
        let (writer, done) =
            match ShardWriter::open(self.args.output.as_deref(), self.args.resume, &header) {
                Ok(Opened::Run(w, done)) => (w, done),
                Ok(Opened::Complete) => {
                    eprintln!(
                        "shard {}/{} is already complete",
                        self.shard.k, self.shard.n
                    );
                    return Ok(EXIT_OK);
                }
                Err(f) => return Err(super::output::raise(f)),
            };
        let model = &compilation.model;
        let mut bases = crate::optimise::BasisCache::default();
        for (id, name, study) in studies {
            let problem = StudyProblem::new(study);
            let sim = crate::optimise::simulator(model, *id, &mut bases)
                .map_err(|m| fail(EXIT_INPUT, m))?;
            let bar = progress(self.show, name);
            let tick = || bar.inc(1);
            let objective = StudyObjective::new(&problem, sim.as_ref(), &INTERRUPTED, &tick);
            let done = shard::done_indices(&done, name);
            let lines = OrderedLines::new(&writer);
            self.pool.install(|| {
                let study = StudyCtx {
                    name,
                    study,
                    problem: &problem,
                    objective: &objective,
                };
                match self.mode {
                    Mode::Sweep => sweep_lines(&study, self.shard, &done, &lines, &bar),
                    Mode::Opt => start_lines(&study, self.shard, &done, &lines, &bar),
                }
            });
            bar.finish_and_clear();
            if let Some(f) = writer.failure() {
                return Err(super::output::raise(f));
            }
        }
        if INTERRUPTED.load(Ordering::SeqCst) {
            let at = writer.partial_path().unwrap_or_else(|| "the output".into());
            eprintln!(
                "interrupted: shard {}/{} is incomplete; its finished lines are in `{at}`; \
                 rerun it with --resume to continue",
                self.shard.k, self.shard.n
            );
            return Ok(EXIT_INTERRUPTED);
        }
        writer.finish().map_err(super::output::raise)?;
        Ok(EXIT_OK)
    }

    /// The header: what runs, by which build, and this shard's slices.
    fn header(&self, compilation: &crate::Compilation, studies: &Selected<'_>) -> ShardHeader {
        use crate::driver::provenance;
        let command = match self.mode {
            Mode::Sweep => "sweep",
            Mode::Opt => "opt",
        };
        let names: Vec<&str> = studies.iter().map(|(_, n, _)| n.as_str()).collect();
        let mut options = vec![command];
        options.extend(&names);
        let plan = studies
            .iter()
            .map(|(_, name, study)| {
                let problem = StudyProblem::new(study);
                let (unit, total, shape, method) = match self.mode {
                    Mode::Sweep => {
                        let shape = grid_shape(study);
                        let total = full_factorial(&problem.space, &shape).len();
                        (ShardUnit::Point, total, Some(shape), None)
                    }
                    Mode::Opt => (
                        ShardUnit::Start,
                        start_points(study, &problem).len(),
                        None,
                        Some(method_name(&study.method)),
                    ),
                };
                let range = self.shard.slice(total);
                ShardStudy {
                    name: name.clone(),
                    unit,
                    total,
                    variables: var_names(study),
                    bounds: var_bounds(study),
                    shape,
                    method,
                    start: range.start,
                    end: range.end,
                }
            })
            .collect();
        ShardHeader {
            format: SHARD_FORMAT,
            command: command.to_string(),
            study_hash: provenance::study_hash(&compilation.sources, &options),
            build: provenance::build_id(),
            cpu: provenance::cpu_path(),
            k: self.shard.k,
            n: self.shard.n,
            studies: plan,
        }
    }
}

/// A study being run, with its problem and objective.
struct StudyCtx<'a> {
    name: &'a str,
    study: &'a StudyDef,
    problem: &'a StudyProblem,
    objective: &'a StudyObjective<'a>,
}

type Selected<'m> = Vec<(StudyId, String, &'m StudyDef)>;

/// Runs one optimisation study with its simulator built and its progress bar
/// given (the report runs several studies at once, their bars in one
/// `MultiProgress`).
pub(crate) fn run_opt_study_with(
    name: &str,
    study: &StudyDef,
    sim: &dyn crate::optimise::Simulate,
    bar: ProgressBar,
) -> OptReport {
    let problem = StudyProblem::new(study);
    let tick = || bar.inc(1);
    let objective = StudyObjective::new(&problem, sim, &INTERRUPTED, &tick);
    let report = match &study.method {
        Method::MultiStart { .. } => starts(name, study, &problem, &objective, &bar),
        _ => single(name, study, &problem, &objective, None),
    };
    bar.finish_and_clear();
    report
}

/// The root studies to run: named ones, or every one that fits the command.
fn select<'m>(model: &'m Model, names: &[String], mode: Mode) -> Result<Selected<'m>, u8> {
    let all: Selected<'m> = model
        .root_defs::<StudyDef>()
        .map(|(id, it, s)| (id, it.name.clone(), s))
        .collect();
    let fits = |s: &StudyDef| match mode {
        Mode::Sweep => is_grid(s),
        Mode::Opt => !s.vars.is_empty(),
    };
    let what = match mode {
        Mode::Sweep => "a sweep needs `vary … points N` on every variable",
        Mode::Opt => "an optimisation needs `vary` statements",
    };
    if names.is_empty() {
        let (chosen, skipped): (Selected<'m>, Selected<'m>) =
            all.into_iter().partition(|(_, _, s)| fits(s));
        if chosen.is_empty() {
            return Err(fail(EXIT_USAGE, format!("no study to run: {what}")));
        }
        for (_, name, _) in &skipped {
            super::output::warn(format!("study `{name}` is skipped: {what}"));
        }
        return Ok(chosen);
    }
    let mut chosen = Vec::new();
    for n in names {
        match all.iter().find(|(_, name, _)| name == n) {
            Some(s) if fits(s.2) => chosen.push(s.clone()),
            Some(_) => return Err(fail(EXIT_USAGE, format!("`{n}`: {what}"))),
            None => {
                let f = crate::driver::find_item(model, n, crate::driver::Want::STUDY)
                    .err()
                    .unwrap_or_else(|| crate::driver::errors::usage(format!("no study `{n}`")));
                return Err(super::output::raise(crate::driver::errors::Failure::usage(
                    *f.diagnostic,
                )));
            }
        }
    }
    Ok(chosen)
}

pub(crate) fn progress(show: bool, name: &str) -> ProgressBar {
    if !show {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new_spinner();
    let style =
        ProgressStyle::with_template("{spinner} {prefix}: {pos} simulations {elapsed} {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_spinner());
    bar.set_style(style);
    bar.set_prefix(name.to_string());
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    bar
}

/// Turns a study's spinner into a bar with its total and an ETA, once the
/// number of simulations is known (a grid).
fn sized(bar: &ProgressBar, total: usize) {
    bar.set_length(total as u64);
    if let Ok(style) = ProgressStyle::with_template(
        "{prefix}: {pos}/{len} simulations [{bar:30}] {elapsed} elapsed, ETA {eta} {msg}",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
}

fn method_name(m: &Method) -> String {
    match m {
        Method::Simulate => "simulate".into(),
        Method::Grid => "grid".into(),
        Method::GridRefine(inner) => format!("grid({})", method_name(inner)),
        Method::NelderMead(_) => "nelder_mead".into(),
        Method::PatternSearch(_) => "pattern_search".into(),
        Method::LeastSquares(_) => "least_squares".into(),
        Method::MultiStart {
            inner,
            starts,
            seed,
        } => {
            format!(
                "multistart({}, starts = {starts}, seed = {seed})",
                method_name(inner)
            )
        }
    }
}

/// Whether a study is a grid: every variable has `points` (what `lgnc
/// sweep` runs and `--shard` slices by points).
pub(super) fn is_grid(study: &StudyDef) -> bool {
    !study.vars.is_empty() && study.vars.iter().all(|v| v.points.is_some())
}

pub(super) fn var_names(study: &StudyDef) -> Vec<String> {
    study.vars.iter().map(|v| v.name.clone()).collect()
}

/// The design variables' bounds `[lo, hi]` (SI), in order.
pub(super) fn var_bounds(study: &StudyDef) -> Vec<[f64; 2]> {
    study.vars.iter().map(|v| [v.lo, v.hi]).collect()
}

/// A single local search (or grid refinement) as a report; `from`: the
/// grid's records from a merged sweep (`--from`).
fn single(
    name: &str,
    study: &StudyDef,
    problem: &StudyProblem,
    objective: &StudyObjective<'_>,
    from: Option<Vec<(Vec<f64>, crate::optimise::Record)>>,
) -> OptReport {
    let run = run_study_from(study, problem, objective, from);
    let point = |r: &crate::optimise::Record| PointReport::new(&problem.space, r, objective);
    let best = run
        .best
        .as_ref()
        .map(|b| PointReport::of_best(&problem.space, b, objective));
    OptReport {
        name: name.to_string(),
        method: method_name(&study.method),
        variables: var_names(study),
        on_bounds: on_bounds(&var_names(study), &var_bounds(study), best.as_ref()),
        best,
        evaluations: run.evaluations(),
        iterations: run.iterations,
        stop: run.stop.describe().into(),
        starts: Vec::new(),
        history: run.history.iter().map(point).collect(),
        interrupted: false,
    }
}

/// A multi-start's starts (normalised), as every run of it draws them.
fn start_points(study: &StudyDef, problem: &StudyProblem) -> Vec<Vec<f64>> {
    match &study.method {
        Method::MultiStart { starts, seed, .. } => latin_hypercube(&problem.space, *starts, *seed),
        _ => Vec::new(),
    }
}

/// A multi-start's local search from one start, and its report.
fn start_run(
    problem: &StudyProblem,
    objective: &StudyObjective<'_>,
    run: &crate::optimise::Run,
) -> RunReport {
    let point = |r: &crate::optimise::Record| PointReport::new(&problem.space, r, objective);
    RunReport {
        best: run
            .result
            .best
            .as_ref()
            .map(|b| PointReport::of_best(&problem.space, b, objective)),
        evaluations: run.history.len(),
        iterations: run.result.iterations,
        stop: run.result.stop.describe().into(),
        history: run.history.iter().map(point).collect(),
    }
}

/// The local searches of a multi-start, from each of `starts`; `on_done`
/// hears of each run as it ends.
fn run_starts(
    study: &StudyDef,
    problem: &StudyProblem,
    objective: &StudyObjective<'_>,
    starts: &[Vec<f64>],
    on_done: &(dyn Fn(usize, &crate::optimise::Run) + Sync),
) -> Vec<crate::optimise::Run> {
    let Method::MultiStart { inner, .. } = &study.method else {
        unreachable!("called for multi-start studies only")
    };
    let search = |ev: &mut Evaluator<'_>, u: &[f64]| {
        crate::optimise::local_search(inner, !problem.nonlinear.is_empty(), ev, u)
    };
    multi_start_with(&problem.space, objective, starts, &search, on_done).0
}

/// A whole multi-start as a report.
fn starts(
    name: &str,
    study: &StudyDef,
    problem: &StudyProblem,
    objective: &StudyObjective<'_>,
    bar: &ProgressBar,
) -> OptReport {
    let all = start_points(study, problem);
    bar.set_message(format!("{} starts", all.len()));
    let runs = run_starts(study, problem, objective, &all, &|_, _| {});
    let reports: Vec<RunReport> = runs
        .iter()
        .map(|r| start_run(problem, objective, r))
        .collect();
    aggregate_starts(
        name,
        &method_name(&study.method),
        &var_names(study),
        &var_bounds(study),
        &reports,
    )
}

/// This shard's starts of a multi-start (those not `done`), each written as
/// a line when its run ends; a run cut short by Ctrl-C is not written.
fn start_lines(
    c: &StudyCtx<'_>,
    shard: Shard,
    done: &BTreeSet<usize>,
    lines: &OrderedLines<'_>,
    bar: &ProgressBar,
) {
    let all = start_points(c.study, c.problem);
    let todo: Vec<usize> = shard
        .slice(all.len())
        .filter(|i| !done.contains(i))
        .collect();
    bar.set_message(format!("{} starts of {}", todo.len(), all.len()));
    let us: Vec<Vec<f64>> = todo.iter().map(|&i| all[i].clone()).collect();
    let method = method_name(&c.study.method);
    let variables = var_names(c.study);
    let on_done = |j: usize, run: &crate::optimise::Run| {
        if crate::optimise::Objective::stopped(c.objective) {
            return;
        }
        let line = ShardLine::Start {
            study: c.name.to_string(),
            method: method.clone(),
            variables: variables.clone(),
            index: todo[j],
            total: all.len(),
            run: start_run(c.problem, c.objective, run),
        };
        lines.put(j, &line);
    };
    run_starts(c.study, c.problem, c.objective, &us, &on_done);
}

/// The grid size of a sweep, per variable.
pub(super) fn grid_shape(study: &StudyDef) -> Vec<usize> {
    study.vars.iter().map(|v| v.points.unwrap_or(1)).collect()
}

/// A whole sweep as a report.
fn sweep(
    name: &str,
    study: &StudyDef,
    problem: &StudyProblem,
    objective: &StudyObjective<'_>,
    bar: &ProgressBar,
) -> SweepReport {
    let shape = grid_shape(study);
    let grid = full_factorial(&problem.space, &shape);
    sized(bar, grid.len());
    let mut ev = Evaluator::new(&problem.space, objective);
    let outcomes = ev.eval_batch(&grid);
    // Points the run stopped before simulating (Ctrl-C) are left out.
    let points: Vec<PointReport> = grid
        .iter()
        .zip(outcomes)
        .filter(|(u, _)| !ev.skipped(u))
        .map(|(u, outcome)| {
            let rec = crate::optimise::Record {
                x: problem.space.to_physical(u),
                outcome,
            };
            PointReport::new(&problem.space, &rec, objective)
        })
        .collect();
    SweepReport {
        name: name.to_string(),
        variables: var_names(study),
        shape,
        points,
        interrupted: false,
    }
}

/// This shard's grid points of a sweep (those not `done`), each written as
/// a line once simulated.
fn sweep_lines(
    c: &StudyCtx<'_>,
    shard: Shard,
    done: &BTreeSet<usize>,
    lines: &OrderedLines<'_>,
    bar: &ProgressBar,
) {
    let shape = grid_shape(c.study);
    let grid = full_factorial(&c.problem.space, &shape);
    let todo: Vec<usize> = shard
        .slice(grid.len())
        .filter(|i| !done.contains(i))
        .collect();
    sized(bar, todo.len());
    let us: Vec<Vec<f64>> = todo.iter().map(|&i| grid[i].clone()).collect();
    let variables = var_names(c.study);
    let on_done = |j: usize, outcome: &crate::optimise::Outcome| {
        let rec = crate::optimise::Record {
            x: c.problem.space.to_physical(&us[j]),
            outcome: outcome.clone(),
        };
        let line = ShardLine::Point {
            study: c.name.to_string(),
            variables: variables.clone(),
            shape: shape.clone(),
            index: todo[j],
            total: grid.len(),
            point: PointReport::new(&c.problem.space, &rec, c.objective),
        };
        lines.put(j, &line);
    };
    Evaluator::new(&c.problem.space, c.objective).eval_batch_with(&us, &on_done);
}

/// The HTML report of a run's studies: the Markdown tables, and the
/// contour panels of each two-variable sweep inline.
fn html_report(
    studies: &Selected<'_>,
    opts: &[OptReport],
    sweeps: &[SweepReport],
) -> Result<String, u8> {
    use crate::render::html::{page, Figure};
    let mut md = crate::render::tables::opt_text(opts, studies);
    md.push_str(&crate::render::tables::sweep_text(sweeps, studies));
    let mut figures = Vec::new();
    for s in sweeps.iter().filter(|s| s.shape.len() == 2) {
        let Some((_, _, st)) = studies.iter().find(|(_, n, _)| *n == s.name) else {
            continue;
        };
        let space = StudyProblem::new(st).space;
        let units = crate::render::contour::variable_units(st);
        let svg = crate::render::contour::sweep_svg(s, &space, &units)
            .map_err(|m| fail(EXIT_NUMERIC, m))?;
        figures.push(Figure {
            caption: format!(
                "{}: cost, peak force, DRI and stroke efficiency over the grid",
                s.name
            ),
            svg,
        });
    }
    let names: Vec<&str> = opts
        .iter()
        .map(|r| r.name.as_str())
        .chain(sweeps.iter().map(|r| r.name.as_str()))
        .collect();
    let command = if opts.is_empty() { "sweep" } else { "opt" };
    Ok(page(
        &format!("lgnc {command}: {}", names.join(", ")),
        &md,
        &figures,
    ))
}

fn write_outputs(
    args: &StudyArgs,
    studies: &Selected<'_>,
    opts: &[OptReport],
    sweeps: &[SweepReport],
) -> Result<(), u8> {
    let emit = |text: String| -> Result<(), u8> {
        match &args.output {
            Some(p) => write_file(p, &text).map_err(|e| super::output::raise(e.to_failure())),
            None => {
                out!("{text}");
                Ok(())
            }
        }
    };
    if let Some(csv) = &args.csv {
        let text = crate::render::tables::sweeps_csv(sweeps);
        write_file(csv, &text).map_err(|e| super::output::raise(e.to_failure()))?;
    }
    if let Some(svg) = &args.plot {
        let Some(s) = sweeps.first().filter(|s| s.shape.len() == 2) else {
            return Err(fail(
                EXIT_USAGE,
                "--plot needs a sweep over exactly two variables",
            ));
        };
        let def = studies
            .iter()
            .find(|(_, n, _)| *n == s.name)
            .map(|(_, _, st)| *st)
            .ok_or_else(|| fail(EXIT_USAGE, "the plotted study vanished"))?;
        let study = StudyProblem::new(def);
        let units = crate::render::contour::variable_units(def);
        let text = crate::render::contour::sweep_svg(s, &study.space, &units)
            .map_err(|m| fail(EXIT_NUMERIC, m))?;
        write_file(svg, &text).map_err(|e| super::output::raise(e.to_failure()))?;
    }
    if let Some(dir) = &args.html {
        let page = html_report(studies, opts, sweeps)?;
        crate::render::write::write_into_dir(dir, &[("index.html".to_string(), page)])
            .map_err(|e| super::output::raise(e.to_failure()))?;
    }
    let text = match (args.format, opts.is_empty()) {
        (OutputFormat::Json, false) => crate::render::tables::opt_json(opts),
        (OutputFormat::Json, true) => crate::render::tables::sweep_json(sweeps),
        (OutputFormat::Text, _) => {
            let mut t = crate::render::tables::opt_text(opts, studies);
            t.push_str(&crate::render::tables::sweep_text(sweeps, studies));
            t
        }
    };
    emit(text)
}
