//! Propagation of single spacecraft and of batches, with validated inputs.

use crate::dynamics::{ForceModel, ForceRhs};
use crate::error::{require_finite, require_positive, FfError, FfResult};
use crate::integrators::{dop853_integrate, rk4_step};
use crate::limits::{check_rows, check_steps, reserve, try_vec};
use crate::stop_rule::StopRule;
use crate::{State6, Vec3};
use rayon::prelude::*;

/// Which integrator and its settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// Fixed-step RK4, `step_s` [s].
    Rk4 { step_s: f64 },
    /// Adaptive DOP853 with relative/absolute tolerances; output every `output_step_s`.
    Dop853 {
        rtol: f64,
        atol: f64,
        output_step_s: f64,
    },
}

/// A propagated trajectory: times [s] and ECI states [m, m/s].
#[derive(Debug, Clone, Default)]
pub struct Trajectory {
    pub t_s: Vec<f64>,
    pub states: Vec<State6>,
    /// Force-model evaluations spent.
    pub evaluations: usize,
}

/// Reject a state that is non-finite or inside the body.
pub fn validate_state(field: &str, x: &State6, body_radius_m: f64) -> FfResult<()> {
    require_finite(field, x.as_slice())?;
    let r = Vec3::new(x[0], x[1], x[2]).norm();
    if r < body_radius_m {
        return Err(FfError::invalid(
            field,
            format!("|r| = {r:.1} m"),
            &format!("position must be outside the body (|r| >= {body_radius_m:.1} m)"),
        ));
    }
    Ok(())
}

/// Number of intervals of at most `dt` covering `duration_s`; a remainder below 1e-9 dt
/// is absorbed by the last interval instead of making a vanishing extra step.
pub fn rk4_step_count(duration_s: f64, dt: f64) -> usize {
    (duration_s / dt - 1e-9).ceil().max(1.0) as usize
}

/// Bytes of one output row: the time and the state.
const ROW_BYTES: usize = std::mem::size_of::<f64>() + std::mem::size_of::<State6>();

/// Output grid t = 0, dt, 2 dt, ..., with the last point exactly at `duration_s`; refused
/// (naming `duration`) when the grid and its states would not fit the buffer limit.
pub fn output_times(duration_s: f64, dt: f64) -> FfResult<Vec<f64>> {
    let n = check_rows(
        "duration",
        duration_s,
        (duration_s / dt).ceil() + 1.0,
        ROW_BYTES,
    )?;
    let mut t: Vec<f64> = try_vec("duration", duration_s, n + 1)?;
    let n = rk4_step_count(duration_s, dt);
    t.extend((0..n).map(|k| k as f64 * dt));
    t.push(duration_s);
    Ok(t)
}

/// Propagate one spacecraft (no thrust) for `duration_s`.
pub fn propagate(
    x0: &State6,
    duration_s: f64,
    integ: Integrator,
    fm: &ForceModel,
) -> FfResult<Trajectory> {
    match propagate_keeping(x0, duration_s, integ, fm)? {
        (traj, None) => Ok(traj),
        (_, Some(e)) => Err(e),
    }
}

/// [`propagate`], but a run that stops mid-way (below the surface, non-finite state)
/// hands back what it computed up to then together with the error. Bad input is still
/// an `Err`.
pub fn propagate_keeping(
    x0: &State6,
    duration_s: f64,
    integ: Integrator,
    fm: &ForceModel,
) -> FfResult<(Trajectory, Option<FfError>)> {
    validate_state("state0", x0, impact_floor_radius_m(fm))?;
    require_positive("duration", duration_s)?;
    let rhs = ForceRhs::coast(fm);
    match integ {
        Integrator::Rk4 { step_s } => {
            require_positive("step", step_s)?;
            check_steps("duration", duration_s, duration_s / step_s)?;
            let times = output_times(duration_s, step_s)?;
            let mut states = try_vec("duration", duration_s, times.len())?;
            let mut x = *x0;
            states.push(x);
            let rule = StopRule::of(fm);
            let mut error = None;
            for w in times.windows(2) {
                x = rk4_step(&rhs, w[0], &x, w[1] - w[0]);
                if let Err(e) = rule.check("spacecraft", w[1], &x) {
                    error = Some(e);
                    break;
                }
                states.push(x);
            }
            let n = states.len() - 1;
            let mut t_s = times;
            t_s.truncate(states.len());
            Ok((
                Trajectory {
                    t_s,
                    states,
                    evaluations: 4 * n,
                },
                error,
            ))
        }
        Integrator::Dop853 {
            rtol,
            atol,
            output_step_s,
        } => {
            require_positive("step", output_step_s)?;
            let times = output_times(duration_s, output_step_s)?;
            let (mut states, stats) =
                dop853_integrate(&rhs, 0.0, x0, &times[1..], rtol, atol, 0.0)?;
            reserve(&mut states, "duration", duration_s, 1)?;
            states.insert(0, *x0);
            // The output samples under the stop rule: the run ends at the first that breaks it.
            let rule = StopRule::of(fm);
            let stop = (1..states.len()).find_map(|k| {
                rule.check("spacecraft", times[k], &states[k])
                    .err()
                    .map(|e| (k, e))
            });
            let mut t_s = times;
            let error = stop.map(|(k, e)| {
                states.truncate(k);
                t_s.truncate(k);
                e
            });
            Ok((
                Trajectory {
                    t_s,
                    states,
                    evaluations: stats.evaluations,
                },
                error,
            ))
        }
    }
}

