//! A landing's page: its [`Summary`] → Markdown tables with units (gears,
//! energy budget, stations, warnings) for the HTML report of `sim -o DIR`,
//! and the envelope's page of cases.
//!
//! Invariant: the numbers are the summary's, rounded for people (forces in
//! kN, strokes in mm, accelerations in g); a gear that never stroked shows
//! a dash, never a negative efficiency.

use std::fmt::Write;

use crate::sim::summary::Summary;

/// The Markdown of one landing (or drop test) of the case `case`, whose
/// files `files` sit beside its page.
pub fn landing_markdown(s: &Summary, simulated_s: f64, files: &[&str]) -> String {
    let mut out = String::new();
    let kind = if s.drop.is_some() {
        "Drop test"
    } else {
        "Landing case"
    };
    let _ = writeln!(
        out,
        "{kind} **{}**: {simulated_s:.3} s simulated, {} steps ({} rejected).\n",
        s.case, s.integrator.steps, s.integrator.rejected
    );
    summary_table(&mut out, s);
    gears_table(&mut out, s);
    stations_table(&mut out, s);
    energy_table(&mut out, s);
    if !s.warnings.is_empty() {
        out.push_str("## Warnings\n\n");
        for w in &s.warnings {
            let _ = writeln!(out, "- {w}");
        }
        out.push('\n');
    }
    if !files.is_empty() {
        out.push_str("## Files\n\n");
        for f in files {
            let _ = writeln!(out, "- [{f}]({f})");
        }
        out.push('\n');
    }
    out
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.filter(|x| x.is_finite())
        .map_or_else(|| "–".into(), |x| format!("{x:.digits$}"))
}

fn summary_table(out: &mut String, s: &Summary) {
    out.push_str("## Summary\n\n| metric | value |\n| --- | --- |\n");
    let rows = [
        (
            "peak force, main gears summed [kN]",
            format!("{:.1}", s.peak_force / 1e3),
        ),
        ("max stroke [mm]", format!("{:.1}", s.max_stroke * 1e3)),
        ("stroke efficiency η_s", opt(s.stroke_efficiency, 4)),
        ("DRI (station mean)", opt(s.dri, 3)),
        ("peak seat acceleration [g]", opt(s.peak_seat_accel_g, 3)),
        (
            "peak lumbar acceleration [g]",
            opt(s.peak_lumbar_accel_g, 3),
        ),
        ("BL PSD [g²/Hz]", opt(s.bl_psd_g2_per_hz, 4)),
        ("onset jerk [g/s]", opt(s.avg_jerk_g_per_s, 2)),
        ("cost (Eq. 3.36)", opt(s.cost, 3)),
    ];
    for (name, value) in rows {
        let _ = writeln!(out, "| {name} | {value} |");
    }
    if let Some(d) = &s.drop {
        let _ = writeln!(
            out,
            "| ground load factor F/W | {:.3} |",
            d.ground_load_factor
        );
        let _ = writeln!(
            out,
            "| inertia load factor F/W + L | {:.3} |",
            d.inertia_load_factor
        );
    }
    if let Some(r) = &s.reserve_energy {
        let verdict = if r.bottomed { "bottoms" } else { "holds" };
        let _ = writeln!(
            out,
            "| reserve energy | {verdict}: {:.1} mm ({:.1} %) of stroke left on `{}` |",
            r.stroke_left_m * 1e3,
            r.stroke_left_percent,
            r.gear
        );
    }
    out.push('\n');
}

