//! Polynomials and rational functions with real coefficients, in floating
//! point ([`Poly`], [`Rational`]) and in exact rational arithmetic
//! ([`exact::QPoly`]) for decisions that must not depend on rounding
//! (positive-realness). No spans here: this stage knows nothing of sources.

mod dd;
pub mod exact;
mod integer;
mod near_pairs;
mod poly;
mod rational;
mod roots;

pub use near_pairs::{cancel_near_pairs, pair_distance, Shown, DISPLAY_CANCEL_TOL};
pub use poly::Poly;
pub use rational::{PartialFractions, Rational};
pub use roots::{backward_error, cluster_roots, into_closed_lhp, roots, roots_bounded, Root};

/// Complex numbers (faer's `c64` is the same type).
pub type C64 = num_complex::Complex<f64>;
