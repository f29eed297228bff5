//! The modal analysis of a stick model: mesh, masses, partial rigidity
//! (Section 4.1.1), assembly, eigen-solution, rigid-mode separation,
//! classification and sampling at named points.

use super::build::{self, Mesh, Role};
use super::classify::{self, Class};
use super::eigen;
use super::error::AirframeError;
use super::geom::{self, M3, V3};
use super::mass::{self, Cabin, ExtraMass, Loading};
use super::modal::{BasisMode, BasisPoint, ModalBasis};
use super::structure::Dofs;
use crate::model::{AirframeDef, Flexibility};

/// Frequencies below this are rigid-body modes (Hz).
pub const RIGID_HZ: f64 = 0.01;

/// Shift of the stiffness factorisation, `σ = (2π · 1 Hz)²`.
pub const SHIFT: f64 = 4.0 * std::f64::consts::PI * std::f64::consts::PI;

/// What to analyse.
#[derive(Debug, Clone)]
pub struct Options {
    /// A mass configuration of the airframe; `None`: structure and point masses only.
    pub config: Option<String>,
    pub cutoff_hz: f64,
    pub flexibility: Flexibility,
    /// Every element split this many times (mesh convergence).
    pub refine: usize,
    pub cabin: Cabin,
    /// Masses from outside the airframe (landing gear), counted in the total.
    pub extra: Vec<ExtraMass>,
    /// Leave the `extra` masses out of the modal model after the fuel is
    /// filled (the simulator models the gear itself, Section 3.3.1).
    pub omit_extra: bool,
    /// Solve the full spectrum densely instead of the subspace iteration
    /// (a cross-check; much slower on large models).
    pub dense: bool,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            config: None,
            cutoff_hz: 100.0,
            flexibility: Flexibility::Full,
            refine: 1,
            cabin: mass::A220_CABIN,
            extra: Vec::new(),
            omit_extra: false,
            dense: false,
        }
    }
}

/// One flexible mode.
#[derive(Debug, Clone)]
pub struct Mode {
    pub frequency_hz: f64,
    pub class: Class,
    pub description: String,
    /// Mass-normalised displacements of every node (global axes).
    pub nodes: Vec<[f64; 6]>,
}

/// The result of a modal analysis.
#[derive(Debug, Clone)]
pub struct Analysis {
    pub mesh: Mesh,
    pub dofs: Dofs,
    pub loading: Loading,
    pub mass_kg: f64,
    pub cg: V3,
    pub inertia: M3,
    pub rigid_modes: usize,
    /// Flexible modes up to the cut-off, lowest first.
    pub modes: Vec<Mode>,
    pub damping: f64,
    /// Mass by group (component, point mass, passengers, fuel, gear).
    pub breakdown: Vec<(String, f64)>,
}

/// The stick model meshed and loaded: everything short of the stiffness
/// assembly and the eigen-solution.
struct Loaded {
    mesh: Mesh,
    loading: Loading,
    mass_kg: f64,
    cg: V3,
    inertia: M3,
}

