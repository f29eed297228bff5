//! Chapters 3–4 of `lgnc report`, from `DIR/chapter4.lgn` (Chapter 4's
//! baseline: the Case-4 tail-down landing at MLM with the OP strut): the
//! A220's modes beside Table 3.11, the MLM mass properties of Section 4.2,
//! Table 4.1 (cockpit comfort at the four flexibility levels), Table 4.2
//! (the attachment stiffness), Table 4.3 (Eq. 4.1) and Figures 4.1–4.3,
//! and the claims of Chapter 4 checked on lgnc's results.
//!
//! Every thesis number comes from the thesis's tables (`thesis-tables.toml`);
//! the results are the typed [`Chapters34`] of the report's JSON.

mod claims;
mod markdown;

use std::path::Path;

use rayon::prelude::*;
use serde::Serialize;

use super::{thesis_rows, tnum};
use crate::airframe::{self, analysis::Analysis, frf, Options};
use crate::model::{AircraftId, Flexibility, Model, StudyDef};
use crate::sim::{self, SimOptions, SimResult};

pub use markdown::{claim_lines, section, FigureLinks};

/// The study file of Chapter 4 in the report's directory.
pub const FILE: &str = "chapter4.lgn";

/// The factor on the attachment stiffness that stands for the thesis's
/// "rigid" attachment. The attachment spring stays a degree of freedom of
/// the gear, so an infinite stiffness cannot be simulated; ×1000 puts the
/// gear's pitch about its attachment three orders of magnitude stiffer
/// (its frequency ~32 times higher, beyond the 100 Hz cut-off of the
/// airframe modes), so the deflection angle falls by 99.9 % — the thesis's
/// −100 % to the table's precision — while the integration stays short.
pub const RIGID_ATTACHMENT_FACTOR: f64 = 1e3;

/// Table 4.2's columns: lgnc's name, the factor on the baseline stiffness,
/// the key of the thesis's column.
const VARIANTS: [(&str, f64, &str); 3] = [
    ("half", 0.5, "half_stiffness_pct"),
    ("double", 2.0, "double_stiffness_pct"),
    ("rigid", RIGID_ATTACHMENT_FACTOR, "rigid_pct"),
];

/// Table 4.1's rows in the thesis's spelling (its "Fully-Flexible" is `full`).
fn thesis_label(f: Flexibility) -> &'static str {
    match f {
        Flexibility::Rigid => "Rigid",
        Flexibility::Wings => "Wings",
        Flexibility::WingsAndFuselage => "Wings & Fuselage",
        Flexibility::Full => "Fully-Flexible",
    }
}

/// lgnc's value beside the thesis's, and lgnc's relative difference.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Pair {
    pub lgnc: Option<f64>,
    pub thesis: Option<f64>,
    /// (lgnc − thesis) / thesis.
    pub relative_difference: Option<f64>,
}

impl Pair {
    fn new(lgnc: Option<f64>, thesis: Option<f64>) -> Pair {
        let relative_difference = match (lgnc, thesis) {
            (Some(l), Some(t)) if t != 0.0 => Some((l - t) / t),
            _ => None,
        };
        Pair {
            lgnc,
            thesis,
            relative_difference,
        }
    }
}

/// Chapters 3–4 in the report's JSON (`chapters_3_4`).
#[derive(Debug, Clone, Serialize)]
pub struct Chapters34 {
    /// Table 3.11: each thesis mode at OEM and MLM.
    pub table_3_11: Vec<ModeRow>,
    /// lgnc's modes up to the highest frequency of Table 3.11 that match no row.
    pub unlisted_modes: Vec<UnlistedMode>,
    /// Section 4.2: mass, CG and pitch inertia at MLM.
    pub mass_properties_mlm: MassProperties,
    /// Table 4.1: cockpit comfort at the four flexibility levels.
    pub table_4_1: Vec<FlexRow>,
    /// Table 4.2: the attachment-stiffness study, fully flexible.
    pub table_4_2: AttachmentStudy,
    /// Table 4.3: Eq. 4.1 with the thesis's inputs and with lgnc's.
    pub table_4_3: RigidAccelerations,
    /// Figure 4.3's FRF, summarised per station.
    pub figure_4_3: FrfSummary,
    /// The claims of Chapter 4 on lgnc's results.
    pub claims: Vec<Claim>,
}

