//! Small 3-vector and 3×3 helpers on plain arrays (the model's storage) for
//! element frames and mass properties; the element and node matrices
//! (12 × 12, 6 × 6 congruences) are nalgebra's fixed-size matrices.

pub type V3 = [f64; 3];
pub type M3 = [[f64; 3]; 3];

pub fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub fn scale(a: V3, k: f64) -> V3 {
    [a[0] * k, a[1] * k, a[2] * k]
}

pub fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}

pub fn unit(a: V3) -> V3 {
    scale(a, 1.0 / norm(a))
}

/// The point mirrored about the x–z plane.
pub fn mirror(a: V3) -> V3 {
    [a[0], -a[1], a[2]]
}

pub fn mat_vec(a: &M3, v: V3) -> V3 {
    [dot(a[0], v), dot(a[1], v), dot(a[2], v)]
}

/// The inertia of a point mass `m` at offset `r` about the origin
/// (parallel-axis term): `m (|r|² I − r rᵀ)`.
pub fn point_inertia(m: f64, r: V3) -> M3 {
    let r2 = dot(r, r);
    let mut j = [[0.0; 3]; 3];
    for (i, row) in j.iter_mut().enumerate() {
        for (k, x) in row.iter_mut().enumerate() {
            *x = m * (if i == k { r2 } else { 0.0 } - r[i] * r[k]);
        }
    }
    j
}
