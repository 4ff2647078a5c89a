//! The chief-deputy formation simulation: truth propagation and its segments (station
//! keeping, planned maneuvers, coasting). The flight software's per-period cycle is in
//! `fiona_cycle`, the record rows in `formation_history`.
//!
//! Rate groups on integer ticks: truth integration every `step_s`, GNC every
//! `gnc_period_s`, PWM periods every `pwm.period_s` counted from each segment start.

use super::fiona_cycle::{FionaCycle, PwmSchedule};
use super::formation_config::{
    require_duration, validate_burns, FormationConfig, FormationSegment, PlannedBurn,
    SegmentSummary, Totals,
};
use super::formation_history::{FiringRow, HistoryRow};
use super::recorder::Recorder;
use super::ticks::{s_from_ticks, ticks_from_s, ticks_nearest, RateGroup};
use super::truth_stepping::{pair_bodies, PairRhs, PairTruthRhs, State12};
use crate::actuators::attitude_dynamics::RigidBodyAttitude;
use crate::actuators::thruster_set::ThrusterSet;
use crate::actuators::{SlewModel, Thruster};
use crate::control::saturation::validate_handoff_ratio;
use crate::dynamics::SlowForceSampler;
use crate::error::{FfError, FfResult};
use crate::frames::eci_from_hill;
use crate::frames::hill_perturbed::{eci_state_from_rel_hill_model, rel_state_hill_model};
use crate::guidance::ReferenceTracker;
use crate::integrators::rk4_step;
use crate::nav::{KnownBurn, NavEstimate, Navigator, PerfectNavigation};
use crate::propagation::impact_floor_radius_m;
use crate::rng::{stream, Component};
use crate::stop_rule::StopRule;
use crate::{State6, Vec3};
use rand_pcg::Pcg64Mcg;

/// A firing under way.
#[derive(Debug, Clone, Copy)]
pub(super) struct ActiveFiring {
    pub(super) start_s: f64,
    pub(super) end_s: f64,
    pub(super) magnitude_factor: f64,
    pub(super) direction_eci: Vec3,
    /// Maneuver burns hold this direction in the Hill frame (errors included).
    pub(super) direction_hill: Option<Vec3>,
    /// The direction the flight software believes it thrusts along: the thrust axis as
    /// the attitude determination knows it, without the thruster's own misalignment and
    /// magnitude errors; with the nominal thrust it is all the filter knows of a burn.
    pub(super) nominal_dir_eci: Vec3,
    /// Maneuver burns: the thrust axis held in the Hill frame (without the thruster's
    /// errors), the direction the attitude system knows it thrusts along.
    pub(super) axis_hill: Option<Vec3>,
    /// The thrust the flight software expects over the nominal (off-pulsing, calibration),
    /// and its direction in the body frame (+x for nominal nozzles).
    pub(super) known_factor: f64,
    pub(super) known_dir_body: Vec3,
    /// Torque of the nozzles about the centre of mass, body frame [N m].
    pub(super) torque_body_n_m: Vec3,
}

pub struct FormationSim {
    cfg: FormationConfig,
    /// Current time [ticks].
    pub(super) t: i64,
    pub(super) step: i64,
    gnc: RateGroup,
    record: RateGroup,
    pub(super) pwm_schedule: PwmSchedule,
    pub chief: State6,
    pub deputy: State6,
    pub thruster: Thruster,
    pub(super) slew: SlewModel,
    /// Rigid-body attitude (None: kinematic); `slew.axis_eci` then follows its true axis
    /// and `slew.target_eci` is its command.
    pub(super) body: Option<RigidBodyAttitude>,
    pub(super) wheel_peak_n_m_s: f64,
    pub(super) nav: Box<dyn Navigator>,
    pub(super) thrust_rng: Pcg64Mcg,
    /// The nozzles behind the thrust (None: one ideal nozzle on the axis).
    pub(super) nozzles: Option<ThrusterSet>,
    pub(super) impulse_rng: Pcg64Mcg,
    /// One row per record tick, columns of [`HistoryRow`].
    pub history: Recorder,
    /// One row per firing, columns of [`FiringRow`].
    pub firings: Recorder,
    pub(super) firing: Option<ActiveFiring>,
    /// Burns applied since the last navigation update, for the filter's time update.
    pending_burns: Vec<KnownBurn>,
    last_nav_t_s: f64,
    pub(super) last_nav: NavEstimate,
    pub(super) u_cmd_hill: Vec3,
    pub(super) ref_hill: State6,
    tracking_error_m: f64,
    pub(super) phase_index: usize,
    /// A navigation update already made at this tick (by a segment that handed off).
    nav_done_at: Option<i64>,
    /// Slow-force samples of (chief, deputy) under a multirate truth world.
    truth_samplers: Option<[SlowForceSampler; 2]>,
}

