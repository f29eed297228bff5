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
use std::marker::PhantomData;

use crate::source::{FileId, Span};

/// Index of an item in [`Model::items`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ItemId(pub u32);

/// A reference to an item of one kind, as naga's `Handle<T>`: an
/// `Id<GearDef>` ([`GearId`]) names an item whose definition is a
/// [`GearDef`]. The checker makes one only for an item that checked
/// ([`Model::id`]), so [`Model::get`] needs no kind test and later stages
/// have no "`x` is not a gear" error of their own.
pub struct Id<D> {
    item: ItemId,
    kind: PhantomData<fn() -> D>,
}

impl<D> Id<D> {
    /// An id for an item that will be a `D` once checked: the checker's
    /// forward references between networks. `check` restores the invariant
    /// of [`Id`] before it returns the model: an item that refers to an item
    /// whose definition had errors is itself marked invalid.
    pub(crate) fn unchecked(item: ItemId) -> Id<D> {
        Id {
            item,
            kind: PhantomData,
        }
    }

    /// The untyped index (for the name, span and doc of [`Model::item`]).
    pub fn item(self) -> ItemId {
        self.item
    }
}

impl<D> From<Id<D>> for ItemId {
    fn from(id: Id<D>) -> ItemId {
        id.item
    }
}

// By hand: a derive would require `D` itself to be `Copy`, `Eq`, ….
impl<D> Clone for Id<D> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<D> Copy for Id<D> {}
impl<D> PartialEq for Id<D> {
    fn eq(&self, other: &Self) -> bool {
        self.item == other.item
    }
}
impl<D> Eq for Id<D> {}
impl<D> PartialOrd for Id<D> {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
impl<D> Ord for Id<D> {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.item.cmp(&other.item)
    }
}
impl<D> std::hash::Hash for Id<D> {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        self.item.hash(state);
    }
}
impl<D: Def> std::fmt::Debug for Id<D> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}({})", D::KIND.keyword(), self.item.0)
    }
}

pub type NetworkId = Id<NetworkDef>;
pub type TargetId = Id<TargetDef>;
pub type TyreId = Id<TyreDef>;
pub type RoadId = Id<RoadDef>;
pub type AirframeId = Id<AirframeDef>;
pub type GearId = Id<GearDef>;
pub type AircraftId = Id<AircraftDef>;
pub type LandingId = Id<LandingDef>;
pub type DropTestId = Id<DropTestDef>;
pub type StudyId = Id<StudyDef>;

/// A definition an [`Id`] can name: its kind and how to find it in an [`ItemDef`].
pub trait Def: Sized {
    const KIND: ItemKindName;
    fn of(def: &ItemDef) -> Option<&Self>;
}

macro_rules! def_kind {
    ($($ty:ident => $variant:ident),* $(,)?) => {$(
        impl Def for $ty {
            const KIND: ItemKindName = ItemKindName::$variant;
            fn of(def: &ItemDef) -> Option<&Self> {
                match def {
                    ItemDef::$variant(d) => Some(d),
                    _ => None,
                }
            }
        }
    )*};
}

def_kind!(
    NetworkDef => Network,
    TargetDef => Target,
    TyreDef => Tyre,
    RoadDef => Road,
    AirframeDef => Airframe,
    GearDef => Gear,
    AircraftDef => Aircraft,
    LandingDef => Landing,
    DropTestDef => DropTest,
    StudyDef => Study,
);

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
    DropTest(DropTestDef),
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
    DropTest,
    Study,
}

impl ItemKindName {
    /// How the kind is named in messages ("landing case").
    pub fn noun(self) -> &'static str {
        match self {
            ItemKindName::Const => "constant",
            ItemKindName::Landing => "landing case",
            ItemKindName::DropTest => "drop test",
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
            ItemKindName::DropTest => "drop_test",
            ItemKindName::Study => "study",
        }
    }
}

