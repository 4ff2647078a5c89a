//! The `[attitude]` table's rigid-body part: which attitude model flies and the
//! `[attitude.dynamics]` settings (actuators/attitude_dynamics.rs).

use super::spacecraft::Attitude;
use serde::Deserialize;

/// How the deputy's attitude is simulated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AttitudeModel {
    /// The thrust axis turns along the great circle at the slew rate.
    #[default]
    Kinematic,
    /// Rigid body, reaction wheels, eigenaxis controller, knowledge error.
    Dynamics,
}

/// The rigid body, its wheels and its attitude determination and control (SI, deg).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AttitudeDynamics {
    /// Inertia about the centre of mass, body frame, rows [kg m^2].
    pub inertia_kg_m2: [[f64; 3]; 3],
    pub wheel_torque_max_n_m: f64,
    pub wheel_momentum_max_n_m_s: f64,
    pub bandwidth_rad_s: f64,
    pub control_period_s: f64,
    pub knowledge_sigma_deg: f64,
    pub knowledge_tau_s: f64,
}

impl Default for AttitudeDynamics {
    /// CanX-4&5: a 7 kg, 20 cm cube (J = m a^2 / 6), nanosatellite wheels of 2 mN m and
    /// 30 mN m s, a 0.5 rad/s loop at 2 Hz, knowledge 0.3 deg per axis over 600 s.
    fn default() -> Self {
        let j = 7.0 * 0.2 * 0.2 / 6.0;
        AttitudeDynamics {
            inertia_kg_m2: [[j, 0.0, 0.0], [0.0, j, 0.0], [0.0, 0.0, j]],
            wheel_torque_max_n_m: 2e-3,
            wheel_momentum_max_n_m_s: 30e-3,
            bandwidth_rad_s: 0.5,
            control_period_s: 0.5,
            knowledge_sigma_deg: 0.3,
            knowledge_tau_s: 600.0,
        }
    }
}

impl Attitude {
    /// The rigid-body settings when the model asks for them.
    pub fn dynamics_settings(
        &self,
    ) -> Option<crate::actuators::attitude_dynamics::AttitudeDynamicsSettings> {
        (self.model == AttitudeModel::Dynamics).then(|| self.rigid_body())
    }

    /// The `[attitude.dynamics]` table as settings, whatever the model.
    pub fn rigid_body(&self) -> crate::actuators::attitude_dynamics::AttitudeDynamicsSettings {
        let d = &self.dynamics;
        crate::actuators::attitude_dynamics::AttitudeDynamicsSettings {
            inertia_kg_m2: crate::Mat3::from_fn(|i, k| d.inertia_kg_m2[i][k]),
            wheel_torque_max_n_m: d.wheel_torque_max_n_m,
            wheel_momentum_max_n_m_s: d.wheel_momentum_max_n_m_s,
            rate_max_rad_s: self.slew_rate_deg_s.to_radians(),
            bandwidth_rad_s: d.bandwidth_rad_s,
            control_period_s: d.control_period_s,
            knowledge_sigma_rad: d.knowledge_sigma_deg.to_radians(),
            knowledge_tau_s: d.knowledge_tau_s,
        }
    }
}
