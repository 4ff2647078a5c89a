//! Supervision of the station-keeping loop: the saturation test that hands an error too
//! large for the LQR to a planned correction (control/saturation.rs).

use super::formation_sim::FormationSim;
use crate::control::saturation::{pwm_authority_m_s2, saturation_ratio};

impl FormationSim {
    /// At a PWM period start with no firing on: the LQR command on the navigation estimate
    /// over the PWM authority (control/saturation.rs).
    pub(super) fn saturation_at_period_start(&self, local: i64) -> Option<f64> {
        let pwm = self.pwm_schedule.pwm;
        if local != pwm.period_start(local) || self.firing.is_some() {
            return None;
        }
        let u = self
            .cfg()
            .lqr
            .command(&self.last_nav.rel_hill, &self.ref_hill);
        Some(saturation_ratio(&u, self.authority()))
    }

    /// PWM authority at the deputy's current mass [m/s^2].
    pub(super) fn authority(&self) -> f64 {
        pwm_authority_m_s2(self.thruster.max_accel_m_s2(), &self.cfg().pwm)
    }
}