/// One row of Table 3.11 at one mass configuration.
#[derive(Debug, Clone, Serialize)]
pub struct ModeRow {
    pub mode: String,
    pub config: String,
    /// lgnc's mode number (1 = the lowest flexible mode) with this description.
    pub lgnc_mode: Option<usize>,
    pub frequency_hz: Pair,
}

/// An lgnc mode that Table 3.11 does not list.
#[derive(Debug, Clone, Serialize)]
pub struct UnlistedMode {
    pub config: String,
    pub number: usize,
    pub description: String,
    pub frequency_hz: f64,
}

/// Mass, CG and Iyy about the CG at MLM (the aircraft's gear as point masses).
#[derive(Debug, Clone, Serialize)]
pub struct MassProperties {
    pub mass_kg: Pair,
    pub cg_x_m: Pair,
    pub iyy_kg_m2: Pair,
}

/// One flexibility level of Table 4.1 (cockpit) with the landing's loads.
#[derive(Debug, Clone, Serialize)]
pub struct FlexRow {
    pub flexibility: String,
    pub thesis_row: String,
    pub dri: Pair,
    pub peak_accel_g: Pair,
    pub peak_lumbar_accel_g: Pair,
    pub bl_psd_g2_per_hz: Pair,
    pub avg_jerk_g_per_s: Pair,
    /// The main gears' peak attachment force, summed (N; Figure 4.1).
    pub peak_mlg_force_n: f64,
    /// The cockpit's largest vertical acceleration (m/s², gravity removed; Figure 4.2).
    pub peak_cockpit_accel_m_s2: f64,
}

/// Table 4.2's four response parameters of one landing.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct AttachmentMetrics {
    /// The main gears' peak vertical attachment force, summed (N).
    pub max_force_n: f64,
    /// The mean over the three stations of the peak seat acceleration (g).
    pub max_avg_accel_g: f64,
    /// The largest deflection angle of a main gear (deg).
    pub max_angle_deg: f64,
    /// The largest torque at a main-gear attachment (N·m).
    pub max_torque_n_m: f64,
}

/// One parameter's percent difference from the baseline.
#[derive(Debug, Clone, Serialize)]
pub struct PercentRow {
    pub parameter: String,
    pub lgnc_pct: f64,
    pub thesis_pct: Option<f64>,
}

/// One stiffness of Table 4.2.
#[derive(Debug, Clone, Serialize)]
pub struct AttachmentVariant {
    pub name: String,
    /// Factor on the baseline attachment stiffness.
    pub factor: f64,
    pub metrics: AttachmentMetrics,
    pub percent: Vec<PercentRow>,
}

/// Table 4.2: the baseline and its three variants.
#[derive(Debug, Clone, Serialize)]
pub struct AttachmentStudy {
    /// The main gear's attachment stiffness in the model (N·m/deg).
    pub baseline_n_m_per_deg: f64,
    pub baseline: AttachmentMetrics,
    pub variants: Vec<AttachmentVariant>,
}

/// The inputs of Eq. 4.1.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Eq41Inputs {
    pub force_n: f64,
    pub mass_kg: f64,
    pub x_cg_m: f64,
    pub x_f_m: f64,
    pub iyy_kg_m2: f64,
}

impl Eq41Inputs {
    fn at(&self, x_ref: f64) -> f64 {
        frf::eq_4_1(
            self.force_n,
            self.mass_kg,
            self.x_cg_m,
            self.x_f_m,
            self.iyy_kg_m2,
            x_ref,
        )
    }
}

/// One station of Table 4.3.
#[derive(Debug, Clone, Serialize)]
pub struct Eq41Station {
    pub station: String,
    pub thesis_x_m: Option<f64>,
    pub lgnc_x_m: Option<f64>,
    /// The thesis's printed acceleration (m/s²).
    pub printed_m_s2: Option<f64>,
    /// Eq. 4.1 with the thesis's printed inputs at its station.
    pub thesis_inputs_m_s2: Option<f64>,
    /// Eq. 4.1 with lgnc's MLM mass properties at lgnc's station.
    pub lgnc_m_s2: Option<f64>,
}

