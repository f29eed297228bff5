//! `lgnc report [DIR]`: runs the thesis study of `DIR` (default
//! `examples/thesis`: `chapter4.lgn`, `op_doe.lgn`, `candidates.lgn`,
//! `syn1.lgn`) and writes `docs/thesis-reproduction.md` — Table 3.11, the
//! MLM mass properties and Tables 4.1–4.3 from `chapter4.lgn`
//! ([`ch34`]), Tables 6.1–6.4 from the optimisation studies, each recomputed
//! by lgnc beside the thesis's values (read from `DIR/thesis-tables.toml`),
//! the claims of Chapters 4–6 checked on lgnc's own results, Figures 4.1–4.3,
//! 5.1, 5.5 and 6.1 as SVG — and, as JSON beside it, each study's best point
//! with its metrics and the typed `chapters_3_4` section.

mod ch34;

use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::study::{run_opt_study_with, EXIT_INTERRUPTED};
use super::{CompileArgs, Face, EXIT_INPUT, EXIT_OK, EXIT_USAGE};
use crate::compile_paths;
use crate::model::{NetworkDef, StudyDef};
use crate::optimise::{OptReport, PointReport, StudyProblem, SweepReport};
use crate::render::write_file;

/// The candidate layouts of Section 5.2 (study prefixes; the thesis writes L6-2).
const LAYOUTS: [&str; 8] = ["L1", "L2", "L3", "L4", "L5", "L6", "L6_2", "L7"];

/// A parameter this close to a bound (normalised) counts as "near the bound"
/// in the selection rule of Section 5.2.2.
const NEAR_BOUND: f64 = 0.01;

/// Arguments of `lgnc report`.
#[derive(Debug, clap::Args)]
pub struct ReportArgs {
    /// The directory with the study files and `thesis-tables.toml`.
    #[arg(default_value = "examples/thesis")]
    pub dir: PathBuf,
    /// The Markdown report to write; figures go to `figures/` beside it, the
    /// results to the same name with `.json`.
    #[arg(
        short = 'o',
        long = "output",
        default_value = "docs/thesis-reproduction.md"
    )]
    pub output: PathBuf,
    /// The thesis's tables [default: DIR/thesis-tables.toml].
    #[arg(long, value_name = "FILE.toml")]
    pub thesis: Option<PathBuf>,
    /// Parallel simulations [default: the number of cores].
    #[arg(short = 'j', long = "jobs", value_name = "N")]
    pub jobs: Option<usize>,
    /// No progress bars.
    #[arg(short, long)]
    pub quiet: bool,
    #[command(flatten)]
    pub compile: CompileArgs,
}

fn fail(code: u8, msg: impl std::fmt::Display) -> u8 {
    super::output::fail(code, msg)
}

/// The Markdown that shows the figures (Figure 5.1, and the Bode
/// diagrams), and Chapters 3–4's section and claim lines (empty without
/// `chapter4.lgn`).
struct FigureNotes {
    doe: String,
    bode: String,
    chapters_3_4: String,
    claims_3_4: String,
}

/// The report's JSON: the studies, and Chapters 3–4 when `chapter4.lgn` ran.
#[derive(serde::Serialize)]
struct ReportJson<'a> {
    /// Each study's [`OptReport`] as a JSON value (its keys sorted, as the
    /// report has always written them).
    studies: serde_json::Value,
    #[serde(skip_serializing_if = "Option::is_none")]
    chapters_3_4: Option<&'a ch34::Chapters34>,
}

/// One study's result with its definition (for bounds and units).
struct Done {
    report: OptReport,
    study: StudyDef,
}

/// Runs `lgnc report`.
pub fn run(args: ReportArgs) -> u8 {
    let mut face = Face::new(&args.compile, false);
    let code = match execute(&args, &mut face) {
        Ok(code) | Err(code) => code,
    };
    face.finish(code)
}

