//! `lgnc bode FILE NAME [NAME…]`: Bode diagrams (magnitude in dB of kg/s,
//! unwrapped phase in degrees, over Hz) of networks and targets of one file,
//! as an SVG plot (`-o`), a CSV table (`--csv`), a JSON document
//! (`--format json`) or, by default, a text summary on stdout.

use std::path::{Path, PathBuf};

use super::{CompileArgs, Face, OutputFormat, EXIT_INPUT, EXIT_NUMERIC, EXIT_OK, EXIT_USAGE};
use crate::algebra::Rational;
use crate::bode::{self, Bode};
use crate::compile_paths;
use crate::driver::errors::{self, Failure};
use crate::driver::{self, Want};
use crate::model::{ItemDef, ItemId, Model, ParamDef};

/// Arguments of `lgnc bode`.
#[derive(Debug, clap::Args)]
pub struct BodeArgs {
    /// The file defining the networks or targets.
    pub file: PathBuf,
    /// The networks or targets to plot, on one diagram.
    #[arg(required = true)]
    pub names: Vec<String>,
    /// Parameter values: `--set c1=411,b1=4963kg` (bare numbers are SI); each
    /// applies to every named item that has that parameter.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub sets: Vec<String>,
    /// Write the plot (SVG) here; without it a summary is printed instead.
    #[arg(short = 'o', long = "output", value_name = "FILE.svg")]
    pub output: Option<PathBuf>,
    /// Write the curves as CSV here.
    #[arg(long, value_name = "FILE.csv")]
    pub csv: Option<PathBuf>,
    /// Lowest frequency: `0.1Hz` (a bare number is Hz) [default: 0.1Hz].
    #[arg(long, value_name = "FREQ", conflicts_with = "auto")]
    pub from: Option<String>,
    /// Highest frequency: `100Hz` [default: 100Hz].
    #[arg(long, value_name = "FREQ", conflicts_with = "auto")]
    pub to: Option<String>,
    /// Choose the range from the poles and zeros: whole decades reaching at
    /// least one decade below the lowest and above the highest.
    #[arg(long)]
    pub auto: bool,
    /// Grid density.
    #[arg(long, value_name = "N", default_value_t = bode::DEFAULT_POINTS_PER_DECADE)]
    pub points_per_decade: usize,
    /// Output format of what is printed on stdout.
    #[arg(long, value_enum, default_value_t = OutputFormat::Text)]
    pub format: OutputFormat,
    #[command(flatten)]
    pub compile: CompileArgs,
}

/// Runs `lgnc bode`.
pub fn run(args: BodeArgs) -> u8 {
    let mut face = Face::new(&args.compile, args.format == OutputFormat::Json);
    let code = match execute(&args, &mut face) {
        Ok(()) => EXIT_OK,
        Err(code) => code,
    };
    face.finish(code)
}

fn fail(code: u8, msg: impl std::fmt::Display) -> u8 {
    super::output::fail(code, msg)
}

