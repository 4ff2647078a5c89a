//! The chief-deputy formation simulation: truth propagation, the FIONA flight loop
//! (navigation, reference, LQR, PWM, attitude prediction) and planned maneuvers.
//!
//! Rate groups on integer ticks: truth integration every `step_s`, GNC every
//! `gnc_period_s`, PWM periods every `pwm.period_s` counted from each segment start.
//! A PWM period: at its start the command is planned (with prediction: the onboard
//! propagator runs the estimated states open loop to the thrust-window start and the
//! attitude target is the command direction there; re-targeted every GNC tick while
//! slewing); at the window start the thruster fires for the PWM on-time along the axis
//! as actually pointed. Without prediction the command of the period start is flown
//! unchanged at the window start.

use super::formation_config::{FormationConfig, FormationSegment, PlannedBurn, SegmentSummary};
use super::recorder::Recorder;
use super::rng::{stream, Component};
use super::ticks::{s_from_ticks, ticks_from_s, RateGroup};
use crate::actuators::{on_time_s, SlewModel, Thruster};
use crate::control::saturation::{
    limit_keeping_direction, pwm_authority_m_s2, saturation_ratio, validate_handoff_ratio,
};
use crate::error::{FfError, FfResult};
use crate::frames::eci_from_hill;
use crate::frames::hill_perturbed::{eci_state_from_rel_hill_model, rel_state_hill_model};
use crate::guidance::ReferenceTracker;
use crate::integrators::rk4_step;
use crate::nav::{KnownBurn, NavEstimate, Navigator, PerfectNavigation};
use crate::{State6, Vec3};
use nalgebra::SVector;
use rand_pcg::Pcg64Mcg;

type State12 = SVector<f64, 12>;

/// Columns of the time history, one row per record tick.
pub const HISTORY_COLUMNS: [&str; 75] = [
    "t_s",
    "phase_index",
    "chief_pos_eci_x_m",
    "chief_pos_eci_y_m",
    "chief_pos_eci_z_m",
    "chief_vel_eci_x_m_s",
    "chief_vel_eci_y_m_s",
    "chief_vel_eci_z_m_s",
    "deputy_pos_eci_x_m",
    "deputy_pos_eci_y_m",
    "deputy_pos_eci_z_m",
    "deputy_vel_eci_x_m_s",
    "deputy_vel_eci_y_m_s",
    "deputy_vel_eci_z_m_s",
    "rel_pos_hill_x_m",
    "rel_pos_hill_y_m",
    "rel_pos_hill_z_m",
    "rel_vel_hill_x_m_s",
    "rel_vel_hill_y_m_s",
    "rel_vel_hill_z_m_s",
    "ref_pos_hill_x_m",
    "ref_pos_hill_y_m",
    "ref_pos_hill_z_m",
    "ref_vel_hill_x_m_s",
    "ref_vel_hill_y_m_s",
    "ref_vel_hill_z_m_s",
    "est_rel_pos_hill_x_m",
    "est_rel_pos_hill_y_m",
    "est_rel_pos_hill_z_m",
    "est_rel_vel_hill_x_m_s",
    "est_rel_vel_hill_y_m_s",
    "est_rel_vel_hill_z_m_s",
    "u_cmd_hill_x_m_s2",
    "u_cmd_hill_y_m_s2",
    "u_cmd_hill_z_m_s2",
    "axis_eci_x",
    "axis_eci_y",
    "axis_eci_z",
    "target_eci_x",
    "target_eci_y",
    "target_eci_z",
    "tracking_error_m",
    "dv_m_s",
    "mass_kg",
    "thrusting",
    "gps_available",
    "nees",
    "est_rel_pos_sigma_m",
    "est_err_rel_pos_eci_x_m",
    "est_err_rel_pos_eci_y_m",
    "est_err_rel_pos_eci_z_m",
    "est_err_rel_vel_eci_x_m_s",
    "est_err_rel_vel_eci_y_m_s",
    "est_err_rel_vel_eci_z_m_s",
    "residual_rel_pos_eci_x_m",
    "residual_rel_pos_eci_y_m",
    "residual_rel_pos_eci_z_m",
    "est_sigma_rel_pos_eci_x_m",
    "est_sigma_rel_pos_eci_y_m",
    "est_sigma_rel_pos_eci_z_m",
    "est_sigma_rel_vel_eci_x_m_s",
    "est_sigma_rel_vel_eci_y_m_s",
    "est_sigma_rel_vel_eci_z_m_s",
    "est_chief_pos_eci_x_m",
    "est_chief_pos_eci_y_m",
    "est_chief_pos_eci_z_m",
    "est_chief_vel_eci_x_m_s",
    "est_chief_vel_eci_y_m_s",
    "est_chief_vel_eci_z_m_s",
    "est_deputy_pos_eci_x_m",
    "est_deputy_pos_eci_y_m",
    "est_deputy_pos_eci_z_m",
    "est_deputy_vel_eci_x_m_s",
    "est_deputy_vel_eci_y_m_s",
    "est_deputy_vel_eci_z_m_s",
];

