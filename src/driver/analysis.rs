//! A network or target named on the command line with its `--set` values →
//! its id, parameters and their SI values, then its rational admittance;
//! the network algebra's facts ([`NetError`]) become diagnostics located
//! at the element or at the item (E0755–E0757).

use super::errors::Failure;
use super::lookup::{find_item, Want};
use super::sets::{bind_sets_at, Slot};
use crate::algebra::Rational;
use crate::diag::Diagnostic;
use crate::model::{ItemId, Model, NetworkId, ParamDef, TargetId};
use crate::network::{self, NetError};
use crate::source::SourceMap;

/// What `--set` values can bind: a network or a target.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bindable {
    Network(NetworkId),
    Target(TargetId),
}

impl Bindable {
    /// The untyped item, for its name and spans.
    pub fn item(self) -> ItemId {
        match self {
            Bindable::Network(n) => n.item(),
            Bindable::Target(t) => t.item(),
        }
    }

    /// The network, if it is one.
    pub fn network(self) -> Option<NetworkId> {
        match self {
            Bindable::Network(n) => Some(n),
            Bindable::Target(_) => None,
        }
    }
}

/// A network or target with values for its parameters.
#[derive(Debug, Clone)]
pub struct Bound<'m> {
    pub id: ItemId,
    pub what: Bindable,
    pub name: String,
    pub params: &'m [ParamDef],
    /// `--set` values (or `None`: the default, if any).
    pub values: Vec<Option<f64>>,
}

/// Finds `name` (a network, or a target when `want` allows) and binds `sets`.
pub fn bind_item<'m>(
    model: &'m Model,
    sources: &mut SourceMap,
    name: &str,
    want: Want,
    sets: &[String],
) -> Result<Bound<'m>, Failure> {
    let id = find_item(model, name, want)?;
    let what = match (model.id(id), model.id(id)) {
        (Some(n), _) => Bindable::Network(n),
        (None, Some(t)) => Bindable::Target(t),
        (None, None) => return Err(super::lookup::not_bindable(model, id, name)),
    };
    let params: &[ParamDef] = match what {
        Bindable::Network(n) => &model.get(n).params,
        Bindable::Target(t) => &model.get(t).params,
    };
    let at = bind_sets_at(sources, &Slot::params(params), sets, "parameter")?;
    // A `--set` value reaches the elements as any other value does: it must
    // keep them passive and finite (E0203/E0202 at the `--set`).
    if let Bindable::Network(n) = what {
        let refused = crate::elaborate::check_bound_network(model, n, &at);
        if let Some(d) = refused.into_iter().find(Diagnostic::is_error) {
            return Err(Failure::input(d));
        }
    }
    let values = at.into_iter().map(|v| v.map(|(x, _)| x)).collect();
    Ok(Bound {
        id,
        what,
        name: name.to_string(),
        params,
        values,
    })
}

impl Bound<'_> {
    /// The SI values of every parameter (`--set`, else the default), or E0755.
    pub fn all_values(&self, model: &Model) -> Result<Vec<f64>, Failure> {
        network::bind(self.params, &self.values).map_err(|e| net_failure(model, self, &e))
    }

    /// The rational admittance Q(s) = F/V of the network or target.
    pub fn admittance(&self, model: &Model) -> Result<Rational, Failure> {
        let q = match self.what {
            Bindable::Network(n) => network::network_admittance(model, n, &self.values),
            Bindable::Target(t) => network::target_rational(model.get(t), &self.values),
        };
        q.map_err(|e| net_failure(model, self, &e))
    }
}

/// A network-algebra fact about `b` as a located failure.
pub fn net_failure(model: &Model, b: &Bound<'_>, e: &NetError) -> Failure {
    let item = model.item(b.id);
    let name = &b.name;
    match e {
        NetError::Unbound { .. } => {
            let missing: Vec<&str> = b
                .params
                .iter()
                .zip(&b.values)
                .filter(|(p, v)| v.is_none() && p.default.is_none())
                .map(|(p, _)| p.name.as_str())
                .collect();
            let sets: Vec<String> = missing.iter().map(|p| format!("{p}=VALUE")).collect();
            let mut d = Diagnostic::error(
                "E0755",
                format!("a parameter of `{name}` has no value"),
                item.name_span,
                format!("`{name}` is defined here"),
            );
            if !missing.is_empty() {
                d = d
                    .with_note(format!("without a value: {}", missing.join(", ")))
                    .with_hint(format!("give it with --set {}", sets.join(",")));
            }
            Failure::input(d)
        }
        NetError::Nonlinear { span } => Failure::input(
            Diagnostic::error(
                "E0756",
                format!("`{name}` has no admittance"),
                *span,
                "a nonlinear element (orifice or gas spring)",
            )
            .with_secondary(item.name_span, format!("`{name}` is defined here"))
            .with_note("its force law is nonlinear, so it has no rational admittance"),
        ),
        NetError::NotFinite { span } => Failure::input(
            Diagnostic::error(
                "E0757",
                format!("`{name}` has a non-finite element value"),
                *span,
                "this value is not finite at these parameter values",
            )
            .with_secondary(item.name_span, format!("`{name}` is defined here")),
        ),
        NetError::Singular { span } => Failure::numeric(
            Diagnostic::error(
                "E0757",
                format!("the admittance of `{name}` could not be formed"),
                *span,
                "the terminals are not connected, or the node equations are singular",
            )
            .with_secondary(item.name_span, format!("`{name}` is defined here")),
        ),
        NetError::DegreeTooHigh { degree, limit } => Failure::input(
            Diagnostic::error(
                "E0793",
                format!("the admittance of `{name}` has too high a degree"),
                item.name_span,
                format!("`{name}` is defined here"),
            )
            .with_note(format!(
                "its admittance reaches degree {degree} in s; the limit is {limit}"
            ))
            .with_hint("a real strut has one state per spring or inerter; look for named networks nested inside one another many times"),
        ),
        NetError::TooLarge { elements, limit } => Failure::input(
            Diagnostic::error(
                "E0791",
                format!("`{name}` is too large to expand"),
                item.name_span,
                format!("`{name}` is defined here"),
            )
            .with_note(format!(
                "expanding every use of its named networks gives {elements} elements; the limit is {limit}"
            ))
            .with_hint("a network that reuses a named network many times is analysed without expanding it by `lgnc admittance` and `lgnc lower`"),
        ),
    }
}