fn execute(args: &BodeArgs, face: &mut Face) -> Result<(), u8> {
    crate::driver::errors::require_file(&args.file).map_err(super::output::raise)?;
    if !(1..=100_000).contains(&args.points_per_decade) {
        return Err(fail(
            EXIT_USAGE,
            "--points-per-decade must be between 1 and 100000",
        ));
    }
    for (i, n) in args.names.iter().enumerate() {
        if args.names[..i].contains(n) {
            return Err(fail(EXIT_USAGE, format!("`{n}` is named twice")));
        }
    }
    let explicit = |s: &Option<String>, what: &str, default: f64| -> Result<f64, u8> {
        match s {
            None => Ok(default),
            Some(t) => parse_frequency(t).map_err(|m| fail(EXIT_USAGE, format!("--{what}: {m}"))),
        }
    };
    let mut c = compile_paths(std::slice::from_ref(&args.file));
    let shown = super::output::except_pr(&c);
    face.report(&shown, &c.sources);
    if super::output::has_errors(&shown) {
        return Err(EXIT_INPUT);
    }
    let model = &c.model;
    let sets = split_sets(&args.sets);
    let mut found = Vec::new();
    for name in &args.names {
        let id = driver::find_item(model, name, Want::NET_OR_TARGET)
            .map_err(|f| face.fail(f, &c.sources))?;
        found.push(params_of(model, id));
    }
    let has = |params: &[ParamDef], set: &str| params.iter().any(|p| p.name == set_name(set));
    if let Some(set) = sets
        .iter()
        .find(|set| !found.iter().any(|params| has(params, set)))
    {
        let mut names: Vec<&str> = found
            .iter()
            .flat_map(|params| params.iter().map(|p| p.name.as_str()))
            .collect();
        names.sort_unstable();
        names.dedup();
        let mut d = errors::unlocated(
            "E0753",
            &format!("no parameter named `{}`", set_name(set)),
            format!(
                "--set {}: none of the named items has such a parameter",
                set_name(set)
            ),
        )
        .with_note(format!(
            "parameters: {}",
            if names.is_empty() {
                "none".to_string()
            } else {
                names.join(", ")
            }
        ));
        if let Some(s) = crate::diag::did_you_mean(set_name(set), names.iter().copied()) {
            d = d.with_hint(format!("did you mean `{s}`?"));
        }
        return Err(face.fail_unlocated(Failure::usage(d)));
    }
    let mut items: Vec<(String, Rational, Option<crate::export::Graph>)> = Vec::new();
    for (name, params) in args.names.iter().zip(&found) {
        let mine: Vec<String> = sets.iter().filter(|s| has(params, s)).cloned().collect();
        let bound = driver::bind_item(model, &mut c.sources, name, Want::NET_OR_TARGET, &mine)
            .map_err(|f| face.fail(f, &c.sources))?;
        let q = bound
            .admittance(model)
            .map_err(|f| face.fail(f, &c.sources))?;
        // A network's values come from its own nodal analysis (exact to
        // the element values); a target's from its rational as written.
        let graph = bound
            .what
            .network()
            .and_then(|n| crate::export::flatten(model, n, &bound.values).ok());
        items.push((name.clone(), q, graph));
    }
    let (from, to) = if args.auto {
        bode::auto_range(items.iter().map(|(_, q, _)| q))
    } else {
        (
            explicit(&args.from, "from", bode::DEFAULT_RANGE_HZ.0)?,
            explicit(&args.to, "to", bode::DEFAULT_RANGE_HZ.1)?,
        )
    };
    if from >= to {
        return Err(fail(
            EXIT_USAGE,
            format!("the range is empty: --from {from} Hz is not below --to {to} Hz"),
        ));
    }
    let grid = bode::log_grid(from, to, args.points_per_decade);
    let diagram = Bode::with_graphs(grid, &items);
    if diagram
        .series
        .iter()
        .any(|s| s.phase_deg.iter().any(|p| !p.is_finite()))
    {
        return Err(fail(
            EXIT_NUMERIC,
            "the frequency response is not finite on the grid (a pole on the imaginary axis?)",
        ));
    }

    if let Some(path) = &args.output {
        let title = format!(
            "Admittance Bode diagram — {}",
            args.file
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default()
        );
        let svg =
            crate::render::bode::render_svg(&diagram, &title).map_err(|m| fail(EXIT_NUMERIC, m))?;
        write(path, &svg)?;
    }
    if let Some(path) = &args.csv {
        write(path, &crate::render::bode_data::bode_csv(&diagram))?;
    }
    match args.format {
        OutputFormat::Json => {
            let s = serde_json::to_string_pretty(&crate::render::bode_data::bode_json(&diagram))
                .map_err(|e| fail(EXIT_USAGE, e))?;
            outln!("{s}");
        }
        OutputFormat::Text => {
            if args.output.is_none() {
                out!("{}", summary(&diagram));
            } else {
                for p in [&args.output, &args.csv].into_iter().flatten() {
                    outln!("wrote {}", p.display());
                }
            }
        }
    }
    Ok(())
}

fn write(path: &Path, text: &str) -> Result<(), u8> {
    crate::render::write_file(path, text).map_err(|e| super::output::raise(e.to_failure()))
}

/// The parameters of a network or target.
fn params_of(model: &Model, id: ItemId) -> &[ParamDef] {
    match &model.item(id).def {
        ItemDef::Network(n) => &n.params,
        ItemDef::Target(t) => &t.params,
        _ => &[],
    }
}

/// Splits `--set` arguments into single `name=value` assignments (at commas
/// outside brackets).
fn split_sets(args: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    for arg in args {
        let mut depth = 0i32;
        let mut start = 0;
        for (i, c) in arg.char_indices() {
            match c {
                '(' | '[' => depth += 1,
                ')' | ']' => depth -= 1,
                ',' if depth == 0 => {
                    out.push(arg[start..i].to_string());
                    start = i + 1;
                }
                _ => {}
            }
        }
        out.push(arg[start..].to_string());
    }
    out.retain(|s| !s.trim().is_empty());
    out
}

fn set_name(s: &str) -> &str {
    s.split('=').next().unwrap_or(s).trim()
}