/// Columns of the firing log, one row per firing.
pub const FIRING_COLUMNS: [&str; 9] = [
    "t_start_s",
    "on_time_s",
    "phase_index",
    "dir_eci_x",
    "dir_eci_y",
    "dir_eci_z",
    "cmd_hill_x_m_s2",
    "cmd_hill_y_m_s2",
    "cmd_hill_z_m_s2",
];

#[derive(Debug, Clone, Copy)]
struct ActiveFiring {
    start_s: f64,
    end_s: f64,
    magnitude_factor: f64,
    direction_eci: Vec3,
    /// Maneuver burns hold this direction in the Hill frame (errors included).
    direction_hill: Option<Vec3>,
    /// The direction the flight software believes it thrusts along: the thrust axis as
    /// the attitude determination knows it, without the thruster's own misalignment and
    /// magnitude errors; with the nominal thrust it is all the filter knows of a burn.
    nominal_dir_eci: Vec3,
}

/// Chief and deputy stacked in one 12-state, the deputy with a constant thrust
/// acceleration; a struct rather than a closure so RK4 inlines the force model.
struct PairRhs<'a> {
    model: &'a crate::dynamics::ForceModel,
    u_deputy: Vec3,
}

impl crate::integrators::rk4::Rhs<12> for PairRhs<'_> {
    #[inline(always)]
    fn eval(&self, _t: f64, x: &State12) -> State12 {
        let c = x.fixed_rows::<6>(0).into_owned();
        let d = x.fixed_rows::<6>(6).into_owned();
        let dc = self.model.derivative(&c, &Vec3::zeros());
        let dd = self.model.derivative(&d, &self.u_deputy);
        let mut out = State12::zeros();
        out.fixed_rows_mut::<6>(0).copy_from(&dc);
        out.fixed_rows_mut::<6>(6).copy_from(&dd);
        out
    }
}

