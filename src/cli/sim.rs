//! `lgnc sim FILE [--study NAME] [--case NAME] [--tolerance 1e-3]
//! [--cutoff 100Hz] [--flexibility full|rigid|wings|wings_and_fuselage] [-o DIR]
//! [--set NAME=VALUE…] [--format json]`: one touchdown simulation of a
//! study, at one design point when it has design variables.

use std::path::PathBuf;

use super::{CompileArgs, Face, OutputFormat, EXIT_INPUT, EXIT_OK, EXIT_USAGE};
use crate::airframe::AirframeError;
use crate::diag::Diagnostic;
use crate::driver::errors::{self, Failure};
use crate::driver::point::Margin;
use crate::driver::simulate::SimFlags;
use crate::driver::{self, lookup, DesignPoint, PointSource, Want};
use crate::model::{Flexibility, LandingId, StudyDef};
use crate::optimise::bind_design;
use crate::render::sim as output;
use crate::sim::summary::Metrics;
use crate::sim::{self, SimError};
use crate::source::Span;

/// Arguments of `lgnc sim`.
#[derive(Debug, clap::Args)]
pub struct SimArgs {
    /// The file defining the study.
    pub file: PathBuf,
    /// The study to simulate (default: the file's only study).
    #[arg(long)]
    pub study: Option<String>,
    /// The landing case (default: the study's).
    #[arg(long)]
    pub case: Option<String>,
    /// Relative and absolute integration tolerance, between 0 and 1.
    #[arg(long, value_parser = parse_tolerance)]
    pub tolerance: Option<f64>,
    /// Mode cut-off frequency, e.g. `100Hz`.
    #[arg(long, value_parser = parse_hz)]
    pub cutoff: Option<f64>,
    /// Airframe flexibility.
    #[arg(long, value_parser = parse_flexibility)]
    pub flexibility: Option<Flexibility>,
    /// Simulated time after touchdown, e.g. `0.7s`.
    #[arg(long, value_parser = parse_s)]
    pub duration: Option<f64>,
    /// Evaluate every 1 kHz output sample in full (a mass-matrix solve at
    /// the interpolated state) instead of from the integrator's Hermite
    /// output: slower, for checking the output's accuracy.
    #[arg(long)]
    pub exact_output: bool,
    /// Which modes carry each station's acceleration (its peak, DRI and
    /// energy) and move each gear's attachment: the modal participation of
    /// the landing (one case; with `--format json`, the key `participation`).
    #[arg(long)]
    pub participation: bool,
    /// Directory for timeseries.csv, metrics.json and the SVG plots.
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Design-variable values: `--set F0=12kN,C0=3e4` (bare numbers are SI);
    /// the others take their `start`, else the middle of their range.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub sets: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = OutputFormat::Text)]
    pub format: OutputFormat,
    #[command(flatten)]
    pub compile: CompileArgs,
}

fn parse_with_unit(s: &str, unit: &str) -> Result<f64, String> {
    let t = s.trim();
    let t = t.strip_suffix(unit).unwrap_or(t).trim();
    t.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| format!("`{s}` is not a number of {unit}"))
}

/// A non-negative frequency (a cut-off of 0 Hz keeps no mode).
fn parse_hz(s: &str) -> Result<f64, String> {
    parse_with_unit(s, "Hz").and_then(|v| {
        (v >= 0.0)
            .then_some(v)
            .ok_or_else(|| format!("`{s}` is negative"))
    })
}

/// A positive time.
fn parse_s(s: &str) -> Result<f64, String> {
    parse_with_unit(s, "s").and_then(|v| {
        (v > 0.0)
            .then_some(v)
            .ok_or_else(|| format!("`{s}` is not a positive time"))
    })
}

/// A tolerance strictly between 0 and 1.
fn parse_tolerance(s: &str) -> Result<f64, String> {
    s.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| *v > 0.0 && *v < 1.0)
        .ok_or_else(|| format!("`{s}` is not a number between 0 and 1 (e.g. 1e-3)"))
}

fn parse_flexibility(s: &str) -> Result<Flexibility, String> {
    Flexibility::parse(s)
        .ok_or_else(|| format!("`{s}` is not one of rigid, wings, wings_and_fuselage, full"))
}

