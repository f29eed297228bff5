//! Equations of motion: a 6-DOF rigid airframe with large rotations and
//! mean-axis flexible modes, and per gear a stroke s and a fore-aft angle β
//! carrying point masses, a strut with internal states, and tyres with
//! wheel spin and slip lag.
//!
//! Generalised speeds u = (V inertial, ω body, η̇, ṡ and β̇ per gear). Gear
//! point masses enter by Kane's method: v_P = J_P u, so M = M_airframe +
//! Σ m_P J_Pᵀ J_P (+ b∞ on each stroke) and M u̇ = Q − Σ m_P J_Pᵀ (J̇_P u).
//! The airframe in mean axes: m V̇ = F, I ω̇ + ω × I ω = M_cg, η̈ + 2ζω η̇ +
//! ω² η = Q_η. Lift equals the total weight, acts at the aircraft's CG
//! (a body-fixed point) and does not load the modes: modal coordinates are
//! measured from the 1-g flight shape, as gravity on the airframe (uniform,
//! mean axes) excites no mode either.

use crate::gear::{Gear, GearPoint};
use crate::tyre::{self, Contact, TyreOptions};

use super::integrator::{fd_columns, Iteration, OdeSystem, RhsError};
use super::mass::MassFactor;
use super::modal_iteration::{ForceColumns, ModalIteration};

/// Standard gravity used by the thesis (m/s²).
pub const G: f64 = 9.81;

/// Per-gear modal data: translation and rotation of each mode at the attachment.
#[derive(Debug, Clone)]
pub struct GearSlot {
    pub gear: Gear,
    /// Attachment relative to the airframe CG, aircraft axes (m).
    pub rho0: [f64; 3],
    /// Per mode: (translation, rotation) at the attachment.
    pub shape: Vec<([f64; 3], [f64; 3])>,
    /// Offset of the first network state in y.
    pub net_at: usize,
    /// Offset of the first tyre's (spin, slip) in y.
    pub tyre_at: usize,
}

/// A station whose acceleration is reported.
#[derive(Debug, Clone)]
pub struct StationSlot {
    pub name: String,
    pub rho0: [f64; 3],
    pub shape: Vec<[f64; 3]>,
}

/// The assembled system.
#[derive(Debug, Clone)]
pub struct Aircraft {
    pub mass_kg: f64,
    pub inertia: [[f64; 3]; 3],
    /// (ω_n rad/s, ζ) per mode.
    pub modes: Vec<(f64, f64)>,
    pub gears: Vec<GearSlot>,
    pub stations: Vec<StationSlot>,
    /// Per mode: the largest displacement per unit modal coordinate at a
    /// gear wheel or a station (m), which sets the mode's error weight.
    pub mode_reach: Vec<f64>,
    /// Per gear: its points grouped by how they move (see [`MassGroup`]).
    mass_groups: Vec<Vec<MassGroup>>,
    /// Lift (N, up) and its body-fixed point relative to the airframe CG.
    pub lift_n: f64,
    pub lift_at: [f64; 3],
    pub road_z_m: f64,
    pub tyre_options: TyreOptions,
    /// Generalised coordinates (= speeds) count.
    pub nq: usize,
    pub n_tyres: usize,
    pub quad_at: usize,
    pub n: usize,
    scratch: Scratch,
    /// The structured iteration matrix, once a Jacobian has been taken
    /// (with more modes than attachment rows, see [`Aircraft::modal_w`]).
    modal_w: Option<Box<ModalIteration>>,
    /// A drop-test rig ([`Aircraft::into_rig`]): the body's speeds other
    /// than the vertical one are held, and one more quadrature integrates
    /// the work of that constraint.
    pub rig: bool,
    /// When set, every evaluation at a step's start or candidate end
    /// ([`OdeSystem::rhs_at_end`]) records its output quantities here, so
    /// that after an accepted step it holds those at the step's end, with
    /// the mass factor assembled there (what [`Aircraft::probe_in_step`]
    /// would give at that state, for free).
    pub(crate) end_probe: Option<Probe>,
}

/// The body speeds a drop-test rig holds: V_x, V_y and ω.
const RIG_HELD: [usize; 5] = [0, 1, 3, 4, 5];

/// Points of a gear that move as one body along the gear frame's y axis
/// (same length below the attachment, both sliding or both not: the axle and
/// its wheels), for the mass matrix: their mass at its centre, and the
/// second moment Σ m (y − ȳ)².
#[derive(Debug, Clone, Copy)]
struct MassGroup {
    centre: GearPoint,
    spread: f64,
}

/// Groups `points` into [`MassGroup`]s, in the order of their first point.
fn mass_groups(points: &[GearPoint]) -> Vec<MassGroup> {
    let mut groups: Vec<(GearPoint, Vec<GearPoint>)> = Vec::new();
    for p in points {
        let same = |g: &GearPoint| g.sliding == p.sliding && g.length_m == p.length_m;
        match groups.iter_mut().find(|(g, _)| same(g)) {
            Some((_, members)) => members.push(*p),
            None => groups.push((*p, vec![*p])),
        }
    }
    groups
        .into_iter()
        .map(|(first, members)| {
            let mass: f64 = members.iter().map(|p| p.mass_kg).sum();
            let y_mean = members.iter().map(|p| p.mass_kg * p.y_m).sum::<f64>() / mass;
            let spread = members
                .iter()
                .map(|p| p.mass_kg * (p.y_m - y_mean).powi(2))
                .sum();
            MassGroup {
                centre: GearPoint {
                    mass_kg: mass,
                    y_m: y_mean,
                    ..first
                },
                spread,
            }
        })
        .collect()
}

/// Per-gear sums of one evaluation.
#[derive(Debug, Clone, Copy, Default)]
struct GearSums {
    /// Strut force without the inerter term (N).
    strut_nonacc: f64,
    /// Power of the tyre forces (W) and the summed tyre forces (N).
    tyre_power: f64,
    tyre_fz: f64,
    tyre_fx: f64,
}

#[derive(Debug, Clone, Default)]
struct Scratch {
    /// The mass matrix of the last full evaluation, factored if `factored`.
    mass: Option<MassFactor>,
    factored: bool,
    f: Vec<f64>,
    ud: Vec<f64>,
    gear_sums: Vec<GearSums>,
    /// Per gear: its attachment's modal motion at the evaluated state.
    attach: Vec<Attachment>,
    /// With a probe: each gear point's external force and kinematics, gear
    /// by gear, for its share of the attachment force.
    probe_points: Vec<ProbePoint>,
    /// The derivative [`Aircraft::probe_in_step`] computes and discards.
    probe_dy: Vec<f64>,
    /// Per gear, in an [`Accel::Forces`] evaluation: the force and moment
    /// its points put on the attachment (gear frame, 6), whose products
    /// with the mode shapes are the modal forces.
    wrench: Vec<f64>,
}

