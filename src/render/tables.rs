//! How `lgnc opt` and `lgnc sweep` print results: JSON documents, Markdown
//! tables and CSV.

use crate::model::{Metric, StudyDef};
use crate::optimise::{OptReport, PointReport, SweepReport};
use crate::sim::summary::Summary;
use crate::units::si_unit;

/// The metrics shown in tables, in order (JSON key, column head, factor
/// from SI to the column's unit).
const TABLE_METRICS: [(&str, &str, f64); 5] = [
    ("peak_force", "peak force [kN]", 1e-3),
    ("max_stroke", "max stroke [mm]", 1e3),
    ("stroke_efficiency", "η_s", 1.0),
    ("dri", "DRI", 1.0),
    ("peak_seat_accel_g", "peak seat accel [g]", 1.0),
];

/// `n noun` with the noun's plural when n ≠ 1.
fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

/// A number for people: six significant digits at most, no float noise,
/// no exponent between 1e-3 and 1e7.
fn human(v: f64) -> String {
    if !v.is_finite() {
        return "–".into();
    }
    if v != 0.0 && (v.abs() >= 1e7 || v.abs() < 1e-3) {
        return format!("{v:.4e}");
    }
    let digits = if v == 0.0 {
        0
    } else {
        (5 - v.abs().log10().floor() as i32).max(0) as usize
    };
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// The variables of a report's best point that sit on a bound of the study.
fn on_bounds(r: &OptReport) -> Vec<String> {
    r.on_bounds
        .iter()
        .map(|b| {
            format!(
                "`{}` = {} is on its {} bound",
                b.variable,
                human(b.value),
                b.bound.name()
            )
        })
        .collect()
}

/// The reasons of infeasible points, most frequent first, as
/// `N × reason` lines.
fn reasons<'a>(points: impl Iterator<Item = &'a PointReport>) -> Vec<String> {
    let mut tally: Vec<(String, usize)> = Vec::new();
    for p in points.filter(|p| p.cost.is_none()) {
        let r = p.infeasible.clone().unwrap_or_else(|| "no cost".into());
        match tally.iter_mut().find(|(q, _)| *q == r) {
            Some(e) => e.1 += 1,
            None => tally.push((r, 1)),
        }
    }
    tally.sort_by_key(|t| std::cmp::Reverse(t.1));
    tally
        .into_iter()
        .map(|(r, n)| format!("{n} × {r}"))
        .collect()
}

pub type Studies<'m> = [(crate::model::StudyId, String, &'m StudyDef)];

/// `{"studies": [...]}` for optimisations.
pub fn opt_json(reports: &[OptReport]) -> String {
    let doc = serde_json::json!({ "studies": reports });
    format!(
        "{}\n",
        serde_json::to_string_pretty(&doc).unwrap_or_default()
    )
}

/// `{"studies": [...]}` for sweeps.
pub fn sweep_json(reports: &[SweepReport]) -> String {
    let doc = serde_json::json!({ "studies": reports });
    format!(
        "{}\n",
        serde_json::to_string_pretty(&doc).unwrap_or_default()
    )
}

fn unit_of(studies: &Studies<'_>, study: &str, var: &str) -> String {
    studies
        .iter()
        .find(|(_, n, _)| n == study)
        .and_then(|(_, _, s)| s.vars.iter().find(|v| v.name == var))
        .and_then(|v| v.dim)
        .map(si_unit)
        .unwrap_or_default()
}

fn metric_cells(p: &PointReport) -> Vec<String> {
    TABLE_METRICS
        .iter()
        .map(|(m, _, f)| {
            p.metric_named(m)
                .map(|v| human(v * f))
                .unwrap_or_else(|| "–".into())
        })
        .collect()
}

/// A Markdown summary of optimisations.
pub fn opt_text(reports: &[OptReport], studies: &Studies<'_>) -> String {
    let mut out = String::new();
    for r in reports {
        out.push_str(&format!(
            "## {} — {}\n\n{}, {}: {}{}\n\n",
            r.name,
            r.method,
            count(r.evaluations, "evaluation"),
            count(r.iterations, "iteration"),
            r.stop,
            if r.interrupted { " (interrupted)" } else { "" }
        ));
        let why = reasons(r.history.iter());
        if !why.is_empty() {
            let n = r.history.iter().filter(|p| p.cost.is_none()).count();
            out.push_str(&format!("{} infeasible:\n\n", count(n, "point")));
            for line in why {
                out.push_str(&format!("- {line}\n"));
            }
            out.push('\n');
        }
        match &r.best {
            None => out.push_str("no feasible point found\n\n"),
            Some(b) => {
                for w in on_bounds(r) {
                    out.push_str(&format!(
                        "**warning:** {w}: the optimum may lie outside the box; widen it\n\n"
                    ));
                }
                out.push_str("| parameter | value |\n| --- | --- |\n");
                for v in &r.variables {
                    let x = b
                        .parameters
                        .get(v)
                        .and_then(|x| x.as_f64())
                        .unwrap_or(f64::NAN);
                    let u = unit_of(studies, &r.name, v);
                    out.push_str(&format!("| {v} | {} {u} |\n", human(x)));
                }
                out.push_str(&format!(
                    "| **cost** | **{}** |\n",
                    b.cost.map(human).unwrap_or_default()
                ));
                let of = if b.critical.is_some() {
                    " (critical case)"
                } else {
                    ""
                };
                for ((_, head, _), cell) in TABLE_METRICS.iter().zip(metric_cells(b)) {
                    out.push_str(&format!("| {head}{of} | {cell} |\n"));
                }
                out.push('\n');
                out.push_str(&cases_table(b, studies, &r.name));
            }
        }
    }
    out
}