/// Runs `lgnc sim`.
pub fn run(args: SimArgs) -> u8 {
    let mut face = Face::new(&args.compile, args.format == OutputFormat::Json);
    let code = execute(&args, &mut face);
    face.finish(code)
}

fn execute(args: &SimArgs, face: &mut Face) -> u8 {
    if let Err(f) = errors::require_file(&args.file) {
        return face.fail_unlocated(f);
    }
    let mut c = crate::compile_paths(std::slice::from_ref(&args.file));
    face.report(&c.diagnostics, &c.sources);
    if c.has_errors() {
        return EXIT_INPUT;
    }
    let found = match &args.study {
        Some(name) => lookup::find_item(&c.model, name, Want::STUDY),
        None => lookup::only_item(&c.model, Want::STUDY, "--study"),
    };
    let id = match found {
        Ok(id) => id,
        Err(f) => return face.fail(f, &c.sources),
    };
    let Some(study) = c.model.id::<StudyDef>(id) else {
        let name = c.model.item(id).name.clone();
        return face.fail(lookup::not_bindable(&c.model, id, &name), &c.sources);
    };
    let sd = c.model.get(study);
    let options = match driver::simulate::options(&c.model, study, &flags(args)) {
        Ok(o) => o,
        Err(f) => return face.fail(f, &c.sources),
    };
    let point = match driver::design_point(&mut c.sources, sd, &args.sets) {
        Ok(p) => p,
        Err(f) => return face.fail(f, &c.sources),
    };
    face.report(&point.warnings, &c.sources);
    let bound = bind_design(sd, &point.x);
    if let Err(f) = driver::point::passive_at(&c.model, &bound, &point.x) {
        return face.fail(f, &c.sources);
    }
    let cases = runs_of(sd, &options);
    if cases.len() > 1 && args.participation {
        return super::output::fail(
            EXIT_USAGE,
            format!(
                "--participation analyses one landing, and study `{}` has {} cases: name one with --case",
                c.model.item(id).name,
                cases.len()
            ),
        );
    }
    if cases.len() > 1 {
        return envelope(face, &c, sd, &bound, &options, &point, args, &cases);
    }
    let (p, r) = match run_one(&c.model, &bound, &options) {
        Ok(x) => x,
        Err(f) => return face.fail_unlocated(f),
    };
    face.report(&run_warnings(&r, None), &c.sources);
    let mut metrics = output::metrics_json(&r, &p.case_name);
    metrics["preloads"] = preloads_json(&p.preloads);
    let study = StudyResult::new(sd, &point, &Metrics::of(&r));
    study.add_to(&mut metrics);
    let modal = sim::participation::breakdown(&p, &r);
    if let Some(b) = &modal {
        metrics["participation"] = serde_json::to_value(b).unwrap_or_default();
    }
    if let Some(dir) = &args.output {
        if let Err(f) =
            case_files("", &p.case_name, &r, &metrics).and_then(|files| write_files(dir, &files))
        {
            return face.fail_unlocated(f);
        }
    }
    match args.format {
        OutputFormat::Json => outln!("{metrics}"),
        OutputFormat::Text => {
            study.print_point();
            print_text(&r, &p.case_name);
            print_preloads(&p.preloads);
            study.print_outcome();
            if let Some(b) = &modal {
                out!("{}", crate::render::participation::text(b));
            }
        }
    }
    EXIT_OK
}

/// The cases to run: every case of a multi-case study, unless `--case`
/// names one (`None`: the study's only case, or a drop test).
fn runs_of(sd: &StudyDef, options: &sim::SimOptions) -> Vec<Option<LandingId>> {
    match (options.case, sd.cases()) {
        (None, cases) if cases.len() > 1 => cases.iter().copied().map(Some).collect(),
        (case, _) => vec![case],
    }
}

/// One simulation of the bound study.
fn run_one(
    model: &crate::model::Model,
    bound: &StudyDef,
    options: &sim::SimOptions,
) -> Result<(sim::Prepared, sim::SimResult), Failure> {
    let reserve = bound
        .landing()
        .map(|(_, cases)| options.case.unwrap_or(cases[0]))
        .is_some_and(|c| model.get(c).reserve_energy);
    sim::study_basis(model, bound, options)
        .and_then(|basis| sim::design_point(model, bound, options, &basis))
        .map_err(|e| {
            let f = sim_failure(&e);
            match (&e, reserve) {
                (SimError::Integration(_) | SimError::Bottomed { .. }, true) => Failure::new(
                    f.diagnostic.with_note(
                        "this is the reserve-energy case (CS 25.723(b)): a strut that bottoms fails the check",
                    ),
                    f.exit,
                ),
                _ => f,
            }
        })
}

