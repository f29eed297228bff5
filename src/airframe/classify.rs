//! Names a flexible mode from its shape: symmetry from the mirror image of
//! the displacements, component and kind from where the strain energy is
//! (per element, split into axial, torsion and the two bending planes).

use std::collections::BTreeMap;

use super::beam::Part;
use super::build::Role;
use super::geom;
use super::structure::{part_index, Structure};

/// What a mode mainly does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Kind {
    /// Out-of-plane bending (wings, tails), vertical bending (fuselage).
    Bending,
    /// In-plane bending (lifting surfaces), lateral bending (fuselage).
    InPlane,
    Torsion,
    Axial,
}

/// The classification of one mode.
#[derive(Debug, Clone, PartialEq)]
pub struct Class {
    pub symmetric: Option<bool>,
    pub role: Role,
    pub kind: Kind,
    /// Share of the strain energy in the dominant component and kind.
    pub share: f64,
}

/// For each node, its mirror image about the x–z plane, if the mesh has one.
pub fn mirror_map(s: &Structure) -> Vec<Option<usize>> {
    let tol = 1e-6;
    s.nodes
        .iter()
        .map(|p| {
            let q = geom::mirror(*p);
            s.nodes
                .iter()
                .position(|r| geom::norm(geom::sub(*r, q)) < tol)
        })
        .collect()
}

/// Whether node displacements are symmetric (`Some(true)`), anti-symmetric,
/// or neither (`None`, e.g. a mesh without mirror images).
pub fn symmetry(u: &[[f64; 6]], mirror: &[Option<usize>]) -> Option<bool> {
    // Mirror image of a displacement: (ux, −uy, uz, −rx, ry, −rz).
    const S: [f64; 6] = [1.0, -1.0, 1.0, -1.0, 1.0, -1.0];
    let (mut sym, mut anti) = (0.0, 0.0);
    for (i, m) in mirror.iter().enumerate() {
        let j = (*m)?;
        for d in 0..6 {
            let image = S[d] * u[j][d];
            sym += (u[i][d] - image).powi(2);
            anti += (u[i][d] + image).powi(2);
        }
    }
    // `sym` is small for a symmetric mode; a clear margin is required.
    if sym < 0.1 * anti {
        Some(true)
    } else if anti < 0.1 * sym {
        Some(false)
    } else {
        None
    }
}

/// Kinetic energy (per ω²) of a mode by role of the node each mass hangs on.
pub fn kinetic(s: &Structure, roles: &[Role], u: &[[f64; 6]]) -> BTreeMap<Role, f64> {
    let mut out = BTreeMap::new();
    for m in &s.masses {
        let n = m.node;
        let th = [u[n][3], u[n][4], u[n][5]];
        let r = geom::sub(m.at, s.nodes[n]);
        let t = geom::add([u[n][0], u[n][1], u[n][2]], geom::cross(th, r));
        let e = m.mass * geom::dot(t, t) + geom::dot(th, geom::mat_vec(&m.inertia, th));
        *out.entry(roles[s.node_component[n]]).or_default() += e;
    }
    out
}

/// Strain energy of a mode by role and kind.
pub fn strain(s: &Structure, roles: &[Role], u: &[[f64; 6]]) -> BTreeMap<(Role, Kind), f64> {
    let energy = s.energy_parts(u);
    let mut by: BTreeMap<(Role, Kind), f64> = BTreeMap::new();
    for (e, parts) in s.elements.iter().zip(&energy) {
        let role = roles[e.component];
        for p in [Part::Axial, Part::Torsion, Part::BendY, Part::BendZ] {
            *by.entry((role, kind_of(role, p))).or_default() += parts[part_index(p)];
        }
    }
    by
}

/// A lifting surface carrying at least this share of the strain energy in
/// one kind names the mode (anti-symmetric in-plane wing bending drives the
/// fuselage laterally, yet it is the wing's mode).
pub const LIFTING_SHARE: f64 = 0.4;

