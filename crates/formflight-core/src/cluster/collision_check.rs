//! Collision-risk check under navigation uncertainty: a chaser's planned relative
//! trajectory against another's prediction, both from estimates with covariances
//! (`docs/models/natural_formations.md`, "Safety under uncertainty").
//!
//! The two estimated relative states (lead Hill frame) are propagated by the onboard
//! linear J2 model; their difference d(t) has covariance P(t) = Phi(t) (P_a + P_b)
//! Phi(t)^T (independent estimates). The check passes when, at every sample of the
//! horizon, |d(t)| - N sigma(t) exceeds the keep-out radius, sigma(t) being the
//! standard deviation of d along its own direction: the distance at N sigma.

use super::natural_formation::RelativeRates;
use crate::error::{require_non_negative, require_positive, FfResult};
use crate::relative::Mat6;
use crate::State6;
use nalgebra::SMatrix;

/// Outcome of one check.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance {
    /// Smallest |d| - N sigma over the horizon [m].
    pub n_sigma_distance_m: f64,
    /// Smallest predicted |d| over the horizon [m].
    pub predicted_min_m: f64,
    /// Time of the smallest |d| - N sigma [s].
    pub t_s: f64,
}

/// Covariance of a least-squares relative-state fit to positions at `times_s` (relative
/// to the estimate's epoch) with per-axis noise `sigma_m`: sigma^2 (sum H^T H)^-1.
pub fn fit_covariance(rates: &RelativeRates, times_s: &[f64], sigma_m: f64) -> FfResult<Mat6> {
    require_positive("sigma_m", sigma_m)?;
    let mut info = Mat6::zeros();
    for t in times_s {
        let h: SMatrix<f64, 3, 6> = rates.stm(*t).fixed_rows::<3>(0).into_owned();
        info += h.transpose() * h;
    }
    info.try_inverse()
        .map(|p| p * sigma_m * sigma_m)
        .ok_or_else(|| {
            crate::error::FfError::invalid(
                "times_s",
                times_s.len(),
                "samples that determine the state (at least two distinct times)",
            )
        })
}

/// The distance at `n_sigma` between the predictions of estimates `a` and `b` (with
/// covariances) over `horizon_s`, sampled every `step_s`.
#[allow(clippy::too_many_arguments)]
pub fn clearance(
    a: &State6,
    cov_a: &Mat6,
    b: &State6,
    cov_b: &Mat6,
    rates: &RelativeRates,
    horizon_s: f64,
    step_s: f64,
    n_sigma: f64,
) -> FfResult<Clearance> {
    require_positive("horizon_s", horizon_s)?;
    require_positive("step_s", step_s)?;
    require_non_negative("n_sigma", n_sigma)?;
    let d0 = a - b;
    let p0 = cov_a + cov_b;
    let steps = (horizon_s / step_s).ceil() as usize;
    let mut out = Clearance {
        n_sigma_distance_m: f64::INFINITY,
        predicted_min_m: f64::INFINITY,
        t_s: 0.0,
    };
    for k in 0..=steps {
        let t = (k as f64 * step_s).min(horizon_s);
        let phi = rates.stm(t);
        let d = (phi * d0).fixed_rows::<3>(0).into_owned();
        let p = (phi * p0 * phi.transpose())
            .fixed_view::<3, 3>(0, 0)
            .into_owned();
        let dist = d.norm();
        // Along the line of sight; at a predicted contact every direction counts, so the
        // largest spread is taken.
        let var = if dist > 0.0 {
            let u = d / dist;
            (u.transpose() * p * u)[0]
        } else {
            p.symmetric_eigenvalues().max()
        };
        let v = dist - n_sigma * var.max(0.0).sqrt();
        out.predicted_min_m = out.predicted_min_m.min(dist);
        if v < out.n_sigma_distance_m {
            out.n_sigma_distance_m = v;
            out.t_s = t;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::Gravity;

    #[test]
    fn fit_covariance_of_a_short_window_is_the_straight_line_fit() {
        // Closed form: over 19 s (n t = 0.02) the motion is a straight line per axis, whose
        // least-squares slope and intercept (at t = 0, the window's end) have variances
        // sigma^2 / Sxx and sigma^2 (1/m + mean^2 / Sxx).
        let rates = RelativeRates::j2(&Gravity::point_mass(), 6878e3, 0.0).unwrap();
        let times: Vec<f64> = (0..20).map(|k| -(k as f64)).collect();
        let p = fit_covariance(&rates, &times, 1.0).unwrap();
        let mean = times.iter().sum::<f64>() / 20.0;
        let sxx: f64 = times.iter().map(|t| (t - mean).powi(2)).sum();
        for k in 0..3 {
            let pos = 1.0 / 20.0 + mean * mean / sxx;
            assert!((p[(k, k)] / pos - 1.0).abs() < 1e-3, "{k}: {}", p[(k, k)]);
            assert!(
                (p[(k + 3, k + 3)] * sxx - 1.0).abs() < 1e-3,
                "{k}: {}",
                p[(k + 3, k + 3)]
            );
        }
        assert!(fit_covariance(&rates, &[0.0], 1.0).is_err());
    }

    #[test]
    fn clearance_without_uncertainty_is_the_closed_form_distance() {
        // Two satellites on one Clohessy-Wiltshire circle... here the simplest closed
        // form: a pure along-track offset stays constant, so the clearance at any N sigma
        // with zero covariance is that offset; with a covariance sigma^2 I on both, the
        // line-of-sight spread at t = 0 is sqrt(2) sigma.
        let rates = RelativeRates::j2(&Gravity::point_mass(), 6878e3, 0.0).unwrap();
        let a = State6::new(0.0, 500.0, 0.0, 0.0, 0.0, 0.0);
        let b = State6::zeros();
        let z = Mat6::zeros();
        let c = clearance(&a, &z, &b, &z, &rates, 3000.0, 10.0, 3.0).unwrap();
        assert!(
            (c.n_sigma_distance_m - 500.0).abs() < 1e-9 && (c.predicted_min_m - 500.0).abs() < 1e-9
        );
        let mut p = Mat6::zeros();
        for k in 0..3 {
            p[(k, k)] = 4.0;
        }
        let c = clearance(&a, &p, &b, &p, &rates, 1e-3, 1e-3, 3.0).unwrap();
        assert!((c.n_sigma_distance_m - (500.0 - 3.0 * 8f64.sqrt())).abs() < 1e-6);
    }
}
