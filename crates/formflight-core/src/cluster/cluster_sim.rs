//! The cluster simulation: truth orbits by RK4, sensing and planning every guidance
//! period, impulses applied at the planning instants.
//!
//! All chasers sense at the same instant, then all impulses are applied together, so
//! the result does not depend on the order of the satellites. The smallest distance
//! between any two satellites is checked at every truth step.

use super::cluster_config::{ClusterConfig, ContinuationAnchor, GuidanceMode, TargetVelocity};
use super::cluster_guidance::{ChaserGuidance, GuidanceParams};
use super::cluster_sensors::{GpsSensor, RelativePositionSensor};
use super::cluster_truth::ClusterTruth;
use super::failure_monitor::{FailureMonitor, MonitorParams};
use super::formation_keeping::{FormationKeeper, KeepingParams};
use super::fuel_aware::{FuelAwareParams, Phase, PlanContext, RendezvousChaser};
use super::natural_formation::FormationDesign;
use super::onboard_model::OnboardModel;
use super::potential_field::FieldConstants;
use crate::dynamics::{Atmosphere, Drag, ForceModel, ForceRhs, Gravity, TruthWorld};
use crate::error::{FfError, FfResult};
use crate::frames::{eci_from_hill, hill_from_eci};
use crate::integrators::rk4_step;
use crate::sim::ticks::{s_from_ticks, RateGroup};
use crate::stop_rule::StopRule;
use crate::{State6, Vec3};

/// A chaser that stops maneuvering (the paper's conclusion).
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// Index of the failing satellite (not the lead).
    pub satellite: usize,
    /// Time from which it no longer maneuvers [s].
    pub t_s: f64,
    /// One last impulse at the failure, in its own Hill frame [m/s].
    pub dv_hill_m_s: Vec3,
    /// Its ballistic coefficient from the failure on (a deployed panel) [kg/m^2].
    pub ballistic_coeff_kg_m2: Option<f64>,
}

/// The formation held under `guidance.mode = "hold"`.
#[derive(Debug, Clone, PartialEq)]
pub struct HeldFormation {
    pub design: FormationDesign,
    pub keeping: KeepingParams,
}

/// A resolved cluster scenario, ready to run (built by `ClusterConfig::build`).
#[derive(Debug, Clone)]
pub struct ClusterSim {
    /// Initial ECI states of all satellites [m, m/s].
    pub initial_states_eci: Vec<State6>,
    pub names: Vec<String>,
    /// Index of the lead (flies its orbit, never maneuvers).
    pub lead: usize,
    /// Co-planar guidance (field and targets in the chaser's orbit plane).
    pub planar: bool,
    pub constants: FieldConstants,
    pub continuation_ratio: f64,
    pub continuation_anchor: ContinuationAnchor,
    pub max_step_m: f64,
    /// CW transfer time t_f [s] (the shortest one when an approach-speed limit is set).
    pub transfer_time_s: f64,
    pub max_approach_speed_m_s: Option<f64>,
    /// Re-planning period [s].
    pub guidance_period_s: f64,
    pub duration_s: f64,
    /// RK4 step of the truth orbits [s]; divides the guidance period.
    pub truth_step_s: f64,
    pub target_velocity: TargetVelocity,
    pub gravity: Gravity,
    pub gps_pos_sigma_m: f64,
    pub gps_vel_sigma_m_s: f64,
    pub rel_pos_sigma_m: f64,
    pub sensing_range_m: Option<f64>,
    pub seed: u64,
    pub failure: Option<Failure>,
    pub guard_bound_m: Option<f64>,
    /// Drag in the truth: each satellite's ballistic coefficient [kg/m^2]; None = no drag.
    pub ballistic_coeffs_kg_m2: Option<Vec<f64>>,
    /// The residual check of the other members (`failure_monitor.rs`); None = off.
    pub monitor: Option<MonitorParams>,
    pub mode: GuidanceMode,
    pub fuel_aware: FuelAwareParams,
    /// The fuel-aware chasers' onboard model.
    pub onboard: OnboardModel,
    pub formation: Option<HeldFormation>,
    /// The `[truth]` world every satellite flies (`cluster_truth.rs`); None: `gravity`
    /// and the drag of `ballistic_coeffs_kg_m2`.
    pub truth_world: Option<TruthWorld>,
}

