//! The claims of Chapter 4 (Sections 4.1–4.2) checked on lgnc's results:
//! each a statement, a verdict and the numbers it rests on.

use super::{AttachmentStudy, Chapters34, Claim, FlexRow, FrfSummary};

/// The empennage's flexibility counts as negligible for the load below this
/// relative change of the peak MLG force (wings_and_fuselage → full).
const NEGLIGIBLE: f64 = 0.02;

/// Table 4.2: a parameter moves "strongly" beyond this change (%) and
/// "little" below [`LITTLE_PCT`].
const STRONG_PCT: f64 = 10.0;
const LITTLE_PCT: f64 = 5.0;

/// The FRF counts as "near the rigid value" within this relative difference.
const NEAR_RIGID: f64 = 0.05;

fn claim(statement: &str, holds: Option<bool>, evidence: String) -> Claim {
    Claim {
        statement: statement.to_string(),
        holds,
        evidence,
    }
}

fn kn(v: f64) -> String {
    format!("{:.1} kN", v / 1e3)
}

/// Every claim, in the order of the chapter.
pub fn check(d: &Chapters34) -> Vec<Claim> {
    let mut v = loads(&d.table_4_1);
    v.extend(comfort(&d.table_4_1));
    v.extend(stiffness(&d.table_4_2));
    v.extend(frequency(&d.figure_4_3, &d.table_4_1));
    v
}

fn level<'r>(rows: &'r [FlexRow], name: &str) -> Option<&'r FlexRow> {
    rows.iter().find(|r| r.flexibility == name)
}

/// Section 4.1.1, "Vertical Landing Gear Loads".
fn loads(rows: &[FlexRow]) -> Vec<Claim> {
    let force = |n: &str| level(rows, n).map(|r| r.peak_mlg_force_n);
    let all = rows
        .iter()
        .map(|r| format!("{} {}", r.flexibility, kn(r.peak_mlg_force_n)))
        .collect::<Vec<_>>()
        .join(", ");
    let reduces = force("full").zip(force("rigid")).map(|(f, r)| f < r);
    let change = force("full")
        .zip(force("wings_and_fuselage"))
        .map(|(f, w)| (f - w) / w);
    vec![
        claim(
            "airframe flexibility reduces the peak MLG load (fully flexible against rigid)",
            reduces,
            format!("peak force of both main gears: {all}"),
        ),
        claim(
            "the empennage's flexibility changes the MLG load negligibly (wings_and_fuselage against full, within 2 %)",
            change.map(|c| c.abs() < NEGLIGIBLE),
            change.map_or_else(|| "not computed".into(), |c| format!("{:+.2} %", 100.0 * c)),
        ),
    ]
}

/// Section 4.1.1, "Accelerations in Fuselage" and Table 4.1.
fn comfort(rows: &[FlexRow]) -> Vec<Claim> {
    let dri: Vec<Option<f64>> = rows.iter().map(|r| r.dri.lgnc).collect();
    let rising = dri
        .iter()
        .copied()
        .collect::<Option<Vec<f64>>>()
        .map(|d| d.windows(2).all(|w| w[1] > w[0]));
    let listed = rows
        .iter()
        .map(|r| {
            format!(
                "{} {} (thesis {})",
                r.flexibility,
                num(r.dri.lgnc),
                num(r.dri.thesis)
            )
        })
        .collect::<Vec<_>>()
        .join(", ");
    let (rigid, full) = (level(rows, "rigid"), level(rows, "full"));
    let params = |r: &FlexRow| {
        [
            r.dri.lgnc,
            r.peak_accel_g.lgnc,
            r.peak_lumbar_accel_g.lgnc,
            r.bl_psd_g2_per_hz.lgnc,
            r.avg_jerk_g_per_s.lgnc,
        ]
    };
    let higher = rigid.zip(full).and_then(|(r, f)| {
        params(r)
            .iter()
            .zip(params(f))
            .map(|(a, b)| a.zip(b).map(|(a, b)| b > a))
            .collect::<Option<Vec<bool>>>()
            .map(|v| v.iter().all(|b| *b))
    });
    let ratios = rigid.zip(full).map_or_else(String::new, |(r, f)| {
        let names = ["DRI", "peak", "lumbar", "BL-PSD", "jerk"];
        names
            .iter()
            .zip(params(r).iter().zip(params(f)))
            .map(|(n, (a, b))| format!("{n} ×{}", num(a.zip(b).map(|(a, b)| b / a))))
            .collect::<Vec<_>>()
            .join(", ")
    });
    let mut wings_note = String::new();
    if rising == Some(false) {
        wings_note = "; why flexible wings change lgnc's cockpit DRI so little: [validation.md](validation.md#wing-flexibility)".into();
    }
    vec![
        claim(
            "the cockpit DRI rises with each component made flexible (rigid < wings < wings_and_fuselage < full)",
            rising,
            format!("cockpit DRI {listed}{wings_note}"),
        ),
        claim(
            "every cockpit comfort parameter of Table 4.1 is higher fully flexible than rigid",
            higher,
            format!("full / rigid: {ratios}"),
        ),
    ]
}

