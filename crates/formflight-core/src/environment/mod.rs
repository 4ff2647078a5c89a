//! The environment the truth force model needs at one instant: Earth orientation and the
//! positions of the Sun and Moon, all in GCRF (metres). Provided by an `EnvironmentProvider`
//! built from the scenario epoch, and consumed by the force models.

use nalgebra::{Matrix3, Vector3};

/// Earth orientation and third-body positions at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Environment {
    /// Rotation from GCRF to ITRF (body-fixed): `r_itrf = itrf_from_gcrf * r_gcrf`.
    pub itrf_from_gcrf: Matrix3<f64>,
    /// Earth's angular velocity in ITRF [rad/s] (for the co-rotating atmosphere).
    pub earth_rate_itrf_rad_s: Vector3<f64>,
    /// Sun position relative to the Earth's centre, GCRF [m].
    pub sun_pos_gcrf_m: Vector3<f64>,
    /// Moon position relative to the Earth's centre, GCRF [m].
    pub moon_pos_gcrf_m: Vector3<f64>,
}

/// Gives the environment at a time measured in seconds since the simulation epoch.
pub trait EnvironmentProvider: Send + Sync {
    /// `t_s`: seconds (TT/TAI-uniform) since the simulation epoch.
    fn at(&self, t_s: f64) -> Environment;
}
