//! Checked tyres, roads, gears, aircraft, landing cases, drop tests and studies.

use super::{
    AircraftId, AirframeId, DropTestId, Expr, GearId, GearRole, LandingId, Net, RoadId, TyreId,
};
use crate::adams;
use crate::source::Span;
use crate::units::Dim;

/// A checked constant.
#[derive(Debug, Clone, PartialEq)]
pub struct ConstDef {
    pub value: f64,
    pub dim: Option<Dim>,
}

/// A tyre: AIR_BASIC data in SI units.
#[derive(Debug, Clone)]
pub struct TyreDef {
    pub data: adams::Tyre,
    /// The property file it was read from, if any.
    pub file: Option<std::path::PathBuf>,
}

/// A road surface.
#[derive(Debug, Clone)]
pub enum RoadDef {
    /// Read from an `.rdf` file.
    File {
        data: adams::Road,
        path: std::path::PathBuf,
    },
    /// An infinite flat road at height `z_m` with friction coefficient `mu`.
    Flat { z_m: f64, mu: f64 },
}

/// A tyre on a gear's axle.
#[derive(Debug, Clone)]
pub struct TyrePlacement {
    pub tyre: TyreId,
    /// Lateral position of the wheel centre (global y, right positive).
    pub y_m: f64,
    pub span: Span,
}

/// Masses of a gear's structural parts (Table 3.7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearMasses {
    pub body_kg: f64,
    pub piston_kg: f64,
    pub axle_kg: f64,
}

/// Lengths of a gear's structural parts (Table 3.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearLengths {
    pub body_m: f64,
    pub piston_m: f64,
    pub axle_m: f64,
}

/// A landing gear: attachment, strut, masses and tyres.
#[derive(Debug, Clone)]
pub struct GearDef {
    /// Attachment point (x, y, z) in aircraft axes.
    pub attach_m: [f64; 3],
    /// Whether the gear stands for a mirrored left/right pair (y and −y).
    pub mirror: bool,
    /// The role its block states (`role = nose;`); `None`: the default rule
    /// of [`GearRole::resolve`], applied per aircraft in [`AircraftDef::roles`].
    pub role: Option<GearRole>,
    pub stroke_m: f64,
    /// Torsional stiffness of the fore-aft attachment (N·m/rad).
    pub attachment_stiffness: f64,
    pub masses: GearMasses,
    pub lengths: Option<GearLengths>,
    /// The strut's bearings (`bearings { lower; upper; }`), which a
    /// `bearing_friction` needs.
    pub bearings: Option<Bearings>,
    pub tyres: Vec<TyrePlacement>,
    /// Spin inertia of one wheel (tyre + rim), kg·m².
    pub wheel_inertia_kg_m2: f64,
    /// Mass of one wheel (tyre + rim), kg.
    pub wheel_mass_kg: f64,
    pub strut: Net,
    pub strut_span: Span,
}

/// A gear's field replaced by a `with` override.
#[derive(Debug, Clone)]
pub struct GearOverride {
    pub gear: GearId,
    pub strut: Net,
    pub span: Span,
}

/// An aircraft: an airframe with gears.
#[derive(Debug, Clone)]
pub struct AircraftDef {
    pub airframe: AirframeId,
    pub gears: Vec<GearId>,
    /// The role of each gear of `gears` (same order and length): stated, or
    /// by the default rule of [`GearRole::resolve`] among these gears.
    pub roles: Vec<GearRole>,
    pub road: Option<RoadId>,
}

/// An aircraft reference with overrides (`a220_300 with mlg.strut = L2(...)`).
#[derive(Debug, Clone)]
pub struct AircraftRef {
    pub aircraft: AircraftId,
    pub overrides: Vec<GearOverride>,
    pub span: Span,
}

/// Where a gear's strut bearings are (the gear's `bearings` block), and
/// the normal loads a transverse force at the axle puts on them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bearings {
    /// The lower bearing (in the cylinder's mouth) above the axle at full
    /// extension (m); it comes closer as the strut strokes.
    pub lower_m: f64,
    /// The upper bearing (on the piston's top) above the axle (m), fixed
    /// to the piston; the separation upper − lower + s grows with stroke.
    pub upper_m: f64,
}

impl Bearings {
    /// N_upper + N_lower (N) at stroke s under a transverse force `t_n` at
    /// the axle: the piston is a beam on two supports, overhanging by
    /// ℓ = lower − s to the axle, the supports b = upper − lower + s apart,
    /// so N_upper = |t| ℓ / b and N_lower = |t| (ℓ + b) / b.
    pub fn normal_load_n(&self, s: f64, t_n: f64) -> f64 {
        let l = (self.lower_m - s).max(0.0);
        let b = self.upper_m - self.lower_m + s;
        t_n.abs() * (2.0 * l + b) / b
    }
}

