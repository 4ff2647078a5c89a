//! What each chaser senses: its own GPS state and the relative positions of the others.
//!
//! Both sensors add white Gaussian noise drawn from the shared seeded streams
//! (`sim::rng`): (run seed, satellite index, `GpsNoise` or `ClusterSensors`), so the same scenario and seed give
//! bit-identical runs whatever the number of satellites or the order of evaluation.
//! The relative sensor reports the other satellite's position minus the chaser's, in ECI
//! axes (the chaser knows its attitude), tagged with the satellite's index; it sees
//! nothing beyond its sensing range.

use crate::error::{require_non_negative, require_positive, FfResult};
use crate::rng::{stream, Component};
use crate::{State6, Vec3};
use rand_distr::{Distribution, StandardNormal};
use rand_pcg::Pcg64Mcg as Pcg64;

fn gaussian3(rng: &mut Pcg64, sigma: f64) -> Vec3 {
    let mut v = Vec3::zeros();
    for k in 0..3 {
        let z: f64 = StandardNormal.sample(rng);
        v[k] = sigma * z;
    }
    v
}

/// GPS receiver: ECI position and velocity with independent per-axis noise.
#[derive(Debug, Clone)]
pub struct GpsSensor {
    /// Per-axis position noise [m].
    pub pos_sigma_m: f64,
    /// Per-axis velocity noise [m/s].
    pub vel_sigma_m_s: f64,
    rng: Pcg64,
}

impl GpsSensor {
    pub fn new(
        pos_sigma_m: f64,
        vel_sigma_m_s: f64,
        seed: u64,
        satellite: usize,
    ) -> FfResult<Self> {
        require_non_negative("gps_pos_sigma_m", pos_sigma_m)?;
        require_non_negative("gps_vel_sigma_m_s", vel_sigma_m_s)?;
        Ok(GpsSensor {
            pos_sigma_m,
            vel_sigma_m_s,
            rng: stream(seed, satellite as u64, Component::GpsNoise as u64),
        })
    }

    pub fn measure(&mut self, truth: &State6) -> State6 {
        let dp = gaussian3(&mut self.rng, self.pos_sigma_m);
        let dv = gaussian3(&mut self.rng, self.vel_sigma_m_s);
        State6::new(
            truth[0] + dp.x,
            truth[1] + dp.y,
            truth[2] + dp.z,
            truth[3] + dv.x,
            truth[4] + dv.y,
            truth[5] + dv.z,
        )
    }
}

/// Relative-position sensor (e.g. a lidar or camera with ranging) with an optional range.
#[derive(Debug, Clone)]
pub struct RelativePositionSensor {
    /// Per-axis noise [m].
    pub sigma_m: f64,
    /// Sensing range [m]; None = unlimited.
    pub range_m: Option<f64>,
    rng: Pcg64,
}

impl RelativePositionSensor {
    pub fn new(sigma_m: f64, range_m: Option<f64>, seed: u64, satellite: usize) -> FfResult<Self> {
        require_non_negative("rel_pos_sigma_m", sigma_m)?;
        if let Some(r) = range_m {
            require_positive("sensing_range_m", r)?;
        }
        Ok(RelativePositionSensor {
            sigma_m,
            range_m,
            rng: stream(seed, satellite as u64, Component::ClusterSensors as u64),
        })
    }

    /// Sensed ECI position of `other` relative to `own`; None when beyond range.
    /// A noise draw is made for every pair in a fixed order, sensed or not, so that the
    /// streams do not shift when a satellite crosses the range limit.
    pub fn measure(&mut self, own: &State6, other: &State6) -> Option<Vec3> {
        let truth = Vec3::new(other[0] - own[0], other[1] - own[1], other[2] - own[2]);
        let noise = gaussian3(&mut self.rng, self.sigma_m);
        match self.range_m {
            Some(r) if truth.norm() > r => None,
            _ => Some(truth + noise),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let s = State6::new(7.0e6, 0.0, 0.0, 0.0, 7.5e3, 0.0);
        let mut a = GpsSensor::new(3.0, 0.1, 42, 1).unwrap();
        let mut b = GpsSensor::new(3.0, 0.1, 42, 1).unwrap();
        let mut c = GpsSensor::new(3.0, 0.1, 42, 2).unwrap();
        let (ma, mb, mc) = (a.measure(&s), b.measure(&s), c.measure(&s));
        assert_eq!(ma, mb);
        assert_ne!(ma, mc);
    }

    #[test]
    fn noise_has_the_requested_spread() {
        // Sample standard deviation of 20000 draws within 2 % of sigma (4.4 sigma of the
        // estimator's own spread, 1/sqrt(2 * 60000)).
        let mut sensor = RelativePositionSensor::new(2.5, None, 7, 3).unwrap();
        let own = State6::zeros();
        let other = State6::new(100.0, -50.0, 20.0, 0.0, 0.0, 0.0);
        let mut sum = 0.0;
        let mut sum2 = 0.0;
        let n = 20_000;
        for _ in 0..n {
            let m = sensor.measure(&own, &other).unwrap() - Vec3::new(100.0, -50.0, 20.0);
            for k in 0..3 {
                sum += m[k];
                sum2 += m[k] * m[k];
            }
        }
        let cnt = (3 * n) as f64;
        let mean = sum / cnt;
        let sd = (sum2 / cnt - mean * mean).sqrt();
        assert!((sd / 2.5 - 1.0).abs() < 0.02, "sd {sd}");
        assert!(mean.abs() < 4.0 * 2.5 / cnt.sqrt(), "mean {mean}");
    }

    #[test]
    fn range_limit_hides_far_satellites() {
        let mut sensor = RelativePositionSensor::new(0.0, Some(1000.0), 1, 0).unwrap();
        let own = State6::zeros();
        assert!(sensor
            .measure(&own, &State6::new(999.0, 0.0, 0.0, 0.0, 0.0, 0.0))
            .is_some());
        assert!(sensor
            .measure(&own, &State6::new(0.0, 1001.0, 0.0, 0.0, 0.0, 0.0))
            .is_none());
        assert!(RelativePositionSensor::new(-1.0, None, 1, 0).is_err());
        assert!(RelativePositionSensor::new(1.0, Some(0.0), 1, 0).is_err());
    }
}
