//! `lgnc sim FILE [--study NAME] [--case NAME] [--tolerance 1e-3]
//! [--cutoff 100Hz] [--flexibility full|rigid|wings|wings+fuselage] [-o DIR]
//! [--format json]`: one touchdown simulation of a study.

use std::path::PathBuf;

use super::{OutputFormat, EXIT_INPUT, EXIT_NUMERIC, EXIT_OK, EXIT_USAGE};
use crate::model::{Flexibility, ItemDef};
use crate::sim::{self, output, SimError, SimOptions};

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
    /// Relative and absolute integration tolerance.
    #[arg(long)]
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
    /// Directory for timeseries.csv, metrics.json and the SVG plots.
    #[arg(short = 'o', long = "output")]
    pub output: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = OutputFormat::Text)]
    pub format: OutputFormat,
}

fn parse_with_unit(s: &str, unit: &str) -> Result<f64, String> {
    let t = s.trim();
    let t = t.strip_suffix(unit).unwrap_or(t).trim();
    t.parse::<f64>()
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| format!("`{s}` is not a number of {unit}"))
}

fn parse_hz(s: &str) -> Result<f64, String> {
    parse_with_unit(s, "Hz")
}

fn parse_s(s: &str) -> Result<f64, String> {
    parse_with_unit(s, "s")
}

fn parse_flexibility(s: &str) -> Result<Flexibility, String> {
    match s {
        "full" => Ok(Flexibility::Full),
        "rigid" => Ok(Flexibility::Rigid),
        "wings" => Ok(Flexibility::Wings),
        "wings+fuselage" => Ok(Flexibility::WingsAndFuselage),
        _ => Err(format!(
            "`{s}` is not one of full, rigid, wings, wings+fuselage"
        )),
    }
}

/// Runs `lgnc sim`.
pub fn run(args: SimArgs) -> u8 {
    if !args.file.is_file() {
        eprintln!("error: cannot read `{}`: no such file", args.file.display());
        return EXIT_USAGE;
    }
    let c = crate::compile_paths(std::slice::from_ref(&args.file));
    if c.has_errors() {
        eprint!(
            "{}",
            crate::diag::render_human(&c.diagnostics, &c.sources, crate::diag::RenderStyle::Plain)
        );
        return EXIT_INPUT;
    }
    let studies: Vec<_> = c
        .model
        .root_items()
        .filter(|(_, it)| matches!(it.def, ItemDef::Study(_)))
        .collect();
    let study = match &args.study {
        Some(name) => match c.model.find(name) {
            Some(id) if matches!(c.model.item(id).def, ItemDef::Study(_)) => id,
            _ => {
                eprintln!(
                    "error: no study named `{name}` in `{}`",
                    args.file.display()
                );
                return EXIT_INPUT;
            }
        },
        None => match studies.as_slice() {
            [(id, _)] => *id,
            [] => {
                eprintln!("error: `{}` defines no study", args.file.display());
                return EXIT_INPUT;
            }
            _ => {
                let names: Vec<&str> = studies.iter().map(|(_, it)| it.name.as_str()).collect();
                eprintln!(
                    "error: `{}` defines several studies ({}); choose one with --study",
                    args.file.display(),
                    names.join(", ")
                );
                return EXIT_INPUT;
            }
        },
    };
    let opts = SimOptions {
        case: args.case.clone(),
        tolerance: args.tolerance,
        cutoff_hz: args.cutoff,
        flexibility: args.flexibility,
        duration_s: args.duration,
        sample_hz: None,
        attachment_factor: None,
        stop_at_bottoming: false,
    };
    let result = sim::prepare(&c.model, study, &opts).and_then(|p| sim::run(&p).map(|r| (p, r)));
    let (p, r) = match result {
        Ok(x) => x,
        Err(SimError::Setup(m)) => {
            eprintln!("error: {m}");
            return EXIT_INPUT;
        }
        Err(SimError::Preload(e)) => {
            eprintln!("error: {e}");
            return EXIT_INPUT;
        }
        Err(SimError::Integration(e)) => {
            eprintln!("error: {e}");
            eprintln!("  = hint: a tighter --tolerance, or a strut that does not bottom, may help");
            return EXIT_NUMERIC;
        }
        Err(e @ SimError::Bottomed { .. }) => {
            eprintln!("error: {e}");
            return EXIT_NUMERIC;
        }
    };
    for w in &r.warnings {
        eprintln!("warning: {w}");
    }
    let mut metrics = output::metrics_json(&r, &p.case_name);
    metrics["preloads"] = preloads_json(&p.preloads);
    if let Some(dir) = &args.output {
        let mut files = vec![
            ("timeseries.csv".to_string(), output::timeseries_csv(&r)),
            (
                "metrics.json".to_string(),
                serde_json::to_string_pretty(&metrics).unwrap_or_default() + "\n",
            ),
        ];
        match output::plots(&r) {
            Ok(p) => files.extend(p),
            Err(e) => {
                eprintln!("error: {e}");
                return EXIT_NUMERIC;
            }
        }
        if let Err(e) = output::write_all(dir, &files) {
            eprintln!("error: cannot write to `{}`: {e}", dir.display());
            return EXIT_USAGE;
        }
    }
    match args.format {
        OutputFormat::Json => println!("{metrics}"),
        OutputFormat::Text => {
            print_text(&r, &p.case_name);
            print_preloads(&p.preloads);
        }
    }
    EXIT_OK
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
        println!(
            "preload of gear {}: {:.0} N (static strut load {:.0} N − {:.0} N/m × static stroke {:.4} m)",
            p.gear, p.preload_n, p.strut_load_n, p.static_stiffness_n_m, p.static_stroke_m
        );
    }
}

