//! `lgnc export FILE NAME --to spice|json [--set p=v…] [-o OUT]`: a network
//! flattened to its elements, as the SPICE netlist of its electrical analogue
//! or as a JSON graph of elements between named nodes.

use std::path::PathBuf;

use super::{CompileArgs, Face, EXIT_INPUT, EXIT_OK};
use crate::diag::Diagnostic;
use crate::driver::errors::{self, Failure};
use crate::driver::{self, Want};
use crate::export::{self, spice};
use crate::model::ItemDef;
use crate::network::NetError;

/// What to export to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ExportFormat {
    /// A SPICE netlist of the electrical analogue (force ↔ current, velocity ↔ voltage).
    Spice,
    /// The flattened network as JSON: terminals and edges between named nodes.
    Json,
}

/// Arguments of `lgnc export`.
#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    /// The file defining the network.
    pub file: PathBuf,
    /// The network to export.
    pub name: String,
    /// The output format.
    #[arg(long, value_enum)]
    pub to: ExportFormat,
    /// Parameter values: `--set c1=411,b1=4963kg` (bare numbers are SI).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub sets: Vec<String>,
    /// SPICE: the plain analogue (L = 1/k, R = 1/c, C = b) even when the
    /// admittance is large enough that the netlist would be scaled by a power
    /// of ten for accuracy (see the netlist header).
    #[arg(long)]
    pub no_scale: bool,
    /// Write to this file (whole or not at all) instead of stdout.
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    pub output: Option<PathBuf>,
    #[command(flatten)]
    pub compile: CompileArgs,
}

/// Runs `lgnc export`.
pub fn run(args: ExportArgs) -> u8 {
    let mut face = Face::new(&args.compile, args.to == ExportFormat::Json);
    let code = execute(&args, &mut face);
    face.finish(code)
}

fn execute(args: &ExportArgs, face: &mut Face) -> u8 {
    if let Err(f) = errors::require_file(&args.file) {
        return face.fail_unlocated(f);
    }
    let mut c = crate::compile_paths(std::slice::from_ref(&args.file));
    // E0300 concerns targets, which are not exported.
    let shown = super::output::except_pr(&c);
    face.report(&shown, &c.sources);
    if super::output::has_errors(&shown) {
        return EXIT_INPUT;
    }
    let model = &c.model;
    let b = match driver::bind_item(model, &mut c.sources, &args.name, Want::NETWORK, &args.sets) {
        Ok(b) => b,
        Err(f) => {
            let f = match model.find(&args.name).map(|id| &model.item(id).def) {
                Some(ItemDef::Target(_)) => Failure::new(
                    f.diagnostic.with_hint(
                        "a target has no elements to export; synthesise a network from it first (`lgnc synth`)",
                    ),
                    f.exit,
                ),
                _ => f,
            };
            return face.fail(f, &c.sources);
        }
    };
    // `Want::NETWORK` found a network; a target never reaches here.
    let Some(net) = b.what.network() else {
        return face.fail(
            driver::lookup::not_bindable(model, b.id, &args.name),
            &c.sources,
        );
    };
    let result = match args.to {
        ExportFormat::Spice => export::flatten(model, net, &b.values).and_then(|graph| {
            let mut opts = spice::options(model, net, &b.values)?;
            opts.source = Some(args.file.display().to_string());
            if args.no_scale {
                opts.scale_exponent = 0;
            }
            Ok(spice::render(&graph, &opts))
        }),
        ExportFormat::Json => {
            export::flatten(model, net, &b.values).map(|g| crate::render::json::pretty(&g))
        }
    };
    let text = match result {
        Ok(t) => t,
        Err(NetError::Nonlinear { span }) => {
            let d = Diagnostic::error(
                "E0756",
                format!("`{}` has no linear electrical analogue", args.name),
                span,
                "a nonlinear element (orifice or gas spring)",
            )
            .with_note(
                "only springs, dampers, inerters and levers have a linear electrical analogue",
            );
            return face.fail(Failure::input(d), &c.sources);
        }
        Err(e) => return face.fail(driver::analysis::net_failure(model, &b, &e), &c.sources),
    };
    match &args.output {
        Some(path) => {
            if let Err(e) = crate::render::write_file(path, &text) {
                return face.fail_unlocated(e.to_failure());
            }
        }
        None => out!("{text}"),
    }
    EXIT_OK
}
