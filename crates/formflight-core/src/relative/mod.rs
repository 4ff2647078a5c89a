//! Linearized relative motion: models, reference trajectories and targeting.
//!
//! All states are deputy minus chief in the chief's Hill frame (x radial outward, z along
//! the orbital angular momentum, y = z × x) with the velocity seen in the rotating frame,
//! `[x, y, z, vx, vy, vz]` [m, m/s]; see docs/models/ for the equations of each model.

pub mod clohessy_wiltshire;
pub mod orbital_rate;
pub mod reconfiguration;
pub mod references;
pub mod two_impulse;
pub mod yamanaka_ankersen;

/// A 6x6 matrix acting on a relative state (STM, system matrix) [SI, mixed units].
pub type Mat6 = nalgebra::Matrix6<f64>;
/// A 6x3 input matrix mapping a Hill-frame acceleration or impulse to the state.
pub type Mat63 = nalgebra::SMatrix<f64, 6, 3>;