impl FormationSim {
    pub fn new(cfg: FormationConfig, chief0: State6, deputy0: State6) -> FfResult<Self> {
        let nav = PerfectNavigation {
            model: cfg.onboard_model.clone(),
        };
        Self::with_navigator(cfg, chief0, deputy0, Box::new(nav))
    }

    pub fn with_navigator(
        cfg: FormationConfig,
        chief0: State6,
        deputy0: State6,
        mut nav: Box<dyn Navigator>,
    ) -> FfResult<Self> {
        cfg.validate()?;
        let floor_m = impact_floor_radius_m(&cfg.truth_model);
        crate::propagation::validate_state("chief0", &chief0, floor_m)?;
        crate::propagation::validate_state("deputy0", &deputy0, floor_m)?;
        let step = ticks_from_s("step_s", cfg.step_s)?;
        let gnc = RateGroup::new("gnc_period_s", cfg.gnc_period_s)?;
        let pwm = RateGroup::new("pwm_period_s", cfg.pwm.period_s)?;
        let record = RateGroup::new("record_period_s", cfg.record_period_s)?;
        for (name, g) in [
            ("gnc_period_s", gnc),
            ("pwm_period_s", pwm),
            ("record_period_s", record),
        ] {
            if g.period % step != 0 {
                return Err(FfError::invalid(
                    name,
                    s_from_ticks(g.period),
                    &format!("must be a whole multiple of step_s = {}", cfg.step_s),
                ));
            }
        }
        super::ticks::require_multiple("pwm_period_s", pwm, gnc)?;
        super::ticks::require_multiple("record_period_s", record, gnc)?;
        let pwm_schedule = PwmSchedule::new(&cfg, pwm, gnc)?;
        let thruster = Thruster::new(cfg.thruster.clone())?;
        let r = rel_state_hill_model(&cfg.truth_model, &chief0, &deputy0);
        let axis0 = eci_from_hill(&chief0) * cfg.initial_axis_hill.normalize();
        let mut slew = SlewModel::new(cfg.slew_rate_rad_s, axis0)?;
        let body = match &cfg.attitude_dynamics {
            Some(s) => {
                let rng = stream(cfg.seed, cfg.run, Component::AttitudeKnowledge as u64);
                let zenith = Vec3::new(deputy0[0], deputy0[1], deputy0[2]);
                let b = RigidBodyAttitude::new(s.clone(), &axis0, &zenith, rng)?;
                slew.axis_eci = b.axis_eci();
                Some(b)
            }
            None => None,
        };
        let last_nav = nav.update(0.0, &chief0, &deputy0, &[]);
        let thrust_rng = stream(cfg.seed, cfg.run, Component::ThrustErrors as u64);
        let mut bias_rng = stream(cfg.seed, cfg.run, Component::ThrusterBias as u64);
        let nozzles = match &cfg.thruster_set {
            Some(t) => Some(ThrusterSet::new(t.clone(), &mut bias_rng)?),
            None => None,
        };
        let impulse_rng = stream(cfg.seed, cfg.run, Component::ImpulseBits as u64);
        let truth_samplers = cfg.truth_world.as_ref().and_then(|w| {
            let s = w.forces.sampler()?;
            Some([s.clone(), s])
        });
        Ok(FormationSim {
            cfg,
            t: 0,
            step,
            gnc,
            record,
            pwm_schedule,
            chief: chief0,
            deputy: deputy0,
            thruster,
            slew,
            body,
            wheel_peak_n_m_s: 0.0,
            nav,
            thrust_rng,
            nozzles,
            impulse_rng,
            history: HistoryRow::recorder(),
            firings: FiringRow::recorder(),
            firing: None,
            pending_burns: Vec::new(),
            last_nav_t_s: 0.0,
            last_nav,
            u_cmd_hill: Vec3::zeros(),
            ref_hill: r,
            tracking_error_m: 0.0,
            phase_index: 0,
            nav_done_at: None,
            truth_samplers,
        })
    }

