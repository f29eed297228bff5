//! Acceleration frequency responses of the free airframe to forces at
//! named points (Section 4.2, Figure 4.3), from a [`ModalBasis`]: the rigid
//! body (heave, pitch, roll about the CG) plus the flexible modes with
//! their damping, and the rigid-airframe level of Eq. 4.1.

use num_complex::Complex64;

use super::geom::{self, V3};
use super::modal::ModalBasis;

/// Eq. 4.1: vertical acceleration at `x_ref` of a rigid aircraft under a
/// vertical force `f` at `x_f` (heave plus pitch about the CG).
pub fn eq_4_1(f: f64, mass: f64, x_cg: f64, x_f: f64, iyy: f64, x_ref: f64) -> f64 {
    f * (1.0 / mass + (x_cg - x_f) * (x_cg - x_ref) / iyy)
}

/// Rigid-body acceleration (m/s², global) at `at` under forces `(point, force)`.
pub fn rigid_acceleration(b: &ModalBasis, forces: &[(V3, V3)], at: V3) -> V3 {
    let mut f = [0.0; 3];
    let mut moment = [0.0; 3];
    for (p, force) in forces {
        f = geom::add(f, *force);
        moment = geom::add(moment, geom::cross(geom::sub(*p, b.cg_m), *force));
    }
    // I α = M through the inertia's Cholesky factor (it is positive
    // definite for any real airframe; a degenerate one gets no rotation).
    let inertia = nalgebra::Matrix3::from_fn(|i, j| b.inertia[i][j]);
    let alpha = inertia
        .cholesky()
        .map(|c| c.solve(&nalgebra::Vector3::from(moment)).into())
        .unwrap_or([0.0; 3]);
    geom::add(
        geom::scale(f, 1.0 / b.mass_kg),
        geom::cross(alpha, geom::sub(at, b.cg_m)),
    )
}

/// Complex vertical acceleration at point `s` (index into the basis points)
/// for vertical forces `(point index, N)` at frequency `f_hz`.
pub fn vertical(b: &ModalBasis, forces: &[(usize, f64)], s: usize, f_hz: f64) -> Complex64 {
    let loads: Vec<(V3, V3)> = forces
        .iter()
        .map(|&(i, fz)| (b.points[i].at_m, [0.0, 0.0, fz]))
        .collect();
    let mut a = Complex64::new(rigid_acceleration(b, &loads, b.points[s].at_m)[2], 0.0);
    let w = 2.0 * std::f64::consts::PI * f_hz;
    for m in &b.modes {
        let wr = 2.0 * std::f64::consts::PI * m.frequency_hz;
        let gen: f64 = forces.iter().map(|&(i, fz)| m.shape[i][2] * fz).sum();
        let den = Complex64::new(wr * wr - w * w, 2.0 * m.damping * wr * w);
        a += Complex64::new(-w * w * m.shape[s][2] * gen, 0.0) / den;
    }
    a
}

/// Magnitudes (m/s²) at each station over a frequency grid, and the rigid level.
#[derive(Debug, Clone)]
pub struct Frf {
    pub freq_hz: Vec<f64>,
    pub stations: Vec<String>,
    /// `[station][frequency]`.
    pub magnitude: Vec<Vec<f64>>,
    /// Rigid-airframe acceleration per station.
    pub rigid: Vec<f64>,
}

/// The vertical-acceleration FRF at `stations` for forces at `force_points`.
pub fn compute(
    b: &ModalBasis,
    forces: &[(usize, f64)],
    stations: &[usize],
    freq_hz: &[f64],
) -> Frf {
    let rigid_b = b.rigid();
    Frf {
        freq_hz: freq_hz.to_vec(),
        stations: stations.iter().map(|&s| b.points[s].name.clone()).collect(),
        magnitude: stations
            .iter()
            .map(|&s| {
                freq_hz
                    .iter()
                    .map(|&f| vertical(b, forces, s, f).norm())
                    .collect()
            })
            .collect(),
        rigid: stations
            .iter()
            .map(|&s| vertical(&rigid_b, forces, s, 1.0).re)
            .collect(),
    }
}
