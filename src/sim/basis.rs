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
use crate::model::{AirframeDef, Flexibility, GearDef, ItemDef, ItemId, Model};

use super::SimError;

/// The basis of an aircraft's airframe with its gear attachment points, and warnings.
pub fn aircraft_basis(
    model: &Model,
    aircraft: ItemId,
    config: Option<&str>,
    cutoff_hz: f64,
    flexible: Flexibility,
) -> Result<(ModalBasis, Vec<String>), SimError> {
    let ItemDef::Aircraft(ac) = &model.item(aircraft).def else {
        return Err(SimError::Setup(format!(
            "`{}` is not an aircraft",
            model.item(aircraft).name
        )));
    };
    let af_item = model.item(ac.airframe);
    let ItemDef::Airframe(af) = &af_item.def else {
        return Err(SimError::Setup(format!(
            "`{}` is not an airframe",
            af_item.name
        )));
    };
    let Some(modal) = &af.modal else {
        // A stick model: the airframe module's modal analysis, whose points
        // are the stations and the gear attachments by gear name.
        let basis = crate::airframe::aircraft_basis(model, aircraft, config, cutoff_hz, flexible)
            .map_err(|e| SimError::Setup(format!("airframe `{}`: {e}", af_item.name)))?;
        return Ok((basis, Vec::new()));
    };
    if !matches!(flexible, Flexibility::Rigid | Flexibility::Full) {
        return Err(SimError::Setup(format!(
            "airframe `{}` is in the modal form, whose modes carry no component labels: only `rigid` or `full` flexibility can be selected",
            af_item.name
        )));
    }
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
                "airframe `{}` has no modal point `{name}`: its mode shapes there are taken as zero",
                af_item.name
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
    for g in &ac.gears {
        let item = model.item(*g);
        let ItemDef::Gear(gd) = &item.def else {
            continue;
        };
        for (name, at) in attachment_points(&item.name, gd) {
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
