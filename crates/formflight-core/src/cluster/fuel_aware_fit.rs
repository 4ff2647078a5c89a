//! The fuel-aware planner's orbit fits and their covariances (least squares on sensed
//! positions through the onboard model), and the chaser's sample bookkeeping.

use super::fuel_aware::{pos, PlanContext, RendezvousChaser};
use super::onboard_model::OnboardModel;
use crate::error::FfResult;
use crate::relative::Mat6;
use crate::{State6, Vec3};
use nalgebra::{SMatrix, SVector};
use std::collections::VecDeque;

/// Normal equations (J^T J, J^T r) of the position fit of `samples` at the state `x`
/// (epoch `t_ref`), the Jacobian by finite differences of the model's propagation.
fn normal_equations(
    samples: &[(f64, Vec3)],
    t_ref: f64,
    x: &State6,
    model: &OnboardModel,
) -> FfResult<(Mat6, SVector<f64, 6>)> {
    let steps = [1.0, 1.0, 1.0, 1e-3, 1e-3, 1e-3];
    let mut jtj = Mat6::zeros();
    let mut jtr = SVector::<f64, 6>::zeros();
    for (t, p) in samples {
        let base = pos(&model.propagate(x, t - t_ref)?);
        let res = p - base;
        let mut jac = SMatrix::<f64, 3, 6>::zeros();
        for (k, h) in steps.iter().enumerate() {
            let mut xp = *x;
            xp[k] += h;
            let col = (pos(&model.propagate(&xp, t - t_ref)?) - base) / *h;
            jac.set_column(k, &col);
        }
        jtj += jac.transpose() * jac;
        jtr += jac.transpose() * res;
    }
    Ok((jtj, jtr))
}

/// State at `t_ref` whose `model` orbit best fits the positions `samples` (time, ECI) in
/// least squares, from `guess` (Gauss-Newton, finite-difference Jacobian).
pub fn fit_orbit(
    samples: &[(f64, Vec3)],
    t_ref: f64,
    guess: &State6,
    model: &OnboardModel,
) -> FfResult<State6> {
    let mut x = *guess;
    for _ in 0..10 {
        let (jtj, jtr) = normal_equations(samples, t_ref, &x, model)?;
        let Some(dx) = jtj.lu().solve(&jtr) else {
            break;
        };
        x += dx;
        if dx.fixed_rows::<3>(0).norm() < 1e-4 && dx.fixed_rows::<3>(3).norm() < 1e-7 {
            break;
        }
    }
    Ok(x)
}

/// Covariance of the fit `x` of `samples` with per-axis position noise `sigma_m`:
/// sigma^2 (J^T J)^-1 (None when the samples do not determine the state).
pub fn fit_covariance(
    samples: &[(f64, Vec3)],
    t_ref: f64,
    x: &State6,
    model: &OnboardModel,
    sigma_m: f64,
) -> FfResult<Option<Mat6>> {
    let (jtj, _) = normal_equations(samples, t_ref, x, model)?;
    Ok(jtj.try_inverse().map(|p| p * sigma_m * sigma_m))
}

/// The lead's and the own position samples, kept across trial burns.
pub(super) type Samples = (VecDeque<(f64, Vec3)>, VecDeque<(f64, Vec3)>);

impl RendezvousChaser {
    /// Covariance of the lead's fit at `t` (`sigma_m` per axis on its positions).
    pub(super) fn lead_covariance(
        &self,
        t: f64,
        lead: &State6,
        model: &OnboardModel,
        sigma_m: f64,
    ) -> FfResult<Option<Mat6>> {
        let s: Vec<(f64, Vec3)> = self.lead_samples.iter().copied().collect();
        fit_covariance(&s, t, lead, model, sigma_m)
    }

    /// Covariance of the own estimate: the GPS state's while it is the estimate, else
    /// that of the fit to the GPS positions.
    pub(super) fn own_covariance(
        &self,
        t: f64,
        gps: &State6,
        model: &OnboardModel,
        ctx: &PlanContext,
    ) -> FfResult<Option<Mat6>> {
        if self.own_samples.len() < 3 {
            let (p, v) = (ctx.gps_pos_sigma_m.powi(2), ctx.gps_vel_sigma_m_s.powi(2));
            return Ok(Some(Mat6::from_diagonal(&SVector::<f64, 6>::new(
                p, p, p, v, v, v,
            ))));
        }
        let own = self.own_estimate(t, gps, model)?;
        let s: Vec<(f64, Vec3)> = self.own_samples.iter().copied().collect();
        fit_covariance(&s, t, &own, model, ctx.gps_pos_sigma_m.max(1e-6))
    }

    pub(super) fn samples(&self) -> Samples {
        (self.lead_samples.clone(), self.own_samples.clone())
    }

    pub(super) fn restore_samples(&mut self, s: &Samples) {
        (self.lead_samples, self.own_samples) = s.clone();
    }

    /// After a burn the own samples restart from its time.
    pub(super) fn restart_own_samples(&mut self, t: f64, gps: &State6) {
        self.own_samples.clear();
        self.own_samples.push_back((t, pos(gps)));
    }
}
