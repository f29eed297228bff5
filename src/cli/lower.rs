//! `lgnc lower FILE NAME [--set p=v…] [--format json]`: the simulation form of
//! a network or target — b∞, d0 and a state space (A, B, C) for linear ones,
//! the force law for nonlinear ones.

use std::path::PathBuf;

use super::{OutputFormat, EXIT_INPUT, EXIT_NUMERIC, EXIT_OK, EXIT_USAGE};
use crate::lower::{force_law, state_space, LowerError};
use crate::model::ItemDef;
use crate::{compile_paths, network};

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
}

/// Runs `lgnc lower`.
pub fn run(args: LowerArgs) -> u8 {
    if !args.file.is_file() {
        eprintln!("error: cannot read `{}`: no such file", args.file.display());
        return EXIT_USAGE;
    }
    let c = compile_paths(std::slice::from_ref(&args.file));
    if c.has_errors() {
        eprint!(
            "{}",
            crate::diag::render_human(&c.diagnostics, &c.sources, crate::diag::RenderStyle::Plain)
        );
        return EXIT_INPUT;
    }
    let Some(id) = c.model.find(&args.name) else {
        eprintln!("error: no network or target named `{}`", args.name);
        return EXIT_INPUT;
    };
    let params = match &c.model.item(id).def {
        ItemDef::Network(n) => &n.params,
        ItemDef::Target(t) => &t.params,
        _ => {
            eprintln!("error: `{}` is not a network or target", args.name);
            return EXIT_INPUT;
        }
    };
    let values = match super::admittance::bind_sets(params, &args.sets) {
        Ok(v) => v,
        Err(m) => {
            eprintln!("error: {m}");
            return EXIT_INPUT;
        }
    };
    let bound = match network::bind(params, &values) {
        Ok(b) => b,
        Err(network::NetError::Unbound { name }) => {
            eprintln!("error: parameter `{name}` has no value; give it with --set {name}=VALUE");
            return EXIT_INPUT;
        }
        Err(e) => {
            eprintln!("error: {e:?}");
            return EXIT_INPUT;
        }
    };
    // Nonlinear networks lower to a force law.
    if let ItemDef::Network(n) = &c.model.item(id).def {
        if n.body.is_nonlinear(&c.model) {
            return match force_law(&c.model, &n.body, &bound) {
                Some(law) => {
                    match args.format {
                        OutputFormat::Json => println!(
                            "{}",
                            serde_json::json!({"name": args.name, "kind": "force_law", "terms": law.terms})
                        ),
                        OutputFormat::Text => {
                            println!("force law of `{}` (x: stroke, v: stroke velocity, compression positive):", args.name);
                            for t in &law.terms {
                                println!("  {}", term_text(t));
                            }
                        }
                    }
                    EXIT_OK
                }
                None => {
                    eprintln!("error: `{}` joins nonlinear elements in series; only parallel combinations have a force law", args.name);
                    EXIT_INPUT
                }
            };
        }
    }
    let q = match &c.model.item(id).def {
        ItemDef::Network(_) => network::network_admittance(&c.model, id, &values),
        ItemDef::Target(t) => network::target_rational(t, &values),
        _ => return EXIT_INPUT,
    };
    let q = match q {
        Ok(q) => q.cancel(),
        Err(e) => {
            eprintln!("error: the admittance could not be formed: {e:?}");
            return EXIT_NUMERIC;
        }
    };
    let ss = match state_space(&q) {
        Ok(ss) => ss,
        Err(LowerError::TooImproper { difference }) => {
            eprintln!("error: deg N − deg D = {difference}: more than an inerter at high frequency cannot be simulated");
            return EXIT_INPUT;
        }
        Err(LowerError::NotFinite) => {
            eprintln!("error: the admittance has non-finite poles or coefficients");
            return EXIT_NUMERIC;
        }
    };
    match args.format {
        OutputFormat::Json => println!(
            "{}",
            serde_json::json!({"name": args.name, "kind": "state_space", "binf": ss.binf, "d0": ss.d0, "a": ss.a, "b": ss.b, "c": ss.c})
        ),
        OutputFormat::Text => {
            println!(
                "state space of `{}`: F = b∞ v̇ + d0 v + C x,  ẋ = A x + B v  (SI)",
                args.name
            );
            println!("b∞ = {:.9e} kg", ss.binf);
            println!("d0 = {:.9e} N·s/m", ss.d0);
            println!("states: {}", ss.order());
            for (i, row) in ss.a.iter().enumerate() {
                let r: Vec<String> = row.iter().map(|x| format!("{x:>17.9e}")).collect();
                println!("A[{i}] = [{}]", r.join(" "));
            }
            println!(
                "B = [{}]",
                ss.b.iter()
                    .map(|x| format!("{x:.9e}"))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            println!(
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
    }
}
