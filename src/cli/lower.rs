//! `lgnc lower FILE NAME [--set p=v…] [--format json]`: the simulation form of
//! a network or target — b∞, d0 and a state space (A, B, C) for linear ones,
//! the force law for nonlinear ones.

use std::path::PathBuf;

use super::{CompileArgs, Face, OutputFormat, EXIT_INPUT, EXIT_OK};
use crate::compile_paths;
use crate::diag::Diagnostic;
use crate::driver::errors::{self, Failure};
use crate::driver::{self, Want};
use crate::lower::{force_law, state_space, LowerError};
use crate::model::ItemDef;

/// Arguments of `lgnc lower`.
#[derive(Debug, clap::Args)]
pub struct LowerArgs {
    /// The file defining the network or target.
    pub file: PathBuf,
    /// The network or target to lower.
    pub name: String,
    /// Parameter values: `--set c1=411,b1=4963kg`.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub sets: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = OutputFormat::Text)]
    pub format: OutputFormat,
    #[command(flatten)]
    pub compile: CompileArgs,
}

/// Runs `lgnc lower`.
pub fn run(args: LowerArgs) -> u8 {
    let mut face = Face::new(&args.compile, args.format == OutputFormat::Json);
    let code = execute(&args, &mut face);
    face.finish(code)
}

fn execute(args: &LowerArgs, face: &mut Face) -> u8 {
    if let Err(f) = errors::require_file(&args.file) {
        return face.fail_unlocated(f);
    }
    let mut c = compile_paths(std::slice::from_ref(&args.file));
    face.report(&c.diagnostics, &c.sources);
    if c.has_errors() {
        return EXIT_INPUT;
    }
    let model = &c.model;
    let b = match driver::bind_item(
        model,
        &mut c.sources,
        &args.name,
        Want::NET_OR_TARGET,
        &args.sets,
    ) {
        Ok(b) => b,
        Err(f) => return face.fail(f, &c.sources),
    };
    let bound = match b.all_values(model) {
        Ok(v) => v,
        Err(f) => return face.fail(f, &c.sources),
    };
    // Nonlinear networks lower to a force law.
    if let ItemDef::Network(n) = &model.item(b.id).def {
        if n.body.is_nonlinear(model) {
            let Some(law) = force_law(model, &n.body, &bound) else {
                let d = Diagnostic::error(
                    "E0758",
                    format!("`{}` cannot be lowered", args.name),
                    model.item(b.id).name_span,
                    "it joins nonlinear elements in series",
                )
                .with_note("only parallel combinations of nonlinear elements have a force law");
                return face.fail(Failure::input(d), &c.sources);
            };
            print_force_law(args, &law);
            return EXIT_OK;
        }
    }
    let q = match b.admittance(model) {
        Ok(q) => q.cancel(),
        Err(f) => return face.fail(f, &c.sources),
    };
    let ss = match state_space(&q) {
        Ok(ss) => ss,
        Err(e) => return face.fail(lower_failure(model, &b, &e), &c.sources),
    };
    match args.format {
        OutputFormat::Json => outln!(
            "{}",
            serde_json::json!({"name": args.name, "kind": "state_space", "binf": ss.binf, "d0": ss.d0, "a": ss.a, "b": ss.b, "c": ss.c})
        ),
        OutputFormat::Text => {
            outln!(
                "state space of `{}`: F = b∞ v̇ + d0 v + C x,  ẋ = A x + B v  (SI)",
                args.name
            );
            outln!("b∞ = {:.9e} kg", ss.binf);
            outln!("d0 = {:.9e} N·s/m", ss.d0);
            outln!("states: {}", ss.order());
            for (i, row) in ss.a.iter().enumerate() {
                let r: Vec<String> = row.iter().map(|x| format!("{x:>17.9e}")).collect();
                outln!("A[{i}] = [{}]", r.join(" "));
            }
            outln!(
                "B = [{}]",
                ss.b.iter()
                    .map(|x| format!("{x:.9e}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            outln!(
                "C = [{}]",
                ss.c.iter()
                    .map(|x| format!("{x:.9e}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
    }
    EXIT_OK
}

/// A lowering fact as a diagnostic at the item (E0758).
fn lower_failure(model: &crate::model::Model, b: &driver::Bound<'_>, e: &LowerError) -> Failure {
    let span = model.item(b.id).name_span;
    let title = format!("`{}` cannot be lowered", b.name);
    match e {
        LowerError::TooImproper { difference } => Failure::input(
            Diagnostic::error(
                "E0758",
                title,
                span,
                format!("deg N − deg D = {difference}"),
            )
            .with_note("more than an inerter at high frequency cannot be simulated"),
        ),
        LowerError::NotFinite => Failure::numeric(Diagnostic::error(
            "E0758",
            title,
            span,
            "the admittance has non-finite poles or coefficients",
        )),
        LowerError::Unstable { pole } => Failure::input(unstable_lowering(span, title, *pole)),
    }
}

/// E0758 for a state space with a right-half-plane pole.
fn unstable_lowering(
    span: crate::source::Span,
    title: String,
    pole: crate::algebra::C64,
) -> Diagnostic {
    Diagnostic::error(
        "E0758",
        title,
        span,
        format!("its state space has a pole in the right half-plane, at {}", crate::elaborate::pole_text(pole)),
    )
    .with_note("a passive network has none: its admittance's coefficients, formed from the element values, lost the digits that place its poles")
    .with_hint("simplify the network, or synthesise it by another method (`lgnc synth --method`)")
}

fn print_force_law(args: &LowerArgs, law: &crate::lower::ForceLaw) {
    match args.format {
        OutputFormat::Json => outln!(
            "{}",
            serde_json::json!({"name": args.name, "kind": "force_law", "terms": law.terms})
        ),
        OutputFormat::Text => {
            outln!(
                "force law of `{}` (x: stroke, v: stroke velocity, compression positive):",
                args.name
            );
            for t in &law.terms {
                outln!("  {}", term_text(t));
            }
        }
    }
}

fn term_text(t: &crate::lower::ForceTerm) -> String {
    use crate::lower::ForceTerm::*;
    match t {
        Spring { k } => format!("spring:     F = {k:.6e} · x"),
        Damper { c } => format!("damper:     F = {c:.6e} · v"),
        Inerter { b } => format!("inerter:    F = {b:.6e} · v̇"),
        Orifice { c0 } => format!("orifice:    F = {c0:.6e} · |v| v"),
        GasSpring { f0, gamma, stroke } => {
            format!("gas spring: F = {f0:.6e} · (1 − x/{stroke})^−{gamma}")
        }
        RecoilOrifice { cr } => format!("recoil:     F = {cr:.6e} · |v| v in extension (v < 0)"),
        Friction { ff } => format!("friction:   F = {ff:.6e} · tanh(v/v_ε), v_ε = 0.01 m/s"),
        SealFriction { mu } => {
            format!("seal:       F = {mu} · F_gas · tanh(v/v_ε), v_ε = 0.01 m/s")
        }
        BearingFriction { mu } => {
            format!("bearings:   F = {mu} · (N_upper + N_lower) · tanh(v/v_ε), v_ε = 0.01 m/s")
        }
    }
}