/// Time histories, one row per planning instant (plus the final time).
#[derive(Debug, Clone, Default)]
pub struct ClusterResults {
    /// [s]
    pub t_s: Vec<f64>,
    /// ECI states per row and satellite [m, m/s] (before that row's impulses).
    pub states: Vec<Vec<State6>>,
    /// Impulse applied per row and satellite [m/s, ECI].
    pub dv_eci: Vec<Vec<Vec3>>,
    /// Cumulative |dv| per row and satellite, including that row's impulse [m/s].
    pub dv_cum_m_s: Vec<Vec<f64>>,
    /// Intermediate target relative to the satellite [m, ECI] (zero for non-planners).
    pub step_eci: Vec<Vec<Vec3>>,
    /// Field peak relative to the satellite [m, ECI].
    pub peak_eci: Vec<Vec<Vec3>>,
    /// Working spacing [m] (0 for non-planners).
    pub working_spacing_m: Vec<Vec<f64>>,
    /// Satellites each planner leaves out of its field (guard, or excluded by the monitor), per row.
    pub ignored_count: Vec<Vec<usize>>,
    /// Guidance phase per row and satellite: 0 gather, 1 wait, 2 coast (fuel-aware
    /// rendezvous), 3 field (the paper's mode always; the lead and a failed chaser too),
    /// 4 hold (station keeping of a formation).
    pub phase: Vec<Vec<u8>>,
    /// Planned two-impulse cost of each satellite's rendezvous [m/s] (0 without one).
    pub planned_dv_m_s: Vec<f64>,
    /// Time each satellite reached its slot at the end of its planned rendezvous [s]
    /// (None: no plan, or handed to the field before the arrival).
    pub arrived_t_s: Vec<Option<f64>>,
    /// Re-plans of each satellite's rendezvous after its first plan (hold: corrections).
    pub replans: Vec<usize>,
    /// Hold: corrections vetoed by the collision-risk check, per satellite.
    pub safety_vetoes: Vec<usize>,
    /// Smallest distance between any two satellites over the run [m], its time, the pair.
    pub min_distance_m: f64,
    pub min_distance_t_s: f64,
    pub min_distance_pair: (usize, usize),
    /// Why the run stopped early, if it did (what was recorded is kept).
    pub error: Option<FfError>,
}

fn pos(s: &State6) -> Vec3 {
    Vec3::new(s[0], s[1], s[2])
}

fn closest_pair(states: &[State6]) -> (f64, usize, usize) {
    let mut best = (f64::INFINITY, 0, 0);
    for i in 0..states.len() {
        for j in i + 1..states.len() {
            let d = (pos(&states[i]) - pos(&states[j])).norm();
            if d < best.0 {
                best = (d, i, j);
            }
        }
    }
    best
}

/// Build `cfg` for run seed `seed` and run it.
pub fn run_cluster(cfg: &ClusterConfig, seed: u64) -> FfResult<ClusterResults> {
    cfg.build(seed)?.run()
}