/// A landing case (Table 3.18).
#[derive(Debug, Clone, PartialEq)]
pub struct LandingDef {
    pub mass_kg: f64,
    pub forward_m_s: f64,
    pub sink_m_s: f64,
    pub lateral_m_s: f64,
    pub pitch_rad: f64,
    pub roll_rad: f64,
    pub yaw_rad: f64,
    /// Mass configuration of the airframe (`OEM`, `MLM`, `MTOM`, ...).
    pub config: Option<String>,
    /// Where `config` is written.
    pub config_span: Option<Span>,
    /// `reserve_energy = true`: the case is the reserve-energy descent of
    /// CS 25.723(b), and a run reports whether a strut bottoms and the
    /// stroke left.
    pub reserve_energy: bool,
}

/// How a drop test represents the wing lift of `lift` (the ratio L of
/// lift to weight).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RigLift {
    /// A constant upward force L·W on the carriage (a lift device, or a
    /// simulation of one).
    Force,
    /// No lift force; the dropped mass is the effective mass of former
    /// 14 CFR 23.725(b), W_e = W (h + (1 − L) d) / (h + d), with h the free
    /// drop height and d the tyre deflection plus the vertical axle travel:
    /// `travel_m` when the rig states it, else d from the drop itself
    /// (iterated until W_e and d agree).
    EffectiveMass { travel_m: Option<f64> },
}

/// A drop-test rig (CS 25.723): one leg of a gear under a carriage that
/// moves only vertically, dropped onto a flat platen.
#[derive(Debug, Clone, PartialEq)]
pub struct DropTestDef {
    /// The gear; of a mirrored gear, the leg its block declares.
    pub gear: GearId,
    /// W/g: the share of the aircraft's mass the leg carries, gear included (kg).
    pub mass_kg: f64,
    /// Vertical speed at the first tyre contact (m/s).
    pub sink_m_s: f64,
    /// Free drop height h = v² / 2g (or as written) (m).
    pub height_m: f64,
    /// L: lift / weight, 0 ≤ L ≤ 1.
    pub lift_ratio: f64,
    pub lift: RigLift,
    /// Speed of the platen under the wheel (m/s): the wheel spins up as on
    /// a landing at that forward speed; 0: no spin-up.
    pub ground_speed_m_s: f64,
    /// Pitch of the gear (rad, the strut's top aft of its axle positive, as
    /// the aircraft's nose-up pitch).
    pub attitude_rad: f64,
}

impl DropTestDef {
    /// The effective dropped mass of former 14 CFR 23.725(b) at travel d:
    /// W_e = W (h + (1 − L) d) / (h + d).
    pub fn effective_mass_kg(&self, travel_m: f64) -> f64 {
        let (h, l) = (self.height_m, self.lift_ratio);
        self.mass_kg * (h + (1.0 - l) * travel_m) / (h + travel_m)
    }
}

/// What a study simulates: an aircraft landing in one or more cases, or a
/// drop test.
#[derive(Debug, Clone)]
pub enum Subject {
    Landing {
        aircraft: AircraftRef,
        /// `case = c` or `cases = [c1, c2, …]`: at least one, no repeats.
        cases: Vec<LandingId>,
        /// How the cases' costs make the study's cost (one case: itself).
        aggregate: Aggregate,
    },
    Drop(RigRef),
}

/// How a multi-case study combines its cases' costs (`aggregate = …`).
/// Constraints hold in every case whatever the aggregate.
#[derive(Debug, Clone, PartialEq)]
pub enum Aggregate {
    /// The largest cost (the default): the design is as good as its worst case.
    Worst,
    /// The mean of the costs.
    Mean,
    /// Σ w_k c_k / Σ w_k, one weight ≥ 0 per case, not all zero. A case of
    /// weight 0 only constrains.
    Weighted(Vec<f64>),
}

impl Aggregate {
    /// Each case's share of the aggregate, `None` for a case left out
    /// (`costs[k]` is `None`): c_k for `worst`, c_k / n for `mean`, and
    /// w_k c_k / Σ w for `weighted`, n and Σ w over the cases counted.
    fn contributions(&self, costs: &[Option<f64>]) -> Vec<Option<f64>> {
        let n = costs.iter().flatten().count() as f64;
        match self {
            Aggregate::Worst => costs.to_vec(),
            Aggregate::Mean => costs.iter().map(|c| c.map(|c| c / n)).collect(),
            Aggregate::Weighted(w) => {
                let total: f64 = costs
                    .iter()
                    .zip(w)
                    .filter(|(c, _)| c.is_some())
                    .map(|(_, w)| w)
                    .sum();
                costs
                    .iter()
                    .zip(w)
                    .map(|(c, w)| c.map(|c| w * c / total))
                    .collect()
            }
        }
    }

