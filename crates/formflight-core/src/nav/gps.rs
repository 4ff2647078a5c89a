//! GPS measurements of the two spacecraft (section 2.3 of Eyer et al. 2010).
//!
//! Single-point absolute position and velocity of each spacecraft, and carrier-phase /
//! Doppler relative position and velocity (deputy minus chief), all in ECI, each channel
//! with independent Gaussian white noise.

use crate::error::{require_non_negative, FfResult};
use crate::{State6, Vec3};
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GpsNoise {
    /// Absolute position 1-sigma per axis [m] (paper: 2-5 m RMS).
    pub abs_pos_m: f64,
    /// Absolute velocity 1-sigma per axis [m/s] (paper: 0.05-0.10 m/s RMS).
    pub abs_vel_m_s: f64,
    /// Relative position 1-sigma per axis [m] (paper: 0.02-0.05 m RMS).
    pub rel_pos_m: f64,
    /// Relative velocity 1-sigma per axis [m/s] (paper: 0.01-0.03 m/s RMS).
    pub rel_vel_m_s: f64,
}

impl GpsNoise {
    pub fn validate(&self) -> FfResult<()> {
        require_non_negative("gps.abs_pos_sigma_m", self.abs_pos_m)?;
        require_non_negative("gps.abs_vel_sigma_m_s", self.abs_vel_m_s)?;
        require_non_negative("gps.rel_pos_sigma_m", self.rel_pos_m)?;
        require_non_negative("gps.rel_vel_sigma_m_s", self.rel_vel_m_s)?;
        Ok(())
    }

    /// The four sigmas in measurement order (chief abs, deputy abs, relative).
    pub fn sigmas(&self) -> [f64; 18] {
        let mut s = [0.0; 18];
        for k in 0..3 {
            s[k] = self.abs_pos_m;
            s[3 + k] = self.abs_vel_m_s;
            s[6 + k] = self.abs_pos_m;
            s[9 + k] = self.abs_vel_m_s;
            s[12 + k] = self.rel_pos_m;
            s[15 + k] = self.rel_vel_m_s;
        }
        s
    }
}

/// One epoch of GPS data, ECI.
#[derive(Debug, Clone, Copy)]
pub struct GpsMeasurement {
    pub chief: State6,
    pub deputy: State6,
    /// Deputy minus chief position [m] and velocity [m/s].
    pub rel_pos: Vec3,
    pub rel_vel: Vec3,
}

impl GpsMeasurement {
    /// Stacked vector [chief(6), deputy(6), rel_pos(3), rel_vel(3)].
    pub fn stacked(&self) -> [f64; 18] {
        let mut z = [0.0; 18];
        for k in 0..6 {
            z[k] = self.chief[k];
            z[6 + k] = self.deputy[k];
        }
        for k in 0..3 {
            z[12 + k] = self.rel_pos[k];
            z[15 + k] = self.rel_vel[k];
        }
        z
    }
}

/// Draw a noisy measurement of the true states.
pub fn measure<R: Rng>(
    chief: &State6,
    deputy: &State6,
    noise: &GpsNoise,
    rng: &mut R,
) -> GpsMeasurement {
    let mut n = || -> f64 { StandardNormal.sample(rng) };
    let mut c = *chief;
    let mut d = *deputy;
    for k in 0..3 {
        c[k] += noise.abs_pos_m * n();
        c[3 + k] += noise.abs_vel_m_s * n();
        d[k] += noise.abs_pos_m * n();
        d[3 + k] += noise.abs_vel_m_s * n();
    }
    let mut rp = Vec3::zeros();
    let mut rv = Vec3::zeros();
    for k in 0..3 {
        rp[k] = deputy[k] - chief[k] + noise.rel_pos_m * n();
        rv[k] = deputy[3 + k] - chief[3 + k] + noise.rel_vel_m_s * n();
    }
    GpsMeasurement {
        chief: c,
        deputy: d,
        rel_pos: rp,
        rel_vel: rv,
    }
}
