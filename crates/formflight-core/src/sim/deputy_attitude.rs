//! The deputy's attitude as the simulation steps it: the kinematic slew of
//! actuators/attitude.rs, or the rigid body with wheels of actuators/attitude_dynamics.rs
//! (`FormationConfig::attitude_dynamics`), which also turns the thrust of a firing with
//! the body and tells the filter the axis its attitude estimate gives.

use super::formation_sim::FormationSim;
use crate::actuators::attitude::angle_between;
use crate::Vec3;
use nalgebra::UnitQuaternion;

impl FormationSim {
    fn deputy_zenith(&self) -> Vec3 {
        Vec3::new(self.deputy[0], self.deputy[1], self.deputy[2])
    }

    /// The thrust axis as the flight software knows it (ECI unit vector).
    pub(super) fn known_axis_eci(&self) -> Vec3 {
        match &self.body {
            Some(b) => b.estimated_axis_eci(),
            None => self.slew.axis_eci,
        }
    }

    /// The known axis is within `tolerance_rad` of its target (the firing gate).
    pub(super) fn axis_on_target(&self, tolerance_rad: f64) -> bool {
        match &self.body {
            Some(b) => {
                angle_between(&b.estimated_axis_eci(), &self.slew.target_eci) <= tolerance_rad
            }
            None => self.slew.on_target(tolerance_rad),
        }
    }

    /// Step the rigid body by `dt_s` toward its target; a firing in progress turns with it
    /// (its misalignment kept) and the filter is told the estimated axis.
    pub(super) fn advance_body(&mut self, dt_s: f64) {
        let zenith = self.deputy_zenith();
        let Some(b) = self.body.as_mut() else {
            return;
        };
        let before = b.axis_eci();
        b.advance(dt_s, &self.slew.target_eci, &zenith);
        let after = b.axis_eci();
        self.wheel_peak_n_m_s = self.wheel_peak_n_m_s.max(b.wheel_momentum_body.abs().max());
        self.slew.axis_eci = after;
        if let Some(fi) = self.firing.as_mut() {
            if let Some(turn) = UnitQuaternion::rotation_between(&before, &after) {
                fi.direction_eci = turn * fi.direction_eci;
            }
            fi.nominal_dir_eci = b.estimated_q_eci_from_body() * fi.known_dir_body;
        }
    }

    /// The largest wheel momentum so far, of any wheel [N m s] (None: kinematic attitude).
    pub fn wheel_momentum_peak_n_m_s(&self) -> Option<f64> {
        self.body.as_ref().map(|_| self.wheel_peak_n_m_s)
    }

    /// The body rates a separation leaves [rad/s, body frame], added to the rigid body's;
    /// the kinematic attitude has no rates to take them.
    pub fn apply_tip_off(&mut self, rate_body_rad_s: &Vec3) -> crate::FfResult<()> {
        if rate_body_rad_s.norm() == 0.0 {
            return Ok(());
        }
        match self.body.as_mut() {
            Some(b) => {
                b.rate_body_rad_s += rate_body_rad_s;
                Ok(())
            }
            None => Err(crate::FfError::invalid(
                "tip_off_rate_deg_s",
                format!("{:?}", rate_body_rad_s.map(f64::to_degrees).as_slice()),
                "zero under the kinematic attitude (attitude.model = \"dynamics\" flies body rates)",
            )),
        }
    }

    /// Put the rigid body at rest with its true axis on the slew target (a plan's
    /// evaluation starts with the attitude asked for); no effect on the kinematic model.
    pub(super) fn settle_body(&mut self) {
        let zenith = self.deputy_zenith();
        if let Some(b) = self.body.as_mut() {
            b.settle_on(&self.slew.target_eci, &zenith);
            self.slew.axis_eci = b.axis_eci();
        }
    }
}
