//! Fuel-aware chaser guidance: a planned two-impulse rendezvous to the chaser's slot,
//! re-planned only when the sensed lead departs from the plan's prediction, with the
//! potential field taking over near the others (`docs/models/fuel_aware_guidance.md`).
//!
//! Per cycle, a chaser in this mode:
//! 1. gathers `fit_samples` positions of the lead (own GPS position plus the sensed
//!    offset) and fits a two-body orbit to them (Gauss-Newton, onboard model);
//! 2. searches departure times and flight times on a grid within the window (arrival at
//!    least `settle_s` before its end) for the cheapest Lambert transfer from its own
//!    predicted orbit to its slot (a point fixed in the lead's Hill frame), then refines
//!    on the guidance-period grid;
//! 3. waits, burns at the departure (re-solved from fresh estimates), coasts; each cycle
//!    it compares the sensed lead offset with the plan's prediction and, past
//!    `replan_error_m`, re-targets the same arrival from where it is;
//! 4. at the arrival matches the slot's velocity and hands over to the field, as it
//!    does at once when any satellite comes within `field_range_m`.

use super::two_body::{lambert, periapsis_radius, propagate_kepler};
use crate::error::FfResult;
use crate::frames::{eci_state_from_rel_hill, hill_from_eci};
use crate::{State6, Vec3};
use nalgebra::{SMatrix, SVector};
use std::collections::VecDeque;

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
}

/// What the planner needs besides its own settings.
#[derive(Debug, Clone, Copy)]
pub struct PlanContext {
    pub lead: usize,
    pub mu: f64,
    pub spacing_m: f64,
    pub keep_out_m: f64,
    pub planar: bool,
    pub guidance_period_s: f64,
    pub duration_s: f64,
    /// Transfers whose periapsis lies below this radius are not flown [m].
    pub min_radius_m: f64,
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
    lead_ref: State6,
    t_ref_s: f64,
    /// Chaser state on the arc after the departure burn, at the burn's time.
    arc: State6,
    t_arc_s: f64,
}

/// One chaser's fuel-aware guidance memory.
#[derive(Debug, Clone)]
pub struct RendezvousChaser {
    lead_samples: VecDeque<(f64, Vec3)>,
    own_samples: VecDeque<(f64, Vec3)>,
    prev_rel: Option<(f64, Vec3)>,
    /// Last sensed offset of every satellite, for the field's view (`field_view`).
    prev_seen: Vec<Option<(f64, Vec3)>>,
    pub phase: Phase,
    pub plan: Option<RendezvousPlan>,
    /// Re-plans after the first plan (prediction error past the threshold).
    pub replans: usize,
}

fn pos(s: &State6) -> Vec3 {
    Vec3::new(s[0], s[1], s[2])
}

fn vel(s: &State6) -> Vec3 {
    Vec3::new(s[3], s[4], s[5])
}

fn with_vel(s: &State6, v: Vec3) -> State6 {
    State6::new(s[0], s[1], s[2], v.x, v.y, v.z)
}