fn execute(args: &ReportArgs, face: &mut Face) -> Result<u8, u8> {
    let thesis_path = args
        .thesis
        .clone()
        .unwrap_or_else(|| args.dir.join("thesis-tables.toml"));
    let thesis: toml::Value = std::fs::read_to_string(&thesis_path)
        .map_err(|e| super::output::raise(crate::driver::errors::unreadable(&thesis_path, e)))
        .and_then(|t| {
            t.parse()
                .map_err(|e| fail(EXIT_INPUT, format!("`{}`: {e}", thesis_path.display())))
        })?;
    let jobs = args
        .jobs
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs.max(1))
        .build()
        .map_err(|e| fail(EXIT_USAGE, format!("cannot start {jobs} threads: {e}")))?;
    let show = !args.quiet && std::io::stderr().is_terminal();
    let started = std::time::Instant::now();
    let mut done: BTreeMap<String, Done> = BTreeMap::new();
    // Every study of the three files runs at once (each one's batches in
    // the same pool), so that neither Nelder–Mead, which evaluates one point
    // at a time, nor the last study of a file leaves a core idle. Each
    // study's result does not depend on this. The multi-start file comes
    // first: its starts are the longest chains of evaluations.
    let mut compiled = Vec::new();
    for file in ["syn1.lgn", "op_doe.lgn", "candidates.lgn"] {
        let path = args.dir.join(file);
        if !path.is_file() {
            continue;
        }
        let c = compile_paths(std::slice::from_ref(&path));
        face.report(&c.diagnostics, &c.sources);
        if c.has_errors() {
            return Err(EXIT_INPUT);
        }
        compiled.push(c);
    }
    let chapter4 = compile_chapter4(&args.dir, face)?;
    let mut runs = Vec::new();
    for c in &compiled {
        let mut bases = crate::optimise::BasisCache::default();
        for (id, item, study) in c.model.root_defs::<StudyDef>() {
            if study.vars.is_empty() {
                continue;
            }
            let sim = crate::optimise::simulator(&c.model, id, &mut bases)
                .map_err(|m| fail(EXIT_INPUT, m))?;
            runs.push((item.name.clone(), study, sim));
        }
    }
    let bars = indicatif::MultiProgress::new();
    // Chapters 3–4's landings run beside the studies, in the same pool.
    let (reports, chapters): (Vec<OptReport>, _) = pool.install(|| {
        rayon::join(
            || {
                runs.par_iter()
                    .map(|(name, study, sim)| {
                        let bar = bars.add(crate::cli::study::progress(show, name));
                        run_opt_study_with(name, study, sim.as_ref(), bar)
                    })
                    .collect()
            },
            || chapter4.as_ref().map(|c| ch34::compute(&c.model, &thesis)),
        )
    });
    let chapters = chapters
        .transpose()
        .map_err(|m| fail(EXIT_INPUT, format!("Chapters 3–4: {m}")))?;
    for ((name, study, _), report) in runs.iter().zip(reports) {
        done.insert(
            name.clone(),
            Done {
                report,
                study: (*study).clone(),
            },
        );
    }
    if done.is_empty() && chapters.is_none() {
        return Err(fail(
            EXIT_USAGE,
            format!("no study found in `{}`", args.dir.display()),
        ));
    }
    let elapsed = started.elapsed().as_secs_f64();
    let figures = args
        .output
        .parent()
        .unwrap_or(Path::new("."))
        .join("figures");
    std::fs::create_dir_all(&figures).map_err(|e| {
        fail(
            EXIT_USAGE,
            format!("cannot create `{}`: {e}", figures.display()),
        )
    })?;
    let mut fig_note = String::new();
    if let Some(d) = done.get("op_doe") {
        if let Some(sweep) = grid_of(d) {
            let space = StudyProblem::new(&d.study).space;
            let units = crate::render::contour::variable_units(&d.study);
            match crate::render::contour::sweep_svg(&sweep, &space, &units) {
                Ok(svg) => {
                    let p = figures.join("fig-5-1-op-doe.svg");
                    write_file(&p, &svg).map_err(|e| super::output::raise(e.to_failure()))?;
                    fig_note = "![Figure 5.1 recomputed](figures/fig-5-1-op-doe.svg)\n\n".into();
                }
                Err(m) => super::output::warn(format!("Figure 5.1 not drawn: {m}")),
            }
        }
    }
    let bode_note = bode_figures(&done, &thesis, &args.dir, &figures);
    let (chapters_3_4, claims_3_4) = chapters.as_ref().map_or_else(Default::default, |c| {
        let links = ch34::draw(c, &figures);
        let file = args.dir.join(ch34::FILE);
        (
            ch34::section(&c.data, &file.display().to_string(), &links),
            ch34::claim_lines(&c.data.claims),
        )
    });
    let text = markdown(
        &done,
        &thesis,
        elapsed,
        jobs,
        &FigureNotes {
            doe: fig_note,
            bode: bode_note,
            chapters_3_4,
            claims_3_4,
        },
        &args.dir,
        &thesis_path,
    );
    write_file(&args.output, &text).map_err(|e| super::output::raise(e.to_failure()))?;
    // The best points and their metrics; the histories (thousands of
    // simulations with their metrics, ~20 MB) stay out of the repository's
    // copy: `lgnc opt FILE --format json` prints them.
    let reports: Vec<OptReport> = done
        .values()
        .map(|d| OptReport {
            history: Vec::new(),
            ..d.report.clone()
        })
        .collect();
    let json = serde_json::to_string_pretty(&ReportJson {
        studies: serde_json::to_value(&reports).unwrap_or_default(),
        chapters_3_4: chapters.as_ref().map(|c| &c.data),
    })
    .unwrap_or_default();
    let json_path = args.output.with_extension("json");
    write_file(&json_path, &json).map_err(|e| super::output::raise(e.to_failure()))?;
    eprintln!(
        "wrote {} and {} ({} studies, {elapsed:.1} s)",
        args.output.display(),
        json_path.display(),
        done.len()
    );
    if super::study::interrupted() {
        return Ok(EXIT_INTERRUPTED);
    }
    Ok(EXIT_OK)
}

