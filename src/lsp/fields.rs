//! The fields of the blocks a landing engineer writes most — gears,
//! landing cases, drop tests and studies — with one line each, for completion
//! inside such a block and for hover on a field's key. Input: the kind of
//! the enclosing item. Output: its (field, text) pairs.

use crate::model::ItemKindName;

/// (field, what it means) of landing cases.
const LANDING: &[(&str, &str)] = &[
    ("mass", "aircraft mass in this case (kg)"),
    ("forward", "forward speed at touchdown (m/s)"),
    ("sink", "sink rate at touchdown (m/s); CS 25.473: 3.05 m/s at the design landing weight, 1.83 m/s at the design take-off weight"),
    ("lateral", "lateral speed (m/s), default 0"),
    ("pitch", "pitch attitude θ, nose up positive (deg)"),
    ("roll", "roll attitude (deg); a roll makes one main gear touch first (CS 25.483)"),
    ("yaw", "yaw attitude (deg)"),
    ("config", "the airframe's mass configuration, e.g. \"MLM\""),
    ("reserve_energy", "`true`: the reserve-energy descent of CS 25.723(b); a run reports whether a strut bottoms and the stroke left, and beside other cases the case only has to be survived"),
];

/// (field, what it means) of drop tests.
const DROP_TEST: &[(&str, &str)] = &[
    ("gear", "the gear on the rig (one leg of a mirrored gear)"),
    ("mass", "the dropped mass W/g, gear included (kg)"),
    ("sink", "impact velocity (m/s); or `height`"),
    ("height", "free drop height h (m); or `sink`"),
    ("lift", "lift ratio L = lift / weight, default 1"),
    ("lift_by", "`force` (a lift device) or `effective_mass` (W_e = W (h + (1 − L) d)/(h + d))"),
    ("travel", "d of the effective mass: tyre deflection plus axle travel (m); measured from the drop when absent"),
    ("ground_speed", "platen speed for wheel spin-up (m/s)"),
    ("attitude", "gear attitude (deg, within ±30°)"),
];

/// (field, what it means) of gears.
const GEAR: &[(&str, &str)] = &[
    ("attach", "attachment point (x, y, z) in aircraft axes"),
    ("mirror", "`true`: a left/right pair at y and −y"),
    ("role", "`main`, `nose` or `tail`"),
    ("stroke", "total strut stroke"),
    ("attachment_stiffness", "torsional stiffness of the fore-aft attachment"),
    ("masses", "block: `body`, `piston`, `axle` masses"),
    ("lengths", "block: `body`, `piston`, `axle` lengths"),
    ("bearings", "block: `lower` (the cylinder's) and `upper` (the piston's) bearing above the axle at full extension, for a `bearing_friction`"),
    ("tyres", "the tyres: `[mlg at y = 3.81 m, …]`"),
    ("wheel_mass", "mass of one wheel"),
    ("wheel_inertia", "spin inertia of one wheel"),
    ("strut", "the shock absorber network"),
];

/// (field, what it means) of studies.
const STUDY: &[(&str, &str)] = &[
    ("aircraft", "the aircraft, with strut overrides: `a220_300 with mlg.strut = oleo(F0, C0)`"),
    ("case", "the landing case"),
    ("cases", "several landing cases, e.g. `[level_dlw, tail_down_dlw]` (the landing envelope); constraints hold in every case"),
    ("aggregate", "how the cases' costs combine: `worst` (default), `mean` or `weighted(w1, w2, …)`"),
    ("rig", "a drop-test rig instead of an aircraft and case"),
    ("method", "`simulate`, `grid`, `nelder_mead`, `pattern_search`, `multistart(...)` or `least_squares`"),
    ("flexibility", "`rigid`, `wings`, `wings_and_fuselage` or `full` (default)"),
    ("cutoff", "mode cut-off frequency (Hz), default 100 Hz"),
    ("tolerance", "integrator tolerance, default 1e-3"),
    ("duration", "simulated time after touchdown (s), default 0.7 s"),
    ("static_stroke", "preload the struts to sit at this stroke on the ground (m)"),
];

/// The fields of an item kind (empty for kinds not listed).
pub fn fields(kind: ItemKindName) -> &'static [(&'static str, &'static str)] {
    match kind {
        ItemKindName::Landing => LANDING,
        ItemKindName::DropTest => DROP_TEST,
        ItemKindName::Gear => GEAR,
        ItemKindName::Study => STUDY,
        _ => &[],
    }
}

/// The text of field `name` in an item of `kind`.
pub fn field_doc(kind: ItemKindName, name: &str) -> Option<&'static str> {
    fields(kind)
        .iter()
        .find(|(f, _)| *f == name)
        .map(|(_, d)| *d)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_envelope_fields_are_documented() {
        assert!(field_doc(ItemKindName::Study, "cases").is_some());
        assert!(field_doc(ItemKindName::Study, "aggregate").is_some());
        assert!(field_doc(ItemKindName::Landing, "reserve_energy").is_some());
        assert!(field_doc(ItemKindName::Network, "cases").is_none());
    }
}
