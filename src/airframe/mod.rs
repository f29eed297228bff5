//! Airframes for simulation: a rigid body plus mass-normalised flexible modes
//! sampled at named points (stations, gear attachments).
//!
//! The simulator only needs a [`ModalBasis`]; it comes either from the stick
//! model's modal analysis or from modes a user brings from another FE model
//! ([`crate::model::ModalAirframe`]).

pub mod modal;

pub use modal::{BasisMode, BasisPoint, ModalBasis};
