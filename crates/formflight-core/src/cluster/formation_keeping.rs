//! Station keeping of a held formation: each chaser estimates its state relative to the
//! lead from its sensed positions and corrects with two impulses when its predicted
//! departure from its reference passes a deadband (`docs/models/natural_formations.md`).
//!
//! Per guidance cycle the chaser records the lead's sensed offset in the lead's Hill
//! axes (the lead's position from its own GPS plus the offset, the velocity direction
//! from its own). At each control instant it fits its relative state to the last
//! `fit_samples` samples (least squares through the onboard linear J2 model, its own
//! impulses in between carried by the model), predicts
//! the error against its reference over one control period and, past the deadband,
//! burns onto the arc that meets the reference `correction_time_s` later, where it
//! matches the reference's velocity. Before it burns it checks the arc against the
//! others' predictions (`collision_check`, their states fitted from their sensed
//! positions the same way) at `safety_n_sigma`; an arc that fails is replaced by the half
//! as long one, and when that fails too the burn is vetoed.

use super::collision_check::{clearance, fit_covariance};
use super::natural_formation::{FormationDesign, RelativeRates};
use crate::error::FfResult;
use crate::frames::{eci_from_hill, hill_from_eci};
use crate::relative::two_impulse::two_impulse_from_stm;
use crate::{State6, Vec3};
use nalgebra::{SMatrix, SVector};
use std::collections::VecDeque;

/// Settings of the station keeping (the scenario's `[formation]` table).
#[derive(Debug, Clone, PartialEq)]
pub struct KeepingParams {
    /// Interval between deadband checks [s] (a multiple of the guidance period).
    pub control_period_s: f64,
    /// Largest predicted position error left uncorrected [m].
    pub deadband_m: f64,
    /// Duration of a correction, first impulse to second [s].
    pub correction_time_s: f64,
    /// Sensed positions in a relative-state fit [-].
    pub fit_samples: usize,
    /// Distance at N sigma an arc must keep from the others beyond the keep-out; 0 = off.
    pub safety_n_sigma: f64,
    pub keep_out_m: f64,
    /// Per-axis noise of the sensed relative positions the fits assume [m].
    pub sensing_sigma_m: f64,
}

/// One chaser's station-keeping memory.
#[derive(Debug, Clone, Default)]
pub struct FormationKeeper {
    /// (time, own position relative to the lead in the lead's Hill axes).
    samples: VecDeque<(f64, Vec3)>,
    /// (time, impulse in the lead's Hill axes) of its own burns within the samples' span.
    burns: VecDeque<(f64, Vec3)>,
    /// Arrival time of the correction under way.
    pending_s: Option<f64>,
    /// The others' positions relative to the lead (lead's Hill axes), by satellite index.
    others: Vec<VecDeque<(f64, Vec3)>>,
    /// Corrections started so far.
    pub corrections: usize,
    /// Corrections not flown because no arc passed the collision-risk check.
    pub vetoes: usize,
}

/// Least-squares relative state at `t` from positions `samples` through the linear J2
/// model, the impulses `burns` in between carried by it (None with fewer than `need`).
fn fit(
    samples: &VecDeque<(f64, Vec3)>,
    burns: &VecDeque<(f64, Vec3)>,
    t: f64,
    rates: &RelativeRates,
    need: usize,
) -> Option<State6> {
    if samples.len() < need.max(3) {
        return None;
    }
    let mut ata = SMatrix::<f64, 6, 6>::zeros();
    let mut atb = SVector::<f64, 6>::zeros();
    for (tk, p) in samples {
        let h = rates.stm(tk - t).fixed_rows::<3>(0).into_owned();
        // x(t_k) = Phi(t_k - t) x(t) - Phi(t_k - t_b) dv for each burn t_k <= t_b < t.
        let mut y = *p;
        for (tb, dv) in burns.iter().filter(|(tb, _)| *tk <= *tb && *tb < t) {
            let phi = rates.stm(tk - tb);
            y += phi.fixed_view::<3, 3>(0, 3) * dv;
        }
        ata += h.transpose() * h;
        atb += h.transpose() * y;
    }
    ata.lu().solve(&atb)
}

/// The lead's Hill axes as the chaser knows them: position from its GPS plus the sensed
/// offset, velocity its own (the frame's normal to a few 1e-4 rad at km separations).
fn lead_axes(gps: &State6, lead_rel_eci: &Vec3) -> State6 {
    State6::new(
        gps[0] + lead_rel_eci.x,
        gps[1] + lead_rel_eci.y,
        gps[2] + lead_rel_eci.z,
        gps[3],
        gps[4],
        gps[5],
    )
}

impl FormationKeeper {
    pub fn new() -> Self {
        Self::default()
    }

    fn estimate(&self, t: f64, design: &FormationDesign, need: usize) -> Option<State6> {
        fit(&self.samples, &self.burns, t, &design.rates, need)
    }

