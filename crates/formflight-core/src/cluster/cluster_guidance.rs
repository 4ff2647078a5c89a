//! One chaser's guidance and targeting (Kimmich 2009, sections II.C): field from the
//! sensed positions, intermediate target along its gradient, CW two-impulse targeting.
//!
//! Per planning cycle, with only its GPS state and the tagged relative positions:
//! 1. Guard (optional): a non-lead satellite that came within `guard_bound_m` of the lead
//!    and later left that bound is ignored from then on.
//! 2. Working spacing s = max(d, r_a / continuation_ratio). Anchor "lead": r_a is the
//!    distance to the lead and only the lead's field is stretched to s, weighted by
//!    (s/d)^2; the others keep the designed field, so their valleys stay one spacing wide
//!    and never block the approach. Anchor "farthest" (or the lead not sensed): r_a is the
//!    distance to the farthest trusted satellite and every field is stretched to s. As
//!    the cluster closes, s shrinks to d and the field is exactly the designed one.
//! 3. Final target: the peak the field's gradient leads to from the chaser's position.
//!    Intermediate target: along the gradient at the chaser, at the distance of that
//!    peak, capped at `max_step_m` (long steps from afar, short ones near the peak) and
//!    by the clearance to the nearest keep-out sphere.
//!    Under an approach-speed limit v_max the step ends at the peak's projection on the
//!    gradient, and the transfer time is t_f = step / v_max, between the configured t_f
//!    and half an orbit (`transfer_time`).
//! 4. The chaser's state relative to the intermediate target, in the target's Hill
//!    frame, is given to the CW two-impulse solution over t_f; the first impulse is applied.

use super::cluster_config::{ContinuationAnchor, TargetVelocity};
use super::potential_field::{FieldConstants, NetField};
use crate::error::FfResult;
use crate::frames::{eci_from_hill, hill_from_eci, rel_state_hill};
use crate::relative::two_impulse::hcw_two_impulse;
use crate::{State6, Vec3};

/// Settings shared by all chasers.
#[derive(Debug, Clone)]
pub struct GuidanceParams {
    pub lead: usize,
    pub planar: bool,
    pub constants: FieldConstants,
    pub continuation_ratio: f64,
    pub continuation_anchor: ContinuationAnchor,
    pub max_step_m: f64,
    pub transfer_time_s: f64,
    /// Approach-speed limit v_max [m/s]; None = fixed t_f (see `transfer_time`).
    pub max_approach_speed_m_s: Option<f64>,
    pub guidance_period_s: f64,
    pub target_velocity: TargetVelocity,
    pub guard_bound_m: Option<f64>,
    pub mu: f64,
}

/// The outcome of one planning cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Impulse to apply now [m/s, ECI].
    pub dv_eci: Vec3,
    /// Intermediate target relative to the chaser [m, ECI].
    pub step_eci: Vec3,
    /// Final target (field peak) relative to the chaser [m, ECI].
    pub peak_eci: Vec3,
    /// Working spacing s [m].
    pub working_spacing_m: f64,
    /// Satellites used in the field.
    pub used: usize,
    /// CW transfer time used [s].
    pub transfer_time_s: f64,
}

/// Per-chaser memory: last sensed positions (for relative velocities) and the guard.
#[derive(Debug, Clone)]
pub struct ChaserGuidance {
    pub index: usize,
    prev: Vec<Option<(f64, Vec3)>>,
    joined: Vec<bool>,
    pub ignored: Vec<bool>,
    /// Members the residual monitor excluded: left out of the field beyond one spacing (not
    /// followed), kept inside it, where their field only pushes the chaser out to a spacing
    /// (a failed satellite still next to the chaser must still be avoided).
    pub excluded: Vec<bool>,
}

impl ChaserGuidance {
    /// Satellites left out of the field now or from now on (guard or monitor).
    pub fn left_out_count(&self) -> usize {
        (0..self.ignored.len())
            .filter(|&j| self.ignored[j] || self.excluded[j])
            .count()
    }

    pub fn new(index: usize, n_satellites: usize) -> Self {
        ChaserGuidance {
            index,
            prev: vec![None; n_satellites],
            joined: vec![false; n_satellites],
            ignored: vec![false; n_satellites],
            excluded: vec![false; n_satellites],
        }
    }

