//! Gear roles: what a gear is for, which decides the metrics it counts in.
//!
//! Input: the role a gear block states (`role = main;`, if any), whether the
//! gear is mirrored, its lateral attachment, and how many gear definitions
//! the assembly (an aircraft, later a drop-test rig) holds. Output: one
//! [`GearRole`] per gear of the assembly.
//!
//! Invariant: a stated role is always kept. Unstated, a gear is `main` when
//! it is mirrored, off the centre line (y ≠ 0), or the only gear of its
//! assembly (a drop-test rig, a single-gear test aircraft); otherwise
//! (a centre-line gear among others) it is `nose`. A `tail` gear is never a
//! default: it must be stated. The "main gears" metrics (summed peak force,
//! mean stroke efficiency, the cost of Eq. 3.36) aggregate role `main` only.

use serde::{Deserialize, Serialize};

/// The role of a gear in its aircraft or rig.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GearRole {
    /// Carries the landing: counts in the "main gears" metrics and the cost.
    Main,
    /// A centre-line gear ahead of the mains: reported, not aggregated.
    Nose,
    /// A centre-line gear behind the mains: reported, not aggregated.
    Tail,
}

impl GearRole {
    /// Every role with the name written in `.lgn` files.
    pub const ALL: [(GearRole, &'static str); 3] = [
        (GearRole::Main, "main"),
        (GearRole::Nose, "nose"),
        (GearRole::Tail, "tail"),
    ];

    /// The role written `name`, if there is one.
    pub fn by_name(name: &str) -> Option<GearRole> {
        GearRole::ALL
            .iter()
            .find(|(_, n)| *n == name)
            .map(|(r, _)| *r)
    }

    /// The name written in `.lgn` files (`main`, `nose`, `tail`).
    pub fn name(self) -> &'static str {
        match self {
            GearRole::Main => "main",
            GearRole::Nose => "nose",
            GearRole::Tail => "tail",
        }
    }

    /// The role of a gear whose block states `stated` (or nothing), in an
    /// assembly of `gear_count` gear definitions (a mirrored pair is one).
    pub fn resolve(
        stated: Option<GearRole>,
        mirror: bool,
        attach_y_m: f64,
        gear_count: usize,
    ) -> GearRole {
        match stated {
            Some(role) => role,
            None if mirror || attach_y_m != 0.0 || gear_count == 1 => GearRole::Main,
            None => GearRole::Nose,
        }
    }
}

impl std::fmt::Display for GearRole {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for (role, name) in GearRole::ALL {
            assert_eq!(GearRole::by_name(name), Some(role));
            assert_eq!(role.name(), name);
        }
        assert_eq!(GearRole::by_name("Main"), None);
    }

    #[test]
    fn the_default_rule() {
        use GearRole::*;
        // The A220: a centre-line nose gear and a mirrored main pair.
        assert_eq!(GearRole::resolve(None, false, 0.0, 2), Nose);
        assert_eq!(GearRole::resolve(None, true, 3.36, 2), Main);
        // Off the centre line without `mirror`: one side of a main pair.
        assert_eq!(GearRole::resolve(None, false, -3.36, 3), Main);
        // The only gear (a drop-test rig): main, even on the centre line.
        assert_eq!(GearRole::resolve(None, false, 0.0, 1), Main);
        // A stated role wins over every default.
        assert_eq!(GearRole::resolve(Some(Main), false, 0.0, 2), Main);
        assert_eq!(GearRole::resolve(Some(Tail), false, 0.0, 2), Tail);
        assert_eq!(GearRole::resolve(Some(Nose), true, 3.0, 1), Nose);
    }
}
