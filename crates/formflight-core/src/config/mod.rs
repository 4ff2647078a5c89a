//! Typed configurations, one per simulation kind, whose field names are the scenario
//! file's keys: deserialized from the dict the scenario model produces, checked by
//! `validate()` (the one home of the rules across keys) and turned into the simulation by
//! `build()`.

pub mod attitude_dynamics_config;
pub mod chief;
pub mod formation;
pub mod mission;
pub mod spacecraft;
pub mod thruster_nozzles_config;
pub mod truth;

pub use formation::{RunInputs, StationKeepingConfig};
pub use mission::MissionConfig;
pub use spacecraft::SpacecraftConfig;