impl ClusterSim {
    /// Run the simulation; a mid-run stop is kept in `error` with the history so far.
    pub fn run(&self) -> FfResult<ClusterResults> {
        let cfg = self;
        let n = cfg.initial_states_eci.len();
        let replan = RateGroup::new("replan_s", cfg.guidance_period_s)?;
        let step = RateGroup::new("dynamics.step_s", cfg.truth_step_s)?;
        let steps_per_cycle = (replan.period / step.period) as usize;
        let model = |b: Option<f64>| -> FfResult<ForceModel> {
            let drag = match b {
                Some(b) => Some(Drag::new(b, Atmosphere::Vallado, cfg.gravity.radius_m)?),
                None => None,
            };
            Ok(ForceModel::new(cfg.gravity.clone(), drag))
        };
        let mut fms = (0..n)
            .map(|i| model(cfg.ballistic_coeffs_kg_m2.as_ref().map(|b| b[i])))
            .collect::<FfResult<Vec<_>>>()?;
        let mut monitors = vec![FailureMonitor::new(n); n];
        let params = GuidanceParams {
            lead: cfg.lead,
            planar: cfg.planar,
            constants: cfg.constants,
            continuation_ratio: cfg.continuation_ratio,
            continuation_anchor: cfg.continuation_anchor,
            max_step_m: cfg.max_step_m,
            transfer_time_s: cfg.transfer_time_s,
            max_approach_speed_m_s: cfg.max_approach_speed_m_s,
            guidance_period_s: cfg.guidance_period_s,
            target_velocity: cfg.target_velocity,
            guard_bound_m: cfg.guard_bound_m,
            mu: cfg.gravity.mu,
        };
        let ctx = PlanContext {
            lead: cfg.lead,
            model: cfg.onboard.clone(),
            spacing_m: cfg.constants.spacing_m,
            keep_out_m: cfg.constants.keep_out_m,
            planar: cfg.planar,
            guidance_period_s: cfg.guidance_period_s,
            duration_s: cfg.duration_s,
            // A transfer arc must not pass below the surface.
            min_radius_m: cfg.gravity.radius_m,
            gps_pos_sigma_m: cfg.gps_pos_sigma_m,
            gps_vel_sigma_m_s: cfg.gps_vel_sigma_m_s,
            rel_pos_sigma_m: cfg.rel_pos_sigma_m,
        };
        let mut gps = Vec::with_capacity(n);
        let mut rel = Vec::with_capacity(n);
        let mut guid = Vec::with_capacity(n);
        let mut rdv = vec![RendezvousChaser::new(); n];
        for i in 0..n {
            gps.push(GpsSensor::new(
                cfg.gps_pos_sigma_m,
                cfg.gps_vel_sigma_m_s,
                cfg.seed,
                i,
            )?);
            rel.push(RelativePositionSensor::new(
                cfg.rel_pos_sigma_m,
                cfg.sensing_range_m,
                cfg.seed,
                i,
            )?);
            guid.push(ChaserGuidance::new(i, n));
        }
        let mut keepers = vec![FormationKeeper::new(); n];
        for (i, r) in rdv.iter_mut().enumerate() {
            if cfg.mode == GuidanceMode::Field || i == cfg.lead {
                r.phase = Phase::Field;
            } else if cfg.mode == GuidanceMode::Hold {
                r.phase = Phase::Hold;
            }
        }
        let control_every = cfg.formation.as_ref().map_or(1, |h| {
            (h.keeping.control_period_s / cfg.guidance_period_s).round() as usize
        });
        let n_cycles = (cfg.duration_s / cfg.guidance_period_s - 1e-9)
            .ceil()
            .max(1.0) as usize;
        // Every satellite is stepped every truth step, and each row keeps seven per-satellite
        // vectors (state, dv, cumulative dv, step, peak, spacing, ignored): refuse what will not fit.
        let sat_steps = cfg.duration_s / cfg.truth_step_s * n as f64;
        crate::limits::check_steps("duration_s", cfg.duration_s, sat_steps)?;
        let row_bytes = n * (48 + 24 + 8 + 24 + 24 + 8 + 8) + 7 * 24;
        let rows = crate::limits::check_rows(
            "duration_s",
            cfg.duration_s,
            (n_cycles + 1) as f64,
            row_bytes,
        )?;
        let mut out = ClusterResults::default();
        crate::limits::reserve(&mut out.states, "duration_s", cfg.duration_s, rows)?;
        crate::limits::reserve(&mut out.dv_eci, "duration_s", cfg.duration_s, rows)?;
        let h = cfg.truth_step_s;
        let mut x = cfg.initial_states_eci.clone();
        let (d0, i0, j0) = closest_pair(&x);
        out.min_distance_m = d0;
        out.min_distance_t_s = 0.0;
        out.min_distance_pair = (i0, j0);
        let mut dv_cum = vec![0.0; n];
        let mut failed_applied = false;
        let mut truth = cfg.truth_world.as_ref().map(|w| ClusterTruth::new(w, n));
        let rule = StopRule::of_truth(&fms[0], truth.as_ref().map(|t| t.world()));

        for k in 0..=n_cycles {
            let tick = k as i64 * replan.period;
            let t = s_from_ticks(tick);
            let mut dv = vec![Vec3::zeros(); n];
            let mut stp = vec![Vec3::zeros(); n];
            let mut peak = vec![Vec3::zeros(); n];
            let mut ws = vec![0.0; n];
            let mut ign = vec![0usize; n];
            if k < n_cycles {
                for i in 0..n {
                    if i == cfg.lead {
                        continue;
                    }
                    if let Some(fl) = &cfg.failure {
                        if fl.satellite == i && t >= fl.t_s {
                            if !failed_applied {
                                dv[i] = eci_from_hill(&x[i]) * fl.dv_hill_m_s;
                                failed_applied = true;
                                if let (Some(b), Some(_)) =
                                    (fl.ballistic_coeff_kg_m2, &cfg.ballistic_coeffs_kg_m2)
                                {
                                    fms[i] = model(Some(b))?;
                                }
                            }
                            rdv[i].phase = Phase::Field;
                            continue;
                        }
                    }
                    let meas_gps = gps[i].measure(&x[i]);
                    let mut sensed = Vec::with_capacity(n - 1);
                    for j in 0..n {
                        if j != i {
                            if let Some(r) = rel[i].measure(&x[i], &x[j]) {
                                sensed.push((j, r));
                            }
                        }
                    }
                    if let Some(mp) = &cfg.monitor {
                        // Excluded members are not followed (`ChaserGuidance::excluded`); the
                        // hold mode's collision check still sees them.
                        monitors[i].update(t, cfg.lead, &hill_from_eci(&meas_gps), &sensed, mp);
                        for (j, e) in monitors[i].excluded_t_s.iter().enumerate() {
                            if e.is_some() {
                                guid[i].excluded[j] = true;
                            }
                        }
                    }
                    if let Some(h) = &cfg.formation {
                        let control = k % control_every.max(1) == 0;
                        let period = cfg.guidance_period_s;
                        match keepers[i].step(
                            i, cfg.lead, t, &meas_gps, &sensed, &h.design, &h.keeping, control,
                            period,
                        ) {
                            Ok(d) => dv[i] = d,
                            Err(e) => out.error = Some(e),
                        }
                        continue;
                    }
                    let view = match cfg.mode {
                        GuidanceMode::Hold => sensed.clone(),
                        GuidanceMode::FuelAware => {
                            let guard = 2.0 * cfg.constants.keep_out_m;
                            rdv[i].field_view(t, &sensed, cfg.lead, guard)
                        }
                        GuidanceMode::Field => sensed.clone(),
                    };
                    match rdv[i].step(i, t, &meas_gps, &sensed, &cfg.fuel_aware, &ctx) {
                        Ok(Some(d)) => {
                            dv[i] = if cfg.planar {
                                // Co-planar: no out-of-plane thrust.
                                let hz = eci_from_hill(&meas_gps).column(2).into_owned();
                                d - hz * hz.dot(&d)
                            } else {
                                d
                            };
                            continue;
                        }
                        Ok(None) => {}
                        Err(e) => {
                            out.error = Some(e);
                            continue;
                        }
                    }
                    let plan = guid[i].plan(t, &meas_gps, &view, &params);
                    match plan {
                        Ok(p) => {
                            dv[i] = p.dv_eci;
                            stp[i] = p.step_eci;
                            peak[i] = p.peak_eci;
                            ws[i] = p.working_spacing_m;
                            ign[i] = guid[i].left_out_count();
                        }
                        Err(e) => {
                            out.error = Some(e);
                        }
                    }
                }
            }
            for i in 0..n {
                dv_cum[i] += dv[i].norm();
            }
            out.t_s.push(t);
            out.states.push(x.clone());
            out.dv_eci.push(dv.clone());
            out.dv_cum_m_s.push(dv_cum.clone());
            out.step_eci.push(stp);
            out.peak_eci.push(peak);
            out.working_spacing_m.push(ws);
            out.ignored_count.push(ign);
            out.phase.push(rdv.iter().map(|r| r.phase as u8).collect());
            if out.error.is_some() || k == n_cycles {
                break;
            }
            for i in 0..n {
                for c in 0..3 {
                    x[i][3 + c] += dv[i][c];
                }
            }
            for sub in 0..steps_per_cycle {
                let ts = s_from_ticks(tick + sub as i64 * step.period);
                let t1 = s_from_ticks(tick + (sub as i64 + 1) * step.period);
                for (i, (s, fm)) in x.iter_mut().zip(&fms).enumerate() {
                    *s = match truth.as_mut() {
                        Some(tw) => tw.step(i, ts, s, h),
                        None => rk4_step(&ForceRhs::coast(fm), ts, s, h),
                    };
                }
                let (dmin, a, b) = closest_pair(&x);
                if dmin < out.min_distance_m {
                    out.min_distance_m = dmin;
                    out.min_distance_t_s = t1;
                    out.min_distance_pair = (a, b);
                }
                if let Some(e) = x
                    .iter()
                    .enumerate()
                    .find_map(|(i, s)| rule.check(&cfg.names[i], t1, s).err())
                {
                    out.error = Some(e);
                }
                if out.error.is_some() {
                    out.finish(&rdv, &keepers, cfg.mode);
                    return Ok(out);
                }
            }
        }
        out.finish(&rdv, &keepers, cfg.mode);
        Ok(out)
    }
}

