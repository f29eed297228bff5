//! `lgnc opt FILE --study S --from MERGED.json`: a grid study's grid taken
//! from a merged sharded sweep, so that only its local refinement runs.
//!
//! Input: the merged document (`{"studies": [sweep reports]}`) and the
//! study. Output: the grid's records in grid order, with the metrics handed
//! to the objective, exactly as the grid's own evaluation would have left
//! them. Invariant: the document's points are the study's grid point for
//! point (bitwise equal parameters), else E0773; the refinement then takes
//! the path a single `lgnc opt` run takes, so its document is the same.

use std::path::Path;

use serde::Deserialize;

use crate::driver::errors::{self, Failure};
use crate::model::{Method, StudyDef};
use crate::optimise::{full_factorial, Record, StudyObjective, StudyProblem, SweepReport};

#[derive(Deserialize)]
struct Document {
    studies: Vec<SweepReport>,
}

fn refuse(path: &Path, why: String) -> u8 {
    let d =
        errors::unlocated("E0773", "the grid does not match the study", why).with_hint(format!(
        "sweep the study again (`lgnc sweep --shard`, `lgnc merge -o {}`) from its current file",
        path.display()
    ));
    super::output::raise(Failure::input(d))
}

/// The sweeps of a merged document.
pub(super) fn read_grids(path: &Path) -> Result<Vec<SweepReport>, u8> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| super::output::raise(errors::unreadable(path, e)))?;
    serde_json::from_str::<Document>(&text)
        .map(|d| d.studies)
        .map_err(|e| {
            refuse(
                path,
                format!(
                    "`{}` is not the JSON of `lgnc merge` or `lgnc sweep --format json`: {e}",
                    path.display()
                ),
            )
        })
}

/// The grid of study `name` from `grids`, as records for
/// [`crate::optimise::run_study_from`]; its metrics go to `objective`.
pub(super) fn grid_of(
    path: &Path,
    grids: &[SweepReport],
    name: &str,
    study: &StudyDef,
    problem: &StudyProblem,
    objective: &StudyObjective<'_>,
) -> Result<Vec<(Vec<f64>, Record)>, u8> {
    let file = path.display();
    if !matches!(study.method, Method::Grid | Method::GridRefine(_)) {
        return Err(super::output::fail(
            super::EXIT_USAGE,
            format!("--from gives a grid: `{name}` is not a grid study"),
        ));
    }
    let Some(sweep) = grids.iter().find(|s| s.name == name) else {
        return Err(refuse(path, format!("`{file}` has no sweep of `{name}`")));
    };
    let shape = super::study::grid_shape(study);
    let names = super::study::var_names(study);
    if sweep.variables != names || sweep.shape != shape {
        return Err(refuse(
            path,
            format!("the sweep of `{name}` in `{file}` has another grid (variables or size)"),
        ));
    }
    if sweep.interrupted {
        return Err(refuse(
            path,
            format!("the sweep of `{name}` in `{file}` was interrupted"),
        ));
    }
    let grid = full_factorial(&problem.space, &shape);
    if sweep.points.len() != grid.len() {
        return Err(refuse(
            path,
            format!(
                "the sweep of `{name}` in `{file}` has {} of its {} points",
                sweep.points.len(),
                grid.len()
            ),
        ));
    }
    let mut records = Vec::with_capacity(grid.len());
    for (i, (u, p)) in grid.iter().zip(&sweep.points).enumerate() {
        let x = problem.space.to_physical(u);
        let same = names.iter().zip(&x).all(|(n, v)| {
            p.parameters
                .get(n)
                .and_then(serde_json::Value::as_f64)
                .is_some_and(|w| w.to_bits() == v.to_bits())
        });
        if !same {
            return Err(refuse(
                path,
                format!("point {i} of `{name}` in `{file}` is not the study's grid point {i}"),
            ));
        }
        if let Some(d) = p.detail() {
            objective.remember(&x, d);
        }
        records.push((
            u.clone(),
            Record {
                x,
                outcome: p.outcome(),
            },
        ));
    }
    Ok(records)
}
