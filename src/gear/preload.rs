//! A study's `static_stroke` → each chosen gear's strut preload F_p, so that
//! the strut sits at its static stroke s_st when the aircraft rests on the
//! ground (lgnc's choice; the thesis fixes ka by Eq. 5.5 instead and uses
//! no preload).
//!
//! F_p = W_strut − k_st s_st, with k_st the strut's static stiffness and
//! W_strut the axial strut load at rest: the gear's vertical ground reaction
//! from [`super::statics::ground_reactions`] (the aircraft level on its
//! gears, at the simulated mass and CG), less the weight of the gear's
//! unsprung part, over the cosine of the strut's inclination. F_p acts at
//! every stroke, like the F0 of a gas spring.

use super::statics::{ground_reactions, StaticsError};
use super::Gear;
use crate::model::StaticStroke;

/// The preload of one gear.
#[derive(Debug, Clone, PartialEq)]
pub struct GearPreload {
    /// Index of the gear in the slice given to [`preload`].
    pub index: usize,
    pub gear: String,
    /// Vertical ground reaction at rest (N).
    pub reaction_n: f64,
    /// Axial strut load at rest, W_strut (N).
    pub strut_load_n: f64,
    pub static_stiffness_n_m: f64,
    pub static_stroke_m: f64,
    /// F_p (N, compression positive).
    pub preload_n: f64,
}

/// Why a strut cannot be preloaded to its static stroke.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PreloadError {
    #[error("gear `{gear}`: its strut has a gas spring, whose F0 already preloads it; set F0 for the static stroke instead, or leave the gear out with `static_stroke = ... at gear = ...`")]
    GasSpring { gear: String },
    #[error("gear `{gear}`: its strut has no static stiffness (no spring carries a steady load), so no preload can hold it at a static stroke; add a spring in parallel, or leave the gear out with `static_stroke = ... at gear = ...`")]
    NoStaticStiffness { gear: String },
    #[error("gear `{gear}`: its static strut load is {strut_load_n:.0} N: it carries none of the aircraft at rest, so it cannot be preloaded to a static stroke")]
    NoStaticLoad { gear: String, strut_load_n: f64 },
    #[error(
        "gear `{gear}`: the spring ({stiffness_n_m:.0} N/m) is too stiff for a static stroke of {static_stroke_m:.4} m: alone it carries the static strut load of {strut_load_n:.0} N at {:.4} m ({:.3} of the stroke), so the preload would have to pull with {:.0} N; use a static stroke of at most that, or a softer spring",
        strut_load_n / stiffness_n_m,
        strut_load_n / stiffness_n_m / stroke_m,
        stiffness_n_m * static_stroke_m - strut_load_n
    )]
    SpringTooStiff {
        gear: String,
        strut_load_n: f64,
        stiffness_n_m: f64,
        static_stroke_m: f64,
        /// The total stroke (m).
        stroke_m: f64,
    },
    #[error("the aircraft cannot rest on its gears: {0}")]
    Statics(StaticsError),
}

impl PreloadError {
    /// How far a too stiff spring misses (k_st s_st − W_strut)/(k_st s_st),
    /// in (0, 1]; `None` for the other errors.
    pub fn shortfall(&self) -> Option<f64> {
        match self {
            PreloadError::SpringTooStiff {
                strut_load_n,
                stiffness_n_m,
                static_stroke_m,
                ..
            } => {
                let spring = stiffness_n_m * static_stroke_m;
                Some(((spring - strut_load_n) / spring).clamp(1e-6, 1.0))
            }
            _ => None,
        }
    }
}

/// The preload F_p of every gear with `apply[i]` that puts it at
/// `static_stroke` on the ground, with the airframe (mass `airframe_kg`, CG
/// `airframe_cg_m` in aircraft axes) and all the gears' masses under
/// gravity `g_m_s2`; the caller sets `strut.preload_n`.
pub fn preload(
    gears: &[&Gear],
    apply: &[bool],
    airframe_kg: f64,
    airframe_cg_m: [f64; 3],
    static_stroke: StaticStroke,
    g_m_s2: f64,
) -> Result<Vec<GearPreload>, PreloadError> {
    assert_eq!(gears.len(), apply.len(), "one flag per gear");
    // Mass and CG (x, y) of airframe and gears; the stroke moves the
    // unsprung parts along z only, so the extended gear will do.
    let mut mass = airframe_kg;
    let mut moment = [
        airframe_kg * airframe_cg_m[0],
        airframe_kg * airframe_cg_m[1],
    ];
    let mut contacts = Vec::with_capacity(gears.len());
    for g in gears.iter() {
        for p in &g.points {
            let [d, ..] = p.kinematics(0.0, 0.0, 0.0, 0.0);
            mass += p.mass_kg;
            moment[0] += p.mass_kg * (g.attach_m[0] + d[0]);
            moment[1] += p.mass_kg * (g.attach_m[1] + d[1]);
        }
        // The gear's reaction acts at the centroid of its tyres' contacts.
        let mut c = [0.0; 2];
        for t in &g.tyres {
            let [d, ..] = g.points[t.point].kinematics(0.0, 0.0, 0.0, 0.0);
            c[0] += g.attach_m[0] + d[0];
            c[1] += g.attach_m[1] + d[1];
        }
        let k = g.tyres.len().max(1) as f64;
        contacts.push([c[0] / k, c[1] / k]);
    }
    let cg = [moment[0] / mass, moment[1] / mass];
    let reactions =
        ground_reactions(mass * g_m_s2, cg, &contacts).map_err(PreloadError::Statics)?;
    let mut out = Vec::new();
    for (index, ((g, r), on)) in gears.iter().zip(reactions).zip(apply).enumerate() {
        if !on {
            continue;
        }
        let name = g.name.clone();
        if g.strut.has_gas_spring() {
            return Err(PreloadError::GasSpring { gear: name });
        }
        let k = g.strut.static_stiffness_n_m;
        if !(k > 0.0 && k.is_finite()) {
            return Err(PreloadError::NoStaticStiffness { gear: name });
        }
        let unsprung_kg: f64 = g
            .points
            .iter()
            .filter(|p| p.sliding)
            .map(|p| p.mass_kg)
            .sum();
        // The strut axis, compression upwards: ∂d/∂s of a sliding point.
        let axis = g
            .points
            .iter()
            .find(|p| p.sliding)
            .map_or([0.0, 0.0, 1.0], |p| p.kinematics(0.0, 0.0, 0.0, 0.0)[1]);
        let cos = axis[2] / (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
        let load = (r - unsprung_kg * g_m_s2) / cos;
        if load.is_nan() || load <= 0.0 {
            return Err(PreloadError::NoStaticLoad {
                gear: name,
                strut_load_n: load,
            });
        }
        let s_st = static_stroke.stroke_m(g.strut.stroke_m);
        let fp = load - k * s_st;
        if fp < 0.0 {
            return Err(PreloadError::SpringTooStiff {
                gear: name,
                strut_load_n: load,
                stiffness_n_m: k,
                static_stroke_m: s_st,
                stroke_m: g.strut.stroke_m,
            });
        }
        out.push(GearPreload {
            index,
            gear: name,
            reaction_n: r,
            strut_load_n: load,
            static_stiffness_n_m: k,
            static_stroke_m: s_st,
            preload_n: fp,
        });
    }
    Ok(out)
}