/// Table 4.3 and the check of its consistency.
#[derive(Debug, Clone, Serialize)]
pub struct RigidAccelerations {
    pub thesis_inputs: Option<Eq41Inputs>,
    pub lgnc_inputs: Eq41Inputs,
    pub stations: Vec<Eq41Station>,
    /// The printed accelerations' least-squares slope in x (s⁻²).
    pub printed_slope_s2: Option<f64>,
    /// F (x_f − x_CG) / Iyy from the printed inputs (s⁻²).
    pub inputs_slope_s2: Option<f64>,
    /// Whether the printed accelerations agree with the printed inputs to 1 %.
    pub printed_consistent: Option<bool>,
}

/// One station of Figure 4.3.
#[derive(Debug, Clone, Serialize)]
pub struct FrfStation {
    pub name: String,
    pub rigid_m_s2: f64,
    /// The magnitude at the lowest frequency of the grid.
    pub low_frequency_m_s2: f64,
    /// The mean magnitude above the first flexible mode.
    pub mean_above_first_mode_m_s2: f64,
    pub peak_m_s2: f64,
    pub peak_hz: f64,
}

/// Figure 4.3's FRF at MLM, fully flexible.
#[derive(Debug, Clone, Serialize)]
pub struct FrfSummary {
    /// The total force, shared by the main-gear attachments (N).
    pub force_n: f64,
    pub low_frequency_hz: f64,
    pub first_mode_hz: Option<f64>,
    pub stations: Vec<FrfStation>,
}

/// A claim of Chapter 4 with lgnc's verdict and numbers.
#[derive(Debug, Clone, Serialize)]
pub struct Claim {
    pub statement: String,
    pub holds: Option<bool>,
    pub evidence: String,
}

/// Chapters 3–4 computed, with what the figures draw.
pub struct Computed {
    pub data: Chapters34,
    /// One landing per flexibility level, stiffest first.
    pub levels: Vec<(Flexibility, SimResult)>,
    pub frf: frf::Frf,
}

/// The study of `chapter4.lgn`, its aircraft and the landings' options.
struct Setup<'m> {
    model: &'m Model,
    study: &'m StudyDef,
    aircraft: AircraftId,
}

/// Computes Chapters 3–4 from the compiled `chapter4.lgn` (in `pool`'s threads).
pub fn compute(model: &Model, thesis: &toml::Value) -> Result<Computed, String> {
    let (_, item, study) = model
        .root_defs::<StudyDef>()
        .next()
        .ok_or_else(|| format!("{FILE} defines no study"))?;
    let aircraft = study
        .landing()
        .map(|(a, _)| a.aircraft)
        .ok_or_else(|| format!("study `{}` of {FILE} is not a landing", item.name))?;
    let s = Setup {
        model,
        study,
        aircraft,
    };
    let (analyses, runs) =
        rayon::join(|| [analyse(&s, "OEM"), analyse(&s, "MLM")], || landings(&s));
    let [oem, mlm] = analyses;
    let (oem, mlm) = (oem?, mlm?);
    let mut runs = runs?;
    let variants = runs.split_off(Flexibility::ALL.len());
    let levels: Vec<(Flexibility, SimResult)> = Flexibility::ALL.into_iter().zip(runs).collect();
    let full = &levels[levels.len() - 1].1;
    let (frf, figure_4_3) = frf_of(&s, &mlm, thesis);
    let mut data = Chapters34 {
        table_3_11: modes_table(&[("OEM", &oem), ("MLM", &mlm)], thesis),
        unlisted_modes: unlisted(&[("OEM", &oem), ("MLM", &mlm)], thesis),
        mass_properties_mlm: mass_properties(&mlm, thesis),
        table_4_1: levels
            .iter()
            .map(|(f, r)| flex_row(*f, r, thesis))
            .collect(),
        table_4_2: attachment(&s, full, &variants, thesis),
        table_4_3: rigid_accelerations(&s, &mlm, thesis),
        figure_4_3,
        claims: Vec::new(),
    };
    data.claims = claims::check(&data);
    Ok(Computed { data, levels, frf })
}

/// The aircraft's modal analysis at `config`, fully flexible, its gear as
/// point masses (as `lgnc modes`).
fn analyse(s: &Setup<'_>, config: &str) -> Result<Analysis, String> {
    let def = s.model.get(s.model.get(s.aircraft).airframe);
    let opts = Options {
        config: Some(config.to_string()),
        flexibility: Flexibility::Full,
        extra: airframe::gear_points(s.model, s.aircraft)
            .into_iter()
            .map(|g| g.1)
            .collect(),
        ..Options::default()
    };
    airframe::analyse(def, &opts).map_err(|e| format!("the modal analysis at {config}: {e}"))
}

