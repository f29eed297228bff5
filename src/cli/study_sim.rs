//! The simulator behind a study's design points.

use crate::model::{ItemId, Model};
use crate::optimise::Simulate;

/// The simulator for the study `id`: design values → `lgnc sim`'s metrics.
pub fn simulator<'m>(model: &'m Model, id: ItemId) -> Result<Box<dyn Simulate + 'm>, String> {
    let _ = (model, id);
    Err("the touchdown simulator is not part of this build yet".into())
}
