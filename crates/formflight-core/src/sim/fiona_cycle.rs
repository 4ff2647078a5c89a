//! FIONA's per-PWM-period cycle (Eyer et al. 2010, section 6): plan the command at the
//! period start, re-target the attitude while slewing, fire at the thrust-window start;
//! and the firing of planned maneuver burns.
//!
//! With attitude prediction the onboard propagator runs the estimated states open loop to
//! the window start and the attitude target is the command direction there, re-planned
//! every GNC tick until the window opens; the command flown is then computed from the
//! estimate at the window start. Without prediction the command of the period start is
//! flown unchanged at the window start.

use super::formation_config::{FormationConfig, PlannedBurn};
use super::formation_history::FiringRow;
use super::formation_sim::{ActiveFiring, FormationSim};
use super::ticks::{s_from_ticks, ticks_from_s, RateGroup};
use crate::actuators::on_time_s;
use crate::control::saturation::limit_keeping_direction;
use crate::error::{FfError, FfResult};
use crate::frames::eci_from_hill;
use crate::frames::hill_perturbed::{eci_state_from_rel_hill_model, rel_state_hill_model};
use crate::guidance::ReferenceTracker;
use crate::integrators::rk4_step;
use crate::{State6, Vec3};

/// The PWM rate group and where its thrust window opens, checked once per simulation.
#[derive(Debug, Clone, Copy)]
pub(super) struct PwmSchedule {
    pub(super) pwm: RateGroup,
    /// Ticks from a period start to its thrust-window start (0: the window is the period).
    pub(super) window: i64,
}

impl PwmSchedule {
    pub(super) fn new(cfg: &FormationConfig, pwm: RateGroup, gnc: RateGroup) -> FfResult<Self> {
        let ws = ticks_from_s(
            "thrust window start (pwm_period_s - thrust_window_s)",
            cfg.pwm.window_start_s().max(1e-6),
        )?;
        let has_window = cfg.pwm.window_start_s() > 0.0;
        if has_window && ws % gnc.period != 0 {
            return Err(FfError::invalid(
                "thrust_window_s",
                cfg.pwm.thrust_window_s,
                "pwm_period_s - thrust_window_s must be a whole multiple of gnc_period_s",
            ));
        }
        Ok(PwmSchedule {
            pwm,
            window: if has_window { ws } else { 0 },
        })
    }
}

/// The cycle's state within one station-keeping segment.
pub(super) struct FionaCycle {
    schedule: PwmSchedule,
    /// Without prediction: (on-time [s], command [m/s^2]) planned at the period start.
    planned: Option<(f64, Vec3)>,
    /// A firing due at the window start whose axis had not reached its target: it starts
    /// at the first GNC tick in the window with the axis on target, for what is left.
    waiting: Option<(f64, Vec3)>,
}

impl FionaCycle {
    pub(super) fn new(schedule: PwmSchedule) -> Self {
        FionaCycle {
            schedule,
            planned: None,
            waiting: None,
        }
    }

