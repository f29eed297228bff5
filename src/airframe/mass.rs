//! The mass build-up of Section 3.3: component masses spread over their
//! nodes (by projected area, volume or length) with section inertias
//! (Eq. 3.2–3.3; flat trapezoids for lifting surfaces), concentrated masses,
//! landing gear at the attachments, passengers (Section 3.3.2) and fuel in
//! wing and centre tanks filled to the configuration's total (Eq. 3.8–3.14).

use nalgebra::Matrix3;

use super::build::{self, Axis, Mesh, Role, ELASTIC_AXIS_CHORD};
use super::error::AirframeError;
use super::geom::{self, M3, V3};
use super::structure::NodeMass;
use crate::model::{AirframeDef, Distribution, MassConfig};

/// The 150-seat cabin of Section 3.3.2.
#[derive(Debug, Clone, PartialEq)]
pub struct Cabin {
    pub passenger_kg: f64,
    pub rows: usize,
    pub seats_starboard: usize,
    pub seats_port: usize,
    pub first_row_x: f64,
    pub last_row_x: f64,
    pub z: f64,
    pub aisle: f64,
    pub width: f64,
}

/// TC AIM 84.1 kg, 30 rows of 3 + 2 seats from x = 6.62 m to 29.07 m at
/// z = 1.85 m, aisle 0.5 m, cabin width 3.28 m (Section 3.3.2, \[APP\]).
pub const A220_CABIN: Cabin = Cabin {
    passenger_kg: 84.1,
    rows: 30,
    seats_starboard: 3,
    seats_port: 2,
    first_row_x: 6.62,
    last_row_x: 29.07,
    z: 1.85,
    aisle: 0.5,
    width: 3.28,
};

impl Cabin {
    /// Seat positions, front row first, starboard to port in each row.
    pub fn seats(&self) -> Vec<V3> {
        let n = self.seats_starboard + self.seats_port;
        let seat = (self.width - self.aisle) / n as f64;
        let left = -self.width / 2.0;
        let mut ys = Vec::new();
        for i in 0..self.seats_port {
            ys.push(left + seat * (i as f64 + 0.5));
        }
        let start = left + seat * self.seats_port as f64 + self.aisle;
        for i in 0..self.seats_starboard {
            ys.push(start + seat * (i as f64 + 0.5));
        }
        ys.reverse();
        let mut out = Vec::new();
        for r in 0..self.rows {
            let x = if self.rows > 1 {
                self.first_row_x
                    + (self.last_row_x - self.first_row_x) * r as f64 / (self.rows - 1) as f64
            } else {
                self.first_row_x
            };
            for &y in &ys {
                out.push([x, y, self.z]);
            }
        }
        out
    }
}

/// The fuel tanks of Section 3.3.3: 75 % of the local chord, 8.5 % of the
/// chord deep, to 75 % of the span, and a centre tank between the wing roots.
pub const TANK_CHORD: f64 = 0.75;
pub const TANK_DEPTH: f64 = 0.085;
pub const TANK_SPAN: f64 = 0.75;
/// Jet fuel density (kg/m³): 17 214 kg in 21.505 m³ (Table 3.1).
pub const FUEL_DENSITY: f64 = 800.0;

/// A concentrated mass from outside the airframe (landing gear).
#[derive(Debug, Clone, PartialEq)]
pub struct ExtraMass {
    pub name: String,
    pub at: V3,
    pub mass: f64,
}

/// Masses of the configuration, each on its node.
#[derive(Debug, Clone)]
pub struct Loading {
    pub masses: Vec<NodeMass>,
    /// The fuselage node the wing roots are joined to.
    pub junction: Option<usize>,
    pub fuel_kg: f64,
    pub fuel_capacity_kg: f64,
}

