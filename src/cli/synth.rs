//! `lgnc synth FILE [NAME]` and `lgnc synth --expr EXPR`: certify the
//! target positive-real (E0300 as in `lgnc check`), synthesise a network,
//! re-derive its admittance with the network algebra and compare on the jω
//! axis (a mismatch is E0604, exit 3), then print or write the `.lgn` text.

use std::path::PathBuf;

use serde::Serialize;

use super::{CompileArgs, Face, EXIT_INPUT, EXIT_NUMERIC, EXIT_OK};
use crate::algebra::Poly;
use crate::driver::errors::{self, Failure};
use crate::driver::{self, lookup, Want};
use crate::model::ItemDef;
use crate::render::write_file;
use crate::synth::{self, Counts, ElementValue, Graph, Method, SynthParams};
use crate::{compile_expr, compile_paths, pr, ExprMode, EXPR_ITEM};

/// Synthesis methods on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum MethodArg {
    Auto,
    Foster,
    Cauer,
    Brune,
    BottDuffin,
}

/// Arguments of `lgnc synth`.
#[derive(Debug, clap::Args)]
pub struct SynthArgs {
    /// The file defining the target (optional with --expr).
    pub file: Option<PathBuf>,
    /// The target or network to realise (default: the file's only target).
    pub name: Option<String>,
    /// Synthesise an admittance expression in `s` instead (SI).
    #[arg(long, allow_hyphen_values = true)]
    pub expr: Option<String>,
    /// The method; auto takes the fewest elements of springs, dampers and inerters.
    #[arg(long, value_enum, default_value_t = MethodArg::Auto)]
    pub method: MethodArg,
    /// Allow levers (ideal transformers), needed by the Brune cycle.
    #[arg(long)]
    pub allow_levers: bool,
    /// Parameter values: `--set a=2,w1=3` (bare numbers are SI).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub sets: Vec<String>,
    /// Write the network's `.lgn` text to this file.
    #[arg(short = 'o', long = "output", value_name = "OUT.lgn")]
    pub output: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = super::OutputFormat::Text)]
    pub format: super::OutputFormat,
    /// Print the removal decisions and their tolerances (stderr).
    #[arg(long, short = 'v')]
    pub verbose: bool,
    #[command(flatten)]
    pub compile: CompileArgs,
}

/// The JSON result.
#[derive(Debug, Serialize)]
pub struct SynthReport {
    pub target: String,
    /// The network's `.lgn` text.
    pub network: String,
    /// The network's name in that text.
    pub name: String,
    pub method: String,
    pub counts: Counts,
    pub elements: Vec<ElementValue>,
    pub graph: Graph,
    pub max_relative_error: f64,
    pub verification_points: usize,
    /// The error at the target's pole and zero frequencies (0 when none).
    pub max_resonance_error: f64,
    pub resonance_points: usize,
    pub omega_range_rad_s: [f64; 2],
    pub steps: Vec<String>,
}

/// Runs `lgnc synth`.
pub fn run(args: SynthArgs) -> u8 {
    let mut face = Face::new(&args.compile, args.format == super::OutputFormat::Json);
    let code = execute(&args, &mut face);
    face.finish(code)
}

/// Compiles the file (or the expression) and the name asked for, if any.
fn load(args: &SynthArgs) -> Result<(crate::Compilation, Option<String>, Vec<String>), Failure> {
    match (&args.expr, &args.file, &args.name) {
        (Some(expr), file, None) => Ok((
            compile_expr(expr, file.clone(), ExprMode::Target, &args.sets),
            Some(EXPR_ITEM.to_string()),
            Vec::new(),
        )),
        (None, Some(file), name) => {
            errors::require_file(file)?;
            Ok((
                compile_paths(std::slice::from_ref(file)),
                name.clone(),
                args.sets.clone(),
            ))
        }
        _ => Err(errors::usage(
            "give FILE [NAME], or --expr EXPR (see `lgnc synth --help`)",
        )),
    }
}

