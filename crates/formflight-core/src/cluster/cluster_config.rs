//! The cluster scenario as the core reads it: one struct whose field names are the
//! scenario file's keys (`kind = "cluster"`), `validate()` as the only home of the rules
//! across keys, and `build()` that resolves it into a runnable [`ClusterSim`].
//!
//! The Python scenario model (`formflight.scenario.ClusterScenario`) serializes to this
//! struct; unknown keys are rejected here too.

use super::cluster_sim::ClusterSim;
use super::cluster_starts::{circular_state, random_starts};
use super::failure_monitor::MonitorParams;
use super::formation_config::FormationConfig;
use super::fuel_aware::FuelAwareParams;
use super::onboard_model::OnboardModel;
use super::potential_field::FieldConstants;
use crate::config::truth::TruthTable;
use crate::dynamics::Gravity;
use crate::error::{require_non_negative, require_positive, FfError, FfResult};
use crate::sim::ticks::{require_multiple, RateGroup};
use crate::{State6, Vec3};
use serde::Deserialize;

/// How the chaser models the intermediate target's velocity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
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
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ContinuationAnchor {
    /// The distance to the lead (falls back to the farthest when the lead is not sensed).
    Lead,
    /// The distance to the farthest trusted satellite: every satellite weighs alike.
    Farthest,
}

