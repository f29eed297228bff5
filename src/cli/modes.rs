//! `lgnc modes FILE [NAME]`: the modal analysis of an airframe or aircraft
//! (the aircraft's gear counted as point masses at the attachments): mode
//! table, mass, centre of gravity and inertia; JSON, a mode-shape SVG, and
//! a mesh-convergence check.

use std::path::PathBuf;

use super::{CompileArgs, Face, OutputFormat, EXIT_INPUT, EXIT_NUMERIC, EXIT_OK, EXIT_USAGE};
use crate::airframe::{self, analysis::Analysis, AirframeError, Options};
use crate::compile_paths;
use crate::driver::{self, Want};
use crate::model::{AircraftDef, AirframeDef, Flexibility, ItemDef, ItemId, Model};

/// How flexible the airframe is (Section 4.1.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FlexArg {
    Rigid,
    Wings,
    /// One spelling everywhere ([`Flexibility::name`]); the others accepted.
    #[value(
        name = "wings_and_fuselage",
        alias = "wings-and-fuselage",
        alias = "wings+fuselage",
        alias = "wings_fuselage"
    )]
    WingsAndFuselage,
    Full,
}

impl From<FlexArg> for Flexibility {
    fn from(f: FlexArg) -> Flexibility {
        match f {
            FlexArg::Rigid => Flexibility::Rigid,
            FlexArg::Wings => Flexibility::Wings,
            FlexArg::WingsAndFuselage => Flexibility::WingsAndFuselage,
            FlexArg::Full => Flexibility::Full,
        }
    }
}

/// Arguments shared by `lgnc modes` and `lgnc frf`.
#[derive(Debug, Clone, clap::Args)]
pub struct AirframeArgs {
    /// The file defining the airframe or aircraft.
    pub file: PathBuf,
    /// The aircraft or airframe [default: the file's first aircraft, else its first airframe].
    pub name: Option<String>,
    /// Mass configuration, e.g. OEM, MLM, MTOM [default: structure and fixed masses only].
    #[arg(long)]
    pub config: Option<String>,
    /// Keep modes up to this frequency, e.g. `100Hz`.
    #[arg(long, default_value = "100Hz", value_name = "FREQ")]
    pub cutoff: String,
    /// Which components may deform.
    #[arg(long, value_enum, default_value_t = FlexArg::Full)]
    pub flexibility: FlexArg,
    #[command(flatten)]
    pub compile: CompileArgs,
}

/// Arguments of `lgnc modes`.
#[derive(Debug, clap::Args)]
pub struct ModesArgs {
    #[command(flatten)]
    pub common: AirframeArgs,
    /// Output format of what is printed on stdout.
    #[arg(long, value_enum, default_value_t = OutputFormat::Text)]
    pub format: OutputFormat,
    /// Draw a mode shape (top and side views) into this SVG file.
    #[arg(long, value_name = "FILE.svg", requires = "mode")]
    pub svg: Option<PathBuf>,
    /// The mode to draw, 1 = the lowest flexible mode.
    #[arg(long, value_name = "N")]
    pub mode: Option<usize>,
    /// Also solve with every element halved and report the change of the
    /// first three modes (the method of Tables 3.12–3.15).
    #[arg(long)]
    pub convergence: bool,
}

pub(super) fn fail(code: u8, msg: impl std::fmt::Display) -> u8 {
    super::output::fail(code, msg)
}

/// The analysed item: its name, the airframe and the options to analyse it with.
pub(super) struct Target<'m> {
    pub name: String,
    pub airframe: &'m crate::model::AirframeDef,
    pub opts: Options,
    pub gears: Vec<(String, airframe::mass::ExtraMass)>,
}

/// Compiles the file and finds the aircraft or airframe.
pub(super) fn load(args: &AirframeArgs, face: &mut Face) -> Result<crate::Compilation, u8> {
    crate::driver::errors::require_file(&args.file).map_err(super::output::raise)?;
    let compilation = compile_paths(std::slice::from_ref(&args.file));
    let shown = super::output::except_pr(&compilation);
    face.report(&shown, &compilation.sources);
    if super::output::has_errors(&shown) {
        return Err(EXIT_INPUT);
    }
    Ok(compilation)
}