/// `DIR/chapter4.lgn` compiled, if the directory has it.
fn compile_chapter4(dir: &Path, face: &mut Face) -> Result<Option<crate::Compilation>, u8> {
    let path = dir.join(ch34::FILE);
    if !path.is_file() {
        return Ok(None);
    }
    let c = compile_paths(std::slice::from_ref(&path));
    face.report(&c.diagnostics, &c.sources);
    if c.has_errors() {
        return Err(EXIT_INPUT);
    }
    Ok(Some(c))
}

/// The grid part of a `grid(...)` study's history as a sweep: the grid is
/// evaluated first, as one batch in grid order.
fn grid_of(d: &Done) -> Option<SweepReport> {
    let shape: Vec<usize> = d
        .study
        .vars
        .iter()
        .map(|v| v.points)
        .collect::<Option<_>>()?;
    let n: usize = shape.iter().product();
    (d.report.history.len() >= n).then(|| SweepReport {
        name: d.report.name.clone(),
        variables: d.report.variables.clone(),
        shape,
        points: d.report.history[..n].to_vec(),
        interrupted: false,
    })
}

fn thesis_rows<'t>(t: &'t toml::Value, table: &str) -> Vec<&'t toml::Value> {
    t.get(table)
        .and_then(|v| v.get("rows"))
        .and_then(|r| r.as_array())
        .map(|r| r.iter().collect())
        .unwrap_or_default()
}

fn thesis_row<'t>(t: &'t toml::Value, table: &str, layout: &str) -> Option<&'t toml::Value> {
    let want = layout.replace('_', "-");
    thesis_rows(t, table)
        .into_iter()
        .find(|r| r.get("layout").and_then(|l| l.as_str()) == Some(want.as_str()))
}

fn tnum(v: Option<&toml::Value>, key: &str) -> Option<f64> {
    let x = v?.get(key)?;
    x.as_float().or_else(|| x.as_integer().map(|i| i as f64))
}

fn cell(v: Option<f64>) -> String {
    match v {
        None => "–".into(),
        Some(v) if v != 0.0 && (v.abs() >= 1e5 || v.abs() < 1e-2) => format!("{v:.4e}"),
        Some(v) => format!("{v:.4}"),
    }
}

/// Whether a point lies within [`NEAR_BOUND`] of a bound of its study.
fn near_bound(d: &Done, p: &PointReport) -> bool {
    let space = StudyProblem::new(&d.study).space;
    let x: Vec<f64> = space
        .vars
        .iter()
        .map(|v| {
            p.parameters
                .get(&v.name)
                .and_then(|x| x.as_f64())
                .unwrap_or(f64::NAN)
        })
        .collect();
    space
        .to_unit(&x)
        .iter()
        .any(|u| *u < NEAR_BOUND || *u > 1.0 - NEAR_BOUND)
}

