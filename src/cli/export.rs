//! `lgnc export FILE NAME --to spice|json [--set p=v…] [-o OUT]`: a network
//! flattened to its elements, as the SPICE netlist of its electrical analogue
//! or as a JSON graph of elements between named nodes.

use std::path::PathBuf;

use super::{CompileArgs, Reporter, EXIT_INPUT, EXIT_OK, EXIT_USAGE};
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
    let reporter = Reporter::new(&args.compile);
    if !args.file.is_file() {
        eprintln!("error: cannot read `{}`: no such file", args.file.display());
        return EXIT_USAGE;
    }
    let compilation = crate::compile_paths(std::slice::from_ref(&args.file));
    // E0300 concerns targets, which are not exported.
    let blocking = super::output::errors_except_pr(&compilation);
    if !blocking.is_empty() {
        reporter.emit(&blocking, &compilation.sources);
        return EXIT_INPUT;
    }
    let model = &compilation.model;
    let name = &args.name;
    let Some(id) = model.find(name) else {
        eprintln!("error: no network named `{name}` in the file");
        return EXIT_INPUT;
    };
    let params = match &model.item(id).def {
        ItemDef::Network(n) => &n.params,
        ItemDef::Target(_) => {
            eprintln!("error: `{name}` is a target, not a network; synthesise a network from it first (`lgnc synth`)");
            return EXIT_INPUT;
        }
        other => {
            eprintln!(
                "error: `{name}` is a {}, not a network",
                other.kind().noun()
            );
            return EXIT_INPUT;
        }
    };
    let values = match super::admittance::bind_sets(params, &args.sets) {
        Ok(v) => v,
        Err(msg) => {
            eprintln!("error: {msg}");
            return EXIT_INPUT;
        }
    };
    let result = match args.to {
        ExportFormat::Spice => export::flatten(model, id, &values).and_then(|graph| {
            let mut opts = spice::options(model, id, &values)?;
            opts.source = Some(args.file.display().to_string());
            if args.no_scale {
                opts.scale_exponent = 0;
            }
            Ok(spice::render(&graph, &opts))
        }),
        ExportFormat::Json => export::flatten(model, id, &values).map(|g| g.to_json() + "\n"),
    };
    let text = match result {
        Ok(t) => t,
        Err(NetError::Nonlinear { .. }) => {
            eprintln!("error: `{name}` contains a nonlinear element (orifice or gas spring); only springs, dampers, inerters and levers have a linear electrical analogue");
            return EXIT_INPUT;
        }
        Err(NetError::Unbound { name: p }) => {
            eprintln!(
                "error: parameter `{p}` of `{name}` has no value; give it with --set {p}=VALUE"
            );
            return EXIT_INPUT;
        }
        Err(NetError::NotFinite { .. }) => {
            eprintln!(
                "error: an element value of `{name}` is not finite at these parameter values"
            );
            return EXIT_INPUT;
        }
        Err(e) => {
            eprintln!("error: `{name}` could not be exported: {e:?}");
            return EXIT_INPUT;
        }
    };
    match &args.output {
        Some(path) => {
            if let Err(e) = crate::fmt::write_atomically(path, &text) {
                eprintln!("error: cannot write `{}`: {e}", path.display());
                return EXIT_USAGE;
            }
        }
        None => print!("{text}"),
    }
    EXIT_OK
}
