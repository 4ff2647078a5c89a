//! The interface between the truth simulation and the flight software's knowledge.

use crate::{State6, Vec3};

/// A deputy firing the flight software knows of, within one navigation interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KnownBurn {
    /// Start, from the previous navigation update [s].
    pub start_s: f64,
    /// Part of the firing inside this interval [s].
    pub duration_s: f64,
    /// Nominal acceleration (ECI) [m/s^2].
    pub accel_eci: Vec3,
    /// Whole on-time of the firing this part belongs to [s]: its execution error is one
    /// draw for the whole firing, which the filter spreads over the parts.
    pub firing_duration_s: f64,
}

/// Diagnostics of the latest update (truth is used only here, never by the flight code).
#[derive(Debug, Clone, Copy, Default)]
pub struct NavDiagnostics {
    pub gps_available: bool,
    pub nees: f64,
    /// 1-sigma of the relative position estimate (sqrt of the trace of its covariance) [m].
    pub rel_pos_sigma_m: f64,
    /// Per-axis 1-sigmas (ECI) of the relative position [m] and velocity [m/s] estimates.
    pub rel_pos_sigma_eci_m: Vec3,
    pub rel_vel_sigma_eci_m_s: Vec3,
    /// Pre-fit residual of the relative position measurement, ECI [m].
    pub rel_pos_residual_m: Vec3,
    /// Estimation errors, ECI: relative position [m] and velocity [m/s].
    pub rel_pos_error_m: Vec3,
    pub rel_vel_error_m_s: Vec3,
}

/// What the controller sees at a GNC tick.
#[derive(Debug, Clone, Copy)]
pub struct NavEstimate {
    /// Chief ECI state used for the Hill rotations [m, m/s].
    pub chief_eci: State6,
    /// Deputy ECI state (onboard propagator initial condition) [m, m/s].
    pub deputy_eci: State6,
    /// Relative state for the control law, chief Hill frame [m, m/s].
    pub rel_hill: State6,
}

/// A navigation system, stepped at the GNC rate.
pub trait Navigator: Send {
    /// Advance to GNC tick `t_s` with the truth states and the thrust acceleration the
    /// deputy applied since the last tick (known to the flight software), as
    /// [`KnownBurn`] parts.
    fn update(
        &mut self,
        t_s: f64,
        chief: &State6,
        deputy: &State6,
        burns: &[KnownBurn],
    ) -> NavEstimate;

    /// The truth states were set anew (a study that starts the deputy on its reference):
    /// re-initialize the estimate around them.
    fn reset(&mut self, _t_s: f64, _chief: &State6, _deputy: &State6) {}

    /// A slew of `angle_rad` starts at `t_s` (receivers may lose lock).
    fn notify_slew(&mut self, _t_s: f64, _angle_rad: f64, _rate_rad_s: f64) {}

    /// Velocity changes the flight software commanded outside its thruster (the
    /// separation springs), applied to the truth at `t_s`, ECI [m/s].
    fn notify_impulses(&mut self, _t_s: f64, _dv_chief_eci: &Vec3, _dv_deputy_eci: &Vec3) {}

    /// The deputy's true thrust axis (ECI unit vector) for the next update: its GPS
    /// antenna sits on a face orthogonal to it (geometry-driven outages), along
    /// `antenna_eci` when the attitude is simulated in full (None: turned as near the
    /// zenith as the axis allows).
    fn observe_attitude(&mut self, _deputy_axis_eci: &Vec3, _antenna_eci: Option<&Vec3>) {}

    /// Diagnostics of the last update.
    fn diagnostics(&self) -> NavDiagnostics {
        NavDiagnostics {
            gps_available: true,
            ..Default::default()
        }
    }
}

/// Truth states, no noise. `model` gives the chief acceleration for the Hill-frame rate.
#[derive(Debug, Clone)]
pub struct PerfectNavigation {
    pub model: crate::dynamics::ForceModel,
}

impl Navigator for PerfectNavigation {
    fn update(
        &mut self,
        _t_s: f64,
        chief: &State6,
        deputy: &State6,
        _burns: &[KnownBurn],
    ) -> NavEstimate {
        NavEstimate {
            chief_eci: *chief,
            deputy_eci: *deputy,
            rel_hill: crate::frames::hill_perturbed::rel_state_hill_model(
                &self.model,
                chief,
                deputy,
            ),
        }
    }
}