fn simpson(f: &dyn Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    const N: usize = 8;
    if b <= a {
        return 0.0;
    }
    let h = (b - a) / N as f64;
    let mut s = f(a) + f(b);
    for i in 1..N {
        s += f(a + h * i as f64) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

/// `P J P` with `P = diag(1, −1, 1)`: an inertia tensor mirrored about x–z.
fn mirror_inertia(j: &M3) -> M3 {
    let p = [1.0, -1.0, 1.0];
    let mut out = *j;
    for (a, row) in out.iter_mut().enumerate() {
        for (b, x) in row.iter_mut().enumerate() {
            *x *= p[a] * p[b];
        }
    }
    out
}

/// `Fᵀ J F`: a tensor given in the local axes (rows of F) in global axes.
fn to_global(j: &M3, f: &M3) -> M3 {
    let (j, f) = (
        Matrix3::from_fn(|a, b| j[a][b]),
        Matrix3::from_fn(|a, b| f[a][b]),
    );
    let g = f.transpose() * (j * f);
    std::array::from_fn(|a| std::array::from_fn(|b| g[(a, b)]))
}

fn need(beam: &str, what: &str) -> AirframeError {
    AirframeError::Section {
        beam: beam.to_string(),
        what: what.to_string(),
    }
}

/// Spreads each beam's mass over the nodes of its built sides.
fn beam_masses(
    def: &AirframeDef,
    mesh: &Mesh,
    out: &mut Vec<NodeMass>,
) -> Result<(), AirframeError> {
    for bb in &mesh.beams {
        let b = &def.beams[bb.beam];
        let Some(total) = b.mass_kg else { continue };
        let per_side = if b.mirror { total / 2.0 } else { total };
        let axis = Axis::new(b);
        let n = bb.arc.len();
        let region = |k: usize| {
            let a = if k == 0 {
                0.0
            } else {
                0.5 * (bb.arc[k - 1] + bb.arc[k])
            };
            let z = if k + 1 == n {
                axis.length()
            } else {
                0.5 * (bb.arc[k] + bb.arc[k + 1])
            };
            (a, z)
        };
        let chord = |s: f64| {
            axis.chord(s)
                .ok_or_else(|| need(&b.name, "`distribute = area` needs a `chord`"))
        };
        let radius = |s: f64| {
            axis.radius(s)
                .ok_or_else(|| need(&b.name, "`distribute = volume` needs a `radius`"))
        };
        match b.distribute {
            Distribution::Area => {
                chord(0.0)?;
            }
            Distribution::Volume => {
                radius(0.0)?;
            }
            Distribution::Length => {}
        }
        let dom = axis.dominant();
        let weight = |k: usize| -> f64 {
            let (a, z) = region(k);
            match b.distribute {
                Distribution::Length => z - a,
                Distribution::Area => simpson(
                    &|s| axis.chord(s).unwrap_or(0.0) * axis.tangent(s)[dom].abs(),
                    a,
                    z,
                ),
                Distribution::Volume => simpson(
                    &|s| std::f64::consts::PI * axis.radius(s).unwrap_or(0.0).powi(2),
                    a,
                    z,
                ),
            }
        };
        let weights: Vec<f64> = (0..n).map(weight).collect();
        let sum: f64 = weights.iter().sum();
        if sum <= 0.0 {
            return Err(need(
                &b.name,
                "its mass has nowhere to go (zero chord, radius or length)",
            ));
        }
        for (k, w) in weights.iter().enumerate() {
            let m = per_side * w / sum;
            let (a, z) = region(k);
            let s0 = bb.arc[k];
            let node_at = axis.at(s0);
            let f = build::frame(axis.tangent(s0.min(axis.length() * (1.0 - 1e-12))));
            let (at, inertia) = match b.distribute {
                Distribution::Length => (node_at, [[0.0; 3]; 3]),
                Distribution::Volume => {
                    let l = z - a;
                    let r = if l > 0.0 {
                        simpson(&|s| axis.radius(s).unwrap_or(0.0), a, z) / l
                    } else {
                        0.0
                    };
                    let ixx = 0.5 * m * r * r; // Eq. 3.2
                    let iyy = m * (3.0 * r * r + l * l) / 12.0; // Eq. 3.3
                    let local = [[ixx, 0.0, 0.0], [0.0, iyy, 0.0], [0.0, 0.0, iyy]];
                    (node_at, to_global(&local, &f))
                }
                Distribution::Area => {
                    // Flat trapezoid in the (x′, chord) plane; ξ along the
                    // axis from the node, ζ along the chord from the elastic
                    // axis (LE at −0.4c, TE at +0.6c).
                    let c = |s: f64| axis.chord(s).unwrap_or(0.0);
                    let (lo, hi) = (-ELASTIC_AXIS_CHORD, 1.0 - ELASTIC_AXIS_CHORD);
                    let m0 = simpson(&|s| c(s), a, z);
                    if m0 <= 0.0 || m <= 0.0 {
                        (node_at, [[0.0; 3]; 3])
                    } else {
                        let z1 = (hi * hi - lo * lo) / 2.0;
                        let z2 = (hi.powi(3) - lo.powi(3)) / 3.0;
                        let xi = simpson(&|s| (s - s0) * c(s), a, z) / m0;
                        let ze = simpson(&|s| z1 * c(s).powi(2), a, z) / m0;
                        let a_zz = simpson(&|s| z2 * c(s).powi(3), a, z) - m0 * ze * ze;
                        let a_xx = simpson(&|s| (s - s0).powi(2) * c(s), a, z) - m0 * xi * xi;
                        let a_xz = simpson(&|s| (s - s0) * z1 * c(s).powi(2), a, z) - m0 * xi * ze;
                        let rho = m / m0;
                        let local = [
                            [rho * a_zz, 0.0, -rho * a_xz],
                            [0.0, rho * (a_xx + a_zz), 0.0],
                            [-rho * a_xz, 0.0, rho * a_xx],
                        ];
                        let at = geom::add(
                            node_at,
                            geom::add(geom::scale(f[0], xi), geom::scale(f[2], ze)),
                        );
                        (at, to_global(&local, &f))
                    }
                }
            };
            let (at, inertia) = if bb.side < 0 {
                (geom::mirror(at), mirror_inertia(&inertia))
            } else {
                (at, inertia)
            };
            out.push(NodeMass {
                node: bb.nodes[k],
                mass: m,
                at,
                inertia,
                group: b.name.clone(),
            });
        }
    }
    Ok(())
}

/// Every node of the beams with a role.
fn role_nodes(mesh: &Mesh, role: Role) -> Vec<usize> {
    mesh.beams
        .iter()
        .filter(|b| b.role == role)
        .flat_map(|b| b.nodes.iter().copied())
        .collect()
}

/// Hangs every mass of a configuration on the mesh.
pub fn load(
    def: &AirframeDef,
    mesh: &Mesh,
    config: Option<&MassConfig>,
    extra: &[ExtraMass],
    cabin: &Cabin,
) -> Result<Loading, AirframeError> {
    let s = &mesh.structure;
    let all: Vec<usize> = (0..s.nodes.len()).collect();
    let mut out = Vec::new();
    beam_masses(def, mesh, &mut out)?;
    for pm in &def.masses {
        let [ixx, iyy, izz, ixy, ixz, iyz] = pm.inertia;
        let j = [[ixx, -ixy, -ixz], [-ixy, iyy, -iyz], [-ixz, -iyz, izz]];
        let sides: &[i8] = if pm.mirror { &[1, -1] } else { &[1] };
        for &side in sides {
            let (at, j) = if side < 0 {
                (geom::mirror(pm.at_m), mirror_inertia(&j))
            } else {
                (pm.at_m, j)
            };
            let among: Vec<usize> = match &pm.attach {
                Some(name) => mesh
                    .beams
                    .iter()
                    .filter(|b| &def.beams[b.beam].name == name)
                    .flat_map(|b| b.nodes.iter().copied())
                    .collect(),
                None => all.clone(),
            };
            if let Some(node) = build::nearest(s, &among, at) {
                out.push(NodeMass {
                    node,
                    mass: pm.mass_kg,
                    at,
                    inertia: j,
                    group: pm.name.clone(),
                });
            }
        }
    }
    for g in extra {
        if let Some(node) = build::nearest(s, &all, g.at) {
            out.push(NodeMass {
                node,
                mass: g.mass,
                at: g.at,
                inertia: [[0.0; 3]; 3],
                group: g.name.clone(),
            });
        }
    }
    let fuselage = role_nodes(mesh, Role::Fuselage);
    let config_name = config.map(|c| c.name.clone()).unwrap_or_default();
    if let Some(c) = config {
        let seats = cabin.seats();
        if c.passengers > seats.len() {
            return Err(AirframeError::Config {
                config: config_name,
                what: format!(
                    "{} passengers do not fit the {} seats of the cabin",
                    c.passengers,
                    seats.len()
                ),
            });
        }
        if c.passengers > 0 && fuselage.is_empty() {
            return Err(AirframeError::Config {
                config: config_name,
                what: "passengers need a fuselage beam (one without `connect`, along x)".into(),
            });
        }
        for at in seats.into_iter().take(c.passengers) {
            if let Some(node) = build::nearest(s, &fuselage, at) {
                out.push(NodeMass {
                    node,
                    mass: cabin.passenger_kg,
                    at,
                    inertia: [[0.0; 3]; 3],
                    group: "passengers".into(),
                });
            }
        }
    }
    // Fuel tanks: per wing side, Eq. 3.8 over the nodes within 75 % span;
    // the centre tank (Eq. 3.9) at the junction.
    let mut tanks: Vec<(usize, f64, V3, M3)> = Vec::new();
    let mut junction = None;
    for bb in mesh.beams.iter().filter(|b| b.role == Role::Wing) {
        let b = &def.beams[bb.beam];
        let axis = Axis::new(b);
        let idx: Vec<usize> = (0..bb.arc.len())
            .filter(|&k| axis.eta(axis.at(bb.arc[k])) <= TANK_SPAN + 1e-9)
            .collect();
        let c: Vec<f64> = idx
            .iter()
            .map(|&k| axis.chord(bb.arc[k]).unwrap_or(0.0))
            .collect();
        let y: Vec<f64> = idx.iter().map(|&k| axis.at(bb.arc[k])[1].abs()).collect();
        let k0 = 0.25 * TANK_CHORD * TANK_DEPTH;
        let n = idx.len();
        for i in 0..n {
            let mut v = 0.0;
            if i > 0 {
                v += k0 * (c[i - 1].powi(2) + c[i].powi(2)) * (y[i] - y[i - 1]);
            }
            if i + 1 < n {
                v += k0 * (c[i + 1].powi(2) + c[i].powi(2)) * (y[i + 1] - y[i]);
            }
            let node = bb.nodes[idx[i]];
            tanks.push((node, v, s.nodes[node], [[0.0; 3]; 3]));
        }
        if bb.side > 0 {
            let root = bb.nodes[0];
            let j = s.tied[root].unwrap_or(root);
            junction = Some(j);
            let c1 = axis.chord(0.0).unwrap_or(0.0);
            let w = 2.0 * b.points_m[0][1].abs();
            let v = TANK_CHORD * TANK_DEPTH * c1 * c1 * w;
            // Inertias per unit mass (Eq. 3.12–3.14).
            let (t, l) = (TANK_DEPTH * c1, TANK_CHORD * c1);
            let unit = [
                [(w * w + t * t) / 12.0, 0.0, 0.0],
                [0.0, (l * l + t * t) / 12.0, 0.0],
                [0.0, 0.0, (w * w + l * l) / 12.0],
            ];
            tanks.push((j, v, s.nodes[j], unit));
        }
    }
    let volume: f64 = tanks.iter().map(|t| t.1).sum();
    let capacity = volume * FUEL_DENSITY;
    let mut fuel_kg = 0.0;
    if let Some(total) = config.and_then(|c| c.total_mass_kg) {
        let built: f64 = out.iter().map(|m| m.mass).sum();
        let fuel = total - built;
        if fuel < -1e-6 {
            return Err(AirframeError::Config {
                config: config_name,
                what: format!(
                    "the total mass {total:.1} kg is below the {built:.1} kg built up without fuel"
                ),
            });
        }
        if fuel > capacity * (1.0 + 1e-9) {
            return Err(AirframeError::Config {
                config: config_name,
                what: format!("reaching {total:.1} kg needs {fuel:.1} kg of fuel, but the tanks hold {capacity:.1} kg ({volume:.2} m³ at {FUEL_DENSITY} kg/m³)"),
            });
        }
        if fuel > 0.0 {
            // Eq. 3.11 with the modelled volume, so the fuel adds up exactly.
            for (node, v, at, unit) in &tanks {
                let m = fuel * v / volume;
                let mut j = *unit;
                for row in j.iter_mut() {
                    for x in row.iter_mut() {
                        *x *= m;
                    }
                }
                out.push(NodeMass {
                    node: *node,
                    mass: m,
                    at: *at,
                    inertia: j,
                    group: "fuel".into(),
                });
            }
            fuel_kg = fuel.max(0.0);
        }
    }
    Ok(Loading {
        masses: out,
        junction,
        fuel_kg,
        fuel_capacity_kg: capacity,
    })
}