    /// The settings the simulation was built with.
    pub fn cfg(&self) -> &FormationConfig {
        &self.cfg
    }

    pub fn t_s(&self) -> f64 {
        s_from_ticks(self.t)
    }

    /// Truth relative state in the chief's Hill frame.
    pub fn rel_hill(&self) -> State6 {
        rel_state_hill_model(&self.cfg.truth_model, &self.chief, &self.deputy)
    }

    /// The navigation's latest estimate (what the flight software knows).
    pub fn nav_estimate(&self) -> &NavEstimate {
        &self.last_nav
    }

    pub fn set_phase_index(&mut self, k: usize) {
        self.phase_index = k;
    }

    /// Instantaneous velocity changes [m/s] in the chief's Hill frame (separation springs).
    pub fn apply_impulses_hill(&mut self, dv_chief_hill: &Vec3, dv_deputy_hill: &Vec3) {
        let m = eci_from_hill(&self.chief);
        let dc = m * dv_chief_hill;
        let dd = m * dv_deputy_hill;
        for k in 0..3 {
            self.chief[3 + k] += dc[k];
            self.deputy[3 + k] += dd[k];
        }
        let t = self.t_s();
        self.nav.notify_impulses(t, &dc, &dd);
    }

    fn navigate(&mut self) {
        if self.nav_done_at.take() == Some(self.t) {
            return;
        }
        let t = self.t_s();
        // Parts of one firing in consecutive steps merge into one part per interval.
        let mut burns: Vec<KnownBurn> = Vec::with_capacity(self.pending_burns.len());
        for b in self.pending_burns.drain(..) {
            let b = KnownBurn {
                start_s: b.start_s - self.last_nav_t_s,
                ..b
            };
            match burns.last_mut() {
                Some(l)
                    if (l.start_s + l.duration_s - b.start_s).abs() < 1e-9
                        && (l.accel_eci - b.accel_eci).norm() <= 1e-3 * l.accel_eci.norm() =>
                {
                    l.duration_s += b.duration_s;
                }
                _ => burns.push(b),
            }
        }
        let antenna = self.body.as_ref().map(|b| b.antenna_eci());
        self.nav
            .observe_attitude(&self.slew.axis_eci, antenna.as_ref());
        self.last_nav = self.nav.update(t, &self.chief, &self.deputy, &burns);
        self.last_nav_t_s = t;
    }

    fn record_row(&mut self) {
        let nd = self.nav.diagnostics();
        HistoryRow {
            t_s: self.t_s(),
            phase_index: self.phase_index as f64,
            chief_eci: self.chief,
            deputy_eci: self.deputy,
            rel_hill: self.rel_hill(),
            ref_hill: self.ref_hill,
            est_rel_hill: self.last_nav.rel_hill,
            u_cmd_hill: self.u_cmd_hill,
            axis_eci: self.slew.axis_eci,
            target_eci: self.slew.target_eci,
            tracking_error_m: self.tracking_error_m,
            dv_m_s: self.thruster.dv_m_s,
            mass_kg: self.thruster.mass_kg,
            thrusting: self.firing.is_some(),
            gps_available: nd.gps_available,
            nees: nd.nees,
            est_rel_pos_sigma_m: nd.rel_pos_sigma_m,
            est_err_rel_pos_eci: nd.rel_pos_error_m,
            est_err_rel_vel_eci: nd.rel_vel_error_m_s,
            residual_rel_pos_eci: nd.rel_pos_residual_m,
            est_sigma_rel_pos_eci: nd.rel_pos_sigma_eci_m,
            est_sigma_rel_vel_eci: nd.rel_vel_sigma_eci_m_s,
            est_chief_eci: self.last_nav.chief_eci,
            est_deputy_eci: self.last_nav.deputy_eci,
        }
        .push_to(&mut self.history);
    }

