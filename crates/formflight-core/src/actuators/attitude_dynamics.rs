//! Rigid-body attitude of the deputy with three reaction wheels and a rate-limited
//! eigenaxis slew controller, commanded by FIONA's attitude targets.
//!
//! Body frame: +x is the thrust axis, +z the GPS antenna's boresight (on a face
//! orthogonal to it, Eyer et al. 2010 section 2.3), y = z x x. The wheels sit along the
//! body axes. The commanded attitude puts +x on the target direction and turns the
//! spacecraft about it so +z is as near the zenith as +x allows.
//!
//! Dynamics (body frame, wheel momentum h, wheel torque on the body tau = -dh/dt):
//!   J dw/dt = tau - w x (J w + h),   dh/dt = -tau,   dq/dt = q (x) (0, w) / 2.
//! Control at the ADCS period (zero-order hold): the rotation vector r from the target to
//! the *estimated* attitude gives a rate command w_c = -sat(k_r r, w_max) along the
//! eigenaxis (|w_c| <= the slew rate), and tau = J k_w (w_c - w) + w x (J w + h), scaled
//! to the wheel torque limit (direction kept) and cut on an axis whose wheel is saturated.
//! With k_w = 2 w_n and k_r = w_n / 2 the small-error loop is critically damped at w_n.
//! Knowledge: the estimate is the truth turned by a small rotation, a first-order
//! Gauss-Markov process per body axis; the controller points the estimate, so the true
//! thrust axis is off by the knowledge error.

use crate::error::{require_non_negative, require_positive, FfError, FfResult};
use crate::{Mat3, Vec3};
use nalgebra::{Quaternion, UnitQuaternion};
use rand_distr::{Distribution, StandardNormal};
use rand_pcg::Pcg64Mcg;

/// Largest bandwidth x control period of a well-behaved sampled loop [-].
pub const MAX_BANDWIDTH_TIMES_PERIOD: f64 = 0.5;

/// Settings of the attitude dynamics (SI units).
#[derive(Debug, Clone, PartialEq)]
pub struct AttitudeDynamicsSettings {
    /// Inertia about the centre of mass, body frame [kg m^2]; symmetric positive definite.
    pub inertia_kg_m2: Mat3,
    /// Largest torque of each wheel [N m].
    pub wheel_torque_max_n_m: f64,
    /// Largest stored momentum of each wheel [N m s].
    pub wheel_momentum_max_n_m_s: f64,
    /// Largest commanded body rate (the slew rate) [rad/s].
    pub rate_max_rad_s: f64,
    /// Natural frequency of the small-error loop [rad/s].
    pub bandwidth_rad_s: f64,
    /// ADCS control period (zero-order hold; also the integration step) [s].
    pub control_period_s: f64,
    /// Attitude knowledge error, 1-sigma per body axis [rad], and its correlation time [s].
    pub knowledge_sigma_rad: f64,
    pub knowledge_tau_s: f64,
}

