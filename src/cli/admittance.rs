//! `lgnc admittance FILE NAME [--set p=v…]` and `lgnc admittance --expr EXPR`:
//! the rational admittance of a network or target, its poles and zeros, and
//! the positive-realness verdict with reasons.

use std::path::PathBuf;

use serde::Serialize;

use super::{CompileArgs, OutputFormat, Reporter, EXIT_INPUT, EXIT_OK, EXIT_USAGE};
use crate::algebra::{Poly, Rational, C64};
use crate::model::{ItemDef, ParamDef};
use crate::{compile_expr, compile_paths, network, pr, ExprMode, EXPR_ITEM};

/// Arguments of `lgnc admittance`.
#[derive(Debug, clap::Args)]
pub struct AdmittanceArgs {
    /// The file defining the network or target (optional with --expr).
    pub file: Option<PathBuf>,
    /// The network or target to analyse.
    pub name: Option<String>,
    /// Analyse an expression instead of a named item.
    #[arg(long, allow_hyphen_values = true)]
    pub expr: Option<String>,
    /// Parameter values: `--set c1=411,b1=4963kg` (bare numbers are SI).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub sets: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = OutputFormat::Text)]
    pub format: OutputFormat,
    #[command(flatten)]
    pub compile: CompileArgs,
}

/// The JSON result.
#[derive(Debug, Serialize)]
pub struct AdmittanceReport {
    pub name: String,
    /// Parameter values used, SI.
    pub parameters: Vec<(String, f64)>,
    /// Ascending coefficients; the denominator's leading coefficient is 1.
    pub numerator: Vec<f64>,
    pub denominator: Vec<f64>,
    pub poles: Vec<[f64; 2]>,
    pub zeros: Vec<[f64; 2]>,
    pub degree_difference: i64,
    pub positive_real: bool,
    pub reasons: Vec<String>,
    /// Frequencies (rad/s) where Re Q(jω) touches zero.
    pub brune_points_rad_s: Vec<f64>,
    /// The admittance in the network's parameters (null for targets,
    /// parameterless networks, netlists and nonlinear networks).
    pub symbolic: Option<String>,
}

/// Runs `lgnc admittance`.
pub fn run(args: AdmittanceArgs) -> u8 {
    let reporter = Reporter::new(&args.compile);
    let (compilation, name, sets) = match (&args.expr, &args.file, &args.name) {
        (Some(expr), file, None) => (
            compile_expr(expr, file.clone(), ExprMode::Auto, &args.sets),
            EXPR_ITEM.to_string(),
            Vec::new(),
        ),
        (None, Some(file), Some(name)) => {
            if !file.is_file() {
                eprintln!("error: cannot read `{}`: no such file", file.display());
                return EXIT_USAGE;
            }
            (
                compile_paths(std::slice::from_ref(file)),
                name.clone(),
                args.sets.clone(),
            )
        }
        _ => {
            eprintln!("error: give FILE NAME, or --expr EXPR (see `lgnc admittance --help`)");
            return EXIT_USAGE;
        }
    };
    // A target that is not positive-real is what this command reports on, not an input error.
    let blocking = super::output::errors_except_pr(&compilation);
    if !blocking.is_empty() {
        reporter.emit(&blocking, &compilation.sources);
        return EXIT_INPUT;
    }
    let model = &compilation.model;
    let Some(id) = model.find(&name) else {
        eprintln!("error: no network or target named `{name}` in the file");
        return EXIT_INPUT;
    };
    let params: &[ParamDef] = match &model.item(id).def {
        ItemDef::Network(n) => &n.params,
        ItemDef::Target(t) => &t.params,
        other => {
            eprintln!(
                "error: `{name}` is a {}, not a network or target",
                other.kind().keyword()
            );
            return EXIT_INPUT;
        }
    };
    let values = match bind_sets(params, &sets) {
        Ok(v) => v,
        Err(msg) => {
            eprintln!("error: {msg}");
            return EXIT_INPUT;
        }
    };
    let q = match &model.item(id).def {
        ItemDef::Network(_) => network::network_admittance(model, id, &values),
        ItemDef::Target(t) => network::target_rational(t, &values),
        _ => return EXIT_INPUT,
    };
    let q = match q {
        Ok(q) => q.cancel().monic(),
        Err(network::NetError::Unbound { name: p }) => {
            eprintln!(
                "error: parameter `{p}` of `{name}` has no value; give it with --set {p}=VALUE"
            );
            return EXIT_INPUT;
        }
        Err(network::NetError::Nonlinear { .. }) => {
            eprintln!("error: `{name}` contains a nonlinear element (orifice or gas spring): its force law is nonlinear, so it has no admittance");
            return EXIT_INPUT;
        }
        Err(e) => {
            eprintln!("error: the admittance of `{name}` could not be formed: {e:?}");
            return super::EXIT_NUMERIC;
        }
    };
    let bound = network::bind(params, &values).unwrap_or_default();
    let mut report = build_report(&name, params, &bound, &q);
    if matches!(model.item(id).def, ItemDef::Network(_)) && !params.is_empty() {
        report.symbolic = network::symbolic_admittance(model, id).map(|s| s.text());
    }
    match args.format {
        OutputFormat::Json => match serde_json::to_string_pretty(&report) {
            Ok(s) => println!("{s}"),
            Err(e) => {
                eprintln!("error: {e}");
                return EXIT_USAGE;
            }
        },
        OutputFormat::Text => print!("{}", render_text(&report, &q)),
    }
    EXIT_OK
}

