//! How `lgnc opt` and `lgnc sweep` print results: JSON documents, Markdown
//! tables and CSV.

use crate::model::StudyDef;
use crate::optimise::{OptReport, PointReport, SweepReport};
use crate::units::si_unit;

/// The metrics shown in tables, in order.
const TABLE_METRICS: [&str; 5] = [
    "peak_force",
    "max_stroke",
    "stroke_efficiency",
    "dri",
    "peak_seat_accel_g",
];

type Studies<'m> = [(crate::model::StudyId, String, &'m StudyDef)];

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

fn num(v: f64) -> String {
    if v != 0.0 && (v.abs() >= 1e5 || v.abs() < 1e-3) {
        format!("{v:.4e}")
    } else {
        format!("{v:.5}")
    }
}

fn metric_cells(p: &PointReport) -> Vec<String> {
    TABLE_METRICS
        .iter()
        .map(|m| p.metric(m).map(num).unwrap_or_else(|| "–".into()))
        .collect()
}

/// A Markdown summary of optimisations.
pub fn opt_text(reports: &[OptReport], studies: &Studies<'_>) -> String {
    let mut out = String::new();
    for r in reports {
        out.push_str(&format!(
            "## {} — {}\n\n{} evaluations, {} iterations: {}{}\n\n",
            r.name,
            r.method,
            r.evaluations,
            r.iterations,
            r.stop,
            if r.interrupted { " (interrupted)" } else { "" }
        ));
        let infeasible = r.history.iter().filter(|p| p.cost.is_none()).count();
        if infeasible > 0 {
            out.push_str(&format!(
                "{infeasible} infeasible points (reasons in the JSON history)\n\n"
            ));
        }
        match &r.best {
            None => out.push_str("no feasible point found\n\n"),
            Some(b) => {
                out.push_str("| parameter | value |\n| --- | --- |\n");
                for v in &r.variables {
                    let x = b
                        .parameters
                        .get(v)
                        .and_then(|x| x.as_f64())
                        .unwrap_or(f64::NAN);
                    let u = unit_of(studies, &r.name, v);
                    out.push_str(&format!("| {v} | {} {u} |\n", num(x)));
                }
                out.push_str(&format!(
                    "| **cost** | **{}** |\n",
                    b.cost.map(num).unwrap_or_default()
                ));
                for (m, cell) in TABLE_METRICS.iter().zip(metric_cells(b)) {
                    out.push_str(&format!("| {m} | {cell} |\n"));
                }
                out.push('\n');
            }
        }
    }
    out
}

/// A Markdown table of every sweep point.
pub fn sweep_text(reports: &[SweepReport], studies: &Studies<'_>) -> String {
    let mut out = String::new();
    for r in reports {
        let shape: Vec<String> = r.shape.iter().map(usize::to_string).collect();
        out.push_str(&format!("## {} — grid {}\n\n", r.name, shape.join(" × ")));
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
            .chain(TABLE_METRICS.iter().map(|m| m.to_string()))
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
                        .map(num)
                        .unwrap_or_default()
                })
                .collect();
            match (&p.cost, &p.infeasible) {
                (Some(c), _) => {
                    cells.push(num(*c));
                    cells.extend(metric_cells(p));
                }
                (None, reason) => {
                    cells.push(format!("infeasible: {}", reason.as_deref().unwrap_or("?")));
                    cells.extend(TABLE_METRICS.iter().map(|_| String::new()));
                }
            }
            out.push_str(&format!("| {} |\n", cells.join(" | ")));
        }
        out.push('\n');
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
        head.extend(TABLE_METRICS.iter().map(|m| m.to_string()));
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
            for m in TABLE_METRICS {
                row.push(p.metric(m).map(|c| c.to_string()).unwrap_or_default());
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