    /// Plan at time `t_s` from the GPS state and the sensed (index, ECI relative position).
    pub fn plan(
        &mut self,
        t_s: f64,
        gps: &State6,
        sensed: &[(usize, Vec3)],
        p: &GuidanceParams,
    ) -> FfResult<Plan> {
        self.update_guard(sensed, p);
        let d = p.constants.spacing_m;
        let used: Vec<(usize, Vec3)> = sensed
            .iter()
            .copied()
            .filter(|(j, r)| !(self.ignored[*j] || (self.excluded[*j] && r.norm() >= d)))
            .collect();
        let plan = self.plan_with(t_s, gps, &used, p);
        for (j, r) in sensed {
            self.prev[*j] = Some((t_s, *r));
        }
        plan
    }

    fn update_guard(&mut self, sensed: &[(usize, Vec3)], p: &GuidanceParams) {
        let Some(bound) = p.guard_bound_m else { return };
        let Some(lead_rel) = sensed.iter().find(|(j, _)| *j == p.lead).map(|(_, r)| *r) else {
            return;
        };
        for (j, r) in sensed {
            if *j == p.lead {
                continue;
            }
            let d = (r - lead_rel).norm();
            if d <= bound {
                self.joined[*j] = true;
            } else if self.joined[*j] {
                self.ignored[*j] = true;
            }
        }
    }