/// A design variable's lower (`which = 0`) or upper bound in SI.
fn bound_of(d: &Done, name: &str, which: usize) -> Option<f64> {
    let space = StudyProblem::new(&d.study).space;
    let v = space.vars.iter().find(|v| v.name == name)?;
    Some(if which == 0 { v.lo } else { v.hi })
}

/// The selection rule of Section 5.2.2: the lower cost, unless that optimum
/// lies near a bound and the other does not.
fn select<'d>(nm: Option<&'d Done>, gps: Option<&'d Done>) -> Option<(&'d Done, &'static str)> {
    let best = |d: Option<&'d Done>| d.and_then(|d| d.report.best.as_ref().map(|b| (d, b)));
    match (best(nm), best(gps)) {
        (Some((a, pa)), Some((b, pb))) => {
            let (lo, hi, lo_name, hi_name) = if pa.cost <= pb.cost {
                (a, b, "nelder_mead", "pattern_search")
            } else {
                (b, a, "pattern_search", "nelder_mead")
            };
            let (plo, phi) = (lo.report.best.as_ref()?, hi.report.best.as_ref()?);
            if near_bound(lo, plo) && !near_bound(hi, phi) {
                Some((hi, hi_name))
            } else {
                Some((lo, lo_name))
            }
        }
        (Some((a, _)), None) => Some((a, "nelder_mead")),
        (None, Some((b, _))) => Some((b, "pattern_search")),
        (None, None) => None,
    }
}

fn metric(d: Option<&Done>, name: &str) -> Option<f64> {
    let b = d?.report.best.as_ref()?;
    if name == "cost" {
        b.cost
    } else {
        b.metric_named(name)
    }
}

