//! A landing recorded with its modes ([`SimResult::modal`]) → which modes
//! carry each station's vertical acceleration (its peak, DRI and energy,
//! by [`crate::metrics::participation`]), how much each mode is excited,
//! and how each mode moves each gear's attachment.
//!
//! A station's acceleration in aircraft axes is Rᵀv̇ plus the body terms
//! ω̇ × ρ, ω × (ω × ρ), 2ω × ρ̇ and ρ̈, with ρ = ρ₀ + Σₖ tₖ ηₖ, so its modal
//! term is exactly Σₖ tₖ η̈ₖ (tₖ the mode's translation at the station).
//! What the modes do not explain (the rigid body's heave and pitch, and the
//! small products of rotation and deformation) is the part called "rigid
//! body". A mode's generalised force is what its equation needs:
//! Qₖ = η̈ₖ + 2ζₖωₖη̇ₖ + ωₖ²ηₖ (mass-normalised modes; N/√kg): the gears'
//! forces and the inertia of their masses, projected on the mode. A gear's
//! attachment force is not a sum over modes (its tyre and strut respond to
//! the modes nonlinearly); what is split for it is the attachment's motion.
//!
//! Invariant: a station's parts add up to its record at every sample; every
//! number is finite (a record with a non-finite sample is refused by the
//! simulator before it gets here).

use serde::Serialize;

use super::result::{ModalRecord, SimResult};
use super::setup::Prepared;
use super::system::{cross, Aircraft, GearSlot};
use crate::metrics::participation::{participation, Share};
use crate::model::GearRole;

/// One mode: what it is and how much the landing excites it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeExcitation {
    /// 1-based, lowest frequency first (as `lgnc modes` numbers them).
    pub mode: usize,
    pub frequency_hz: f64,
    pub description: String,
    /// The largest |Qₖ| (N/√kg).
    pub peak_generalised_force: f64,
    /// The largest ½(η̇ₖ² + ωₖ²ηₖ²): kinetic plus strain energy (J).
    pub peak_energy_j: f64,
}

/// A mode's [`Share`] of one station's acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ModeShare {
    pub mode: usize,
    #[serde(flatten)]
    pub share: Share,
    /// How the mode joins the main gears to the station: tₖ,z(station) ×
    /// the mean of tₖ,z over the main-gear attachments (1/kg). A vertical
    /// force F shared by the main gears gives the station F × this × the
    /// mode's dynamic amplification (ω²/(ωₖ² − ω²) in a steady state).
    pub coupling_per_kg: f64,
}

/// One station's vertical acceleration, split.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StationBreakdown {
    pub station: String,
    /// The largest vertical acceleration (m/s²) and when (s).
    pub peak_m_s2: f64,
    pub peak_time_s: f64,
    /// The sampled DRI and the time of the largest spinal compression.
    pub dri: f64,
    pub dri_time_s: f64,
    pub rigid_body: Share,
    /// The rigid body's coupling: the station's vertical acceleration per
    /// newton of vertical force shared by the main gears (1/kg; Eq. 4.1 in
    /// three dimensions).
    pub rigid_coupling_per_kg: f64,
    /// Every mode, in mode order.
    pub modes: Vec<ModeShare>,
}

/// How one mode moves a gear's attachment.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct AttachmentMode {
    pub mode: usize,
    /// tₖ,z ηₖ at the gear's peak force (m, up positive).
    pub z_at_peak_force_m: f64,
    /// The largest |tₖ,z ηₖ| (m).
    pub largest_z_m: f64,
    /// The largest |rₖ,y ηₖ|: the attachment's pitch (rad).
    pub largest_pitch_rad: f64,
}

/// One gear's attachment and the modes that move it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AttachmentBreakdown {
    pub gear: String,
    /// The time of the gear's largest upward attachment force (s).
    pub peak_force_time_s: f64,
    /// Σₖ tₖ,z ηₖ at that time (m).
    pub z_at_peak_force_m: f64,
    pub modes: Vec<AttachmentMode>,
}

/// The participation analysis of one landing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Breakdown {
    pub modes: Vec<ModeExcitation>,
    pub stations: Vec<StationBreakdown>,
    pub attachments: Vec<AttachmentBreakdown>,
}

/// The breakdown of a landing run with [`super::SimOptions::record_modes`];
/// `None` when its modes were not recorded.
pub fn breakdown(p: &Prepared, r: &SimResult) -> Option<Breakdown> {
    let m = r.modal.as_ref()?;
    let a = &p.aircraft;
    let mains: Vec<&GearSlot> = a
        .gears
        .iter()
        .filter(|g| g.gear.role == GearRole::Main)
        .collect();
    let at_mains: Vec<f64> = (0..a.modes.len())
        .map(|k| mean(mains.iter().map(|g| g.shape[k].0[2])))
        .collect();
    let stations = a
        .stations
        .iter()
        .zip(&r.stations)
        .filter_map(|(slot, (name, accel))| {
            let shape_z: Vec<f64> = slot.shape.iter().map(|t| t[2]).collect();
            let mut b = station(name, &accel[2], &shape_z, m, r.fs_hz)?;
            b.rigid_coupling_per_kg =
                mean(mains.iter().map(|g| rigid_coupling(a, g.rho0, slot.rho0)));
            for (s, (tz, tg)) in b.modes.iter_mut().zip(shape_z.iter().zip(&at_mains)) {
                s.coupling_per_kg = tz * tg;
            }
            Some(b)
        })
        .collect();
    let attachments = p
        .aircraft
        .gears
        .iter()
        .zip(&r.gear_series)
        .map(|(g, s)| attachment(&g.gear.name, &g.shape, &s.attach_force_z_n, m, r.fs_hz))
        .collect();
    Some(Breakdown {
        modes: excitations(p, m),
        stations,
        attachments,
    })
}

