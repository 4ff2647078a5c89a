//! Fuel-aware chaser guidance: a planned two-impulse rendezvous to the chaser's slot,
//! re-planned only when the sensed lead departs from the plan's prediction, with the
//! potential field taking over near the others (`docs/models/fuel_aware_guidance.md`).
//!
//! Per cycle, a chaser in this mode:
//! 1. gathers `fit_samples` positions of the lead (own GPS position plus the sensed
//!    offset) and fits an orbit to them (Gauss-Newton, onboard model: two-body or J2,
//!    `onboard_model`);
//! 2. searches departure times and flight times on a grid within the window (arrival at
//!    least `settle_s` before its end) for the cheapest Lambert transfer from its own
//!    predicted orbit to its slot (a point fixed in the lead's Hill frame), then refines
//!    on the guidance-period grid;
//! 3. waits, burns at the departure (re-solved from fresh estimates), coasts; each cycle
//!    it compares the sensed lead offset with the plan's prediction and, past
//!    `replan_error_m`, re-targets the same arrival from where it is;
//! 4. at the arrival matches the slot's velocity and hands over to the field, as it
//!    does at once when any satellite comes within `field_range_m`.

use super::fuel_aware_clearance::{arc_clearance, CLEARANCE_WATCH_M};
pub use super::fuel_aware_fit::{fit_covariance, fit_orbit};
use super::onboard_model::OnboardModel;
use super::two_body::{lambert, periapsis_radius};
use crate::error::FfResult;
use crate::frames::{eci_state_from_rel_hill, hill_from_eci};
use crate::{State6, Vec3};
use std::collections::{BTreeMap, VecDeque};

/// Settings of the fuel-aware mode (the scenario's `[guidance]` table, slots resolved).
#[derive(Debug, Clone, PartialEq)]
pub struct FuelAwareParams {
    /// Slot of each satellite in the lead's Hill frame [m]; None = one spacing from the
    /// lead toward the chaser's position at the first plan.
    pub slots_hill_m: Vec<Option<Vec3>>,
    pub field_range_m: f64,
    pub replan_error_m: f64,
    pub fit_samples: usize,
    pub settle_s: f64,
    pub search_step_s: f64,
    pub max_revolutions: usize,
    /// The clearance step's N: an arc must keep the keep-out radius at this many sigma of
    /// the fits' covariances; 0 = only the deterministic margin [-].
    pub safety_n_sigma: f64,
}

/// What the planner needs besides its own settings.
#[derive(Debug, Clone)]
pub struct PlanContext {
    pub lead: usize,
    /// The chasers' onboard model (fits, predictions and arcs).
    pub model: OnboardModel,
    pub spacing_m: f64,
    pub keep_out_m: f64,
    pub planar: bool,
    pub guidance_period_s: f64,
    pub duration_s: f64,
    /// Transfers whose periapsis lies below this radius are not flown [m].
    pub min_radius_m: f64,
    /// Per-axis 1-sigma noise of the GPS position and velocity and of the sensed offsets
    /// [m, m/s, m]: the weights of the fits' covariances.
    pub gps_pos_sigma_m: f64,
    pub gps_vel_sigma_m_s: f64,
    pub rel_pos_sigma_m: f64,
}

/// Where a chaser is in its rendezvous.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Collecting lead positions for the first orbit fit.
    Gather = 0,
    /// Planned; waiting for the departure.
    Wait = 1,
    /// On the transfer arc.
    Coast = 2,
    /// Guided by the potential field.
    Field = 3,
    /// Holding its place in the formation (`formation_keeping`).
    Hold = 4,
}

/// A planned transfer.
#[derive(Debug, Clone, PartialEq)]
pub struct RendezvousPlan {
    pub t_depart_s: f64,
    pub t_arrive_s: f64,
    pub slot_hill_m: Vec3,
    /// Two-impulse cost when planned [m/s].
    pub dv_planned_m_s: f64,
    /// Fitted lead state and its epoch.
    pub(super) lead_ref: State6,
    pub(super) t_ref_s: f64,
    /// Chaser state on the arc after the departure burn, at the burn's time.
    pub(super) arc: State6,
    pub(super) t_arc_s: f64,
    /// The lead's and the arc's predictions last computed (time, state): the J2 model
    /// steps on from them each cycle instead of from the fits.
    lead_now: (f64, State6),
    arc_now: (f64, State6),
}

