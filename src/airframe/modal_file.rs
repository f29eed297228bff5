//! Modes from another FE model in a JSON file (`modal { file = "..."; }`):
//!
//! ```json
//! { "points": [ { "name": "cockpit", "at": [2.0, 0.0, 1.85] } ],
//!   "modes": [ { "frequency_hz": 1.99, "damping": 0.05,
//!                "description": "Symmetric wing 1st bending",
//!                "shape": [ [0.0, 0.0, 0.0012] ] } ] }
//! ```
//!
//! `shape` has one entry per point: 3 translations (m) or 6 values with
//! rotations (rad), mass-normalised. `points` may be left out when the
//! `modal` block names them; `damping` defaults to 0.05.

use serde::Deserialize;

use super::error::AirframeError;
use super::modal::{BasisMode, BasisPoint, ModalBasis};

#[derive(Debug, Deserialize)]
struct File {
    #[serde(default)]
    points: Vec<Point>,
    modes: Vec<Mode>,
}

#[derive(Debug, Deserialize)]
struct Point {
    name: String,
    at: [f64; 3],
}

#[derive(Debug, Deserialize)]
struct Mode {
    frequency_hz: f64,
    #[serde(default = "default_damping")]
    damping: f64,
    #[serde(default)]
    description: String,
    #[serde(default)]
    symmetric: Option<bool>,
    shape: Vec<Vec<f64>>,
}

fn default_damping() -> f64 {
    0.05
}

/// Replaces the points (when the file has them) and the modes of `basis`
/// by those of the JSON text.
pub fn apply(basis: &mut ModalBasis, text: &str, origin: &str) -> Result<(), AirframeError> {
    let bad = |what: String| AirframeError::Modal(format!("{origin}: {what}"));
    let f: File = serde_json::from_str(text).map_err(|e| bad(e.to_string()))?;
    if !f.points.is_empty() {
        basis.points = f
            .points
            .into_iter()
            .map(|p| BasisPoint {
                name: p.name,
                at_m: p.at,
            })
            .collect();
    }
    let n = basis.points.len();
    let mut modes = Vec::new();
    for (i, m) in f.modes.into_iter().enumerate() {
        if !(m.frequency_hz.is_finite() && m.frequency_hz > 0.0) {
            return Err(bad(format!(
                "mode {}: frequency_hz must be positive",
                i + 1
            )));
        }
        if !(0.0..=1.0).contains(&m.damping) {
            return Err(bad(format!(
                "mode {}: damping must be between 0 and 1",
                i + 1
            )));
        }
        if m.shape.len() != n {
            return Err(bad(format!(
                "mode {}: {} shape entries for {n} points",
                i + 1,
                m.shape.len()
            )));
        }
        let mut shape = Vec::new();
        for (j, s) in m.shape.iter().enumerate() {
            if !(s.len() == 3 || s.len() == 6) || s.iter().any(|v| !v.is_finite()) {
                return Err(bad(format!(
                    "mode {}, point {}: give 3 or 6 finite numbers",
                    i + 1,
                    j + 1
                )));
            }
            let mut u = [0.0; 6];
            u[..s.len()].copy_from_slice(s);
            shape.push(u);
        }
        modes.push(BasisMode {
            frequency_hz: m.frequency_hz,
            damping: m.damping,
            description: m.description,
            symmetric: m.symmetric,
            shape,
        });
    }
    modes.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    basis.modes = modes;
    Ok(())
}