/// Matches `--set` assignments to parameters (values in SI, dimensions checked).
pub(crate) fn bind_sets(params: &[ParamDef], sets: &[String]) -> Result<Vec<Option<f64>>, String> {
    let mut sources = crate::source::SourceMap::new();
    let assignments = super::parse_sets(&mut sources, sets).map_err(|d| {
        d.first()
            .map(|x| format!("--set: {}", x.primary.message))
            .unwrap_or_else(|| "invalid --set".to_string())
    })?;
    let mut values = vec![None; params.len()];
    for a in assignments {
        let Some(i) = params.iter().position(|p| p.name == a.name.name) else {
            let names: Vec<&str> = params.iter().map(|p| p.name.as_str()).collect();
            return Err(format!(
                "--set {}: no such parameter (parameters: {})",
                a.name.name,
                names.join(", ")
            ));
        };
        let (v, dim) = super::sets::constant_value(&a.value)
            .map_err(|m| format!("--set {}: {m}", a.name.name))?;
        if let Some(d) = dim {
            if d != params[i].dim {
                return Err(format!(
                    "--set {}: expected {}, found {}",
                    a.name.name,
                    crate::units::describe(params[i].dim),
                    crate::units::describe(d)
                ));
            }
        }
        if !v.is_finite() {
            return Err(format!("--set {}: the value is not finite", a.name.name));
        }
        values[i] = Some(v);
    }
    Ok(values)
}

fn build_report(name: &str, params: &[ParamDef], bound: &[f64], q: &Rational) -> AdmittanceReport {
    let pr = pr::certify(q);
    let (positive_real, reasons, brune) = match &pr {
        Ok(c) => (true, c.reasons.clone(), c.brune_points.clone()),
        Err(e) => {
            let (label, note) = pr::describe(e);
            let mut r = vec![format!("not positive-real: {label}"), note];
            if let Some(cause) = pr::structural_cause(q) {
                if &cause != e {
                    r.push(pr::describe(&cause).1);
                }
            }
            (false, r, Vec::new())
        }
    };
    let pair = |z: &C64| [z.re, z.im];
    AdmittanceReport {
        name: name.to_string(),
        parameters: params
            .iter()
            .zip(bound)
            .map(|(p, v)| (p.name.clone(), *v))
            .collect(),
        numerator: q.num.coeffs().to_vec(),
        denominator: q.den.coeffs().to_vec(),
        poles: q.poles().iter().map(pair).collect(),
        zeros: q.zeros().iter().map(pair).collect(),
        degree_difference: q.degree_difference(),
        positive_real,
        reasons,
        brune_points_rad_s: brune,
        symbolic: None,
    }
}

fn poly_text(p: &Poly) -> String {
    let mut terms = Vec::new();
    for (i, c) in p.coeffs().iter().enumerate().rev() {
        if *c == 0.0 {
            continue;
        }
        let mag = format!("{:.6e}", c.abs());
        let term = match i {
            0 => mag,
            1 => format!("{mag} s"),
            _ => format!("{mag} s^{i}"),
        };
        let sign = if *c < 0.0 { "-" } else { "+" };
        terms.push((sign, term));
    }
    let mut out = String::new();
    for (k, (sign, t)) in terms.iter().enumerate() {
        if k == 0 {
            if *sign == "-" {
                out.push('-');
            }
        } else {
            out.push_str(&format!(" {sign} "));
        }
        out.push_str(t);
    }
    if out.is_empty() {
        "0".to_string()
    } else {
        out
    }
}

fn root_line(z: &C64) -> String {
    let tau = 2.0 * std::f64::consts::PI;
    if z.im == 0.0 {
        format!("s = {:.6e}", z.re)
    } else {
        let wn = z.norm();
        let zeta = -z.re / wn;
        format!(
            "s = {:.6e} ± {:.6e}j   ({:.4} Hz, ζ = {:.4})",
            z.re,
            z.im.abs(),
            wn / tau,
            zeta
        )
    }
}

fn render_text(r: &AdmittanceReport, q: &Rational) -> String {
    let mut s = String::new();
    s.push_str(&format!("admittance of `{}`", r.name));
    if !r.parameters.is_empty() {
        let p: Vec<String> = r
            .parameters
            .iter()
            .map(|(n, v)| format!("{n} = {v}"))
            .collect();
        s.push_str(&format!(" with {} (SI)", p.join(", ")));
    }
    s.push_str("\n\n");
    if let Some(sym) = &r.symbolic {
        s.push_str(&format!("Q(s) = {sym}\n\n"));
    }
    s.push_str(&format!(
        "Q(s) = N(s) / D(s)  [N·s/m]\n  N(s) = {}\n  D(s) = {}\n",
        poly_text(&q.num),
        poly_text(&q.den)
    ));
    let kind = match r.degree_difference {
        1 => "improper: an inerter term b∞ s at high frequency",
        0 => "proper",
        _ => "strictly proper",
    };
    s.push_str(&format!(
        "degree difference: {} ({kind})\n",
        r.degree_difference
    ));
    let list = |title: &str, roots: &[C64]| {
        let mut t = format!("{title}:\n");
        let mut shown = Vec::new();
        for z in roots {
            if z.im < 0.0 {
                continue;
            }
            shown.push(format!("  {}", root_line(z)));
        }
        if shown.is_empty() {
            t.push_str("  none\n");
        } else {
            t.push_str(&shown.join("\n"));
            t.push('\n');
        }
        t
    };
    s.push_str(&list("poles", &q.poles()));
    s.push_str(&list("zeros", &q.zeros()));
    s.push_str(&format!(
        "positive-real: {}\n",
        if r.positive_real { "yes" } else { "no" }
    ));
    for reason in &r.reasons {
        s.push_str(&format!("  - {reason}\n"));
    }
    s
}