/// The error of spacecraft `k` of a batch, its input field named `states0[k].field`.
fn batch_error(k: usize, e: FfError) -> FfError {
    e.rename_field(|field| format!("states0[{k}].{field}"))
}

/// Final states only of many spacecraft, propagated in parallel on the rayon pool.
/// Fixed-step RK4 of zonal gravity up to degree 6 without drag runs several spacecraft
/// per vector register ([`crate::propagation_lanes`], bit-identical final states).
pub fn propagate_batch_final(
    x0s: &[State6],
    duration_s: f64,
    integ: Integrator,
    fm: &ForceModel,
) -> FfResult<Vec<State6>> {
    // Every path below steps each spacecraft duration / step times: refuse a step count
    // that is an endless loop before any lane starts.
    if let Integrator::Rk4 { step_s } = integ {
        require_positive("step", step_s)?;
        check_steps("duration", duration_s, duration_s / step_s)?;
    }
    let Some(lanes) = crate::propagation_lanes::LaneModel::new(fm, integ) else {
        return x0s
            .par_iter()
            .enumerate()
            .map(|(k, x0)| {
                propagate_final(x0, duration_s, integ, fm).map_err(|e| batch_error(k, e))
            })
            .collect();
    };
    let width = crate::propagation_lanes::LANES;
    let chunks: Vec<FfResult<Vec<State6>>> = x0s
        .par_chunks(width)
        .enumerate()
        .map(|(c, chunk)| {
            // The inputs are checked as the one-spacecraft path checks them.
            for (i, x0) in chunk.iter().enumerate() {
                validate_state("state0", x0, impact_floor_radius_m(fm))
                    .map_err(|e| batch_error(c * width + i, e))?;
            }
            require_positive("duration", duration_s).map_err(|e| batch_error(c * width, e))?;
            if let Integrator::Rk4 { step_s } = integ {
                require_positive("step", step_s).map_err(|e| batch_error(c * width, e))?;
            }
            let mut out =
                crate::propagation_lanes::propagate_lanes_final(&lanes, chunk, duration_s);
            let rule = StopRule::of(fm);
            for (i, y) in out.iter_mut().enumerate() {
                if rule.check("spacecraft", duration_s, y).is_err() {
                    // The one-spacecraft path words the failure.
                    *y = propagate_final(&chunk[i], duration_s, integ, fm)
                        .map_err(|e| batch_error(c * width + i, e))?;
                }
            }
            Ok(out)
        })
        .collect();
    let mut all = Vec::with_capacity(x0s.len());
    for c in chunks {
        all.extend(c?);
    }
    Ok(all)
}

/// Final state of one spacecraft without storing the history.
pub fn propagate_final(
    x0: &State6,
    duration_s: f64,
    integ: Integrator,
    fm: &ForceModel,
) -> FfResult<State6> {
    validate_state("state0", x0, impact_floor_radius_m(fm))?;
    require_positive("duration", duration_s)?;
    let rhs = ForceRhs::coast(fm);
    match integ {
        Integrator::Rk4 { step_s } => {
            require_positive("step", step_s)?;
            // The same step sequence as `propagate` (steps of `step_s`, a shorter last one),
            // computed with the same arithmetic, so both give bit-identical final states.
            check_steps("duration", duration_s, duration_s / step_s)?;
            let n = rk4_step_count(duration_s, step_s);
            let rule = StopRule::of(fm);
            let mut x = *x0;
            for k in 0..n {
                let t0 = k as f64 * step_s;
                let t1 = if k + 1 == n {
                    duration_s
                } else {
                    (k + 1) as f64 * step_s
                };
                x = rk4_step(&rhs, t0, &x, t1 - t0);
                rule.check("spacecraft", t1, &x)?;
            }
            Ok(x)
        }
        Integrator::Dop853 { rtol, atol, .. } => {
            let (xs, _) = dop853_integrate(&rhs, 0.0, x0, &[duration_s], rtol, atol, 0.0)?;
            StopRule::of(fm).check("spacecraft", duration_s, &xs[0])?;
            Ok(xs[0])
        }
    }
}

/// Depth below the gravity model's equatorial radius at which a body counts as impacted:
/// 30 km, so that polar states of an oblate Earth (polar radius ~21 km less) stay valid.
pub const IMPACT_DEPTH_M: f64 = 30e3;