impl ClusterResults {
    fn finish(&mut self, rdv: &[RendezvousChaser], keep: &[FormationKeeper], mode: GuidanceMode) {
        self.planned_dv_m_s = rdv
            .iter()
            .map(|r| r.plan.as_ref().map_or(0.0, |p| p.dv_planned_m_s))
            .collect();
        self.safety_vetoes = keep.iter().map(|k| k.vetoes).collect();
        self.arrived_t_s = rdv.iter().map(|r| r.arrived_s).collect();
        self.replans = match mode {
            GuidanceMode::Hold => keep.iter().map(|k| k.corrections).collect(),
            _ => rdv.iter().map(|r| r.replans).collect(),
        };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cluster::test_support::table1;

    #[test]
    fn table1_settles_into_an_equilateral_triangle() {
        let r = run_cluster(&table1(GuidanceMode::Field), 1).unwrap();
        assert!(r.error.is_none(), "{:?}", r.error);
        let last = r.states.last().unwrap();
        let d01 = (pos(&last[0]) - pos(&last[1])).norm();
        let d02 = (pos(&last[0]) - pos(&last[2])).norm();
        let d12 = (pos(&last[1]) - pos(&last[2])).norm();
        for d in [d01, d02, d12] {
            assert!((d / 1000.0 - 1.0).abs() < 0.1, "sides {d01} {d02} {d12}");
        }
        assert!(
            r.min_distance_m > 200.0,
            "min distance {}",
            r.min_distance_m
        );
        // The lead never maneuvers.
        assert_eq!(*r.dv_cum_m_s.last().unwrap().first().unwrap(), 0.0);
    }

    #[test]
    fn fuel_aware_table1_plans_what_it_flies_before_the_handover() {
        // Noise-free sensing: the onboard two-body fit is exact, so chaser1 (which arrives
        // first and re-targets for nobody) flies its cheapest planned rendezvous as
        // planned: the dV spent up to its handover equals the plan's two-impulse cost.
        let mut c = table1(GuidanceMode::FuelAware);
        c.sensing.gps_pos_sigma_m = 0.0;
        c.sensing.gps_vel_sigma_m_s = 0.0;
        c.sensing.rel_pos_sigma_m = 0.0;
        let r = run_cluster(&c, 1).unwrap();
        assert!(r.error.is_none(), "{:?}", r.error);
        assert_eq!(r.replans[1], 0);
        {
            let i = 1;
            let k = r.phase.iter().position(|p| p[i] == 3).unwrap();
            let spent = r.dv_cum_m_s[k][i];
            assert!(
                (spent / r.planned_dv_m_s[i] - 1.0).abs() < 0.02,
                "{i}: spent {spent}, planned {}, replans {}",
                r.planned_dv_m_s[i],
                r.replans[i]
            );
        }
    }

    #[test]
    fn rejects_bad_config_naming_the_key() {
        let mut c = table1(GuidanceMode::Field);
        c.dynamics.step_s = 7.0;
        match run_cluster(&c, 0) {
            Err(FfError::InvalidInput { field, .. }) => assert_eq!(field, "replan_s"),
            other => panic!("{other:?}"),
        }
        let mut c = table1(GuidanceMode::Field);
        c.satellites[1].role = super::super::cluster_config::Role::Lead;
        assert!(run_cluster(&c, 0).is_err());
        let mut c = table1(GuidanceMode::Field);
        c.keep_out_m = 600.0;
        match run_cluster(&c, 0) {
            Err(FfError::InvalidInput { field, .. }) => assert_eq!(field, "keep_out_m"),
            other => panic!("{other:?}"),
        }
    }
}
