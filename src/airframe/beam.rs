//! The 12-DOF Euler–Bernoulli space-frame element.
//!
//! Local axes: x′ along the element, y′ and z′ the section axes. DOFs per
//! node: u, v, w (along x′, y′, z′) and θx, θy, θz. `ei_z` (E·I about z′)
//! resists deflection v, `ei_y` (E·I about y′) deflection w.

use nalgebra::{Matrix3, SMatrix};

use super::geom::M3;

/// Section stiffnesses of one element.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section {
    /// E·A (N).
    pub ea: f64,
    /// G·J (N·m²).
    pub gj: f64,
    /// E·I about local y′ (N·m²): bending with deflection along z′.
    pub ei_y: f64,
    /// E·I about local z′ (N·m²): bending with deflection along y′.
    pub ei_z: f64,
}

/// Which stiffness a part of the element matrix comes from (for mode classification).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Part {
    Axial,
    Torsion,
    /// Deflection along z′ (about y′).
    BendY,
    /// Deflection along y′ (about z′).
    BendZ,
}

pub const PARTS: [Part; 4] = [Part::Axial, Part::Torsion, Part::BendY, Part::BendZ];

pub type Mat12 = SMatrix<f64, 12, 12>;

/// One part of the local stiffness matrix of an element of length `l`.
pub fn local_part(s: &Section, l: f64, part: Part) -> Mat12 {
    let mut k = Mat12::zeros();
    let mut put2 = |a: usize, b: usize, v: f64| {
        k[(a, a)] += v;
        k[(b, b)] += v;
        k[(a, b)] -= v;
        k[(b, a)] -= v;
    };
    match part {
        Part::Axial => put2(0, 6, s.ea / l),
        Part::Torsion => put2(3, 9, s.gj / l),
        Part::BendZ | Part::BendY => {
            // (v1, θz1, v2, θz2) for BendZ; (w1, θy1, w2, θy2) with the
            // rotation sign flipped for BendY.
            let (ei, d, r, sg) = match part {
                Part::BendZ => (s.ei_z, [1, 7], [5, 11], 1.0),
                _ => (s.ei_y, [2, 8], [4, 10], -1.0),
            };
            let c = ei / (l * l * l);
            let idx = [d[0], r[0], d[1], r[1]];
            let base = [
                [12.0, 6.0 * l, -12.0, 6.0 * l],
                [6.0 * l, 4.0 * l * l, -6.0 * l, 2.0 * l * l],
                [-12.0, -6.0 * l, 12.0, -6.0 * l],
                [6.0 * l, 2.0 * l * l, -6.0 * l, 4.0 * l * l],
            ];
            let sign = [1.0, sg, 1.0, sg];
            for i in 0..4 {
                for j in 0..4 {
                    k[(idx[i], idx[j])] += c * base[i][j] * sign[i] * sign[j];
                }
            }
        }
    }
    k
}

/// The full local stiffness matrix.
pub fn local_stiffness(s: &Section, l: f64) -> Mat12 {
    PARTS
        .iter()
        .fold(Mat12::zeros(), |k, &p| k + local_part(s, l, p))
}

/// `Tᵀ K T` with `T = diag(R, R, R, R)`, `R` the rows of the local axes in
/// global coordinates: the element matrix in global axes.
pub fn to_global(k: &Mat12, frame: &M3) -> Mat12 {
    let r = Matrix3::from_fn(|i, j| frame[i][j]);
    let mut t = Mat12::zeros();
    for b in 0..4 {
        t.fixed_view_mut::<3, 3>(3 * b, 3 * b).copy_from(&r);
    }
    t.transpose() * (k * t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rigid_translation_and_rotation_store_no_energy() {
        let s = Section {
            ea: 3.0,
            gj: 5.0,
            ei_y: 7.0,
            ei_z: 11.0,
        };
        let l = 2.0;
        let k = local_stiffness(&s, l);
        // Rotation about z′ by a small angle: v = x θ, θz = θ.
        let mut u = nalgebra::SVector::<f64, 12>::zeros();
        u[5] = 1.0;
        u[11] = 1.0;
        u[7] = l;
        // Rotation about y′: w = −x θ, θy = θ.
        let mut w = nalgebra::SVector::<f64, 12>::zeros();
        w[4] = 1.0;
        w[10] = 1.0;
        w[8] = -l;
        for v in [u, w] {
            let f = k * v;
            assert!(f.amax() < 1e-12, "{f}");
        }
    }
}
