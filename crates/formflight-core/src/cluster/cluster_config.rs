//! Configuration of a cluster run, its validation, and initial states.

use super::cluster_sensors::{stream, COMPONENT_STARTS};
use super::potential_field::FieldConstants;
use crate::dynamics::Gravity;
use crate::error::{require_finite, require_non_negative, require_positive, FfError, FfResult};
use crate::{State6, Vec3};
use rand::Rng;

/// How the chaser models the intermediate target's velocity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TargetVelocity {
    /// The target moves with the cluster: the chaser's own velocity, plus the rotation
    /// of its Hill frame carried to the target point, plus the motion relative to the
    /// chaser (differenced sensed positions) of the lead, or, when the lead is not
    /// sensed, the mean of the sensed satellites.
    Comoving,
    /// The paper's eq. 4: a circular orbit through the target point, v = sqrt(mu / r).
    Circular,
    /// A blend, weight 1 - d/s (s the working spacing): the circular velocity of eq. 4
    /// far from the lead, the comoving one once the cluster has formed (s = d).
    Natural,
}

/// Which distance sets the working spacing s = max(d, distance / continuation_ratio).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContinuationAnchor {
    /// The distance to the lead (falls back to the farthest when the lead is not sensed):
    /// chasers close in on the lead, and no other satellite can stretch the field.
    Lead,
    /// The distance to the farthest trusted satellite: every satellite weighs alike
    /// (the paper's egalitarian cluster), so one that leaves stretches everyone's field.
    Farthest,
}

