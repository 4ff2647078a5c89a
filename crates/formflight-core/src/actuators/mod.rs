//! Actuators: a constant-thrust thruster driven by pulse-width modulation (one nozzle or
//! a cruciform of four), and the attitude (a kinematic slew or a rigid body with wheels)
//! that points its thrust axis.

pub mod attitude;
pub mod attitude_dynamics;
pub mod pwm;
pub mod thruster;
pub mod thruster_set;

pub use attitude::SlewModel;
pub use pwm::{on_time_s, PwmSettings};
pub use thruster::{Thruster, ThrusterSettings};