/// Two-body state at `t_ref` that best fits the positions `samples` (time, ECI) in least
/// squares, from `guess` (Gauss-Newton, finite-difference Jacobian).
pub fn fit_orbit(samples: &[(f64, Vec3)], t_ref: f64, guess: &State6, mu: f64) -> FfResult<State6> {
    let mut x = *guess;
    let steps = [1.0, 1.0, 1.0, 1e-3, 1e-3, 1e-3];
    for _ in 0..10 {
        let mut jtj = SMatrix::<f64, 6, 6>::zeros();
        let mut jtr = SVector::<f64, 6>::zeros();
        for (t, p) in samples {
            let base = pos(&propagate_kepler(&x, t - t_ref, mu)?);
            let res = p - base;
            let mut jac = SMatrix::<f64, 3, 6>::zeros();
            for (k, h) in steps.iter().enumerate() {
                let mut xp = x;
                xp[k] += h;
                let col = (pos(&propagate_kepler(&xp, t - t_ref, mu)?) - base) / *h;
                jac.set_column(k, &col);
            }
            jtj += jac.transpose() * jac;
            jtr += jac.transpose() * res;
        }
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

/// The slot's ECI state for the lead state `lead` (fixed in the lead's Hill frame).
fn slot_state(lead: &State6, slot_hill: &Vec3) -> State6 {
    eci_state_from_rel_hill(
        lead,
        &State6::new(slot_hill.x, slot_hill.y, slot_hill.z, 0.0, 0.0, 0.0),
    )
}

/// Cheapest transfer from `own` (at `t_own`) to the slot of `lead` (at `t_lead`), on the
/// grid: departures from `t0` in steps of `step`, arrivals up to `t_latest`. Returns
/// (cost, t_depart, t_arrive, departure velocity).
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
    mu: f64,
    min_radius_m: f64,
) -> FfResult<Option<(f64, f64, f64, Vec3)>> {
    let normal = pos(own).cross(&vel(own));
    let mut best: Option<(f64, f64, f64, Vec3)> = None;
    for &td in deps {
        let c = propagate_kepler(own, td - t_own, mu)?;
        for ta in tof_of(td) {
            let s = slot_state(&propagate_kepler(lead, ta - t_lead, mu)?, slot);
            for arc in lambert(&pos(&c), &pos(&s), ta - td, mu, &normal, p.max_revolutions) {
                if periapsis_radius(&pos(&c), &arc.v1, mu) < min_radius_m {
                    continue;
                }
                let cost = (arc.v1 - vel(&c)).norm() + (vel(&s) - arc.v2).norm();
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
        }
    }

    /// Own state estimate: a fit to the GPS positions since the last burn (the GPS
    /// state itself while fewer than three).
    fn own_estimate(&self, t: f64, gps: &State6, mu: f64) -> FfResult<State6> {
        if self.own_samples.len() < 3 {
            return Ok(*gps);
        }
        let s: Vec<(f64, Vec3)> = self.own_samples.iter().copied().collect();
        fit_orbit(&s, t, gps, mu)
    }

    fn lead_estimate(&self, t: f64, guess: &State6, mu: f64) -> FfResult<State6> {
        let s: Vec<(f64, Vec3)> = self.lead_samples.iter().copied().collect();
        fit_orbit(&s, t, guess, mu)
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
        let mu = ctx.mu;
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
            let lead = self.lead_estimate(t, &lead_guess(self), mu)?;
            let own = self.own_estimate(t, gps, mu)?;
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
                mu,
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
                mu,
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
                let dv =
                    self.burn_to_arrival(t, gps, ta, &lead_guess(self), mu, ctx.min_radius_m)?;
                self.phase = Phase::Coast;
                Ok(Some(dv))
            }
            Phase::Coast => {
                let plan = self.plan.clone().expect("a plan while coasting");
                if t + half >= plan.t_arrive_s {
                    let lead = self.lead_estimate(t, &lead_guess(self), mu)?;
                    let own = self.own_estimate(t, gps, mu)?;
                    let slot = slot_state(&lead, &plan.slot_hill_m);
                    self.phase = Phase::Field;
                    return Ok(Some(vel(&slot) - vel(&own)));
                }
                let lead_pred = propagate_kepler(&plan.lead_ref, t - plan.t_ref_s, mu)?;
                let own_pred = propagate_kepler(&plan.arc, t - plan.t_arc_s, mu)?;
                let err = (pos(&lead_pred) - pos(&own_pred) - lead_rel).norm();
                let mut dv = Vec3::zeros();
                if err > p.replan_error_m && plan.t_arrive_s - t > 2.0 * ctx.guidance_period_s {
                    self.replans += 1;
                    dv = self.burn_to_arrival(
                        t,
                        gps,
                        plan.t_arrive_s,
                        &lead_guess(self),
                        mu,
                        ctx.min_radius_m,
                    )?;
                }
                // Clearance of the rest of the arc from the others, held where they are
                // in the lead's Hill frame (a formed satellite stays near its place).
                let near = sensed.iter().any(|(_, r)| r.norm() < CLEARANCE_WATCH_M);
                if near {
                    let clear = ctx.keep_out_m + p.replan_error_m;
                    let others: Vec<Vec3> = sensed.iter().map(|(_, r)| *r - lead_rel).collect();
                    let plan = self.plan.as_ref().expect("a plan while coasting");
                    if arc_min_distance(plan, t, &others, mu)? < clear {
                        self.replans += 1;
                        let before = self.plan.clone().expect("a plan");
                        match self.clear_arrival(t, gps, &others, clear, &lead_guess(self), ctx)? {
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
    /// estimates of both orbits); the plan's prediction restarts from here.
    fn burn_to_arrival(
        &mut self,
        t: f64,
        gps: &State6,
        t_arrive: f64,
        lead_guess: &State6,
        mu: f64,
        min_radius_m: f64,
    ) -> FfResult<Vec3> {
        let lead = self.lead_estimate(t, lead_guess, mu)?;
        let own = self.own_estimate(t, gps, mu)?;
        let plan = self.plan.as_mut().expect("a plan to fly");
        let s = slot_state(
            &propagate_kepler(&lead, t_arrive - t, mu)?,
            &plan.slot_hill_m,
        );
        let normal = pos(&own).cross(&vel(&own));
        let best = lambert(&pos(&own), &pos(&s), t_arrive - t, mu, &normal, 5)
            .into_iter()
            .filter(|a| periapsis_radius(&pos(&own), &a.v1, mu) >= min_radius_m)
            .map(|a| ((a.v1 - vel(&own)).norm() + (vel(&s) - a.v2).norm(), a.v1))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        let dv = match best {
            Some((_, v1)) => v1 - vel(&own),
            None => Vec3::zeros(),
        };
        plan.lead_ref = lead;
        plan.t_ref_s = t;
        plan.t_arrive_s = t_arrive;
        plan.arc = with_vel(&own, vel(&own) + dv);
        plan.t_arc_s = t;
        // Own samples before the burn no longer fit one orbit.
        self.own_samples.clear();
        self.own_samples.push_back((t, pos(gps)));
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

/// Distance within which a coasting chaser checks its arc's clearance from others [m].
const CLEARANCE_WATCH_M: f64 = 50e3;
/// Sampling step of the clearance check along the arc [s].
const CLEARANCE_STEP_S: f64 = 5.0;
/// Arrival shifts tried, in guidance periods either way, to clear the others.
const ARRIVAL_SHIFTS: i64 = 20;

/// Smallest distance of the plan's arc, from `t` to its arrival, to the points `others`
/// held fixed (offsets from the lead at `t`, ECI) in the lead's Hill frame.
fn arc_min_distance(plan: &RendezvousPlan, t: f64, others: &[Vec3], mu: f64) -> FfResult<f64> {
    let lead_now = propagate_kepler(&plan.lead_ref, t - plan.t_ref_s, mu)?;
    let hill_now = hill_from_eci(&lead_now);
    let held: Vec<Vec3> = others.iter().map(|o| hill_now * o).collect();
    let mut dmin = f64::INFINITY;
    let mut prev: Option<Vec3> = None;
    let mut tau = t;
    loop {
        let lead = propagate_kepler(&plan.lead_ref, tau - plan.t_ref_s, mu)?;
        let own = propagate_kepler(&plan.arc, tau - plan.t_arc_s, mu)?;
        let own_hill = hill_from_eci(&lead) * (pos(&own) - pos(&lead));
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
        if tau >= plan.t_arrive_s {
            break;
        }
        tau = (tau + CLEARANCE_STEP_S).min(plan.t_arrive_s);
    }
    Ok(dmin)
}

impl RendezvousChaser {
    /// Re-target the slot at a nearby arrival time whose arc clears `others` by `clear`;
    /// the cheapest such arc is flown (its impulse returned), None if none clears.
    fn clear_arrival(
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
        let samples = (self.lead_samples.clone(), self.own_samples.clone());
        let keep = self.plan.clone();
        let mut best: Option<(f64, Vec3, RendezvousPlan)> = None;
        for k in -ARRIVAL_SHIFTS..=ARRIVAL_SHIFTS {
            let ta = base + k as f64 * g;
            if ta < t + 2.0 * g || ta > ctx.duration_s {
                continue;
            }
            (self.lead_samples, self.own_samples) = samples.clone();
            self.plan = keep.clone();
            let dv = self.burn_to_arrival(t, gps, ta, lead_guess, ctx.mu, ctx.min_radius_m)?;
            let cand = self.plan.clone().expect("a plan");
            let ok = arc_min_distance(&cand, t, others, ctx.mu)? >= clear;
            if ok && !matches!(&best, Some(b) if dv.norm() >= b.0) {
                best = Some((dv.norm(), dv, cand));
            }
        }
        (self.lead_samples, self.own_samples) = samples;
        self.plan = keep;
        Ok(best.map(|(_, dv, plan)| {
            self.plan = Some(plan);
            self.own_samples.clear();
            self.own_samples.push_back((t, pos(gps)));
            dv
        }))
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