impl RendezvousPlan {
    /// The lead's and the chaser's predicted states at `t` (>= the last call's time for
    /// the J2 model to step on from there).
    fn predict(&mut self, t: f64, model: &OnboardModel) -> FfResult<(State6, State6)> {
        let step = |r: &State6, tr: f64, now: &mut (f64, State6)| -> FfResult<State6> {
            let x = if model.is_two_body() || t < now.0 {
                model.propagate(r, t - tr)?
            } else {
                model.propagate(&now.1, t - now.0)?
            };
            *now = (t, x);
            Ok(x)
        };
        let lead = step(&self.lead_ref, self.t_ref_s, &mut self.lead_now)?;
        let own = step(&self.arc, self.t_arc_s, &mut self.arc_now)?;
        Ok((lead, own))
    }
}

/// One chaser's fuel-aware guidance memory.
#[derive(Debug, Clone)]
pub struct RendezvousChaser {
    pub(super) lead_samples: VecDeque<(f64, Vec3)>,
    pub(super) own_samples: VecDeque<(f64, Vec3)>,
    prev_rel: Option<(f64, Vec3)>,
    /// Last sensed offset of every satellite, for the field's view (`field_view`).
    prev_seen: Vec<Option<(f64, Vec3)>>,
    pub phase: Phase,
    pub plan: Option<RendezvousPlan>,
    /// Re-plans after the first plan (prediction error past the threshold).
    pub replans: usize,
    /// Time of the arrival at the slot, when the plan was flown to its end [s].
    pub arrived_s: Option<f64>,
    /// Clearance failures of arcs clear as predicted but not at N sigma.
    pub sigma_retimes: usize,
}

pub(super) fn pos(s: &State6) -> Vec3 {
    Vec3::new(s[0], s[1], s[2])
}

pub(super) fn vel(s: &State6) -> Vec3 {
    Vec3::new(s[3], s[4], s[5])
}

pub(super) fn with_vel(s: &State6, v: Vec3) -> State6 {
    State6::new(s[0], s[1], s[2], v.x, v.y, v.z)
}

/// The slot's ECI state for the lead state `lead` (fixed in the lead's Hill frame).
pub(super) fn slot_state(lead: &State6, slot_hill: &Vec3) -> State6 {
    eci_state_from_rel_hill(
        lead,
        &State6::new(slot_hill.x, slot_hill.y, slot_hill.z, 0.0, 0.0, 0.0),
    )
}

/// Key of a grid time in the search's tables [ms]: the grid's sums of steps differ in
/// their last bits.
fn time_key(t: f64) -> i64 {
    (t * 1e3).round() as i64
}

/// Cheapest transfer from `own` (at `t_own`) to the slot of `lead` (at `t_lead`), on the
/// grid: departures `deps` (ascending, from `t_own` on), arrivals `tof_of(departure)`.
/// Both orbits are predicted by the onboard model; the arcs between those predictions
/// are two-body Lambert arcs (under the J2 model corrected when flown,
/// `burn_to_arrival`). Returns (cost, t_depart, t_arrive, departure velocity).
#[allow(clippy::too_many_arguments)]
fn search(
    own: &State6,
    t_own: f64,
    lead: &State6,
    t_lead: f64,
    slot: &Vec3,
    deps: &[f64],
    tof_of: &dyn Fn(f64) -> Vec<f64>,
    p: &FuelAwareParams,
    model: &OnboardModel,
    min_radius_m: f64,
) -> FfResult<Option<(f64, f64, f64, Vec3)>> {
    let mu = model.mu();
    let normal = pos(own).cross(&vel(own));
    // Every state the grid needs, predicted once (the J2 model steps along the grid).
    let own_at = model.sample(own, &deps.iter().map(|td| td - t_own).collect::<Vec<_>>())?;
    let mut arrivals: BTreeMap<i64, f64> = BTreeMap::new();
    for &td in deps {
        for ta in tof_of(td) {
            arrivals.entry(time_key(ta)).or_insert(ta);
        }
    }
    let dts: Vec<f64> = arrivals.values().map(|ta| ta - t_lead).collect();
    let slots: BTreeMap<i64, State6> = arrivals
        .keys()
        .copied()
        .zip(
            model
                .sample(lead, &dts)?
                .iter()
                .map(|l| slot_state(l, slot)),
        )
        .collect();
    let mut best: Option<(f64, f64, f64, Vec3)> = None;
    for (&td, c) in deps.iter().zip(&own_at) {
        for ta in tof_of(td) {
            let s = slots[&time_key(ta)];
            for arc in lambert(&pos(c), &pos(&s), ta - td, mu, &normal, p.max_revolutions) {
                if periapsis_radius(&pos(c), &arc.v1, mu) < min_radius_m {
                    continue;
                }
                let cost = (arc.v1 - vel(c)).norm() + (vel(&s) - arc.v2).norm();
                if !matches!(best, Some(b) if cost >= b.0) {
                    best = Some((cost, td, ta, arc.v1));
                }
            }
        }
    }
    Ok(best)
}