/// The mean of some numbers (0 of none).
fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (n, s) = v.fold((0usize, 0.0), |(n, s), x| (n + 1, s + x));
    if n == 0 {
        0.0
    } else {
        s / n as f64
    }
}

/// The vertical acceleration at `station` (relative to the CG) per newton
/// of vertical force at `at` on the rigid airframe: 1/m + ((I⁻¹(at × e_z))
/// × station)_z.
fn rigid_coupling(a: &Aircraft, at: [f64; 3], station: [f64; 3]) -> f64 {
    let i = nalgebra::Matrix3::from_fn(|r, c| a.inertia[r][c]);
    let moment = cross(at, [0.0, 0.0, 1.0]);
    let alpha = i.try_inverse().map_or([0.0; 3], |inv| {
        (inv * nalgebra::Vector3::from(moment)).into()
    });
    1.0 / a.mass_kg + cross(alpha, station)[2]
}

fn excitations(p: &Prepared, m: &ModalRecord) -> Vec<ModeExcitation> {
    p.aircraft
        .modes
        .iter()
        .enumerate()
        .map(|(k, &(w, zeta))| {
            let series = m.eta[k].iter().zip(&m.eta_dot[k]).zip(&m.eta_ddot[k]);
            let (mut force, mut energy) = (0.0_f64, 0.0_f64);
            for ((q, qd), qdd) in series {
                force = force.max((qdd + 2.0 * zeta * w * qd + w * w * q).abs());
                energy = energy.max(0.5 * (qd * qd + w * w * q * q));
            }
            let (frequency_hz, description) = p
                .mode_labels
                .get(k)
                .cloned()
                .unwrap_or((w / std::f64::consts::TAU, String::new()));
            ModeExcitation {
                mode: k + 1,
                frequency_hz,
                description,
                peak_generalised_force: force,
                peak_energy_j: energy,
            }
        })
        .collect()
}

fn station(
    name: &str,
    total: &[f64],
    shape_z: &[f64],
    m: &ModalRecord,
    fs_hz: f64,
) -> Option<StationBreakdown> {
    let mut parts: Vec<Vec<f64>> = Vec::with_capacity(shape_z.len() + 1);
    let mut rigid = total.to_vec();
    for (tz, qdd) in shape_z.iter().zip(&m.eta_ddot) {
        let part: Vec<f64> = qdd.iter().map(|a| tz * a).collect();
        for (r, v) in rigid.iter_mut().zip(&part) {
            *r -= v;
        }
        parts.push(part);
    }
    parts.insert(0, rigid);
    let whole = participation(total, &parts, fs_hz).ok()?;
    let mut shares = whole.parts.into_iter();
    let rigid_body = shares.next()?;
    Some(StationBreakdown {
        station: name.to_string(),
        peak_m_s2: whole.peak_m_s2,
        peak_time_s: whole.peak_time_s,
        dri: whole.dri,
        dri_time_s: whole.dri_time_s,
        rigid_body,
        rigid_coupling_per_kg: 0.0,
        modes: shares
            .enumerate()
            .map(|(k, share)| ModeShare {
                mode: k + 1,
                share,
                coupling_per_kg: 0.0,
            })
            .collect(),
    })
}

fn attachment(
    gear: &str,
    shape: &[([f64; 3], [f64; 3])],
    force_z: &[f64],
    m: &ModalRecord,
    fs_hz: f64,
) -> AttachmentBreakdown {
    let at = force_z
        .iter()
        .enumerate()
        .fold(
            (0, f64::NEG_INFINITY),
            |b, (i, &v)| if v > b.1 { (i, v) } else { b },
        )
        .0;
    let largest = |c: f64, q: &[f64]| q.iter().fold(0.0_f64, |x, e| x.max((c * e).abs()));
    let modes: Vec<AttachmentMode> = shape
        .iter()
        .zip(&m.eta)
        .enumerate()
        .map(|(k, ((t, r), q))| AttachmentMode {
            mode: k + 1,
            z_at_peak_force_m: t[2] * q.get(at).copied().unwrap_or(0.0),
            largest_z_m: largest(t[2], q),
            largest_pitch_rad: largest(r[1], q),
        })
        .collect();
    AttachmentBreakdown {
        gear: gear.to_string(),
        peak_force_time_s: at as f64 / fs_hz,
        z_at_peak_force_m: modes.iter().map(|a| a.z_at_peak_force_m).sum(),
        modes,
    }
}
