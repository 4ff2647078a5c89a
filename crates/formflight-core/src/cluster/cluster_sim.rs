//! The cluster simulation: truth orbits by RK4, sensing and planning every guidance
//! period, impulses applied at the planning instants.
//!
//! All chasers sense at the same instant, then all impulses are applied together, so
//! the result does not depend on the order of the satellites. The smallest distance
//! between any two satellites is checked at every truth step.

use super::cluster_config::ClusterConfig;
use super::cluster_guidance::{ChaserGuidance, GuidanceParams};
use super::cluster_sensors::{GpsSensor, RelativePositionSensor};
use crate::dynamics::ForceModel;
use crate::error::{FfError, FfResult};
use crate::frames::eci_from_hill;
use crate::integrators::rk4_step;
use crate::{State6, Vec3};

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
    /// Satellites each planner ignores (guard), per row.
    pub ignored_count: Vec<Vec<usize>>,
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

/// Run a validated cluster configuration.
pub fn run_cluster(cfg: &ClusterConfig) -> FfResult<ClusterResults> {
    let (constants, steps_per_cycle) = cfg.validate()?;
    let n = cfg.initial_states_eci.len();
    let fm = ForceModel::new(cfg.gravity.clone(), None);
    let params = GuidanceParams {
        lead: cfg.lead,
        planar: cfg.planar,
        constants,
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
    let mut gps = Vec::with_capacity(n);
    let mut rel = Vec::with_capacity(n);
    let mut guid = Vec::with_capacity(n);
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
    let f = |_t: f64, s: &State6| fm.derivative(s, &Vec3::zeros());

    for k in 0..=n_cycles {
        let t = k as f64 * cfg.guidance_period_s;
        let mut dv = vec![Vec3::zeros(); n];
        let mut step = vec![Vec3::zeros(); n];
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
                        }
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
                let plan = guid[i].plan(t, &meas_gps, &sensed, &params);
                match plan {
                    Ok(p) => {
                        dv[i] = p.dv_eci;
                        step[i] = p.step_eci;
                        peak[i] = p.peak_eci;
                        ws[i] = p.working_spacing_m;
                        ign[i] = guid[i].ignored.iter().filter(|b| **b).count();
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
        out.step_eci.push(step);
        out.peak_eci.push(peak);
        out.working_spacing_m.push(ws);
        out.ignored_count.push(ign);
        if out.error.is_some() || k == n_cycles {
            break;
        }
        for i in 0..n {
            for c in 0..3 {
                x[i][3 + c] += dv[i][c];
            }
        }
        for sub in 0..steps_per_cycle {
            let ts = t + sub as f64 * h;
            for s in x.iter_mut() {
                *s = rk4_step(&f, ts, s, h);
            }
            let (dmin, a, b) = closest_pair(&x);
            if dmin < out.min_distance_m {
                out.min_distance_m = dmin;
                out.min_distance_t_s = ts + h;
                out.min_distance_pair = (a, b);
            }
            for (i, s) in x.iter().enumerate() {
                if !s.iter().all(|v| v.is_finite()) {
                    out.error = Some(FfError::NumericalBlowup {
                        t_s: ts + h,
                        state: format!("satellite {i}: {s:?}"),
                    });
                } else if pos(s).norm() <= cfg.gravity.radius_m {
                    out.error = Some(FfError::invalid(
                        &format!("satellite {i} at t = {} s", ts + h),
                        format!("|r| = {} m", pos(s).norm()),
                        "fell below the reference radius; the run stops here",
                    ));
                }
            }
            if out.error.is_some() {
                return Ok(out);
            }
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cluster::cluster_config::{circular_state, ContinuationAnchor, TargetVelocity};
    use crate::dynamics::Gravity;

    fn table1(planar: bool) -> ClusterConfig {
        let g = Gravity::point_mass();
        let mk = |x_km: f64, y_km: f64| {
            circular_state(&Vec3::new(x_km * 1e3, y_km * 1e3, 0.0), &Vec3::z(), g.mu).unwrap()
        };
        ClusterConfig {
            initial_states_eci: vec![mk(6678.0, 0.0), mk(6970.0, 20.0), mk(6480.0, 50.0)],
            lead: 0,
            planar,
            spacing_m: 1000.0,
            keep_out_m: 200.0,
            ridge_length_m: None,
            continuation_ratio: 1.3,
            continuation_anchor: ContinuationAnchor::Lead,
            max_step_m: 100e3,
            transfer_time_s: 200.0,
            max_approach_speed_m_s: None,
            guidance_period_s: 30.0,
            duration_s: 10000.0,
            truth_step_s: 1.0,
            target_velocity: TargetVelocity::Comoving,
            gravity: g,
            gps_pos_sigma_m: 5.0,
            gps_vel_sigma_m_s: 0.05,
            rel_pos_sigma_m: 1.0,
            sensing_range_m: None,
            seed: 1,
            failure: None,
            guard_bound_m: None,
        }
    }

    #[test]
    fn table1_settles_into_an_equilateral_triangle() {
        let cfg = table1(true);
        let r = run_cluster(&cfg).unwrap();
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
        // The lead never maneuvers; its orbit stays circular (two-body, RK4 1 s).
        assert_eq!(*r.dv_cum_m_s.last().unwrap().first().unwrap(), 0.0);
    }

    #[test]
    fn rejects_bad_config() {
        let mut c = table1(true);
        c.truth_step_s = 7.0;
        assert!(run_cluster(&c).is_err());
        let mut c = table1(true);
        c.lead = 5;
        assert!(run_cluster(&c).is_err());
    }
}