/// `0.1Hz`, `0.1 Hz`, `2kHz`, `500mHz` or a bare number (Hz).
pub(crate) fn parse_frequency(text: &str) -> Result<f64, String> {
    let t = text.trim();
    let split = t
        .find(|c: char| c.is_ascii_alphabetic() && c != 'e' && c != 'E')
        .unwrap_or(t.len());
    let (num, unit) = t.split_at(split);
    let scale = match unit.trim() {
        "" | "Hz" => 1.0,
        "mHz" => 1e-3,
        "kHz" => 1e3,
        "MHz" => 1e6,
        u => return Err(format!("unknown unit `{u}` (give Hz, e.g. `0.1Hz`)")),
    };
    let v: f64 = num
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a frequency (e.g. `0.1Hz`)"))?;
    let v = v * scale;
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!("`{text}` must be a positive frequency"))
    }
}

/// The text summary: per curve, the magnitude and phase at each decade, the
/// extremes, and the natural frequencies of poles and zeros.
fn summary(b: &Bode) -> String {
    let f = &b.frequency_hz;
    let (f0, f1) = (f[0], f[f.len() - 1]);
    let mut s = format!(
        "Bode diagram, {} to {} Hz, {} points; each cell is magnitude (dB of kg/s) / phase (deg)\n\
         write the plot with -o FILE.svg, the curves with --csv FILE.csv\n\n",
        fmt_hz(f0),
        fmt_hz(f1),
        f.len()
    );
    let mut decades: Vec<f64> = Vec::new();
    let mut e = f0.log10().ceil() as i32;
    while 10f64.powi(e) <= f1 * (1.0 + 1e-12) {
        decades.push(10f64.powi(e));
        e += 1;
    }
    let width = b
        .series
        .iter()
        .map(|x| x.name.chars().count())
        .max()
        .unwrap_or(4)
        .max(7);
    s.push_str(&format!("{:width$}", "name"));
    for d in &decades {
        s.push_str(&format!("  {:>15}", format!("{} Hz", fmt_hz(*d))));
    }
    s.push_str(&format!(
        "  {:>20}  {:>20}\n",
        "min dB (at Hz)", "max dB (at Hz)"
    ));
    for x in &b.series {
        s.push_str(&format!("{:width$}", x.name));
        for d in &decades {
            let m = bode::interpolate(f, &x.magnitude_db, *d).unwrap_or(f64::NAN);
            let p = bode::interpolate(f, &x.phase_deg, *d).unwrap_or(f64::NAN);
            s.push_str(&format!("  {:>15}", format!("{m:.1} / {p:+.0}°")));
        }
        let ext = |better: fn(f64, f64) -> bool| {
            let mut k = 0;
            for (i, v) in x.magnitude_db.iter().enumerate() {
                if better(*v, x.magnitude_db[k]) {
                    k = i;
                }
            }
            format!("{:.1} ({})", x.magnitude_db[k], fmt_hz_short(f[k]))
        };
        s.push_str(&format!(
            "  {:>20}  {:>20}\n",
            ext(|a, b| a < b),
            ext(|a, b| a > b)
        ));
    }
    s.push('\n');
    for x in &b.series {
        let roots = |rs: &[bode::Root]| -> String {
            if rs.is_empty() {
                return "none".into();
            }
            rs.iter()
                .map(|r| {
                    if r.frequency_hz == 0.0 {
                        "0 Hz".to_string()
                    } else if r.s[1] != 0.0 {
                        // No "-0.000" for an undamped pair.
                        let z = if r.damping.abs() < 5e-4 {
                            0.0
                        } else {
                            r.damping
                        };
                        format!("{} Hz (ζ = {z:.3})", fmt_hz_short(r.frequency_hz))
                    } else {
                        format!("{} Hz (real)", fmt_hz_short(r.frequency_hz))
                    }
                })
                .collect::<Vec<_>>()
                .join(", ")
        };
        s.push_str(&format!(
            "{}: poles {}; zeros {}\n",
            x.name,
            roots(&x.poles),
            roots(&x.zeros)
        ));
    }
    s
}

fn fmt_hz(v: f64) -> String {
    let t = format!("{v:.6}");
    t.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn fmt_hz_short(v: f64) -> String {
    if v != 0.0 && !(1e-3..1e5).contains(&v.abs()) {
        format!("{v:.3e}")
    } else {
        format!("{v:.4}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frequencies_parse_with_units() {
        assert_eq!(parse_frequency("0.1Hz"), Ok(0.1));
        assert_eq!(parse_frequency("100 Hz"), Ok(100.0));
        assert_eq!(parse_frequency("2kHz"), Ok(2000.0));
        assert_eq!(parse_frequency("1e2"), Ok(100.0));
        assert!(parse_frequency("5 rad/s").is_err());
        assert!(parse_frequency("-1Hz").is_err());
    }

    #[test]
    fn sets_split_at_top_level_commas() {
        let s = split_sets(&["c1=411,b1=4963kg".into(), "k1=(1,2)".into()]);
        assert_eq!(s, ["c1=411", "b1=4963kg", "k1=(1,2)"]);
        assert_eq!(set_name(&s[1]), "b1");
    }
}