/// A chaser that stops maneuvering (the paper's conclusion).
#[derive(Debug, Clone, PartialEq)]
pub struct FailureConfig {
    /// Index of the failing satellite (not the lead).
    pub satellite: usize,
    /// Time from which it no longer maneuvers [s].
    pub t_s: f64,
    /// One last impulse at the failure, in its own Hill frame [m/s] (e.g. a negative
    /// along-track value starts a decaying orbit; zero for a plain stop).
    pub dv_hill_m_s: Vec3,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ClusterConfig {
    /// Initial ECI states of all satellites [m, m/s].
    pub initial_states_eci: Vec<State6>,
    /// Index of the lead (flies its orbit, never maneuvers).
    pub lead: usize,
    /// Co-planar guidance (field and targets in the chaser's orbit plane).
    pub planar: bool,
    /// Designed spacing d [m].
    pub spacing_m: f64,
    /// Keep-out radius [m].
    pub keep_out_m: f64,
    /// Ridge length L [m]; None = (d - r_ko) / 2.
    pub ridge_length_m: Option<f64>,
    /// Working spacing s = max(d, farthest sensed distance / ratio); 0 = s = d always.
    pub continuation_ratio: f64,
    pub continuation_anchor: ContinuationAnchor,
    /// Cap on the intermediate-target distance [m].
    pub max_step_m: f64,
    /// CW transfer time t_f [s] (the shortest one when an approach-speed limit is set).
    pub transfer_time_s: f64,
    /// Approach-speed limit [m/s]: t_f = step / v_max, between t_f and half an orbit;
    /// None = t_f fixed.
    pub max_approach_speed_m_s: Option<f64>,
    /// Re-planning period [s].
    pub guidance_period_s: f64,
    /// Simulated time [s].
    pub duration_s: f64,
    /// RK4 step of the truth orbits [s]; must divide the guidance period.
    pub truth_step_s: f64,
    pub target_velocity: TargetVelocity,
    pub gravity: Gravity,
    /// GPS per-axis noise [m] and [m/s].
    pub gps_pos_sigma_m: f64,
    pub gps_vel_sigma_m_s: f64,
    /// Relative-position sensor per-axis noise [m].
    pub rel_pos_sigma_m: f64,
    /// Sensing range [m]; None = unlimited.
    pub sensing_range_m: Option<f64>,
    pub seed: u64,
    pub failure: Option<FailureConfig>,
    /// Guard: a chaser ignores, from then on, any non-lead satellite that came within
    /// this distance of the lead and later moved beyond it [m]; None = no guard.
    pub guard_bound_m: Option<f64>,
}

impl ClusterConfig {
    /// Check every field; return the field constants and the truth steps per cycle.
    pub fn validate(&self) -> FfResult<(FieldConstants, usize)> {
        let n = self.initial_states_eci.len();
        if n < 2 {
            return Err(FfError::invalid(
                "initial_states_eci",
                format!("{n} satellites"),
                "need at least 2 (a lead and a chaser)",
            ));
        }
        for (i, s) in self.initial_states_eci.iter().enumerate() {
            require_finite(&format!("initial_states_eci[{i}]"), s.as_slice())?;
            let r = Vec3::new(s[0], s[1], s[2]).norm();
            if r <= self.gravity.radius_m {
                return Err(FfError::invalid(
                    &format!("initial_states_eci[{i}]"),
                    format!("|r| = {r} m"),
                    &format!(
                        "must be above the reference radius {} m",
                        self.gravity.radius_m
                    ),
                ));
            }
        }
        if self.lead >= n {
            return Err(FfError::invalid(
                "lead",
                self.lead,
                &format!("must be a satellite index 0..{}", n - 1),
            ));
        }
        let consts = match self.ridge_length_m {
            None => FieldConstants::from_spacing(self.spacing_m, self.keep_out_m)?,
            Some(l) => FieldConstants::with_ridge_length(self.spacing_m, self.keep_out_m, l)?,
        };
        require_non_negative("continuation_ratio", self.continuation_ratio)?;
        if self.continuation_ratio >= consts.reach() {
            return Err(FfError::invalid(
                "continuation_ratio",
                self.continuation_ratio,
                &format!(
                    "must be below the field's reach, {:.3} spacings, or the anchor would repel",
                    consts.reach()
                ),
            ));
        }
        if self.continuation_ratio > 0.0 && self.continuation_ratio < 1.0 {
            return Err(FfError::invalid(
                "continuation_ratio",
                self.continuation_ratio,
                "must be 0 (off) or >= 1",
            ));
        }
        require_positive("max_step_m", self.max_step_m)?;
        require_positive("transfer_time_s", self.transfer_time_s)?;
        if let Some(v) = self.max_approach_speed_m_s {
            require_positive("max_approach_speed_m_s", v)?;
        }
        require_positive("guidance_period_s", self.guidance_period_s)?;
        require_positive("duration_s", self.duration_s)?;
        require_positive("truth_step_s", self.truth_step_s)?;
        let ratio = self.guidance_period_s / self.truth_step_s;
        if (ratio - ratio.round()).abs() > 1e-9 * ratio.max(1.0) || ratio.round() < 1.0 {
            return Err(FfError::invalid(
                "truth_step_s",
                self.truth_step_s,
                &format!(
                    "must divide guidance_period_s = {} s a whole number of times",
                    self.guidance_period_s
                ),
            ));
        }
        require_non_negative("gps_pos_sigma_m", self.gps_pos_sigma_m)?;
        require_non_negative("gps_vel_sigma_m_s", self.gps_vel_sigma_m_s)?;
        require_non_negative("rel_pos_sigma_m", self.rel_pos_sigma_m)?;
        if let Some(r) = self.sensing_range_m {
            require_positive("sensing_range_m", r)?;
        }
        if let Some(f) = &self.failure {
            if f.satellite >= n || f.satellite == self.lead {
                return Err(FfError::invalid(
                    "failure.satellite",
                    f.satellite,
                    &format!(
                        "must be a chaser index 0..{} other than the lead {}",
                        n - 1,
                        self.lead
                    ),
                ));
            }
            require_non_negative("failure.t_s", f.t_s)?;
            require_finite("failure.dv_hill_m_s", f.dv_hill_m_s.as_slice())?;
        }
        if let Some(b) = self.guard_bound_m {
            require_positive("guard_bound_m", b)?;
        }
        Ok((consts, ratio.round() as usize))
    }
}

/// A circular orbit through ECI position `r` [m] in the plane normal to `r x (normal x r)`,
/// i.e. velocity along normal x r, speed sqrt(mu / |r|).
pub fn circular_state(r: &Vec3, normal: &Vec3, mu: f64) -> FfResult<State6> {
    let dir = normal.cross(r);
    if dir.norm() < 1e-12 * r.norm() * normal.norm() || r.norm() == 0.0 {
        return Err(FfError::invalid(
            "position",
            format!("{r:?}"),
            "must not be parallel to the orbit normal",
        ));
    }
    let v = (mu / r.norm()).sqrt() * dir.normalize();
    Ok(State6::new(r.x, r.y, r.z, v.x, v.y, v.z))
}

/// `count` satellites placed uniformly in a ball (or, planar, a disk in the lead's orbit
/// plane) of `radius_m` around the lead, each at least `min_separation_m` from the lead
/// and from every other, each on a circular orbit through its position with velocity
/// along (lead orbit normal) x r. The lead is returned first.
pub fn random_starts(
    lead: &State6,
    count: usize,
    radius_m: f64,
    min_separation_m: f64,
    planar: bool,
    mu: f64,
    seed: u64,
) -> FfResult<Vec<State6>> {
    require_positive("radius_m", radius_m)?;
    require_non_negative("min_separation_m", min_separation_m)?;
    require_finite("lead", lead.as_slice())?;
    let r0 = Vec3::new(lead[0], lead[1], lead[2]);
    let v0 = Vec3::new(lead[3], lead[4], lead[5]);
    let hill_from_eci = crate::frames::hill_from_eci(lead);
    let eci_from_hill = hill_from_eci.transpose();
    let normal = r0.cross(&v0);
    let mut rng = stream(seed, 0, COMPONENT_STARTS);
    let mut rel: Vec<Vec3> = vec![Vec3::zeros()];
    let mut attempts = 0usize;
    while rel.len() < count + 1 {
        attempts += 1;
        if attempts > 200_000 {
            return Err(FfError::invalid(
                "min_separation_m",
                min_separation_m,
                &format!("too large to place {count} satellites {min_separation_m} m apart within {radius_m} m"),
            ));
        }
        let mut p = Vec3::new(
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
            rng.gen_range(-1.0..1.0),
        );
        if planar {
            p.z = 0.0;
        }
        if p.norm() > 1.0 {
            continue;
        }
        p *= radius_m;
        if rel.iter().all(|q| (p - q).norm() >= min_separation_m) {
            rel.push(p);
        }
    }
    let mut out = vec![*lead];
    for p in rel.iter().skip(1) {
        out.push(circular_state(&(r0 + eci_from_hill * p), &normal, mu)?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn random_starts_respect_bounds() {
        let mu = 3.986004415e14;
        let lead = circular_state(&Vec3::new(6.878e6, 0.0, 0.0), &Vec3::z(), mu).unwrap();
        let s = random_starts(&lead, 12, 50e3, 5e3, false, mu, 3).unwrap();
        assert_eq!(s.len(), 13);
        for (i, a) in s.iter().enumerate() {
            let ra = Vec3::new(a[0], a[1], a[2]);
            assert!((ra - Vec3::new(lead[0], lead[1], lead[2])).norm() <= 50e3 * (1.0 + 1e-12));
            // Circular: |v|^2 |r| = mu, and v perpendicular to r.
            let va = Vec3::new(a[3], a[4], a[5]);
            assert!((va.norm_squared() * ra.norm() / mu - 1.0).abs() < 1e-12);
            assert!(va.dot(&ra).abs() < 1e-9 * va.norm() * ra.norm());
            for b in s.iter().skip(i + 1) {
                assert!((ra - Vec3::new(b[0], b[1], b[2])).norm() >= 5e3);
            }
        }
        assert_eq!(
            s,
            random_starts(&lead, 12, 50e3, 5e3, false, mu, 3).unwrap()
        );
        assert!(random_starts(&lead, 50, 10e3, 9e3, false, mu, 3).is_err());
    }
}