/// Radius below which a state is rejected or a run stops with an impact [m].
pub fn impact_floor_radius_m(fm: &ForceModel) -> f64 {
    fm.gravity.radius_m - IMPACT_DEPTH_M
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::kepler::KeplerElements;
    use crate::dynamics::Gravity;

    fn leo(g: &Gravity) -> (State6, f64) {
        let el = KeplerElements {
            a_m: g.radius_m + 650e3,
            e: 0.001,
            inc: 98f64.to_radians(),
            raan: 0.3,
            argp: 0.5,
            nu: 0.1,
        };
        (el.to_cartesian(g.mu), el.period_s(g.mu))
    }

    #[test]
    fn two_body_invariants_conserved_by_dop853_over_10_orbits() {
        let g = Gravity::point_mass();
        let el = KeplerElements {
            a_m: g.radius_m + 2000e3,
            e: 0.1,
            inc: 1.1,
            raan: 1.0,
            argp: 2.0,
            nu: 0.5,
        };
        let x0 = el.to_cartesian(g.mu);
        let fm = ForceModel::new(g.clone(), None);
        let integ = Integrator::Dop853 {
            rtol: 1e-12,
            atol: 1e-6,
            output_step_s: 60.0,
        };
        let traj = propagate(&x0, 10.0 * el.period_s(g.mu), integ, &fm).unwrap();
        let inv = |x: &State6| {
            let r = Vec3::new(x[0], x[1], x[2]);
            let v = Vec3::new(x[3], x[4], x[5]);
            (0.5 * v.norm_squared() - g.mu / r.norm(), r.cross(&v))
        };
        let (e0, h0) = inv(&x0);
        for x in &traj.states {
            let (e, h) = inv(x);
            assert!((e / e0 - 1.0).abs() < 1e-10);
            assert!((h - h0).norm() / h0.norm() < 1e-10);
        }
    }

    #[test]
    fn rk4_1s_within_1mm_of_tight_dop853_after_10_orbits() {
        let g = Gravity::egm2008(6).unwrap();
        let (x0, period) = leo(&g);
        let fm = ForceModel::new(g, None);
        let t = 10.0 * period;
        let rk = propagate_final(&x0, t, Integrator::Rk4 { step_s: 1.0 }, &fm).unwrap();
        let dp = Integrator::Dop853 {
            rtol: 1e-13,
            atol: 1e-9,
            output_step_s: t,
        };
        let reference = propagate_final(&x0, t, dp, &fm).unwrap();
        let err = (rk.fixed_rows::<3>(0) - reference.fixed_rows::<3>(0)).norm();
        assert!(err < 1e-3, "{err}");
    }

    #[test]
    fn final_only_equals_last_state_of_history() {
        let g = Gravity::egm2008(6).unwrap();
        let (x0, _) = leo(&g);
        let fm = ForceModel::new(g, None);
        let integ = Integrator::Rk4 { step_s: 3.0 };
        let hist = propagate(&x0, 1000.5, integ, &fm).unwrap();
        let last = propagate_final(&x0, 1000.5, integ, &fm).unwrap();
        assert_eq!(hist.states.last().copied().unwrap(), last);
        assert_eq!(*hist.t_s.last().unwrap(), 1000.5);
        assert_eq!(hist.t_s.len(), 335);
        let batch = propagate_batch_final(&[x0, x0], 1000.5, integ, &fm).unwrap();
        assert_eq!(batch[1], last);
    }

    #[test]
    fn bad_inputs_name_the_field() {
        let fm = ForceModel::new(Gravity::point_mass(), None);
        let x0 = State6::new(7e6, 0.0, 0.0, 0.0, 7.5e3, 0.0);
        let field = |e: FfError| match e {
            FfError::InvalidInput { field, .. } => field,
            other => panic!("{other}"),
        };
        let rk = Integrator::Rk4 { step_s: 1.0 };
        assert_eq!(field(propagate(&x0, 0.0, rk, &fm).unwrap_err()), "duration");
        assert_eq!(
            field(propagate(&x0, 10.0, Integrator::Rk4 { step_s: -1.0 }, &fm).unwrap_err()),
            "step"
        );
        let mut bad = x0;
        bad[4] = f64::NAN;
        assert_eq!(
            field(propagate(&bad, 10.0, rk, &fm).unwrap_err()),
            "state0[4]"
        );
        let inside = State6::new(6.0e6, 0.0, 0.0, 0.0, 7.5e3, 0.0);
        assert_eq!(
            field(propagate(&inside, 10.0, rk, &fm).unwrap_err()),
            "state0"
        );
        let e = propagate_batch_final(&[x0, inside], 10.0, rk, &fm).unwrap_err();
        assert_eq!(field(e), "states0[1].state0");
    }
}
