//! The fuel-aware planner's clearance step: the rest of a coasting chaser's arc against
//! the sensed others, held where they are in the lead's Hill frame, and the re-timing of
//! the arrival when the arc passes too near (`docs/models/fuel_aware_guidance.md`).

use super::fuel_aware::{pos, PlanContext, RendezvousChaser, RendezvousPlan};
use super::onboard_model::OnboardModel;
use crate::error::FfResult;
use crate::frames::hill_from_eci;
use crate::relative::clohessy_wiltshire::hcw_stm;
use crate::relative::Mat6;
use crate::{State6, Vec3};

/// Distance within which a coasting chaser checks its arc's clearance from others [m].
pub(super) const CLEARANCE_WATCH_M: f64 = 50e3;
/// Sampling step of the clearance check along the arc [s].
pub(super) const CLEARANCE_STEP_S: f64 = 5.0;
/// Arrival shifts tried, in guidance periods either way, to clear the others.
const ARRIVAL_SHIFTS: i64 = 20;

/// Times of the clearance samples from `t` to the plan's arrival, and the plan's lead and
/// chaser states there (onboard model).
pub(super) fn arc_samples(
    plan: &RendezvousPlan,
    t: f64,
    model: &OnboardModel,
) -> FfResult<(Vec<f64>, Vec<State6>, Vec<State6>)> {
    let mut times = vec![t];
    while *times.last().expect("one time") < plan.t_arrive_s {
        let next = times.last().expect("one time") + CLEARANCE_STEP_S;
        times.push(next.min(plan.t_arrive_s));
    }
    let lead = model.sample(
        &plan.lead_ref,
        &times.iter().map(|x| x - plan.t_ref_s).collect::<Vec<_>>(),
    )?;
    let own = model.sample(
        &plan.arc,
        &times.iter().map(|x| x - plan.t_arc_s).collect::<Vec<_>>(),
    )?;
    Ok((times, lead, own))
}

/// What the N-sigma test of an arc needs: the covariance of the chaser's state relative
/// to the lead at the check (lead Hill axes; from the fits), the per-axis variance of a
/// held other's offset, N, and the lead's mean motion (the covariance is carried along
/// the arc by the Clohessy-Wiltshire transition matrix, as in `collision_check`).
#[derive(Debug, Clone)]
pub(super) struct ClearanceSigma {
    pub rel_cov: Option<Mat6>,
    pub other_var_m2: f64,
    pub n_sigma: f64,
    pub n_rad_s: f64,
}

/// The arc's smallest distance to the held others, and its smallest distance at N sigma
/// (infinite without a sigma test; minus infinity when the fits gave no covariance).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct ArcClearance {
    pub min_distance_m: f64,
    pub n_sigma_distance_m: f64,
}

impl ArcClearance {
    /// Clear by `margin_m` as predicted and by `keep_out_m` at N sigma.
    pub fn passes(&self, margin_m: f64, keep_out_m: f64) -> bool {
        self.min_distance_m >= margin_m && self.n_sigma_distance_m >= keep_out_m
    }
}