/// Where an evaluation's accelerations u̇ come from.
#[derive(Debug, Clone, Copy)]
enum Accel {
    /// The mass matrix assembled and factored at the state: f itself.
    Solve,
    /// The factor of the last [`Accel::Solve`] evaluation (assembled here
    /// only if there is none): the Jacobian's difference columns and the
    /// output samples.
    Frozen,
    /// No mass matrix at all: the speeds' rows of dy get the generalised
    /// forces F of M u̇ = F instead, and the quadratures take u̇ = 0 (the
    /// structured Jacobian's difference columns, [`Aircraft::force_columns`]).
    Forces,
}

/// What the right-hand side saw at one state (for output).
#[derive(Debug, Clone, Default)]
pub struct Probe {
    /// Per gear: total strut force including b∞ s̈ (N).
    pub strut_n: Vec<f64>,
    /// Per gear: force of the gear on the airframe, inertial (N).
    pub attach_n: Vec<[f64; 3]>,
    /// Per gear: summed tyre vertical and longitudinal forces (N).
    pub tyre_fz_n: Vec<f64>,
    pub tyre_fx_n: Vec<f64>,
    /// Per tyre: vertical force (N), spin (rad/s).
    pub tyre_each_fz_n: Vec<f64>,
    pub spin_rad_s: Vec<f64>,
    /// Per station: kinematic acceleration in aircraft axes (m/s²).
    pub station_accel: Vec<[f64; 3]>,
    /// Per gear: stop force (N).
    pub stop_n: Vec<f64>,
    /// Per mode: its acceleration η̈ₖ.
    pub modal_accel: Vec<f64>,
}

impl Probe {
    /// Overwrites `self` with the quadratic through `nodes` (the quantities
    /// at θ = 0, ½ and 1 of a step) at θ: a sample between them.
    pub(crate) fn quadratic(&mut self, nodes: [&Probe; 3], theta: f64) {
        let w = [
            2.0 * (theta - 0.5) * (theta - 1.0),
            -4.0 * theta * (theta - 1.0),
            2.0 * theta * (theta - 0.5),
        ];
        let at = |a: f64, m: f64, b: f64| w[0] * a + w[1] * m + w[2] * b;
        let list = |out: &mut Vec<f64>, pick: fn(&Probe) -> &Vec<f64>| {
            out.clear();
            let [a, m, b] = nodes.map(pick);
            out.extend(a.iter().zip(m).zip(b).map(|((a, m), b)| at(*a, *m, *b)));
        };
        list(&mut self.strut_n, |p| &p.strut_n);
        list(&mut self.tyre_fz_n, |p| &p.tyre_fz_n);
        list(&mut self.tyre_fx_n, |p| &p.tyre_fx_n);
        list(&mut self.tyre_each_fz_n, |p| &p.tyre_each_fz_n);
        list(&mut self.spin_rad_s, |p| &p.spin_rad_s);
        list(&mut self.stop_n, |p| &p.stop_n);
        list(&mut self.modal_accel, |p| &p.modal_accel);
        let triple = |out: &mut Vec<[f64; 3]>, pick: fn(&Probe) -> &Vec<[f64; 3]>| {
            out.clear();
            let [a, m, b] = nodes.map(pick);
            let v = a.iter().zip(m).zip(b);
            out.extend(v.map(|((a, m), b)| std::array::from_fn(|i| at(a[i], m[i], b[i]))));
        };
        triple(&mut self.attach_n, |p| &p.attach_n);
        triple(&mut self.station_accel, |p| &p.station_accel);
    }

    /// Empties every list, keeping the allocations for the next state.
    fn clear(&mut self) {
        self.strut_n.clear();
        self.attach_n.clear();
        self.tyre_fz_n.clear();
        self.tyre_fx_n.clear();
        self.tyre_each_fz_n.clear();
        self.spin_rad_s.clear();
        self.station_accel.clear();
        self.stop_n.clear();
        self.modal_accel.clear();
    }
}