impl AttitudeDynamicsSettings {
    pub fn validate(&self) -> FfResult<()> {
        let j = &self.inertia_kg_m2;
        let symmetric = (j - j.transpose()).abs().max() <= 1e-12 * j.abs().max();
        if !(j.iter().all(|v| v.is_finite()) && symmetric && j.cholesky().is_some()) {
            return Err(FfError::invalid(
                "attitude.dynamics.inertia_kg_m2",
                format!("{:?}", j.transpose().as_slice()),
                "a symmetric positive definite 3x3 matrix (rows) [kg m^2]",
            ));
        }
        require_positive(
            "attitude.dynamics.wheel_torque_max_n_m",
            self.wheel_torque_max_n_m,
        )?;
        require_positive(
            "attitude.dynamics.wheel_momentum_max_n_m_s",
            self.wheel_momentum_max_n_m_s,
        )?;
        require_positive("attitude.slew_rate_deg_s", self.rate_max_rad_s)?;
        require_positive("attitude.dynamics.bandwidth_rad_s", self.bandwidth_rad_s)?;
        require_positive("attitude.dynamics.control_period_s", self.control_period_s)?;
        // The rate loop's pole per control period is 1 - 2 w_n T: above w_n T = 0.5 it
        // overshoots every period (unstable from w_n T = 1).
        if self.bandwidth_rad_s * self.control_period_s > MAX_BANDWIDTH_TIMES_PERIOD {
            return Err(FfError::invalid(
                "attitude.dynamics.bandwidth_rad_s",
                self.bandwidth_rad_s,
                &format!(
                    "<= {MAX_BANDWIDTH_TIMES_PERIOD} / control_period_s ({} s) for a stable sampled loop",
                    self.control_period_s
                ),
            ));
        }
        require_non_negative(
            "attitude.dynamics.knowledge_sigma_deg",
            self.knowledge_sigma_rad,
        )?;
        require_positive("attitude.dynamics.knowledge_tau_s", self.knowledge_tau_s)?;
        Ok(())
    }
}

/// Below this sine of the thrust target's angle from the radial (11.5 deg) the zenith no
/// longer picks the roll well (a small tilt would flip it): the current antenna's
/// direction does instead, so the body does not turn about the axis for nothing.
const ROLL_FROM_ZENITH_MIN_SIN: f64 = 0.2;

/// The commanded attitude (ECI from body): +x along `thrust_eci`, +z as near `zenith_eci`
/// as that allows; within 11.5 deg of the radial, +z as near `current_antenna_eci` (when
/// given) as that allows, else any direction orthogonal to +x.
pub fn target_attitude(
    thrust_eci: &Vec3,
    zenith_eci: &Vec3,
    current_antenna_eci: Option<&Vec3>,
) -> UnitQuaternion<f64> {
    let x = thrust_eci.normalize();
    let zen = zenith_eci.normalize();
    let mut z = zen - x * x.dot(&zen);
    if z.norm() < ROLL_FROM_ZENITH_MIN_SIN {
        if let Some(c) = current_antenna_eci {
            let zc = c - x * x.dot(c);
            if zc.norm() > 1e-6 {
                z = zc;
            }
        }
    }
    if z.norm() < 1e-9 {
        z = crate::actuators::thruster::perpendicular_basis(&x).0;
    }
    let z = z.normalize();
    let y = z.cross(&x);
    let m = Mat3::from_columns(&[x, y, z]);
    UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(m))
}

/// The rotation vector (axis times angle, in [0, pi]) of a unit quaternion [rad].
fn rotation_vector(q: &UnitQuaternion<f64>) -> Vec3 {
    let q = if q.w < 0.0 {
        -q.into_inner()
    } else {
        q.into_inner()
    };
    let v = q.imag();
    let s = v.norm();
    if s < 1e-12 {
        return 2.0 * v;
    }
    v * (2.0 * s.atan2(q.w) / s)
}

/// Deputy attitude state with its wheels and controller.
#[derive(Debug, Clone)]
pub struct RigidBodyAttitude {
    pub settings: AttitudeDynamicsSettings,
    inertia_inv: Mat3,
    /// ECI from body.
    pub q_eci_from_body: UnitQuaternion<f64>,
    /// Body rate [rad/s] and wheel momentum [N m s], body frame.
    pub rate_body_rad_s: Vec3,
    pub wheel_momentum_body: Vec3,
    /// Torque on the body from outside the wheels (the nozzles about the centre of mass),
    /// body frame, held over each `advance` [N m].
    pub external_torque_body_n_m: Vec3,
    /// Knowledge error: the estimate is the truth turned by this rotation vector (body) [rad].
    pub knowledge_error_body: Vec3,
    /// The knowledge error as a rotation (kept with `knowledge_error_body`).
    knowledge_rotation: UnitQuaternion<f64>,
    rng: Pcg64Mcg,
}