impl ItemDef {
    /// Every item this definition refers to (networks it instances, a
    /// gear's tyres, an aircraft's airframe and gears, a study's aircraft,
    /// case and overridden gears), with repeats.
    pub fn references(&self) -> Vec<ItemId> {
        let nets = |n: &Net| n.instances().into_iter().map(|(id, _)| id.item());
        match self {
            ItemDef::Network(n) => nets(&n.body).collect(),
            ItemDef::Gear(g) => g
                .tyres
                .iter()
                .map(|t| t.tyre.item())
                .chain(nets(&g.strut))
                .collect(),
            ItemDef::Aircraft(a) => std::iter::once(a.airframe.item())
                .chain(a.gears.iter().map(|g| g.item()))
                .chain(a.road.map(|r| r.item()))
                .collect(),
            ItemDef::DropTest(d) => vec![d.gear.item()],
            ItemDef::Study(s) => {
                let mut out = match &s.subject {
                    Subject::Landing {
                        aircraft, cases, ..
                    } => std::iter::once(aircraft.aircraft.item())
                        .chain(cases.iter().map(|c| c.item()))
                        .collect(),
                    Subject::Drop(r) => vec![r.rig.item()],
                };
                for o in s.overrides() {
                    out.push(o.gear.item());
                    out.extend(nets(&o.strut));
                }
                out
            }
            ItemDef::Const(_)
            | ItemDef::Target(_)
            | ItemDef::Tyre(_)
            | ItemDef::Road(_)
            | ItemDef::Airframe(_)
            | ItemDef::Landing(_)
            | ItemDef::Invalid(_) => Vec::new(),
        }
    }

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
            ItemDef::DropTest(_) => ItemKindName::DropTest,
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
    pub fn item(&self, id: impl Into<ItemId>) -> &Item {
        &self.items[id.into().0 as usize]
    }

    /// The typed id of `id` if its item checked as a `D`; `None` for another
    /// kind or an item whose definition had errors.
    pub fn id<D: Def>(&self, id: ItemId) -> Option<Id<D>> {
        D::of(&self.item(id).def).map(|_| Id::unchecked(id))
    }

    /// The definition a typed id names.
    ///
    /// # Panics
    ///
    /// Only if `id` comes from another model: [`Model::id`] makes a typed id
    /// only for an item of its kind, and a checked item keeps its definition.
    #[track_caller]
    pub fn get<D: Def>(&self, id: Id<D>) -> &D {
        D::of(&self.item(id.item).def).expect("a typed id names an item of its kind")
    }

    /// The name of the item a typed id names.
    pub fn name<D>(&self, id: Id<D>) -> &str {
        &self.item(id.item).name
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

    /// Finds a checked item of kind `D` by name, as [`Model::find`] does.
    pub fn find_def<D: Def>(&self, name: &str) -> Option<Id<D>> {
        self.find(name).and_then(|id| self.id(id))
    }

    /// Items of root modules, in definition order.
    pub fn root_items(&self) -> impl Iterator<Item = (ItemId, &Item)> {
        self.items
            .iter()
            .enumerate()
            .map(|(i, it)| (ItemId(i as u32), it))
            .filter(|(_, it)| self.roots.contains(&it.module))
    }

    /// The checked items of kind `D` in root modules, in definition order.
    pub fn root_defs<'a, D: Def + 'a>(&'a self) -> impl Iterator<Item = (Id<D>, &'a Item, &'a D)> {
        self.root_items()
            .filter_map(|(id, it)| D::of(&it.def).map(|d| (Id::unchecked(id), it, d)))
    }

    /// The network definition of an item, if it is one.
    pub fn network(&self, id: impl Into<ItemId>) -> Option<&NetworkDef> {
        match &self.item(id).def {
            ItemDef::Network(n) => Some(n),
            _ => None,
        }
    }

    /// The target definition of an item, if it is one.
    pub fn target(&self, id: impl Into<ItemId>) -> Option<&TargetDef> {
        match &self.item(id).def {
            ItemDef::Target(t) => Some(t),
            _ => None,
        }
    }
}
