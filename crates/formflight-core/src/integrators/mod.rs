//! Numerical integrators for first-order systems x' = f(t, x) of fixed dimension N.

pub mod dop853_tableau;
pub mod dormand_prince;
pub mod rk4;

pub use dormand_prince::{dop853_integrate, Dop853Stats};
pub use rk4::{rk4_advance, rk4_step, Rhs};
