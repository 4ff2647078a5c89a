//! First-order Gauss–Markov processes, discretized exactly.
//!
//! dx/dt = -x / tau + w, with stationary variance sigma^2. Over a step dt the exact transition
//! is x_{k+1} = phi x_k + sqrt(sigma^2 (1 - phi^2)) n_k with phi = exp(-dt / tau) and n_k standard
//! normal, so the autocorrelation at lag m steps is sigma^2 phi^m whatever dt is.

use crate::error::{require_positive, FfResult};
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussMarkov {
    pub sigma: f64,
    pub tau_s: f64,
    pub value: f64,
}

impl GaussMarkov {
    /// A process started from its stationary distribution.
    pub fn new<R: Rng>(field: &str, sigma: f64, tau_s: f64, rng: &mut R) -> FfResult<Self> {
        crate::error::require_non_negative(&format!("{field}_sigma"), sigma)?;
        require_positive(&format!("{field}_tau_s"), tau_s)?;
        let n: f64 = StandardNormal.sample(rng);
        Ok(GaussMarkov {
            sigma,
            tau_s,
            value: sigma * n,
        })
    }

    /// Advance by `dt_s` and return the new value.
    pub fn step<R: Rng>(&mut self, dt_s: f64, rng: &mut R) -> f64 {
        let phi = (-dt_s / self.tau_s).exp();
        let n: f64 = StandardNormal.sample(rng);
        self.value = phi * self.value + self.sigma * (1.0 - phi * phi).sqrt() * n;
        self.value
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;

    #[test]
    fn variance_and_autocorrelation_match_the_closed_form() {
        // 1e4 samples of 40 independent chains; tau = 3 dt.
        let (sigma, tau, dt): (f64, f64, f64) = (0.7, 30.0, 10.0);
        let phi: f64 = (-dt / tau).exp();
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(11);
        let (mut var, mut lag1, mut lag3, mut count) = (0.0, 0.0, 0.0, 0.0);
        for _ in 0..40 {
            let mut p = GaussMarkov::new("mp", sigma, tau, &mut rng).unwrap();
            let xs: Vec<f64> = (0..10_000).map(|_| p.step(dt, &mut rng)).collect();
            for k in 3..xs.len() {
                var += xs[k] * xs[k];
                lag1 += xs[k] * xs[k - 1];
                lag3 += xs[k] * xs[k - 3];
                count += 1.0;
            }
        }
        let s2 = sigma * sigma;
        // Relative standard error of these estimates is about 0.5 % for 4e5 correlated samples.
        assert!(
            (var / count / s2 - 1.0).abs() < 0.02,
            "variance {}",
            var / count
        );
        assert!(
            (lag1 / count / (s2 * phi) - 1.0).abs() < 0.03,
            "lag 1 {}",
            lag1 / count
        );
        assert!(
            (lag3 / count / (s2 * phi.powi(3)) - 1.0).abs() < 0.06,
            "lag 3 {}",
            lag3 / count
        );
    }

    #[test]
    fn bad_parameters_are_refused() {
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(1);
        let e = GaussMarkov::new("gnss.multipath", 0.1, 0.0, &mut rng).unwrap_err();
        assert!(e.to_string().contains("gnss.multipath_tau_s"));
    }
}
