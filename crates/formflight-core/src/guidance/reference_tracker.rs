//! The reference a FIONA deputy tracks during one formation (sections 4.1-4.4).
//!
//! Circular references (HCW, eqs. 9-11) advance with the chief's argument of latitude
//! since the formation start, so the reference turns with the actual Hill frame rather
//! than with a fixed mean motion that J2 would make drift. Elliptical references
//! (Lawden, eqs. 12-14) are driven by the true anomaly of the chief's state
//! (eqs. 15-16) and its rate from backward differences every GNC period (section 4.3).
//! `EllipticalMean` flies the same references on the chief's mean eccentricity vector
//! instead: the osculating one averaged over the last orbit, which removes J2's
//! short-period terms from e cos(nu) (docs/models/reference_trajectories.md).

use crate::astro::kepler::{self, wrap_pi};
use crate::error::{FfError, FfResult};
use crate::relative::orbital_rate::TrueAnomalyRateEstimator;
use crate::relative::references::{circular_reference, elliptical_reference_phased, Formation};
use crate::{State6, Vec3};
use std::collections::VecDeque;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReferenceModel {
    Circular,
    Elliptical,
    /// Elliptical, on the one-orbit mean of the chief's eccentricity vector.
    EllipticalMean,
}

impl ReferenceModel {
    /// The paper's choice (section 4.4): elliptical for ATO, circular for PCO.
    pub fn paper_choice(formation: Formation) -> Self {
        match formation {
            Formation::Ato => ReferenceModel::Elliptical,
            Formation::Pco => ReferenceModel::Circular,
        }
    }
}

#[derive(Debug, Clone)]
pub struct ReferenceTracker {
    pub formation: Formation,
    pub model: ReferenceModel,
    /// Separation distance d_ref [m].
    pub d_m: f64,
    /// Formation phase angle alpha [rad] (circular references).
    pub alpha_rad: f64,
    mu: f64,
    /// Unwrapped argument of latitude gained since the start [rad].
    phase_gain_rad: f64,
    last_arg_lat: f64,
    rate: TrueAnomalyRateEstimator,
    nu_dot: f64,
    mean_e: MeanEccentricity,
}

/// Running mean of the eccentricity vector over the last `window_s`, in the orbit's own
/// axes (node and the in-plane normal to it: (e cos omega, e sin omega)), so the slow
/// turn of the node does not smear it.
#[derive(Debug, Clone)]
struct MeanEccentricity {
    window_s: f64,
    samples: VecDeque<(f64, f64, f64)>,
    sum: (f64, f64),
}

impl MeanEccentricity {
    fn new(window_s: f64) -> Self {
        MeanEccentricity {
            window_s,
            samples: VecDeque::new(),
            sum: (0.0, 0.0),
        }
    }

    fn push(&mut self, t_s: f64, ec: f64, es: f64) {
        self.samples.push_back((t_s, ec, es));
        self.sum.0 += ec;
        self.sum.1 += es;
        while let Some(&(t0, a, b)) = self.samples.front() {
            if t_s - t0 < self.window_s {
                break;
            }
            self.samples.pop_front();
            self.sum.0 -= a;
            self.sum.1 -= b;
        }
    }

    /// (e cos omega, e sin omega) averaged; None before the first sample.
    fn mean(&self) -> Option<(f64, f64)> {
        let n = self.samples.len() as f64;
        (n > 0.0).then(|| (self.sum.0 / n, self.sum.1 / n))
    }
}

/// The orbit's axes: node direction and the in-plane normal to it (unit vectors).
fn orbit_axes(x: &State6) -> (Vec3, Vec3) {
    let r = Vec3::new(x[0], x[1], x[2]);
    let v = Vec3::new(x[3], x[4], x[5]);
    let h = r.cross(&v);
    let node = Vec3::z().cross(&h);
    let n_hat = if node.norm() > 1e-9 * h.norm() {
        node.normalize()
    } else {
        Vec3::x()
    };
    (n_hat, h.normalize().cross(&n_hat))
}