pub struct FormationSim {
    pub cfg: FormationConfig,
    /// Current time [ticks].
    t: i64,
    step: i64,
    gnc: RateGroup,
    record: RateGroup,
    pub chief: State6,
    pub deputy: State6,
    pub thruster: Thruster,
    slew: SlewModel,
    nav: Box<dyn Navigator>,
    thrust_rng: Pcg64Mcg,
    pub history: Recorder,
    pub firings: Recorder,
    firing: Option<ActiveFiring>,
    /// Burns applied since the last navigation update, for the filter's time update.
    pending_burns: Vec<KnownBurn>,
    last_nav_t_s: f64,
    last_nav: NavEstimate,
    u_cmd_hill: Vec3,
    ref_hill: State6,
    tracking_error_m: f64,
    phase_index: usize,
    /// A navigation update already made at this tick (a segment handed off after it).
    nav_done_at: Option<i64>,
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
        crate::propagation::validate_state(
            "chief0",
            &chief0,
            cfg.truth_model.gravity.radius_m - 30e3,
        )?;
        crate::propagation::validate_state(
            "deputy0",
            &deputy0,
            cfg.truth_model.gravity.radius_m - 30e3,
        )?;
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
        let ws = ticks_from_s(
            "thrust window start (pwm_period_s - thrust_window_s)",
            cfg.pwm.window_start_s().max(1e-6),
        )?;
        if cfg.pwm.window_start_s() > 0.0 && ws % gnc.period != 0 {
            return Err(FfError::invalid(
                "thrust_window_s",
                cfg.pwm.thrust_window_s,
                "pwm_period_s - thrust_window_s must be a whole multiple of gnc_period_s",
            ));
        }
        let thruster = Thruster::new(cfg.thruster.clone())?;
        let r = rel_state_hill_model(&cfg.truth_model, &chief0, &deputy0);
        let axis0 = eci_from_hill(&chief0) * Vec3::new(-1.0, 0.0, 0.0).normalize();
        let slew = SlewModel::new(cfg.slew_rate_rad_s, axis0)?;
        let last_nav = nav.update(0.0, &chief0, &deputy0, &[]);
        let thrust_rng = stream(cfg.seed, cfg.run, Component::ThrustErrors as u64);
        Ok(FormationSim {
            cfg,
            t: 0,
            step,
            gnc,
            record,
            chief: chief0,
            deputy: deputy0,
            thruster,
            slew,
            nav,
            thrust_rng,
            history: Recorder::new(&HISTORY_COLUMNS),
            firings: Recorder::new(&FIRING_COLUMNS),
            firing: None,
            pending_burns: Vec::new(),
            last_nav_t_s: 0.0,
            last_nav,
            u_cmd_hill: Vec3::zeros(),
            ref_hill: r,
            tracking_error_m: 0.0,
            phase_index: 0,
            nav_done_at: None,
        })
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
    }

    /// Point at a new target; a large slew is reported to the navigation (GPS lock).
    fn retarget(&mut self, dir: &Vec3) {
        let before = self.slew.target_eci;
        self.slew.set_target(dir);
        let ang = crate::actuators::attitude::angle_between(&before, &self.slew.target_eci);
        if ang > 0.0 {
            let t = self.t_s();
            self.nav.notify_slew(t, ang, self.cfg.slew_rate_rad_s);
        }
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
        self.last_nav = self.nav.update(t, &self.chief, &self.deputy, &burns);
        self.last_nav_t_s = t;
    }

    fn record_row(&mut self) {
        let rel = self.rel_hill();
        let c = &self.chief;
        let d = &self.deputy;
        let e = &self.last_nav.rel_hill;
        let a = self.slew.axis_eci;
        let g = self.slew.target_eci;
        let u = self.u_cmd_hill;
        let r = self.ref_hill;
        let nd = self.nav.diagnostics();
        let (ec, ed) = (self.last_nav.chief_eci, self.last_nav.deputy_eci);
        let row = [
            self.t_s(),
            self.phase_index as f64,
            c[0],
            c[1],
            c[2],
            c[3],
            c[4],
            c[5],
            d[0],
            d[1],
            d[2],
            d[3],
            d[4],
            d[5],
            rel[0],
            rel[1],
            rel[2],
            rel[3],
            rel[4],
            rel[5],
            r[0],
            r[1],
            r[2],
            r[3],
            r[4],
            r[5],
            e[0],
            e[1],
            e[2],
            e[3],
            e[4],
            e[5],
            u[0],
            u[1],
            u[2],
            a[0],
            a[1],
            a[2],
            g[0],
            g[1],
            g[2],
            self.tracking_error_m,
            self.thruster.dv_m_s,
            self.thruster.mass_kg,
            if self.firing.is_some() { 1.0 } else { 0.0 },
            if nd.gps_available { 1.0 } else { 0.0 },
            nd.nees,
            nd.rel_pos_sigma_m,
            nd.rel_pos_error_m[0],
            nd.rel_pos_error_m[1],
            nd.rel_pos_error_m[2],
            nd.rel_vel_error_m_s[0],
            nd.rel_vel_error_m_s[1],
            nd.rel_vel_error_m_s[2],
            nd.rel_pos_residual_m[0],
            nd.rel_pos_residual_m[1],
            nd.rel_pos_residual_m[2],
            nd.rel_pos_sigma_eci_m[0],
            nd.rel_pos_sigma_eci_m[1],
            nd.rel_pos_sigma_eci_m[2],
            nd.rel_vel_sigma_eci_m_s[0],
            nd.rel_vel_sigma_eci_m_s[1],
            nd.rel_vel_sigma_eci_m_s[2],
            ec[0],
            ec[1],
            ec[2],
            ec[3],
            ec[4],
            ec[5],
            ed[0],
            ed[1],
            ed[2],
            ed[3],
            ed[4],
            ed[5],
        ];
        self.history.push(&row);
    }

    /// Start a firing now for `on_time` along the current axis (with errors), limited by
    /// the propellant left.
    fn start_firing(&mut self, on_time: f64, cmd_hill: &Vec3) {
        let f = self
            .thruster
            .draw_firing(&self.slew.axis_eci, &mut self.thrust_rng);
        let dur = on_time.min(self.thruster.burn_time_left_s(f.magnitude_factor));
        if dur <= 0.0 {
            return;
        }
        let t = self.t_s();
        let nominal = self.slew.axis_eci;
        self.firing = Some(ActiveFiring {
            start_s: t,
            end_s: t + dur,
            magnitude_factor: f.magnitude_factor,
            direction_eci: f.direction_eci,
            direction_hill: None,
            nominal_dir_eci: nominal,
        });
        let dvec = f.direction_eci;
        self.firings.push(&[
            t,
            dur,
            self.phase_index as f64,
            dvec[0],
            dvec[1],
            dvec[2],
            cmd_hill[0],
            cmd_hill[1],
            cmd_hill[2],
        ]);
    }

    /// Integrate one truth step, splitting at thruster switching times.
    fn integrate_step(&mut self) -> FfResult<()> {
        let t0 = self.t_s();
        let t1 = s_from_ticks(self.t + self.step);
        let tm = &self.cfg.truth_model;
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
            x = rk4_step(
                &PairRhs {
                    model: tm,
                    u_deputy: u,
                },
                a,
                &x,
                b - a,
            );
        }
        if !x.iter().all(|v| v.is_finite()) {
            return Err(FfError::NumericalBlowup {
                t_s: t0,
                state: format!("{:?}", self.deputy.as_slice()),
            });
        }
        self.chief = x.fixed_rows::<6>(0).into_owned();
        self.deputy = x.fixed_rows::<6>(6).into_owned();
        let floor = self.cfg.truth_model.gravity.radius_m - 30e3;
        for (body, s) in [("chief", &self.chief), ("deputy", &self.deputy)] {
            let r = Vec3::new(s[0], s[1], s[2]).norm();
            if r < floor {
                return Err(FfError::Impact {
                    t_s: t1,
                    body: body.into(),
                    radius_m: r,
                });
            }
        }
        if let Some(fi) = self.firing {
            let a = on_start.max(t0);
            let b = on_end.min(t1);
            if b > a {
                let nominal =
                    fi.nominal_dir_eci * (self.cfg.thruster.thrust_n / self.thruster.mass_kg);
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
        if self.firing.is_none() {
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

    /// Open-loop onboard prediction of (chief, deputy) by `horizon_s` (no thrust).
    fn predict(&self, chief: &State6, deputy: &State6, horizon_s: f64) -> (State6, State6) {
        if horizon_s <= 0.0 {
            return (*chief, *deputy);
        }
        let m = &self.cfg.onboard_model;
        let zero = Vec3::zeros();
        let f = |_t: f64, x: &State6| m.derivative(x, &zero);
        let n = (horizon_s / self.cfg.prediction_step_s).ceil().max(1.0) as usize;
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
        let rel = rel_state_hill_model(&self.cfg.onboard_model, chief, deputy);
        let xref = tracker.state(chief)?;
        // What the PWM can realize, in the LQR's direction (the on-time is the same).
        let u = limit_keeping_direction(&self.cfg.lqr.command(&rel, &xref), self.authority());
        let dir = if u.norm() > 0.0 {
            eci_from_hill(chief) * u.normalize()
        } else {
            self.slew.target_eci
        };
        Ok((u, dir, xref))
    }

    /// PWM authority at the deputy's current mass [m/s^2].
    fn authority(&self) -> f64 {
        pwm_authority_m_s2(self.thruster.max_accel_m_s2(), &self.cfg.pwm)
    }

    /// The control state of eq. 21: what the navigation hands the controller, with the
    /// estimated chief as the Hill-frame origin.
    fn nav_states(&self) -> (State6, State6) {
        let c = self.last_nav.chief_eci;
        (
            c,
            eci_state_from_rel_hill_model(&self.cfg.onboard_model, &c, &self.last_nav.rel_hill),
        )
    }

    /// The thruster's totals now, to summarize a segment from.
    fn mark(&self) -> (f64, f64, f64, usize) {
        (
            self.thruster.dv_m_s,
            self.thruster.mass_kg,
            self.thruster.on_time_total_s,
            self.firings.len(),
        )
    }

    /// Summary of the segment that started at tick `start` with totals `mark`.
    fn summary_since(
        &self,
        mark: &(f64, f64, f64, usize),
        start: i64,
        rms_m: f64,
        max_m: f64,
    ) -> SegmentSummary {
        SegmentSummary {
            start_s: s_from_ticks(start),
            end_s: self.t_s(),
            dv_m_s: self.thruster.dv_m_s - mark.0,
            propellant_kg: mark.1 - self.thruster.mass_kg,
            on_time_s: self.thruster.on_time_total_s - mark.2,
            rms_tracking_error_m: rms_m,
            max_tracking_error_m: max_m,
            firings: self.firings.len() - mark.3,
            ..Default::default()
        }
    }

    /// Fly one station-keeping formation.
    pub fn run_station_keeping(
        &mut self,
        seg: &FormationSegment,
        settle_s: f64,
    ) -> FfResult<SegmentSummary> {
        if !(seg.duration_s.is_finite() && seg.duration_s > 0.0) {
            return Err(FfError::invalid(
                "duration_s",
                seg.duration_s,
                "must be a finite duration > 0 s",
            ));
        }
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
        let pwm = RateGroup::new("pwm_period_s", self.cfg.pwm.period_s)?;
        let window = ticks_from_s("pwm window", self.cfg.pwm.window_start_s().max(1e-6))?;
        let window = if self.cfg.pwm.window_start_s() > 0.0 {
            window
        } else {
            0
        };
        let mark = self.mark();
        let (mut sq, mut n_err, mut max_err) = (0.0, 0usize, 0.0f64);
        let mut planned: Option<(f64, Vec3)> = None;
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
                let in_period = local - pwm.period_start(local);
                if in_period == 0 && self.firing.is_none() {
                    let (rel, r) = (self.last_nav.rel_hill, self.ref_hill);
                    let ratio = saturation_ratio(&self.cfg.lqr.command(&rel, &r), self.authority());
                    max_ratio = max_ratio.max(ratio);
                    if ratio > seg.handoff_saturation_ratio {
                        // The next segment starts at this tick with this navigation update.
                        handed_off = true;
                        self.nav_done_at = Some(self.t);
                        break;
                    }
                }
                if in_period < window && self.firing.is_none() {
                    // Plan (period start) or re-target (while slewing).
                    let horizon = if self.cfg.attitude_prediction {
                        s_from_ticks(window - in_period)
                    } else {
                        0.0
                    };
                    if in_period == 0 || self.cfg.attitude_prediction {
                        let (cp, dp) = self.predict(&c_est, &d_est, horizon);
                        let (u, dir, _xref) = self.command(tracker, &cp, &dp)?;
                        self.retarget(&dir);
                        self.u_cmd_hill = u;
                        if in_period == 0 && !self.cfg.attitude_prediction {
                            let t_on =
                                on_time_s(u.norm(), self.thruster.max_accel_m_s2(), &self.cfg.pwm);
                            planned = Some((t_on, u));
                        }
                    }
                }
                if in_period == window && self.firing.is_none() {
                    let (t_on, u) = if self.cfg.attitude_prediction {
                        let (u, _dir, _xref) = self.command(tracker, &c_est, &d_est)?;
                        self.u_cmd_hill = u;
                        (
                            on_time_s(u.norm(), self.thruster.max_accel_m_s2(), &self.cfg.pwm),
                            u,
                        )
                    } else {
                        planned.take().unwrap_or((0.0, Vec3::zeros()))
                    };
                    if t_on > 0.0 {
                        self.start_firing(t_on, &u);
                    }
                }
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
        if !(duration_s.is_finite() && duration_s > 0.0) {
            return Err(FfError::invalid(
                "duration_s",
                duration_s,
                "must be a finite duration > 0 s",
            ));
        }
        for (k, b) in burns.iter().enumerate() {
            if !(b.start_s >= 0.0 && b.duration_s >= 0.0 && b.start_s + b.duration_s <= duration_s)
            {
                return Err(FfError::invalid(
                    &format!("burns[{k}]"),
                    format!("start {} s, on-time {} s", b.start_s, b.duration_s),
                    &format!("must start at >= 0 s and end by the maneuver end ({duration_s} s)"),
                ));
            }
            if !(b.direction_hill.norm() > 0.0 && b.direction_hill.iter().all(|v| v.is_finite())) {
                return Err(FfError::invalid(
                    &format!("burns[{k}].direction_hill"),
                    format!("{:?}", b.direction_hill.as_slice()),
                    "must be a finite non-zero vector",
                ));
            }
        }
        let start = self.t;
        let end = start + ticks_from_s("duration_s", duration_s)?;
        let mark = self.mark();
        let mut next = 0usize;
        let start_ticks: Vec<i64> = burns
            .iter()
            .map(|b| (b.start_s * 1e9).round() as i64)
            .collect();
        while self.t < end {
            let local = self.t - start;
            if self.gnc.fires(local) {
                self.navigate();
                let c_est = self.last_nav.chief_eci;
                if let Some(b) = burns.get(next) {
                    let dir = eci_from_hill(&c_est) * b.direction_hill.normalize();
                    self.retarget(&dir);
                    self.u_cmd_hill = b.direction_hill.normalize() * self.thruster.max_accel_m_s2();
                }
                self.tracking_error_m = 0.0;
                if self.record.fires(self.t) {
                    self.record_row();
                }
            }
            // Burns start exactly at their time, which need not be a step boundary.
            while next < burns.len()
                && start_ticks[next] < local + self.step
                && self.firing.is_none()
            {
                let b = burns[next];
                if b.duration_s > 0.0 {
                    let c_est = self.last_nav.chief_eci;
                    self.slew
                        .set_target(&(eci_from_hill(&c_est) * b.direction_hill.normalize()));
                    let f = self
                        .thruster
                        .draw_firing(&self.slew.target_eci, &mut self.thrust_rng);
                    let dur = b
                        .duration_s
                        .min(self.thruster.burn_time_left_s(f.magnitude_factor));
                    let ts = s_from_ticks(start) + b.start_s;
                    // The attitude loop holds the planned Hill direction (with the firing's
                    // errors) in the frame it pointed with, so the held direction does not
                    // depend on how old the last navigation fix is; the thrust then acts
                    // along it in the true frame from the first step on.
                    let dir_hill = crate::frames::hill_from_eci(&c_est) * f.direction_eci;
                    let dir_eci = eci_from_hill(&self.chief) * dir_hill;
                    let nominal = self.slew.axis_eci;
                    self.firing = Some(ActiveFiring {
                        start_s: ts,
                        end_s: ts + dur,
                        magnitude_factor: f.magnitude_factor,
                        direction_eci: dir_eci,
                        direction_hill: Some(dir_hill),
                        nominal_dir_eci: nominal,
                    });
                    let d = dir_eci;
                    let h = b.direction_hill;
                    self.firings.push(&[
                        ts,
                        dur,
                        self.phase_index as f64,
                        d[0],
                        d[1],
                        d[2],
                        h[0],
                        h[1],
                        h[2],
                    ]);
                }
                next += 1;
            }
            self.integrate_step()?;
            // A long burn holds its Hill direction: the attitude loop re-points every step.
            let chief = self.chief;
            if let Some(fi) = self.firing.as_mut() {
                if let Some(h) = fi.direction_hill {
                    fi.direction_eci = eci_from_hill(&chief) * h;
                }
                if let Some(b) = burns.get(next.saturating_sub(1)) {
                    fi.nominal_dir_eci = eci_from_hill(&chief) * b.direction_hill.normalize();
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
mod tests {
    use super::*;
    use crate::actuators::{PwmSettings, ThrusterSettings};
    use crate::astro::kepler::KeplerElements;
    use crate::control::Lqr;
    use crate::dynamics::{ForceModel, Gravity};

    fn config() -> FormationConfig {
        let fm = ForceModel::new(Gravity::egm2008(2).unwrap(), None);
        FormationConfig {
            truth_model: fm.clone(),
            onboard_model: fm,
            step_s: 1.0,
            gnc_period_s: 5.0,
            prediction_step_s: 25.0,
            pwm: PwmSettings {
                period_s: 65.0,
                thrust_window_s: 15.0,
                min_on_time_s: 0.0,
            },
            thruster: ThrusterSettings {
                thrust_n: 0.005,
                isp_s: 35.0,
                wet_mass_kg: 7.0,
                propellant_kg: 0.28,
                magnitude_sigma: 0.0,
                direction_sigma_rad: 0.0,
            },
            slew_rate_rad_s: 0.05,
            attitude_prediction: true,
            lqr: Lqr::from_row_major(&[0.0; 18]).unwrap(),
            record_period_s: 5.0,
            seed: 1,
            run: 0,
        }
    }

    /// A chief on a suborbital trajectory stops the run with an impact error at the time
    /// it crosses the surface, and the records up to then are kept.
    #[test]
    fn impact_stops_the_run_and_keeps_the_records() {
        let g = Gravity::egm2008(2).unwrap();
        // Perigee 100 km below the floor: a = R + 50 km, e such that rp = R - 130 km.
        let ra = g.radius_m + 200e3;
        let rp = g.radius_m - 130e3;
        let el = KeplerElements {
            a_m: 0.5 * (ra + rp),
            e: (ra - rp) / (ra + rp),
            inc: 0.5,
            raan: 0.0,
            argp: 0.0,
            nu: std::f64::consts::PI,
        };
        let c0 = el.to_cartesian(g.mu);
        let mut sim = FormationSim::new(config(), c0, c0).unwrap();
        let err = sim.coast(4000.0).unwrap_err();
        match err {
            FfError::Impact { t_s, radius_m, .. } => {
                assert!(
                    radius_m < g.radius_m - 30e3 && t_s > 100.0 && t_s < 4000.0,
                    "{t_s} {radius_m}"
                );
                assert!(sim.history.len() as f64 >= (t_s / 5.0).floor());
            }
            other => panic!("expected an impact, got {other:?}"),
        }
    }
}