impl RigidBodyAttitude {
    /// At rest with +x along `axis_eci` and +z as near `zenith_eci` as it allows; the
    /// knowledge error drawn from its stationary distribution.
    pub fn new(
        settings: AttitudeDynamicsSettings,
        axis_eci: &Vec3,
        zenith_eci: &Vec3,
        mut rng: Pcg64Mcg,
    ) -> FfResult<Self> {
        settings.validate()?;
        let inertia_inv = settings
            .inertia_kg_m2
            .try_inverse()
            .ok_or_else(|| FfError::invalid("attitude.dynamics.inertia_kg_m2", 0, "invertible"))?;
        let mut k = Vec3::zeros();
        for i in 0..3 {
            let n: f64 = StandardNormal.sample(&mut rng);
            k[i] = settings.knowledge_sigma_rad * n;
        }
        Ok(RigidBodyAttitude {
            settings,
            inertia_inv,
            q_eci_from_body: target_attitude(axis_eci, zenith_eci, None),
            rate_body_rad_s: Vec3::zeros(),
            wheel_momentum_body: Vec3::zeros(),
            external_torque_body_n_m: Vec3::zeros(),
            knowledge_error_body: k,
            knowledge_rotation: UnitQuaternion::from_scaled_axis(k),
            rng,
        })
    }

    /// True thrust axis (ECI unit vector).
    pub fn axis_eci(&self) -> Vec3 {
        self.q_eci_from_body * Vec3::x()
    }

    /// True antenna boresight (ECI unit vector).
    pub fn antenna_eci(&self) -> Vec3 {
        self.q_eci_from_body * Vec3::z()
    }

    fn estimate(&self) -> UnitQuaternion<f64> {
        self.q_eci_from_body * self.knowledge_rotation
    }

    /// The thrust axis the flight software believes it has (ECI unit vector).
    pub fn estimated_axis_eci(&self) -> Vec3 {
        self.estimate() * Vec3::x()
    }

    /// The attitude the flight software believes it has (ECI from body).
    pub fn estimated_q_eci_from_body(&self) -> UnitQuaternion<f64> {
        self.estimate()
    }

    /// Total angular momentum, ECI [N m s] (conserved without external torque).
    pub fn angular_momentum_eci(&self) -> Vec3 {
        let j = &self.settings.inertia_kg_m2;
        self.q_eci_from_body * (j * self.rate_body_rad_s + self.wheel_momentum_body)
    }

    /// Put the body at rest with its true axis on `axis_eci` (a plan's evaluation starts
    /// from the attitude it is given).
    pub fn settle_on(&mut self, axis_eci: &Vec3, zenith_eci: &Vec3) {
        self.q_eci_from_body = target_attitude(axis_eci, zenith_eci, None);
        self.rate_body_rad_s = Vec3::zeros();
    }

    /// The controller's wheel torque on the body for a target attitude over the next
    /// `dt_s` [N m].
    fn control_torque(&self, target: &UnitQuaternion<f64>, dt_s: f64) -> Vec3 {
        let s = &self.settings;
        let (wn, j) = (s.bandwidth_rad_s, &s.inertia_kg_m2);
        let r = rotation_vector(&(target.inverse() * self.estimate()));
        let mut w_cmd = -r * (0.5 * wn);
        let n = w_cmd.norm();
        if n > s.rate_max_rad_s {
            w_cmd *= s.rate_max_rad_s / n;
        }
        let w = self.rate_body_rad_s;
        let mut tau = j * (w_cmd - w) * (2.0 * wn) + w.cross(&(j * w + self.wheel_momentum_body));
        let peak = tau.abs().max();
        if peak > s.wheel_torque_max_n_m {
            tau *= s.wheel_torque_max_n_m / peak;
        }
        let hmax = s.wheel_momentum_max_n_m_s;
        for i in 0..3 {
            // dh/dt = -tau: no wheel is driven past its momentum limit within the period,
            // so the wheels only ever trade momentum with the body.
            let h_end = self.wheel_momentum_body[i] - tau[i] * dt_s;
            if h_end > hmax {
                tau[i] = (self.wheel_momentum_body[i] - hmax) / dt_s;
            } else if h_end < -hmax {
                tau[i] = (self.wheel_momentum_body[i] + hmax) / dt_s;
            }
        }
        tau
    }