pub(super) fn target<'m>(model: &'m Model, args: &AirframeArgs) -> Result<Target<'m>, u8> {
    let cutoff_hz = super::bode::parse_frequency(&args.cutoff)
        .map_err(|m| fail(EXIT_USAGE, format!("--cutoff: {m}")))?;
    let pick = |want: fn(&ItemDef) -> bool| {
        model
            .root_items()
            .find(|(_, it)| want(&it.def))
            .map(|(id, _)| id)
    };
    let id: ItemId = match &args.name {
        Some(n) => driver::find_item(model, n, Want::AIRFRAME).map_err(super::output::raise)?,
        None => pick(|d| matches!(d, ItemDef::Aircraft(_)))
            .or_else(|| pick(|d| matches!(d, ItemDef::Airframe(_))))
            .ok_or_else(|| fail(EXIT_INPUT, "the file defines no aircraft or airframe"))?,
    };
    let item = model.item(id);
    let (af, gears) = if let Some(a) = model.id::<AircraftDef>(id) {
        (model.get(a).airframe, airframe::gear_points(model, a))
    } else if let Some(af) = model.id::<AirframeDef>(id) {
        (af, Vec::new())
    } else {
        return Err(fail(
            EXIT_INPUT,
            format!(
                "`{}` is a {}, not an aircraft or airframe",
                item.name,
                item.def.kind().noun()
            ),
        ));
    };
    let def = model.get(af);
    if def.modal.is_some() {
        return Err(fail(
            EXIT_INPUT,
            format!(
                "`{}` is given in modal form; there is no stick model to analyse",
                item.name
            ),
        ));
    }
    Ok(Target {
        name: item.name.clone(),
        airframe: def,
        opts: Options {
            config: args.config.clone(),
            cutoff_hz,
            flexibility: args.flexibility.into(),
            extra: gears.iter().map(|g| g.1.clone()).collect(),
            ..Options::default()
        },
        gears,
    })
}

pub(super) fn run_analysis(t: &Target<'_>) -> Result<Analysis, u8> {
    airframe::analyse(t.airframe, &t.opts).map_err(|e| {
        let code = match e {
            AirframeError::Numerical(_) => EXIT_NUMERIC,
            _ => EXIT_INPUT,
        };
        fail(code, e)
    })
}

/// Runs `lgnc modes`.
pub fn run(args: ModesArgs) -> u8 {
    let mut face = Face::new(&args.common.compile, args.format == OutputFormat::Json);
    let code = match execute(&args, &mut face) {
        Ok(()) => EXIT_OK,
        Err(code) => code,
    };
    face.finish(code)
}

fn execute(args: &ModesArgs, face: &mut Face) -> Result<(), u8> {
    let compilation = load(&args.common, face)?;
    let t = target(&compilation.model, &args.common)?;
    let a = run_analysis(&t)?;
    if let (Some(path), Some(n)) = (&args.svg, args.mode) {
        let Some(mode) = n.checked_sub(1).and_then(|i| a.modes.get(i)) else {
            return Err(fail(
                EXIT_USAGE,
                format!(
                    "--mode {n}: there are {} flexible modes below the cut-off",
                    a.modes.len()
                ),
            ));
        };
        let svg = crate::render::mode_shape::mode_shape(&a, mode, n);
        crate::render::write_file(path, svg).map_err(|e| super::output::raise(e.to_failure()))?;
    }
    let convergence = if args.convergence {
        let mut fine = t.opts.clone();
        fine.refine = 2;
        let b = airframe::analyse(t.airframe, &fine).map_err(|e| fail(EXIT_NUMERIC, e))?;
        Some(
            a.modes
                .iter()
                .zip(&b.modes)
                .take(3)
                .map(|(c, f)| (c.frequency_hz, f.frequency_hz))
                .collect::<Vec<_>>(),
        )
    } else {
        None
    };
    match args.format {
        OutputFormat::Json => outln!("{}", json(&t, &a, convergence.as_deref())),
        OutputFormat::Text => out!("{}", text(&t, &a, convergence.as_deref())),
    }
    Ok(())
}

