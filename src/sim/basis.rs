//! The simulator's airframe adapter: an aircraft's airframe → a
//! [`ModalBasis`] whose points are the airframe's stations and its gear
//! attachments (named by gear; a mirrored gear gives `NAME.right` at y > 0
//! and `NAME.left` at y < 0).
//!
//! A stick model goes to [`crate::airframe::aircraft_basis`]; the plain
//! modal form is handled here. Mode shapes at an attachment
//! or station come from the modal point of the same name (`mlg_right` for
//! `mlg.right`, as point names cannot contain dots), else they are zero and
//! a warning says so.

use crate::airframe::{BasisPoint, ModalBasis};
use crate::model::{AircraftId, AirframeDef, Flexibility, GearDef, Model};

use super::SimError;

/// The basis of an aircraft's airframe with its gear attachment points, and warnings.
pub fn aircraft_basis(
    model: &Model,
    aircraft: AircraftId,
    config: Option<&str>,
    cutoff_hz: f64,
    flexible: Flexibility,
) -> Result<(ModalBasis, Vec<String>), SimError> {
    let ac = model.get(aircraft);
    let (af_name, af) = (model.name(ac.airframe), model.get(ac.airframe));
    let Some(modal) = &af.modal else {
        // A stick model: the airframe module's modal analysis, whose points
        // are the stations and the gear attachments by gear name.
        let basis = crate::airframe::aircraft_basis(model, aircraft, config, cutoff_hz, flexible)
            .map_err(|e| SimError::Airframe {
            airframe: af_name.to_string(),
            error: e,
        })?;
        return Ok((basis, Vec::new()));
    };
    // A modal-form airframe's modes carry no component labels: `check`
    // (E0715) and the driver refuse the component levels, so only `Rigid`
    // (no modes) differs from the rest here.
    let source = ModalBasis::from_modal_input(modal);
    let mut warnings = Vec::new();
    let mut basis = ModalBasis {
        points: Vec::new(),
        modes: source.modes.clone(),
        ..source.clone()
    };
    for m in &mut basis.modes {
        m.shape.clear();
    }
    let mut add = |name: String, at_m: [f64; 3], warnings: &mut Vec<String>| {
        // Point names cannot contain dots: `mlg.right` may be written `mlg_right`.
        let from = source
            .point(&name)
            .or_else(|| source.point(&name.replace('.', "_")));
        if from.is_none() && !source.modes.is_empty() {
            warnings.push(format!(
                "airframe `{af_name}` has no modal point `{name}`: its mode shapes there are taken as zero"
            ));
        }
        for (m, sm) in basis.modes.iter_mut().zip(&source.modes) {
            m.shape.push(from.map_or([0.0; 6], |i| sm.shape[i]));
        }
        basis.points.push(BasisPoint { name, at_m });
    };
    for st in stations(af) {
        add(st.0, st.1, &mut warnings);
    }
    for &g in &ac.gears {
        for (name, at) in attachment_points(model.name(g), model.get(g)) {
            add(name, at, &mut warnings);
        }
    }
    match flexible {
        Flexibility::Rigid => basis.modes.clear(),
        _ => basis.truncate(cutoff_hz),
    }
    Ok((basis, warnings))
}

/// The stations of an airframe (name, position).
pub fn stations(af: &AirframeDef) -> Vec<(String, [f64; 3])> {
    af.stations
        .iter()
        .map(|s| (s.name.clone(), s.at_m))
        .collect()
}

/// The attachment points of a gear definition by the names the basis uses.
pub fn attachment_points(name: &str, g: &GearDef) -> Vec<(String, [f64; 3])> {
    let [x, y, z] = g.attach_m;
    if g.mirror {
        vec![
            (format!("{name}.right"), [x, y.abs(), z]),
            (format!("{name}.left"), [x, -y.abs(), z]),
        ]
    } else {
        vec![(name.to_string(), [x, y, z])]
    }
}