    /// The cycle's work at the GNC tick `local` ticks into the segment, from the estimated
    /// chief and deputy and the flight software's reference tracker.
    pub(super) fn on_gnc_tick(
        &mut self,
        sim: &mut FormationSim,
        tracker: &ReferenceTracker,
        local: i64,
        c_est: &State6,
        d_est: &State6,
    ) -> FfResult<()> {
        let window = self.schedule.window;
        let prediction = sim.cfg().attitude_prediction;
        let in_period = local - self.schedule.pwm.period_start(local);
        if in_period == 0 {
            // A firing whose axis never came on target in its window is dropped.
            self.waiting = None;
        }
        if in_period < window && sim.firing.is_none() {
            // Plan (period start) or re-target (while slewing).
            let horizon = if prediction {
                s_from_ticks(window - in_period)
            } else {
                0.0
            };
            if in_period == 0 || prediction {
                let (cp, dp) = sim.predict(c_est, d_est, horizon);
                let (u, dir, _xref) = sim.command(tracker, &cp, &dp)?;
                sim.retarget(&dir);
                sim.u_cmd_hill = u;
                if in_period == 0 && !prediction {
                    let t_on = on_time_s(u.norm(), sim.thruster.max_accel_m_s2(), &sim.cfg().pwm);
                    self.planned = Some((t_on, u));
                }
            }
        }
        if in_period == window && sim.firing.is_none() {
            let (t_on, u) = if prediction {
                let (u, _dir, _xref) = sim.command(tracker, c_est, d_est)?;
                sim.u_cmd_hill = u;
                (
                    on_time_s(u.norm(), sim.thruster.max_accel_m_s2(), &sim.cfg().pwm),
                    u,
                )
            } else {
                self.planned.take().unwrap_or((0.0, Vec3::zeros()))
            };
            self.waiting = (t_on > 0.0).then_some((t_on, u));
        }
        // The thrust goes along the axis; one still slewing would put it elsewhere, so the
        // firing waits (within the window) until the axis is within the tolerance.
        let tolerance = sim.cfg().firing_tolerance_rad;
        if in_period >= window && sim.firing.is_none() && sim.axis_on_target(tolerance) {
            if let Some((t_on, u)) = self.waiting.take() {
                let left_s = s_from_ticks(self.schedule.pwm.period - in_period);
                sim.start_firing(t_on, left_s, &u);
            }
        }
        Ok(())
    }
}

impl FormationSim {
    /// Point at a new target; a large slew is reported to the navigation (GPS lock).
    pub(super) fn retarget(&mut self, dir: &Vec3) {
        let before = self.slew.target_eci;
        self.slew.set_target(dir);
        let ang = crate::actuators::attitude::angle_between(&before, &self.slew.target_eci);
        if ang > 0.0 {
            let t = self.t_s();
            self.nav.notify_slew(t, ang, self.cfg().slew_rate_rad_s);
        }
    }

    /// Start a firing now for `on_time` along the current axis (with errors), at most
    /// `max_s` [s] and limited by the propellant left.
    fn start_firing(&mut self, on_time: f64, max_s: f64, cmd_hill: &Vec3) {
        let f = self.draw_thrust(on_time);
        let dur = f
            .on_time_s
            .min(max_s)
            .min(self.thruster.burn_time_left_s(f.magnitude_factor));
        if dur <= 0.0 {
            return;
        }
        let t = self.t_s();
        self.firing = Some(ActiveFiring {
            start_s: t,
            end_s: t + dur,
            magnitude_factor: f.magnitude_factor,
            direction_eci: f.direction_eci,
            direction_hill: None,
            nominal_dir_eci: f.known_dir_eci,
            axis_hill: None,
            known_factor: f.known_factor,
            known_dir_body: f.known_dir_body,
            torque_body_n_m: f.torque_body_n_m,
        });
        FiringRow {
            t_start_s: t,
            on_time_s: dur,
            phase_index: self.phase_index as f64,
            dir_eci: f.direction_eci,
            cmd_hill: *cmd_hill,
        }
        .push_to(&mut self.firings);
    }

