//! Actuators: a constant-thrust thruster driven by pulse-width modulation, and an
//! attitude slew model that points its single thrust axis.

pub mod attitude;
pub mod attitude_dynamics;
pub mod pwm;
pub mod thruster;

pub use attitude::SlewModel;
pub use pwm::{on_time_s, PwmSettings};
pub use thruster::{Thruster, ThrusterSettings};