/// The run's warnings as diagnostics, prefixed by the case of a multi-case run.
fn run_warnings(r: &sim::SimResult, case: Option<&str>) -> Vec<Diagnostic> {
    r.warnings
        .iter()
        .map(|w| {
            let title = match w.code {
                "W0782" => "strut pushed past its extension stop",
                _ => "simulation warning",
            };
            let message = match case {
                Some(c) => format!("case `{c}`: {}", w.message),
                None => w.message.clone(),
            };
            Diagnostic::warning(w.code, title, Span::DETACHED, message)
        })
        .collect()
}

/// One case of a multi-case run.
struct CaseRun {
    name: String,
    r: sim::SimResult,
    preloads: Vec<crate::gear::GearPreload>,
    metrics: serde_json::Value,
    study: StudyResult,
}

/// `lgnc sim` of a multi-case study: every case in turn, then the cases
/// side by side with the aggregate and the critical case.
#[allow(clippy::too_many_arguments)]
fn envelope(
    face: &mut Face,
    c: &crate::Compilation,
    sd: &StudyDef,
    bound: &StudyDef,
    options: &sim::SimOptions,
    point: &DesignPoint,
    args: &SimArgs,
    cases: &[Option<LandingId>],
) -> u8 {
    let mut runs: Vec<CaseRun> = Vec::with_capacity(cases.len());
    for case in cases {
        let o = sim::SimOptions {
            case: *case,
            ..options.clone()
        };
        let name = case.map_or("", |id| c.model.name(id)).to_string();
        let (p, r) = match run_one(&c.model, bound, &o) {
            Ok(x) => x,
            Err(f) => {
                let note = format!("in case `{name}` of the study's {} cases", cases.len());
                return face.fail_unlocated(Failure::new(f.diagnostic.with_note(note), f.exit));
            }
        };
        face.report(&run_warnings(&r, Some(&name)), &c.sources);
        let mut metrics = output::metrics_json(&r, &p.case_name);
        metrics["preloads"] = preloads_json(&p.preloads);
        let study = StudyResult::new(sd, point, &Metrics::of(&r));
        study.add_case_to(&mut metrics);
        runs.push(CaseRun {
            name,
            r,
            preloads: p.preloads,
            metrics,
            study,
        });
    }
    let typed: Vec<Metrics> = runs.iter().map(|k| Metrics::of(&k.r)).collect();
    let refs: Vec<&dyn crate::optimise::MetricValues> = typed
        .iter()
        .map(|m| m as &dyn crate::optimise::MetricValues)
        .collect();
    let reserve: Vec<bool> = runs.iter().map(|k| k.r.reserve.is_some()).collect();
    let costs = driver::point::case_costs(sd, &point.x, &refs, &reserve);
    let doc = envelope_json(sd, &runs, &costs, &runs[0].study);
    if let Some(dir) = &args.output {
        let mut files = vec![
            (
                "metrics.json".to_string(),
                serde_json::to_string_pretty(&doc).unwrap_or_default() + "\n",
            ),
            ("index.html".to_string(), envelope_page(sd, &runs, &costs)),
        ];
        for k in &runs {
            match case_files(&format!("{}/", k.name), &k.name, &k.r, &k.metrics) {
                Ok(f) => files.extend(f),
                Err(f) => return face.fail_unlocated(f),
            }
        }
        if let Err(f) = write_files(dir, &files) {
            return face.fail_unlocated(f);
        }
    }
    match args.format {
        OutputFormat::Json => outln!("{doc}"),
        OutputFormat::Text => {
            runs[0].study.print_point();
            for k in &runs {
                outln!();
                print_text(&k.r, &k.name);
                print_preloads(&k.preloads);
                k.study.print_outcome();
            }
            outln!();
            print_envelope(sd, &runs, &costs);
        }
    }
    EXIT_OK
}

