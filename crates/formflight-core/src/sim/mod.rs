//! Simulations: the multi-rate scheduler, recorders and the formation simulation.

mod deputy_attitude;
mod deputy_thrust;
pub mod fiona_cycle;
pub mod formation_config;
pub mod formation_history;
pub mod formation_sim;
pub mod phases;
pub mod recorder;
pub mod supervision;
pub mod ticks;
mod truth_stepping;