    fn plan_with(
        &self,
        t_s: f64,
        gps: &State6,
        used: &[(usize, Vec3)],
        p: &GuidanceParams,
    ) -> FfResult<Plan> {
        let d = p.constants.spacing_m;
        if used.is_empty() {
            // Nobody to fly with: hold the orbit.
            return Ok(Plan {
                dv_eci: Vec3::zeros(),
                step_eci: Vec3::zeros(),
                peak_eci: Vec3::zeros(),
                working_spacing_m: d,
                used: 0,
                transfer_time_s: p.transfer_time_s,
            });
        }
        let r_far = used.iter().map(|(_, r)| r.norm()).fold(0.0, f64::max);
        let lead_rel = used
            .iter()
            .find(|(j, _)| *j == p.lead)
            .map(|(_, r)| r.norm());
        let scaled = |j: usize| match (p.continuation_anchor, lead_rel) {
            (ContinuationAnchor::Lead, Some(_)) => j == p.lead,
            _ => true,
        };
        let r_anchor = match (p.continuation_anchor, lead_rel) {
            (ContinuationAnchor::Lead, Some(r)) => r,
            _ => r_far,
        };
        let s = if p.continuation_ratio > 0.0 {
            d.max(r_anchor / p.continuation_ratio)
        } else {
            d
        };
        let sigmas: Vec<f64> = used
            .iter()
            .map(|(j, _)| if scaled(*j) { 1.0 } else { d / s })
            .collect();
        // A stretched field alone among unstretched ones is weighted by (s / d)^2: its
        // gradient (which falls as 1/s) then outweighs a neighbour's designed field, so a
        // chaser paired with another far from the lead is still drawn to the lead rather
        // than held by its partner (weight 1 once s = d).
        let weights: Vec<f64> = used
            .iter()
            .map(|(j, _)| {
                if scaled(*j) && sigmas.iter().any(|&x| x < 1.0) {
                    (s / d).powi(2)
                } else {
                    1.0
                }
            })
            .collect();

        // Field in the chaser's Hill axes (z = orbit normal), in working spacings.
        let hill_c = hill_from_eci(gps);
        let eci_c = hill_c.transpose();
        let sources: Vec<Vec3> = used
            .iter()
            .map(|(_, r)| {
                let mut u = hill_c * r / s;
                if p.planar {
                    u.z = 0.0;
                }
                u
            })
            .collect();
        let field = NetField {
            constants: &p.constants,
            sources: &sources,
            scales: Some(&sigmas),
            weights: Some(&weights),
            planar: p.planar,
        };
        let g0 = field.gradient(&Vec3::zeros());
        let peak_u = field.ascend(&Vec3::zeros());
        // With an approach-speed limit the step along the gradient ends at the peak's
        // projection on it (at least STEP_FLOOR of the peak distance): near a ridge the
        // gradient points across it while the peak lies along it, and a step as long as
        // the peak distance would overshoot the ridge every cycle (radial ringing that
        // costs ~10 m/s per cycle in the last kilometres).
        let peak_m = match (p.max_approach_speed_m_s, g0.norm() > 0.0) {
            (Some(_), true) => {
                (peak_u.dot(&g0.normalize()) * s).max(STEP_FLOOR * peak_u.norm() * s)
            }
            _ => peak_u.norm() * s,
        };
        // Safety cap: the chaser covers about step * period / t_f per cycle; keep that
        // under a quarter of its clearance to the nearest satellite's keep-out sphere, so
        // it cannot cross a neighbour's valley between two plans.
        let r_nn = used
            .iter()
            .map(|(_, r)| r.norm())
            .fold(f64::INFINITY, f64::min);
        let rc_norm = Vec3::new(gps[0], gps[1], gps[2]).norm();
        let t_f = transfer_time(peak_m.min(p.max_step_m), p, (p.mu / rc_norm.powi(3)).sqrt());
        let safe = (r_nn - p.constants.keep_out_m).max(0.0) * t_f / (4.0 * p.guidance_period_s);
        let len = peak_m.min(p.max_step_m).min(safe);
        let step_hill = if g0.norm() > 0.0 {
            g0.normalize() * len
        } else {
            Vec3::zeros()
        };
        let step_eci = eci_c * step_hill;
        let peak_eci = eci_c * (peak_u * s);

        // Intermediate target's ECI state.
        let rc = Vec3::new(gps[0], gps[1], gps[2]);
        let vc = Vec3::new(gps[3], gps[4], gps[5]);
        let h = rc.cross(&vc);
        let pt = rc + step_eci;
        let v_circular = (p.mu / pt.norm()).sqrt() * h.cross(&pt).normalize();
        let vt = match p.target_velocity {
            TargetVelocity::Circular => v_circular,
            TargetVelocity::Comoving | TargetVelocity::Natural => {
                let omega = h / rc.norm_squared();
                // The lead's motion when it is sensed (the cluster then cannot drift off
                // the lead's orbit as a group), else the mean of the sensed satellites.
                let lead_only = used
                    .iter()
                    .any(|(j, _)| *j == p.lead && self.prev[*j].is_some());
                let mut mean = Vec3::zeros();
                let mut cnt = 0usize;
                for (j, r) in used.iter().filter(|(j, _)| !lead_only || *j == p.lead) {
                    if let Some((t_prev, r_prev)) = self.prev[*j] {
                        let dt = t_s - t_prev;
                        if dt > 0.0 {
                            // Rotating-frame velocity of j relative to the chaser.
                            mean += (r - r_prev) / dt - omega.cross(&(0.5 * (r + r_prev)));
                            cnt += 1;
                        }
                    }
                }
                if cnt > 0 {
                    mean /= cnt as f64;
                }
                let v_comoving = vc + omega.cross(&step_eci) + mean;
                if p.target_velocity == TargetVelocity::Natural {
                    // Far out the target drifts as a circular orbit at its radius does
                    // (no thrust spent holding a radial offset against the gravity
                    // gradient); the weight falls to 0 as s shrinks to d, where the
                    // target co-moves with the lead and the formation cannot drift.
                    let w = 1.0 - d / s;
                    v_comoving + w * (v_circular - v_comoving)
                } else {
                    v_comoving
                }
            }
        };
        let target = State6::new(pt.x, pt.y, pt.z, vt.x, vt.y, vt.z);
        let rel = rel_state_hill(&target, gps);
        let n = (p.mu / pt.norm().powi(3)).sqrt();
        let (mut dv1, _dv2) = hcw_two_impulse(&rel, &State6::zeros(), n, t_f)?;
        if p.planar {
            dv1.z = 0.0;
        }
        let dv_eci = eci_from_hill(&target) * dv1;
        Ok(Plan {
            dv_eci,
            step_eci,
            peak_eci,
            working_spacing_m: s,
            used: used.len(),
            transfer_time_s: t_f,
        })
    }
}

/// Shortest step, as a fraction of the peak distance, under an approach-speed limit.
const STEP_FLOOR: f64 = 0.3;

