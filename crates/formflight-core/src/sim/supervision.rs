//! Supervision of the flight loop: the saturation test that hands an error too large for
//! the LQR to a planned correction (control/saturation.rs), and the wait for the slew
//! before a maneuver burn (a firing starts only with the axis on target).

use super::formation_config::PlannedBurn;
use super::formation_sim::FormationSim;
use super::ticks::s_from_ticks;
use crate::control::saturation::{pwm_authority_m_s2, saturation_ratio};
use crate::frames::eci_from_hill;
use crate::Vec3;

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

    /// The thrust axis (ECI unit vector).
    pub fn axis_eci(&self) -> Vec3 {
        self.slew.axis_eci
    }

    /// Set the thrust axis and its target (ECI; normalized): a plan's evaluation starts
    /// with the attitude of the simulation it plans for. Refuses a zero or non-finite axis.
    pub fn set_axis_eci(&mut self, axis_eci: &Vec3) -> crate::error::FfResult<()> {
        let n = axis_eci.norm();
        if !(n.is_finite() && n > 0.0) {
            return Err(crate::error::FfError::invalid(
                "axis_eci",
                n,
                "a finite, non-zero direction",
            ));
        }
        self.slew.axis_eci = axis_eci / n;
        self.slew.target_eci = self.slew.axis_eci;
        self.settle_body();
        Ok(())
    }

    /// Point the thrust axis (and its target) along a Hill direction of the estimated
    /// chief's frame at once: a plan's evaluation starts with the slew done.
    pub fn point_axis_hill(&mut self, direction_hill: &Vec3) {
        if direction_hill.norm() > 0.0 {
            let d = eci_from_hill(&self.last_nav.chief_eci) * direction_hill.normalize();
            self.slew.set_target(&d);
            self.slew.axis_eci = self.slew.target_eci;
            self.settle_body();
        }
    }

    /// Start the burns that are due (start tick before the end of this step) whose slew is
    /// done; returns the index of the next burn not started. A burn starts exactly at its
    /// time, which need not be a step boundary, once the axis has turned onto its
    /// direction; one whose slew is not done waits for it (from the next step on), its
    /// on-time kept within the maneuver (`start`, `end` [ticks]).
    pub(super) fn start_due_burns(
        &mut self,
        burns: &[PlannedBurn],
        start_ticks: &[i64],
        mut next: usize,
        start: i64,
        end: i64,
    ) -> usize {
        let local = self.t - start;
        let tolerance = self.cfg().firing_tolerance_rad;
        while next < burns.len() && start_ticks[next] < local + self.step && self.firing.is_none() {
            let b = burns[next];
            if b.duration_s > 0.0 {
                let c_est = self.last_nav.chief_eci;
                self.slew
                    .set_target(&(eci_from_hill(&c_est) * b.direction_hill.normalize()));
                if !self.axis_on_target(tolerance) {
                    break;
                }
                let due = s_from_ticks(start) + b.start_s;
                let ts = due.max(self.t_s());
                self.start_planned_burn(&b, ts, s_from_ticks(end) - ts);
            }
            next += 1;
        }
        next
    }
}

#[cfg(test)]
mod tests {
    use super::super::formation_sim::tests::config;
    use super::*;
    use crate::astro::kepler::KeplerElements;
    use crate::frames::hill_from_eci;

    /// A burn due at once along +y Hill, with the axis on nadir (-x Hill at t = 0). The
    /// Hill frame turns at n = 1.08e-3 rad/s toward the axis, so the angle to the target
    /// (re-read every 5 s GNC tick) is pi/2 - n t; at 0.05 rad/s the axis is 2.2 deg off at
    /// the 30 s step and on target at 31 s, when the burn starts (not at 0 s). While it
    /// fires the axis is held on +y Hill to within the tolerance, and the on-time is the
    /// planned one.
    #[test]
    fn burn_waits_for_the_slew_and_holds_the_axis() {
        let cfg = config();
        let mu = cfg.truth_model.gravity.mu;
        let c0 = KeplerElements {
            a_m: 7.0e6,
            e: 0.0,
            inc: 1.7,
            raan: 0.0,
            argp: 0.0,
            nu: 0.0,
        }
        .to_cartesian(mu);
        let mut sim = FormationSim::new(cfg, c0, c0).unwrap();
        let burn = PlannedBurn {
            start_s: 0.0,
            duration_s: 40.0,
            direction_hill: Vec3::new(0.0, 1.0, 0.0),
        };
        sim.run_maneuver(&[burn], 200.0).unwrap();
        let f = &sim.firings;
        assert_eq!(f.len(), 1);
        assert_eq!(f.column("t_start_s").unwrap()[0], 31.0);
        assert_eq!(f.column("on_time_s").unwrap()[0], 40.0);
        let h = &sim.history;
        let t = h.column("t_s").unwrap();
        let mut checked = 0;
        for (k, &tk) in t.iter().enumerate() {
            if !(35.0..=70.0).contains(&tk) {
                continue;
            }
            let c = |n: &str| h.column(n).unwrap()[k];
            let chief = crate::State6::from_column_slice(&[
                c("chief_pos_eci_x_m"),
                c("chief_pos_eci_y_m"),
                c("chief_pos_eci_z_m"),
                c("chief_vel_eci_x_m_s"),
                c("chief_vel_eci_y_m_s"),
                c("chief_vel_eci_z_m_s"),
            ]);
            let axis_hill = hill_from_eci(&chief)
                * Vec3::new(c("axis_eci_x"), c("axis_eci_y"), c("axis_eci_z"));
            let off = crate::actuators::attitude::angle_between(&axis_hill, &Vec3::y());
            assert!(off <= 2.0f64.to_radians() + 1e-9, "t = {tk}: {off}");
            checked += 1;
        }
        assert!(checked >= 7, "{checked} records in the burn");
    }
}