/// The landings: the four flexibility levels, then Table 4.2's variants
/// fully flexible, all in parallel.
fn landings(s: &Setup<'_>) -> Result<Vec<SimResult>, String> {
    let mut jobs: Vec<(Flexibility, f64)> = Flexibility::ALL.iter().map(|f| (*f, 1.0)).collect();
    jobs.extend(VARIANTS.iter().map(|v| (Flexibility::Full, v.1)));
    jobs.par_iter()
        .map(|&(f, factor)| land(s, f, factor))
        .collect()
}

/// One landing at a flexibility and attachment-stiffness factor.
fn land(s: &Setup<'_>, flexibility: Flexibility, factor: f64) -> Result<SimResult, String> {
    let o = SimOptions {
        flexibility: Some(flexibility),
        attachment_factor: (factor != 1.0).then_some(factor),
        ..SimOptions::default()
    };
    let what = || format!("{} landing, attachment ×{factor}", flexibility.name());
    let basis = sim::study_basis(s.model, s.study, &o).map_err(|e| format!("{}: {e}", what()))?;
    sim::design_point(s.model, s.study, &o, &basis)
        .map(|(_, r)| r)
        .map_err(|e| format!("{}: {e}", what()))
}

fn text<'t>(v: &'t toml::Value, key: &str) -> Option<&'t str> {
    v.get(key).and_then(|x| x.as_str())
}

/// Table 3.11: each thesis row matched to lgnc's first mode of that description.
fn modes_table(analyses: &[(&str, &Analysis)], thesis: &toml::Value) -> Vec<ModeRow> {
    let mut out = Vec::new();
    for row in thesis_rows(thesis, "table_3_11") {
        let name = text(row, "mode").unwrap_or_default();
        for (config, a) in analyses {
            let found = a.modes.iter().position(|m| m.description == name);
            out.push(ModeRow {
                mode: name.to_string(),
                config: config.to_string(),
                lgnc_mode: found.map(|i| i + 1),
                frequency_hz: Pair::new(
                    found.map(|i| a.modes[i].frequency_hz),
                    tnum(Some(row), &config.to_lowercase()),
                ),
            });
        }
    }
    out
}

/// lgnc's modes up to Table 3.11's highest frequency that the table does not name.
fn unlisted(analyses: &[(&str, &Analysis)], thesis: &toml::Value) -> Vec<UnlistedMode> {
    let rows = thesis_rows(thesis, "table_3_11");
    let names: Vec<&str> = rows.iter().filter_map(|r| text(r, "mode")).collect();
    let mut out = Vec::new();
    for (config, a) in analyses {
        let top = rows
            .iter()
            .filter_map(|r| tnum(Some(r), &config.to_lowercase()))
            .fold(0.0, f64::max);
        for (i, m) in a.modes.iter().enumerate() {
            let first = a.modes.iter().position(|n| n.description == m.description) == Some(i);
            if m.frequency_hz <= top && !(first && names.contains(&m.description.as_str())) {
                out.push(UnlistedMode {
                    config: config.to_string(),
                    number: i + 1,
                    description: m.description.clone(),
                    frequency_hz: m.frequency_hz,
                });
            }
        }
    }
    out
}

fn mass_properties(mlm: &Analysis, thesis: &toml::Value) -> MassProperties {
    let mp = thesis
        .get("scalars")
        .and_then(|s| s.get("mass_properties_MLM"));
    MassProperties {
        mass_kg: Pair::new(Some(mlm.mass_kg), tnum(mp, "mass_kg")),
        cg_x_m: Pair::new(Some(mlm.cg[0]), tnum(mp, "cg_x_m")),
        iyy_kg_m2: Pair::new(Some(mlm.inertia[1][1]), tnum(mp, "Iyy_kg_m2")),
    }
}

/// The index of the cockpit station (by name, else the first).
pub fn cockpit(r: &SimResult) -> usize {
    r.stations
        .iter()
        .position(|(n, _)| n.eq_ignore_ascii_case("cockpit"))
        .unwrap_or(0)
}

