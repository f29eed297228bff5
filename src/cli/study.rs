//! `lgnc opt` and `lgnc sweep`: run a file's studies — optimisations or grids
//! — in parallel over design points, with progress on stderr, results as a
//! table or JSON, `--shard K/N` slices as JSON lines for `lgnc merge`, and
//! Ctrl-C keeping the best result so far.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

use indicatif::{ProgressBar, ProgressStyle};

use super::{CompileArgs, Face, OutputFormat, EXIT_INPUT, EXIT_NUMERIC, EXIT_OK, EXIT_USAGE};
use crate::compile_paths;
use crate::model::{Method, Model, StudyDef, StudyId};
use crate::optimise::{
    aggregate_starts, full_factorial, latin_hypercube, multi_start, run_study, Evaluator,
    OptReport, PointReport, RunReport, Shard, ShardLine, StudyObjective, StudyProblem, SweepReport,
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
    /// No progress bars.
    #[arg(short, long)]
    pub quiet: bool,
    /// Sweeps: write every point as CSV here.
    #[arg(long, value_name = "FILE.csv")]
    pub csv: Option<PathBuf>,
    /// Two-variable sweeps: write the four contour panels (Figure 5.1) here.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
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
    if mode == Mode::Opt && (args.csv.is_some() || args.plot.is_some()) {
        return Err(fail(EXIT_USAGE, "--csv and --plot belong to `lgnc sweep`"));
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
    let show = !args.quiet && std::io::stderr().is_terminal();
    let shard = args.shard.unwrap_or(Shard::ALL);

    let mut opts = Vec::new();
    let mut sweeps = Vec::new();
    let mut lines = Vec::new();
    let mut bases = crate::optimise::BasisCache::default();
    for (id, name, study) in &studies {
        let problem = StudyProblem::new(study);
        let sim =
            crate::optimise::simulator(model, *id, &mut bases).map_err(|m| fail(EXIT_INPUT, m))?;
        let bar = progress(show, name);
        let tick = || bar.inc(1);
        let objective = StudyObjective::new(&problem, sim.as_ref(), &INTERRUPTED, &tick);
        pool.install(|| match mode {
            Mode::Sweep => {
                let (report, slice) = sweep(name, study, &problem, &objective, shard, &bar);
                match args.shard {
                    Some(_) => lines.extend(slice),
                    None => sweeps.push(report),
                }
            }
            Mode::Opt => match (&study.method, args.shard) {
                (Method::MultiStart { .. }, _) => {
                    let (report, slice) = starts(name, study, &problem, &objective, shard, &bar);
                    match args.shard {
                        Some(_) => lines.extend(slice),
                        None => opts.push(report),
                    }
                }
                (_, Some(_)) if shard != Shard::ALL => {
                    let w = crate::driver::errors::unlocated(
                        "W0751",
                        "run warning",
                        format!(
                            "`{name}` is a single search and cannot be sliced; shard 1/N runs it"
                        ),
                    );
                    face.report(
                        &[crate::diag::Diagnostic {
                            severity: crate::diag::Severity::Warning,
                            ..w
                        }],
                        &compilation.sources,
                    );
                    if shard.k == 1 {
                        opts.push(single(name, study, &problem, &objective));
                    }
                }
                _ => opts.push(single(name, study, &problem, &objective)),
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
    write_outputs(args, model, &studies, &opts, &sweeps, &lines)?;
    let all_failed = opts.iter().any(|r| r.best.is_none())
        || sweeps
            .iter()
            .any(|s| s.points.iter().all(|p| p.cost.is_none()));
    Ok(if interrupted {
        EXIT_INTERRUPTED
    } else if all_failed && args.shard.is_none() {
        fail(
            EXIT_NUMERIC,
            "a study found no feasible point (see the reasons in its history)",
        )
    } else {
        EXIT_OK
    })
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
        Method::MultiStart { .. } => starts(name, study, &problem, &objective, Shard::ALL, &bar).0,
        _ => single(name, study, &problem, &objective),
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
        Mode::Sweep => !s.vars.is_empty() && s.vars.iter().all(|v| v.points.is_some()),
        Mode::Opt => !s.vars.is_empty(),
    };
    let what = match mode {
        Mode::Sweep => "a sweep needs `vary … points N` on every variable",
        Mode::Opt => "an optimisation needs `vary` statements",
    };
    if names.is_empty() {
        let chosen: Selected<'m> = all.into_iter().filter(|(_, _, s)| fits(s)).collect();
        if chosen.is_empty() {
            return Err(fail(EXIT_USAGE, format!("no study to run: {what}")));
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

fn method_name(m: &Method) -> String {
    match m {
        Method::Simulate => "simulate".into(),
        Method::Grid => "grid".into(),
        Method::GridRefine(inner) => format!("grid({})", method_name(inner)),
        Method::NelderMead(_) => "nelder_mead".into(),
        Method::PatternSearch(_) => "pattern_search".into(),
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

fn var_names(study: &StudyDef) -> Vec<String> {
    study.vars.iter().map(|v| v.name.clone()).collect()
}

/// A single local search (or grid refinement) as a report.
fn single(
    name: &str,
    study: &StudyDef,
    problem: &StudyProblem,
    objective: &StudyObjective<'_>,
) -> OptReport {
    let run = run_study(study, problem, objective);
    let point = |r: &crate::optimise::Record| PointReport::new(&problem.space, r, objective);
    let best = run
        .best
        .as_ref()
        .map(|b| PointReport::of_best(&problem.space, b, objective));
    OptReport {
        name: name.to_string(),
        method: method_name(&study.method),
        variables: var_names(study),
        best,
        evaluations: run.evaluations(),
        iterations: run.iterations,
        stop: run.stop.describe().into(),
        starts: Vec::new(),
        history: run.history.iter().map(point).collect(),
        interrupted: false,
    }
}

/// A multi-start's starts in this shard; the report aggregates them.
fn starts(
    name: &str,
    study: &StudyDef,
    problem: &StudyProblem,
    objective: &StudyObjective<'_>,
    shard: Shard,
    bar: &ProgressBar,
) -> (OptReport, Vec<ShardLine>) {
    let Method::MultiStart {
        inner,
        starts,
        seed,
    } = &study.method
    else {
        unreachable!("called for multi-start studies only")
    };
    let all = latin_hypercube(&problem.space, *starts, *seed);
    let range = shard.slice(all.len());
    bar.set_message(format!(
        "starts {}..{} of {}",
        range.start + 1,
        range.end,
        all.len()
    ));
    let local = StudyDef {
        method: (**inner).clone(),
        ..study.clone()
    };
    let search = |ev: &mut Evaluator<'_>, u: &[f64]| {
        crate::optimise::local_search(&local.method, !problem.nonlinear.is_empty(), ev, u)
    };
    let (runs, _) = multi_start(&problem.space, objective, &all[range.clone()], &search);
    let point = |r: &crate::optimise::Record| PointReport::new(&problem.space, r, objective);
    let reports: Vec<RunReport> = runs
        .iter()
        .map(|r| RunReport {
            best: r
                .result
                .best
                .as_ref()
                .map(|b| PointReport::of_best(&problem.space, b, objective)),
            evaluations: r.history.len(),
            iterations: r.result.iterations,
            stop: r.result.stop.describe().into(),
            history: r.history.iter().map(point).collect(),
        })
        .collect();
    let method = method_name(&study.method);
    let vars = var_names(study);
    let lines = reports
        .iter()
        .enumerate()
        .map(|(i, run)| ShardLine::Start {
            study: name.to_string(),
            method: method.clone(),
            variables: vars.clone(),
            index: range.start + i,
            total: all.len(),
            run: run.clone(),
        })
        .collect();
    (aggregate_starts(name, &method, &vars, &reports), lines)
}

/// A sweep's grid points in this shard.
fn sweep(
    name: &str,
    study: &StudyDef,
    problem: &StudyProblem,
    objective: &StudyObjective<'_>,
    shard: Shard,
    bar: &ProgressBar,
) -> (SweepReport, Vec<ShardLine>) {
    let shape: Vec<usize> = study.vars.iter().map(|v| v.points.unwrap_or(1)).collect();
    let grid = full_factorial(&problem.space, &shape);
    let range = shard.slice(grid.len());
    bar.set_length(range.len() as u64);
    let mut ev = Evaluator::new(&problem.space, objective);
    let outcomes = ev.eval_batch(&grid[range.clone()]);
    // Points the run stopped before simulating (Ctrl-C) are left out; each
    // point keeps its index in the whole grid.
    let (indices, points): (Vec<usize>, Vec<PointReport>) = grid[range.clone()]
        .iter()
        .zip(outcomes)
        .enumerate()
        .filter(|(_, (u, _))| !ev.skipped(u))
        .map(|(i, (u, outcome))| {
            let rec = crate::optimise::Record {
                x: problem.space.to_physical(u),
                outcome,
            };
            (
                range.start + i,
                PointReport::new(&problem.space, &rec, objective),
            )
        })
        .unzip();
    let vars = var_names(study);
    let lines = indices
        .iter()
        .zip(&points)
        .map(|(&index, p)| ShardLine::Point {
            study: name.to_string(),
            variables: vars.clone(),
            shape: shape.clone(),
            index,
            total: grid.len(),
            point: p.clone(),
        })
        .collect();
    (
        SweepReport {
            name: name.to_string(),
            variables: vars,
            shape,
            points,
            interrupted: false,
        },
        lines,
    )
}

fn write_outputs(
    args: &StudyArgs,
    model: &Model,
    studies: &Selected<'_>,
    opts: &[OptReport],
    sweeps: &[SweepReport],
    lines: &[ShardLine],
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
    if args.shard.is_some() {
        let mut text = String::new();
        for l in lines {
            let s = serde_json::to_string(l).map_err(|e| fail(EXIT_NUMERIC, e))?;
            text.push_str(&s);
            text.push('\n');
        }
        return emit(text);
    }
    if let Some(csv) = &args.csv {
        let text = super::study_table::sweeps_csv(sweeps);
        write_file(csv, &text).map_err(|e| super::output::raise(e.to_failure()))?;
    }
    if let Some(svg) = &args.plot {
        let Some(s) = sweeps.first().filter(|s| s.shape.len() == 2) else {
            return Err(fail(
                EXIT_USAGE,
                "--plot needs a sweep over exactly two variables",
            ));
        };
        let study = studies
            .iter()
            .find(|(_, n, _)| *n == s.name)
            .map(|(_, _, st)| StudyProblem::new(st))
            .ok_or_else(|| fail(EXIT_USAGE, "the plotted study vanished"))?;
        let text =
            crate::optimise::sweep_svg(s, &study.space).map_err(|m| fail(EXIT_NUMERIC, m))?;
        write_file(svg, &text).map_err(|e| super::output::raise(e.to_failure()))?;
    }
    let _ = model;
    let text = match (args.format, opts.is_empty()) {
        (OutputFormat::Json, false) => super::study_table::opt_json(opts),
        (OutputFormat::Json, true) => super::study_table::sweep_json(sweeps),
        (OutputFormat::Text, _) => {
            let mut t = super::study_table::opt_text(opts, studies);
            t.push_str(&super::study_table::sweep_text(sweeps, studies));
            t
        }
    };
    emit(text)
}
