//! Monte Carlo of navigation errors for the collision-risk check (`collision_check`):
//! random encounter geometries, estimates drawn from the navigation covariance, and the
//! check's verdict against the true closest approach.

use super::collision_check::{clearance, fit_covariance};
use super::natural_formation::RelativeRates;
use crate::error::{require_positive, FfError, FfResult};
use crate::relative::Mat6;
use crate::rng::{stream, Component};
use crate::State6;
use rand::{Rng, RngExt};
use rand_distr::{Distribution, StandardNormal};

/// Encounters counted: true closest approach within this many keep-out radii.
pub const CLOSE_FACTOR: f64 = 3.0;

/// Settings of one campaign.
#[derive(Debug, Clone, PartialEq)]
pub struct CollisionMonteCarlo {
    pub rates: RelativeRates,
    pub keep_out_m: f64,
    pub n_sigma: f64,
    /// Per-axis noise of the sensed relative positions [m].
    pub sensing_sigma_m: f64,
    /// Fit window: samples and their spacing [-, s].
    pub fit_samples: usize,
    pub sample_step_s: f64,
    pub horizon_s: f64,
    pub check_step_s: f64,
    /// Geometries, and navigation draws per geometry.
    pub geometries: usize,
    pub draws: usize,
}

/// Counts of a campaign.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct CollisionCounts {
    /// Checks whose true closest approach was inside the keep-out radius...
    pub unsafe_total: usize,
    /// ... of them passed by the check (missed).
    pub unsafe_passed: usize,
    /// Checks whose true closest approach stayed outside...
    pub safe_total: usize,
    /// ... of them flagged by the check (false alarms).
    pub safe_flagged: usize,
}

fn draw(rng: &mut impl Rng, chol: &Mat6) -> State6 {
    let mut z = State6::zeros();
    for k in 0..6 {
        z[k] = StandardNormal.sample(rng);
    }
    chol * z
}

impl CollisionMonteCarlo {
    /// Run the campaign from `seed`. Each geometry puts one satellite at the lead's
    /// origin and the other 500 to 3000 m along-track, within 300 m radially and
    /// cross-track, closing on it by up to 1 m/s of drift; those whose closest approach
    /// lies within `CLOSE_FACTOR` keep-out radii are kept. Both estimates carry independent errors of the fit
    /// covariance; the truth and the check share the linear model (the errors tested are
    /// the navigation's).
    pub fn run(&self, seed: u64) -> FfResult<CollisionCounts> {
        require_positive("keep_out_m", self.keep_out_m)?;
        let times: Vec<f64> = (0..self.fit_samples)
            .map(|k| -(k as f64) * self.sample_step_s)
            .collect();
        let p = fit_covariance(&self.rates, &times, self.sensing_sigma_m)?;
        let chol = p
            .cholesky()
            .ok_or_else(|| {
                FfError::invalid("fit_samples", self.fit_samples, "a positive-definite fit")
            })?
            .l();
        let mut rng = stream(seed, 0, Component::ClusterSensors as u64);
        let zero = Mat6::zeros();
        let w = self.rates.omega;
        let mut out = CollisionCounts::default();
        let mut accepted = 0;
        let mut tried = 0usize;
        while accepted < self.geometries {
            tried += 1;
            if tried > 1000 * self.geometries.max(1) {
                return Err(FfError::invalid(
                    "geometries",
                    self.geometries,
                    "fewer close encounters (too few found)",
                ));
            }
            let x0 = rng.random_range(-300.0..300.0);
            let a = State6::new(
                x0,
                rng.random_range(500.0..3000.0),
                rng.random_range(-300.0..300.0),
                rng.random_range(-0.3..0.3),
                -2.0 * w * x0 + rng.random_range(-1.0..0.2),
                rng.random_range(-0.3..0.3),
            );
            let b = State6::zeros();
            let truth = clearance(
                &a,
                &zero,
                &b,
                &zero,
                &self.rates,
                self.horizon_s,
                self.check_step_s,
                0.0,
            )?;
            // Close encounters only (closest approach within three keep-out radii): the
            // far ones are never in doubt and would dilute the rates.
            if truth.predicted_min_m > CLOSE_FACTOR * self.keep_out_m {
                continue;
            }
            accepted += 1;
            let violated = truth.predicted_min_m < self.keep_out_m;
            for _ in 0..self.draws {
                let ea = a + draw(&mut rng, &chol);
                let eb = b + draw(&mut rng, &chol);
                let c = clearance(
                    &ea,
                    &p,
                    &eb,
                    &p,
                    &self.rates,
                    self.horizon_s,
                    self.check_step_s,
                    self.n_sigma,
                )?;
                let passed = c.n_sigma_distance_m > self.keep_out_m;
                if violated {
                    out.unsafe_total += 1;
                    out.unsafe_passed += passed as usize;
                } else {
                    out.safe_total += 1;
                    out.safe_flagged += (!passed) as usize;
                }
            }
        }
        Ok(out)
    }
}