/// The main gears' vertical attachment force at each sample, summed (N).
pub fn mlg_force(r: &SimResult) -> Vec<f64> {
    let mut sum = vec![0.0; r.time_s.len()];
    for (g, s) in r.gears.iter().zip(&r.gear_series) {
        if g.main {
            for (a, f) in sum.iter_mut().zip(&s.attach_force_z_n) {
                *a += f;
            }
        }
    }
    sum
}

fn flex_row(f: Flexibility, r: &SimResult, thesis: &toml::Value) -> FlexRow {
    let label = thesis_label(f);
    let t = thesis_rows(thesis, "table_4_1")
        .into_iter()
        .find(|row| text(row, "flexibility") == Some(label));
    let c = cockpit(r);
    let m = r.comfort.as_ref().and_then(|(s, _)| s.get(c));
    let pair = |v: Option<f64>, key: &str| Pair::new(v, tnum(t, key));
    FlexRow {
        flexibility: f.name().to_string(),
        thesis_row: label.to_string(),
        dri: pair(m.map(|m| m.dri), "dri"),
        peak_accel_g: pair(m.map(|m| m.peak_seat_accel_g), "peak_accel_g"),
        peak_lumbar_accel_g: pair(m.map(|m| m.peak_lumbar_accel_g), "peak_lumbar_accel_g"),
        bl_psd_g2_per_hz: pair(m.map(|m| m.bl_psd_g2_per_hz), "bl_psd_g2_per_Hz"),
        avg_jerk_g_per_s: pair(m.map(|m| m.avg_jerk_g_per_s), "avg_jerk_g_per_s"),
        peak_mlg_force_n: r.peak_force_n,
        peak_cockpit_accel_m_s2: r.stations.get(c).map_or(f64::NAN, |(_, a)| {
            a[2].iter().fold(0.0, |m, v| m.max(v.abs()))
        }),
    }
}

fn attachment_metrics(r: &SimResult) -> AttachmentMetrics {
    let main = || r.gears.iter().filter(|g| g.main);
    AttachmentMetrics {
        max_force_n: r.peak_force_n,
        max_avg_accel_g: r
            .comfort
            .as_ref()
            .map_or(f64::NAN, |(_, mean)| mean.peak_seat_accel_g),
        max_angle_deg: main().map(|g| g.max_angle_deg.abs()).fold(0.0, f64::max),
        max_torque_n_m: main().map(|g| g.peak_torque_n_m.abs()).fold(0.0, f64::max),
    }
}

/// Table 4.2's parameters: the thesis's row label and the metric.
/// One of Table 4.2's response parameters of a landing.
type Metric = fn(&AttachmentMetrics) -> f64;

const PARAMETERS: [(&str, Metric); 4] = [
    ("Max. Force", |m| m.max_force_n),
    ("Max. Avg. Acceleration", |m| m.max_avg_accel_g),
    ("Max. LG Deflection Angle", |m| m.max_angle_deg),
    ("Max. Torque at LG Attachment", |m| m.max_torque_n_m),
];

fn attachment(
    s: &Setup<'_>,
    base: &SimResult,
    runs: &[SimResult],
    thesis: &toml::Value,
) -> AttachmentStudy {
    let baseline = attachment_metrics(base);
    let rows = thesis_rows(thesis, "table_4_2");
    let variants = VARIANTS
        .iter()
        .zip(runs)
        .map(|((name, factor, key), r)| {
            let metrics = attachment_metrics(r);
            let percent = PARAMETERS
                .iter()
                .map(|(label, get)| PercentRow {
                    parameter: label.to_string(),
                    lgnc_pct: 100.0 * (get(&metrics) - get(&baseline)) / get(&baseline),
                    thesis_pct: tnum(
                        rows.iter()
                            .find(|r| text(r, "parameter") == Some(label))
                            .copied(),
                        key,
                    ),
                })
                .collect();
            AttachmentVariant {
                name: name.to_string(),
                factor: *factor,
                metrics,
                percent,
            }
        })
        .collect();
    AttachmentStudy {
        baseline_n_m_per_deg: main_gear_stiffness(s).to_radians(),
        baseline,
        variants,
    }
}

/// The largest main-gear attachment stiffness of the model (N·m/rad).
fn main_gear_stiffness(s: &Setup<'_>) -> f64 {
    let a = s.model.get(s.aircraft);
    a.gears
        .iter()
        .zip(&a.roles)
        .filter(|(_, role)| **role == crate::model::GearRole::Main)
        .map(|(g, _)| s.model.get(*g).attachment_stiffness)
        .fold(0.0, f64::max)
}

