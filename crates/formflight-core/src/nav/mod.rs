//! Navigation: what the flight software knows of the two spacecraft.

pub mod antenna_lock;
pub mod ekf;
pub mod gps;
pub mod gps_ekf_navigation;
pub mod navigator;
pub mod outages;

pub use gps_ekf_navigation::{ControlState, GpsEkfNavigation, NavSettings};
pub use navigator::{KnownBurn, NavDiagnostics, NavEstimate, Navigator, PerfectNavigation};