/// The envelope's HTML page: the aggregate and every case, linked to its page.
fn envelope_page(sd: &StudyDef, runs: &[CaseRun], costs: &driver::point::CaseCosts) -> String {
    use crate::render::landing::{envelope_markdown, CaseRow};
    let summaries: Vec<crate::sim::summary::Summary> = runs
        .iter()
        .map(|k| crate::sim::summary::Summary::of(&k.r, &k.name))
        .collect();
    let rows: Vec<CaseRow<'_>> = summaries
        .iter()
        .enumerate()
        .map(|(i, s)| CaseRow {
            summary: s,
            cost: costs.costs[i],
            critical: costs.critical == Some(i),
        })
        .collect();
    let md = envelope_markdown(sd.aggregate().name(), costs.aggregate, &rows);
    crate::render::html::page("lgnc sim: landing envelope", &md, &[])
}

/// `{"aggregate", "objective", "critical", "design_point", "cases": [...]}`.
fn envelope_json(
    sd: &StudyDef,
    runs: &[CaseRun],
    costs: &driver::point::CaseCosts,
    first: &StudyResult,
) -> serde_json::Value {
    let mut doc = serde_json::json!({
        "aggregate": sd.aggregate().name(),
        "objective": costs.aggregate,
        "critical": costs.critical.map(|k| runs[k].name.clone()),
    });
    if let crate::model::Aggregate::Weighted(w) = sd.aggregate() {
        doc["weights"] = serde_json::json!(w);
    }
    first.add_point_to(&mut doc);
    let cases: Vec<serde_json::Value> = runs
        .iter()
        .zip(&costs.costs)
        .map(|(k, cost)| {
            let mut m = k.metrics.clone();
            m["case_cost"] = serde_json::json!(cost);
            m
        })
        .collect();
    doc["cases"] = cases.into();
    doc
}

/// The cases side by side, the aggregate and the critical case.
fn print_envelope(sd: &StudyDef, runs: &[CaseRun], costs: &driver::point::CaseCosts) {
    let what = if sd.objective.is_some() {
        "objective"
    } else {
        "cost (Eq. 3.36)"
    };
    outln!(
        "envelope of {} cases (aggregate = {}):",
        runs.len(),
        sd.aggregate().name()
    );
    outln!(
        "  {:<16} {:>14} {:>15} {:>8} {:>8} {:>16}",
        "case",
        "peak force kN",
        "max stroke mm",
        "η_s",
        "DRI",
        what
    );
    for (k, (run, cost)) in runs.iter().zip(&costs.costs).enumerate() {
        let r = &run.r;
        let dri = r.comfort.as_ref().map(|(_, m)| m.dri);
        let mark = if costs.critical == Some(k) {
            "  ← critical"
        } else {
            ""
        };
        outln!(
            "  {:<16} {:>14.1} {:>15.1} {:>8} {:>8} {:>16}{mark}",
            run.name,
            r.peak_force_n / 1e3,
            r.max_stroke_m * 1e3,
            efficiency(r.stroke_efficiency),
            dri.map_or_else(|| "—".to_string(), |d| format!("{d:.3}")),
            match (&r.reserve, cost) {
                (Some(c), _) if c.bottomed => "bottoms".to_string(),
                (Some(c), _) => format!("{:.1} % left", c.stroke_left_percent),
                (None, Some(c)) => format!("{c:.6}"),
                (None, None) => "—".to_string(),
            },
        );
    }
    match (costs.aggregate, costs.critical) {
        (Some(v), Some(k)) => outln!(
            "{what}, {} over the cases: {v:.6}; critical case: {}",
            sd.aggregate().name(),
            runs[k].name
        ),
        _ => {
            outln!("{what}: not every case has one, so there is no aggregate and no critical case")
        }
    }
    let violated: Vec<&str> = runs
        .iter()
        .zip(&costs.scored)
        .filter(|(_, scored)| **scored)
        .map(|(k, _)| k)
        .filter(|k| k.study.margins.iter().any(|m| !m.satisfied))
        .map(|k| k.name.as_str())
        .collect();
    if !violated.is_empty() {
        outln!("constraints violated in: {}", violated.join(", "));
    }
}

fn flags(args: &SimArgs) -> SimFlags<'_> {
    SimFlags {
        case: args.case.as_deref(),
        tolerance: args.tolerance,
        cutoff_hz: args.cutoff,
        flexibility: args.flexibility,
        duration_s: args.duration,
        exact_output: args.exact_output,
        record_modes: args.participation,
    }
}

