//! A strut network → its force as a function of stroke s (compression
//! positive), stroke velocity v and internal states x.
//!
//! Struts without a gas spring get a second stiff stop at full stroke
//! (bottoming, reported by the simulator); a gas spring's force grows
//! without bound there, so reaching the full stroke is an error.
//!
//! Linear networks go through [`crate::lower::state_space`]:
//! F = C x + d0 v + b∞ s̈ with ẋ = A x + B v; b∞ enters the mass matrix.
//! Nonlinear (parallel) networks go through [`crate::lower::force_law`]; an
//! inerter in them also enters the mass matrix. Both get a stiff one-sided
//! extension stop at s = 0 (top-out).
//!
//! A study's `static_stroke` adds a constant preload F_p to the force at
//! every stroke (like a gas spring's F0; see [`super::preload()`]), so the
//! extension stop carries it in flight.

use crate::algebra::{Rational, C64};
use crate::lower::{force_law, state_space, ForceTerm, Loads, LowerError};
use crate::model::{Bearings, Model, Net};
use crate::network;

/// Extension-stop stiffness (N/m): stiff enough that the static stop
/// deflection under a gas preload is a fraction of a millimetre.
pub const STOP_STIFFNESS_N_M: f64 = 1e8;

/// A strut ready for simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct Strut {
    /// Inertance between the terminals (kg), in the mass matrix.
    pub binf: f64,
    /// Linear damping (N·s/m).
    pub d0: f64,
    /// Internal dynamics ẋ = A x + B v, force C x (row-major A).
    pub a: Vec<f64>,
    pub b: Vec<f64>,
    pub c: Vec<f64>,
    /// Static and nonlinear terms (springs, orifices, gas springs).
    pub terms: Vec<ForceTerm>,
    /// Total stroke (m).
    pub stroke_m: f64,
    /// Extension-stop damping (N·s/m).
    pub stop_damping: f64,
    /// Static (DC) stiffness k_st (N/m): lim s→0 of s·Q(s) for a linear
    /// network, the sum of the springs of a force law (gas springs aside).
    pub static_stiffness_n_m: f64,
    /// Constant force at every stroke (N, compression positive): the preload
    /// of a study's `static_stroke`, 0 without.
    pub preload_n: f64,
}

/// Why a strut cannot be simulated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StrutError {
    #[error(
        "the strut joins nonlinear elements in series; only parallel combinations have a force law"
    )]
    NonlinearSeries,
    #[error("the strut's admittance could not be formed ({0})")]
    Admittance(String),
    #[error("the strut's admittance grows faster than an inerter's (deg N − deg D = {0})")]
    TooImproper(i64),
    #[error("the strut's state space has non-finite entries")]
    NotFinite,
    #[error("the strut's state space has a pole in the right half-plane, at {0}")]
    Unstable(crate::algebra::C64),
    #[error("the strut has a seal friction but no gas spring in parallel with it, whose force it is a fraction of")]
    SealWithoutGas,
}

/// The force of a strut at one instant, split for the equations of motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrutForce {
    /// Everything except the inerter term b∞ s̈ (N, compression positive).
    pub force_n: f64,
    /// Of which the extension (≤ 0) or bottoming (≥ 0) stop (N).
    pub stop_n: f64,
}

/// Why the strut force is undefined.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bottomed {
    pub stroke_m: f64,
}

impl Strut {
    /// Builds the simulation form of a gear's strut network.
    pub fn new(
        model: &Model,
        net: &Net,
        stroke_m: f64,
        unsprung_kg: f64,
    ) -> Result<Strut, StrutError> {
        let stop_damping = 2.0 * 0.5 * (STOP_STIFFNESS_N_M * unsprung_kg.max(1.0)).sqrt();
        if net.is_nonlinear(model) {
            let law = force_law(model, net, &[]).ok_or(StrutError::NonlinearSeries)?;
            if law.seal_without_gas() {
                return Err(StrutError::SealWithoutGas);
            }
            let mut s = Strut {
                binf: 0.0,
                d0: 0.0,
                a: Vec::new(),
                b: Vec::new(),
                c: Vec::new(),
                terms: Vec::new(),
                stroke_m,
                stop_damping,
                static_stiffness_n_m: 0.0,
                preload_n: 0.0,
            };
            for t in law.terms {
                match t {
                    ForceTerm::Inerter { b } => s.binf += b,
                    ForceTerm::Damper { c } => s.d0 += c,
                    ForceTerm::Spring { k } => {
                        s.static_stiffness_n_m += k;
                        s.terms.push(t);
                    }
                    other => s.terms.push(other),
                }
            }
            return Ok(s);
        }
        let q = network::admittance(model, net, &[])
            .map_err(|e| StrutError::Admittance(e.to_string()))?
            .cancel();
        let ss = state_space(&q).map_err(|e| match e {
            LowerError::TooImproper { difference } => StrutError::TooImproper(difference),
            LowerError::NotFinite => StrutError::NotFinite,
            LowerError::Unstable { pole } => StrutError::Unstable(pole),
        })?;
        Ok(Strut {
            binf: ss.binf,
            d0: ss.d0,
            a: ss.a.iter().flatten().copied().collect(),
            b: ss.b,
            c: ss.c,
            terms: Vec::new(),
            stroke_m,
            stop_damping,
            static_stiffness_n_m: dc_stiffness(&q),
            preload_n: 0.0,
        })
    }

