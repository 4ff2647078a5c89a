//! Two-thrust reconfiguration under HCW (paper eq. 28).
//!
//!   x(T) = Phi(T) x(0) + B_1 u_1 + B_2 u_2,
//! with, for a constant Hill-frame acceleration u_i [m/s^2] held from t_i for D_i,
//!   B_i = integral_{t_i}^{t_i + D_i} Phi(T - tau) B dtau = Phi(T - t_i - D_i) G(D_i)
//! (G from [`super::clohessy_wiltshire::hcw_burn_input_matrix`]); for an impulse
//! (D_i = 0), B_i = Phi(T - t_i) B and u_i is a velocity change [m/s]. The 6x6 system
//! [B_1 B_2] [u_1; u_2] = x(T) - Phi(T) x(0) is solved for the two thrust vectors; burn
//! times are the design variables of FIONA's SQP optimizer.

use super::clohessy_wiltshire::{hcw_forced_response, hcw_stm};
use super::{Mat6, Mat63};
use crate::error::{require_finite, require_non_negative, require_positive, FfError, FfResult};
use crate::{State6, Vec3};

/// One thrust arc: starts at `start_s` [s] after the initial state and lasts
/// `duration_s` [s]; `duration_s == 0` is an impulse.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Thrust {
    pub start_s: f64,
    pub duration_s: f64,
}

/// Reciprocal condition number below which [B_1 B_2] is treated as singular.
const SINGULAR_RCOND: f64 = 1e-12;

fn validate(thrusts: &[Thrust; 2], t_end_s: f64) -> FfResult<()> {
    for (k, th) in thrusts.iter().enumerate() {
        require_non_negative(&format!("thrusts[{k}].start_s"), th.start_s)?;
        require_non_negative(&format!("thrusts[{k}].duration_s"), th.duration_s)?;
        let end = th.start_s + th.duration_s;
        if end > t_end_s * (1.0 + 1e-12) {
            return Err(FfError::invalid(
                &format!("thrusts[{k}]"),
                format!(
                    "start {} s + duration {} s = {end} s",
                    th.start_s, th.duration_s
                ),
                &format!("must end by t_end_s = {t_end_s} s"),
            ));
        }
    }
    Ok(())
}

/// The input matrices B_1, B_2 of eq. 28 for the final time `t_end_s` [s].
pub fn thrust_input_matrices(n: f64, t_end_s: f64, thrusts: &[Thrust; 2]) -> FfResult<[Mat63; 2]> {
    require_positive("n", n)?;
    require_positive("t_end_s", t_end_s)?;
    validate(thrusts, t_end_s)?;
    let b = |th: &Thrust| {
        hcw_forced_response(
            n,
            t_end_s,
            th.start_s,
            th.duration_s.min(t_end_s - th.start_s),
        )
    };
    Ok([b(&thrusts[0])?, b(&thrusts[1])?])
}

/// Constant thrust accelerations u1, u2 [m/s^2, Hill] (or impulses [m/s] when
/// duration_s == 0) taking `x0` to `x_target` at time `t_end_s` under HCW with chief mean
/// motion `n` [rad/s].
pub fn solve_two_thrusts(
    x0: &State6,
    x_target: &State6,
    n: f64,
    t_end_s: f64,
    thrusts: [Thrust; 2],
) -> FfResult<(Vec3, Vec3)> {
    require_finite("x0", x0.as_slice())?;
    require_finite("x_target", x_target.as_slice())?;
    let [b1, b2] = thrust_input_matrices(n, t_end_s, &thrusts)?;
    let mut m = Mat6::zeros();
    m.fixed_view_mut::<6, 3>(0, 0).copy_from(&b1);
    m.fixed_view_mut::<6, 3>(0, 3).copy_from(&b2);
    let mut rhs = x_target - hcw_stm(n, t_end_s) * x0;
    // Position rows times n so that every row is a velocity and the condition number
    // does not depend on the choice of units.
    for r in 0..3 {
        for c in 0..6 {
            m[(r, c)] *= n;
        }
        rhs[r] *= n;
    }
    let svd = m.svd(true, true);
    let smax = svd.singular_values.max();
    let smin = svd.singular_values.min();
    let rcond = if smax > 0.0 { smin / smax } else { 0.0 };
    if rcond.is_nan() || rcond <= SINGULAR_RCOND {
        return Err(FfError::invalid(
            "thrusts",
            format!(
                "starts ({}, {}) s, durations ({}, {}) s (reciprocal condition {rcond:.3e})",
                thrusts[0].start_s, thrusts[1].start_s, thrusts[0].duration_s, thrusts[1].duration_s
            ),
            "the two thrusts cannot reach an arbitrary target: pick distinct burn times that do not differ by a multiple of the orbital period (or half of it out of plane)",
        ));
    }
    let u = svd
        .solve(&rhs, 0.0)
        .map_err(|e| FfError::invalid("thrusts", e, "the thrust solve failed"))?;
    Ok((Vec3::new(u[0], u[1], u[2]), Vec3::new(u[3], u[4], u[5])))
}