/// A simulator error as a diagnostic with its exit code (E0760–E0763).
fn sim_failure(e: &SimError) -> Failure {
    let msg = e.to_string();
    match e {
        SimError::Airframe {
            error: AirframeError::Numerical(_),
            ..
        }
        | SimError::Equilibrium(_) => {
            Failure::numeric(errors::unlocated("E0768", "numerical failure", msg))
        }
        SimError::Airframe { .. } | SimError::Gear(_) => Failure::input(errors::unlocated(
            "E0760",
            "the study cannot be simulated",
            msg,
        )),
        SimError::Preload(_) => Failure::input(errors::unlocated(
            "E0761",
            "the static stroke cannot be met",
            msg,
        )),
        SimError::Integration(_) => Failure::numeric(
            errors::unlocated("E0762", "integration failed", msg)
                .with_hint("a tighter --tolerance, or a strut that does not bottom, may help"),
        ),
        SimError::Bottomed { .. } => {
            Failure::numeric(errors::unlocated("E0763", "a strut bottomed", msg))
        }
    }
}

/// timeseries.csv, metrics.json, the SVG plots and the page (index.html)
/// of one run of the case `case`, under `prefix` (`""`, or `case4/` for one
/// case of a multi-case run).
fn case_files(
    prefix: &str,
    case: &str,
    r: &sim::SimResult,
    metrics: &serde_json::Value,
) -> Result<Vec<(String, String)>, Failure> {
    let mut files = vec![
        (format!("{prefix}timeseries.csv"), output::timeseries_csv(r)),
        (
            format!("{prefix}metrics.json"),
            serde_json::to_string_pretty(metrics).unwrap_or_default() + "\n",
        ),
    ];
    let plots = crate::render::sim::plots(r).map_err(|e| {
        Failure::numeric(errors::unlocated(
            "E0764",
            "the plots could not be drawn",
            e.to_string(),
        ))
    })?;
    let page = case_page(case, r, &plots);
    files.extend(plots.into_iter().map(|(n, b)| (format!("{prefix}{n}"), b)));
    files.push((format!("{prefix}index.html"), page));
    Ok(files)
}

/// The HTML report of one run: its tables and its plots inline.
fn case_page(case: &str, r: &sim::SimResult, plots: &[(String, String)]) -> String {
    use crate::render::html::{page, Figure};
    let summary = crate::sim::summary::Summary::of(r, case);
    let mut names = vec!["metrics.json", "timeseries.csv"];
    names.extend(plots.iter().map(|(n, _)| n.as_str()));
    let simulated = r.time_s.last().copied().unwrap_or(0.0);
    let md = crate::render::landing::landing_markdown(&summary, simulated, &names);
    let figures: Vec<Figure> = plots
        .iter()
        .map(|(n, svg)| Figure {
            caption: n.trim_end_matches(".svg").replace('_', " "),
            svg: svg.clone(),
        })
        .collect();
    page(&format!("lgnc sim: {case}"), &md, &figures)
}

/// Writes `files` into `dir`, all or none.
fn write_files(dir: &std::path::Path, files: &[(String, String)]) -> Result<(), Failure> {
    crate::render::write::write_into_dir(dir, files).map_err(|e| e.to_failure())
}

/// What a study with design variables, an objective or constraints adds to
/// a simulation: the point, the objective's value, the constraints' margins.
struct StudyResult {
    names: Vec<String>,
    point: DesignPoint,
    objective: Option<f64>,
    margins: Vec<Margin>,
}

impl StudyResult {
    fn new(sd: &StudyDef, point: &DesignPoint, metrics: &Metrics) -> StudyResult {
        StudyResult {
            names: sd.vars.iter().map(|v| v.name.clone()).collect(),
            point: point.clone(),
            objective: driver::point::objective(sd, &point.x, metrics),
            margins: driver::point::margins(sd, &point.x, metrics),
        }
    }

    /// Adds `design_point`, `objective` and `constraints`, each only when
    /// the study has them (so a study without keeps its output).
    fn add_to(&self, metrics: &mut serde_json::Value) {
        self.add_point_to(metrics);
        self.add_case_to(metrics);
    }