/// Osculating eccentricity vector in the orbit's axes: (e cos omega, e sin omega).
fn eccentricity_in_orbit_axes(x: &State6, mu: f64) -> (f64, f64) {
    let r = Vec3::new(x[0], x[1], x[2]);
    let v = Vec3::new(x[3], x[4], x[5]);
    let e = v.cross(&r.cross(&v)) / mu - r / r.norm();
    let (n_hat, m_hat) = orbit_axes(x);
    (e.dot(&n_hat), e.dot(&m_hat))
}

/// Argument of latitude of a state: the angle of r from the ascending node [rad].
fn argument_of_latitude(x: &State6) -> f64 {
    let r = Vec3::new(x[0], x[1], x[2]);
    let (n_hat, m_hat) = orbit_axes(x);
    r.dot(&m_hat).atan2(r.dot(&n_hat))
}

impl ReferenceTracker {
    pub fn new(
        formation: Formation,
        model: ReferenceModel,
        d_m: f64,
        alpha_rad: f64,
        chief0: &State6,
        mu: f64,
        rate_interval_s: f64,
    ) -> FfResult<Self> {
        if !(d_m.is_finite() && d_m > 0.0) {
            return Err(FfError::invalid(
                "separation_m",
                d_m,
                "must be a finite distance > 0 m",
            ));
        }
        if !alpha_rad.is_finite() {
            return Err(FfError::invalid("phase", alpha_rad, "must be finite"));
        }
        let nu0 = kepler::true_anomaly_of_state(chief0, mu)?;
        let mut rate = TrueAnomalyRateEstimator::new(rate_interval_s)?;
        rate.update(0.0, nu0);
        // The averaging window: one osculating Keplerian period (from the energy).
        let (r0, v0) = (
            chief0.fixed_rows::<3>(0).norm(),
            chief0.fixed_rows::<3>(3).norm(),
        );
        let a0 = 1.0 / (2.0 / r0 - v0 * v0 / mu);
        let period_s = 2.0 * std::f64::consts::PI * (a0.powi(3) / mu).sqrt();
        let mut mean_e = MeanEccentricity::new(period_s);
        let (ec, es) = eccentricity_in_orbit_axes(chief0, mu);
        mean_e.push(0.0, ec, es);
        Ok(ReferenceTracker {
            formation,
            model,
            d_m,
            alpha_rad,
            mu,
            phase_gain_rad: 0.0,
            last_arg_lat: argument_of_latitude(chief0),
            rate,
            nu_dot: osculating_rate(chief0),
            mean_e,
        })
    }

    /// Feed the chief state at each GNC tick `t_s` (seconds since the formation start).
    pub fn update(&mut self, t_s: f64, chief: &State6) -> FfResult<()> {
        let u = argument_of_latitude(chief);
        self.phase_gain_rad += wrap_pi(u - self.last_arg_lat);
        self.last_arg_lat = u;
        if self.model == ReferenceModel::Elliptical {
            let nu = kepler::true_anomaly_of_state(chief, self.mu)?;
            let est = self.rate.update(t_s, nu);
            // The first difference needs two samples; until then use the osculating rate.
            self.nu_dot = if est.is_finite() && est > 0.0 {
                est
            } else {
                osculating_rate(chief)
            };
        }
        if self.model == ReferenceModel::EllipticalMean {
            let (ec, es) = eccentricity_in_orbit_axes(chief, self.mu);
            self.mean_e.push(t_s, ec, es);
        }
        Ok(())
    }

    /// Reference relative state in the Hill frame of `chief` [m, m/s]. `chief` may be a
    /// predicted state a little ahead of the last update (attitude prediction).
    pub fn state(&self, chief: &State6) -> FfResult<State6> {
        match self.model {
            ReferenceModel::Circular => {
                let w = osculating_rate(chief);
                let phase = self.alpha_rad
                    + self.phase_gain_rad
                    + wrap_pi(argument_of_latitude(chief) - self.last_arg_lat);
                Ok(circular_reference(self.formation, self.d_m, phase, w, 0.0))
            }
            ReferenceModel::Elliptical => {
                let el = kepler::KeplerElements::from_cartesian(chief, self.mu)?;
                let nu = kepler::true_anomaly_of_state(chief, self.mu)?;
                Ok(elliptical_reference_phased(
                    self.formation,
                    self.d_m,
                    self.alpha_rad + std::f64::consts::FRAC_PI_2,
                    el.e,
                    nu,
                    self.nu_dot,
                ))
            }
            ReferenceModel::EllipticalMean => {
                // Mean e and omega; the anomaly from the state's argument of latitude, so the
                // reference still turns with the actual Hill frame, at its rate |h|/r^2 (the
                // mean omega moves only secularly).
                let (ec, es) = self.mean_e.mean().unwrap_or((0.0, 0.0));
                let nu = wrap_pi(argument_of_latitude(chief) - es.atan2(ec));
                Ok(elliptical_reference_phased(
                    self.formation,
                    self.d_m,
                    self.alpha_rad + std::f64::consts::FRAC_PI_2,
                    ec.hypot(es),
                    nu,
                    osculating_rate(chief),
                ))
            }
        }
    }
}