/// Classifies a mode from its node displacements: by a lifting surface's
/// dominant deformation when it carries [`LIFTING_SHARE`] of the strain
/// energy, otherwise by the component with the most strain energy.
pub fn classify(s: &Structure, roles: &[Role], u: &[[f64; 6]], mirror: &[Option<usize>]) -> Class {
    let by = strain(s, roles, u);
    let total: f64 = by.values().sum();
    let share = |v: f64| if total > 0.0 { v / total } else { 0.0 };
    let lifting = by
        .iter()
        .filter(|((r, _), _)| matches!(r, Role::Wing | Role::HorizontalTail | Role::VerticalTail))
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map(|((r, k), v)| (*r, *k, share(*v)));
    let (role, kind, sh) = match lifting {
        Some(l) if l.2 >= LIFTING_SHARE => l,
        _ => {
            let mut per_role: BTreeMap<Role, f64> = BTreeMap::new();
            for ((r, _), v) in &by {
                *per_role.entry(*r).or_default() += v;
            }
            let role = per_role
                .iter()
                .max_by(|a, b| a.1.total_cmp(b.1))
                .map(|(r, _)| *r)
                .unwrap_or(Role::Other);
            let (kind, e) = by
                .iter()
                .filter(|((r, _), _)| *r == role)
                .max_by(|a, b| a.1.total_cmp(b.1))
                .map(|((_, k), v)| (*k, *v))
                .unwrap_or((Kind::Bending, 0.0));
            (role, kind, share(e))
        }
    };
    Class {
        symmetric: symmetry(u, mirror),
        role,
        kind,
        share: sh,
    }
}

/// Local z′ is the chord for lifting surfaces (so bending about z′ is
/// out-of-plane) and global z for the fuselage (so bending about y′ is vertical).
fn kind_of(role: Role, p: Part) -> Kind {
    match (role, p) {
        (_, Part::Axial) => Kind::Axial,
        (_, Part::Torsion) => Kind::Torsion,
        (Role::Fuselage, Part::BendY) => Kind::Bending,
        (Role::Fuselage, Part::BendZ) => Kind::InPlane,
        (_, Part::BendZ) => Kind::Bending,
        (_, Part::BendY) => Kind::InPlane,
    }
}

fn ordinal(n: usize) -> String {
    let suffix = match (n % 10, n % 100) {
        (1, 11) | (2, 12) | (3, 13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    format!("{n}{suffix}")
}

/// Descriptions in the style of Table 3.11 ("Symmetric wing 1st bending"),
/// numbering modes of the same symmetry, component and kind in frequency order.
pub fn describe(classes: &[Class]) -> Vec<String> {
    let mut count: BTreeMap<(Option<bool>, Role, Kind), usize> = BTreeMap::new();
    classes
        .iter()
        .map(|c| {
            let n = count.entry((c.symmetric, c.role, c.kind)).or_default();
            *n += 1;
            let sym = match c.symmetric {
                Some(true) => "Symmetric ",
                Some(false) => "Anti-symmetric ",
                None => "",
            };
            let comp = c.role.noun();
            let o = ordinal(*n);
            let body = match (c.role, c.kind) {
                // Vertical bending is symmetric and lateral anti-symmetric,
                // so Table 3.11 names both "fuselage bending".
                (Role::Fuselage, Kind::Bending | Kind::InPlane) => format!("{comp} {o} bending"),
                (_, Kind::Bending) => format!("{comp} {o} bending"),
                (_, Kind::InPlane) => format!("{comp} in-plane {o} bending"),
                (_, Kind::Torsion) => format!("{comp} {o} torsion"),
                (_, Kind::Axial) => format!("{comp} {o} extension"),
            };
            let text = format!("{sym}{body}");
            let mut ch = text.chars();
            match ch.next() {
                Some(f) => f.to_uppercase().collect::<String>() + ch.as_str(),
                None => text,
            }
        })
        .collect()
}
