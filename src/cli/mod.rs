//! The command line: clap definitions and one module per subcommand.
//!
//! Each subcommand is a face: clap arguments → the driver → output → exit
//! code. Diagnostics go through [`output::Face`] (terminal text or one JSON
//! document); results are written with `out!`/`outln!`.
//!
//! Exit codes: 0 success, 1 the input has errors, 2 usage or I/O error,
//! 3 numerical failure.

/// Writes result text (see [`output::write_out`]), like `print!`.
macro_rules! out {
    ($($t:tt)*) => { $crate::cli::output::write_out(format_args!($($t)*)) };
}

/// Writes a line of result text, like `println!`.
macro_rules! outln {
    () => { $crate::cli::output::write_out(format_args!("\n")) };
    ($($t:tt)*) => {
        $crate::cli::output::write_out(format_args!("{}\n", format_args!($($t)*)))
    };
}

mod admittance;
mod bode;
mod calibrate;
mod check;
mod cluster;
mod explain;
mod export;
mod format;
mod frf;
mod lower;
mod lsp;
mod merge;
mod modes;
pub mod output;
mod report;
mod shard;
mod sim;
mod study;
mod study_from;
mod synth;

use clap::{Parser, Subcommand, ValueEnum};

pub use crate::driver::errors::{EXIT_INPUT, EXIT_NUMERIC, EXIT_OK, EXIT_USAGE};
pub use output::Face;

/// lgnc — compiler and toolchain for .lgn landing-gear network models.
#[derive(Debug, Parser)]
#[command(name = "lgnc", version = VERSION, about, propagate_version = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// How diagnostics are printed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum MessageFormat {
    /// Rendered source excerpts with labels (stderr).
    #[default]
    Human,
    /// One JSON document with every diagnostic (stdout).
    Json,
}

/// Options shared by commands that compile input.
#[derive(Debug, Clone, clap::Args)]
pub struct CompileArgs {
    /// How to print diagnostics.
    #[arg(long, value_enum, default_value_t = MessageFormat::Human)]
    pub message_format: MessageFormat,
    /// Colour diagnostics (auto: when stderr is a terminal and NO_COLOR is unset).
    #[arg(long, value_enum, default_value_t = ColourChoice::Auto)]
    pub color: ColourChoice,
}

/// How results are printed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum, Default)]
pub enum OutputFormat {
    /// A table for people.
    #[default]
    Text,
    /// One JSON document on stdout (SI units).
    Json,
}

/// Colour choice for human diagnostics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ColourChoice {
    Auto,
    Always,
    Never,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Parse, resolve and check files: units, dimensions, names, schemas.
    Check(check::CheckArgs),
    /// The rational admittance of a network or target: poles, zeros, PR verdict.
    Admittance(admittance::AdmittanceArgs),
    /// Bode diagrams (dB of kg/s and degrees over Hz) of networks and targets: SVG, CSV, JSON.
    Bode(bode::BodeArgs),
    /// The simulation form of a network: b∞, d0 and a state space, or a force law.
    Lower(lower::LowerArgs),
    /// Format files canonically (in place, or report with --check).
    Fmt(format::FmtArgs),
    /// Explain an error code, e.g. `lgnc explain E0200`.
    Explain(explain::ExplainArgs),
    /// Export a network: SPICE netlist of its electrical analogue
    Export(export::ExportArgs),
    /// Run a file's optimisation studies (Nelder–Mead, pattern search, multi-start) in parallel.
    Opt(study::StudyArgs),
    /// Run a file's grid studies (design of experiments) in parallel: tables, CSV, contour plots.
    Sweep(study::StudyArgs),
    /// Merge the JSON lines of `--shard K/N` runs into one result.
    Merge(merge::MergeArgs),
    /// Write the jobs that run a study's shards on a cluster (Slurm job array + merge).
    Cluster(cluster::ClusterArgs),
    /// Run the thesis study (examples/thesis) and write docs/thesis-reproduction.md.
    Report(report::ReportArgs),
    /// Modal analysis of an airframe or aircraft: modes, mass, CG, inertia.
    Modes(modes::ModesArgs),
    /// Run the language server on stdin/stdout (diagnostics, hover, definitions, formatting).
    Lsp(lsp::LspArgs),
    /// Simulate a touchdown: time series, energy budget, strut metrics, plots.
    Sim(sim::SimArgs),
    /// Vertical-acceleration FRFs at the stations for a force at the main-gear attachments.
    Frf(frf::FrfArgs),
    /// Synthesise a network of springs, dampers and inerters from a positive-real target.
    Synth(synth::SynthArgs),
}

/// `lgnc --version`: the version and the commit built from (`build.rs`).
const VERSION: &str = concat!(env!("CARGO_PKG_VERSION"), " (", env!("LGNC_COMMIT"), ")");

/// Runs a parsed command line and returns the exit code.
pub fn run(cli: Cli) -> u8 {
    match cli.command {
        Command::Check(a) => check::run(a),
        Command::Admittance(a) => admittance::run(a),
        Command::Bode(a) => bode::run(a),
        Command::Lower(a) => lower::run(a),
        Command::Fmt(a) => format::run(a),
        Command::Explain(a) => explain::run(a),
        Command::Export(a) => export::run(a),
        Command::Opt(a) => study::run(a, study::Mode::Opt),
        Command::Sweep(a) => study::run(a, study::Mode::Sweep),
        Command::Merge(a) => merge::run(a),
        Command::Cluster(a) => cluster::run(a),
        Command::Report(a) => report::run(a),
        Command::Modes(a) => modes::run(a),
        Command::Lsp(a) => lsp::run(a),
        Command::Sim(a) => sim::run(a),
        Command::Frf(a) => frf::run(a),
        Command::Synth(a) => synth::run(a),
    }
}