/// Meshes the airframe and distributes the configuration's masses: the
/// model refusals of an analysis (an unknown configuration, a section or
/// mass distribution that cannot be built, no mass), without its cost.
fn load(def: &AirframeDef, opts: &Options) -> Result<Loaded, AirframeError> {
    let config = match &opts.config {
        None => None,
        Some(name) => Some(
            def.configs
                .iter()
                .find(|c| &c.name == name)
                .ok_or_else(|| AirframeError::UnknownConfig {
                    name: name.clone(),
                    known: if def.configs.is_empty() {
                        "none".into()
                    } else {
                        def.configs
                            .iter()
                            .map(|c| c.name.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    },
                })?,
        ),
    };
    let mut mesh = build::mesh(def, opts.refine)?;
    let mut loading = mass::load(def, &mesh, config, &opts.extra, &opts.cabin)?;
    if opts.omit_extra {
        loading
            .masses
            .retain(|m| !opts.extra.iter().any(|e| e.name == m.group));
    }
    mesh.structure.masses = loading.masses.clone();
    let (mass_kg, cg, inertia) = mesh.structure.mass_properties();
    if mass_kg <= 0.0 {
        return Err(AirframeError::NoMass);
    }
    Ok(Loaded {
        mesh,
        loading,
        mass_kg,
        cg,
        inertia,
    })
}

/// Whether [`analyse`] can build the model with these options: `check`
/// runs this for every study's airframe and landing case, so that what
/// remains at run time is the eigen-solution.
pub fn check(def: &AirframeDef, opts: &Options) -> Result<(), AirframeError> {
    load(def, opts).map(|_| ())
}

/// Runs the modal analysis of a stick-model airframe.
pub fn analyse(def: &AirframeDef, opts: &Options) -> Result<Analysis, AirframeError> {
    let Loaded {
        mut mesh,
        loading,
        mass_kg,
        cg,
        inertia,
    } = load(def, opts)?;
    let mut breakdown: Vec<(String, f64)> = Vec::new();
    for m in &loading.masses {
        match breakdown.iter_mut().find(|(g, _)| *g == m.group) {
            Some(e) => e.1 += m.mass,
            None => breakdown.push((m.group.clone(), m.mass)),
        }
    }
    stiffen(&mut mesh, opts.flexibility, loading.junction);
    let s = &mesh.structure;
    let dofs = s.dofs();
    let (k, m) = s.assemble(&dofs);
    let w_cut = 2.0 * std::f64::consts::PI * opts.cutoff_hz;
    let eig = if opts.dense {
        eigen::solve(&k, &m, dofs.count, SHIFT)
    } else {
        eigen::solve_up_to(&k, &m, dofs.count, SHIFT, w_cut * w_cut)
    }
    .map_err(AirframeError::Numerical)?;
    let hz = |w2: f64| w2.max(0.0).sqrt() / (2.0 * std::f64::consts::PI);
    let rigid_modes = eig.omega2.iter().filter(|&&w2| hz(w2) < RIGID_HZ).count();
    if rigid_modes > 6 {
        return Err(AirframeError::Disconnected(format!(
            "{rigid_modes} zero-frequency modes instead of 6; give every beam but one a `connect`"
        )));
    }
    let roles: Vec<Role> = s
        .components
        .iter()
        .enumerate()
        .map(|(c, _)| {
            mesh.beams
                .iter()
                .find(|b| b.component == c)
                .map(|b| b.role)
                .unwrap_or(Role::Other)
        })
        .collect();
    let mirror = classify::mirror_map(s);
    let mut modes = Vec::new();
    let mut classes = Vec::new();
    for (w2, q) in eig.omega2.iter().zip(&eig.shapes).skip(rigid_modes) {
        let f = hz(*w2);
        if f > opts.cutoff_hz {
            break;
        }
        let nodes = s.expand(&dofs, q);
        let class = classify::classify(s, &roles, &nodes, &mirror);
        classes.push(class.clone());
        modes.push(Mode {
            frequency_hz: f,
            class,
            description: String::new(),
            nodes,
        });
    }
    for (m, d) in modes.iter_mut().zip(classify::describe(&classes)) {
        m.description = d;
    }
    Ok(Analysis {
        dofs,
        loading,
        mass_kg,
        cg,
        inertia,
        rigid_modes,
        modes,
        damping: def.damping,
        breakdown,
        mesh,
    })
}

/// Ties the nodes of the components that may not deform (Section 4.1.1):
/// rigid: everything; wings: all but the wings; wings and fuselage: the tails
/// to their roots.
fn stiffen(mesh: &mut Mesh, flex: Flexibility, junction: Option<usize>) {
    let s = &mut mesh.structure;
    let first_fuselage = mesh
        .beams
        .iter()
        .find(|b| b.role == Role::Fuselage)
        .map(|b| b.nodes[b.nodes.len() / 2]);
    let centre = junction.or(first_fuselage).unwrap_or(0);
    for b in &mesh.beams {
        let rigid = match flex {
            Flexibility::Full => false,
            Flexibility::Rigid => true,
            Flexibility::Wings => b.role != Role::Wing,
            Flexibility::WingsAndFuselage => !matches!(b.role, Role::Wing | Role::Fuselage),
        };
        if !rigid {
            continue;
        }
        let master = match flex {
            Flexibility::WingsAndFuselage => s.tied[b.nodes[0]].unwrap_or(b.nodes[0]),
            _ => centre,
        };
        for &n in &b.nodes {
            if n != master {
                s.tied[n] = Some(master);
            }
        }
    }
}

impl Analysis {
    /// The node a point is sampled from: the nearest fuselage node for
    /// stations (`on_fuselage`), the nearest node otherwise.
    pub fn host(&self, at: V3, on_fuselage: bool) -> usize {
        let s = &self.mesh.structure;
        let fus: Vec<usize> = self
            .mesh
            .beams
            .iter()
            .filter(|b| b.role == Role::Fuselage)
            .flat_map(|b| b.nodes.iter().copied())
            .collect();
        let all: Vec<usize> = (0..s.nodes.len()).collect();
        let among = if on_fuselage && !fus.is_empty() {
            &fus
        } else {
            &all
        };
        build::nearest(s, among, at).unwrap_or(0)
    }

    /// A mode's displacement at a point rigidly offset from a node.
    pub fn at_point(&self, mode: &Mode, node: usize, at: V3) -> [f64; 6] {
        let u = mode.nodes[node];
        let r = geom::sub(at, self.mesh.structure.nodes[node]);
        let t = geom::add([u[0], u[1], u[2]], geom::cross([u[3], u[4], u[5]], r));
        [t[0], t[1], t[2], u[3], u[4], u[5]]
    }

    /// The modal basis at named points: `(name, position, on_fuselage)`.
    pub fn basis(&self, points: &[(String, V3, bool)]) -> ModalBasis {
        let hosts: Vec<usize> = points.iter().map(|p| self.host(p.1, p.2)).collect();
        ModalBasis {
            mass_kg: self.mass_kg,
            cg_m: self.cg,
            inertia: self.inertia,
            points: points
                .iter()
                .map(|p| BasisPoint {
                    name: p.0.clone(),
                    at_m: p.1,
                })
                .collect(),
            modes: self
                .modes
                .iter()
                .map(|m| BasisMode {
                    frequency_hz: m.frequency_hz,
                    damping: self.damping,
                    description: m.description.clone(),
                    symmetric: m.class.symmetric,
                    shape: points
                        .iter()
                        .zip(&hosts)
                        .map(|(p, &h)| self.at_point(m, h, p.1))
                        .collect(),
                })
                .collect(),
        }
    }
}