fn num(v: Option<f64>) -> String {
    v.map_or_else(|| "–".into(), |v| format!("{v:.3}"))
}

/// Section 4.1.2 and Table 4.2.
fn stiffness(t: &AttachmentStudy) -> Vec<Claim> {
    let pct = |param: usize| -> Vec<f64> {
        t.variants
            .iter()
            .filter_map(|v| v.percent.get(param).map(|p| p.lgnc_pct))
            .collect()
    };
    let show = |param: usize| {
        t.variants
            .iter()
            .filter_map(|v| {
                v.percent
                    .get(param)
                    .map(|p| format!("{} {:+.2} %", v.name, p.lgnc_pct))
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    // Half and double (the first two variants) move angle and torque strongly.
    let strong = |param: usize| pct(param).iter().take(2).all(|p| p.abs() > STRONG_PCT);
    let little = |param: usize| pct(param).iter().all(|p| p.abs() < LITTLE_PCT);
    vec![
        claim(
            "the attachment stiffness moves the gear's deflection angle and the attachment torque strongly (more than 10 % at half and at double stiffness)",
            Some(strong(2) && strong(3)),
            format!("angle: {}; torque: {}", show(2), show(3)),
        ),
        claim(
            "the attachment stiffness moves the vertical MLG force and the average peak acceleration little (less than 5 % at every stiffness)",
            Some(little(0) && little(1)),
            format!("force: {}; acceleration: {}", show(0), show(1)),
        ),
    ]
}

/// Section 4.2: the FRF against the rigid airframe.
fn frequency(f: &FrfSummary, rows: &[FlexRow]) -> Vec<Claim> {
    let near = f
        .stations
        .iter()
        .all(|s| ((s.low_frequency_m_s2 - s.rigid_m_s2) / s.rigid_m_s2).abs() < NEAR_RIGID);
    let low = f
        .stations
        .iter()
        .map(|s| {
            format!(
                "{} {:.3} / {:.3}",
                s.name, s.low_frequency_m_s2, s.rigid_m_s2
            )
        })
        .collect::<Vec<_>>()
        .join(", ");
    let above = f
        .stations
        .iter()
        .all(|s| s.mean_above_first_mode_m_s2 > s.rigid_m_s2);
    let high = f
        .stations
        .iter()
        .map(|s| {
            format!(
                "{} mean {:.3}, peak {:.3} at {:.2} Hz, rigid {:.3}",
                s.name, s.mean_above_first_mode_m_s2, s.peak_m_s2, s.peak_hz, s.rigid_m_s2
            )
        })
        .collect::<Vec<_>>()
        .join("; ");
    let (rigid, full) = (level(rows, "rigid"), level(rows, "full"));
    let both = rigid.zip(full).map(|(r, f)| {
        (
            f.peak_mlg_force_n < r.peak_mlg_force_n && f.peak_cockpit_accel_m_s2 > r.peak_cockpit_accel_m_s2,
            format!(
                "peak MLG force {} rigid, {} full; peak cockpit acceleration {:.2} m/s² rigid, {:.2} m/s² full",
                kn(r.peak_mlg_force_n),
                kn(f.peak_mlg_force_n),
                r.peak_cockpit_accel_m_s2,
                f.peak_cockpit_accel_m_s2
            ),
        )
    });
    vec![
        claim(
            "the FRF is near the rigid airframe's value at low frequency (within 5 % at the lowest frequency)",
            (!f.stations.is_empty()).then_some(near),
            format!("at {} Hz, m/s² FRF / rigid: {low}", f.low_frequency_hz),
        ),
        claim(
            "above the first eigenmode the FRF lies above the rigid value (its mean, at every station)",
            f.first_mode_hz.and((!f.stations.is_empty()).then_some(above)),
            format!(
                "first mode {} Hz; m/s²: {high}",
                num(f.first_mode_hz)
            ),
        ),
        claim(
            "the flexible airframe lands with a lower force but higher cockpit accelerations than the rigid one",
            both.as_ref().map(|b| b.0),
            both.map_or_else(|| "not computed".into(), |b| b.1),
        ),
    ]
}
