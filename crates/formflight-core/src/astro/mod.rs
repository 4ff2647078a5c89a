//! Astrodynamics basics: constants, Keplerian elements, anomalies.

pub mod constants;
pub mod kepler;
