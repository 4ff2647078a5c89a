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
//! matches the reference's velocity.

use super::natural_formation::FormationDesign;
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
    /// Corrections started so far.
    pub corrections: usize,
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

    /// Least-squares relative state at `t` from the samples (None with fewer than needed).
    fn estimate(&self, t: f64, design: &FormationDesign, need: usize) -> Option<State6> {
        if self.samples.len() < need.max(3) {
            return None;
        }
        let mut ata = SMatrix::<f64, 6, 6>::zeros();
        let mut atb = SVector::<f64, 6>::zeros();
        for (tk, p) in &self.samples {
            let h = design.rates.stm(tk - t).fixed_rows::<3>(0).into_owned();
            // x(t_k) = Phi(t_k - t) x(t) - Phi(t_k - t_b) dv for each burn t_k <= t_b < t.
            let mut y = *p;
            for (tb, dv) in self.burns.iter().filter(|(tb, _)| *tk <= *tb && *tb < t) {
                let phi = design.rates.stm(tk - tb);
                y += phi.fixed_view::<3, 3>(0, 3) * dv;
            }
            ata += h.transpose() * h;
            atb += h.transpose() * y;
        }
        ata.lu().solve(&atb)
    }

    /// One guidance cycle of chaser `index`: the impulse to apply now [m/s, ECI].
    /// `control` is true at the control instants (deadband checks).
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        index: usize,
        t: f64,
        gps: &State6,
        lead_rel_eci: Option<&Vec3>,
        design: &FormationDesign,
        p: &KeepingParams,
        control: bool,
        guidance_period_s: f64,
    ) -> FfResult<Vec3> {
        let Some(lead_rel) = lead_rel_eci else {
            return Ok(Vec3::zeros());
        };
        let axes = lead_axes(gps, lead_rel);
        let hill = hill_from_eci(&axes);
        self.samples.push_back((t, -(hill * lead_rel)));
        while self.samples.len() > p.fit_samples {
            self.samples.pop_front();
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
        let tc = p.correction_time_s;
        let target = design.reference(index, t + tc);
        let (dv1, _) = two_impulse_from_stm(&design.rates.stm(tc), &x, &target)?;
        self.pending_s = Some(t + tc);
        self.corrections += 1;
        self.burns.push_back((t, dv1));
        Ok(eci_from_hill(&axes) * dv1)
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