fn markdown(
    done: &BTreeMap<String, Done>,
    thesis: &toml::Value,
    elapsed: f64,
    jobs: usize,
    notes: &FigureNotes,
    dir: &Path,
    thesis_path: &Path,
) -> String {
    let (fig_note, bode_note) = (notes.doe.as_str(), notes.bode.as_str());
    let chapters = if notes.chapters_3_4.is_empty() {
        String::new()
    } else {
        format!(" and Chapters 3–4 from `{}`", ch34::FILE)
    };
    let mut out = String::new();
    out.push_str(&format!(
        "# Thesis reproduction\n\nGenerated by `lgnc report {}` ({} studies{chapters}, {elapsed:.0} s on {jobs} threads). \
         Each cell is **lgnc / thesis**; the thesis's values come from `{}`. \
         lgnc's physics is not the thesis's MSC Adams model (see `docs/validation.md`): \
         differences are expected and are not tuned away.\n\n",
        dir.display(),
        done.len(),
        thesis_path.display()
    ));
    out.push_str(&notes.chapters_3_4);
    // Section 5.1.
    let op = done.get("op_doe");
    out.push_str("## Section 5.1: the OP strut (25 × 25 DOE, then pattern search)\n\n");
    out.push_str(fig_note);
    let grid_best = op.and_then(grid_of).and_then(|g| {
        g.points
            .iter()
            .filter(|p| p.cost.is_some())
            .min_by(|a, b| {
                a.cost
                    .unwrap_or(f64::INFINITY)
                    .total_cmp(&b.cost.unwrap_or(f64::INFINITY))
            })
            .cloned()
    });
    let op_thesis = thesis_row(thesis, "table_6_2", "OP");
    if let Some(d) = op {
        let b = d.report.best.as_ref();
        let p = |n: &str| b.and_then(|b| b.parameters.get(n)?.as_f64());
        out.push_str("| | F0 [N] | C0 [N·s²/m²] | cost |\n| --- | --- | --- | --- |\n");
        if let Some(g) = &grid_best {
            let gp = |n: &str| g.parameters.get(n).and_then(|x| x.as_f64());
            out.push_str(&format!(
                "| lgnc grid minimum | {} | {} | {} |\n",
                cell(gp("F0")),
                cell(gp("C0")),
                cell(g.cost)
            ));
        }
        out.push_str(&format!(
            "| lgnc refined | {} | {} | {} |\n| thesis (Table 6.2) | {} | {} | {} |\n\n",
            cell(p("F0")),
            cell(p("C0")),
            cell(b.and_then(|b| b.cost)),
            cell(op_thesis.and_then(|r| tnum(r.get("params"), "F0"))),
            cell(op_thesis.and_then(|r| tnum(r.get("params"), "C0"))),
            cell(tnum(op_thesis, "cost"))
        ));
        if let Some(b) = b {
            if near_bound(d, b) {
                out.push_str("**The OP optimum lies on a bound of the thesis's DOE** under lgnc's physics (the Case-4 sink energy exceeds what the thesis's Table 6.2 row can absorb; see `docs/validation.md`).\n\n");
            }
        }
        if let Some(w) = done.get("op_wide") {
            let wb = w.report.best.as_ref();
            let wp = |n: &str| wb.and_then(|b| b.parameters.get(n)?.as_f64());
            out.push_str(&format!(
                "With widened bounds (`op_wide`: F0 {}–{} N, C0 {}–{} N·s²/m², a 13 × 13 grid then pattern search) lgnc's OP optimum is F0 = {} N, C0 = {} N·s²/m², cost {} (DRI {}, peak force {} N, stroke efficiency {}); {}.\n\n",
                cell(bound_of(w, "F0", 0)),
                cell(bound_of(w, "F0", 1)),
                cell(bound_of(w, "C0", 0)),
                cell(bound_of(w, "C0", 1)),
                cell(wp("F0")),
                cell(wp("C0")),
                cell(metric(Some(w), "cost")),
                cell(metric(Some(w), "dri")),
                cell(metric(Some(w), "peak_force")),
                cell(metric(Some(w), "stroke_efficiency")),
                match wb.map(|b| near_bound(w, b)) {
                    Some(true) => "it still lies on a bound",
                    Some(false) => "it lies inside these bounds",
                    None => "no feasible point was found",
                }
            ));
        }
    } else {
        out.push_str("not run (no `op_doe` study)\n\n");
    }
    // Table 6.1.
    out.push_str("## Table 6.1: both algorithms per candidate\n\n| layout | NM cost | GPS cost | lgnc selects | thesis selects |\n| --- | --- | --- | --- | --- |\n");
    let mut chosen: Vec<(String, Option<&Done>)> = vec![("OP".into(), op)];
    for l in LAYOUTS {
        let nm = done.get(&format!("{l}_nm"));
        let gps = done.get(&format!("{l}_gps"));
        let t = thesis_rows(thesis, "table_6_1").into_iter().find(|r| {
            r.get("layout").and_then(|x| x.as_str()) == Some(l.replace('_', "-").as_str())
        });
        let tc = |alg: &str| t.and_then(|r| tnum(r.get(alg), "cost"));
        let sel = select(nm, gps);
        out.push_str(&format!(
            "| {} | {} / {} | {} / {} | {} | {} |\n",
            l.replace('_', "-"),
            cell(metric(nm, "cost")),
            cell(tc("fminsearch")),
            cell(metric(gps, "cost")),
            cell(tc("patternsearch")),
            sel.map_or("–", |s| s.1),
            t.and_then(|r| r.get("selection")?.as_str()).unwrap_or("–")
        ));
        chosen.push((l.to_string(), sel.map(|s| s.0)));
    }
    chosen.push(("Syn1".into(), done.get("syn1")));
    // Table 6.2.
    out.push_str("\n## Table 6.2: the selected optimum of each shock absorber\n\n| layout | cost | DRI | max force [N] | stroke efficiency | parameters (lgnc) |\n| --- | --- | --- | --- | --- | --- |\n");
    for (l, d) in &chosen {
        let t = thesis_row(thesis, "table_6_2", l);
        let params = d
            .and_then(|d| d.report.best.as_ref())
            .map(|b| {
                b.parameters
                    .iter()
                    .map(|(k, v)| format!("{k} = {}", cell(v.as_f64())))
                    .collect::<Vec<_>>()
                    .join(", ")
            })
            .unwrap_or_else(|| "not run or infeasible".into());
        out.push_str(&format!(
            "| {} | {} / {} | {} / {} | {} / {} | {} / {} | {params} |\n",
            l.replace('_', "-"),
            cell(metric(*d, "cost")),
            cell(tnum(t, "cost")),
            cell(metric(*d, "dri")),
            cell(tnum(t, "dri")),
            cell(metric(*d, "peak_force")),
            cell(tnum(t, "max_force")),
            cell(metric(*d, "stroke_efficiency")),
            cell(tnum(t, "stroke_efficiency")),
        ));
    }
    if !bode_note.is_empty() {
        out.push_str("\nBode magnitude of the strut admittance (kg/s), lgnc's optimum beside the thesis's Table 6.2 values (`lgnc bode` draws any of them):\n\n");
        out.push_str(bode_note);
    }
    // Table 6.3.
    out.push_str("\n## Table 6.3: comfort, mean over the three stations\n\n| layout | DRI | peak seat [g] | peak lumbar [g] | BL PSD [g²/Hz] | onset jerk [g/s] |\n| --- | --- | --- | --- | --- | --- |\n");
    for (l, d) in &chosen {
        let t = thesis_row(thesis, "table_6_3", l);
        let pair = |m: &str, k: &str| format!("{} / {}", cell(metric(*d, m)), cell(tnum(t, k)));
        out.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} |\n",
            l.replace('_', "-"),
            pair("dri", "dri"),
            pair("peak_seat_accel_g", "peak_seat_accel_g"),
            pair("peak_lumbar_accel_g", "peak_lumbar_accel_g"),
            pair("bl_psd_g2_per_hz", "bl_psd_g2_per_Hz"),
            pair("avg_jerk_g_per_s", "avg_jerk_g_per_s"),
        ));
    }
    // Table 6.4.
    out.push_str("\n## Table 6.4: peak attachment force (both main gears) and peak strain energy\n\n| layout | peak force [N] | peak strain energy [J] |\n| --- | --- | --- |\n");
    for (l, d) in &chosen {
        let t = thesis_row(thesis, "table_6_4", l);
        out.push_str(&format!(
            "| {} | {} / {} | {} / {} |\n",
            l.replace('_', "-"),
            cell(metric(*d, "peak_force")),
            cell(tnum(t, "peak_force")),
            cell(metric(*d, "peak_strain_energy")),
            cell(tnum(t, "peak_strain_energy")),
        ));
    }
    out.push_str("\n## The thesis's claims, checked on lgnc's results\n\n");
    for (claim, verdict) in claims(&chosen, op, grid_best.as_ref()) {
        let mark = match verdict {
            Some(true) => "holds",
            Some(false) => "**does not hold in lgnc**",
            None => "not checked (a study is missing or infeasible)",
        };
        out.push_str(&format!("- {claim}: {mark}\n"));
    }
    out.push_str(&notes.claims_3_4);
    out.push('\n');
    out
}

