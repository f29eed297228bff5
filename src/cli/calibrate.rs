//! `lgnc opt` on a calibration study (a drop-test study with `record`s):
//! the fitted parameters with standard errors, 95 % intervals and their
//! correlation matrix, each channel's NRMSE, as text or JSON; with `--plot
//! FILE.svg`, measured against fitted force–time and force–stroke.

use crate::model::StudyDef;
use crate::optimise::{Calibration, ChannelFit};
use crate::units::si_unit;

/// The text report of one calibration.
pub(super) fn text(name: &str, study: &StudyDef, c: &Calibration) -> String {
    let mut t = format!(
        "## {name} — calibration (least squares): {} iterations, {} simulations; {}\n\n",
        c.iterations, c.simulations, c.stop
    );
    t.push_str("| parameter | value | std. error | 95 % interval |\n| --- | --- | --- | --- |\n");
    for (i, n) in c.names.iter().enumerate() {
        let unit = study.vars[i].dim.map(si_unit).unwrap_or_default();
        let label = if unit.is_empty() {
            n.clone()
        } else {
            format!("{n} [{unit}]")
        };
        t.push_str(&format!(
            "| {label} | {} | {} | {} … {} |\n",
            g(c.values[i]),
            g(c.std_errors[i]),
            g(c.ci95[i][0]),
            g(c.ci95[i][1])
        ));
    }
    t.push_str("\ncorrelation:\n\n|  |");
    for n in &c.names {
        t.push_str(&format!(" {n} |"));
    }
    t.push_str(&format!("\n| --- |{}\n", " --- |".repeat(c.names.len())));
    for (i, n) in c.names.iter().enumerate() {
        t.push_str(&format!("| {n} |"));
        for r in &c.correlation[i] {
            t.push_str(&format!(" {r:.3} |"));
        }
        t.push('\n');
    }
    t.push_str("\n| record | channel | samples | rms | NRMSE |\n| --- | --- | --- | --- | --- |\n");
    for ch in &c.channels {
        t.push_str(&format!(
            "| {} | {} | {} | {} | {} |\n",
            ch.record,
            ch.channel,
            ch.samples,
            g(ch.rms),
            ch.nrmse.map_or("–".to_string(), |n| format!("{n:.4}"))
        ));
    }
    t.push_str(&format!(
        "\nweighted residual sd {:.4} over {} residuals and {} parameters (each channel scaled by its peak)\n",
        c.residual_sd, c.residuals, c.parameters
    ));
    for b in &c.at_bound {
        t.push_str(&format!(
            "warning: `{b}` ends on a bound of its range; its interval assumes it does not\n"
        ));
    }
    t
}

/// Six significant digits.
fn g(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = (5 - x.abs().log10().floor() as i32).clamp(0, 12) as usize;
    format!("{x:.digits$}")
}

/// The JSON of the calibrations.
pub(super) fn json(runs: &[(String, Calibration)]) -> String {
    let studies: Vec<serde_json::Value> = runs
        .iter()
        .map(|(name, c)| {
            let mut v = serde_json::json!(c);
            v["study"] = serde_json::json!(name);
            v
        })
        .collect();
    let doc = serde_json::json!({ "calibrations": studies });
    format!(
        "{}\n",
        serde_json::to_string_pretty(&doc).unwrap_or_default()
    )
}

/// Measured against fitted: each record's force–time and (with a stroke
/// channel) force–stroke, as one SVG.
pub(super) fn overlay_svg(c: &Calibration) -> Result<String, String> {
    let mut panels = Vec::new();
    for ch in &c.channels {
        let series = vec![
            (
                format!("{} measured", ch.record),
                ch.time_s.clone(),
                ch.measured.clone(),
            ),
            (
                format!("{} fitted", ch.record),
                ch.time_s.clone(),
                ch.fitted.clone(),
            ),
        ];
        panels.push((
            format!("{}: {}", ch.record, ch.channel),
            "time, s".to_string(),
            ch.channel.clone(),
            series,
        ));
    }
    // Force against stroke where a record has both.
    let find = |rec: &str, suffix: &str| -> Option<&ChannelFit> {
        c.channels
            .iter()
            .find(|ch| ch.record == rec && ch.channel.ends_with(suffix))
    };
    let mut records: Vec<&str> = c.channels.iter().map(|ch| ch.record.as_str()).collect();
    records.dedup();
    for rec in records {
        if let (Some(f), Some(s)) = (find(rec, ".strut_force_n"), find(rec, ".stroke_m")) {
            let series = vec![
                (
                    format!("{rec} measured"),
                    s.measured.clone(),
                    f.measured.clone(),
                ),
                (format!("{rec} fitted"), s.fitted.clone(), f.fitted.clone()),
            ];
            panels.push((
                format!("{rec}: force–stroke"),
                s.channel.clone(),
                f.channel.clone(),
                series,
            ));
        }
    }
    crate::render::sim::panels_svg(&panels)
}