impl RendezvousChaser {
    pub fn new() -> Self {
        RendezvousChaser {
            lead_samples: VecDeque::new(),
            own_samples: VecDeque::new(),
            prev_rel: None,
            prev_seen: Vec::new(),
            phase: Phase::Gather,
            plan: None,
            replans: 0,
            arrived_s: None,
            sigma_retimes: 0,
        }
    }

    /// Own state estimate: a fit to the GPS positions since the last burn (the GPS
    /// state itself while fewer than three).
    pub(super) fn own_estimate(
        &self,
        t: f64,
        gps: &State6,
        model: &OnboardModel,
    ) -> FfResult<State6> {
        if self.own_samples.len() < 3 {
            return Ok(*gps);
        }
        let s: Vec<(f64, Vec3)> = self.own_samples.iter().copied().collect();
        fit_orbit(&s, t, gps, model)
    }

    pub(super) fn lead_estimate(
        &self,
        t: f64,
        guess: &State6,
        model: &OnboardModel,
    ) -> FfResult<State6> {
        let s: Vec<(f64, Vec3)> = self.lead_samples.iter().copied().collect();
        fit_orbit(&s, t, guess, model)
    }

    /// One cycle: Some(impulse, ECI) while the rendezvous guides (zero while waiting or
    /// coasting), None once the field guides.
    pub fn step(
        &mut self,
        index: usize,
        t: f64,
        gps: &State6,
        sensed: &[(usize, Vec3)],
        p: &FuelAwareParams,
        ctx: &PlanContext,
    ) -> FfResult<Option<Vec3>> {
        if self.phase == Phase::Field {
            return Ok(None);
        }
        // Any satellite within the field's range hands over to the field, except on a
        // planned arc: that meets its slot at speed (over 150 m/s in Table 1) and matches
        // the slot's velocity at the arrival, which the field could not do in time; its
        // passes near others are the safety check's to judge. Within two keep-out radii
        // of anyone the field always takes over.
        let coasting_in = self.phase == Phase::Coast;
        let too_close = sensed.iter().any(|(_, r)| {
            let d = r.norm();
            d < 2.0 * ctx.keep_out_m || (d < p.field_range_m && !coasting_in)
        });
        if too_close {
            self.phase = Phase::Field;
            return Ok(None);
        }
        let Some(lead_rel) = sensed.iter().find(|(j, _)| *j == ctx.lead).map(|(_, r)| *r) else {
            // The lead unseen: keep to the plan (coast) and gather nothing.
            return Ok(Some(Vec3::zeros()));
        };
        let model = &ctx.model;
        self.lead_samples.push_back((t, pos(gps) + lead_rel));
        self.own_samples.push_back((t, pos(gps)));
        while self.lead_samples.len() > p.fit_samples {
            self.lead_samples.pop_front();
        }
        while self.own_samples.len() > p.fit_samples {
            self.own_samples.pop_front();
        }
        // Lead velocity guess: own velocity plus the differenced offset (the fit removes
        // the differential-gravity error of this guess).
        let rel_rate = match self.prev_rel {
            Some((t0, r0)) if t > t0 => (lead_rel - r0) / (t - t0),
            _ => Vec3::zeros(),
        };
        self.prev_rel = Some((t, lead_rel));
        let lead_guess = |this: &Self| -> State6 {
            let p1 = this.lead_samples[this.lead_samples.len() - 1].1;
            with_vel(
                &State6::new(p1.x, p1.y, p1.z, 0.0, 0.0, 0.0),
                vel(gps) + rel_rate,
            )
        };
        let t_latest = ctx.duration_s - p.settle_s;
        if self.phase == Phase::Gather {
            if self.lead_samples.len() < p.fit_samples {
                return Ok(Some(Vec3::zeros()));
            }
            let lead = self.lead_estimate(t, &lead_guess(self), model)?;
            let own = self.own_estimate(t, gps, model)?;
            let slot = p.slots_hill_m[index].unwrap_or_else(|| {
                let mut u = hill_from_eci(&lead) * (pos(&own) - pos(&lead));
                if ctx.planar {
                    u.z = 0.0;
                }
                u.normalize() * ctx.spacing_m
            });
            let step = p.search_step_s;
            let deps: Vec<f64> = (0..)
                .map(|k| t + k as f64 * step)
                .take_while(|td| *td + step <= t_latest)
                .collect();
            let coarse = |td: f64| -> Vec<f64> {
                (1..)
                    .map(|k| td + k as f64 * step)
                    .take_while(|ta| *ta <= t_latest)
                    .collect()
            };
            let Some((_, td0, ta0, _)) = search(
                &own,
                t,
                &lead,
                t,
                &slot,
                &deps,
                &coarse,
                p,
                model,
                ctx.min_radius_m,
            )?
            else {
                self.phase = Phase::Field;
                return Ok(None);
            };
            // Refine on the guidance-period grid around the coarse optimum.
            let g = ctx.guidance_period_s;
            let m = (step / g).round() as i64;
            let fine_deps: Vec<f64> = (-m..=m)
                .map(|k| td0 + k as f64 * g)
                .filter(|td| *td >= t)
                .collect();
            let fine = |td: f64| -> Vec<f64> {
                (-m..=m)
                    .map(|k| ta0 + k as f64 * g)
                    .filter(|ta| *ta > td && *ta <= t_latest)
                    .collect()
            };
            let (cost, td, ta, _) = search(
                &own,
                t,
                &lead,
                t,
                &slot,
                &fine_deps,
                &fine,
                p,
                model,
                ctx.min_radius_m,
            )?
            .expect("the coarse optimum lies on the fine grid");
            self.plan = Some(RendezvousPlan {
                t_depart_s: td,
                t_arrive_s: ta,
                slot_hill_m: slot,
                dv_planned_m_s: cost,
                lead_ref: lead,
                t_ref_s: t,
                arc: own,
                t_arc_s: t,
                lead_now: (t, lead),
                arc_now: (t, own),
            });
            self.phase = Phase::Wait;
        }
        let half = 0.5 * ctx.guidance_period_s;
        match self.phase {
            Phase::Wait => {
                let plan = self.plan.as_ref().expect("a plan while waiting");
                if t + half < plan.t_depart_s {
                    return Ok(Some(Vec3::zeros()));
                }
                let ta = plan.t_arrive_s;
                let dv = self.burn_to_arrival(t, gps, ta, &lead_guess(self), ctx)?;
                self.phase = Phase::Coast;
                Ok(Some(dv))
            }
            Phase::Coast => {
                let mut plan = self.plan.clone().expect("a plan while coasting");
                if t + half >= plan.t_arrive_s {
                    let lead = self.lead_estimate(t, &lead_guess(self), model)?;
                    let own = self.own_estimate(t, gps, model)?;
                    let slot = slot_state(&lead, &plan.slot_hill_m);
                    self.phase = Phase::Field;
                    self.arrived_s = Some(t);
                    return Ok(Some(vel(&slot) - vel(&own)));
                }
                let (lead_pred, own_pred) = plan.predict(t, model)?;
                self.plan = Some(plan.clone());
                let err = (pos(&lead_pred) - pos(&own_pred) - lead_rel).norm();
                let mut dv = Vec3::zeros();
                if err > p.replan_error_m && plan.t_arrive_s - t > 2.0 * ctx.guidance_period_s {
                    self.replans += 1;
                    dv = self.burn_to_arrival(t, gps, plan.t_arrive_s, &lead_guess(self), ctx)?;
                }
                // Clearance of the rest of the arc from the others, held where they are
                // in the lead's Hill frame (a formed satellite stays near its place).
                let near = sensed.iter().any(|(_, r)| r.norm() < CLEARANCE_WATCH_M);
                if near {
                    let clear = ctx.keep_out_m + p.replan_error_m;
                    let others: Vec<Vec3> = sensed.iter().map(|(_, r)| *r - lead_rel).collect();
                    let plan = self.plan.as_ref().expect("a plan while coasting");
                    let guess = lead_guess(self);
                    let sig = self.clearance_sigma(t, gps, &guess, p.safety_n_sigma, ctx)?;
                    let c = arc_clearance(plan, t, &others, model, sig.as_ref())?;
                    if !c.passes(clear, ctx.keep_out_m) {
                        self.replans += 1;
                        if c.min_distance_m >= clear {
                            self.sigma_retimes += 1;
                        }
                        let before = self.plan.clone().expect("a plan");
                        match self.clear_arrival(
                            t,
                            gps,
                            &others,
                            clear,
                            sig.as_ref(),
                            &guess,
                            ctx,
                        )? {
                            Some(d) => dv += d,
                            None => {
                                self.plan = Some(before);
                                self.phase = Phase::Field;
                                return Ok(None);
                            }
                        }
                    }
                }
                Ok(Some(dv))
            }
            _ => Ok(Some(Vec3::zeros())),
        }
    }

