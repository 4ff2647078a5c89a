//! Settings of a chief-deputy formation simulation (FIONA) and their validation.

use crate::actuators::{PwmSettings, Thruster, ThrusterSettings};
use crate::control::Lqr;
use crate::dynamics::ForceModel;
use crate::error::{require_positive, FfError, FfResult};
use crate::guidance::ReferenceModel;
use crate::relative::references::Formation;

/// Settings that hold for a whole run.
#[derive(Debug, Clone)]
pub struct FormationConfig {
    /// Truth force model of both spacecraft (the zonal path; replaced in the truth
    /// stepping by `truth_world` when that is set).
    pub truth_model: ForceModel,
    /// Full truth forces (gravity field, Sun, Moon, drag, SRP) and their environment.
    pub truth_world: Option<crate::dynamics::TruthWorld>,
    /// Onboard propagator model (attitude prediction, EKF time update).
    pub onboard_model: ForceModel,
    /// Truth integration step [s] (RK4).
    pub step_s: f64,
    /// GNC period: navigation, reference update, attitude re-targeting [s].
    pub gnc_period_s: f64,
    /// Onboard propagator step for predictions [s].
    pub prediction_step_s: f64,
    pub pwm: PwmSettings,
    pub thruster: ThrusterSettings,
    /// Attitude slew rate [rad/s].
    pub slew_rate_rad_s: f64,
    /// A firing starts only with the thrust axis within this angle of its direction [rad]
    /// (actuators/attitude.rs); PI turns the check off.
    pub firing_tolerance_rad: f64,
    /// The deputy's thrust axis at the start, chief Hill frame (normalized on use).
    pub initial_axis_hill: crate::Vec3,
    /// Rigid-body attitude with wheels (None: the kinematic slew at `slew_rate_rad_s`).
    pub attitude_dynamics: Option<crate::actuators::attitude_dynamics::AttitudeDynamicsSettings>,
    /// The nozzles behind the thrust (None: one ideal nozzle on the thrust axis).
    pub thruster_set: Option<crate::actuators::thruster_set::ThrusterSetSettings>,
    /// Attitude prediction (section 6.1): on, or compute at the period start and thrust late.
    pub attitude_prediction: bool,
    pub lqr: Lqr,
    /// Record a row every this many seconds (a multiple of the GNC period) [s].
    pub record_period_s: f64,
    pub seed: u64,
    pub run: u64,
}

impl FormationConfig {
    pub fn validate(&self) -> FfResult<()> {
        require_positive("step_s", self.step_s)?;
        require_positive("gnc_period_s", self.gnc_period_s)?;
        require_positive("prediction_step_s", self.prediction_step_s)?;
        require_positive("slew_rate", self.slew_rate_rad_s)?;
        if !(self.firing_tolerance_rad > 0.0 && self.firing_tolerance_rad <= std::f64::consts::PI) {
            return Err(FfError::invalid(
                "firing_tolerance_rad",
                self.firing_tolerance_rad,
                "must be in (0, pi]",
            ));
        }
        let n = self.initial_axis_hill.norm();
        if !(n.is_finite() && n > 0.0) {
            return Err(FfError::invalid(
                "initial_axis_hill",
                format!("{:?}", self.initial_axis_hill.as_slice()),
                "must be finite and of non-zero length",
            ));
        }
        if let Some(d) = &self.attitude_dynamics {
            d.validate()?;
        }
        if let Some(t) = &self.thruster_set {
            t.validate()?;
        }
        require_positive("record_period_s", self.record_period_s)?;
        self.pwm.validate()?;
        self.thruster.validate()?;
        if self.pwm.window_start_s() < 0.0 {
            return Err(FfError::invalid(
                "thrust_window_s",
                self.pwm.thrust_window_s,
                "must not exceed the PWM period",
            ));
        }
        Ok(())
    }
}

