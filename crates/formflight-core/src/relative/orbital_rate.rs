//! The chief's true-anomaly rate for the elliptical references (paper section 4.3).
//!
//! FIONA computes the true anomaly from the instantaneous state (eqs. 15-16, which feel
//! every perturbation) and estimates its rate by backward differencing every 5 s, rather
//! than by the Keplerian expression of eq. 17,
//!   nu_dot = sqrt(mu/a^3) (1 + e cos nu)^2 / (1 - e^2)^(3/2).
//! Evaluated on the osculating a and e, eq. 17 equals h / r^2 (the rotation rate of the
//! Hill frame), whereas the differenced estimate follows the actual rate of the angle nu
//! that drives the reference; the two differ by the perturbation-driven rate of the
//! osculating periapsis, which grows as 1/e.

use crate::astro::kepler::{
    true_anomaly_of_state, true_anomaly_rate_kepler, wrap_pi, KeplerElements,
};
use crate::error::{require_finite, require_positive, FfError, FfResult};
use crate::State6;

/// Backward-differenced true-anomaly rate, refreshed once per `interval_s`.
#[derive(Clone, Debug, PartialEq)]
pub struct TrueAnomalyRateEstimator {
    interval_s: f64,
    last: Option<(f64, f64)>,
    last_fed_t: f64,
    rate: f64,
    ready: bool,
}

impl TrueAnomalyRateEstimator {
    /// Estimator with update interval `interval_s` [s] (FIONA: 5 s). Until the first
    /// difference is available the estimate is 0; use [`Self::with_initial_rate`] to seed
    /// it (e.g. with eq. 17).
    pub fn new(interval_s: f64) -> FfResult<Self> {
        Self::with_initial_rate(interval_s, 0.0)
    }

    /// Estimator returning `rate0` [rad/s] until its first difference.
    pub fn with_initial_rate(interval_s: f64, rate0: f64) -> FfResult<Self> {
        require_positive("interval_s", interval_s)?;
        require_finite("rate0", &[rate0])?;
        Ok(TrueAnomalyRateEstimator {
            interval_s,
            last: None,
            last_fed_t: f64::NEG_INFINITY,
            rate: rate0,
            ready: false,
        })
    }

    /// Feed the true anomaly `nu` [rad] at time `t_s` [s]; returns the current estimate
    /// [rad/s]. A new difference is taken once at least `interval_s` has passed since the
    /// last stored sample; the angle difference is wrapped to (-pi, pi], so the 2 pi wrap of
    /// nu is handled. Non-finite input or time running backwards leaves the estimate
    /// unchanged (see [`Self::try_update`] for the error).
    pub fn update(&mut self, t_s: f64, nu: f64) -> f64 {
        self.try_update(t_s, nu).unwrap_or(self.rate)
    }

    /// As [`Self::update`], reporting bad input as an error.
    pub fn try_update(&mut self, t_s: f64, nu: f64) -> FfResult<f64> {
        require_finite("t_s", &[t_s])?;
        require_finite("nu", &[nu])?;
        if t_s < self.last_fed_t {
            return Err(FfError::invalid(
                "t_s",
                t_s,
                &format!("must not decrease (last sample at {} s)", self.last_fed_t),
            ));
        }
        self.last_fed_t = t_s;
        match self.last {
            None => self.last = Some((t_s, nu)),
            Some((t0, nu0)) => {
                let dt = t_s - t0;
                // The relative slack absorbs round-off in t accumulated by the caller.
                if dt >= self.interval_s * (1.0 - 1e-9) {
                    self.rate = wrap_pi(nu - nu0) / dt;
                    self.last = Some((t_s, nu));
                    self.ready = true;
                }
            }
        }
        Ok(self.rate)
    }

    /// Current estimate [rad/s].
    pub fn rate(&self) -> f64 {
        self.rate
    }

    /// Whether at least one difference has been taken.
    pub fn is_ready(&self) -> bool {
        self.ready
    }

    /// Update interval [s].
    pub fn interval_s(&self) -> f64 {
        self.interval_s
    }
}

