//! Decentralized cluster navigation (Kimmich 2009): potential-field guidance with
//! Clohessy-Wiltshire two-impulse targeting, for any number of satellites in 2D or 3D,
//! and a fuel-aware mode that plans a two-impulse rendezvous to each chaser's slot.

pub mod cluster_config;
mod cluster_config_satellites;
pub mod cluster_guidance;
pub mod cluster_sensors;
pub mod cluster_sim;
pub mod cluster_starts;
mod cluster_truth;
pub mod collision_check;
pub mod collision_monte_carlo;
pub mod failure_monitor;
pub mod formation_config;
pub mod formation_keeping;
pub mod fuel_aware;
mod fuel_aware_clearance;
mod fuel_aware_fit;
pub mod natural_formation;
pub mod onboard_model;
pub mod potential_field;
#[cfg(test)]
pub(crate) mod test_support;
pub mod two_body;

pub use cluster_config::{ClusterConfig, ContinuationAnchor, GuidanceMode, TargetVelocity};
pub use cluster_sim::{run_cluster, ClusterResults, ClusterSim, Failure};
pub use cluster_starts::{circular_state, random_starts};
pub use potential_field::{FieldConstants, NetField};