pub(crate) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn scale(a: [f64; 3], k: f64) -> [f64; 3] {
    [a[0] * k, a[1] * k, a[2] * k]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// Body-to-inertial rotation R = Rz(a3) Ry(a2) Rx(a1).
pub fn rotation(e: [f64; 3]) -> [[f64; 3]; 3] {
    let (s1, c1) = e[0].sin_cos();
    let (s2, c2) = e[1].sin_cos();
    let (s3, c3) = e[2].sin_cos();
    [
        [c3 * c2, c3 * s2 * s1 - s3 * c1, c3 * s2 * c1 + s3 * s1],
        [s3 * c2, s3 * s2 * s1 + c3 * c1, s3 * s2 * c1 - c3 * s1],
        [-s2, c2 * s1, c2 * c1],
    ]
}
pub(crate) fn mul(r: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [dot(r[0], v), dot(r[1], v), dot(r[2], v)]
}
pub(crate) fn mul_t(r: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    [
        r[0][0] * v[0] + r[1][0] * v[1] + r[2][0] * v[2],
        r[0][1] * v[0] + r[1][1] * v[1] + r[2][1] * v[2],
        r[0][2] * v[0] + r[1][2] * v[1] + r[2][2] * v[2],
    ]
}

/// `v` turned by the small modal rotation `rot`: (I + [θ×]) v.
fn turned(rot: [f64; 3], v: [f64; 3]) -> [f64; 3] {
    add(v, cross(rot, v))
}

/// `start` plus Σₖ (tₖ qₖ, rₖ qₖ) over the modes' attachment shapes, summed
/// mode by mode: an attachment's position and rotation (q = η), their rates
/// (η̇) or accelerations (η̈).
fn modal_sum(
    shape: &[([f64; 3], [f64; 3])],
    q: &[f64],
    start: [[f64; 3]; 2],
) -> ([f64; 3], [f64; 3]) {
    let [mut a, mut b] = start;
    for ((t, r), &e) in shape.iter().zip(q) {
        a = add(a, scale(*t, e));
        b = add(b, scale(*r, e));
    }
    (a, b)
}

/// What the attachment force needs of a gear point, kept from the force
/// pass of a probed evaluation: its external force, and the parts of its
/// acceleration that do not depend on u̇.
#[derive(Debug, Clone, Copy)]
struct ProbePoint {
    force: [f64; 3],
    rho: [f64; 3],
    d: [f64; 3],
    ds: [f64; 3],
    db: [f64; 3],
    /// J̇ u (inertial).
    bias: [f64; 3],
}

/// Body-frame kinematics of a gear point (see [`Aircraft::point_body`]).
struct BodyPoint {
    /// Position relative to the airframe CG, and its rate relative to the body.
    rho: [f64; 3],
    rho_dot: [f64; 3],
    /// The gear-frame offset d(s, β) before the modal rotation.
    d: [f64; 3],
    /// Partial velocities of ṡ and β̇ (body axes).
    ds: [f64; 3],
    db: [f64; 3],
    /// The velocity-product part of ρ̈.
    acc: [f64; 3],
}

/// An attachment's position relative to the airframe CG and its small
/// modal rotation θ = Σ rₖ ηₖ, with their rates relative to the body.
#[derive(Debug, Clone, Copy, Default)]
struct Attachment {
    rho: [f64; 3],
    rot: [f64; 3],
    rho_dot: [f64; 3],
    rot_dot: [f64; 3],
}

/// Kinematics of one gear point.
pub(crate) struct PointKin {
    /// Inertial position and velocity.
    pub pos: [f64; 3],
    pub vel: [f64; 3],
    /// J̇ u (inertial).
    pub bias: [f64; 3],
}

impl Aircraft {
    /// Assembles the system; offsets of tyre and network states follow the
    /// generalised speeds.
    pub fn new(
        mass_kg: f64,
        inertia: [[f64; 3]; 3],
        modes: Vec<(f64, f64)>,
        mut gears: Vec<GearSlot>,
        stations: Vec<StationSlot>,
        road_z_m: f64,
        tyre_options: TyreOptions,
    ) -> Aircraft {
        let nq = 6 + modes.len() + 2 * gears.len();
        let mut at = 2 * nq;
        let mut n_tyres = 0;
        for g in &mut gears {
            g.tyre_at = at;
            at += 2 * g.gear.tyres.len();
            n_tyres += g.gear.tyres.len();
        }
        for g in &mut gears {
            g.net_at = at;
            at += g.gear.strut.order();
        }
        let quad_at = at;
        let n = quad_at + 2 * gears.len() + 1;
        let mode_reach = (0..modes.len())
            .map(|k| {
                let at_gears = gears.iter().flat_map(|g| {
                    let (t, r) = g.shape[k];
                    g.gear.points.iter().map(move |p| {
                        let [d, ..] = p.kinematics(0.0, 0.0, 0.0, 0.0);
                        norm(add(t, cross(r, d)))
                    })
                });
                let at_stations = stations.iter().map(|s| norm(s.shape[k]));
                at_gears.chain(at_stations).fold(0.0, f64::max)
            })
            .collect();
        let mass_groups = gears.iter().map(|g| mass_groups(&g.gear.points)).collect();
        let shapes: Vec<&[([f64; 3], [f64; 3])]> =
            gears.iter().map(|g| g.shape.as_slice()).collect();
        let scratch = Scratch {
            mass: MassFactor::new(mass_kg, &inertia, &shapes),
            ..Scratch::default()
        };
        Aircraft {
            mass_kg,
            inertia,
            modes,
            gears,
            stations,
            lift_n: 0.0,
            lift_at: [0.0; 3],
            road_z_m,
            tyre_options,
            nq,
            n_tyres,
            quad_at,
            n,
            mode_reach,
            mass_groups,
            scratch,
            modal_w: None,
            rig: false,
            end_probe: None,
        }
    }

    /// The same system as a drop-test rig: a carriage that moves only
    /// vertically (its V_x, V_y and ω held at their initial values by a
    /// frictionless guide), with the tyres' horizontal impulse integrated
    /// at [`Aircraft::rig_impulse_at`] for the energy budget.
    pub fn into_rig(mut self) -> Aircraft {
        self.rig = true;
        self.n += 1;
        self
    }

    /// Index of the rig's impulse quadrature ∫ Σ F_tyre,x dt (N·s), for
    /// [`Aircraft::rig_platen_work`].
    pub fn rig_impulse_at(&self) -> usize {
        self.quad_at + 2 * self.gears.len() + 1
    }

    /// The x-momentum of carriage and gear (N·s).
    fn momentum_x(&self, y: &[f64]) -> f64 {
        let r = rotation([y[3], y[4], y[5]]);
        let mut p = self.mass_kg * y[self.nq];
        for (gi, g) in self.gears.iter().enumerate() {
            for (pi, pt) in g.gear.points.iter().enumerate() {
                p += pt.mass_kg * self.point(y, &r, gi, pi).vel[0];
            }
        }
        p
    }

    /// A rig's kinetic energy in the frame of its carriage's held forward
    /// speed V_x (J): KE − V_x P_x + ½ M V_x², M the whole dropped mass.
    pub fn rig_frame_kinetic_energy(&self, y: &[f64]) -> f64 {
        let v = y[self.nq];
        self.kinetic_energy(y) - v * self.momentum_x(y) + 0.5 * self.total_mass_kg() * v * v
    }

    /// The work of a rig's platen on the tyres since `y0`, in the
    /// carriage's frame, where the platen moves at −V_x and the guide does
    /// no work (J): −V_x ∫F_x dt with F_x the tyres' horizontal force.
    /// (In the ground frame the guide does this work, V_x (ΔP_x − ∫F_x dt),
    /// and the kinetic energy holds the V_x P_x term: the same balance.)
    pub fn rig_platen_work(&self, y0: &[f64], y: &[f64]) -> f64 {
        -y0[self.nq] * (y[self.rig_impulse_at()] - y0[self.rig_impulse_at()])
    }

    /// The rigid columns of a point's partial velocities, with a rig's
    /// held speeds' columns zero (they are not free to vary).
    fn free(&self, mut rigid: [[f64; 3]; 6]) -> [[f64; 3]; 6] {
        if self.rig {
            for a in RIG_HELD {
                rigid[a] = [0.0; 3];
            }
        }
        rigid
    }

    /// Whether the iteration matrix is solved through the modal structure
    /// ([`ModalIteration`]): when the modes outnumber the attachments' six
    /// rows per gear, below which the dense matrix is as small.
    fn modal_w(&self) -> bool {
        self.modes.len() > 6 * self.gears.len()
    }

    /// Index of gear `g`'s stroke among the generalised coordinates.
    pub fn s_index(&self, g: usize) -> usize {
        6 + self.modes.len() + 2 * g
    }

    /// Total mass including the gears (kg).
    pub fn total_mass_kg(&self) -> f64 {
        self.mass_kg
            + self
                .gears
                .iter()
                .flat_map(|g| g.gear.points.iter().map(|p| p.mass_kg))
                .sum::<f64>()
    }

    /// Body-frame kinematics of a gear point relative to the airframe CG.
    ///
    /// The point sits at `ρ = ρ₀ + Σ tₖ ηₖ + (I + [θ×]) d(s, β)` with the
    /// small modal rotation `θ = Σ rₖ ηₖ` of the attachment. Velocity,
    /// partial velocities and the velocity-product part of the acceleration
    /// are the exact derivatives of that position, so the gear's kinetic
    /// energy and the work of its forces stay consistent (the energy budget
    /// closes) however far the attachment rotates.
    fn point_body(&self, y: &[f64], gi: usize, pi: usize) -> BodyPoint {
        self.point_body_at(y, gi, pi, &self.attachment(y, gi))
    }

    /// The attachment's modal motion (shared by every point of the gear).
    fn attachment(&self, y: &[f64], gi: usize) -> Attachment {
        let (rho, rot) = self.attachment_pose(y, gi);
        let (rho_dot, rot_dot) = modal_sum(&self.gears[gi].shape, &y[self.nq + 6..], [[0.0; 3]; 2]);
        Attachment {
            rho,
            rot,
            rho_dot,
            rot_dot,
        }
    }

    /// The position part of [`Aircraft::attachment`] (ρ and θ), for the
    /// events, which need no rates.
    fn attachment_pose(&self, y: &[f64], gi: usize) -> ([f64; 3], [f64; 3]) {
        let slot = &self.gears[gi];
        modal_sum(&slot.shape, &y[6..], [slot.rho0, [0.0; 3]])
    }

    /// [`Aircraft::point_body`] given the gear's [`Aircraft::attachment`].
    fn point_body_at(&self, y: &[f64], gi: usize, pi: usize, at: &Attachment) -> BodyPoint {
        self.point_body_of(y, gi, &self.gears[gi].gear.points[pi], at)
    }

    /// [`Aircraft::point_body_at`] for any point `p` of gear `gi`.
    fn point_body_of(&self, y: &[f64], gi: usize, p: &GearPoint, at: &Attachment) -> BodyPoint {
        let si = self.s_index(gi);
        let (s, beta) = (y[si], y[si + 1]);
        let (sd, bd) = (y[self.nq + si], y[self.nq + si + 1]);
        let [d, ds, db, acc] = p.kinematics(s, beta, sd, bd);
        let turned = |v: [f64; 3]| turned(at.rot, v);
        let d_dot = add(scale(ds, sd), scale(db, bd));
        BodyPoint {
            rho: add(at.rho, turned(d)),
            rho_dot: add(add(at.rho_dot, cross(at.rot_dot, d)), turned(d_dot)),
            d,
            ds: turned(ds),
            db: turned(db),
            acc: add(turned(acc), scale(cross(at.rot_dot, d_dot), 2.0)),
        }
    }

    /// Kinematics of a gear point (inertial).
    pub(crate) fn point(&self, y: &[f64], r: &[[f64; 3]; 3], gi: usize, pi: usize) -> PointKin {
        let b = self.point_body(y, gi, pi);
        self.point_from(y, r, b.rho, b.rho_dot, b.acc)
    }

    /// Kinematics of a gear point from its body-frame position, rate and d̈ part.
    fn point_from(
        &self,
        y: &[f64],
        r: &[[f64; 3]; 3],
        rho: [f64; 3],
        rho_dot: [f64; 3],
        acc: [f64; 3],
    ) -> PointKin {
        let w = [y[self.nq + 3], y[self.nq + 4], y[self.nq + 5]];
        let v = [y[self.nq], y[self.nq + 1], y[self.nq + 2]];
        let wb = add(cross(w, rho), rho_dot);
        let bias_b = add(
            add(cross(w, cross(w, rho)), scale(cross(w, rho_dot), 2.0)),
            acc,
        );
        PointKin {
            pos: add([y[0], y[1], y[2]], mul(r, rho)),
            vel: add(v, mul(r, wb)),
            bias: mul(r, bias_b),
        }
    }

    /// Kinetic energy of everything (J), wheels included.
    pub fn kinetic_energy(&self, y: &[f64]) -> f64 {
        let nq = self.nq;
        let r = rotation([y[3], y[4], y[5]]);
        let v = [y[nq], y[nq + 1], y[nq + 2]];
        let w = [y[nq + 3], y[nq + 4], y[nq + 5]];
        let mut ke = 0.5 * self.mass_kg * dot(v, v) + 0.5 * dot(w, mul(&self.inertia, w));
        for k in 0..self.modes.len() {
            ke += 0.5 * y[nq + 6 + k].powi(2);
        }
        for (gi, g) in self.gears.iter().enumerate() {
            for (pi, p) in g.gear.points.iter().enumerate() {
                let pk = self.point(y, &r, gi, pi);
                ke += 0.5 * p.mass_kg * dot(pk.vel, pk.vel);
            }
            for t in 0..g.gear.tyres.len() {
                ke += 0.5 * g.gear.wheel_inertia_kg_m2 * y[g.tyre_at + 2 * t].powi(2);
            }
        }
        ke
    }

    /// Elastic energy of the modes and attachment springs (J).
    pub fn elastic_energy(&self, y: &[f64]) -> (f64, f64) {
        let strain = self
            .modes
            .iter()
            .enumerate()
            .map(|(k, (w, _))| 0.5 * w * w * y[6 + k].powi(2))
            .sum();
        let att = self
            .gears
            .iter()
            .enumerate()
            .map(|(gi, g)| 0.5 * g.gear.attachment_stiffness * y[self.s_index(gi) + 1].powi(2))
            .sum();
        (strain, att)
    }

    /// Work of gravity and lift since the reference state `y0` (J).
    pub fn gravity_lift_work(&self, y0: &[f64], y: &[f64]) -> f64 {
        let h = |y: &[f64]| {
            let r = rotation([y[3], y[4], y[5]]);
            let zl = y[2] + mul(&r, self.lift_at)[2];
            let mut w = self.lift_n * zl - self.mass_kg * G * y[2];
            for (gi, g) in self.gears.iter().enumerate() {
                for (pi, p) in g.gear.points.iter().enumerate() {
                    w -= p.mass_kg * G * self.point(y, &r, gi, pi).pos[2];
                }
            }
            w
        };
        h(y) - h(y0)
    }

    /// Wheel-centre heights minus unloaded radius (penetration is its negative), per tyre.
    pub fn tyre_gaps(&self, y: &[f64], out: &mut Vec<f64>) {
        let r = rotation([y[3], y[4], y[5]]);
        for (gi, g) in self.gears.iter().enumerate() {
            let (rho0, rot) = self.attachment_pose(y, gi);
            let si = self.s_index(gi);
            for t in &g.gear.tyres {
                let p = &g.gear.points[t.point];
                let [d, ..] = p.kinematics(y[si], y[si + 1], y[self.nq + si], y[self.nq + si + 1]);
                let rho = add(rho0, turned(rot, d));
                let pos = add([y[0], y[1], y[2]], mul(&r, rho));
                out.push(pos[2] - self.road_z_m - t.tyre.unloaded_radius_m);
            }
        }
    }

    /// The right-hand side; with `probe`, also the output quantities.
    pub fn eval(
        &mut self,
        y: &[f64],
        dy: &mut [f64],
        probe: Option<&mut Probe>,
    ) -> Result<(), RhsError> {
        self.eval_with(y, dy, probe, Accel::Solve)
    }

    /// The output quantities at `y` inside the integrator's last accepted
    /// step, with the mass-matrix factor of the last full evaluation (the
    /// step's end) instead of one assembled at `y`: the forces are exact,
    /// the mass matrix is the step's. It leaves that factor as it was, so
    /// the integration does not depend on whether its output is sampled.
    pub fn probe_in_step(&mut self, y: &[f64], probe: &mut Probe) -> Result<(), RhsError> {
        let mut sc = std::mem::take(&mut self.scratch);
        let mut dy = std::mem::take(&mut sc.probe_dy);
        dy.resize(self.n, 0.0);
        let result = self.eval_in(&mut sc, y, &mut dy, Some(probe), Accel::Frozen);
        sc.probe_dy = dy;
        self.scratch = sc;
        result
    }

    /// The generalised forces F of M u̇ = F at `y` in the speeds' rows of
    /// `dy` (no mass matrix: [`Accel::Forces`]); the factor of the last full
    /// evaluation is left as it was.
    pub(crate) fn forces(&mut self, y: &[f64], dy: &mut [f64]) -> Result<(), RhsError> {
        self.eval_with(y, dy, None, Accel::Forces)
    }

    /// Overwrites `x` (a force on every coordinate, `nq` long) with M⁻¹ x,
    /// M the mass matrix of the last full evaluation; `false` if there is
    /// none.
    pub(crate) fn mass_solve(&mut self, x: &mut [f64]) -> bool {
        match &mut self.scratch.mass {
            Some(mass) if self.scratch.factored => {
                mass.solve(x);
                true
            }
            _ => false,
        }
    }

    /// The right-hand side, its accelerations found as `accel` says (see
    /// [`Accel`]). The scratch (with the mass matrix's fixed part) survives errors.
    fn eval_with(
        &mut self,
        y: &[f64],
        dy: &mut [f64],
        probe: Option<&mut Probe>,
        accel: Accel,
    ) -> Result<(), RhsError> {
        let mut sc = std::mem::take(&mut self.scratch);
        let result = self.eval_in(&mut sc, y, dy, probe, accel);
        self.scratch = sc;
        result
    }

    fn eval_in(
        &self,
        sc: &mut Scratch,
        y: &[f64],
        dy: &mut [f64],
        mut probe: Option<&mut Probe>,
        accel: Accel,
    ) -> Result<(), RhsError> {
        let assemble = match accel {
            Accel::Solve => true,
            Accel::Frozen => !sc.factored,
            Accel::Forces => false,
        };
        let forces_only = matches!(accel, Accel::Forces);
        let nq = self.nq;
        let e = [y[3], y[4], y[5]];
        let r = rotation(e);
        let v = [y[nq], y[nq + 1], y[nq + 2]];
        let w = [y[nq + 3], y[nq + 4], y[nq + 5]];
        sc.f.clear();
        sc.f.resize(nq, 0.0);
        sc.wrench.clear();
        if assemble {
            sc.factored = false;
            match &mut sc.mass {
                Some(mass) => mass.begin(),
                None => {
                    return Err(RhsError(
                        "the airframe's mass or inertia is not positive definite".into(),
                    ));
                }
            }
        }
        let f = &mut sc.f;
        // Airframe: lift at a body-fixed point, gravity at the CG, gyroscopic term.
        f[2] = self.lift_n - self.mass_kg * G;
        let iw = mul(&self.inertia, w);
        let gyro = cross(w, iw);
        let lift_b = mul_t(&r, [0.0, 0.0, self.lift_n]);
        let lm = cross(self.lift_at, lift_b);
        for i in 0..3 {
            f[3 + i] = lm[i] - gyro[i];
        }
        let mut d_struct = 0.0;
        let modal = y[6..].iter().zip(&y[nq + 6..]);
        for ((fi, (wn, z)), (q, qd)) in f[6..].iter_mut().zip(&self.modes).zip(modal) {
            *fi = -2.0 * z * wn * qd - wn * wn * q;
            d_struct += 2.0 * z * wn * qd * qd;
        }
        // Forward direction on the road: the horizontal projection of the nose direction.
        let nose = mul(&r, [-1.0, 0.0, 0.0]);
        let hn = (nose[0] * nose[0] + nose[1] * nose[1]).sqrt().max(1e-12);
        let fwd = [nose[0] / hn, nose[1] / hn, 0.0];
        if let Some(p) = probe.as_deref_mut() {
            p.clear();
        }
        let ng = self.gears.len();
        let mut rig_fx = 0.0;
        let mut sums = std::mem::take(&mut sc.gear_sums);
        sums.clear();
        sums.resize(ng, GearSums::default());
        let mut attach = std::mem::take(&mut sc.attach);
        attach.clear();
        let mut probe_points = std::mem::take(&mut sc.probe_points);
        probe_points.clear();
        for (gi, sum) in sums.iter_mut().enumerate() {
            let si = self.s_index(gi);
            let slot = &self.gears[gi];
            let g = &slot.gear;
            let (s, beta, sd) = (y[si], y[si + 1], y[nq + si]);
            // Strut.
            let no = g.strut.order();
            let sf = g
                .strut
                .force(
                    s,
                    sd,
                    &y[slot.net_at..slot.net_at + no],
                    &mut dy[slot.net_at..slot.net_at + no],
                )
                .map_err(|b| {
                    RhsError(format!(
                        "the strut of gear `{}` bottoms (stroke {:.4} m of {:.4} m)",
                        g.name, b.stroke_m, g.strut.stroke_m
                    ))
                })?;
            sum.strut_nonacc = sf.force_n;
            f[si] -= sf.force_n;
            f[si + 1] -= g.attachment_stiffness * beta;
            if assemble {
                if let Some(mass) = &mut sc.mass {
                    mass.add_inerter(2 * gi, g.strut.binf);
                }
            }
            if let Some(p) = probe.as_deref_mut() {
                p.stop_n.push(sf.stop_n);
            }
            // Point masses: Kane's partial velocities.
            let (mut gear_force, mut gear_moment) = ([0.0; 3], [0.0; 3]);
            // The tyres' force on the axle in body axes, for a bearing friction.
            let bearings = g.bearings;
            let mut tyre_body = [0.0; 3];
            let attachment = self.attachment(y, gi);
            attach.push(attachment);
            for (pi, pt) in g.points.iter().enumerate() {
                let BodyPoint {
                    rho,
                    rho_dot,
                    d,
                    ds,
                    db,
                    acc,
                } = self.point_body_at(y, gi, pi, &attachment);
                let pk = self.point_from(y, &r, rho, rho_dot, acc);
                let mut force = [0.0, 0.0, -pt.mass_kg * G];
                if let Some(ti) = g.tyres.iter().position(|t| t.point == pi) {
                    let tyre = &g.tyres[ti];
                    let at = slot.tyre_at + 2 * ti;
                    let vx = dot(pk.vel, fwd);
                    let c = Contact {
                        height_m: pk.pos[2] - self.road_z_m,
                        height_rate_m_s: pk.vel[2],
                        forward_m_s: vx,
                        spin_rad_s: y[at],
                        slip: y[at + 1],
                    };
                    let tf = tyre::forces(&tyre.tyre, &self.tyre_options, &c);
                    dy[at] =
                        (-tf.fx_n * tf.rolling_radius_m - tf.rr_moment_n_m) / g.wheel_inertia_kg_m2;
                    dy[at + 1] = tf.slip_rate;
                    let tyre_force = add(scale(fwd, tf.fx_n), [0.0, 0.0, tf.fz_n]);
                    if bearings.is_some() {
                        tyre_body = add(tyre_body, mul_t(&r, tyre_force));
                    }
                    force = add(force, tyre_force);
                    sum.tyre_power += -tf.fz_n * pk.vel[2]
                        - tf.fx_n * (vx - c.spin_rad_s * tf.rolling_radius_m)
                        + tf.rr_moment_n_m * c.spin_rad_s;
                    sum.tyre_fz += tf.fz_n;
                    sum.tyre_fx += tf.fx_n;
                    rig_fx += fwd[0] * tf.fx_n;
                    if let Some(p) = probe.as_deref_mut() {
                        p.tyre_each_fz_n.push(tf.fz_n);
                        p.spin_rad_s.push(c.spin_rad_s);
                    }
                }
                if probe.is_some() {
                    probe_points.push(ProbePoint {
                        force,
                        rho,
                        d,
                        ds,
                        db,
                        bias: pk.bias,
                    });
                }
                // Kane: f += J_Pᵀ (F − m a_bias), M += m J_Pᵀ J_P, in body
                // axes (R drops out of both). The columns: the rigid speeds,
                // the modes (tₖ + rₖ × d, summed per gear below), ṡ and β̇.
                let rigid: [[f64; 3]; 6] = [
                    r[0],
                    r[1],
                    r[2],
                    cross([1.0, 0.0, 0.0], rho),
                    cross([0.0, 1.0, 0.0], rho),
                    cross([0.0, 0.0, 1.0], rho),
                ];
                let rhs = mul_t(&r, add(force, scale(pk.bias, -pt.mass_kg)));
                for (a, ja) in rigid.iter().enumerate() {
                    f[a] += dot(*ja, rhs);
                }
                f[si] += dot(ds, rhs);
                f[si + 1] += dot(db, rhs);
                gear_force = add(gear_force, rhs);
                gear_moment = add(gear_moment, cross(d, rhs));
            }
            if let Some(b) = &bearings {
                // The transverse part of the tyres' force: across the strut
                // axis (sin β, 0, cos β) in body axes.
                let axial = dot(tyre_body, [beta.sin(), 0.0, beta.cos()]);
                let t = (dot(tyre_body, tyre_body) - axial * axial).max(0.0).sqrt();
                let fb = g.strut.bearing_force(s, sd, b, t);
                f[si] -= fb;
                sum.strut_nonacc += fb;
            }
            if assemble {
                if let Some(mass) = &mut sc.mass {
                    self.add_gear_mass(mass, y, &r, gi, &attachment);
                }
            }
            // (tₖ + rₖ × d)·F = tₖ·F + rₖ·(d × F), summed over the gear's points.
            for (fk, (t, rt)) in f[6..].iter_mut().zip(&slot.shape) {
                *fk += dot(*t, gear_force) + dot(*rt, gear_moment);
            }
            if forces_only {
                sc.wrench.extend(gear_force.iter().chain(&gear_moment));
            }
        }
        if self.rig {
            for a in RIG_HELD {
                sc.f[a] = 0.0;
            }
        }
        let Some(mass) = &mut sc.mass else {
            return Err(RhsError("no mass matrix".into()));
        };
        if assemble {
            if !mass.factor() {
                return Err(RhsError("the mass matrix is not positive definite".into()));
            }
            sc.factored = true;
        }
        if !forces_only {
            mass.solve(&mut sc.f);
        }
        if !sc.f.iter().all(|x| x.is_finite()) {
            return Err(RhsError("non-finite accelerations".into()));
        }
        let mut ud = std::mem::take(&mut sc.ud);
        ud.clear();
        if forces_only {
            ud.resize(nq, 0.0);
        } else {
            ud.extend_from_slice(&sc.f);
        }
        // Coordinates.
        dy[0..3].copy_from_slice(&v);
        let (s1, c1) = e[0].sin_cos();
        let c2 = e[1].cos();
        if c2.abs() < 1e-6 {
            return Err(RhsError("pitch reached ±90°".into()));
        }
        let t2 = e[1].tan();
        dy[3] = w[0] + s1 * t2 * w[1] + c1 * t2 * w[2];
        dy[4] = c1 * w[1] - s1 * w[2];
        dy[5] = (s1 * w[1] + c1 * w[2]) / c2;
        dy[6..nq].copy_from_slice(&y[nq + 6..2 * nq]);
        dy[nq..2 * nq].copy_from_slice(&sc.f);
        // Quadratures: strut work, tyre work, structural dissipation.
        for gi in 0..ng {
            let si = self.s_index(gi);
            let total = sums[gi].strut_nonacc + self.gears[gi].gear.strut.binf * ud[si];
            dy[self.quad_at + gi] = total * y[nq + si];
            dy[self.quad_at + ng + gi] = sums[gi].tyre_power;
            if let Some(p) = probe.as_deref_mut() {
                p.strut_n.push(total);
                p.tyre_fz_n.push(sums[gi].tyre_fz);
                p.tyre_fx_n.push(sums[gi].tyre_fx);
            }
        }
        dy[self.quad_at + 2 * ng] = d_struct;
        if self.rig {
            dy[self.rig_impulse_at()] = rig_fx;
        }
        if let Some(p) = probe {
            // Attachment forces: external forces on the gear minus its inertia.
            let mut points = probe_points.iter();
            for (gi, g) in self.gears.iter().enumerate() {
                let mut fa = [0.0; 3];
                let modal = self.modal_accel(&ud, gi);
                for (pt, kin) in g.gear.points.iter().zip(points.by_ref()) {
                    let a = point_accel(&ud, &r, self.s_index(gi), kin, &modal);
                    fa = add(fa, add(kin.force, scale(a, -pt.mass_kg)));
                }
                p.attach_n.push(fa);
            }
            let vd = [ud[0], ud[1], ud[2]];
            let wd = [ud[3], ud[4], ud[5]];
            for st in &self.stations {
                let mut rho = st.rho0;
                let mut rd = [0.0; 3];
                let mut rdd = [0.0; 3];
                let modal = y[6..].iter().zip(&y[nq + 6..]).zip(&ud[6..]);
                for (t, ((q, qd), qdd)) in st.shape.iter().zip(modal) {
                    rho = add(rho, scale(*t, *q));
                    rd = add(rd, scale(*t, *qd));
                    rdd = add(rdd, scale(*t, *qdd));
                }
                let ab = add(
                    add(cross(wd, rho), cross(w, cross(w, rho))),
                    add(scale(cross(w, rd), 2.0), rdd),
                );
                let a = add(vd, mul(&r, ab));
                p.station_accel.push(mul_t(&r, a));
            }
            p.modal_accel
                .extend_from_slice(&ud[6..6 + self.modes.len()]);
        }
        sc.ud = ud;
        sc.gear_sums = sums;
        sc.attach = attach;
        sc.probe_points = probe_points;
        Ok(())
    }

    /// Adds gear `gi`'s points to the mass matrix, a [`MassGroup`] at a time.
    fn add_gear_mass(
        &self,
        mass: &mut MassFactor,
        y: &[f64],
        r: &[[f64; 3]; 3],
        gi: usize,
        at: &Attachment,
    ) {
        let axes = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        for group in &self.mass_groups[gi] {
            let b = self.point_body_of(y, gi, &group.centre, at);
            let rigid = self.free([
                r[0],
                r[1],
                r[2],
                cross(axes[0], b.rho),
                cross(axes[1], b.rho),
                cross(axes[2], b.rho),
            ]);
            let cols = [(2 * gi, b.ds), (2 * gi + 1, b.db)];
            mass.add_point(group.centre.mass_kg, gi, b.d, &rigid, cols);
            if group.spread > 0.0 {
                // ∂ρ/∂y = (I + [θ×]) e_y.
                let e = axes[1];
                let te = add(e, cross(at.rot, e));
                let rigid = self.free([
                    [0.0; 3],
                    [0.0; 3],
                    [0.0; 3],
                    cross(axes[0], te),
                    cross(axes[1], te),
                    cross(axes[2], te),
                ]);
                mass.add_spread(group.spread, gi, e, &rigid);
            }
        }
    }

    /// A gear's attachment acceleration from the modes: Σ tₖ η̈ₖ and Σ rₖ η̈ₖ.
    fn modal_accel(&self, ud: &[f64], gi: usize) -> ([f64; 3], [f64; 3]) {
        modal_sum(&self.gears[gi].shape, &ud[6..], [[0.0; 3]; 2])
    }
}

impl Aircraft {
    /// The Jacobian at y, where `f0 = f(y)`.
    ///
    /// The mass matrix is factored once, at y; the difference columns then
    /// reuse that factor ([`Accel::Frozen`]), so each costs the
    /// forces only. What this leaves out is ∂M/∂y · u̇, small next to the
    /// force derivatives.
    ///
    /// The modal columns come from the linear airframe: for mode k,
    /// ∂u̇/∂η_k = −ω_k² M⁻¹ e_k and ∂u̇/∂η̇_k = −2ζ_kω_k M⁻¹ e_k. What this
    /// leaves out is how the modes move the wheels against the ground (tyre
    /// forces through the attachment), which is soft next to the modes' own
    /// stiffness. Every other column is a forward difference, so the
    /// Jacobian costs ~40 force evaluations instead of ~150 full ones on the
    /// A220 stick model (57 modes), at a few more steps (docs/simulator.md).
    /// With more modes than attachment rows ([`Aircraft::modal_w`]) the
    /// modal columns are not written: the structured iteration matrix
    /// ([`ModalIteration`]) has them in closed form, with the mass matrix
    /// at y handed to it here.
    fn frozen_jacobian(
        &mut self,
        y: &[f64],
        f0: &[f64],
        jac: &mut [f64],
    ) -> Result<usize, RhsError> {
        let (n, nq, nm, nc) = (self.n, self.nq, self.modes.len(), self.quad_at);
        // The mass matrix factor at y itself (the last evaluation may have
        // been elsewhere, e.g. an output sample).
        self.eval(y, &mut vec![0.0; n], None)?;
        let modal = |j: usize| (6..6 + nm).contains(&j) || (nq + 6..nq + 6 + nm).contains(&j);
        let cols = (0..nc).filter(|&j| !modal(j));
        if self.modal_w() {
            // The structured matrix: columns on the forces, the modal
            // columns in closed form.
            let forces = self.force_columns(y, f0, cols, jac)?;
            if self.modal_w.is_none() {
                let integrators = self.integrators();
                self.modal_w = Some(Box::new(ModalIteration::new(
                    n,
                    nc,
                    nq,
                    &integrators,
                    &self.modes,
                    self.gears.len(),
                )));
            }
            let (true, Some(mass), Some(w)) =
                (self.scratch.factored, &self.scratch.mass, &mut self.modal_w)
            else {
                return Err(RhsError("no mass matrix factor".into()));
            };
            w.set_mass(mass);
            w.set_forces(&forces);
            for k in 0..nm {
                jac[(6 + k) * n + nq + 6 + k] = 1.0;
            }
            return Ok(2 + forces.states.len());
        }
        let evals = 1 + fd_columns(self, y, f0, cols, jac)?;
        let (true, Some(mass)) = (self.scratch.factored, &mut self.scratch.mass) else {
            return Err(RhsError("no mass matrix factor".into()));
        };
        let mut cols = Vec::new();
        mass.modal_columns(&mut cols);
        for (k, &(w, z)) in self.modes.iter().enumerate() {
            let v = &cols[k * nq..(k + 1) * nq];
            for (i, vi) in v.iter().enumerate() {
                jac[(nq + i) * n + 6 + k] = -w * w * vi;
                jac[(nq + i) * n + nq + 6 + k] = -2.0 * z * w * vi;
            }
            jac[(6 + k) * n + nq + 6 + k] = 1.0;
        }
        Ok(evals)
    }
}

impl Aircraft {
    /// Forward differences of the forces at y for the columns `cols`
    /// ([`Accel::Forces`]: no mass solve): ∂F/∂y and each gear's
    /// ∂wrench/∂y into the returned columns, the other rows of J into `jac`.
    /// The strut-work quadratures, whose rate is (F_s + b∞ s̈) ṡ, get their
    /// s̈ part from the mass matrix at y as the frozen difference would:
    /// ∂s̈/∂y = (M⁻¹ e_s)ᵀ ∂F/∂y, with `f0 = f(y)` for s̈ itself.
    fn force_columns(
        &mut self,
        y: &[f64],
        f0: &[f64],
        cols: impl Iterator<Item = usize>,
        jac: &mut [f64],
    ) -> Result<ForceColumns, RhsError> {
        let (n, nq) = (self.n, self.nq);
        let mut base = vec![0.0; n];
        self.eval_with(y, &mut base, None, Accel::Forces)?;
        let w0 = self.scratch.wrench.clone();
        let Some(mass) = &mut self.scratch.mass else {
            return Err(RhsError("no mass matrix".into()));
        };
        let rows: Vec<Vec<f64>> = (0..self.gears.len())
            .map(|gi| {
                let mut e = vec![0.0; nq];
                e[6 + self.modes.len() + 2 * gi] = 1.0;
                mass.solve(&mut e);
                e
            })
            .collect();
        let mut out = ForceColumns::default();
        let (mut yp, mut fp) = (y.to_vec(), vec![0.0; n]);
        // The position on the road (x, y) moves no force: no column.
        for j in cols.filter(|&j| j > 1) {
            let dj = 1.5e-8 * y[j].abs().max(self.scale(j)).max(1e-6);
            yp[j] = y[j] + dj;
            self.eval_with(&yp, &mut fp, None, Accel::Forces)?;
            yp[j] = y[j];
            let at = out.force.len();
            for i in 0..n {
                let d = (fp[i] - base[i]) / dj;
                if (nq..2 * nq).contains(&i) {
                    out.force.push(d);
                } else {
                    jac[i * n + j] = d;
                }
            }
            let w = &self.scratch.wrench;
            out.wrench
                .extend(w.iter().zip(&w0).map(|(a, b)| (a - b) / dj));
            for (gi, row) in rows.iter().enumerate() {
                let binf = self.gears[gi].gear.strut.binf;
                if binf == 0.0 {
                    continue;
                }
                let si = self.s_index(gi);
                let dsdd = dot_n(row, &out.force[at..at + nq]);
                let mut d = binf * y[nq + si] * dsdd;
                if j == nq + si {
                    d += binf * f0[nq + si];
                }
                jac[(self.quad_at + gi) * n + j] += d;
            }
            out.states.push(j);
        }
        Ok(out)
    }
}

/// Inertial acceleration of a gear point given u̇: `p` is the point as its
/// force pass saw it, `si` its gear's stroke index and `modal` the gear's
/// [`Aircraft::modal_accel`].
fn point_accel(
    ud: &[f64],
    r: &[[f64; 3]; 3],
    si: usize,
    p: &ProbePoint,
    modal: &([f64; 3], [f64; 3]),
) -> [f64; 3] {
    // Σ (tₖ + rₖ × d) η̈ₖ = Σ tₖ η̈ₖ + (Σ rₖ η̈ₖ) × d.
    let (t_acc, r_acc) = modal;
    let mut jb = cross([ud[3], ud[4], ud[5]], p.rho);
    jb = add(jb, add(*t_acc, cross(*r_acc, p.d)));
    jb = add(jb, add(scale(p.ds, ud[si]), scale(p.db, ud[si + 1])));
    add(add([ud[0], ud[1], ud[2]], mul(r, jb)), p.bias)
}

/// Σ aᵢ bᵢ.
fn dot_n(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl OdeSystem for Aircraft {
    fn jacobian(
        &mut self,
        y: &[f64],
        f0: &[f64],
        jac: &mut [f64],
    ) -> Option<Result<usize, RhsError>> {
        Some(self.frozen_jacobian(y, f0, jac))
    }
    fn dim(&self) -> usize {
        self.n
    }
    fn iteration(&mut self) -> Option<&mut dyn Iteration> {
        if !self.modal_w() {
            return None;
        }
        self.modal_w.as_deref_mut().map(|w| w as &mut dyn Iteration)
    }
    fn coupled(&self) -> usize {
        self.quad_at
    }
    fn rhs(&mut self, y: &[f64], dy: &mut [f64]) -> Result<(), RhsError> {
        self.eval(y, dy, None)
    }
    fn rhs_for_jacobian(&mut self, y: &[f64], dy: &mut [f64]) -> Result<(), RhsError> {
        self.eval_with(y, dy, None, Accel::Frozen)
    }
    fn rhs_at_end(&mut self, y: &[f64], dy: &mut [f64]) -> Result<(), RhsError> {
        let Some(mut probe) = self.end_probe.take() else {
            return self.eval(y, dy, None);
        };
        let result = self.eval(y, dy, Some(&mut probe));
        self.end_probe = Some(probe);
        result
    }
    fn integrators(&self) -> Vec<(usize, usize)> {
        // Position (ẋ = V) and the modal and gear coordinates (q̇ = u); the
        // Euler angles' rates depend on the angles.
        let nq = self.nq;
        (0..3).chain(6..nq).map(|i| (i, nq + i)).collect()
    }
    fn events(&self, y: &[f64], g: &mut Vec<f64>) {
        g.clear();
        self.tyre_gaps(y, g);
        for (i, slot) in self.gears.iter().enumerate() {
            let s = y[self.s_index(i)];
            g.push(s);
            g.push(s - slot.gear.strut.stroke_m);
        }
    }
    fn scale(&self, i: usize) -> f64 {
        // Typical magnitudes, so that one tolerance means the same relative
        // accuracy for every kind of state (m, rad, m/s, rad/s, J, ...). A
        // modal coordinate is weighed by the motion it causes where loads
        // enter and comfort is measured: 1 cm at its largest wheel or
        // station displacement (mass-normalised coordinates have no
        // natural size of their own).
        let (nq, nm) = (self.nq, self.modes.len());
        let coord = |k: usize| match k {
            0..=2 => 0.1,
            3..=5 => 0.01,
            k if k < 6 + nm => match self.mode_reach.get(k - 6) {
                Some(&reach) if reach > 1e-6 => 0.01 / reach,
                _ => 0.01,
            },
            k => {
                if (k - 6 - nm).is_multiple_of(2) {
                    0.1
                } else {
                    0.01
                }
            }
        };
        if i < nq {
            coord(i)
        } else if i < 2 * nq {
            10.0 * coord(i - nq)
        } else if i < self.gears.first().map_or(self.quad_at, |g| g.net_at) {
            if (i - 2 * nq).is_multiple_of(2) {
                100.0
            } else {
                0.1
            }
        } else if i < self.quad_at {
            0.1
        } else {
            1e3
        }
    }
}