    /// Integrate one truth step, splitting at thruster switching times.
    fn integrate_step(&mut self) -> FfResult<()> {
        let t0 = self.t_s();
        let t1 = s_from_ticks(self.t + self.step);
        let tm = &self.cfg.truth_model;
        // Full truth: attitude and mass held over the step; slow forces sampled at its start.
        let truth = self.cfg.truth_world.as_ref().map(|w| {
            let (c, d) = pair_bodies(w, &self.chief, &self.slew.axis_eci, self.thruster.mass_kg);
            (w, c, d)
        });
        let mut surfaces = [None, None];
        if let (Some((w, c, d)), Some([sc, sd])) = (&truth, &mut self.truth_samplers) {
            let env = w.provider.at(t0);
            surfaces = [
                w.forces.start_step(sc, &env, t0, &self.chief, c),
                w.forces.start_step(sd, &env, t0, &self.deputy, d),
            ];
        }
        let zero = Vec3::zeros();
        let (mut on_start, mut on_end, mut accel_on) = (f64::INFINITY, f64::NEG_INFINITY, zero);
        if let Some(fi) = &self.firing {
            on_start = fi.start_s;
            on_end = fi.end_s;
            accel_on = fi.direction_eci
                * (self.cfg.thruster.thrust_n * fi.magnitude_factor / self.thruster.mass_kg);
        }
        let mut x = State12::zeros();
        x.fixed_rows_mut::<6>(0).copy_from(&self.chief);
        x.fixed_rows_mut::<6>(6).copy_from(&self.deputy);
        // Sub-intervals between the switching times inside (t0, t1); thrust is on in a
        // sub-interval when its midpoint lies in the firing.
        let mut cuts = [t0, t1, t1, t1];
        let mut n_cuts = 1;
        for e in [on_start, on_end] {
            if e > t0 && e < t1 {
                cuts[n_cuts] = e;
                n_cuts += 1;
            }
        }
        cuts[n_cuts] = t1;
        for k in 0..n_cuts {
            let (a, b) = (cuts[k], cuts[k + 1]);
            if b <= a {
                continue;
            }
            let mid = 0.5 * (a + b);
            let u = if mid > on_start && mid < on_end {
                accel_on
            } else {
                zero
            };
            x = match &truth {
                Some((world, chief, deputy)) => rk4_step(
                    &PairTruthRhs {
                        world,
                        chief: *chief,
                        deputy: *deputy,
                        u_deputy: u,
                        slow: self.truth_samplers.as_ref(),
                        surfaces,
                    },
                    a,
                    &x,
                    b - a,
                ),
                None => rk4_step(
                    &PairRhs {
                        model: tm,
                        u_deputy: u,
                    },
                    a,
                    &x,
                    b - a,
                ),
            };
        }
        let rule = StopRule::of_truth(&self.cfg.truth_model, self.cfg.truth_world.as_ref());
        for (body, k) in [("chief", 0), ("deputy", 6)] {
            rule.check(body, t1, &x.fixed_rows::<6>(k).into_owned())?;
        }
        self.chief = x.fixed_rows::<6>(0).into_owned();
        self.deputy = x.fixed_rows::<6>(6).into_owned();
        let mut torque_avg = Vec3::zeros();
        if let Some(fi) = self.firing {
            let a = on_start.max(t0);
            let b = on_end.min(t1);
            if b > a {
                // The rigid body steps once per truth step: the firing's torque averaged over it.
                torque_avg = fi.torque_body_n_m * ((b - a) / (t1 - t0));
                let nominal = fi.nominal_dir_eci
                    * (self.cfg.thruster.thrust_n * fi.known_factor / self.thruster.mass_kg);
                self.thruster.consume(b - a, fi.magnitude_factor);
                self.pending_burns.push(KnownBurn {
                    start_s: a,
                    duration_s: b - a,
                    accel_eci: nominal,
                    firing_duration_s: fi.end_s - fi.start_s,
                });
            }
            if on_end <= t1 {
                self.firing = None;
            }
        }
        if let Some(b) = self.body.as_mut() {
            // The attitude loop runs through firings too; the wheels take the nozzles' torque.
            b.external_torque_body_n_m = torque_avg;
            self.advance_body(t1 - t0);
        } else if self.firing.is_none() {
            // The axis is free to slew after a firing that ends inside the step.
            let free = if on_end > t0 && on_end < t1 {
                t1 - on_end
            } else {
                t1 - t0
            };
            self.slew.advance(free);
        }
        self.t += self.step;
        Ok(())
    }

