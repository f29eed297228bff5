//! `lgnc admittance FILE NAME [--set p=v…]` and `lgnc admittance --expr EXPR`:
//! the rational admittance of a network or target, its poles and zeros, and
//! the positive-realness verdict with reasons.

use std::path::PathBuf;

use serde::Serialize;

use super::{CompileArgs, Face, OutputFormat, EXIT_INPUT, EXIT_OK};
use crate::algebra::{Poly, Rational, Root, Shown, C64, DISPLAY_CANCEL_TOL};
use crate::driver::errors::{self, Failure};
use crate::driver::{self, Want};
use crate::model::ParamDef;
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
    /// Pole–zero pairs within `cancelled.tolerance` are cancelled, as in
    /// `poles` and `zeros`; the verdict is of the uncancelled function.
    pub numerator: Vec<f64>,
    pub denominator: Vec<f64>,
    /// What was cancelled for display.
    pub cancelled: Cancelled,
    pub poles: Vec<[f64; 2]>,
    pub zeros: Vec<[f64; 2]>,
    /// For each pole: an exact root of the denominator (with these `f64`
    /// coefficients) lies within this distance (rad/s).
    pub pole_bounds: Vec<f64>,
    /// For each zero, as `pole_bounds`.
    pub zero_bounds: Vec<f64>,
    pub degree_difference: i64,
    pub positive_real: bool,
    pub reasons: Vec<String>,
    /// Frequencies (rad/s) where Re Q(jω) touches zero.
    pub brune_points_rad_s: Vec<f64>,
    /// The admittance in the network's parameters (null for targets,
    /// parameterless networks, netlists and nonlinear networks).
    pub symbolic: Option<String>,
}

/// The pole–zero pairs cancelled for display ([`DISPLAY_CANCEL_TOL`]).
#[derive(Debug, Serialize)]
pub struct Cancelled {
    /// Pairs cancelled (a conjugate pair counts two).
    pub pairs: usize,
    /// The largest |p − z| / max(|p|, |z|) of a cancelled pair.
    pub largest_relative_distance: f64,
    /// The relative distance within which pairs are cancelled.
    pub tolerance: f64,
    /// The degree (of numerator or denominator, the higher) of the
    /// uncancelled function, which the verdict is of.
    pub exact_degree: usize,
}

/// Runs `lgnc admittance`.
pub fn run(args: AdmittanceArgs) -> u8 {
    let mut face = Face::new(&args.compile, args.format == OutputFormat::Json);
    let code = execute(&args, &mut face);
    face.finish(code)
}

/// Compiles the file (or the expression) and names the item to analyse,
/// with the `--set` text that applies to its parameters.
fn load(args: &AdmittanceArgs) -> Result<(crate::Compilation, String, Vec<String>), Failure> {
    match (&args.expr, &args.file, &args.name) {
        (Some(expr), file, None) => Ok((
            compile_expr(expr, file.clone(), ExprMode::Auto, &args.sets),
            EXPR_ITEM.to_string(),
            Vec::new(),
        )),
        (None, Some(file), Some(name)) => {
            errors::require_file(file)?;
            Ok((
                compile_paths(std::slice::from_ref(file)),
                name.clone(),
                args.sets.clone(),
            ))
        }
        _ => Err(errors::usage(
            "give FILE NAME, or --expr EXPR (see `lgnc admittance --help`)",
        )),
    }
}

fn execute(args: &AdmittanceArgs, face: &mut Face) -> u8 {
    let (mut c, name, sets) = match load(args) {
        Ok(x) => x,
        Err(f) => return face.fail_unlocated(f),
    };
    // A target that is not positive-real is what this command reports on, not an input error.
    let shown = super::output::except_pr(&c);
    face.report(&shown, &c.sources);
    if super::output::has_errors(&shown) {
        return EXIT_INPUT;
    }
    let model = &c.model;
    let b = match driver::bind_item(model, &mut c.sources, &name, Want::NET_OR_TARGET, &sets) {
        Ok(b) => b,
        Err(f) => return face.fail(f, &c.sources),
    };
    // The uncancelled function (common powers of s removed, an exact step;
    // made monic): what the certificate decides. Near pole–zero pairs are
    // cancelled only for display.
    let q = match b.admittance(model) {
        Ok(q) => q.reduce_s().monic(),
        Err(f) => return face.fail(f, &c.sources),
    };
    let bound = network::bind(b.params, &b.values).unwrap_or_default();
    let (mut report, shown) = build_report(&name, b.params, &bound, &q);
    if let (Some(n), false) = (b.what.network(), b.params.is_empty()) {
        report.symbolic = network::symbolic_admittance(model, n).map(|s| s.text());
    }
    match args.format {
        OutputFormat::Json => match serde_json::to_string_pretty(&report) {
            Ok(s) => outln!("{s}"),
            Err(e) => return face.fail_unlocated(errors::usage(e.to_string())),
        },
        OutputFormat::Text => out!("{}", render_text(&report, &shown.q)),
    }
    EXIT_OK
}