    /// Does the arc from `planned` (own state at `t` after the burn) keep the distance at
    /// N sigma from the lead and every fitted other over `horizon_s`?
    #[allow(clippy::too_many_arguments)]
    fn arc_is_clear(
        &self,
        index: usize,
        lead: usize,
        t: f64,
        planned: &State6,
        design: &FormationDesign,
        p: &KeepingParams,
        horizon_s: f64,
        step_s: f64,
    ) -> FfResult<bool> {
        if p.safety_n_sigma <= 0.0 {
            return Ok(true);
        }
        let rates = &design.rates;
        let sigma = p.sensing_sigma_m.max(1e-6);
        let times = |q: &VecDeque<(f64, Vec3)>| q.iter().map(|s| s.0 - t).collect::<Vec<_>>();
        let p_own = fit_covariance(rates, &times(&self.samples), sigma)?;
        let none = VecDeque::new();
        let mut tracks = vec![(State6::zeros(), crate::relative::Mat6::zeros())];
        for (j, q) in self.others.iter().enumerate() {
            if j == index || j == lead {
                continue;
            }
            if let Some(xj) = fit(q, &none, t, rates, p.fit_samples) {
                // Its offset from the lead is the difference of two sensed positions.
                let pj = fit_covariance(rates, &times(q), sigma * 2f64.sqrt())?;
                tracks.push((xj, pj));
            }
        }
        for (xj, pj) in &tracks {
            let c = clearance(
                planned,
                &p_own,
                xj,
                pj,
                rates,
                horizon_s,
                step_s,
                p.safety_n_sigma,
            )?;
            if c.n_sigma_distance_m <= p.keep_out_m {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// One guidance cycle of chaser `index`: the impulse to apply now [m/s, ECI].
    /// `control` is true at the control instants (deadband checks).
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        index: usize,
        lead: usize,
        t: f64,
        gps: &State6,
        sensed: &[(usize, Vec3)],
        design: &FormationDesign,
        p: &KeepingParams,
        control: bool,
        guidance_period_s: f64,
    ) -> FfResult<Vec3> {
        let Some(lead_rel) = sensed.iter().find(|(j, _)| *j == lead).map(|s| s.1) else {
            return Ok(Vec3::zeros());
        };
        let axes = lead_axes(gps, &lead_rel);
        let hill = hill_from_eci(&axes);
        self.samples.push_back((t, -(hill * lead_rel)));
        while self.samples.len() > p.fit_samples {
            self.samples.pop_front();
        }
        for (j, r) in sensed.iter().filter(|(j, _)| *j != lead) {
            if self.others.len() <= *j {
                self.others.resize(*j + 1, VecDeque::new());
            }
            let q = &mut self.others[*j];
            q.push_back((t, hill * (r - lead_rel)));
            while q.len() > p.fit_samples {
                q.pop_front();
            }
        }
        let oldest = self.samples.front().map_or(t, |s| s.0);
        while self.burns.front().is_some_and(|b| b.0 < oldest) {
            self.burns.pop_front();
        }
        let half = 0.5 * guidance_period_s;
        if let Some(ta) = self.pending_s {
            if t + half < ta {
                return Ok(Vec3::zeros());
            }
            // Arrival: match the reference's velocity.
            self.pending_s = None;
            let Some(x) = self.estimate(t, design, p.fit_samples) else {
                return Ok(Vec3::zeros());
            };
            let r = design.reference(index, t);
            let dv = Vec3::new(r[3] - x[3], r[4] - x[4], r[5] - x[5]);
            self.burns.push_back((t, dv));
            return Ok(eci_from_hill(&axes) * dv);
        }
        if !control {
            return Ok(Vec3::zeros());
        }
        let Some(x) = self.estimate(t, design, p.fit_samples) else {
            return Ok(Vec3::zeros());
        };
        let steps = (p.control_period_s / guidance_period_s).round().max(1.0) as usize;
        let worst = (0..=steps)
            .map(|k| {
                let tau = k as f64 * guidance_period_s;
                let e = design.rates.propagate(&x, tau) - design.reference(index, t + tau);
                e.fixed_rows::<3>(0).norm()
            })
            .fold(0.0, f64::max);
        if worst <= p.deadband_m {
            return Ok(Vec3::zeros());
        }
        let full = p.correction_time_s;
        let half_arc =
            ((0.5 * full / guidance_period_s).round() * guidance_period_s).max(guidance_period_s);
        for tc in [full, half_arc] {
            let target = design.reference(index, t + tc);
            let (dv1, _) = two_impulse_from_stm(&design.rates.stm(tc), &x, &target)?;
            let mut planned = x;
            for k in 0..3 {
                planned[3 + k] += dv1[k];
            }
            let horizon = tc + p.control_period_s;
            if self.arc_is_clear(
                index,
                lead,
                t,
                &planned,
                design,
                p,
                horizon,
                guidance_period_s,
            )? {
                self.pending_s = Some(t + tc);
                self.corrections += 1;
                self.burns.push_back((t, dv1));
                return Ok(eci_from_hill(&axes) * dv1);
            }
        }
        self.vetoes += 1;
        Ok(Vec3::zeros())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cluster::natural_formation::{FormationShape, RelativeRates};
    use crate::dynamics::Gravity;

    #[test]
    fn fit_recovers_the_state_across_an_own_burn() {
        // Closed-form truth: positions of the linear J2 motion, with an impulse between the
        // samples; the fit through the model (burn included) must return the state at t.
        let g = Gravity::egm2008(2).unwrap();
        let rates = RelativeRates::j2(&g, 6878e3, 0.2).unwrap();
        let design =
            FormationDesign::new(FormationShape::Circular, rates, 1000.0, 3, 0, 0.0, vec![])
                .unwrap();
        let x0 = State6::new(200.0, -800.0, 300.0, 0.1, -0.45, -0.2);
        let (tb, dv) = (150.0, Vec3::new(0.02, -0.01, 0.03));
        let mut after = rates.propagate(&x0, tb);
        for k in 0..3 {
            after[3 + k] += dv[k];
        }
        let at = |t: f64| {
            if t <= tb {
                rates.propagate(&x0, t)
            } else {
                rates.propagate(&after, t - tb)
            }
        };
        let mut keeper = FormationKeeper::new();
        for k in 0..10 {
            let t = 30.0 * k as f64;
            keeper
                .samples
                .push_back((t, at(t).fixed_rows::<3>(0).into_owned()));
        }
        keeper.burns.push_back((tb, dv));
        let x = keeper.estimate(270.0, &design, 10).unwrap();
        let e = x - at(270.0);
        assert!(e.fixed_rows::<3>(0).norm() < 1e-6, "{e}");
        assert!(e.fixed_rows::<3>(3).norm() < 1e-9, "{e}");
        // Without the burn in the model the fit is off by about the impulse.
        keeper.burns.clear();
        let off = keeper.estimate(270.0, &design, 10).unwrap() - at(270.0);
        assert!(off.fixed_rows::<3>(3).norm() > 1e-3);
    }
}

#[cfg(test)]
mod safety_tests {
    use super::*;
    use crate::cluster::natural_formation::{FormationShape, RelativeRates};
    use crate::dynamics::Gravity;

    fn params() -> KeepingParams {
        KeepingParams {
            control_period_s: 600.0,
            deadband_m: 10.0,
            correction_time_s: 1200.0,
            fit_samples: 20,
            safety_n_sigma: 3.0,
            keep_out_m: 200.0,
            sensing_sigma_m: 1.0,
        }
    }

    /// The decision at 570 s of a chaser 100 m along-track off its reference (a correction
    /// is due) beside another satellite on the chaser's own motion shifted by `delta` along
    /// Hill axis `axis`, both from 20 noise-free samples of the linear model:
    /// (impulse, corrections, vetoes).
    fn decide_with_other_at(axis: usize, delta: f64) -> (Vec3, usize, usize) {
        let g = Gravity::egm2008(2).unwrap();
        let rates = RelativeRates::j2(&g, 6878e3, 0.0).unwrap();
        let design =
            FormationDesign::new(FormationShape::Circular, rates, 1000.0, 3, 0, 0.0, vec![])
                .unwrap();
        let mut own = design.reference(1, 570.0);
        own[1] += 100.0;
        let mut other = own;
        other[axis] += delta;
        let at = |x: &State6, t: f64| {
            rates
                .propagate(x, t - 570.0)
                .fixed_rows::<3>(0)
                .into_owned()
        };
        let mut k = FormationKeeper::new();
        k.others.resize(3, VecDeque::new());
        for i in 0..19 {
            let t = 30.0 * i as f64;
            k.samples.push_back((t, at(&own, t)));
            k.others[2].push_back((t, at(&other, t)));
        }
        // The 570 s sample comes through step(); with the lead at (r, 0, 0) moving along +y
        // the Hill axes are the ECI ones.
        let (p_own, p_other) = (at(&own, 570.0), at(&other, 570.0));
        let gps = State6::new(6878e3 + p_own.x, p_own.y, p_own.z, 0.0, 7600.0, 0.0);
        let sensed = [(0usize, -p_own), (2usize, p_other - p_own)];
        let dv = k
            .step(1, 0, 570.0, &gps, &sensed, &design, &params(), true, 30.0)
            .unwrap();
        (dv, k.corrections, k.vetoes)
    }

    #[test]
    fn correction_is_flown_when_the_others_are_clear() {
        // The other satellite 2 km along-track of the chaser's own motion (an along-track
        // shift of a linear solution is one): the arc stays clear.
        let (dv, corrections, vetoes) = decide_with_other_at(1, 2000.0);
        assert!(dv.norm() > 0.0, "{dv}");
        assert_eq!((corrections, vetoes), (1, 0));
    }

    #[test]
    fn correction_is_vetoed_when_another_sits_on_the_arc() {
        // The other satellite 50 m from the chaser and moving with it: every arc starts
        // inside the keep-out, so both candidates fail and nothing is burnt.
        let (dv, corrections, vetoes) = decide_with_other_at(0, 50.0);
        assert_eq!(dv, Vec3::zeros());
        assert_eq!((corrections, vetoes), (0, 1));
    }
}