    /// Refuse a segment of `ticks` above the step or record budget (crate::limits) before
    /// it runs, and reserve its history rows and its at most `firings` firings fallibly.
    fn reserve_segment(&mut self, duration_s: f64, ticks: i64, firings: usize) -> FfResult<()> {
        crate::limits::check_steps("duration_s", duration_s, ticks as f64 / self.step as f64)?;
        let rows = (ticks / self.record.period + 1) as usize;
        self.history.try_reserve("duration_s", duration_s, rows)?;
        self.firings.try_reserve("duration_s", duration_s, firings)
    }

    /// The thruster's totals now, to summarize a segment from.
    fn totals(&self) -> Totals {
        Totals::of(&self.thruster, self.firings.len())
    }

    /// Summary of the segment that started at tick `start` with totals `mark`.
    fn summary_since(&self, mark: &Totals, start: i64, rms_m: f64, max_m: f64) -> SegmentSummary {
        SegmentSummary::between(
            s_from_ticks(start),
            self.t_s(),
            mark,
            &self.totals(),
            rms_m,
            max_m,
        )
    }

    /// Fly one station-keeping formation.
    pub fn run_station_keeping(
        &mut self,
        seg: &FormationSegment,
        settle_s: f64,
    ) -> FfResult<SegmentSummary> {
        require_duration(seg.duration_s)?;
        validate_handoff_ratio(seg.handoff_saturation_ratio)?;
        let mu = self.cfg.truth_model.gravity.mu;
        let truth_tracker0 = ReferenceTracker::new(
            seg.formation,
            seg.reference,
            seg.d_m,
            seg.alpha_rad,
            &self.chief,
            mu,
            self.cfg.gnc_period_s,
        )?;
        if seg.start_on_reference {
            let x0 = truth_tracker0.state(&self.chief)?;
            self.deputy = eci_state_from_rel_hill_model(&self.cfg.truth_model, &self.chief, &x0);
            let t = self.t_s();
            self.nav.reset(t, &self.chief, &self.deputy);
            self.pending_burns.clear();
            self.navigate();
        }
        // The flight software's tracker starts from its estimate of the chief at the first
        // GNC tick (a fresh navigation update); the truth tracker (for the tracking-error
        // statistics only) from the true chief.
        let mut truth_tracker = truth_tracker0;
        let mut flight_tracker: Option<ReferenceTracker> = None;
        let start = self.t;
        let end = start + ticks_from_s("duration_s", seg.duration_s)?;
        // At most one firing per PWM period.
        let firings = ((end - start) / self.pwm_schedule.pwm.period + 1) as usize;
        self.reserve_segment(seg.duration_s, end - start, firings)?;
        let mut cycle = FionaCycle::new(self.pwm_schedule);
        let mark = self.totals();
        let (mut sq, mut n_err, mut max_err) = (0.0, 0usize, 0.0f64);
        let (mut handed_off, mut max_ratio) = (false, 0.0f64);
        while self.t < end {
            let local = self.t - start;
            if self.gnc.fires(local) {
                self.navigate();
                let local_s = s_from_ticks(local);
                let (c_est, d_est) = self.nav_states();
                let tracker: &ReferenceTracker = match flight_tracker.as_mut() {
                    Some(t) => {
                        t.update(local_s, &c_est)?;
                        t
                    }
                    None => flight_tracker.insert(ReferenceTracker::new(
                        seg.formation,
                        seg.reference,
                        seg.d_m,
                        seg.alpha_rad,
                        &c_est,
                        mu,
                        self.cfg.gnc_period_s,
                    )?),
                };
                self.ref_hill = tracker.state(&c_est)?;
                truth_tracker.update(local_s, &self.chief)?;
                let truth_ref = truth_tracker.state(&self.chief)?;
                let rel = self.rel_hill();
                self.tracking_error_m =
                    (rel.fixed_rows::<3>(0) - truth_ref.fixed_rows::<3>(0)).norm();
                if local_s >= settle_s {
                    sq += self.tracking_error_m.powi(2);
                    n_err += 1;
                    max_err = max_err.max(self.tracking_error_m);
                }
                let r = self.saturation_at_period_start(local).unwrap_or(0.0);
                max_ratio = max_ratio.max(r);
                if r > seg.handoff_saturation_ratio {
                    // The next segment starts at this tick with this navigation update.
                    (handed_off, self.nav_done_at) = (true, Some(self.t));
                    break;
                }
                cycle.on_gnc_tick(self, tracker, local, &c_est, &d_est)?;
                if self.record.fires(self.t) {
                    self.record_row();
                }
            }
            self.integrate_step()?;
        }
        let rms = if n_err > 0 {
            (sq / n_err as f64).sqrt()
        } else {
            f64::NAN
        };
        let mut s = self.summary_since(&mark, start, rms, max_err);
        s.handed_off = handed_off;
        s.max_saturation_ratio = max_ratio;
        Ok(s)
    }