    /// Adds `design_point` when the study has design variables.
    fn add_point_to(&self, metrics: &mut serde_json::Value) {
        if !self.names.is_empty() {
            let point: Vec<serde_json::Value> = self
                .names
                .iter()
                .zip(&self.point.x)
                .zip(&self.point.sources)
                .map(|((n, x), s)| serde_json::json!({"name": n, "value": x, "source": s}))
                .collect();
            metrics["design_point"] = point.into();
        }
    }

    /// Adds `objective` and `constraints` of one case, when the study has them.
    fn add_case_to(&self, metrics: &mut serde_json::Value) {
        if let Some(v) = self.objective {
            metrics["objective"] = v.into();
        }
        if !self.margins.is_empty() {
            metrics["constraints"] = serde_json::to_value(&self.margins).unwrap_or_default();
        }
    }

    fn print_point(&self) {
        if self.names.is_empty() {
            return;
        }
        let parts: Vec<String> = self
            .names
            .iter()
            .zip(&self.point.x)
            .zip(&self.point.sources)
            .map(|((n, x), s)| format!("{n} = {x} ({})", source_text(*s)))
            .collect();
        outln!("design point (SI): {}", parts.join(", "));
    }

    fn print_outcome(&self) {
        if let Some(v) = self.objective {
            outln!("objective (minimize): {v:.6}");
        }
        for m in &self.margins {
            outln!(
                "constraint {}.{}: {:.6e} {} {:.6e}, margin {:.6e} ({})",
                m.constraint,
                m.link,
                m.lhs,
                m.op,
                m.rhs,
                m.margin,
                if m.satisfied { "satisfied" } else { "violated" }
            );
        }
    }
}

fn source_text(s: PointSource) -> &'static str {
    match s {
        PointSource::Set => "--set",
        PointSource::Start => "start",
        PointSource::Midpoint => "midpoint",
    }
}

/// The strut preloads of a study's `static_stroke`, by gear (SI units).
fn preloads_json(preloads: &[crate::gear::GearPreload]) -> serde_json::Value {
    preloads
        .iter()
        .map(|p| {
            serde_json::json!({
                "gear": p.gear,
                "preload_n": p.preload_n,
                "static_strut_load_n": p.strut_load_n,
                "static_stiffness_n_m": p.static_stiffness_n_m,
                "static_stroke_m": p.static_stroke_m,
            })
        })
        .collect()
}

fn print_preloads(preloads: &[crate::gear::GearPreload]) {
    for p in preloads {
        outln!(
            "preload of gear {}: {:.0} N (static strut load {:.0} N − {:.0} N/m × static stroke {:.4} m)",
            p.gear, p.preload_n, p.strut_load_n, p.static_stiffness_n_m, p.static_stroke_m
        );
    }
}

/// A drop test's dropped mass, lift and load factors.
fn print_drop(d: &sim::DropMetrics) {
    let s = &d.setup;
    let lift = match s.travel_m {
        Some(t) => format!(
            "lift ratio {} by effective mass: W_e = W (h + (1 − L) d)/(h + d) with h = {:.4} m, d = {t:.4} m ({} drops)",
            s.lift_ratio, s.height_m, s.drops
        ),
        None => format!("lift ratio {} as a force of {:.0} N on the carriage", s.lift_ratio, s.lift_n),
    };
    outln!(
        "dropped mass {:.1} kg at {:.3} m/s (free drop {:.4} m); weight on the leg W = {:.0} N; {lift}",
        s.dropped_mass_kg, s.sink_m_s, s.height_m, s.weight_n
    );
    outln!(
        "peak ground force {:.0} N: load factor F/W = {:.3}, inertia load factor F/W + L = {:.3}; travel of the dropped mass {:.4} m",
        d.peak_ground_force_n, d.ground_load_factor, d.inertia_load_factor, d.measured_travel_m
    );
}

/// The reserve-energy verdict (CS 25.723(b)).
fn print_reserve(c: &sim::ReserveCheck) {
    let verdict = if c.bottomed {
        format!(
            "gear {} bottoms: the shock absorber does not absorb the reserve energy",
            c.gear
        )
    } else {
        format!(
            "no main-gear strut bottoms; least stroke left {:.4} m of {:.4} m ({:.1} %) at gear {}",
            c.stroke_left_m, c.stroke_m, c.stroke_left_percent, c.gear
        )
    };
    outln!(
        "reserve energy (CS 25.723(b)): {verdict}; peak force (main gears summed) {:.0} N",
        c.peak_force_n
    );
}