/// A multi-case best point's cases side by side, the critical one marked.
fn cases_table(b: &PointReport, studies: &Studies<'_>, study: &str) -> String {
    let Some(critical) = &b.critical else {
        return String::new();
    };
    let aggregate = studies
        .iter()
        .find(|(_, n, _)| n == study)
        .map_or("worst", |(_, _, s)| s.aggregate().name());
    let mut out = format!(
        "critical case: **{critical}** (the cost is the {aggregate} over {} cases)\n\n",
        b.cases.len()
    );
    let heads: Vec<&str> = ["case", "cost"]
        .into_iter()
        .chain(TABLE_METRICS.iter().map(|(_, head, _)| *head))
        .collect();
    out.push_str(&format!(
        "| {} |\n|{}\n",
        heads.join(" | "),
        " --- |".repeat(heads.len())
    ));
    for c in &b.cases {
        let name = if &c.case == critical {
            format!("**{}**", c.case)
        } else {
            c.case.clone()
        };
        let cost = match (c.reserve_energy, c.cost) {
            (true, _) => reserve_cell(&c.metrics),
            (false, Some(v)) => human(v),
            (false, None) => "–".into(),
        };
        let mut cells = vec![name, cost];
        cells.extend(TABLE_METRICS.iter().map(|(m, _, f)| {
            Metric::by_name(m)
                .and_then(|(m, _)| c.metrics.metric(m))
                .map_or_else(|| "–".into(), |v| human(v * f))
        }));
        out.push_str(&format!("| {} |\n", cells.join(" | ")));
    }
    out.push('\n');
    out
}

/// A reserve-energy case's cell: the stroke it leaves (a point where it
/// bottoms has no report).
fn reserve_cell(metrics: &Summary) -> String {
    let left = metrics
        .reserve_energy
        .as_ref()
        .map(|r| r.stroke_left_percent);
    match left {
        Some(p) => format!("reserve check: {p:.1} % stroke left"),
        None => "reserve check".into(),
    }
}

/// A Markdown table of every sweep point.
pub fn sweep_text(reports: &[SweepReport], studies: &Studies<'_>) -> String {
    let mut out = String::new();
    for r in reports {
        let shape: Vec<String> = r.shape.iter().map(usize::to_string).collect();
        out.push_str(&format!("## {} — grid {}\n\n", r.name, shape.join(" × ")));
        let multi = r.points.iter().any(|p| p.critical.is_some());
        let heads: Vec<String> = r
            .variables
            .iter()
            .map(|v| {
                let u = unit_of(studies, &r.name, v);
                if u.is_empty() {
                    v.clone()
                } else {
                    format!("{v} [{u}]")
                }
            })
            .chain(std::iter::once("cost".to_string()))
            .chain(TABLE_METRICS.iter().map(|(_, head, _)| head.to_string()))
            .chain(multi.then(|| "critical case".to_string()))
            .collect();
        out.push_str(&format!("| {} |\n", heads.join(" | ")));
        out.push_str(&format!("|{}\n", " --- |".repeat(heads.len())));
        for p in &r.points {
            let mut cells: Vec<String> = r
                .variables
                .iter()
                .map(|v| {
                    p.parameters
                        .get(v)
                        .and_then(|x| x.as_f64())
                        .map(human)
                        .unwrap_or_default()
                })
                .collect();
            match (&p.cost, &p.infeasible) {
                (Some(c), _) => {
                    cells.push(human(*c));
                    cells.extend(metric_cells(p));
                }
                (None, reason) => {
                    cells.push(format!("infeasible: {}", reason.as_deref().unwrap_or("?")));
                    cells.extend(TABLE_METRICS.iter().map(|_| String::new()));
                }
            }
            if multi {
                cells.push(p.critical.clone().unwrap_or_default());
            }
            out.push_str(&format!("| {} |\n", cells.join(" | ")));
        }
        out.push('\n');
        let why = reasons(r.points.iter());
        if !why.is_empty() {
            out.push_str("infeasible points:\n\n");
            for line in why {
                out.push_str(&format!("- {line}\n"));
            }
            out.push('\n');
        }
    }
    out
}

/// Every sweep point as CSV: study, variables, cost, metrics, reason.
pub fn sweeps_csv(reports: &[SweepReport]) -> String {
    let mut out = String::new();
    for r in reports {
        let mut head = vec!["study".to_string()];
        head.extend(r.variables.iter().cloned());
        head.push("cost".into());
        head.extend(TABLE_METRICS.iter().map(|(m, _, _)| m.to_string()));
        let multi = r.points.iter().any(|p| p.critical.is_some());
        if multi {
            head.push("critical".into());
        }
        head.push("infeasible".into());
        out.push_str(&head.join(","));
        out.push('\n');
        for p in &r.points {
            let mut row = vec![r.name.clone()];
            for v in &r.variables {
                row.push(
                    p.parameters
                        .get(v)
                        .map(|x| x.to_string())
                        .unwrap_or_default(),
                );
            }
            row.push(p.cost.map(|c| c.to_string()).unwrap_or_default());
            for (m, _, _) in TABLE_METRICS {
                row.push(p.metric_named(m).map(|c| c.to_string()).unwrap_or_default());
            }
            if multi {
                row.push(p.critical.clone().unwrap_or_default());
            }
            let reason = p.infeasible.clone().unwrap_or_default().replace('"', "'");
            row.push(if reason.is_empty() {
                reason
            } else {
                format!("\"{reason}\"")
            });
            out.push_str(&row.join(","));
            out.push('\n');
        }
    }
    out
}
