//! The fuel-aware chasers' onboard orbit model: two-body (universal-variable Kepler) or
//! J2-perturbed (fixed-step RK4 on the point mass plus J2 acceleration), selected by
//! `guidance.onboard_gravity_degree` (`docs/models/fuel_aware_guidance.md`).
//!
//! Under the J2 model a Lambert arc (a two-body solution) is differentially corrected so
//! that, propagated with J2, it reaches the planned arrival point (`correct_arc`).

use super::two_body::propagate_kepler;
use crate::dynamics::Gravity;
use crate::error::{FfError, FfResult};
use crate::integrators::rk4_step;
use crate::{State6, Vec3};
use nalgebra::Matrix3;

/// Largest RK4 step of the J2 model [s]. At 10 s and LEO mean motion (n h ~ 0.012) the
/// truncation error is about 4 cm over a 10 000 s window (tested against DOP853 at
/// 1e-12), far under the sensing noise, at about 350 steps per transfer.
pub const J2_MAX_STEP_S: f64 = 10.0;

/// A differential correction that has not met the arrival point within this [m] after
/// `CORRECTION_ITERATIONS` Newton steps is not flown (the two-body arc is kept).
const CORRECTION_TOL_M: f64 = 0.01;
const CORRECTION_ITERATIONS: usize = 8;
/// Velocity perturbation of the finite-difference Jacobian [m/s]: a 3500 s arc moves a
/// few metres, far above round-off, and the map is near-linear over it.
const CORRECTION_DV_M_S: f64 = 1e-3;

/// The chasers' onboard model of orbital motion.
#[derive(Debug, Clone, PartialEq)]
pub enum OnboardModel {
    /// Point-mass gravity of parameter `mu` [m^3/s^2].
    TwoBody { mu: f64 },
    /// Point mass plus J2 (`gravity` holds exactly one zonal coefficient).
    J2 { gravity: Gravity },
}

fn pos(s: &State6) -> Vec3 {
    Vec3::new(s[0], s[1], s[2])
}

fn vel(s: &State6) -> Vec3 {
    Vec3::new(s[3], s[4], s[5])
}

impl OnboardModel {
    /// The model of zonal degree `degree` (1 two-body, 2 J2), EGM2008 constants.
    pub fn of_degree(degree: usize) -> FfResult<Self> {
        match degree {
            1 => Ok(OnboardModel::TwoBody {
                mu: Gravity::point_mass().mu,
            }),
            2 => Ok(OnboardModel::J2 {
                gravity: Gravity::egm2008(2)?,
            }),
            _ => Err(FfError::invalid(
                "guidance.onboard_gravity_degree",
                degree,
                "1 (two-body) or 2 (J2)",
            )),
        }
    }

    pub fn mu(&self) -> f64 {
        match self {
            OnboardModel::TwoBody { mu } => *mu,
            OnboardModel::J2 { gravity } => gravity.mu,
        }
    }

    pub fn is_two_body(&self) -> bool {
        matches!(self, OnboardModel::TwoBody { .. })
    }

    /// State after `dt_s` (either sign) from `state`.
    pub fn propagate(&self, state: &State6, dt_s: f64) -> FfResult<State6> {
        match self {
            OnboardModel::TwoBody { mu } => propagate_kepler(state, dt_s, *mu),
            OnboardModel::J2 { gravity } => {
                if dt_s == 0.0 {
                    return Ok(*state);
                }
                if !dt_s.is_finite() {
                    return Err(FfError::invalid("dt_s", dt_s, "a finite propagation time"));
                }
                let steps = (dt_s.abs() / J2_MAX_STEP_S).ceil().max(1.0) as usize;
                let h = dt_s / steps as f64;
                let f = |_t: f64, s: &State6| {
                    let a = gravity.accel(&pos(s));
                    State6::new(s[3], s[4], s[5], a.x, a.y, a.z)
                };
                let mut x = *state;
                for k in 0..steps {
                    x = rk4_step(&f, k as f64 * h, &x, h);
                }
                Ok(x)
            }
        }
    }

    /// States at `dts` (ascending offsets from `state`'s epoch). Two-body: each from
    /// `state` (closed form); J2: one step after another, so a dense sampling costs one
    /// propagation over the span.
    pub fn sample(&self, state: &State6, dts: &[f64]) -> FfResult<Vec<State6>> {
        let mut out = Vec::with_capacity(dts.len());
        let (mut t, mut x) = (0.0, *state);
        for &dt in dts {
            if self.is_two_body() {
                out.push(self.propagate(state, dt)?);
            } else {
                x = self.propagate(&x, dt - t)?;
                t = dt;
                out.push(x);
            }
        }
        Ok(out)
    }

    /// Departure velocity from `r1` that reaches `r2` after `tof_s` under this model,
    /// from the two-body Lambert velocity `v1` (Newton steps on the arrival miss, the
    /// Jacobian by finite differences of the propagation); with the arrival velocity.
    /// Two-body: `v1` and its Kepler arrival. None when the correction does not converge.
    pub fn correct_arc(&self, r1: &Vec3, v1: &Vec3, r2: &Vec3, tof_s: f64) -> Option<(Vec3, Vec3)> {
        let end = |v: &Vec3| -> Option<State6> {
            let s = State6::new(r1.x, r1.y, r1.z, v.x, v.y, v.z);
            self.propagate(&s, tof_s).ok()
        };
        let mut v = *v1;
        for _ in 0..=CORRECTION_ITERATIONS {
            let e = end(&v)?;
            let miss = pos(&e) - r2;
            if miss.norm() < CORRECTION_TOL_M || self.is_two_body() {
                return Some((v, vel(&e)));
            }
            let mut jac = Matrix3::zeros();
            for k in 0..3 {
                let mut vp = v;
                vp[k] += CORRECTION_DV_M_S;
                jac.set_column(k, &((pos(&end(&vp)?) - pos(&e)) / CORRECTION_DV_M_S));
            }
            v -= jac.lu().solve(&miss)?;
            if !v.iter().all(|x| x.is_finite()) {
                return None;
            }
        }
        None
    }
}

#[cfg(test)]
#[path = "onboard_model_tests.rs"]
mod tests;
