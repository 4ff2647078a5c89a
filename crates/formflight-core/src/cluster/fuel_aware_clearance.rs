//! The fuel-aware planner's clearance step: the rest of a coasting chaser's arc against
//! the sensed others, held where they are in the lead's Hill frame, and the re-timing of
//! the arrival when the arc passes too near (`docs/models/fuel_aware_guidance.md`).

use super::fuel_aware::{pos, PlanContext, RendezvousChaser, RendezvousPlan};
use super::onboard_model::OnboardModel;
use crate::error::FfResult;
use crate::frames::hill_from_eci;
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

/// Smallest distance of the plan's arc, from `t` to its arrival, to the points `others`
/// held fixed (offsets from the lead at `t`, ECI) in the lead's Hill frame.
pub(super) fn arc_min_distance(
    plan: &RendezvousPlan,
    t: f64,
    others: &[Vec3],
    model: &OnboardModel,
) -> FfResult<f64> {
    let (_, lead, own) = arc_samples(plan, t, model)?;
    let hill_now = hill_from_eci(&lead[0]);
    let held: Vec<Vec3> = others.iter().map(|o| hill_now * o).collect();
    let mut dmin = f64::INFINITY;
    let mut prev: Option<Vec3> = None;
    for (l, o) in lead.iter().zip(&own) {
        let own_hill = hill_from_eci(l) * (pos(o) - pos(l));
        // Closest point of each straight piece between samples: at the 150-200 m/s of a
        // final approach a sample every 5 s is 1 km apart.
        let a = prev.unwrap_or(own_hill);
        let ab = own_hill - a;
        for h in &held {
            let u = if ab.norm_squared() > 0.0 {
                ((h - a).dot(&ab) / ab.norm_squared()).clamp(0.0, 1.0)
            } else {
                0.0
            };
            dmin = dmin.min((a + u * ab - h).norm());
        }
        prev = Some(own_hill);
    }
    Ok(dmin)
}

impl RendezvousChaser {
    /// Re-target the slot at a nearby arrival time whose arc clears `others` by `clear`;
    /// the cheapest such arc is flown (its impulse returned), None if none clears.
    pub(super) fn clear_arrival(
        &mut self,
        t: f64,
        gps: &State6,
        others: &[Vec3],
        clear: f64,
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
            let ok = arc_min_distance(&cand, t, others, &ctx.model)? >= clear;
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