/// Rotation rate of the Hill frame |h| / r^2 [rad/s].
fn osculating_rate(x: &State6) -> f64 {
    let r = Vec3::new(x[0], x[1], x[2]);
    let v = Vec3::new(x[3], x[4], x[5]);
    r.cross(&v).norm() / r.norm_squared()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::kepler::{true_from_mean, KeplerElements};

    const MU: f64 = 3.986004415e14;

    fn kepler_state(e: f64, mean_anomaly: f64) -> State6 {
        KeplerElements {
            a_m: 7_028_136.3,
            e,
            inc: 98f64.to_radians(),
            raan: 0.3,
            argp: 1.1,
            nu: true_from_mean(mean_anomaly, e).unwrap(),
        }
        .to_cartesian(MU)
    }

    #[test]
    fn mean_reference_is_the_osculating_one_on_a_keplerian_orbit() {
        // No perturbation: the eccentricity vector is constant, so its mean is itself and
        // both references are the same Lawden state. The osculating one's rate is the
        // backward difference of nu, the mean one's |h|/r^2: the difference is late by half
        // the 5 s interval, an error of nu'' dt / 2 ~ n^2 e dt in the rate, times
        // |d position / d nu| <= 1.2 d (PCO; ATO: d e).
        for (formation, e) in [
            (Formation::Ato, 0.0275),
            (Formation::Pco, 0.0275),
            (Formation::Ato, 0.001),
        ] {
            let x0 = kepler_state(e, 0.0);
            let make =
                |model| ReferenceTracker::new(formation, model, 1000.0, 0.0, &x0, MU, 5.0).unwrap();
            let (mut osc, mut mean) = (
                make(ReferenceModel::Elliptical),
                make(ReferenceModel::EllipticalMean),
            );
            let n = (MU / 7_028_136.3f64.powi(3)).sqrt();
            for k in 1..=1200 {
                let t = 5.0 * k as f64;
                let x = kepler_state(e, n * t);
                osc.update(t, &x).unwrap();
                mean.update(t, &x).unwrap();
                let (a, b) = (osc.state(&x).unwrap(), mean.state(&x).unwrap());
                for i in 0..3 {
                    assert!(
                        (a[i] - b[i]).abs() < 1e-6,
                        "{formation:?} e = {e}: position {i} {} vs {}",
                        a[i],
                        b[i]
                    );
                    let tol = 2.0 * 1000.0 * n * n * e * 5.0;
                    assert!(
                        (a[3 + i] - b[3 + i]).abs() < tol,
                        "{formation:?} e = {e}: velocity {i}"
                    );
                }
            }
        }
    }

    #[test]
    fn running_mean_of_a_harmonic_over_its_period_is_its_constant_part() {
        let period = 5863.0;
        let mut m = MeanEccentricity::new(period);
        let w = 2.0 * std::f64::consts::PI / period;
        // Samples every period / 1000: a full window holds exactly one period of the terms
        // at one and two cycles per period, whose sample means vanish.
        let dt = period / 1000.0;
        for k in 0..3000 {
            let t = dt * k as f64;
            m.push(
                t,
                0.02 + 1e-3 * (2.0 * w * t).cos(),
                -0.01 + 5e-4 * (w * t).sin(),
            );
        }
        let (ec, es) = m.mean().unwrap();
        assert!(
            (ec - 0.02).abs() < 1e-15 && (es + 0.01).abs() < 1e-15,
            "{ec} {es}"
        );
        assert_eq!(m.samples.len(), 1000);
    }
}