    /// Burn now onto the cheapest arc that reaches the slot at `t_arrive` (fresh
    /// estimates of both orbits); the plan's prediction restarts from here. Under the J2
    /// model the chosen Lambert arc is corrected to arrive under J2 (kept as it is if the
    /// correction does not converge). Without any arc to that arrival nothing is burnt.
    pub(super) fn burn_to_arrival(
        &mut self,
        t: f64,
        gps: &State6,
        t_arrive: f64,
        lead_guess: &State6,
        ctx: &PlanContext,
    ) -> FfResult<Vec3> {
        Ok(self
            .burn_onto_arc(t, gps, t_arrive, lead_guess, ctx)?
            .unwrap_or_else(Vec3::zeros))
    }

    /// As `burn_to_arrival`, None when no arc reaches the slot at `t_arrive` (the plan
    /// then coasts from here on the chaser's own orbit).
    pub(super) fn burn_onto_arc(
        &mut self,
        t: f64,
        gps: &State6,
        t_arrive: f64,
        lead_guess: &State6,
        ctx: &PlanContext,
    ) -> FfResult<Option<Vec3>> {
        let model = &ctx.model;
        let mu = model.mu();
        let lead = self.lead_estimate(t, lead_guess, model)?;
        let own = self.own_estimate(t, gps, model)?;
        let plan = self.plan.as_mut().expect("a plan to fly");
        let s = slot_state(&model.propagate(&lead, t_arrive - t)?, &plan.slot_hill_m);
        let normal = pos(&own).cross(&vel(&own));
        let best = lambert(&pos(&own), &pos(&s), t_arrive - t, mu, &normal, 5)
            .into_iter()
            .filter(|a| periapsis_radius(&pos(&own), &a.v1, mu) >= ctx.min_radius_m)
            .map(|a| ((a.v1 - vel(&own)).norm() + (vel(&s) - a.v2).norm(), a.v1))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        let dv =
            best.map(
                |(_, v1)| match model.correct_arc(&pos(&own), &v1, &pos(&s), t_arrive - t) {
                    Some((w1, _)) => w1 - vel(&own),
                    None => v1 - vel(&own),
                },
            );
        plan.lead_ref = lead;
        plan.t_ref_s = t;
        plan.t_arrive_s = t_arrive;
        plan.arc = with_vel(&own, vel(&own) + dv.unwrap_or_else(Vec3::zeros));
        plan.t_arc_s = t;
        plan.lead_now = (t, plan.lead_ref);
        plan.arc_now = (t, plan.arc);
        // Own samples before the burn no longer fit one orbit.
        self.restart_own_samples(t, gps);
        Ok(dv)
    }
}

