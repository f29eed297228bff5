//! A landing's modal participation ([`Breakdown`]) → the tables `lgnc sim
//! --participation` prints: per station, the rigid body and the modes that
//! carry most of its DRI; per gear, the modes that move its attachment;
//! the modes the landing excites most.
//!
//! Invariant: the rows of a station table add up to its whole (the modes
//! not listed are summed in one row).

use std::fmt::Write;

use crate::metrics::G_M_S2;
use crate::sim::participation::{Breakdown, ModeExcitation, StationBreakdown};

/// The modes listed by name in each table; the rest are summed.
const LISTED: usize = 8;

/// The tables, one after another.
pub fn text(b: &Breakdown) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "\nmodal participation ({} modes; a share is the part's value over the whole, parts add up to 100 %;\n\
         coupling: the mode's tₖ,z(station) × tₖ,z(main gears) over the rigid body's acceleration per newton at the main gears):",
        b.modes.len()
    );
    for st in &b.stations {
        station(&mut s, st, &b.modes);
    }
    for a in &b.attachments {
        let mut rows: Vec<_> = a.modes.iter().collect();
        rows.sort_by(|x, y| y.largest_z_m.total_cmp(&x.largest_z_m));
        let _ = writeln!(
            s,
            "gear {}: peak force at {:.3} s, the modes displace its attachment by {:+.2} mm there",
            a.gear,
            a.peak_force_time_s,
            a.z_at_peak_force_m * 1e3
        );
        let _ = writeln!(
            s,
            "  {:<48} {:>12} {:>12} {:>12}",
            "mode (the most displacing)", "z at peak mm", "largest z mm", "pitch mrad"
        );
        for m in rows.iter().take(LISTED.min(6)) {
            let _ = writeln!(
                s,
                "  {:<48} {:>12.3} {:>12.3} {:>12.3}",
                label(&b.modes[m.mode - 1]),
                m.z_at_peak_force_m * 1e3,
                m.largest_z_m * 1e3,
                m.largest_pitch_rad * 1e3
            );
        }
    }
    excited(&mut s, &b.modes);
    s
}

/// "3  1.99 Hz  Symmetric wing 1st bending".
fn label(m: &ModeExcitation) -> String {
    let mut d = m.description.clone();
    if d.chars().count() > 30 {
        d = d.chars().take(29).collect::<String>() + "…";
    }
    format!("{:>3} {:>7.2} Hz  {d}", m.mode, m.frequency_hz)
}

fn percent(part: f64, whole: f64) -> String {
    if whole == 0.0 {
        "—".into()
    } else {
        format!("{:.1} %", 100.0 * part / whole)
    }
}

fn station(s: &mut String, st: &StationBreakdown, modes: &[ModeExcitation]) {
    let _ = writeln!(
        s,
        "station {}: peak {:.3} g at {:.3} s, DRI {:.3} (sampled) at {:.3} s",
        st.station,
        st.peak_m_s2 / G_M_S2,
        st.peak_time_s,
        st.dri,
        st.dri_time_s
    );
    let _ = writeln!(
        s,
        "  {:<48} {:>10} {:>8} {:>8} {:>8} {:>8} {:>9}",
        "part (modes by DRI share)", "at peak g", "share", "DRI", "share", "energy", "coupling"
    );
    let rigid = st.rigid_coupling_per_kg;
    let row = |s: &mut String, name: &str, x: (f64, f64, f64), coupling: Option<f64>| {
        let (at_peak, dri, energy) = x;
        let _ = writeln!(
            s,
            "  {:<48} {:>10.3} {:>8} {:>8.3} {:>8} {:>8} {:>9}",
            name,
            at_peak / G_M_S2,
            percent(at_peak, st.peak_m_s2),
            dri,
            percent(dri, st.dri),
            percent(energy, 1.0),
            coupling.map_or(String::new(), |c| percent(c, rigid))
        );
    };
    let r = &st.rigid_body;
    row(
        s,
        "rigid body",
        (r.at_peak_m_s2, r.dri, r.energy_share),
        Some(rigid),
    );
    let mut ranked: Vec<_> = st.modes.iter().collect();
    ranked.sort_by(|a, b| b.share.dri.abs().total_cmp(&a.share.dri.abs()));
    for m in ranked.iter().take(LISTED) {
        let x = &m.share;
        let name = label(&modes[m.mode - 1]);
        row(
            s,
            &name,
            (x.at_peak_m_s2, x.dri, x.energy_share),
            Some(m.coupling_per_kg),
        );
    }
    let rest = &ranked[LISTED.min(ranked.len())..];
    if !rest.is_empty() {
        let sum = |f: fn(&crate::metrics::participation::Share) -> f64| {
            rest.iter().map(|m| f(&m.share)).sum::<f64>()
        };
        let name = format!("the other {} modes", rest.len());
        let parts = (
            sum(|x| x.at_peak_m_s2),
            sum(|x| x.dri),
            sum(|x| x.energy_share),
        );
        row(s, &name, parts, None);
    }
}

fn excited(s: &mut String, modes: &[ModeExcitation]) {
    let mut ranked: Vec<_> = modes.iter().collect();
    ranked.sort_by(|a, b| b.peak_energy_j.total_cmp(&a.peak_energy_j));
    let _ = writeln!(
        s,
        "modes the landing excites most (Q: generalised force of the gears, mass-normalised modes):"
    );
    let _ = writeln!(
        s,
        "  {:<48} {:>14} {:>14}",
        "mode", "peak energy J", "peak |Q| N/√kg"
    );
    for m in ranked.iter().take(LISTED) {
        let _ = writeln!(
            s,
            "  {:<48} {:>14.2} {:>14.1}",
            label(m),
            m.peak_energy_j,
            m.peak_generalised_force
        );
    }
}
