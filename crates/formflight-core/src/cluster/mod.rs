//! Decentralized cluster navigation (Kimmich 2009): potential-field guidance with
//! Clohessy-Wiltshire two-impulse targeting, for any number of satellites in 2D or 3D.

pub mod cluster_config;
pub mod cluster_guidance;
pub mod cluster_sensors;
pub mod cluster_sim;
pub mod potential_field;

pub use cluster_config::{
    circular_state, random_starts, ClusterConfig, ContinuationAnchor, FailureConfig, TargetVelocity,
};
pub use cluster_sim::{run_cluster, ClusterResults};
pub use potential_field::{FieldConstants, NetField};
