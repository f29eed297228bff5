//! Nonlinear networks → their force law: a parallel combination of elements,
//! each contributing a force of the stroke x and stroke velocity v.

use crate::model::*;

/// One contribution to the strut force.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ForceTerm {
    /// F = k x.
    Spring { k: f64 },
    /// F = c v.
    Damper { c: f64 },
    /// F = b a (an inerter: enters the mass matrix).
    Inerter { b: f64 },
    /// F = C0 |v| v (Eq. 2.5).
    Orifice { c0: f64 },
    /// F = F0 (1 − x/stroke)^−γ (Eq. 2.8).
    GasSpring { f0: f64, gamma: f64, stroke: f64 },
}

/// A strut force law: the sum of its terms.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ForceLaw {
    pub terms: Vec<ForceTerm>,
}

impl ForceLaw {
    /// The force (N) at stroke x (m, compression positive), velocity v and
    /// acceleration a; `None` beyond a gas spring's full stroke.
    pub fn force(&self, x: f64, v: f64, a: f64) -> Option<f64> {
        let mut f = 0.0;
        for t in &self.terms {
            f += match t {
                ForceTerm::Spring { k } => k * x,
                ForceTerm::Damper { c } => c * v,
                ForceTerm::Inerter { b } => b * a,
                ForceTerm::Orifice { c0 } => c0 * v.abs() * v,
                ForceTerm::GasSpring { f0, gamma, stroke } => {
                    let r = 1.0 - x / stroke;
                    if r <= 0.0 {
                        return None;
                    }
                    f0 * r.powf(-gamma)
                }
            };
        }
        Some(f)
    }
}

struct Values<'a>(&'a [f64]);
impl Env for Values<'_> {
    fn param(&self, i: usize) -> Option<f64> {
        self.0.get(i).copied()
    }
}

/// The force law of a network made of elements in parallel (instances are
/// expanded); `None` when series connections make it a dynamic network.
pub fn force_law(model: &Model, net: &Net, values: &[f64]) -> Option<ForceLaw> {
    let env = Values(values);
    let v = |e: &Expr| e.eval(&env).filter(|x| x.is_finite());
    let mut terms = Vec::new();
    match &net.kind {
        NetKind::Spring(k) => terms.push(ForceTerm::Spring { k: v(k)? }),
        NetKind::Damper(c) => terms.push(ForceTerm::Damper { c: v(c)? }),
        NetKind::Inerter(b) => terms.push(ForceTerm::Inerter { b: v(b)? }),
        NetKind::Orifice(c0) => terms.push(ForceTerm::Orifice { c0: v(c0)? }),
        NetKind::GasSpring { f0, gamma, stroke } => terms.push(ForceTerm::GasSpring {
            f0: v(f0)?,
            gamma: v(gamma)?,
            stroke: v(stroke)?,
        }),
        NetKind::Parallel(parts) => {
            for p in parts {
                terms.extend(force_law(model, p, values)?.terms);
            }
        }
        NetKind::Instance { network, args } => {
            let vals: Vec<f64> = args.iter().map(v).collect::<Option<_>>()?;
            let def = model.network(*network)?;
            return force_law(model, &def.body, &vals);
        }
        NetKind::Series(_) | NetKind::Lever { .. } | NetKind::Netlist(_) => return None,
    }
    Some(ForceLaw { terms })
}