/// The main-gear attachments of the aircraft (the mirrored gear's two sides).
fn loaded_points(s: &Setup<'_>) -> Vec<(String, [f64; 3])> {
    airframe::gear_points(s.model, s.aircraft)
        .into_iter()
        .filter(|(n, _)| n.contains('.'))
        .map(|(n, g)| (n, g.at))
        .collect()
}

fn lgnc_inputs(s: &Setup<'_>, mlm: &Analysis, force_n: f64) -> Eq41Inputs {
    let loaded = loaded_points(s);
    Eq41Inputs {
        force_n,
        mass_kg: mlm.mass_kg,
        x_cg_m: mlm.cg[0],
        x_f_m: loaded.iter().map(|g| g.1[0]).sum::<f64>() / loaded.len().max(1) as f64,
        iyy_kg_m2: mlm.inertia[1][1],
    }
}

fn thesis_inputs(t43: Option<&toml::Value>) -> Option<Eq41Inputs> {
    let inp = t43?.get("inputs");
    Some(Eq41Inputs {
        force_n: tnum(inp, "F_N")?,
        mass_kg: tnum(inp, "m_kg")?,
        x_cg_m: tnum(inp, "xCG_m")?,
        x_f_m: tnum(inp, "xf_m")?,
        iyy_kg_m2: tnum(inp, "Iyy_kg_m2")?,
    })
}

/// The least-squares slope of y over x.
fn slope(points: &[(f64, f64)]) -> Option<f64> {
    let n = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x / n, b + y / n));
    let sxx: f64 = points.iter().map(|(x, _)| (x - mx).powi(2)).sum();
    let sxy: f64 = points.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    (points.len() >= 2 && sxx > 0.0).then(|| sxy / sxx)
}

fn rigid_accelerations(s: &Setup<'_>, mlm: &Analysis, thesis: &toml::Value) -> RigidAccelerations {
    let t43 = thesis.get("table_4_3");
    let ti = thesis_inputs(t43);
    let force = ti.map_or(f64::NAN, |t| t.force_n);
    let li = lgnc_inputs(s, mlm, force);
    let lgnc_stations = &s.model.get(s.model.get(s.aircraft).airframe).stations;
    let stations: Vec<Eq41Station> = thesis_rows(thesis, "table_4_3")
        .into_iter()
        .enumerate()
        .map(|(i, row)| {
            let x = tnum(Some(row), "x");
            let lx = lgnc_stations.get(i).map(|st| st.at_m[0]);
            Eq41Station {
                station: text(row, "station").unwrap_or_default().to_string(),
                thesis_x_m: x,
                lgnc_x_m: lx,
                printed_m_s2: tnum(Some(row), "acceleration"),
                thesis_inputs_m_s2: ti.zip(x).map(|(t, x)| t.at(x)),
                lgnc_m_s2: lx.map(|x| li.at(x)),
            }
        })
        .collect();
    let printed: Vec<(f64, f64)> = stations
        .iter()
        .filter_map(|st| st.thesis_x_m.zip(st.printed_m_s2))
        .collect();
    let consistent = stations
        .iter()
        .map(|st| {
            st.printed_m_s2
                .zip(st.thesis_inputs_m_s2)
                .map(|(p, c)| ((p - c) / c).abs() <= 0.01)
        })
        .collect::<Option<Vec<bool>>>()
        .map(|v| v.iter().all(|b| *b));
    RigidAccelerations {
        thesis_inputs: ti,
        lgnc_inputs: li,
        stations,
        printed_slope_s2: slope(&printed),
        inputs_slope_s2: ti.map(|t| t.force_n * (t.x_f_m - t.x_cg_m) / t.iyy_kg_m2),
        printed_consistent: consistent,
    }
}

/// Figure 4.3's frequencies: 0.1 Hz to 100 Hz, 100 a decade.
fn frf_grid() -> Vec<f64> {
    (0..=300)
        .map(|i| 10f64.powf(-1.0 + i as f64 / 100.0))
        .collect()
}