fn gears_table(out: &mut String, s: &Summary) {
    out.push_str("## Gears\n\n| gear | role | peak force [kN] | peak strut force [kN] | max stroke [mm] | η_s | max β [deg] |\n| --- | --- | --- | --- | --- | --- | --- |\n");
    for g in &s.gears {
        let _ = writeln!(
            out,
            "| {} | {} | {:.1} | {:.1} | {:.1} | {} | {:.3} |",
            g.name,
            g.role,
            g.peak_force_n.max(0.0) / 1e3,
            g.peak_strut_force_n.max(0.0) / 1e3,
            g.max_stroke_m.max(0.0) * 1e3,
            opt(g.stroke_efficiency, 4),
            g.max_angle_deg
        );
    }
    out.push_str("\nβ: the gear's largest fore-aft rotation about the aircraft y axis.\n\n");
}

fn stations_table(out: &mut String, s: &Summary) {
    if s.stations.is_empty() {
        return;
    }
    out.push_str("## Stations\n\n| station | peak vertical [g] | DRI | seat [g] | lumbar [g] | BL PSD [g²/Hz] | jerk [g/s] |\n| --- | --- | --- | --- | --- | --- | --- |\n");
    for st in &s.stations {
        let _ = writeln!(
            out,
            "| {} | {:.3} | {} | {} | {} | {} | {} |",
            st.name,
            st.peak_vertical_accel_g,
            opt(st.dri, 3),
            opt(st.peak_seat_accel_g, 3),
            opt(st.peak_lumbar_accel_g, 3),
            opt(st.bl_psd_g2_per_hz, 4),
            opt(st.avg_jerk_g_per_s, 2)
        );
    }
    out.push('\n');
}

fn energy_table(out: &mut String, s: &Summary) {
    let e = &s.energy;
    out.push_str("## Energy budget\n\n| term | energy [kJ] |\n| --- | --- |\n");
    let mut rows = vec![
        ("initial kinetic", e.kinetic_initial_j),
        ("sink energy ½ M V²", e.sink_j),
        ("gravity and lift work", e.gravity_lift_work_j),
    ];
    if let Some(w) = e.platen_work_j.filter(|w| *w != 0.0) {
        rows.push(("platen work (spin-up)", w));
    }
    rows.extend([
        ("strut work", e.strut_work_j),
        ("tyre work", e.tyre_work_j),
        ("attachment springs", e.attachment_energy_j),
        ("structural strain", e.strain_energy_j),
        ("structural damping", e.structural_dissipation_j),
        ("kinetic left", e.kinetic_final_j),
        ("residual", e.residual_j),
    ]);
    for (name, j) in rows {
        let _ = writeln!(out, "| {name} | {:.3} |", j / 1e3);
    }
    let _ = writeln!(
        out,
        "\nThe residual is {:.2e} of the energy put in.\n",
        e.relative_residual
    );
}

/// One case of an envelope's page.
pub struct CaseRow<'a> {
    pub summary: &'a Summary,
    /// The case's share of the study's cost (`None`: a reserve check).
    pub cost: Option<f64>,
    pub critical: bool,
}

/// The envelope's page: the aggregate, then every case with a link to its
/// own page (`CASE/index.html`).
pub fn envelope_markdown(aggregate: &str, objective: Option<f64>, cases: &[CaseRow<'_>]) -> String {
    let mut out = format!(
        "The {aggregate} over {} cases: **{}**.\n\n",
        cases.len(),
        opt(objective, 3)
    );
    out.push_str("| case | case cost | peak force [kN] | max stroke [mm] | η_s | DRI |\n| --- | --- | --- | --- | --- | --- |\n");
    for c in cases {
        let s = c.summary;
        let mark = if c.critical { " (critical)" } else { "" };
        let cost = if s.reserve_energy.is_some() && c.cost.is_none() {
            "reserve check".to_string()
        } else {
            opt(c.cost, 3)
        };
        let _ = writeln!(
            out,
            "| [{0}]({0}/index.html){mark} | {cost} | {1:.1} | {2:.1} | {3} | {4} |",
            s.case,
            s.peak_force / 1e3,
            s.max_stroke * 1e3,
            opt(s.stroke_efficiency, 4),
            opt(s.dri, 3)
        );
    }
    out.push('\n');
    out
}
