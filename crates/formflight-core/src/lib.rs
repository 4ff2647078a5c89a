//! formflight-core: the per-time-step machinery of formflight.
//!
//! Everything here is pure Rust in SI units (m, m/s, s, kg, N, rad). Frames follow
//! `docs/frames.md`: `eci` is Earth-centred inertial; `hill` is centred on the chief with
//! x radial outward, z along the chief's orbital angular momentum and y = z × x.

pub mod actuators;
pub mod astro;
pub mod cluster;
pub mod config;
pub mod control;
pub mod dynamics;
pub mod environment;
pub mod error;
pub mod frames;
pub mod gnss;
pub mod guidance;
pub mod integrators;
pub mod limits;
pub mod nav;
pub mod propagation;
pub mod propagation_lanes;
/// The real-world environment provider and what it is built from; its files sit beside the
/// `environment` contract, in `environment/real_world/`.
#[path = "environment/real_world/mod.rs"]
pub mod real_world;
pub mod relative;
pub mod rng;
pub mod sim;
pub mod stop_rule;

pub use error::{FfError, FfResult};

/// Cartesian state `[x, y, z, vx, vy, vz]` [m, m/s].
pub type State6 = nalgebra::SVector<f64, 6>;
pub type Vec3 = nalgebra::Vector3<f64>;
pub type Mat3 = nalgebra::Matrix3<f64>;
