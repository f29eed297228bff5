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

use crate::lower::{force_law, state_space, ForceTerm, LowerError};
use crate::model::{Model, Net};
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
            let mut s = Strut {
                binf: 0.0,
                d0: 0.0,
                a: Vec::new(),
                b: Vec::new(),
                c: Vec::new(),
                terms: Vec::new(),
                stroke_m,
                stop_damping,
            };
            for t in law.terms {
                match t {
                    ForceTerm::Inerter { b } => s.binf += b,
                    ForceTerm::Damper { c } => s.d0 += c,
                    other => s.terms.push(other),
                }
            }
            return Ok(s);
        }
        let q = network::admittance(model, net, &[])
            .map_err(|e| StrutError::Admittance(format!("{e:?}")))?
            .cancel();
        let ss = state_space(&q).map_err(|e| match e {
            LowerError::TooImproper { difference } => StrutError::TooImproper(difference),
            LowerError::NotFinite => StrutError::NotFinite,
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
        })
    }

    /// Number of internal states.
    pub fn order(&self) -> usize {
        self.b.len()
    }

    /// The force without the inerter term, and ẋ into `dx`.
    pub fn force(&self, s: f64, v: f64, x: &[f64], dx: &mut [f64]) -> Result<StrutForce, Bottomed> {
        let gas = self
            .terms
            .iter()
            .any(|t| matches!(t, ForceTerm::GasSpring { .. }));
        if !s.is_finite() || (gas && s >= self.stroke_m) {
            return Err(Bottomed { stroke_m: s });
        }
        let n = self.order();
        let mut f = self.d0 * v;
        for i in 0..n {
            f += self.c[i] * x[i];
            let mut acc = self.b[i] * v;
            for (a, xj) in self.a[i * n..(i + 1) * n].iter().zip(x) {
                acc += a * xj;
            }
            dx[i] = acc;
        }
        for t in &self.terms {
            f += match *t {
                ForceTerm::Spring { k } => k * s,
                ForceTerm::Damper { c } => c * v,
                ForceTerm::Inerter { .. } => 0.0,
                ForceTerm::Orifice { c0 } => c0 * v.abs() * v,
                ForceTerm::GasSpring { f0, gamma, stroke } => {
                    let r = 1.0 - s / stroke;
                    if r <= 1e-9 {
                        return Err(Bottomed { stroke_m: s });
                    }
                    f0 * r.powf(-gamma)
                }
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
}