    /// (dq, dw, dh) of the state (q, w, h) under the wheel torque `tau`.
    fn derivative(
        &self,
        q: &Quaternion<f64>,
        w: &Vec3,
        h: &Vec3,
        tau: &Vec3,
    ) -> (Quaternion<f64>, Vec3, Vec3) {
        let j = &self.settings.inertia_kg_m2;
        let dw = self.inertia_inv * (tau + self.external_torque_body_n_m - w.cross(&(j * w + h)));
        let dq = q * Quaternion::from_imag(*w) * 0.5;
        (dq, dw, -tau)
    }

    /// Integrate the dynamics by `h_s` under the wheel torque `tau` and the external torque (RK4).
    fn rk4(&mut self, h_s: f64, tau: &Vec3) {
        let (q0, w0, m0) = (
            self.q_eci_from_body.into_inner(),
            self.rate_body_rad_s,
            self.wheel_momentum_body,
        );
        let k1 = self.derivative(&q0, &w0, &m0, tau);
        let at = |k: &(Quaternion<f64>, Vec3, Vec3), f: f64| {
            (
                q0 + k.0 * (f * h_s),
                w0 + k.1 * (f * h_s),
                m0 + k.2 * (f * h_s),
            )
        };
        let s2 = at(&k1, 0.5);
        let k2 = self.derivative(&s2.0, &s2.1, &s2.2, tau);
        let s3 = at(&k2, 0.5);
        let k3 = self.derivative(&s3.0, &s3.1, &s3.2, tau);
        let s4 = at(&k3, 1.0);
        let k4 = self.derivative(&s4.0, &s4.1, &s4.2, tau);
        let c = h_s / 6.0;
        let q = q0 + (k1.0 + k2.0 * 2.0 + k3.0 * 2.0 + k4.0) * c;
        self.q_eci_from_body = UnitQuaternion::from_quaternion(q);
        self.rate_body_rad_s = w0 + (k1.1 + k2.1 * 2.0 + k3.1 * 2.0 + k4.1) * c;
        let m = m0 + (k1.2 + k2.2 * 2.0 + k3.2 * 2.0 + k4.2) * c;
        self.wheel_momentum_body = m;
    }

    /// Advance by `dt_s` toward the target (+x on `thrust_target_eci`, +z toward
    /// `zenith_eci`), one control period at a time (the last one shortened).
    pub fn advance(&mut self, dt_s: f64, thrust_target_eci: &Vec3, zenith_eci: &Vec3) {
        let target = target_attitude(thrust_target_eci, zenith_eci, Some(&self.antenna_eci()));
        let n = (dt_s / self.settings.control_period_s - 1e-9)
            .ceil()
            .max(1.0) as usize;
        let h = dt_s / n as f64;
        for _ in 0..n {
            let tau = self.control_torque(&target, h);
            self.rk4(h, &tau);
        }
        // The knowledge error drifts over hundreds of seconds: one exact Gauss-Markov
        // step per call (the call's length) is enough.
        let decay = (-dt_s / self.settings.knowledge_tau_s).exp();
        let drive = self.settings.knowledge_sigma_rad * (1.0 - decay * decay).sqrt();
        if drive > 0.0 {
            for i in 0..3 {
                let z: f64 = StandardNormal.sample(&mut self.rng);
                self.knowledge_error_body[i] = decay * self.knowledge_error_body[i] + drive * z;
            }
            self.knowledge_rotation = UnitQuaternion::from_scaled_axis(self.knowledge_error_body);
        }
    }
}

#[cfg(test)]
#[path = "attitude_dynamics_tests.rs"]
pub(crate) mod tests;
