//! Chapters 3–4 as Markdown: every cell **lgnc / thesis**, the figures'
//! links given by the caller, and the claims as lines of the report's
//! claims section.

use std::fmt::Write;

use super::super::cell;
use super::{
    AttachmentStudy, Chapters34, Claim, Pair, RigidAccelerations, RIGID_ATTACHMENT_FACTOR,
};

/// The figures' Markdown: Figures 4.1–4.2 (below Table 4.1) and 4.3.
#[derive(Debug, Default)]
pub struct FigureLinks {
    pub flexibility: String,
    pub frf: String,
}

fn pair(p: &Pair) -> String {
    format!("{} / {}", cell(p.lgnc), cell(p.thesis))
}

fn diff(p: &Pair) -> String {
    match p.relative_difference {
        None => "–".into(),
        Some(d) if (100.0 * d).abs() < 0.05 => "0.0 %".into(),
        Some(d) => format!("{:+.1} %", 100.0 * d),
    }
}

/// The section of Chapters 3–4.
pub fn section(d: &Chapters34, file: &str, figs: &FigureLinks) -> String {
    let mut s = format!(
        "## Chapters 3–4: the airframe and its flexibility\n\n\
         From `{file}`: the A220-300's modal analysis (its gear as point masses, as `lgnc modes`) \
         and Chapter 4's baseline landing (Case 4, tail-down at MLM, the OP strut of Table 6.2, \
         modes up to 100 Hz), run at each flexibility level and attachment stiffness.\n\n"
    );
    modes(&mut s, d);
    mass(&mut s, d);
    table_4_1(&mut s, d);
    s.push_str(&figs.flexibility);
    table_4_2(&mut s, &d.table_4_2);
    table_4_3(&mut s, &d.table_4_3);
    frf(&mut s, d, &figs.frf);
    s
}

fn modes(s: &mut String, d: &Chapters34) {
    s.push_str("### Table 3.11: eigenmodes at OEM and MLM\n\n| mode (thesis) | OEM [Hz] | OEM difference | MLM [Hz] | MLM difference |\n| --- | --- | --- | --- | --- |\n");
    let mut missing = Vec::new();
    for oem in d.table_3_11.iter().filter(|r| r.config == "OEM") {
        let mlm = d
            .table_3_11
            .iter()
            .find(|r| r.config == "MLM" && r.mode == oem.mode);
        let show = |r: Option<&super::ModeRow>| match r {
            Some(r) if r.lgnc_mode.is_none() => {
                format!("no lgnc match / {}", cell(r.frequency_hz.thesis))
            }
            Some(r) => pair(&r.frequency_hz),
            None => "–".into(),
        };
        for r in [Some(oem), mlm].into_iter().flatten() {
            if r.lgnc_mode.is_none() {
                missing.push(format!("{} at {}", r.mode, r.config));
            }
        }
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} |",
            oem.mode,
            show(Some(oem)),
            diff(&oem.frequency_hz),
            show(mlm),
            mlm.map_or_else(|| "–".into(), |m| diff(&m.frequency_hz))
        );
    }
    s.push('\n');
    if missing.is_empty() {
        s.push_str("Every mode of Table 3.11 has an lgnc mode of the same description (the first, by frequency, when several share it). ");
    } else {
        let _ = write!(
            s,
            "No lgnc mode carries the description of {}. ",
            missing.join("; ")
        );
    }
    let extra: Vec<String> = d
        .unlisted_modes
        .iter()
        .map(|m| {
            format!(
                "{} mode {} {} ({:.2} Hz)",
                m.config, m.number, m.description, m.frequency_hz
            )
        })
        .collect();
    if !extra.is_empty() {
        let _ = write!(
            s,
            "lgnc's modes in the same range that the table does not name: {}.",
            extra.join("; ")
        );
    }
    s.push_str("\n\n");
}