    /// Fly planned burns (times from now) and coast until `duration_s`. The axis is
    /// re-targeted at each GNC tick to the next burn's Hill direction, also during a burn.
    pub fn run_maneuver(
        &mut self,
        burns: &[PlannedBurn],
        duration_s: f64,
    ) -> FfResult<SegmentSummary> {
        validate_burns(burns, duration_s)?;
        let start = self.t;
        let end = start + ticks_from_s("duration_s", duration_s)?;
        self.reserve_segment(duration_s, end - start, burns.len())?;
        let mark = self.totals();
        let mut next = 0usize;
        let start_ticks: Vec<i64> = burns.iter().map(|b| ticks_nearest(b.start_s)).collect();
        while self.t < end {
            let local = self.t - start;
            if self.gnc.fires(local) {
                self.navigate();
                let c_est = self.last_nav.chief_eci;
                // The rigid body holds a burn in progress (below); the kinematic axis does
                // not move during a firing, so its target may already be the next burn's.
                let holding = self.body.is_some() && self.firing.is_some();
                if let (Some(b), false) = (burns.get(next), holding) {
                    let dir = eci_from_hill(&c_est) * b.direction_hill.normalize();
                    self.retarget(&dir);
                    self.u_cmd_hill = b.direction_hill.normalize() * self.thruster.max_accel_m_s2();
                }
                self.tracking_error_m = 0.0;
                if self.record.fires(self.t) {
                    self.record_row();
                }
            }
            next = self.start_due_burns(burns, &start_ticks, next, start, end);
            self.integrate_step()?;
            // A long burn holds its Hill direction: the attitude loop re-points every step,
            // and the axis turns with the frame (n = 0.06 deg/s, far below the slew rate).
            let chief = self.chief;
            if self.body.is_some() {
                // The attitude loop holds the axis in the estimated chief's frame; the
                // thrust follows the body (advance_body).
                if let Some(a) = self.firing.as_ref().and_then(|f| f.axis_hill) {
                    self.slew.target_eci = eci_from_hill(&self.last_nav.chief_eci) * a;
                }
            } else if let Some(fi) = self.firing.as_mut() {
                if let Some(h) = fi.direction_hill {
                    fi.direction_eci = eci_from_hill(&chief) * h;
                }
                if let Some(a) = fi.axis_hill {
                    fi.nominal_dir_eci = eci_from_hill(&chief) * a;
                    self.slew.axis_eci = fi.nominal_dir_eci;
                }
            }
        }
        Ok(self.summary_since(&mark, start, f64::NAN, f64::NAN))
    }

    /// Coast (no thrust, no control) for `duration_s`, recording as usual.
    pub fn coast(&mut self, duration_s: f64) -> FfResult<SegmentSummary> {
        self.run_maneuver(&[], duration_s)
    }
}

#[cfg(test)]
#[path = "formation_sim_tests.rs"]
pub(crate) mod tests;
