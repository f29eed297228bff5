//! Name lookup for the command line: a name and the kinds of item a command
//! accepts → the item's id, or E0751 (no such item: did-you-mean over the
//! names of the accepted kinds, and the list of them) or E0752 (an item of
//! another kind, pointing at its definition).

use super::errors::{unlocated, Failure};
use crate::diag::did_you_mean;
use crate::model::{ItemDef, ItemId, ItemKindName, Model};

/// The kinds of item a command accepts, and how it names them.
#[derive(Debug, Clone, Copy)]
pub struct Want {
    pub kinds: &'static [ItemKindName],
    /// "network or target", for messages.
    pub noun: &'static str,
    /// "networks or targets".
    pub nouns: &'static str,
}

impl Want {
    /// A network or a target (admittance, lower, bode, synth).
    pub const NET_OR_TARGET: Want = Want {
        kinds: &[ItemKindName::Network, ItemKindName::Target],
        noun: "network or target",
        nouns: "networks or targets",
    };
    /// A target (synth without a name).
    pub const TARGET: Want = Want {
        kinds: &[ItemKindName::Target],
        noun: "target",
        nouns: "targets",
    };
    /// A network (export).
    pub const NETWORK: Want = Want {
        kinds: &[ItemKindName::Network],
        noun: "network",
        nouns: "networks",
    };
    /// A study (sim, opt, sweep).
    pub const STUDY: Want = Want {
        kinds: &[ItemKindName::Study],
        noun: "study",
        nouns: "studies",
    };
    /// A landing case (`sim --case`).
    pub const LANDING: Want = Want {
        kinds: &[ItemKindName::Landing],
        noun: "landing case",
        nouns: "landing cases",
    };
    /// An aircraft or airframe (modes, frf).
    pub const AIRFRAME: Want = Want {
        kinds: &[ItemKindName::Aircraft, ItemKindName::Airframe],
        noun: "aircraft or airframe",
        nouns: "aircraft or airframes",
    };

    fn accepts(&self, def: &ItemDef) -> bool {
        self.kinds.contains(&def.kind())
    }
}

/// The names of the root files' items of the wanted kinds, in definition
/// order, then the names they import (`use std::cases::case4;`).
pub fn candidates(model: &Model, want: Want) -> Vec<&str> {
    let own = model
        .root_items()
        .filter(|(_, it)| want.accepts(&it.def))
        .map(|(_, it)| it.name.as_str());
    let imported = model.roots.iter().flat_map(|&m| {
        model
            .module(m)
            .imports
            .iter()
            .filter(|(_, (id, _))| want.accepts(&model.item(*id).def))
            .map(|(name, _)| name.as_str())
    });
    let mut names: Vec<&str> = Vec::new();
    for n in own.chain(imported) {
        if !names.contains(&n) {
            names.push(n);
        }
    }
    names
}

/// Finds `name` among the items visible in the root files.
pub fn find_item(model: &Model, name: &str, want: Want) -> Result<ItemId, Failure> {
    let Some(id) = model.find(name) else {
        return Err(Failure::input(not_found(model, name, want)));
    };
    let item = model.item(id);
    if want.accepts(&item.def) {
        return Ok(id);
    }
    if matches!(item.def, ItemDef::Invalid(_)) {
        return Err(not_bindable(model, id, name));
    }
    let d = crate::diag::Diagnostic::error(
        "E0752",
        format!("`{name}` is not {}", article(want.noun)),
        item.name_span,
        format!("`{name}` is {} here", article(item.def.kind().noun())),
    )
    .with_hint(list_hint(model, want));
    Err(Failure::input(d))
}

/// E0752 for an item whose definition had errors (reported by `check`).
pub fn not_bindable(model: &Model, id: ItemId, name: &str) -> Failure {
    let item = model.item(id);
    Failure::input(
        crate::diag::Diagnostic::error(
            "E0752",
            format!("`{name}` cannot be used: its definition has errors"),
            item.name_span,
            format!("`{name}` is defined here"),
        )
        .with_hint("`lgnc check` lists the errors"),
    )
}

/// "a network", "an aircraft".
fn article(noun: &str) -> String {
    let vowel = noun.starts_with(['a', 'e', 'i', 'o', 'u']);
    format!("{} {noun}", if vowel { "an" } else { "a" })
}

/// E0751 with a did-you-mean and the available names.
fn not_found(model: &Model, name: &str, want: Want) -> crate::diag::Diagnostic {
    let names = candidates(model, want);
    let d = unlocated(
        "E0751",
        &format!("no {} named `{name}`", want.noun),
        format!("the loaded files define no {} `{name}`", want.noun),
    );
    if let Some(m) = crate::resolve::stdlib_item(name) {
        return d.with_note(available(&names, want)).with_hint(format!(
            "`{name}` is in the stdlib: add `use {m}::{name};` to the file"
        ));
    }
    match did_you_mean(name, names.iter().copied()).or_else(|| prefix_of(name, &names)) {
        Some(s) => d
            .with_hint(format!("did you mean `{s}`?"))
            .with_note(available(&names, want)),
        None => d.with_hint(list_hint(model, want)),
    }
}

/// The longest candidate that `name` extends (`L2opt` → `L2`), for typos
/// that add a suffix beyond the edit-distance limit.
fn prefix_of<'a>(name: &str, names: &[&'a str]) -> Option<&'a str> {
    names
        .iter()
        .copied()
        .filter(|c| c.len() >= 2 && name.len() > c.len() && name.starts_with(c))
        .max_by_key(|c| c.len())
}

fn available(names: &[&str], want: Want) -> String {
    if names.is_empty() {
        format!("the file defines no {}", want.noun)
    } else {
        format!("available: {}", names.join(", "))
    }
}

fn list_hint(model: &Model, want: Want) -> String {
    let names = candidates(model, want);
    if names.is_empty() {
        format!("the file defines no {}", want.noun)
    } else {
        format!("choose one of: {}", names.join(", "))
    }
}

/// The only item of a kind in the root files, or E0751 naming the choices.
pub fn only_item(model: &Model, want: Want, option: &str) -> Result<ItemId, Failure> {
    let found: Vec<ItemId> = model
        .root_items()
        .filter(|(_, it)| want.accepts(&it.def))
        .map(|(id, _)| id)
        .collect();
    match found.as_slice() {
        [one] => Ok(*one),
        [] => Err(Failure::input(unlocated(
            "E0751",
            &format!("no {}", want.noun),
            format!("the file defines no {}", want.noun),
        ))),
        _ => Err(Failure::input(
            unlocated(
                "E0751",
                &format!("several {}", want.nouns),
                format!("the file defines several; choose one with {option}"),
            )
            .with_hint(list_hint(model, want)),
        )),
    }
}