/// State at `t_s` [s] under HCW from `x0` with the two thrusts applied (u as in
/// [`solve_two_thrusts`]); thrusts still to come or under way count as far as t_s.
pub fn hcw_state_with_thrusts(
    x0: &State6,
    n: f64,
    t_s: f64,
    thrusts: &[Thrust; 2],
    u: &[Vec3; 2],
) -> FfResult<State6> {
    require_positive("n", n)?;
    let mut x = hcw_stm(n, t_s) * x0;
    for (th, ui) in thrusts.iter().zip(u) {
        x += hcw_forced_response(n, t_s, th.start_s, th.duration_s)? * ui;
    }
    Ok(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrators::rk4_advance;
    use crate::relative::clohessy_wiltshire::hcw_system_matrix;

    const N: f64 = 1.1e-3;

    fn rk4_truth(x0: &State6, t_end: f64, thrusts: &[Thrust; 2], u: &[Vec3; 2]) -> State6 {
        // Independent check: integrate x' = A x + B u(t) with the burns as events.
        let a = hcw_system_matrix(N);
        let mut x = *x0;
        let events: Vec<f64> = thrusts
            .iter()
            .filter(|th| th.duration_s > 0.0)
            .flat_map(|th| [th.start_s, th.start_s + th.duration_s])
            .collect();
        let f = |_t: f64, x: &State6, mid: f64| {
            let mut dx = a * x;
            for (th, ui) in thrusts.iter().zip(u) {
                if th.duration_s > 0.0 && mid > th.start_s && mid < th.start_s + th.duration_s {
                    for k in 0..3 {
                        dx[3 + k] += ui[k];
                    }
                }
            }
            dx
        };
        // Impulses: integrate to each impulse time and add it.
        let mut t = 0.0;
        let mut imp: Vec<(f64, Vec3)> = thrusts
            .iter()
            .zip(u)
            .filter(|(th, _)| th.duration_s == 0.0)
            .map(|(th, ui)| (th.start_s, *ui))
            .collect();
        imp.sort_by(|p, q| p.0.partial_cmp(&q.0).unwrap());
        for (ti, dv) in imp {
            x = rk4_advance(&f, t, &x, ti, 1.0, &events);
            for k in 0..3 {
                x[3 + k] += dv[k];
            }
            t = ti;
        }
        rk4_advance(&f, t, &x, t_end, 1.0, &events)
    }

    #[test]
    fn impulsive_and_finite_burns_reach_the_target() {
        let x0 = State6::new(0.0, 1000.0, 0.0, 0.0, 0.0, 0.0);
        let xt = State6::new(50.0, 0.0, 100.0, 0.0, -0.11, 0.11);
        let t_end = 4000.0;
        for durations in [(0.0, 0.0), (40.0, 25.0), (0.0, 60.0)] {
            let th = [
                Thrust {
                    start_s: 300.0,
                    duration_s: durations.0,
                },
                Thrust {
                    start_s: 2900.0,
                    duration_s: durations.1,
                },
            ];
            let (u1, u2) = solve_two_thrusts(&x0, &xt, N, t_end, th).unwrap();
            let lin = hcw_state_with_thrusts(&x0, N, t_end, &th, &[u1, u2]).unwrap();
            assert!(
                (lin - xt).abs().max() < 1e-9,
                "{durations:?}: {:?}",
                lin - xt
            );
            let rk = rk4_truth(&x0, t_end, &th, &[u1, u2]);
            assert!(
                (rk - xt).fixed_rows::<3>(0).norm() < 1e-6,
                "{durations:?}: RK4 {:?}",
                rk - xt
            );
        }
    }

    #[test]
    fn degenerate_burn_times_are_errors() {
        let x0 = State6::new(0.0, 1000.0, 0.0, 0.0, 0.0, 0.0);
        let xt = State6::zeros();
        let same = [
            Thrust {
                start_s: 300.0,
                duration_s: 0.0,
            },
            Thrust {
                start_s: 300.0,
                duration_s: 0.0,
            },
        ];
        assert!(solve_two_thrusts(&x0, &xt, N, 4000.0, same).is_err());
        let late = [
            Thrust {
                start_s: 300.0,
                duration_s: 0.0,
            },
            Thrust {
                start_s: 3990.0,
                duration_s: 20.0,
            },
        ];
        assert!(solve_two_thrusts(&x0, &xt, N, 4000.0, late)
            .unwrap_err()
            .to_string()
            .contains("thrusts[1]"));
        let neg = [
            Thrust {
                start_s: -1.0,
                duration_s: 0.0,
            },
            Thrust {
                start_s: 30.0,
                duration_s: 0.0,
            },
        ];
        assert!(solve_two_thrusts(&x0, &xt, N, 4000.0, neg).is_err());
    }
}