    /// Start a planned maneuver burn at `ts` [s] for at most `max_s` [s] along the thrust
    /// axis (with errors), limited by the propellant left. The axis is already within the
    /// firing tolerance of the burn's direction (supervision.rs waits for the slew).
    pub(super) fn start_planned_burn(&mut self, b: &PlannedBurn, ts: f64, max_s: f64) {
        let c_est = self.last_nav.chief_eci;
        // Within the tolerance the attitude loop settles onto the burn's direction as it
        // starts (what is left is the thruster's own direction error), so a burn does not
        // inherit the lag of a re-target made at the last GNC tick: the arrival stays
        // smooth in the start time, which the planner differentiates.
        if self.body.is_none() {
            self.slew.axis_eci = self.slew.target_eci;
        }
        let f = self.draw_thrust(b.duration_s);
        let dur = f
            .on_time_s
            .min(max_s)
            .min(self.thruster.burn_time_left_s(f.magnitude_factor));
        if dur <= 0.0 {
            return;
        }
        // The attitude loop holds the axis (and with it the thrust, errors included) fixed
        // in the Hill frame it pointed with, so the held direction does not depend on how
        // old the last navigation fix is; the thrust then acts along it in the true frame
        // from the first step on.
        let to_hill = crate::frames::hill_from_eci(&c_est);
        let dir_hill = to_hill * f.direction_eci;
        let (dir_eci, nominal, axis_hill) = if self.body.is_some() {
            // The rigid body: the thrust leaves along the true axis and turns with the body,
            // which the attitude loop holds on the burn's own direction in the estimated
            // chief's frame; the filter is told the estimated axis.
            (
                f.direction_eci,
                f.known_dir_eci,
                b.direction_hill.normalize(),
            )
        } else {
            let axis_hill = to_hill * self.known_axis_eci();
            (
                eci_from_hill(&self.chief) * dir_hill,
                eci_from_hill(&self.chief) * axis_hill,
                axis_hill,
            )
        };
        self.firing = Some(ActiveFiring {
            start_s: ts,
            end_s: ts + dur,
            magnitude_factor: f.magnitude_factor,
            direction_eci: dir_eci,
            direction_hill: Some(dir_hill),
            nominal_dir_eci: nominal,
            axis_hill: Some(axis_hill),
            known_factor: f.known_factor,
            known_dir_body: f.known_dir_body,
            torque_body_n_m: f.torque_body_n_m,
        });
        FiringRow {
            t_start_s: ts,
            on_time_s: dur,
            phase_index: self.phase_index as f64,
            dir_eci,
            cmd_hill: b.direction_hill,
        }
        .push_to(&mut self.firings);
    }

    /// Open-loop onboard prediction of (chief, deputy) by `horizon_s` (no thrust).
    fn predict(&self, chief: &State6, deputy: &State6, horizon_s: f64) -> (State6, State6) {
        if horizon_s <= 0.0 {
            return (*chief, *deputy);
        }
        let m = &self.cfg().onboard_model;
        let zero = Vec3::zeros();
        let f = |_t: f64, x: &State6| m.derivative(x, &zero);
        let n = (horizon_s / self.cfg().prediction_step_s).ceil().max(1.0) as usize;
        let h = horizon_s / n as f64;
        let (mut c, mut d) = (*chief, *deputy);
        for k in 0..n {
            c = rk4_step(&f, k as f64 * h, &c, h);
            d = rk4_step(&f, k as f64 * h, &d, h);
        }
        (c, d)
    }

    /// Command and its ECI direction for estimated states (chief, deputy).
    fn command(
        &self,
        tracker: &ReferenceTracker,
        chief: &State6,
        deputy: &State6,
    ) -> FfResult<(Vec3, Vec3, State6)> {
        let rel = rel_state_hill_model(&self.cfg().onboard_model, chief, deputy);
        let xref = tracker.state(chief)?;
        // What the PWM can realize, in the LQR's direction (the on-time is the same).
        let u = limit_keeping_direction(&self.cfg().lqr.command(&rel, &xref), self.authority());
        let dir = if u.norm() > 0.0 {
            eci_from_hill(chief) * u.normalize()
        } else {
            self.slew.target_eci
        };
        Ok((u, dir, xref))
    }

    /// The control state of eq. 21: what the navigation hands the controller, with the
    /// estimated chief as the Hill-frame origin.
    pub(super) fn nav_states(&self) -> (State6, State6) {
        let c = self.last_nav.chief_eci;
        (
            c,
            eci_state_from_rel_hill_model(&self.cfg().onboard_model, &c, &self.last_nav.rel_hill),
        )
    }
}