fn json(t: &Target<'_>, a: &Analysis, conv: Option<&[(f64, f64)]>) -> String {
    let modes: Vec<serde_json::Value> = a
        .modes
        .iter()
        .map(|m| {
            serde_json::json!({
                "frequency_hz": m.frequency_hz,
                "description": m.description,
                "symmetric": m.class.symmetric,
            })
        })
        .collect();
    let breakdown: serde_json::Map<String, serde_json::Value> = a
        .breakdown
        .iter()
        .map(|(g, m)| (g.clone(), serde_json::json!(m)))
        .collect();
    let mut doc = serde_json::json!({
        "item": t.name,
        "config": t.opts.config,
        "flexibility": t.opts.flexibility.name(),
        "cutoff_hz": t.opts.cutoff_hz,
        "damping": a.damping,
        "mass": a.mass_kg,
        "cg": a.cg,
        "inertia": a.inertia,
        "fuel": a.loading.fuel_kg,
        "rigid_modes": a.rigid_modes,
        "modes": modes,
        "breakdown": breakdown,
    });
    if let Some(c) = conv {
        doc["convergence"] = serde_json::json!(c
            .iter()
            .map(|(a, b)| serde_json::json!({"frequency_hz": a, "refined_hz": b, "change_pct": 100.0 * (b - a) / a}))
            .collect::<Vec<_>>());
    }
    serde_json::to_string_pretty(&doc).unwrap_or_default()
}

fn text(t: &Target<'_>, a: &Analysis, conv: Option<&[(f64, f64)]>) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: configuration {}, flexibility {}, modes up to {} Hz, damping {}",
        t.name,
        t.opts.config.as_deref().unwrap_or("(none)"),
        t.opts.flexibility.name(),
        t.opts.cutoff_hz,
        a.damping
    );
    let _ = writeln!(
        s,
        "mass {:.1} kg (fuel {:.1} kg), CG ({:.3}, {:.3}, {:.3}) m",
        a.mass_kg, a.loading.fuel_kg, a.cg[0], a.cg[1], a.cg[2]
    );
    let _ = writeln!(s, "inertia about the CG (kg·m²):");
    for row in &a.inertia {
        let _ = writeln!(s, "  {:>13.5e} {:>13.5e} {:>13.5e}", row[0], row[1], row[2]);
    }
    if !t.gears.is_empty() {
        let _ = writeln!(
            s,
            "gear counted as point masses: {}",
            t.gears
                .iter()
                .map(|(n, g)| format!("{n} {:.1} kg", g.mass))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    if !a.breakdown.is_empty() {
        let parts: Vec<String> = a
            .breakdown
            .iter()
            .map(|(g, m)| format!("{g} {m:.1} kg"))
            .collect();
        let _ = writeln!(s, "mass breakdown: {}", parts.join(", "));
    }
    let _ = writeln!(s, "{:>4}  {:>9}  description", "mode", "f (Hz)");
    for (i, m) in a.modes.iter().enumerate() {
        let _ = writeln!(
            s,
            "{:>4}  {:>9.3}  {}",
            i + 1,
            m.frequency_hz,
            m.description
        );
    }
    if let Some(c) = conv {
        let _ = writeln!(s, "mesh convergence (every element halved):");
        for (i, (a, b)) in c.iter().enumerate() {
            let _ = writeln!(
                s,
                "  mode {}: {:.4} Hz -> {:.4} Hz ({:+.2} %)",
                i + 1,
                a,
                b,
                100.0 * (b - a) / a
            );
        }
    }
    s
}