/// Figure 4.3: the FRF at the stations for the total force of the
/// thesis's Section 4.2 shared by the main-gear attachments.
fn frf_of(s: &Setup<'_>, mlm: &Analysis, thesis: &toml::Value) -> (frf::Frf, FrfSummary) {
    let mp = thesis
        .get("scalars")
        .and_then(|s| s.get("mass_properties_MLM"));
    let force = tnum(mp, "frf_total_force_N").unwrap_or(f64::NAN);
    let af = s.model.get(s.model.get(s.aircraft).airframe);
    let mut points: Vec<(String, [f64; 3], bool)> = af
        .stations
        .iter()
        .map(|st| (st.name.clone(), st.at_m, true))
        .collect();
    let ns = points.len();
    let loaded = loaded_points(s);
    points.extend(loaded.iter().map(|(n, at)| (n.clone(), *at, false)));
    let basis = mlm.basis(&points);
    let share = force / loaded.len().max(1) as f64;
    let forces: Vec<(usize, f64)> = (0..loaded.len()).map(|i| (ns + i, share)).collect();
    let grid = frf_grid();
    let r = frf::compute(&basis, &forces, &(0..ns).collect::<Vec<_>>(), &grid);
    let first = mlm.modes.first().map(|m| m.frequency_hz);
    let stations = (0..ns).map(|i| frf_station(&r, i, first)).collect();
    let summary = FrfSummary {
        force_n: force,
        low_frequency_hz: grid[0],
        first_mode_hz: first,
        stations,
    };
    (r, summary)
}

fn frf_station(r: &frf::Frf, i: usize, first: Option<f64>) -> FrfStation {
    let m = &r.magnitude[i];
    let above: Vec<f64> = r
        .freq_hz
        .iter()
        .zip(m)
        .filter(|(f, _)| first.is_some_and(|f1| **f > f1))
        .map(|(_, v)| *v)
        .collect();
    let (k, peak) = m.iter().enumerate().fold(
        (0, 0.0),
        |acc, (k, v)| if *v > acc.1 { (k, *v) } else { acc },
    );
    FrfStation {
        name: r.stations[i].clone(),
        rigid_m_s2: r.rigid[i].abs(),
        low_frequency_m_s2: m.first().copied().unwrap_or(f64::NAN),
        mean_above_first_mode_m_s2: above.iter().sum::<f64>() / above.len().max(1) as f64,
        peak_m_s2: peak,
        peak_hz: r.freq_hz[k],
    }
}

/// Figures 4.1–4.3 as SVG in `figures`, and the Markdown that shows them
/// (a figure that cannot be written is warned about and left out).
pub fn draw(c: &Computed, figures: &Path) -> FigureLinks {
    use crate::render::axis::Quantity;
    use crate::render::chapter4::{frf_log_svg, time_histories_svg, Series};
    let series = |f: &dyn Fn(&SimResult) -> Vec<f64>| -> Vec<Series> {
        c.levels
            .iter()
            .map(|(l, r)| (l.name().to_string(), r.time_s.clone(), f(r)))
            .collect()
    };
    let force = series(&mlg_force);
    let accel = series(&|r| {
        r.stations
            .get(cockpit(r))
            .map_or_else(Vec::new, |s| s.1[2].clone())
    });
    let svgs = [
        (
            "fig-4-1-mlg-force.svg",
            "Figure 4.1: MLG force at four flexibility levels",
            time_histories_svg(
                "Figure 4.1: MLG force (both gears), Case 4 at MLM",
                "vertical MLG force",
                Quantity::Force,
                &force,
            ),
        ),
        (
            "fig-4-2-cockpit.svg",
            "Figure 4.2: cockpit acceleration at four flexibility levels",
            time_histories_svg(
                "Figure 4.2: cockpit acceleration (gravity removed), Case 4 at MLM",
                "vertical acceleration",
                Quantity::Acceleration,
                &accel,
            ),
        ),
        (
            "fig-4-3-frf.svg",
            "Figure 4.3: FRF at the fuselage stations",
            frf_log_svg(
                &c.frf,
                "Figure 4.3: FRF to the MLG force at MLM, fully flexible",
            ),
        ),
    ];
    let mut links = FigureLinks::default();
    for (k, (file, alt, svg)) in svgs.iter().enumerate() {
        match crate::render::write_file(&figures.join(file), svg) {
            Ok(()) => {
                let md = format!("![{alt}](figures/{file})\n\n");
                if k < 2 {
                    links.flexibility.push_str(&md);
                } else {
                    links.frf.push_str(&md);
                }
            }
            Err(e) => super::super::output::warn(e.to_string()),
        }
    }
    links
}