/// A stroke efficiency to four places, or `—` for a gear that did not stroke.
fn efficiency(eta: Option<f64>) -> String {
    eta.map_or_else(|| "—".to_string(), |e| format!("{e:.4}"))
}

fn print_text(r: &sim::SimResult, case: &str) {
    let kind = if r.drop.is_some() {
        "drop test"
    } else {
        "landing case"
    };
    outln!(
        "{kind} {case}: {:.3} s simulated, {} steps ({} rejected)",
        r.time_s.last().copied().unwrap_or(0.0),
        r.info.steps,
        r.info.rejected
    );
    outln!(
        "{:<12} {:<5} {:>14} {:>14} {:>11} {:>10} {:>10}",
        "gear",
        "role",
        "peak force N",
        "peak strut N",
        "max stroke",
        "η_s",
        "max β deg"
    );
    for g in &r.gears {
        outln!(
            "{:<12} {:<5} {:>14.0} {:>14.0} {:>9.4} m {:>10} {:>10.3}",
            g.name,
            g.role,
            g.peak_force_n,
            g.peak_strut_force_n,
            g.max_stroke_m,
            efficiency(g.stroke_efficiency),
            g.max_angle_deg
        );
    }
    outln!("(β: the gear's largest fore-aft rotation about the aircraft y axis)");
    // A rig has one gear: its row says it all.
    if r.drop.is_none() {
        outln!("peak force (main gears summed): {:.0} N", r.peak_force_n);
        outln!(
            "stroke efficiency (main gears): {}",
            efficiency(r.stroke_efficiency)
        );
    }
    if let Some(d) = &r.drop {
        print_drop(d);
    }
    if let Some(c) = &r.reserve {
        print_reserve(c);
    }
    let e = &r.energy;
    outln!("energy budget, J:");
    outln!(
        "  initial kinetic        {:>14.1}   (sink energy {:.1})",
        e.kinetic_initial_j,
        e.sink_j
    );
    outln!("  gravity and lift work  {:>14.1}", e.gravity_lift_work_j);
    if let Some(w) = e.platen_work_j.filter(|w| *w != 0.0) {
        outln!("  platen work (spin-up)  {:>14.1}", w);
    }
    outln!("  = strut work           {:>14.1}", e.strut_work_j);
    outln!("  + tyre work            {:>14.1}", e.tyre_work_j);
    outln!("  + attachment springs   {:>14.1}", e.attachment_energy_j);
    outln!("  + structural strain    {:>14.1}", e.strain_energy_j);
    outln!(
        "  + structural damping   {:>14.1}",
        e.structural_dissipation_j
    );
    outln!("  + kinetic left         {:>14.1}", e.kinetic_final_j);
    outln!(
        "  residual               {:>14.3}   ({:.2e} of the {})",
        e.residual_j,
        e.relative_residual,
        if e.platen_work_j.is_some_and(|w| w != 0.0) {
            "sink energy and platen work"
        } else {
            "sink energy"
        }
    );
    for (i, (name, a)) in r.stations.iter().enumerate() {
        let peak = a[2].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        out!(
            "station {name}: peak vertical acceleration {:.3} g",
            peak / 9.80665
        );
        if let Some((all, _)) = &r.comfort {
            let m = &all[i];
            out!(
                ", DRI {:.3}, seat {:.3} g, lumbar {:.3} g, BL PSD {:.4} g²/Hz, jerk {:.2} g/s",
                m.dri,
                m.peak_seat_accel_g,
                m.peak_lumbar_accel_g,
                m.bl_psd_g2_per_hz,
                m.avg_jerk_g_per_s
            );
        }
        outln!();
    }
    if let (Some((_, m)), Some(cost)) = (&r.comfort, r.cost) {
        outln!(
            "station means: DRI {:.3}, seat {:.3} g, lumbar {:.3} g, BL PSD {:.4} g²/Hz, jerk {:.2} g/s; cost (Eq. 3.36) {:.3}",
            m.dri, m.peak_seat_accel_g, m.peak_lumbar_accel_g, m.bl_psd_g2_per_hz, m.avg_jerk_g_per_s, cost
        );
    }
    if let Some(w) = r.psd_window_s.filter(|w| *w < 2.0) {
        outln!(
            "BL PSD over 4–10 Hz with a {w:.3} s force window: the record is shorter than the 2 s default"
        );
    }
}
