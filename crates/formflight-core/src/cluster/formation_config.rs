//! The `[formation]` table of a cluster scenario: the formation the chasers hold under
//! `guidance.mode = "hold"`, its rules and its resolution into a design.

use super::cluster_config::{ClusterConfig, GuidanceMode};
use super::formation_keeping::KeepingParams;
use super::natural_formation::{FormationDesign, FormationShape, RelativeRates};
use crate::dynamics::Gravity;
use crate::error::{require_finite, require_positive, FfError, FfResult};
use crate::sim::ticks::{require_multiple, RateGroup};
use crate::{State6, Vec3};
use serde::Deserialize;
use std::f64::consts::PI;

/// The `[formation]` table (keys as in the file).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FormationConfig {
    pub shape: FormationShape,
    /// The lead's phase on the natural shapes at t = 0 [deg].
    pub phase_deg: f64,
    /// Interval between deadband checks [s]; a multiple of replan_s.
    pub control_period_s: f64,
    /// Largest predicted position error left uncorrected [m].
    pub deadband_m: f64,
    /// First impulse to second of a correction [s]; a multiple of replan_s.
    pub correction_time_s: f64,
    /// Sensed positions in each relative-state fit [-].
    pub fit_samples: usize,
    /// Zonal degree of the chasers' onboard model (1 point mass, 2 J2) [-].
    pub onboard_gravity_degree: usize,
    /// Distance at N sigma a correction arc must keep beyond the keep-out; 0 = off [-].
    pub safety_n_sigma: f64,
}

/// Largest correction time, as a fraction of the lead's orbital period: the two-impulse
/// solution is singular at half a period (cross-track) and a full one (in-plane).
pub const MAX_CORRECTION_FRACTION: f64 = 0.4;

impl FormationConfig {
    pub fn onboard_gravity(&self) -> FfResult<Gravity> {
        if !(1..=2).contains(&self.onboard_gravity_degree) {
            return Err(FfError::invalid(
                "formation.onboard_gravity_degree",
                self.onboard_gravity_degree,
                "1 (point mass) or 2 (J2)",
            ));
        }
        Gravity::egm2008(self.onboard_gravity_degree)
    }

    /// The station keeping's settings, with the scenario's keep-out and sensing noise.
    pub fn keeping(&self, keep_out_m: f64, sensing_sigma_m: f64) -> KeepingParams {
        KeepingParams {
            control_period_s: self.control_period_s,
            deadband_m: self.deadband_m,
            correction_time_s: self.correction_time_s,
            fit_samples: self.fit_samples,
            safety_n_sigma: self.safety_n_sigma,
            keep_out_m,
            sensing_sigma_m,
        }
    }
}

fn lead_start(cfg: &ClusterConfig, states: &[State6]) -> FfResult<State6> {
    Ok(states[cfg.lead_index()?])
}

impl ClusterConfig {
    /// The rules of `[formation]` and of its pairing with `guidance.mode`.
    pub(crate) fn validate_formation(&self) -> FfResult<()> {
        let hold = self.guidance.mode == GuidanceMode::Hold;
        let Some(f) = &self.formation else {
            if hold {
                return Err(FfError::invalid(
                    "guidance.mode",
                    "\"hold\"",
                    "\"field\" or \"fuel_aware\" without a [formation] table (hold needs one)",
                ));
            }
            return Ok(());
        };
        if !hold {
            return Err(FfError::invalid(
                "formation",
                "a [formation] table",
                "only with guidance.mode = \"hold\"",
            ));
        }
        if self.random.is_some() {
            return Err(FfError::invalid(
                "random",
                "a [random] table",
                "left out when holding a formation (its members are the listed satellites)",
            ));
        }
        if f.shape != FormationShape::Rigid && self.dims != 3 {
            return Err(FfError::invalid(
                "formation.shape",
                format!("{:?}", f.shape).to_lowercase(),
                "\"rigid\" when dims = 2 (the natural shapes move cross-track: dims = 3)",
            ));
        }
        require_finite("formation.phase_deg", &[f.phase_deg])?;
        let replan = RateGroup::new("replan_s", self.replan_s)?;
        let control = RateGroup::new("formation.control_period_s", f.control_period_s)?;
        require_multiple("formation.control_period_s", control, replan)?;
        require_positive("formation.deadband_m", f.deadband_m)?;
        crate::error::require_non_negative("formation.safety_n_sigma", f.safety_n_sigma)?;
        let corr = RateGroup::new("formation.correction_time_s", f.correction_time_s)?;
        require_multiple("formation.correction_time_s", corr, replan)?;
        if !(3..=200).contains(&f.fit_samples) {
            return Err(FfError::invalid(
                "formation.fit_samples",
                f.fit_samples,
                "3 to 200",
            ));
        }
        f.onboard_gravity()?;
        let lead = self.lead_index()?;
        let s = &self.satellites[lead];
        let r = Vec3::new(s.pos_x_m, s.pos_y_m, s.pos_z_m).norm();
        let period = 2.0 * PI * (self.gravity()?.mu / r.powi(3)).sqrt().recip();
        if f.correction_time_s > MAX_CORRECTION_FRACTION * period {
            return Err(FfError::invalid(
                "formation.correction_time_s",
                f.correction_time_s,
                &format!(
                    "<= {MAX_CORRECTION_FRACTION} of the lead's orbital period ({:.0} s)",
                    MAX_CORRECTION_FRACTION * period
                ),
            ));
        }
        if f.shape == FormationShape::Rigid {
            for (i, s) in self.satellites.iter().enumerate() {
                if i != lead && s.slot_hill_x_m.is_none() {
                    return Err(FfError::invalid(
                        &format!("satellites.{i}.slot_hill_x_m"),
                        "None",
                        "a slot (slot_hill_x_m, _y_m, _z_m) for every chaser of a rigid formation",
                    ));
                }
            }
        }
        Ok(())
    }

    /// The formation design for the resolved initial states (None without `[formation]`).
    pub fn formation_design(&self, states: &[State6]) -> FfResult<Option<FormationDesign>> {
        let Some(f) = &self.formation else {
            return Ok(None);
        };
        let lead = lead_start(self, states)?;
        let onboard = f.onboard_gravity()?;
        let rates = RelativeRates::of_lead(&onboard, &lead)?;
        let offsets = self
            .satellites
            .iter()
            .map(|s| {
                Vec3::new(
                    s.slot_hill_x_m.unwrap_or(0.0),
                    s.slot_hill_y_m.unwrap_or(0.0),
                    s.slot_hill_z_m.unwrap_or(0.0),
                )
            })
            .collect();
        FormationDesign::new(
            f.shape,
            rates,
            self.spacing_m,
            self.satellites.len(),
            self.lead_index()?,
            f.phase_deg.to_radians(),
            offsets,
        )
        .map(Some)
    }
}