/// One station-keeping formation.
#[derive(Debug, Clone, Copy)]
pub struct FormationSegment {
    pub formation: Formation,
    /// Separation distance d_ref [m].
    pub d_m: f64,
    /// Phase angle alpha [rad].
    pub alpha_rad: f64,
    pub reference: ReferenceModel,
    /// Duration [s].
    pub duration_s: f64,
    /// Reset the deputy onto the reference at the start (a station-keeping study);
    /// false in a mission, where the deputy arrives by a maneuver.
    pub start_on_reference: bool,
    /// End the segment at a PWM period start whose command exceeds the PWM authority by
    /// more than this factor, for the sequencer to plan a correction
    /// (control/saturation.rs); infinite: never.
    pub handoff_saturation_ratio: f64,
}

/// A planned finite burn of a maneuver, times from the maneuver start.
#[derive(Debug, Clone, Copy)]
pub struct PlannedBurn {
    /// Start [s].
    pub start_s: f64,
    /// On-time [s].
    pub duration_s: f64,
    /// Thrust direction in the Hill frame at the burn start (unit vector).
    pub direction_hill: crate::Vec3,
}

/// Reject a segment duration that is not a finite time > 0.
pub fn require_duration(duration_s: f64) -> FfResult<()> {
    if !(duration_s.is_finite() && duration_s > 0.0) {
        return Err(FfError::invalid(
            "duration_s",
            duration_s,
            "must be a finite duration > 0 s",
        ));
    }
    Ok(())
}

/// Check a maneuver's burns: each inside the maneuver and along a finite non-zero direction.
pub fn validate_burns(burns: &[PlannedBurn], duration_s: f64) -> FfResult<()> {
    require_duration(duration_s)?;
    for (k, b) in burns.iter().enumerate() {
        if !(b.start_s >= 0.0 && b.duration_s >= 0.0 && b.start_s + b.duration_s <= duration_s) {
            return Err(FfError::invalid(
                &format!("burns[{k}]"),
                format!("start {} s, on-time {} s", b.start_s, b.duration_s),
                &format!("must start at >= 0 s and end by the maneuver end ({duration_s} s)"),
            ));
        }
        if !(b.direction_hill.norm() > 0.0 && b.direction_hill.iter().all(|v| v.is_finite())) {
            return Err(FfError::invalid(
                &format!("burns[{k}].direction_hill"),
                format!("{:?}", b.direction_hill.as_slice()),
                "must be a finite non-zero vector",
            ));
        }
    }
    Ok(())
}

/// The thruster's running totals at one instant, to summarize a segment from.
#[derive(Debug, Clone, Copy)]
pub struct Totals {
    pub dv_m_s: f64,
    pub mass_kg: f64,
    pub on_time_s: f64,
    pub firings: usize,
}

impl Totals {
    pub fn of(thruster: &Thruster, firings: usize) -> Self {
        Totals {
            dv_m_s: thruster.dv_m_s,
            mass_kg: thruster.mass_kg,
            on_time_s: thruster.on_time_total_s,
            firings,
        }
    }
}

/// What a segment of the run did.
#[derive(Debug, Clone, Copy, Default)]
pub struct SegmentSummary {
    pub start_s: f64,
    pub end_s: f64,
    /// Delta-v spent [m/s].
    pub dv_m_s: f64,
    /// Propellant spent [kg].
    pub propellant_kg: f64,
    /// Thruster on-time [s].
    pub on_time_s: f64,
    /// RMS and maximum 3D tracking error, truth against reference, after `settle_s` [m].
    pub rms_tracking_error_m: f64,
    pub max_tracking_error_m: f64,
    pub firings: usize,
    /// Station keeping ended early to hand a large error to a planned correction.
    pub handed_off: bool,
    /// Largest command over the PWM authority seen at a period start [-].
    pub max_saturation_ratio: f64,
}

impl SegmentSummary {
    /// The segment from `start_s` (totals `a`) to `end_s` (totals `b`).
    pub fn between(
        start_s: f64,
        end_s: f64,
        a: &Totals,
        b: &Totals,
        rms_m: f64,
        max_m: f64,
    ) -> Self {
        SegmentSummary {
            start_s,
            end_s,
            dv_m_s: b.dv_m_s - a.dv_m_s,
            propellant_kg: a.mass_kg - b.mass_kg,
            on_time_s: b.on_time_s - a.on_time_s,
            rms_tracking_error_m: rms_m,
            max_tracking_error_m: max_m,
            firings: b.firings - a.firings,
            ..Default::default()
        }
    }
}