/// Relative speed above which a sensed satellite counts as in transit [m/s].
pub const TRANSIT_SPEED_M_S: f64 = 5.0;

impl RendezvousChaser {
    /// The satellites the field of a formed fuel-aware chaser reacts to: the lead, and
    /// every other satellite that is not passing at more than `TRANSIT_SPEED_M_S` (from
    /// its differenced offsets) or that is within `guard_m`. A passing satellite flies
    /// its own planned arc, whose clearance its planner keeps; following its valley
    /// would cost dV and protect nothing.
    pub fn field_view(
        &mut self,
        t: f64,
        sensed: &[(usize, Vec3)],
        lead: usize,
        guard_m: f64,
    ) -> Vec<(usize, Vec3)> {
        let mut out = Vec::with_capacity(sensed.len());
        for (j, r) in sensed {
            if self.prev_seen.len() <= *j {
                self.prev_seen.resize(*j + 1, None);
            }
            let fast = match self.prev_seen[*j] {
                Some((t0, r0)) if t > t0 => (r - r0).norm() / (t - t0) > TRANSIT_SPEED_M_S,
                _ => false,
            };
            self.prev_seen[*j] = Some((t, *r));
            if *j == lead || !fast || r.norm() < guard_m {
                out.push((*j, *r));
            }
        }
        out
    }
}

impl Default for RendezvousChaser {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
#[path = "fuel_aware_tests.rs"]
mod tests;