/// Figures 5.5 (every candidate at its converged point) and 6.1 (Syn1) as
/// Bode magnitude diagrams of the strut admittance: lgnc's selected optimum
/// of each layout beside the thesis's Table 6.2 values. Returns the Markdown
/// that shows them (empty, with a warning, if they cannot be drawn).
fn bode_figures(
    done: &BTreeMap<String, Done>,
    thesis: &toml::Value,
    dir: &Path,
    figures: &Path,
) -> String {
    let files: Vec<PathBuf> = ["candidates.lgn", "syn1.lgn"]
        .iter()
        .map(|f| dir.join(f))
        .filter(|p| p.is_file())
        .collect();
    let c = compile_paths(&files);
    if c.has_errors() {
        return String::new();
    }
    // A layout's admittance with its parameters taken by name from `value`.
    let admittance = |layout: &str, value: &dyn Fn(&str) -> Option<f64>| {
        let id = c
            .model
            .find(layout)
            .and_then(|id| c.model.id::<NetworkDef>(id))?;
        let def = c.model.get(id);
        let values: Vec<Option<f64>> = def.params.iter().map(|p| value(&p.name)).collect();
        crate::network::network_admittance(&c.model, id, &values).ok()
    };
    let curves = |layouts: &[&str]| -> Vec<(String, crate::algebra::Rational)> {
        let mut v = Vec::new();
        for &l in layouts {
            let name = l.replace('_', "-");
            let best = if l == "Syn1" {
                done.get("syn1").and_then(|d| d.report.best.as_ref())
            } else {
                select(done.get(&format!("{l}_nm")), done.get(&format!("{l}_gps")))
                    .and_then(|(d, _)| d.report.best.as_ref())
            };
            if let Some(b) = best {
                let get = |n: &str| b.parameters.get(n).and_then(|x| x.as_f64());
                if let Some(q) = admittance(l, &get) {
                    v.push((format!("{name} lgnc"), q));
                }
            }
            if let Some(row) = thesis_row(thesis, "table_6_2", l) {
                let get = |n: &str| tnum(row.get("params"), n);
                if let Some(q) = admittance(l, &get) {
                    v.push((format!("{name} thesis"), q));
                }
            }
        }
        v
    };
    let mut note = String::new();
    let freqs = crate::bode::log_grid(
        crate::bode::DEFAULT_RANGE_HZ.0,
        crate::bode::DEFAULT_RANGE_HZ.1,
        crate::bode::DEFAULT_POINTS_PER_DECADE,
    );
    for (file, title, layouts) in [
        (
            "fig-5-5-candidates.svg",
            "Figure 5.5: candidate shock absorbers at their optima",
            &LAYOUTS[..],
        ),
        ("fig-6-1-syn1.svg", "Figure 6.1: Syn1", &["Syn1"][..]),
    ] {
        let items = curves(layouts);
        if items.is_empty() {
            continue;
        }
        let bode = crate::bode::Bode::new(freqs.clone(), &items);
        match crate::render::bode::render_svg(&bode, title) {
            Ok(svg) => {
                let p = figures.join(file);
                match write_file(&p, &svg) {
                    Ok(()) => note.push_str(&format!("![{title}](figures/{file})\n\n")),
                    Err(e) => super::output::warn(e.to_string()),
                }
            }
            Err(m) => super::output::warn(format!("{title} not drawn: {m}")),
        }
    }
    note
}