    /// Whether the force law has a gas spring (whose F0 is its preload).
    pub fn has_gas_spring(&self) -> bool {
        self.terms
            .iter()
            .any(|t| matches!(t, ForceTerm::GasSpring { .. }))
    }

    /// Whether the force law has a seal friction (which needs the gas force).
    fn has_seal_friction(&self) -> bool {
        self.terms
            .iter()
            .any(|t| matches!(t, ForceTerm::SealFriction { .. }))
    }

    /// Whether the force law has a bearing friction (which needs the
    /// gear's `bearings` and the transverse force at the axle).
    pub fn has_bearing_friction(&self) -> bool {
        self.terms
            .iter()
            .any(|t| matches!(t, ForceTerm::BearingFriction { .. }))
    }

    /// The bearing frictions' force (N, compression positive) at stroke s
    /// and rate v under a transverse force `transverse_n` at the axle: 0
    /// without a bearing friction.
    pub fn bearing_force(&self, s: f64, v: f64, bearings: &Bearings, transverse_n: f64) -> f64 {
        let loads = Loads {
            gas_n: 0.0,
            bearing_normal_n: bearings.normal_load_n(s, transverse_n),
        };
        self.terms
            .iter()
            .filter(|t| matches!(t, ForceTerm::BearingFriction { .. }))
            .map(|t| t.force(s, v, 0.0, loads).unwrap_or(0.0))
            .sum()
    }

    /// Number of internal states.
    pub fn order(&self) -> usize {
        self.b.len()
    }

    /// The force without the inerter term, and ẋ into `dx`.
    pub fn force(&self, s: f64, v: f64, x: &[f64], dx: &mut [f64]) -> Result<StrutForce, Bottomed> {
        if !s.is_finite() || (self.has_gas_spring() && s >= self.stroke_m) {
            return Err(Bottomed { stroke_m: s });
        }
        let n = self.order();
        let mut f = self.preload_n + self.d0 * v;
        for i in 0..n {
            f += self.c[i] * x[i];
            let mut acc = self.b[i] * v;
            for (a, xj) in self.a[i * n..(i + 1) * n].iter().zip(x) {
                acc += a * xj;
            }
            dx[i] = acc;
        }
        // Terms in their order, as ever; the gas force only for a seal friction.
        let gas = if self.has_seal_friction() {
            self.terms
                .iter()
                .filter(|t| matches!(t, ForceTerm::GasSpring { .. }))
                .map(|t| t.force(s, v, 0.0, Loads::default()).unwrap_or(0.0))
                .sum()
        } else {
            0.0
        };
        for t in &self.terms {
            if let ForceTerm::GasSpring { stroke, .. } = *t {
                if 1.0 - s / stroke <= 1e-9 {
                    return Err(Bottomed { stroke_m: s });
                }
            }
            let loads = Loads {
                gas_n: gas,
                bearing_normal_n: 0.0,
            };
            f += match *t {
                // The inerter's force b∞ s̈ is in the mass matrix; a
                // bearing friction's needs the tyre forces
                // ([`Strut::bearing_force`]).
                ForceTerm::Inerter { .. } | ForceTerm::BearingFriction { .. } => 0.0,
                _ => t.force(s, v, 0.0, loads).unwrap_or(0.0),
            };
        }
        let stop = if s < 0.0 {
            (STOP_STIFFNESS_N_M * s + self.stop_damping * v).min(0.0)
        } else if s > self.stroke_m {
            (STOP_STIFFNESS_N_M * (s - self.stroke_m) + self.stop_damping * v).max(0.0)
        } else {
            0.0
        };
        Ok(StrutForce {
            force_n: f + stop,
            stop_n: stop,
        })
    }
}

