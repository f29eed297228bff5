//! `lgnc sim`'s flags for one study → checked [`SimOptions`]. `--case` is
//! found by name (E0751 with did-you-mean, E0752), and the study is
//! elaborated again as it will run, with the case and flexibility the flags
//! give: the case's mass configuration (E0710), the levels a modal-form
//! airframe offers (E0715) and the gears at the case. The numeric flags
//! are range-checked where clap parses them (exit 2). Invariant: what this
//! returns, `sim::prepare_def` accepts without a model error.

use super::errors::Failure;
use super::lookup::{find_item, not_bindable, Want};
use crate::diag::Diagnostic;
use crate::model::{Flexibility, LandingId, Model, StudyId, Subject};
use crate::sim::SimOptions;

/// The settings `lgnc sim` takes from its command line.
#[derive(Debug, Clone, Default)]
pub struct SimFlags<'a> {
    pub case: Option<&'a str>,
    pub tolerance: Option<f64>,
    pub cutoff_hz: Option<f64>,
    pub flexibility: Option<Flexibility>,
    pub duration_s: Option<f64>,
    /// See [`SimOptions::exact_output`].
    pub exact_output: bool,
    /// See [`SimOptions::record_modes`].
    pub record_modes: bool,
}

/// The options of one simulation of `study`, or the refusal of a flag.
pub fn options(model: &Model, study: StudyId, flags: &SimFlags<'_>) -> Result<SimOptions, Failure> {
    if model.get(study).landing().is_none() {
        drop_flags(model, study, flags)?;
    }
    let case = flags.case.map(|name| landing(model, name)).transpose()?;
    if case.is_some() || flags.flexibility.is_some() {
        let mut sd = model.get(study).clone();
        if let (Subject::Landing { cases, .. }, Some(given)) = (&mut sd.subject, case) {
            *cases = vec![given];
        }
        sd.flexibility = flags.flexibility.unwrap_or(sd.flexibility);
        let refused = crate::elaborate::check_study(model, study, &sd);
        if let Some(d) = refused.into_iter().find(Diagnostic::is_error) {
            return Err(Failure::input(d.with_note(as_run(flags))));
        }
    }
    Ok(SimOptions {
        case,
        tolerance: flags.tolerance,
        cutoff_hz: flags.cutoff_hz,
        flexibility: flags.flexibility,
        duration_s: flags.duration_s,
        exact_output: flags.exact_output,
        record_modes: flags.record_modes,
        ..SimOptions::default()
    })
}

/// A drop-test study refuses the flags that only an aircraft has (E0767).
fn drop_flags(model: &Model, study: StudyId, flags: &SimFlags<'_>) -> Result<(), Failure> {
    let given = [
        ("--case", flags.case.is_some()),
        ("--flexibility", flags.flexibility.is_some()),
        ("--cutoff", flags.cutoff_hz.is_some()),
        ("--participation", flags.record_modes),
    ];
    let Some((flag, _)) = given.iter().find(|(_, on)| *on) else {
        return Ok(());
    };
    let item = model.item(study);
    Err(Failure::input(
        Diagnostic::error(
            "E0767",
            "command cannot run on this input",
            item.name_span,
            format!(
                "study `{}` is a drop test: `{flag}` has no meaning for it",
                item.name
            ),
        )
        .with_note("a drop-test rig has no landing case and no airframe modes")
        .with_hint(format!("remove `{flag}`")),
    ))
}

/// "as run with `--case heavy --flexibility wings`".
fn as_run(flags: &SimFlags<'_>) -> String {
    let mut given = Vec::new();
    if let Some(c) = flags.case {
        given.push(format!("--case {c}"));
    }
    if let Some(f) = flags.flexibility {
        given.push(format!("--flexibility {}", f.name()));
    }
    format!("as run with `{}`", given.join(" "))
}

/// The landing case named `name`.
fn landing(model: &Model, name: &str) -> Result<LandingId, Failure> {
    let id = find_item(model, name, Want::LANDING)?;
    model.id(id).ok_or_else(|| not_bindable(model, id, name))
}