    /// The study's cost from the cases' costs (in case order; `None`: a
    /// case the cost does not count).
    pub fn combine(&self, costs: &[Option<f64>]) -> f64 {
        let parts = self.contributions(costs).into_iter().flatten();
        match self {
            Aggregate::Worst => parts.fold(f64::NEG_INFINITY, f64::max),
            Aggregate::Mean | Aggregate::Weighted(_) => parts.sum(),
        }
    }

    /// The critical case: the one with the largest share of the aggregate
    /// (for `worst`, the one that sets it); ties go to the earlier case.
    pub fn critical(&self, costs: &[Option<f64>]) -> Option<usize> {
        let parts = self.contributions(costs);
        let mut best: Option<(usize, f64)> = None;
        for (k, c) in parts.iter().enumerate() {
            if let Some(c) = *c {
                if best.is_none_or(|(_, b)| c > b) {
                    best = Some((k, c));
                }
            }
        }
        best.map(|(k, _)| k)
    }

    /// Which cases the cost and the constraints count: all but the
    /// reserve-energy cases (`reserve[k]`), which in a study with other
    /// cases only have to be survived (no strut bottoms); all of them when
    /// every case is one.
    pub fn scored(reserve: &[bool]) -> Vec<bool> {
        if reserve.iter().all(|r| *r) {
            vec![true; reserve.len()]
        } else {
            reserve.iter().map(|r| !r).collect()
        }
    }

    /// As written in a study (`worst`, `mean`, `weighted`).
    pub fn name(&self) -> &'static str {
        match self {
            Aggregate::Worst => "worst",
            Aggregate::Mean => "mean",
            Aggregate::Weighted(_) => "weighted",
        }
    }
}

/// A drop-test reference with its strut override (`mlg_rig with mlg.strut = oleo(...)`).
#[derive(Debug, Clone)]
pub struct RigRef {
    pub rig: DropTestId,
    /// At most one: the rig's gear.
    pub overrides: Vec<GearOverride>,
    pub span: Span,
}

/// A design variable of a study.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignVar {
    pub name: String,
    pub span: Span,
    pub dim: Option<Dim>,
    pub lo: f64,
    pub hi: f64,
    pub start: Option<f64>,
    /// Grid points for sweeps.
    pub points: Option<usize>,
    pub log: bool,
}

/// Comparison operators of constraints.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CmpOp {
    Le,
    Lt,
    Ge,
    Gt,
}

/// `subject to a <= b <= c`: a chain of comparisons.
#[derive(Debug, Clone, PartialEq)]
pub struct Constraint {
    pub operands: Vec<Expr>,
    pub ops: Vec<CmpOp>,
    pub span: Span,
}

/// Optimisation and sampling methods.
#[derive(Debug, Clone, PartialEq)]
pub enum Method {
    /// One simulation (no design variables).
    Simulate,
    /// A full-factorial grid over the design variables.
    Grid,
    /// The grid, then the local method from its best point (Section 5.1's
    /// DOE refined by pattern search).
    GridRefine(Box<Method>),
    NelderMead(SearchOptions),
    PatternSearch(SearchOptions),
    MultiStart {
        inner: Box<Method>,
        starts: usize,
        seed: u64,
    },
    /// Levenberg–Marquardt on the residuals of the study's `record`s (a
    /// calibration); the stopping rules as the local searches'.
    LeastSquares(SearchOptions),
}

/// Stopping rules shared by the local searches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SearchOptions {
    pub tol_x: f64,
    pub tol_fun: f64,
    pub max_iterations: Option<usize>,
    /// Pattern search only: poll points evaluated at once (default 2).
    pub poll_batch: Option<usize>,
}

impl SearchOptions {
    /// Levenberg–Marquardt's defaults (MATLAB lsqnonlin's tolerances, 1e-6).
    pub fn least_squares() -> SearchOptions {
        SearchOptions {
            tol_x: 1e-6,
            tol_fun: 1e-6,
            max_iterations: None,
            poll_batch: None,
        }
    }
}

impl Default for SearchOptions {
    fn default() -> Self {
        // MATLAB fminsearch / patternsearch defaults.
        SearchOptions {
            tol_x: 1e-4,
            tol_fun: 1e-4,
            max_iterations: None,
            poll_batch: None,
        }
    }
}

/// How flexible the airframe is in a simulation (Section 4.1.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flexibility {
    Rigid,
    Wings,
    WingsAndFuselage,
    Full,
}

impl Flexibility {
    /// Every level, stiffest first.
    pub const ALL: [Flexibility; 4] = [
        Flexibility::Rigid,
        Flexibility::Wings,
        Flexibility::WingsAndFuselage,
        Flexibility::Full,
    ];

