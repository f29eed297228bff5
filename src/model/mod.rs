//! The checked model: a typed, resolved form of every loaded file,
//! independent of the parse tree. Quantities are SI `f64`s, names are
//! [`ItemId`]s, and every node keeps the [`Span`] it came from.
//!
//! Produced by `check::check`; read by every later stage (network algebra,
//! airframe, simulator, optimiser, CLI and LSP).

mod airframe;
mod expr;
mod items;
mod net;
mod role;

pub use airframe::*;
pub use expr::*;
pub use items::*;
pub use net::*;
pub use role::*;

use std::collections::BTreeMap;

use crate::source::{FileId, Span};

/// Index of an item in [`Model::items`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ItemId(pub u32);

/// Index of a module in [`Model::modules`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ModuleId(pub u32);

/// One loaded file and its namespace.
#[derive(Debug, Clone)]
pub struct Module {
    /// `std::layouts` for stdlib modules, the file's display name otherwise.
    pub name: String,
    pub file: FileId,
    /// Items defined in this file, by name.
    pub items: BTreeMap<String, ItemId>,
    /// Names brought in by `use`, with the span of the import.
    pub imports: BTreeMap<String, (ItemId, Span)>,
}

impl Module {
    /// Looks a name up in this module's scope (own items first, then imports).
    pub fn lookup(&self, name: &str) -> Option<ItemId> {
        self.items
            .get(name)
            .copied()
            .or_else(|| self.imports.get(name).map(|(id, _)| *id))
    }
}

/// A named top-level definition.
#[derive(Debug, Clone)]
pub struct Item {
    pub name: String,
    /// The span of the item's name.
    pub name_span: Span,
    /// The span of the whole item.
    pub span: Span,
    pub doc: Vec<String>,
    pub module: ModuleId,
    pub def: ItemDef,
}

/// What an item defines.
#[derive(Debug, Clone)]
pub enum ItemDef {
    Const(ConstDef),
    Network(NetworkDef),
    Target(TargetDef),
    Tyre(TyreDef),
    Road(RoadDef),
    Airframe(AirframeDef),
    Gear(GearDef),
    Aircraft(AircraftDef),
    Landing(LandingDef),
    Study(StudyDef),
    /// An item whose definition had errors; references to it are not re-reported.
    Invalid(ItemKindName),
}

/// The kinds of item, for messages and lookups.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ItemKindName {
    Const,
    Network,
    Target,
    Tyre,
    Road,
    Airframe,
    Gear,
    Aircraft,
    Landing,
    Study,
}

impl ItemKindName {
    /// How the kind is named in messages ("landing case").
    pub fn noun(self) -> &'static str {
        match self {
            ItemKindName::Const => "constant",
            ItemKindName::Landing => "landing case",
            k => k.keyword(),
        }
    }

    /// The keyword that defines such an item.
    pub fn keyword(self) -> &'static str {
        match self {
            ItemKindName::Const => "const",
            ItemKindName::Network => "network",
            ItemKindName::Target => "target",
            ItemKindName::Tyre => "tyre",
            ItemKindName::Road => "road",
            ItemKindName::Airframe => "airframe",
            ItemKindName::Gear => "gear",
            ItemKindName::Aircraft => "aircraft",
            ItemKindName::Landing => "landing",
            ItemKindName::Study => "study",
        }
    }
}

impl ItemDef {
    /// The kind of item.
    pub fn kind(&self) -> ItemKindName {
        match self {
            ItemDef::Const(_) => ItemKindName::Const,
            ItemDef::Network(_) => ItemKindName::Network,
            ItemDef::Target(_) => ItemKindName::Target,
            ItemDef::Tyre(_) => ItemKindName::Tyre,
            ItemDef::Road(_) => ItemKindName::Road,
            ItemDef::Airframe(_) => ItemKindName::Airframe,
            ItemDef::Gear(_) => ItemKindName::Gear,
            ItemDef::Aircraft(_) => ItemKindName::Aircraft,
            ItemDef::Landing(_) => ItemKindName::Landing,
            ItemDef::Study(_) => ItemKindName::Study,
            ItemDef::Invalid(k) => *k,
        }
    }
}

/// Every checked module and item of one compilation.
#[derive(Debug, Clone, Default)]
pub struct Model {
    pub modules: Vec<Module>,
    pub items: Vec<Item>,
    /// The modules named on the command line (or the editor buffer), in order.
    pub roots: Vec<ModuleId>,
}

impl Model {
    /// The item with this id.
    #[track_caller]
    pub fn item(&self, id: ItemId) -> &Item {
        &self.items[id.0 as usize]
    }

    /// The module with this id.
    #[track_caller]
    pub fn module(&self, id: ModuleId) -> &Module {
        &self.modules[id.0 as usize]
    }

    /// Finds an item by name in a root module's scope (own items and imports).
    pub fn find(&self, name: &str) -> Option<ItemId> {
        self.roots.iter().find_map(|m| self.module(*m).lookup(name))
    }

    /// Items of root modules, in definition order.
    pub fn root_items(&self) -> impl Iterator<Item = (ItemId, &Item)> {
        self.items
            .iter()
            .enumerate()
            .map(|(i, it)| (ItemId(i as u32), it))
            .filter(|(_, it)| self.roots.contains(&it.module))
    }

    /// The network definition of an item, if it is one.
    pub fn network(&self, id: ItemId) -> Option<&NetworkDef> {
        match &self.item(id).def {
            ItemDef::Network(n) => Some(n),
            _ => None,
        }
    }

    /// The target definition of an item, if it is one.
    pub fn target(&self, id: ItemId) -> Option<&TargetDef> {
        match &self.item(id).def {
            ItemDef::Target(t) => Some(t),
            _ => None,
        }
    }
}
