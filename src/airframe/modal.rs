//! The modal description the simulator consumes.
//!
//! Axes are the aircraft axes of the model (x aft from the nose, y right,
//! z up). Mode shapes are mass-normalised (`φᵀ M φ = 1`), so a mode's
//! generalised mass is 1 kg·m⁰ and its stiffness is `ω²`.

use crate::model::ModalAirframe;

/// A named point where the simulator applies forces or reads accelerations.
#[derive(Debug, Clone, PartialEq)]
pub struct BasisPoint {
    pub name: String,
    /// Position in aircraft axes (m).
    pub at_m: [f64; 3],
}

/// One flexible mode.
#[derive(Debug, Clone, PartialEq)]
pub struct BasisMode {
    pub frequency_hz: f64,
    /// Viscous damping ratio.
    pub damping: f64,
    /// What the mode looks like, e.g. "symmetric wing bending".
    pub description: String,
    /// Symmetric about the x–z plane, when known.
    pub symmetric: Option<bool>,
    /// Per point (in the order of [`ModalBasis::points`]): translations
    /// (x, y, z) in m and rotations (about x, y, z) in rad per unit modal
    /// coordinate.
    pub shape: Vec<[f64; 6]>,
}

/// Rigid-body mass properties plus flexible modes at named points.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalBasis {
    pub mass_kg: f64,
    pub cg_m: [f64; 3],
    /// Inertia tensor about the centre of gravity (kg·m²).
    pub inertia: [[f64; 3]; 3],
    pub points: Vec<BasisPoint>,
    /// Flexible modes, lowest frequency first.
    pub modes: Vec<BasisMode>,
}

impl ModalBasis {
    /// The index of a named point.
    pub fn point(&self, name: &str) -> Option<usize> {
        self.points.iter().position(|p| p.name == name)
    }

    /// Keeps the modes at or below `cutoff_hz`.
    pub fn truncate(&mut self, cutoff_hz: f64) {
        self.modes.retain(|m| m.frequency_hz <= cutoff_hz);
    }

    /// The same mass properties without flexible modes.
    pub fn rigid(&self) -> ModalBasis {
        ModalBasis {
            modes: Vec::new(),
            ..self.clone()
        }
    }

    /// A basis from modes given directly in the model (translations only;
    /// rotations at the points are unknown and taken as zero).
    pub fn from_modal_input(m: &ModalAirframe) -> ModalBasis {
        let [ixx, iyy, izz, ixy, ixz, iyz] = m.inertia;
        ModalBasis {
            mass_kg: m.mass_kg,
            cg_m: m.cg_m,
            inertia: [[ixx, -ixy, -ixz], [-ixy, iyy, -iyz], [-ixz, -iyz, izz]],
            points: m
                .points
                .iter()
                .map(|(name, at)| BasisPoint {
                    name: name.clone(),
                    at_m: *at,
                })
                .collect(),
            modes: m
                .modes
                .iter()
                .map(|mode| BasisMode {
                    frequency_hz: mode.frequency_hz,
                    damping: mode.damping,
                    description: String::new(),
                    symmetric: None,
                    shape: mode
                        .shape
                        .iter()
                        .map(|t| [t[0], t[1], t[2], 0.0, 0.0, 0.0])
                        .collect(),
                })
                .collect(),
        }
    }
}