/// The static stiffness lim s→0 of s·Q(s) (N/m): the residue of the
/// admittance at a pole at s = 0, or 0 when Q has none. A pole counts as at
/// zero when D(0) is exactly 0 (series and parallel composition keep it
/// exact) or when it lies within 1e-9 of the next pole's magnitude
/// (rounding in a netlist's elimination).
fn dc_stiffness(q: &Rational) -> f64 {
    let (n, d) = (q.num.coeffs(), q.den.coeffs());
    match q.den.valuation() {
        Some(1) => return n.first().copied().unwrap_or(0.0) / d[1],
        Some(0) => {}
        // No pole (a constant denominator) or a multiple pole at zero,
        // which no passive network has.
        _ => return 0.0,
    }
    let mut poles = q.poles();
    if poles.len() < 2 {
        return 0.0;
    }
    poles.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
    let (p0, p1) = (poles[0], poles[1]);
    if p0.norm() > 1e-9 * p1.norm() {
        return 0.0;
    }
    let dd = q.den.derivative().eval_c(p0);
    if dd.norm() == 0.0 {
        return 0.0;
    }
    let r: C64 = q.num.eval_c(p0) / dd;
    r.re
}

#[cfg(test)]
mod tests {
    use super::*;

    fn oleo() -> Strut {
        Strut {
            binf: 0.0,
            d0: 0.0,
            a: vec![],
            b: vec![],
            c: vec![],
            terms: vec![
                ForceTerm::GasSpring {
                    f0: 10805.0,
                    gamma: 1.4,
                    stroke: 0.5,
                },
                ForceTerm::Orifice { c0: 25294.0 },
            ],
            stroke_m: 0.5,
            stop_damping: 0.0,
            static_stiffness_n_m: 0.0,
            preload_n: 0.0,
        }
    }

    #[test]
    fn oleo_law_and_limits() {
        let s = oleo();
        let f = s.force(0.25, -1.0, &[], &mut []).expect("inside");
        let want = 10805.0 * 0.5f64.powf(-1.4) - 25294.0;
        assert!((f.force_n - want).abs() < 1e-9 * want.abs());
        assert!(s.force(0.5, 0.0, &[], &mut []).is_err());
        // Top-out: the stop pulls back beyond full extension.
        let f = s.force(-1e-3, 0.0, &[], &mut []).expect("stop");
        assert!((f.stop_n + 1e5).abs() < 1e-6);
    }

    #[test]
    fn the_preload_acts_at_every_stroke_and_the_stop_carries_it() {
        let mut s = oleo();
        s.terms = vec![ForceTerm::Spring { k: 6e5 }];
        s.preload_n = 1e5;
        for x in [0.0, 0.1, 0.45] {
            let f = s.force(x, 0.0, &[], &mut []).expect("inside");
            assert!((f.force_n - (1e5 + 6e5 * x)).abs() < 1e-9 * f.force_n);
        }
        // Hanging on the top-out stop in flight (the spring aside): the stop
        // reacts F_p + W_u.
        s.terms.clear();
        let f = s
            .force(-(1e5 + 8e3) / STOP_STIFFNESS_N_M, 0.0, &[], &mut [])
            .expect("stop");
        assert!((f.stop_n + 1e5 + 8e3).abs() < 1e-6 && (f.force_n + 8e3).abs() < 1e-6);
    }

    #[test]
    fn dc_stiffness_is_the_residue_at_zero() {
        use crate::algebra::Poly;
        // ka/s + c = (c s + ka)/s: ka, D(0) exactly 0.
        let q = Rational::new(Poly::new(vec![6e5, 1e4]), Poly::new(vec![0.0, 1.0]));
        assert_eq!(dc_stiffness(&q), 6e5);
        // A pole at zero perturbed by rounding (a netlist's elimination):
        // (k (s + 15) + ...)/(s (s + 15)) with D(0) = 1e-12 instead of 0.
        let k = 6e5;
        let q = Rational::new(
            Poly::new(vec![15.0 * k, k + 3e4]),
            Poly::new(vec![1e-12, 15.0, 1.0]),
        );
        assert!(
            (dc_stiffness(&q) - k).abs() < 1e-6 * k,
            "{}",
            dc_stiffness(&q)
        );
        // A spring in series with a damper: no pole at zero.
        let q = Rational::new(Poly::new(vec![1e10]), Poly::new(vec![1e6, 1e4]));
        assert_eq!(dc_stiffness(&q), 0.0);
    }
}
