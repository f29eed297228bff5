//! The simulator behind a study's design points: the airframe's modal basis
//! once per study, then one touchdown per point with the design values bound
//! into the strut overrides.

use serde_json::{Map, Value};

use crate::airframe::ModalBasis;
use crate::model::{ItemDef, ItemId, Model, StudyDef};
use crate::optimise::{bind_design, Simulate};
use crate::sim::output::metrics_json;
use crate::sim::{prepare_def, study_basis, SimOptions};

/// One study's simulator.
struct StudySim<'m> {
    model: &'m Model,
    study: &'m StudyDef,
    basis: (ModalBasis, Vec<String>),
}

impl Simulate for StudySim<'_> {
    fn simulate(&self, x: &[f64]) -> Result<Map<String, Value>, String> {
        let sd = bind_design(self.study, x);
        let o = SimOptions::default();
        let p = prepare_def(self.model, &sd, &o, Some(&self.basis)).map_err(|e| e.to_string())?;
        let r = crate::sim::run(&p).map_err(|e| e.to_string())?;
        if let Some(g) = r.gears.iter().find(|g| g.bottomed) {
            return Err(format!("the strut of gear `{}` bottomed", g.name));
        }
        match metrics_json(&r, &p.case_name) {
            Value::Object(m) => Ok(m),
            _ => Err("the simulator gave no metrics".into()),
        }
    }
}

/// The simulator for the study `id`: design values → `lgnc sim`'s metrics.
pub fn simulator<'m>(model: &'m Model, id: ItemId) -> Result<Box<dyn Simulate + 'm>, String> {
    let item = model.item(id);
    let ItemDef::Study(study) = &item.def else {
        return Err(format!("`{}` is not a study", item.name));
    };
    let basis = study_basis(model, study, &SimOptions::default())
        .map_err(|e| format!("study `{}`: {e}", item.name))?;
    Ok(Box::new(StudySim {
        model,
        study,
        basis,
    }))
}