/// Run a fresh estimator over samples (t [s], nu [rad]); one estimate per sample, the
/// first ones seeded with `rate0` [rad/s].
pub fn backward_difference_rates(
    t_s: &[f64],
    nu: &[f64],
    interval_s: f64,
    rate0: f64,
) -> FfResult<Vec<f64>> {
    if t_s.len() != nu.len() {
        return Err(FfError::invalid(
            "nu",
            format!("{} samples", nu.len()),
            &format!("must have as many samples as t_s ({})", t_s.len()),
        ));
    }
    let mut est = TrueAnomalyRateEstimator::with_initial_rate(interval_s, rate0)?;
    t_s.iter()
        .zip(nu)
        .enumerate()
        .map(|(k, (&t, &v))| {
            est.try_update(t, v).map_err(|e| match e {
                FfError::InvalidInput {
                    field,
                    value,
                    allowed,
                } => FfError::InvalidInput {
                    field: format!("{field}[{k}]"),
                    value,
                    allowed,
                },
                other => other,
            })
        })
        .collect()
}

/// Eq. 17 evaluated on the osculating elements of an ECI state [rad/s]; returns
/// (nu from eqs. 15-16 [rad], nu_dot from eq. 17 [rad/s]).
pub fn eq17_rate_of_state(state: &State6, mu: f64) -> FfResult<(f64, f64)> {
    let el = KeplerElements::from_cartesian(state, mu)?;
    let nu = true_anomaly_of_state(state, mu)?;
    Ok((nu, true_anomaly_rate_kepler(el.a_m, el.e, nu, mu)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::kepler::true_from_mean;
    use std::f64::consts::TAU;

    #[test]
    fn differencing_a_kepler_orbit_across_the_wrap() {
        // nu(t) from Kepler's equation, wrapped to [0, 2 pi). A difference over dt is the
        // mean rate over the interval: the exact rate (eq. 17) at the midpoint plus
        // nu'''(mid) dt^2 / 24 + O(dt^4); nu''' comes from differencing eq. 17 itself.
        let (e, n): (f64, f64) = (0.05, 1.1e-3);
        let nu_at = |t: f64| true_from_mean(n * t, e).unwrap().rem_euclid(TAU);
        let rate_at = |t: f64| true_anomaly_rate_kepler(1.0, e, nu_at(t), n * n);
        let dt = 5.0;
        let period = TAU / n;
        let t0 = period - 200.0;
        let mut est = TrueAnomalyRateEstimator::new(dt).unwrap();
        est.update(t0, nu_at(t0));
        let mut crossed = false;
        for k in 1..=80 {
            let t = t0 + k as f64 * dt;
            crossed |= nu_at(t) < nu_at(t - dt);
            let r = est.update(t, nu_at(t));
            let mid = t - 0.5 * dt;
            let jerk = rate_at(mid + 1.0) - 2.0 * rate_at(mid) + rate_at(mid - 1.0);
            let predicted = jerk * dt * dt / 24.0;
            let err = r - rate_at(mid);
            assert!(
                (err - predicted).abs() < 2e-12,
                "t = {t}: {err:e} vs {predicted:e}"
            );
        }
        assert!(crossed, "the test must cross the 2 pi wrap");
    }

    #[test]
    fn holds_between_updates_and_rejects_bad_input() {
        let mut est = TrueAnomalyRateEstimator::with_initial_rate(5.0, 7e-4).unwrap();
        assert_eq!(est.update(0.0, 1.0), 7e-4);
        assert_eq!(est.update(3.0, 1.003), 7e-4);
        let r = est.update(5.0, 1.005);
        assert!((r - 1e-3).abs() < 1e-15);
        assert_eq!(est.update(7.0, 1.1), r);
        assert!(est.try_update(6.0, 1.0).is_err());
        assert!(est.try_update(8.0, f64::NAN).is_err());
        assert_eq!(est.update(8.0, f64::NAN), r);
        assert!(TrueAnomalyRateEstimator::new(0.0).is_err());
        assert!(backward_difference_rates(&[0.0, 1.0], &[0.0], 5.0, 0.0).is_err());
    }
}
