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
    /// F = Cr |v| v in extension (v < 0), 0 in compression.
    RecoilOrifice { cr: f64 },
    /// F = Ff tanh(v / v_ε) ([`FRICTION_SMOOTHING_M_S`]).
    Friction { ff: f64 },
    /// F = μ F_gas tanh(v / v_ε), F_gas the force of the law's gas springs.
    SealFriction { mu: f64 },
    /// F = μ (N_upper + N_lower) tanh(v / v_ε), the bearings' normal loads
    /// from the transverse force at the axle ([`crate::model::Bearings::normal_load_n`]).
    BearingFriction { mu: f64 },
}

/// What a term's force depends on besides the stroke's motion.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Loads {
    /// The force of the law's gas springs (N), for a seal friction.
    pub gas_n: f64,
    /// N_upper + N_lower of the strut's bearings (N), for a bearing friction.
    pub bearing_normal_n: f64,
}

/// v_ε (m/s): the stroke speed over which a friction's sign is smoothed,
/// tanh(v/v_ε), so that the stiff integrator sees a steep but smooth law
/// (1 % of a typical 1 m/s closing speed; Currey 1988, ch. 5, puts friction
/// as a constant plus a fraction of the gas force, of the motion's sign).
pub const FRICTION_SMOOTHING_M_S: f64 = 0.01;

impl ForceTerm {
    /// This term's force at stroke x, velocity v and acceleration a, with
    /// `loads` there; `None` beyond a gas spring's full stroke.
    pub fn force(&self, x: f64, v: f64, a: f64, loads: Loads) -> Option<f64> {
        let sign = |v: f64| (v / FRICTION_SMOOTHING_M_S).tanh();
        Some(match *self {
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
            ForceTerm::RecoilOrifice { cr } => cr * v.min(0.0) * v.abs(),
            ForceTerm::Friction { ff } => ff * sign(v),
            ForceTerm::SealFriction { mu } => mu * loads.gas_n * sign(v),
            ForceTerm::BearingFriction { mu } => mu * loads.bearing_normal_n * sign(v),
        })
    }
}

/// A strut force law: the sum of its terms.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ForceLaw {
    pub terms: Vec<ForceTerm>,
}

impl ForceLaw {
    /// The force (N) at stroke x (m, compression positive), velocity v and
    /// acceleration a, with no transverse load on the bearings; `None`
    /// beyond a gas spring's full stroke.
    pub fn force(&self, x: f64, v: f64, a: f64) -> Option<f64> {
        self.force_with(x, v, a, 0.0)
    }

    /// The same with the bearings' normal loads N_upper + N_lower (N).
    pub fn force_with(&self, x: f64, v: f64, a: f64, bearing_normal_n: f64) -> Option<f64> {
        let loads = Loads {
            gas_n: self.gas_force(x)?,
            bearing_normal_n,
        };
        let mut f = 0.0;
        for t in &self.terms {
            f += t.force(x, v, a, loads)?;
        }
        Some(f)
    }

    /// The force of the law's gas springs at stroke x (N); `None` beyond
    /// one's full stroke.
    pub fn gas_force(&self, x: f64) -> Option<f64> {
        let mut gas = 0.0;
        for t in &self.terms {
            if let ForceTerm::GasSpring { .. } = t {
                gas += t.force(x, 0.0, 0.0, Loads::default())?;
            }
        }
        Some(gas)
    }

    /// Whether a seal friction has a gas spring to act with.
    pub fn seal_without_gas(&self) -> bool {
        let has = |f: fn(&ForceTerm) -> bool| self.terms.iter().any(f);
        has(|t| matches!(t, ForceTerm::SealFriction { .. }))
            && !has(|t| matches!(t, ForceTerm::GasSpring { .. }))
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
        NetKind::Loss(l, x) => terms.push(match l {
            Loss::RecoilOrifice => ForceTerm::RecoilOrifice { cr: v(x)? },
            Loss::Friction => ForceTerm::Friction { ff: v(x)? },
            Loss::SealFriction => ForceTerm::SealFriction { mu: v(x)? },
            Loss::BearingFriction => ForceTerm::BearingFriction { mu: v(x)? },
        }),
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