fn execute(args: &SynthArgs, face: &mut Face) -> u8 {
    let (mut compilation, name, sets) = match load(args) {
        Ok(x) => x,
        Err(f) => return face.fail_unlocated(f),
    };
    face.report(&compilation.diagnostics, &compilation.sources);
    if compilation.has_errors() {
        return EXIT_INPUT;
    }
    let model = &compilation.model;
    let name = match name {
        Some(n) => n,
        None => match lookup::only_item(model, Want::TARGET, "a NAME") {
            Ok(id) => model.item(id).name.clone(),
            Err(f) => return face.fail(f, &compilation.sources),
        },
    };
    let b = match driver::bind_item(
        model,
        &mut compilation.sources,
        &name,
        Want::NET_OR_TARGET,
        &sets,
    ) {
        Ok(b) => b,
        Err(f) => return face.fail(f, &compilation.sources),
    };
    let id = b.id;
    let item = model.item(id);
    let span = match &item.def {
        ItemDef::Target(t) => t.expr_span,
        _ => item.name_span,
    };
    let q = match b.admittance(model) {
        Ok(q) => q,
        Err(f) => return face.fail(f, &compilation.sources),
    };
    let certificate = match pr::certify(&q) {
        Ok(c) => c,
        Err(e) => {
            let d = crate::driver::not_positive_real(&q, &e, span, item.name_span, &name);
            return face.fail(Failure::input(d), &compilation.sources);
        }
    };
    let params = SynthParams {
        method: match args.method {
            MethodArg::Auto => Method::Auto,
            MethodArg::Foster => Method::Foster,
            MethodArg::Cauer => Method::Cauer,
            MethodArg::Brune => Method::Brune,
            MethodArg::BottDuffin => Method::BottDuffin,
        },
        allow_levers: args.allow_levers,
        ..SynthParams::default()
    };
    let sources = &compilation.sources;
    let mut fail = |e: synth::SynthError| {
        let exit = if e.is_numerical() {
            EXIT_NUMERIC
        } else {
            EXIT_INPUT
        };
        face.fail(
            Failure::new(crate::driver::synth::synth_diagnostic(&e, span), exit),
            sources,
        )
    };
    let real = match synth::synthesise(&certificate, &params) {
        Ok(r) => r,
        Err(e) => return fail(e),
    };
    let check = match synth::verify(&real.tree, &certificate.q) {
        Ok(v) => v,
        Err(e) => return fail(e),
    };
    if args.verbose {
        for s in &real.steps {
            eprintln!("  step: {s}");
        }
    }
    if !check.passes(&params.tol) {
        let at_resonance = check.max_relative_error <= params.tol.verify;
        let (error, tolerance) = if at_resonance {
            (check.max_resonance_error, params.tol.resonance)
        } else {
            (check.max_relative_error, params.tol.verify)
        };
        return fail(synth::SynthError::Mismatch {
            error,
            tolerance,
            at_resonance,
        });
    }
    let at_peaks = if check.resonance_points == 0 {
        String::new()
    } else {
        format!(
            ", {:.2e} at the {} pole and zero frequencies",
            check.max_resonance_error, check.resonance_points
        )
    };
    let net_name = if name == EXPR_ITEM {
        "Synth".to_string()
    } else {
        format!("{name}Synth")
    };
    let counts = real.tree.counts();
    let target_text = if name == EXPR_ITEM {
        format!("`{}`", args.expr.as_deref().unwrap_or_default())
    } else {
        format!("`{name}`")
    };
    let doc = vec![
        format!(
            "Synthesised by `lgnc synth --method {}` ({}) from target {target_text}:",
            args_method_name(args.method),
            real.method
        ),
        format!(
            "Q(s) = ({}) / ({}) N*s/m.",
            poly_text(&certificate.q.num),
            poly_text(&certificate.q.den)
        ),
        format!(
            "{}; re-derived admittance within {:.2e} (relative) on {} points, {:.3e} to {:.3e} rad/s{}.",
            counts_text(&counts),
            check.max_relative_error,
            check.points,
            check.omega_min_rad_s,
            check.omega_max_rad_s,
            at_peaks
        ),
    ];
    let text = real.tree.to_lgn(&net_name, &doc);
    warn_unlowerable(face, &text, args.output.as_deref());
    if let Some(path) = &args.output {
        if let Err(e) = write_file(path, &text) {
            return face.fail_unlocated(e.to_failure());
        }
    }
    match args.format {
        super::OutputFormat::Json => {
            let report = SynthReport {
                target: name.clone(),
                network: text,
                name: net_name,
                method: real.method.to_string(),
                counts,
                elements: real.tree.elements(),
                graph: real.tree.graph(),
                max_relative_error: check.max_relative_error,
                verification_points: check.points,
                max_resonance_error: check.max_resonance_error,
                resonance_points: check.resonance_points,
                omega_range_rad_s: [check.omega_min_rad_s, check.omega_max_rad_s],
                steps: real.steps,
            };
            match serde_json::to_string_pretty(&report) {
                Ok(s) => outln!("{s}"),
                Err(e) => return face.fail_unlocated(errors::usage(e.to_string())),
            }
        }
        super::OutputFormat::Text => {
            outln!(
                "synthesised {target_text} by {}: {}",
                real.method,
                counts_text(&counts)
            );
            outln!(
                "verification: max relative error {:.3e} on {} points, {:.3e} to {:.3e} rad/s (tolerance {:.0e}){at_peaks}{}",
                check.max_relative_error,
                check.points,
                check.omega_min_rad_s,
                check.omega_max_rad_s,
                params.tol.verify,
                if check.resonance_points == 0 {
                    String::new()
                } else {
                    format!(" (tolerance {:.0e})", params.tol.resonance)
                }
            );
            if let Some(p) = &args.output {
                outln!("written to {}", p.display());
            } else {
                outln!();
                out!("{text}");
            }
        }
    }
    EXIT_OK
}

