//! The simulator behind a study's design points: the airframe's modal basis
//! once per study and case, then one touchdown per point and case with the
//! design values bound into the strut overrides. Invariant: the landings
//! come back in the study's case order, so a point's result never depends
//! on how the cases were scheduled.

use super::{bind_design, Failure, Landing, Simulate};
use crate::airframe::ModalBasis;
use crate::model::{AircraftId, Flexibility, LandingId, Model, StudyDef, StudyId};
use crate::sim::summary::{Metrics, Summary};
use crate::sim::{prepare_def, study_basis, SimError, SimOptions};

/// Modal bases already computed in this run, by aircraft and settings: the
/// studies of a file usually share one airframe, whose eigen-solution is the
/// expensive part (80 ms for the A220 stick model, as much as a landing).
#[derive(Default)]
pub struct BasisCache(Vec<(BasisKey, (ModalBasis, Vec<String>))>);

/// The aircraft and the case's mass configuration (`None`: a drop test's
/// carriage), flexibility and cut-off: cases of one configuration share a
/// basis.
type BasisKey = (
    Option<(AircraftId, Option<String>)>,
    Flexibility,
    Option<u64>,
);

/// One case of a study: the case to run (`None`: the study's only subject,
/// a drop test) and its airframe basis.
struct CaseSim {
    case: Option<LandingId>,
    basis: (ModalBasis, Vec<String>),
}

/// One study's simulator.
struct StudySim<'m> {
    model: &'m Model,
    study: &'m StudyDef,
    cases: Vec<CaseSim>,
}

impl Simulate for StudySim<'_> {
    fn simulate(&self, x: &[f64]) -> Result<Vec<Landing>, Failure> {
        let sd = bind_design(self.study, x);
        // A strut whose values turn active at this point (W0700 at check
        // time) is not simulated: the point is infeasible, with that reason.
        for ov in sd.overrides() {
            if let Some(a) = crate::network::active_element(self.model, &ov.strut, &[]) {
                return Err(Failure::from(format!(
                    "the strut of gear `{}` is not passive at this point: {a}",
                    self.model.item(ov.gear).name
                )));
            }
        }
        let runs: Vec<Result<Landing, Failure>> =
            self.cases.iter().map(|c| self.run_case(&sd, c)).collect();
        if self.cases.len() == 1 {
            return runs
                .into_iter()
                .map(|r| r.map(|l| vec![l]))
                .next()
                .unwrap_or_else(|| Err(Failure::from("the study has no case".to_string())));
        }
        worst_failure(self.model, &self.cases, &runs)
            .map_or_else(|| Ok(runs.into_iter().flatten().collect()), Err)
    }
}

/// The failure of a multi-case point that falls furthest short (ties: the
/// earlier case), named by its case; `None` when every case ran.
fn worst_failure(
    model: &Model,
    cases: &[CaseSim],
    runs: &[Result<Landing, Failure>],
) -> Option<Failure> {
    let mut worst: Option<(usize, &Failure)> = None;
    for (k, r) in runs.iter().enumerate() {
        if let Err(f) = r {
            let further = |w: &Failure| f.shortfall.unwrap_or(1.0) > w.shortfall.unwrap_or(1.0);
            if worst.is_none_or(|(_, w)| further(w)) {
                worst = Some((k, f));
            }
        }
    }
    let (k, f) = worst?;
    let name = cases[k].case.map_or("", |c| model.name(c));
    Some(Failure {
        reason: format!("case `{name}`: {}", f.reason),
        shortfall: f.shortfall,
    })
}

impl StudySim<'_> {
    /// One case at the bound design point.
    fn run_case(&self, sd: &StudyDef, c: &CaseSim) -> Result<Landing, Failure> {
        let o = SimOptions {
            stop_at_bottoming: true,
            case: c.case,
            ..SimOptions::default()
        };
        // A static stroke the spring cannot reach is graded by how far
        // the spring alone overshoots it; other set-up errors are not.
        let p = prepare_def(self.model, sd, &o, Some(&c.basis)).map_err(|e| match &e {
            SimError::Preload(pe) => Failure {
                reason: e.to_string(),
                shortfall: pe.shortfall(),
            },
            _ => Failure::from(e.to_string()),
        })?;
        // Bottoming earlier falls further short: 1 at touchdown, → 0 at the end.
        let r = crate::sim::run(&p).map_err(|e| match e {
            SimError::Bottomed { gear, t_s } => Failure {
                reason: format!("the strut of gear `{gear}` bottomed"),
                shortfall: Some((1.0 - t_s / p.duration_s).clamp(1e-6, 1.0)),
            },
            e => Failure::from(e.to_string()),
        })?;
        if let Some(g) = r.gears.iter().find(|g| g.bottomed) {
            return Err(Failure::from(format!(
                "the strut of gear `{}` bottomed",
                g.name
            )));
        }
        Ok(Landing {
            case: p.case_name.clone(),
            reserve_energy: p.case.reserve_energy,
            metrics: Metrics::of(&r),
            summary: Summary::of(&r, &p.case_name),
        })
    }
}

/// The simulator for the study `id`: design values → `lgnc sim`'s metrics,
/// one set per case.
pub fn simulator<'m>(
    model: &'m Model,
    id: StudyId,
    cache: &mut BasisCache,
) -> Result<Box<dyn Simulate + 'm>, String> {
    let (item, study) = (model.item(id), model.get(id));
    let runs: Vec<Option<LandingId>> = match study.landing() {
        Some((_, cases)) => cases.iter().copied().map(Some).collect(),
        None => vec![None],
    };
    let mut cases = Vec::with_capacity(runs.len());
    for case in runs {
        let key: BasisKey = (
            study
                .landing()
                .zip(case)
                .map(|((a, _), c)| (a.aircraft, model.get(c).config.clone())),
            study.flexibility,
            study.cutoff_hz.map(f64::to_bits),
        );
        let basis = match cache.0.iter().find(|(k, _)| *k == key) {
            Some((_, b)) => b.clone(),
            None => {
                let o = SimOptions {
                    case,
                    ..SimOptions::default()
                };
                let b = study_basis(model, study, &o)
                    .map_err(|e| format!("study `{}`: {e}", item.name))?;
                cache.0.push((key, b.clone()));
                b
            }
        };
        cases.push(CaseSim { case, basis });
    }
    Ok(Box::new(StudySim {
        model,
        study,
        cases,
    }))
}
