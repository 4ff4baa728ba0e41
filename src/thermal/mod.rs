//! Thermal (finite-temperature) pieces of the model (paper §6, corrected). Started; the entropy,
//! electrostatics and the coexistence construction come with the thermal-model work.
//!
//! * [`tails`]: the fluctuating straight tails (Moroz–Nelson), one consistent free energy.
pub mod tails;

pub use tails::MorozNelson;