/// CW transfer time for an intermediate target `len_m` away, at orbit rate `n` [rad/s].
/// Without an approach-speed limit: the fixed t_f. With v_max: t_f = len / v_max, at
/// least the configured t_f and at most half an orbit. A far target then gets a long,
/// slow transfer whose first impulse bends the chaser's natural drift instead of
/// flying a straight line at hundreds of m/s against the gravity gradient, and the
/// transfer time shrinks to the configured t_f as the chaser closes in. Half an orbit
/// keeps the two-impulse solution away from its singularity at a full period.
pub fn transfer_time(len_m: f64, p: &GuidanceParams, n: f64) -> f64 {
    match p.max_approach_speed_m_s {
        None => p.transfer_time_s,
        Some(v) => (len_m / v)
            .min(std::f64::consts::PI / n)
            .max(p.transfer_time_s),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cluster::cluster_starts::circular_state;
    use crate::relative::clohessy_wiltshire::hcw_stm;

    fn params() -> GuidanceParams {
        GuidanceParams {
            lead: 0,
            planar: true,
            constants: FieldConstants::from_spacing(1000.0, 200.0).unwrap(),
            continuation_ratio: 2.0,
            continuation_anchor: ContinuationAnchor::Lead,
            max_step_m: 20e3,
            transfer_time_s: 200.0,
            max_approach_speed_m_s: None,
            guidance_period_s: 30.0,
            target_velocity: TargetVelocity::Comoving,
            guard_bound_m: None,
            mu: 3.986004415e14,
        }
    }

    #[test]
    fn impulse_reaches_the_intermediate_target_under_hcw() {
        // The first impulse must make the HCW coast from the chaser's relative state end
        // at the intermediate target after t_f (second method: propagate with the STM).
        let p = params();
        let mu = p.mu;
        let chaser = circular_state(&Vec3::new(6.878e6, 0.0, 0.0), &Vec3::z(), mu).unwrap();
        let sensed = vec![(0usize, Vec3::new(3000.0, 4000.0, 0.0))];
        let mut g = ChaserGuidance::new(1, 2);
        let plan = g.plan(0.0, &chaser, &sensed, &p).unwrap();
        let pt = Vec3::new(chaser[0], chaser[1], chaser[2]) + plan.step_eci;
        let h = Vec3::new(chaser[0], chaser[1], chaser[2])
            .cross(&Vec3::new(chaser[3], chaser[4], chaser[5]));
        let omega = h / Vec3::new(chaser[0], chaser[1], chaser[2]).norm_squared();
        let vt = Vec3::new(chaser[3], chaser[4], chaser[5]) + omega.cross(&plan.step_eci);
        let target = State6::new(pt.x, pt.y, pt.z, vt.x, vt.y, vt.z);
        let mut after = chaser;
        for k in 0..3 {
            after[3 + k] += plan.dv_eci[k];
        }
        let rel = rel_state_hill(&target, &after);
        let n = (mu / pt.norm().powi(3)).sqrt();
        let end = hcw_stm(n, 200.0) * rel;
        assert!(
            Vec3::new(end[0], end[1], end[2]).norm() < 1e-6 * plan.step_eci.norm(),
            "{end}"
        );
        // The step points toward the far satellite (5 km away, spacing 1 km) and is as
        // long as the distance to the peak, which lies one working spacing from it.
        let s = plan.working_spacing_m;
        assert!((s - 5000.0 / 2.0).abs() < 1e-9);
        assert!(
            (plan.peak_eci.norm() - (5000.0 - s)).abs() < 1e-6 * s,
            "{}",
            plan.peak_eci.norm()
        );
        assert!((plan.step_eci.norm() - plan.peak_eci.norm()).abs() < 1e-6);
    }

    #[test]
    fn circular_target_impulse_reaches_the_target_under_hcw() {
        // Eq. 4: the target flies a circular orbit through its position; the first
        // impulse must make the HCW coast end on it after t_f.
        let mut p = params();
        p.target_velocity = TargetVelocity::Circular;
        let chaser = circular_state(&Vec3::new(6.978e6, 0.0, 0.0), &Vec3::z(), p.mu).unwrap();
        let sensed = vec![(0usize, Vec3::new(-4000.0, 1500.0, 0.0))];
        let plan = ChaserGuidance::new(1, 2)
            .plan(0.0, &chaser, &sensed, &p)
            .unwrap();
        let rc = Vec3::new(chaser[0], chaser[1], chaser[2]);
        let h = rc.cross(&Vec3::new(chaser[3], chaser[4], chaser[5]));
        let pt = rc + plan.step_eci;
        let vt = (p.mu / pt.norm()).sqrt() * h.cross(&pt).normalize();
        let target = State6::new(pt.x, pt.y, pt.z, vt.x, vt.y, vt.z);
        let mut after = chaser;
        for k in 0..3 {
            after[3 + k] += plan.dv_eci[k];
        }
        let n = (p.mu / pt.norm().powi(3)).sqrt();
        let end = hcw_stm(n, 200.0) * rel_state_hill(&target, &after);
        assert!(
            Vec3::new(end[0], end[1], end[2]).norm() < 1e-6 * plan.step_eci.norm(),
            "{end}"
        );
        assert!(plan.step_eci.norm() > 0.0);
    }

    #[test]
    fn approach_speed_limit_lengthens_the_transfer_and_still_reaches_the_target() {
        // t_f = step / v_max within [t_f, pi / n]; the first impulse must make the HCW
        // coast end at the intermediate target after that t_f (STM propagation).
        let mut p = params();
        p.max_approach_speed_m_s = Some(20.0);
        p.target_velocity = TargetVelocity::Natural;
        let n = (p.mu / 6.878e6f64.powi(3)).sqrt();
        assert_eq!(transfer_time(1000.0, &p, n), 200.0);
        assert!((transfer_time(10e3, &p, n) - 500.0).abs() < 1e-12);
        assert!((transfer_time(1e7, &p, n) - std::f64::consts::PI / n).abs() < 1e-9);
        p.max_approach_speed_m_s = None;
        assert_eq!(transfer_time(1e7, &p, n), 200.0);
        p.max_approach_speed_m_s = Some(20.0);
        let chaser = circular_state(&Vec3::new(6.878e6, 0.0, 0.0), &Vec3::z(), p.mu).unwrap();
        // Lead 12 km away along-track: the step (20 km cap, peak projection) needs more
        // than 200 s at 20 m/s. Two plans, so the lead's sensed motion is known.
        let mut g = ChaserGuidance::new(1, 2);
        g.plan(0.0, &chaser, &[(0, Vec3::new(0.0, 12e3, 0.0))], &p)
            .unwrap();
        let plan = g
            .plan(30.0, &chaser, &[(0, Vec3::new(0.0, 12e3, 0.0))], &p)
            .unwrap();
        let len = plan.step_eci.norm();
        assert!(len > 4000.0, "{len}");
        assert!(
            (plan.transfer_time_s - len / 20.0).abs() < 1e-9,
            "{}",
            plan.transfer_time_s
        );
        // Natural target velocity: w = 1 - d/s of the way from comoving to circular. The
        // lead's sensed ECI offset is fixed, so in the chaser's rotating frame it moves at
        // -omega x p.
        let rc = Vec3::new(chaser[0], chaser[1], chaser[2]);
        let vc = Vec3::new(chaser[3], chaser[4], chaser[5]);
        let h = rc.cross(&vc);
        let omega = h / rc.norm_squared();
        let pt = rc + plan.step_eci;
        let v_com = vc + omega.cross(&plan.step_eci) - omega.cross(&Vec3::new(0.0, 12e3, 0.0));
        let v_circ = (p.mu / pt.norm()).sqrt() * h.cross(&pt).normalize();
        let w = 1.0 - 1000.0 / plan.working_spacing_m;
        let vt = v_com + w * (v_circ - v_com);
        let target = State6::new(pt.x, pt.y, pt.z, vt.x, vt.y, vt.z);
        let mut after = chaser;
        for k in 0..3 {
            after[3 + k] += plan.dv_eci[k];
        }
        let nt = (p.mu / pt.norm().powi(3)).sqrt();
        let end = hcw_stm(nt, plan.transfer_time_s) * rel_state_hill(&target, &after);
        assert!(
            Vec3::new(end[0], end[1], end[2]).norm() < 1e-6 * len,
            "{end}"
        );
    }

    #[test]
    fn guard_ignores_a_satellite_that_left_the_bound() {
        let mut p = params();
        p.guard_bound_m = Some(2000.0);
        let chaser = circular_state(&Vec3::new(6.878e6, 0.0, 0.0), &Vec3::z(), p.mu).unwrap();
        let mut g = ChaserGuidance::new(1, 3);
        let lead = Vec3::new(0.0, 1000.0, 0.0);
        g.plan(
            0.0,
            &chaser,
            &[(0, lead), (2, Vec3::new(866.0, 500.0, 0.0))],
            &p,
        )
        .unwrap();
        assert!(!g.ignored[2]);
        let plan = g
            .plan(
                30.0,
                &chaser,
                &[(0, lead), (2, Vec3::new(3000.0, 3000.0, 0.0))],
                &p,
            )
            .unwrap();
        assert!(g.ignored[2]);
        assert_eq!(plan.used, 1);
    }
}