/// Which guidance the chasers fly.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GuidanceMode {
    /// The paper's: potential field and CW targeting every cycle, from the start.
    Field,
    /// A planned two-impulse rendezvous to the chaser's slot, the field for the last
    /// kilometres and for mutual avoidance (`docs/models/fuel_aware_guidance.md`).
    FuelAware,
    /// Station keeping of the `[formation]` table's shape from the start
    /// (`docs/models/natural_formations.md`).
    Hold,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Role {
    Lead,
    Chaser,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClusterDynamics {
    pub gravity_degree: usize,
    pub drag: bool,
    pub ballistic_coeff_kg_m2: f64,
    pub step_s: f64,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SatelliteConfig {
    pub name: String,
    pub role: Role,
    pub pos_x_m: f64,
    pub pos_y_m: f64,
    pub pos_z_m: f64,
    pub vel_x_m_s: Option<f64>,
    pub vel_y_m_s: Option<f64>,
    pub vel_z_m_s: Option<f64>,
    /// Slot in the lead's Hill frame (fuel-aware guidance) [m]; None = one spacing from
    /// the lead toward the chaser's start.
    pub slot_hill_x_m: Option<f64>,
    pub slot_hill_y_m: Option<f64>,
    pub slot_hill_z_m: Option<f64>,
    /// This satellite's ballistic coefficient m / (C_D A) under `dynamics.drag` [kg/m^2];
    /// None = `dynamics.ballistic_coeff_kg_m2`.
    #[serde(default)]
    pub ballistic_coeff_kg_m2: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RandomCluster {
    pub count: usize,
    pub radius_m: f64,
    pub min_separation_m: f64,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensingConfig {
    pub gps_pos_sigma_m: f64,
    pub gps_vel_sigma_m_s: f64,
    pub rel_pos_sigma_m: f64,
    pub range_m: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FieldConfig {
    pub ridge_length_m: Option<f64>,
    pub continuation_ratio: f64,
    pub continuation_anchor: ContinuationAnchor,
    pub max_step_m: f64,
    pub max_approach_speed_m_s: Option<f64>,
    pub target_velocity: TargetVelocity,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FailureConfig {
    /// Name of the failing chaser.
    pub satellite: String,
    pub t_s: f64,
    pub dv_hill_x_m_s: f64,
    pub dv_hill_y_m_s: f64,
    pub dv_hill_z_m_s: f64,
    /// The failed satellite's ballistic coefficient from `t_s` on (a deployed panel or
    /// sail: its orbit decays faster than the others') [kg/m^2]; None = unchanged.
    #[serde(default)]
    pub ballistic_coeff_kg_m2: Option<f64>,
}

/// The `[monitor]` table: each chaser predicts where every other member holds its place
/// and excludes one whose sensed offset leaves that prediction (`failure_monitor.rs`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MonitorConfig {
    /// Residual between the sensed and the predicted offset that counts as a miss [m].
    pub residual_m: f64,
    /// Length of the window the prediction averages, and its lag [s] (a multiple of replan_s).
    pub window_s: f64,
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GuardConfig {
    pub bound_m: f64,
}

/// The `[guidance]` table: which guidance, and the fuel-aware planner's settings.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GuidanceConfig {
    pub mode: GuidanceMode,
    /// Distance to another satellite (lead or chaser) inside which the field guides [m].
    pub field_range_m: f64,
    /// Re-plan when the sensed lead offset is this far from the plan's prediction [m].
    pub replan_error_m: f64,
    /// Samples of the lead's position the orbit fit uses before the first plan [-].
    pub fit_samples: usize,
    /// Arrival at the slot no later than this long before the end of the run [s].
    pub settle_s: f64,
    /// Grid step of the departure and flight-time search [s] (a multiple of replan_s).
    pub search_step_s: f64,
    /// Most whole revolutions of the transfer arc searched [-].
    pub max_revolutions: usize,
    /// Zonal degree of the chasers' onboard model in the fuel-aware mode (1 two-body,
    /// 2 J2) [-]; named as `formation.onboard_gravity_degree` of the hold mode.
    pub onboard_gravity_degree: usize,
    /// The clearance step's N: a fuel-aware arc must keep the keep-out radius at this
    /// many sigma of the fits' covariances; 0 = off [-] (as `formation.safety_n_sigma`).
    pub safety_n_sigma: f64,
}

/// A cluster scenario, keys as in the file (SI units).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClusterConfig {
    pub dims: u8,
    pub duration_s: f64,
    pub spacing_m: f64,
    pub keep_out_m: f64,
    pub t_f_s: f64,
    pub replan_s: f64,
    pub orbit_normal_eci_x: f64,
    pub orbit_normal_eci_y: f64,
    pub orbit_normal_eci_z: f64,
    pub dynamics: ClusterDynamics,
    pub satellites: Vec<SatelliteConfig>,
    pub random: Option<RandomCluster>,
    pub sensing: SensingConfig,
    pub field: FieldConfig,
    pub guidance: GuidanceConfig,
    pub failure: Option<FailureConfig>,
    pub guard: Option<GuardConfig>,
    #[serde(default)]
    pub monitor: Option<MonitorConfig>,
    pub formation: Option<FormationConfig>,
    /// The simulated world's forces (`cluster_truth.rs`); None: the `[dynamics]` zonal truth.
    #[serde(default)]
    pub truth: Option<TruthTable>,
    /// Where the run sits in time, for a `[truth]` world's sky: the file's `epoch`,
    /// `time_scale` and `eop_file` (None: the core's default sky).
    #[serde(default)]
    pub epoch: Option<String>,
    #[serde(default)]
    pub time_scale: Option<String>,
    #[serde(default)]
    pub eop_file: Option<String>,
}

/// Lowest altitude a cluster start may have (the scenario framework's perigee floor) [m].
pub const MIN_START_ALTITUDE_M: f64 = 100e3;
/// Highest altitude a cluster start may have [m].
pub const MAX_START_ALTITUDE_M: f64 = 40_000e3;

impl ClusterConfig {
    pub fn normal_eci(&self) -> Vec3 {
        Vec3::new(
            self.orbit_normal_eci_x,
            self.orbit_normal_eci_y,
            self.orbit_normal_eci_z,
        )
    }

    pub fn gravity(&self) -> FfResult<Gravity> {
        Gravity::egm2008(self.dynamics.gravity_degree).map_err(|_| {
            FfError::invalid(
                "dynamics.gravity_degree",
                self.dynamics.gravity_degree,
                "1 (point mass) to 6 (J2..J6)",
            )
        })
    }

    pub fn lead_index(&self) -> FfResult<usize> {
        let leads: Vec<usize> = (0..self.satellites.len())
            .filter(|&i| self.satellites[i].role == Role::Lead)
            .collect();
        match leads.as_slice() {
            [i] => Ok(*i),
            _ => Err(FfError::invalid(
                "satellites",
                format!("{} leads", leads.len()),
                "exactly one satellite with role = \"lead\"",
            )),
        }
    }

    /// Every rule across keys, in one place; the first one broken is returned.
    pub fn validate(&self) -> FfResult<FieldConstants> {
        if self.dims != 2 && self.dims != 3 {
            return Err(FfError::invalid("dims", self.dims, "2 (co-planar) or 3"));
        }
        require_positive("duration_s", self.duration_s)?;
        require_positive("spacing_m", self.spacing_m)?;
        require_positive("keep_out_m", self.keep_out_m)?;
        if self.keep_out_m >= 0.5 * self.spacing_m {
            return Err(FfError::invalid(
                "keep_out_m",
                self.keep_out_m,
                &format!("< spacing_m / 2 ({} m)", 0.5 * self.spacing_m),
            ));
        }
        require_positive("t_f_s", self.t_f_s)?;
        let replan = RateGroup::new("replan_s", self.replan_s)?;
        if self.replan_s > self.t_f_s {
            return Err(FfError::invalid(
                "replan_s",
                self.replan_s,
                &format!("<= t_f_s ({} s)", self.t_f_s),
            ));
        }
        let step = RateGroup::new("dynamics.step_s", self.dynamics.step_s)?;
        require_multiple("replan_s", replan, step).map_err(|_| {
            FfError::invalid(
                "replan_s",
                self.replan_s,
                &format!(
                    "a whole multiple of dynamics.step_s ({} s)",
                    self.dynamics.step_s
                ),
            )
        })?;
        self.gravity()?;
        if self.dynamics.drag {
            require_positive(
                "dynamics.ballistic_coeff_kg_m2",
                self.dynamics.ballistic_coeff_kg_m2,
            )?;
        }
        if self.normal_eci().norm() == 0.0 || !self.normal_eci().iter().all(|v| v.is_finite()) {
            return Err(FfError::invalid(
                "orbit_normal_eci_z",
                self.orbit_normal_eci_z,
                "a non-zero, finite orbit normal",
            ));
        }
        let f = &self.field;
        let consts = match f.ridge_length_m {
            None => FieldConstants::from_spacing(self.spacing_m, self.keep_out_m),
            Some(l) => FieldConstants::with_ridge_length(self.spacing_m, self.keep_out_m, l),
        }
        .map_err(|e| match &e {
            FfError::InvalidInput { field, .. } if field == "ridge_length_m" => {
                prefix_field("field.", e)
            }
            _ => e,
        })?;
        require_non_negative("field.continuation_ratio", f.continuation_ratio)?;
        if f.continuation_ratio > 0.0 && f.continuation_ratio < 1.0 {
            return Err(FfError::invalid(
                "field.continuation_ratio",
                f.continuation_ratio,
                "0 (off) or >= 1",
            ));
        }
        if f.continuation_ratio >= consts.reach() {
            return Err(FfError::invalid(
                "field.continuation_ratio",
                f.continuation_ratio,
                &format!(
                    "below the field's reach, {:.3} spacings, or the anchor would repel",
                    consts.reach()
                ),
            ));
        }
        require_positive("field.max_step_m", f.max_step_m)?;
        if let Some(v) = f.max_approach_speed_m_s {
            require_positive("field.max_approach_speed_m_s", v)?;
        }
        let s = &self.sensing;
        require_non_negative("sensing.gps_pos_sigma_m", s.gps_pos_sigma_m)?;
        require_non_negative("sensing.gps_vel_sigma_m_s", s.gps_vel_sigma_m_s)?;
        require_non_negative("sensing.rel_pos_sigma_m", s.rel_pos_sigma_m)?;
        if let Some(r) = s.range_m {
            require_positive("sensing.range_m", r)?;
        }
        self.validate_guidance()?;
        self.validate_satellites()?;
        self.validate_formation()?;
        self.validate_truth()?;
        if let Some(g) = &self.guard {
            require_positive("guard.bound_m", g.bound_m)?;
        }
        if let Some(m) = &self.monitor {
            require_positive("monitor.residual_m", m.residual_m)?;
            let w = RateGroup::new("monitor.window_s", m.window_s)?;
            require_multiple("monitor.window_s", w, replan)?;
            if m.window_s < 2.0 * self.replan_s {
                return Err(FfError::invalid(
                    "monitor.window_s",
                    m.window_s,
                    &format!(">= 2 x replan_s ({} s)", 2.0 * self.replan_s),
                ));
            }
        }
        Ok(consts)
    }

    fn validate_guidance(&self) -> FfResult<()> {
        let g = &self.guidance;
        require_positive("guidance.field_range_m", g.field_range_m)?;
        if g.field_range_m <= self.spacing_m {
            return Err(FfError::invalid(
                "guidance.field_range_m",
                g.field_range_m,
                &format!("> spacing_m ({} m)", self.spacing_m),
            ));
        }
        require_positive("guidance.replan_error_m", g.replan_error_m)?;
        if g.fit_samples < 2 {
            return Err(FfError::invalid(
                "guidance.fit_samples",
                g.fit_samples,
                "at least 2",
            ));
        }
        require_non_negative("guidance.settle_s", g.settle_s)?;
        let search = RateGroup::new("guidance.search_step_s", g.search_step_s)?;
        let replan = RateGroup::new("replan_s", self.replan_s)?;
        require_multiple("guidance.search_step_s", search, replan)?;
        if g.max_revolutions > 5 {
            return Err(FfError::invalid(
                "guidance.max_revolutions",
                g.max_revolutions,
                "0 to 5",
            ));
        }
        OnboardModel::of_degree(g.onboard_gravity_degree)?;
        require_non_negative("guidance.safety_n_sigma", g.safety_n_sigma)?;
        Ok(())
    }

    /// Resolve the scenario for run seed `seed` (sensor noise, random chasers).
    pub fn build(&self, seed: u64) -> FfResult<ClusterSim> {
        let constants = self.validate()?;
        let gravity = self.gravity()?;
        let lead = self.lead_index()?;
        let normal = self.normal_eci();
        let mut states: Vec<State6> = Vec::with_capacity(self.satellites.len());
        let mut names: Vec<String> = Vec::new();
        let mut slots: Vec<Option<Vec3>> = Vec::new();
        for (i, s) in self.satellites.iter().enumerate() {
            let r = Vec3::new(s.pos_x_m, s.pos_y_m, s.pos_z_m);
            let st = match (s.vel_x_m_s, s.vel_y_m_s, s.vel_z_m_s) {
                (Some(x), Some(y), Some(z)) => State6::new(r.x, r.y, r.z, x, y, z),
                _ => circular_state(&r, &normal, gravity.mu)
                    .map_err(|e| prefix_field(&format!("satellites.{i}."), e))?,
            };
            states.push(st);
            names.push(s.name.clone());
            slots.push(match (s.slot_hill_x_m, s.slot_hill_y_m, s.slot_hill_z_m) {
                (Some(x), Some(y), Some(z)) => Some(Vec3::new(x, y, z)),
                _ => None,
            });
        }
        if let Some(r) = &self.random {
            let extra = random_starts(
                &states[lead],
                r.count,
                r.radius_m,
                r.min_separation_m,
                self.dims == 2,
                gravity.mu,
                seed,
            )
            .map_err(|e| prefix_field("random.", e))?;
            for (k, s) in extra.iter().skip(1).enumerate() {
                states.push(*s);
                names.push(format!("random{}", k + 1));
                slots.push(None);
            }
        }
        let failure = self.failure.as_ref().map(|f| super::cluster_sim::Failure {
            satellite: names.iter().position(|n| *n == f.satellite).unwrap_or(0),
            t_s: f.t_s,
            dv_hill_m_s: Vec3::new(f.dv_hill_x_m_s, f.dv_hill_y_m_s, f.dv_hill_z_m_s),
            ballistic_coeff_kg_m2: f.ballistic_coeff_kg_m2,
        });
        // Listed satellites may carry their own coefficient; the random chasers take the
        // [dynamics] one.
        let b_default = self.dynamics.ballistic_coeff_kg_m2;
        let ballistic_coeffs_kg_m2 = self.dynamics.drag.then(|| {
            (0..names.len())
                .map(|i| {
                    self.satellites
                        .get(i)
                        .and_then(|s| s.ballistic_coeff_kg_m2)
                        .unwrap_or(b_default)
                })
                .collect()
        });
        let g = &self.guidance;
        let formation = match (self.formation_design(&states)?, &self.formation) {
            (Some(design), Some(f)) => Some(super::cluster_sim::HeldFormation {
                design,
                keeping: f.keeping(self.keep_out_m, self.sensing.rel_pos_sigma_m),
            }),
            _ => None,
        };
        Ok(ClusterSim {
            truth_world: self.truth_world()?,
            formation,
            initial_states_eci: states,
            names,
            lead,
            planar: self.dims == 2,
            constants,
            continuation_ratio: self.field.continuation_ratio,
            continuation_anchor: self.field.continuation_anchor,
            max_step_m: self.field.max_step_m,
            transfer_time_s: self.t_f_s,
            max_approach_speed_m_s: self.field.max_approach_speed_m_s,
            guidance_period_s: self.replan_s,
            duration_s: self.duration_s,
            truth_step_s: self.dynamics.step_s,
            target_velocity: self.field.target_velocity,
            gravity,
            gps_pos_sigma_m: self.sensing.gps_pos_sigma_m,
            gps_vel_sigma_m_s: self.sensing.gps_vel_sigma_m_s,
            rel_pos_sigma_m: self.sensing.rel_pos_sigma_m,
            sensing_range_m: self.sensing.range_m,
            seed,
            failure,
            guard_bound_m: self.guard.as_ref().map(|g| g.bound_m),
            ballistic_coeffs_kg_m2,
            monitor: self.monitor.as_ref().map(|m| MonitorParams {
                residual_m: m.residual_m,
                window_cycles: (m.window_s / self.replan_s).round() as usize,
            }),
            mode: g.mode,
            fuel_aware: FuelAwareParams {
                slots_hill_m: slots,
                field_range_m: g.field_range_m,
                replan_error_m: g.replan_error_m,
                fit_samples: g.fit_samples,
                settle_s: g.settle_s,
                search_step_s: g.search_step_s,
                max_revolutions: g.max_revolutions,
                safety_n_sigma: g.safety_n_sigma,
            },
            onboard: OnboardModel::of_degree(g.onboard_gravity_degree)?,
        })
    }
}

/// An error of a sub-table reported under its table's path.
fn prefix_field(prefix: &str, e: FfError) -> FfError {
    e.rename_field(|field| format!("{prefix}{field}"))
}
