//! A simple world for validation runs and benchmarks: the Earth turning uniformly about the
//! GCRF z axis, the Sun and Moon fixed in GCRF. Not the real sky (that is the epoch-driven
//! provider of `environment`); it lets another tool be given exactly the same environment.

use crate::environment::{Environment, EnvironmentProvider};
use crate::{Mat3, Vec3};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformRotationEnvironment {
    /// Earth rotation angle at t = 0 [rad] and rate [rad/s] about GCRF z.
    pub angle0_rad: f64,
    pub rate_rad_s: f64,
    pub sun_pos_gcrf_m: Vec3,
    pub moon_pos_gcrf_m: Vec3,
}

impl UniformRotationEnvironment {
    /// The world of the stored Orekit runs (`validation/orekit/make_truth_day_reference.py`):
    /// the Earth at `angle0_rad` turning at the IERS mean rate, the Sun at
    /// (1.2e11, -0.8e11, 0.35e11) m and the Moon at (-2.9e8, 2.4e8, -0.9e8) m.
    pub fn validation_world(angle0_rad: f64) -> Self {
        UniformRotationEnvironment {
            angle0_rad,
            rate_rad_s: crate::astro::constants::EARTH_ROTATION_RATE_RAD_S,
            sun_pos_gcrf_m: Vec3::new(1.2e11, -0.8e11, 0.35e11),
            moon_pos_gcrf_m: Vec3::new(-2.9e8, 2.4e8, -0.9e8),
        }
    }
}

impl EnvironmentProvider for UniformRotationEnvironment {
    fn at(&self, t_s: f64) -> Environment {
        let th = self.angle0_rad + self.rate_rad_s * t_s;
        let (s, c) = th.sin_cos();
        // ITRF from GCRF: a rotation of the axes by +theta about z.
        let itrf_from_gcrf = Mat3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0);
        Environment {
            itrf_from_gcrf,
            earth_rate_itrf_rad_s: Vec3::new(0.0, 0.0, self.rate_rad_s),
            sun_pos_gcrf_m: self.sun_pos_gcrf_m,
            moon_pos_gcrf_m: self.moon_pos_gcrf_m,
        }
    }
}