/// The claims of Chapters 5–6 as (statement, verdict).
fn claims(
    chosen: &[(String, Option<&Done>)],
    op: Option<&Done>,
    grid_best: Option<&PointReport>,
) -> Vec<(String, Option<bool>)> {
    let get = |l: &str| chosen.iter().find(|(n, _)| n == l).and_then(|(_, d)| *d);
    let m = |l: &str, k: &str| metric(get(l), k);
    let op_cost = metric(op, "cost");
    let op_dri = metric(op, "dri");
    let mut v = Vec::new();
    let inside = op.and_then(|d| d.report.best.as_ref().map(|b| !near_bound(d, b)));
    let near_grid = match (op_cost, grid_best.and_then(|g| g.cost)) {
        (Some(c), Some(g)) => Some(c <= g),
        _ => None,
    };
    v.push((
        "the OP optimum lies inside the DOE bounds".to_string(),
        inside,
    ));
    v.push((
        "pattern search from the DOE's best point improves on it".to_string(),
        near_grid,
    ));
    for l in ["L1", "L4", "L5", "L6"] {
        let verdict = match (m(l, "dri"), op_dri, m(l, "cost"), op_cost) {
            (Some(d), Some(od), Some(c), Some(oc)) => Some(d < od && c > oc),
            _ => None,
        };
        v.push((
            format!("{l} reaches a lower DRI than OP at a higher cost"),
            verdict,
        ));
    }
    for l in ["L2", "L6_2"] {
        let verdict = match (m(l, "cost"), op_cost) {
            (Some(c), Some(oc)) => Some((c - oc).abs() <= 0.05 * oc.abs()),
            _ => None,
        };
        v.push((
            format!("{} reaches a cost within 5 % of OP's", l.replace('_', "-")),
            verdict,
        ));
    }
    let grid_min_dri = op.and_then(grid_of).and_then(|g| {
        g.points
            .iter()
            .filter_map(|p| p.metric_named("dri"))
            .reduce(f64::min)
    });
    let verdict = match (m("Syn1", "cost"), op_cost, m("Syn1", "dri"), grid_min_dri) {
        (Some(c), Some(oc), Some(d), Some(gd)) => Some(c < oc && d < gd),
        _ => None,
    };
    v.push((
        "Syn1 reaches a lower cost than OP and a DRI below the OP grid's minimum DRI".into(),
        verdict,
    ));
    v
}