fn build_report(
    name: &str,
    params: &[ParamDef],
    bound: &[f64],
    q: &Rational,
) -> (AdmittanceReport, Shown) {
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
    let shown = pr::shown(q, pr.as_ref().ok());
    let (poles, zeros) = (&shown.poles, &shown.zeros);
    let pair = |r: &Root| [r.z.re, r.z.im];
    let report = AdmittanceReport {
        name: name.to_string(),
        parameters: params
            .iter()
            .zip(bound)
            .map(|(p, v)| (p.name.clone(), *v))
            .collect(),
        numerator: shown.q.num.coeffs().to_vec(),
        denominator: shown.q.den.coeffs().to_vec(),
        cancelled: Cancelled {
            pairs: shown.cancelled,
            largest_relative_distance: shown.largest,
            tolerance: DISPLAY_CANCEL_TOL,
            exact_degree: q.num.degree().max(q.den.degree()).unwrap_or(0),
        },
        poles: poles.iter().map(pair).collect(),
        zeros: zeros.iter().map(pair).collect(),
        pole_bounds: poles.iter().map(|r| r.bound).collect(),
        zero_bounds: zeros.iter().map(|r| r.bound).collect(),
        degree_difference: q.degree_difference(),
        positive_real,
        reasons,
        brune_points_rad_s: brune,
        symbolic: None,
    };
    (report, shown)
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
        let zeta = -z.re / wn + 0.0;
        format!(
            "s = {:.6e} ± {:.6e}j   ({:.4} Hz, ζ = {:.4})",
            z.re,
            z.im.abs(),
            wn / tau,
            zeta
        )
    }
}

/// Printed roots carry 7 digits; a bound that leaves fewer is shown.
const SHOWN_REL: f64 = 5e-7;

/// The relative bound of `b` around `z` (absolute at the origin).
fn relative(z: &C64, b: f64) -> f64 {
    if z.norm() > 0.0 {
        b / z.norm()
    } else {
        b
    }
}

/// The bound that holds for every root of the list, in the title.
fn bound_note(roots: &[[f64; 2]], bounds: &[f64]) -> String {
    let tight: Vec<f64> = roots
        .iter()
        .zip(bounds)
        .map(|(z, b)| relative(&C64::new(z[0], z[1]), *b))
        .filter(|r| *r <= SHOWN_REL)
        .collect();
    // No note when every root is exact (s = 0) or every one is marked.
    if tight.is_empty() || bounds.iter().all(|b| *b == 0.0) {
        return String::new();
    }
    let worst = tight.iter().copied().fold(0.0, f64::max);
    format!(" (each within {worst:.1e} relative of an exact root, unless marked)")
}

/// A mark on a root whose bound exceeds what its printed digits claim.
fn loose(z: &C64, b: f64) -> String {
    let r = relative(z, b);
    if r <= SHOWN_REL {
        String::new()
    } else if r.is_finite() {
        format!("   [within {r:.1e} relative]")
    } else {
        "   [no bound: roots not separated]".to_string()
    }
}

/// What was cancelled for display, or nothing when no pair was.
fn cancelled_note(c: &Cancelled) -> String {
    if c.pairs == 0 {
        return String::new();
    }
    format!(
        "  shown with {} pole–zero {} cancelled (within {:.0e} relative; the farthest {:.1e} apart);\n  \
         the verdict below is of the uncancelled function of degree {}\n",
        c.pairs,
        if c.pairs == 1 { "pair" } else { "pairs" },
        c.tolerance,
        c.largest_relative_distance,
        c.exact_degree
    )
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
    s.push_str(&cancelled_note(&r.cancelled));
    let kind = match r.degree_difference {
        1 => "improper: an inerter term b∞ s at high frequency",
        0 => "proper",
        _ => "strictly proper",
    };
    s.push_str(&format!(
        "degree difference: {} ({kind})\n",
        r.degree_difference
    ));
    let list = |title: &str, roots: &[[f64; 2]], bounds: &[f64]| {
        let mut t = format!("{title}{}:\n", bound_note(roots, bounds));
        let mut shown = Vec::new();
        for (z, b) in roots.iter().zip(bounds) {
            let z = C64::new(z[0], z[1]);
            if z.im < 0.0 {
                continue;
            }
            shown.push(format!("  {}{}", root_line(&z), loose(&z, *b)));
        }
        if shown.is_empty() {
            t.push_str("  none\n");
        } else {
            t.push_str(&shown.join("\n"));
            t.push('\n');
        }
        t
    };
    s.push_str(&list("poles", &r.poles, &r.pole_bounds));
    s.push_str(&list("zeros", &r.zeros, &r.zero_bounds));
    s.push_str(&format!(
        "positive-real: {}\n",
        if r.positive_real { "yes" } else { "no" }
    ));
    for reason in &r.reasons {
        s.push_str(&format!("  - {reason}\n"));
    }
    s
}
