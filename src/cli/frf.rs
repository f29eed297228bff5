//! `lgnc frf FILE [NAME]`: vertical-acceleration FRFs at the airframe's
//! stations for a vertical force shared equally by the main-gear
//! attachments (Section 4.2, Figure 4.3), with the rigid-airframe level of
//! Eq. 4.1 alongside; SVG (`-o`), CSV (`--csv`), JSON or a text summary.

use std::path::PathBuf;

use super::modes::{fail, load, run_analysis, target, AirframeArgs};
use super::{Face, OutputFormat, EXIT_INPUT, EXIT_OK, EXIT_USAGE};
use crate::airframe::frf;

/// Arguments of `lgnc frf`.
#[derive(Debug, clap::Args)]
pub struct FrfArgs {
    #[command(flatten)]
    pub common: AirframeArgs,
    /// Total vertical force, in N, split equally over the loaded attachments.
    #[arg(long, default_value_t = 4e5)]
    pub force: f64,
    /// The gear whose attachments are loaded [default: the mirrored (main) gear].
    #[arg(long)]
    pub gear: Option<String>,
    /// Highest frequency, e.g. `20Hz`.
    #[arg(long, default_value = "20Hz", value_name = "FREQ")]
    pub to: String,
    /// Number of frequencies from 0 to `--to`.
    #[arg(long, default_value_t = 801)]
    pub points: usize,
    /// Write the plot (SVG) here.
    #[arg(short = 'o', long = "output", value_name = "FILE.svg")]
    pub output: Option<PathBuf>,
    /// Write the curves as CSV here.
    #[arg(long, value_name = "FILE.csv")]
    pub csv: Option<PathBuf>,
    /// Output format of what is printed on stdout.
    #[arg(long, value_enum, default_value_t = OutputFormat::Text)]
    pub format: OutputFormat,
}

/// Runs `lgnc frf`.
pub fn run(args: FrfArgs) -> u8 {
    let mut face = Face::new(&args.common.compile, args.format == OutputFormat::Json);
    let code = match execute(&args, &mut face) {
        Ok(()) => EXIT_OK,
        Err(code) => code,
    };
    face.finish(code)
}

fn execute(args: &FrfArgs, face: &mut Face) -> Result<(), u8> {
    if !(args.force.is_finite() && args.force != 0.0) {
        return Err(fail(
            EXIT_USAGE,
            "--force must be a nonzero number of newtons",
        ));
    }
    if !(2..=1_000_000).contains(&args.points) {
        return Err(fail(EXIT_USAGE, "--points must be between 2 and 1000000"));
    }
    let to = super::bode::parse_frequency(&args.to)
        .map_err(|m| fail(EXIT_USAGE, format!("--to: {m}")))?;
    let compilation = load(&args.common, face)?;
    let t = target(&compilation.model, &args.common)?;
    let loaded: Vec<_> = match &args.gear {
        Some(g) => t
            .gears
            .iter()
            .filter(|(n, _)| {
                n == g
                    || n.strip_prefix(g.as_str())
                        .is_some_and(|r| r.starts_with('.'))
            })
            .collect(),
        None => t.gears.iter().filter(|(n, _)| n.contains('.')).collect(),
    };
    if loaded.is_empty() {
        return Err(fail(
            EXIT_INPUT,
            match &args.gear {
                Some(g) => format!("`{}` has no gear `{g}`", t.name),
                None => format!(
                    "`{}` has no mirrored (main) gear to load; name an aircraft, or give --gear",
                    t.name
                ),
            },
        ));
    }
    if t.airframe.stations.is_empty() {
        return Err(fail(EXIT_INPUT, format!("`{}` has no stations", t.name)));
    }
    let a = run_analysis(&t)?;
    let mut points: Vec<(String, [f64; 3], bool)> = t
        .airframe
        .stations
        .iter()
        .map(|s| (s.name.clone(), s.at_m, true))
        .collect();
    let ns = points.len();
    points.extend(loaded.iter().map(|(n, g)| (n.clone(), g.at, false)));
    let basis = a.basis(&points);
    let share = args.force / loaded.len() as f64;
    let forces: Vec<(usize, f64)> = (0..loaded.len()).map(|i| (ns + i, share)).collect();
    let stations: Vec<usize> = (0..ns).collect();
    let grid: Vec<f64> = (0..args.points)
        .map(|i| to * i as f64 / (args.points - 1) as f64)
        .collect();
    let r = frf::compute(&basis, &forces, &stations, &grid);
    // Eq. 4.1 with the model's own mass properties and the mean force station.
    let xf = loaded.iter().map(|(_, g)| g.at[0]).sum::<f64>() / loaded.len() as f64;
    let eq41: Vec<f64> = t
        .airframe
        .stations
        .iter()
        .map(|s| {
            frf::eq_4_1(
                args.force,
                a.mass_kg,
                a.cg[0],
                xf,
                a.inertia[1][1],
                s.at_m[0],
            )
        })
        .collect();
    let title = format!(
        "{}: vertical acceleration for {} kN at {} ({}, {} modes)",
        t.name,
        args.force / 1e3,
        loaded
            .iter()
            .map(|g| g.0.as_str())
            .collect::<Vec<_>>()
            .join(" + "),
        t.opts.config.as_deref().unwrap_or("no configuration"),
        basis.modes.len()
    );
    let write = |path: &PathBuf, text: String| {
        crate::render::write_file(path, text).map_err(|e| super::output::raise(e.to_failure()))
    };
    if let Some(p) = &args.output {
        write(p, crate::render::frf::frf_svg(&r, &title))?;
    }
    if let Some(p) = &args.csv {
        write(p, crate::render::frf::frf_csv(&r))?;
    }
    let peaks: Vec<(f64, f64)> = r
        .magnitude
        .iter()
        .map(|m| {
            let (k, v) =
                m.iter().enumerate().fold(
                    (0, 0.0),
                    |acc, (k, v)| if *v > acc.1 { (k, *v) } else { acc },
                );
            (grid[k], v)
        })
        .collect();
    match args.format {
        OutputFormat::Json => {
            let st: Vec<serde_json::Value> = (0..ns)
                .map(|i| {
                    serde_json::json!({
                        "name": r.stations[i],
                        "x": t.airframe.stations[i].at_m[0],
                        "rigid_m_s2": r.rigid[i],
                        "eq_4_1_m_s2": eq41[i],
                        "peak_m_s2": peaks[i].1,
                        "peak_hz": peaks[i].0,
                        "magnitude_m_s2": r.magnitude[i],
                    })
                })
                .collect();
            let doc = serde_json::json!({
                "item": t.name,
                "config": t.opts.config,
                "force_n": args.force,
                "loaded": loaded.iter().map(|g| g.0.clone()).collect::<Vec<_>>(),
                "frequency_hz": grid,
                "stations": st,
            });
            outln!("{}", serde_json::to_string_pretty(&doc).unwrap_or_default());
        }
        OutputFormat::Text => {
            outln!("{title}");
            outln!(
                "{:>10}  {:>7}  {:>12}  {:>12}  {:>12}  {:>9}",
                "station",
                "x (m)",
                "rigid m/s²",
                "Eq. 4.1",
                "peak m/s²",
                "at (Hz)"
            );
            for i in 0..ns {
                outln!(
                    "{:>10}  {:>7.2}  {:>12.3}  {:>12.3}  {:>12.3}  {:>9.2}",
                    r.stations[i],
                    t.airframe.stations[i].at_m[0],
                    r.rigid[i],
                    eq41[i],
                    peaks[i].1,
                    peaks[i].0
                );
            }
        }
    }
    Ok(())
}
