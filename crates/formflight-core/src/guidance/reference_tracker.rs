//! The reference a FIONA deputy tracks during one formation (sections 4.1-4.4).
//!
//! Circular references (HCW, eqs. 9-11) advance with the chief's argument of latitude
//! since the formation start, so the reference turns with the actual Hill frame rather
//! than with a fixed mean motion that J2 would make drift. Elliptical references
//! (Lawden, eqs. 12-14) are driven by the true anomaly of the chief's state
//! (eqs. 15-16) and its rate from backward differences every GNC period (section 4.3).

use crate::astro::kepler::{self, wrap_pi};
use crate::error::{FfError, FfResult};
use crate::relative::orbital_rate::TrueAnomalyRateEstimator;
use crate::relative::references::{circular_reference, elliptical_reference_phased, Formation};
use crate::{State6, Vec3};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReferenceModel {
    Circular,
    Elliptical,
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
}

/// Argument of latitude of a state: the angle of r from the ascending node [rad].
fn argument_of_latitude(x: &State6) -> f64 {
    let r = Vec3::new(x[0], x[1], x[2]);
    let v = Vec3::new(x[3], x[4], x[5]);
    let h = r.cross(&v);
    let node = Vec3::z().cross(&h);
    let n_hat = if node.norm() > 1e-9 * h.norm() {
        node.normalize()
    } else {
        Vec3::x()
    };
    let m_hat = h.normalize().cross(&n_hat);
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
        }
    }
}

/// Rotation rate of the Hill frame |h| / r^2 [rad/s].
fn osculating_rate(x: &State6) -> f64 {
    let r = Vec3::new(x[0], x[1], x[2]);
    let v = Vec3::new(x[3], x[4], x[5]);
    r.cross(&v).norm() / r.norm_squared()
}