    /// The level's one spelling, in the language and on the command line
    /// alike (`flexibility = wings_and_fuselage;`, `--flexibility
    /// wings_and_fuselage`), and as every output prints it.
    pub fn name(self) -> &'static str {
        match self {
            Flexibility::Rigid => "rigid",
            Flexibility::Wings => "wings",
            Flexibility::WingsAndFuselage => "wings_and_fuselage",
            Flexibility::Full => "full",
        }
    }

    /// A level from its name or an accepted alias of the middle level
    /// (`wings+fuselage`, `wings-and-fuselage`, `wings_fuselage`).
    pub fn parse(s: &str) -> Option<Flexibility> {
        match s {
            "wings+fuselage" | "wings-and-fuselage" | "wings_fuselage" => {
                Some(Flexibility::WingsAndFuselage)
            }
            _ => Flexibility::ALL.into_iter().find(|f| f.name() == s),
        }
    }
}

/// A study: simulations of an aircraft in a landing case or of a drop
/// test, possibly over design variables.
#[derive(Debug, Clone)]
pub struct StudyDef {
    pub subject: Subject,
    pub vars: Vec<DesignVar>,
    pub constraints: Vec<Constraint>,
    /// The cost; `None` means Eq. 3.36.
    pub objective: Option<Expr>,
    pub method: Method,
    pub flexibility: Flexibility,
    pub cutoff_hz: Option<f64>,
    pub tolerance: Option<f64>,
    pub duration_s: Option<f64>,
    /// `static_stroke`: preload the struts' static springs so that the gears
    /// sit at this stroke on the ground (`None`: no preload).
    pub preload: Option<Preload>,
    /// The measured records a calibration fits (`record NAME { ... }`);
    /// empty for any other study.
    pub records: Vec<FitRecord>,
}

/// A measured record of a calibration study, read and checked.
#[derive(Debug, Clone, PartialEq)]
pub struct FitRecord {
    pub name: String,
    pub span: Span,
    pub path: std::path::PathBuf,
    /// The rig it was measured on: the study's, or the record's `rig`.
    pub rig: Option<DropTestId>,
    /// The record's time at the first tyre contact (s): simulated time is
    /// record time − t0.
    pub t0_s: f64,
    pub data: crate::record::Record,
    /// One weight per channel of `data`, ≥ 0.
    pub weights: Vec<f64>,
}

impl StudyDef {
    /// The strut overrides (`with gear.strut = ...`), of either subject.
    pub fn overrides(&self) -> &[GearOverride] {
        match &self.subject {
            Subject::Landing { aircraft, .. } => &aircraft.overrides,
            Subject::Drop(r) => &r.overrides,
        }
    }

    /// The same, to bind a design point into.
    pub fn overrides_mut(&mut self) -> &mut Vec<GearOverride> {
        match &mut self.subject {
            Subject::Landing { aircraft, .. } => &mut aircraft.overrides,
            Subject::Drop(r) => &mut r.overrides,
        }
    }

    /// The aircraft and cases of a landing study; `None` for a drop test.
    pub fn landing(&self) -> Option<(&AircraftRef, &[LandingId])> {
        match &self.subject {
            Subject::Landing {
                aircraft, cases, ..
            } => Some((aircraft, cases)),
            Subject::Drop(_) => None,
        }
    }

    /// The landing cases of the study (empty for a drop test).
    pub fn cases(&self) -> &[LandingId] {
        self.landing().map_or(&[], |(_, c)| c)
    }

    /// The cases' aggregate (`worst` for a drop test, which has no cases).
    pub fn aggregate(&self) -> &Aggregate {
        match &self.subject {
            Subject::Landing { aggregate, .. } => aggregate,
            Subject::Drop(_) => &Aggregate::Worst,
        }
    }
}

/// A static stroke: a fraction of a gear's total stroke or a length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StaticStroke {
    /// 0 < fraction < 1 of the total stroke.
    Fraction(f64),
    /// 0 < length < the total stroke (m).
    LengthM(f64),
}

impl StaticStroke {
    /// The static stroke (m) of a strut whose total stroke is `stroke_m`.
    pub fn stroke_m(self, stroke_m: f64) -> f64 {
        match self {
            StaticStroke::Fraction(f) => f * stroke_m,
            StaticStroke::LengthM(s) => s,
        }
    }
}

/// A study's `static_stroke` and the gears it applies to.
#[derive(Debug, Clone, PartialEq)]
pub struct Preload {
    pub static_stroke: StaticStroke,
    /// The gear definitions it applies to (`at gear = ...`); empty: every gear.
    pub gears: Vec<GearId>,
}

impl Preload {
    /// Whether the preload applies to the gear definition `gear`.
    pub fn applies_to(&self, gear: GearId) -> bool {
        self.gears.is_empty() || self.gears.contains(&gear)
    }
}