/// A stroke efficiency to four places, or `—` for a gear that did not stroke.
fn efficiency(eta: Option<f64>) -> String {
    eta.map_or_else(|| "—".to_string(), |e| format!("{e:.4}"))
}

fn print_text(r: &sim::SimResult, case: &str) {
    println!(
        "landing case {case}: {} s simulated, {} steps ({} rejected)",
        r.time_s.last().copied().unwrap_or(0.0),
        r.info.steps,
        r.info.rejected
    );
    println!(
        "{:<12} {:<5} {:>14} {:>14} {:>11} {:>10} {:>10}",
        "gear", "role", "peak force N", "peak strut N", "max stroke", "η_s", "angle deg"
    );
    for g in &r.gears {
        println!(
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
    println!("peak force (main gears summed): {:.0} N", r.peak_force_n);
    println!(
        "stroke efficiency (main gears): {}",
        efficiency(r.stroke_efficiency)
    );
    let e = &r.energy;
    println!("energy budget, J:");
    println!(
        "  initial kinetic        {:>14.1}   (sink energy {:.1})",
        e.kinetic_initial_j, e.sink_j
    );
    println!("  gravity and lift work  {:>14.1}", e.gravity_lift_work_j);
    println!("  = strut work           {:>14.1}", e.strut_work_j);
    println!("  + tyre work            {:>14.1}", e.tyre_work_j);
    println!("  + attachment springs   {:>14.1}", e.attachment_energy_j);
    println!("  + structural strain    {:>14.1}", e.strain_energy_j);
    println!(
        "  + structural damping   {:>14.1}",
        e.structural_dissipation_j
    );
    println!("  + kinetic left         {:>14.1}", e.kinetic_final_j);
    println!(
        "  residual               {:>14.3}   ({:.2e} of the sink energy)",
        e.residual_j, e.relative_residual
    );
    for (i, (name, a)) in r.stations.iter().enumerate() {
        let peak = a[2].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        print!(
            "station {name}: peak vertical acceleration {:.3} g",
            peak / 9.80665
        );
        if let Some((all, _)) = &r.comfort {
            let m = &all[i];
            print!(
                ", DRI {:.3}, seat {:.3} g, lumbar {:.3} g, BL PSD {:.4} g²/Hz, jerk {:.2} g/s",
                m.dri,
                m.peak_seat_accel_g,
                m.peak_lumbar_accel_g,
                m.bl_psd_g2_per_hz,
                m.avg_jerk_g_per_s
            );
        }
        println!();
    }
    if let (Some((_, m)), Some(cost)) = (&r.comfort, r.cost) {
        println!(
            "station means: DRI {:.3}, seat {:.3} g, lumbar {:.3} g, BL PSD {:.4} g²/Hz, jerk {:.2} g/s; cost (Eq. 3.36) {:.3}",
            m.dri, m.peak_seat_accel_g, m.peak_lumbar_accel_g, m.bl_psd_g2_per_hz, m.avg_jerk_g_per_s, cost
        );
    }
}