/// Checks the network written as `check` will (W0702): a realisation whose
/// state space rounding has made unstable is exact as an admittance but
/// cannot be simulated, which the user should hear now.
fn warn_unlowerable(face: &mut Face, text: &str, output: Option<&std::path::Path>) {
    let name = output.map_or("synthesised network".to_string(), |p| {
        p.display().to_string()
    });
    let c = crate::driver::compile_text(&name, text.to_string(), output.map(|p| p.to_path_buf()));
    let found: Vec<_> = c
        .diagnostics
        .into_iter()
        .filter(|d| d.code == "W0702")
        .collect();
    face.report(&found, &c.sources);
}

fn args_method_name(m: MethodArg) -> &'static str {
    match m {
        MethodArg::Auto => "auto",
        MethodArg::Foster => "foster",
        MethodArg::Cauer => "cauer",
        MethodArg::Brune => "brune",
        MethodArg::BottDuffin => "bott-duffin",
    }
}

/// "6 elements: 3 springs, 1 damper, 2 inerters" (and levers when present).
pub fn counts_text(c: &Counts) -> String {
    let plural = |n: usize, w: &str| {
        if n == 1 {
            format!("1 {w}")
        } else {
            format!("{n} {w}s")
        }
    };
    let mut s = format!(
        "{}: {}, {}, {}",
        plural(c.elements(), "element"),
        plural(c.springs, "spring"),
        plural(c.dampers, "damper"),
        plural(c.inerters, "inerter")
    );
    if c.levers > 0 {
        s.push_str(&format!(", and {}", plural(c.levers, "lever")));
    }
    s
}

fn poly_text(p: &Poly) -> String {
    let mut terms = Vec::new();
    for (i, c) in p.coeffs().iter().enumerate().rev() {
        if *c == 0.0 {
            continue;
        }
        terms.push(match i {
            0 => format!("{c:.6e}"),
            1 => format!("{c:.6e} s"),
            _ => format!("{c:.6e} s^{i}"),
        });
    }
    if terms.is_empty() {
        "0".to_string()
    } else {
        terms.join(" + ").replace("+ -", "- ")
    }
}