fn mass(s: &mut String, d: &Chapters34) {
    let m = &d.mass_properties_mlm;
    s.push_str("### Section 4.2: mass properties at MLM\n\n| quantity | lgnc / thesis | difference |\n| --- | --- | --- |\n");
    for (name, p) in [
        ("mass [kg]", &m.mass_kg),
        ("x_CG [m]", &m.cg_x_m),
        ("Iyy about the CG [kg·m²]", &m.iyy_kg_m2),
    ] {
        let _ = writeln!(s, "| {name} | {} | {} |", pair(p), diff(p));
    }
    s.push('\n');
}

fn table_4_1(s: &mut String, d: &Chapters34) {
    s.push_str("### Table 4.1: cockpit comfort at four flexibility levels\n\nThe OP strut at MLM, Case 4; the cockpit station only (as the thesis's table).\n\n| flexibility (thesis) | DRI | peak accel. [g] | peak lumbar accel. [g] | BL-PSD [g²/Hz] | avg. jerk [g/s] | peak MLG force, lgnc [N] |\n| --- | --- | --- | --- | --- | --- | --- |\n");
    for r in &d.table_4_1 {
        let _ = writeln!(
            s,
            "| {} ({}) | {} | {} | {} | {} | {} | {} |",
            r.flexibility,
            r.thesis_row,
            pair(&r.dri),
            pair(&r.peak_accel_g),
            pair(&r.peak_lumbar_accel_g),
            pair(&r.bl_psd_g2_per_hz),
            pair(&r.avg_jerk_g_per_s),
            cell(Some(r.peak_mlg_force_n))
        );
    }
    s.push('\n');
}

fn pct(v: Option<f64>) -> String {
    v.map_or_else(|| "–".into(), |v| format!("{v:+.3} %"))
}

fn table_4_2(s: &mut String, t: &AttachmentStudy) {
    let _ = write!(
        s,
        "### Table 4.2: the main-gear attachment stiffness\n\nFully flexible. Baseline {} N·m/deg (the gear's `attachment_stiffness`), \
         scaled by `SimOptions::attachment_factor` ×0.5 (half), ×2 (double) and ×{} (\"rigid\": the attachment stays a degree of \
         freedom, so ×1000 stands for infinity: the deflection angle falls by 99.9 %, the gear's pitch about its attachment lies far \
         beyond the 100 Hz modes, and the landing still integrates in seconds). Percent difference from the baseline, **lgnc / thesis**:\n\n",
        cell(Some(t.baseline_n_m_per_deg)),
        RIGID_ATTACHMENT_FACTOR
    );
    s.push_str("| parameter |");
    for v in &t.variants {
        let _ = write!(s, " {} (×{}) |", v.name, v.factor);
    }
    s.push_str(" baseline, lgnc |\n| --- | --- | --- | --- | --- |\n");
    let base = [
        t.baseline.max_force_n,
        t.baseline.max_avg_accel_g,
        t.baseline.max_angle_deg,
        t.baseline.max_torque_n_m,
    ];
    let units = ["N", "g", "deg", "N·m"];
    for (k, b) in base.iter().enumerate() {
        let name = t
            .variants
            .first()
            .and_then(|v| v.percent.get(k))
            .map_or("", |p| p.parameter.as_str());
        let _ = write!(s, "| {name} |");
        for v in &t.variants {
            let p = &v.percent[k];
            let _ = write!(s, " {} / {} |", pct(Some(p.lgnc_pct)), pct(p.thesis_pct));
        }
        let _ = writeln!(s, " {} {} |", cell(Some(*b)), units[k]);
    }
    s.push_str("\nThe force is the two main gears' peak vertical attachment force summed; the acceleration the mean over cockpit, mid and aft fuselage of each station's peak seat acceleration; angle and torque the larger of the two main gears'.\n\n");
}