/// The plan's arc, from `t` to its arrival, against the points `others` held fixed
/// (offsets from the lead at `t`, ECI) in the lead's Hill frame.
pub(super) fn arc_clearance(
    plan: &RendezvousPlan,
    t: f64,
    others: &[Vec3],
    model: &OnboardModel,
    sigma: Option<&ClearanceSigma>,
) -> FfResult<ArcClearance> {
    let (times, lead, own) = arc_samples(plan, t, model)?;
    let hill_now = hill_from_eci(&lead[0]);
    let held: Vec<Vec3> = others.iter().map(|o| hill_now * o).collect();
    let mut out = ArcClearance {
        min_distance_m: f64::INFINITY,
        n_sigma_distance_m: f64::INFINITY,
    };
    let mut prev: Option<Vec3> = None;
    for ((l, o), tau) in lead.iter().zip(&own).zip(&times) {
        let own_hill = hill_from_eci(l) * (pos(o) - pos(l));
        // Closest point of each straight piece between samples: at the 150-200 m/s of a
        // final approach a sample every 5 s is 1 km apart.
        let a = prev.unwrap_or(own_hill);
        let ab = own_hill - a;
        let p_pos = sigma.map(|s| {
            s.rel_cov.map(|c| {
                let phi = hcw_stm(s.n_rad_s, tau - t);
                (phi * c * phi.transpose())
                    .fixed_view::<3, 3>(0, 0)
                    .into_owned()
            })
        });
        for h in &held {
            let u = if ab.norm_squared() > 0.0 {
                ((h - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let d = a + u * ab - h;
            let dist = d.norm();
            out.min_distance_m = out.min_distance_m.min(dist);
            if let (Some(s), Some(pp)) = (sigma, p_pos) {
                let v = match pp {
                    // Along the line of sight; at a predicted contact the largest spread.
                    Some(pp) if dist > 0.0 => {
                        let w = d / dist;
                        dist - s.n_sigma * ((w.transpose() * pp * w)[0] + s.other_var_m2).sqrt()
                    }
                    Some(pp) => {
                        -s.n_sigma * (pp.symmetric_eigenvalues().max() + s.other_var_m2).sqrt()
                    }
                    None => f64::NEG_INFINITY,
                };
                out.n_sigma_distance_m = out.n_sigma_distance_m.min(v);
            }
        }
        prev = Some(own_hill);
    }
    Ok(out)
}

impl RendezvousChaser {
    /// Re-target the slot at a nearby arrival time whose arc clears `others` by `clear`
    /// (and the keep-out at N sigma); the cheapest such arc is flown (its impulse
    /// returned), None if none clears.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn clear_arrival(
        &mut self,
        t: f64,
        gps: &State6,
        others: &[Vec3],
        clear: f64,
        sigma: Option<&ClearanceSigma>,
        lead_guess: &State6,
        ctx: &PlanContext,
    ) -> FfResult<Option<Vec3>> {
        let base = self.plan.as_ref().expect("a plan").t_arrive_s;
        let g = ctx.guidance_period_s;
        let samples = self.samples();
        let keep = self.plan.clone();
        let mut best: Option<(f64, Vec3, RendezvousPlan)> = None;
        for k in -ARRIVAL_SHIFTS..=ARRIVAL_SHIFTS {
            let ta = base + k as f64 * g;
            if ta < t + 2.0 * g || ta > ctx.duration_s {
                continue;
            }
            self.restore_samples(&samples);
            self.plan = keep.clone();
            let dv = self.burn_onto_arc(t, gps, ta, lead_guess, ctx)?;
            let cand = self.plan.clone().expect("a plan");
            // No arc to this arrival (the burn would be nothing): not a way to clear.
            let Some(dv) = dv else { continue };
            let ok =
                arc_clearance(&cand, t, others, &ctx.model, sigma)?.passes(clear, ctx.keep_out_m);
            if ok && !matches!(&best, Some(b) if dv.norm() >= b.0) {
                best = Some((dv.norm(), dv, cand));
            }
        }
        self.restore_samples(&samples);
        self.plan = keep;
        Ok(best.map(|(_, dv, plan)| {
            self.plan = Some(plan);
            self.restart_own_samples(t, gps);
            dv
        }))
    }
}

impl RendezvousChaser {
    /// The N-sigma test's inputs at `t` (None when `safety_n_sigma` is 0): the lead's
    /// fit covariance (its positions carry the GPS and the relative sensor's noise) plus
    /// the chaser's own (its GPS state's, or its fit's), in the lead's Hill axes; the two
    /// are taken as independent.
    pub(super) fn clearance_sigma(
        &self,
        t: f64,
        gps: &State6,
        lead_guess: &State6,
        n_sigma: f64,
        ctx: &PlanContext,
    ) -> FfResult<Option<ClearanceSigma>> {
        if n_sigma <= 0.0 {
            return Ok(None);
        }
        let model = &ctx.model;
        let lead = self.lead_estimate(t, lead_guess, model)?;
        let lead_var = ctx.gps_pos_sigma_m.powi(2) + ctx.rel_pos_sigma_m.powi(2);
        let p_lead = self.lead_covariance(t, &lead, model, lead_var.sqrt().max(1e-6))?;
        let p_own = self.own_covariance(t, gps, model, ctx)?;
        let rel_cov = match (p_lead, p_own) {
            (Some(a), Some(b)) => {
                let r = hill_from_eci(&lead);
                let mut blk = Mat6::zeros();
                blk.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
                blk.fixed_view_mut::<3, 3>(3, 3).copy_from(&r);
                Some(blk * (a + b) * blk.transpose())
            }
            _ => None,
        };
        Ok(Some(ClearanceSigma {
            rel_cov,
            other_var_m2: 2.0 * ctx.rel_pos_sigma_m.powi(2),
            n_sigma,
            n_rad_s: (model.mu() / pos(&lead).norm().powi(3)).sqrt(),
        }))
    }
}