fn table_4_3(s: &mut String, t: &RigidAccelerations) {
    s.push_str("### Table 4.3: rigid-airframe accelerations by Eq. 4.1\n\n");
    let li = &t.lgnc_inputs;
    if let Some(ti) = &t.thesis_inputs {
        let _ = write!(
            s,
            "F = {} N at the MLG. Thesis's printed inputs: m = {} kg, x_CG = {} m, x_f = {} m, Iyy = {} kg·m². \
             lgnc's MLM: m = {} kg, x_CG = {} m, x_f = {} m (the main-gear attachments), Iyy = {} kg·m².\n\n",
            cell(Some(ti.force_n)), cell(Some(ti.mass_kg)), cell(Some(ti.x_cg_m)), cell(Some(ti.x_f_m)), cell(Some(ti.iyy_kg_m2)),
            cell(Some(li.mass_kg)), cell(Some(li.x_cg_m)), cell(Some(li.x_f_m)), cell(Some(li.iyy_kg_m2)),
        );
    }
    s.push_str("| station | x, thesis [m] | printed [m/s²] | (a) Eq. 4.1, thesis's inputs [m/s²] | x, lgnc [m] | (b) Eq. 4.1, lgnc's MLM [m/s²] |\n| --- | --- | --- | --- | --- | --- |\n");
    for st in &t.stations {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} |",
            st.station,
            cell(st.thesis_x_m),
            cell(st.printed_m_s2),
            cell(st.thesis_inputs_m_s2),
            cell(st.lgnc_x_m),
            cell(st.lgnc_m_s2)
        );
    }
    let list = |f: fn(&super::Eq41Station) -> Option<f64>| {
        t.stations
            .iter()
            .map(|st| f(st).map_or_else(|| "–".into(), |v| format!("{v:.2}")))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let verdict = match t.printed_consistent {
        Some(true) => "agree with them to 1 %".to_string(),
        Some(false) => format!(
            "do not: the printed inputs give {} m/s², the table prints {} m/s². The printed values rise along x by {} s⁻² \
             (least squares), the inputs' F (x_f − x_CG) / Iyy is {} s⁻²: the thesis's inputs or its table are inconsistent",
            list(|st| st.thesis_inputs_m_s2),
            list(|st| st.printed_m_s2),
            cell(t.printed_slope_s2),
            cell(t.inputs_slope_s2)
        ),
        None => "cannot be checked (the thesis's tables lack an input)".to_string(),
    };
    let _ = write!(
        s,
        "\nThe thesis's printed accelerations and its printed inputs {verdict}.\n\n"
    );
}

fn frf(s: &mut String, d: &Chapters34, figure: &str) {
    let f = &d.figure_4_3;
    let _ = write!(
        s,
        "### Figure 4.3: the FRF at MLM\n\nVertical acceleration per {} N shared by the main-gear attachments, fully flexible, modes up to 100 Hz \
         (first flexible mode {} Hz).\n\n{figure}| station | rigid [m/s²] | at {} Hz [m/s²] | mean above the first mode [m/s²] | peak [m/s²] | at [Hz] |\n| --- | --- | --- | --- | --- | --- |\n",
        cell(Some(f.force_n)),
        cell(f.first_mode_hz),
        f.low_frequency_hz
    );
    for st in &f.stations {
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} |",
            st.name,
            cell(Some(st.rigid_m_s2)),
            cell(Some(st.low_frequency_m_s2)),
            cell(Some(st.mean_above_first_mode_m_s2)),
            cell(Some(st.peak_m_s2)),
            cell(Some(st.peak_hz))
        );
    }
    s.push('\n');
}

/// The claims as lines of the report's claims section.
pub fn claim_lines(claims: &[Claim]) -> String {
    let mut s = String::new();
    for c in claims {
        let mark = match c.holds {
            Some(true) => "holds",
            Some(false) => "**does not hold in lgnc**",
            None => "not checked",
        };
        let _ = writeln!(s, "- Chapter 4: {}: {mark} ({})", c.statement, c.evidence);
    }
    s
}
