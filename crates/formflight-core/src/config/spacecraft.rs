//! The settings a chief-deputy scenario shares between station keeping and the mission,
//! table by table. Field names are the scenario file's keys (`gnc.pwm_period_s`), so an
//! error names the key a user wrote. Defaults live in the scenario models only: every key
//! is required here.
//!
//! `problems()` is the one home of the rules that join several keys (e.g. the PWM period
//! a whole multiple of the GNC period); single-key ranges are the scenario models'.

pub use super::attitude_dynamics_config::{AttitudeDynamics, AttitudeModel};
use crate::error::FfError;
use serde::Deserialize;

/// Eyer et al. (2010), section 6: the PWM approximation breaks down above this period [s].
pub const PWM_STABILITY_LIMIT_S: f64 = 155.0;
/// Perigee and apogee altitudes the force models are built for [m]: below ~100 km an orbit
/// decays within a revolution; above ~2000 km zonal-only gravity and the exponential
/// atmosphere are no longer the dominant terms.
pub const MIN_PERIGEE_ALTITUDE_M: f64 = 100e3;
pub const MAX_APOGEE_ALTITUDE_M: f64 = 2000e3;
/// Semi-major axis altitude when a file gives neither `altitude_m` nor `a_m` [m].
pub const DEFAULT_ALTITUDE_M: f64 = 650e3;

pub use super::chief::ChiefOrbit;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dynamics {
    pub gravity_degree: usize,
    pub drag: bool,
    pub ballistic_coeff_kg_m2: f64,
    pub step_s: f64,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RelativeState {
    pub rel_pos_hill_x_m: f64,
    pub rel_pos_hill_y_m: f64,
    pub rel_pos_hill_z_m: f64,
    pub rel_vel_hill_x_m_s: f64,
    pub rel_vel_hill_y_m_s: f64,
    pub rel_vel_hill_z_m_s: f64,
}

impl RelativeState {
    pub fn vector(&self) -> crate::State6 {
        crate::State6::from_column_slice(&[
            self.rel_pos_hill_x_m,
            self.rel_pos_hill_y_m,
            self.rel_pos_hill_z_m,
            self.rel_vel_hill_x_m_s,
            self.rel_vel_hill_y_m_s,
            self.rel_vel_hill_z_m_s,
        ])
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Deputy {
    pub wet_mass_kg: f64,
    pub initial: Option<RelativeState>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Thruster {
    pub thrust_n: f64,
    pub isp_s: f64,
    pub min_on_time_s: f64,
    pub propellant_kg: f64,
    pub magnitude_error_sigma_frac: f64,
    pub direction_error_sigma_deg: f64,
    #[serde(default)]
    pub nozzles: super::thruster_nozzles_config::Nozzles,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gnc {
    pub gnc_period_s: f64,
    pub pwm_period_s: f64,
    pub allow_unstable_pwm: bool,
    /// Record a history row every this many seconds (None: every GNC step).
    pub record_period_s: Option<f64>,
}

impl Gnc {
    pub fn record_period_s(&self) -> f64 {
        self.record_period_s.unwrap_or(self.gnc_period_s)
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Attitude {
    pub slew_rate_deg_s: f64,
    pub prediction: bool,
    pub horizon_s: f64,
    /// A firing starts only with the thrust axis within this angle of its direction [deg].
    #[serde(default = "default_firing_tolerance_deg")]
    pub firing_tolerance_deg: f64,
    /// The deputy's thrust axis at the start, in the chief's Hill frame (normalized).
    #[serde(default = "default_initial_thrust_axis_hill")]
    pub initial_thrust_axis_hill: [f64; 3],
    /// Kinematic slew or rigid body with wheels (actuators/attitude_dynamics.rs).
    #[serde(default)]
    pub model: AttitudeModel,
    #[serde(default)]
    pub dynamics: AttitudeDynamics,
}

fn default_initial_thrust_axis_hill() -> [f64; 3] {
    crate::actuators::attitude::DEFAULT_INITIAL_AXIS_HILL
}

fn default_firing_tolerance_deg() -> f64 {
    crate::actuators::attitude::DEFAULT_FIRING_TOLERANCE_DEG
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Lqr {
    pub q_pos_scale: f64,
    pub q_vel_scale: f64,
    pub r_scale: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gps {
    pub measurement_period_s: f64,
    pub abs_pos_sigma_m: f64,
    pub abs_vel_sigma_m_s: f64,
    pub rel_pos_sigma_m: f64,
    pub rel_vel_sigma_m_s: f64,
    pub outages: bool,
    pub outages_per_orbit_min: u32,
    pub outages_per_orbit_max: u32,
    pub outage_duration_min_s: f64,
    pub outage_duration_max_s: f64,
    pub warm_start_s: f64,
    /// What lays out the outages (nav/outages.rs, nav/antenna_lock.rs).
    pub outage_model: OutageModel,
    pub slew_threshold_deg: f64,
    /// With the geometry model: the deputy antenna's largest boresight angle off the
    /// zenith that keeps lock [deg].
    pub antenna_mask_deg: f64,
    /// Blackouts at given times, [start_s, end_s] from the run's start, besides the random
    /// ones (the paper's 360 s test of section 7).
    #[serde(default)]
    pub scheduled_outages_s: Vec<[f64; 2]>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ekf {
    pub chief_accel_noise_m_s2_per_sqrt_hz: f64,
    pub deputy_accel_noise_m_s2_per_sqrt_hz: f64,
    #[serde(default)]
    pub accel_noise_correlation: f64,
    pub burn_error_sigma_frac: f64,
    pub measurement_noise_scale: f64,
    pub initial_pos_sigma_m: f64,
    pub initial_vel_sigma_m_s: f64,
    pub propagator_step_s: f64,
}

/// What lays out the GPS outages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum OutageModel {
    /// The paper's statistics: a count per orbit, log-uniform durations, random times.
    Random,
    /// An outage at every slew larger than `slew_threshold_deg`.
    Slews,
    /// The deputy's antenna off the zenith by more than `antenna_mask_deg`.
    Geometry,
}

/// Where the controller's relative state comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NavigationMode {
    Perfect,
    Gps,
    Hybrid,
    Ekf,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Navigation {
    pub mode: NavigationMode,
    pub gps: Gps,
    pub ekf: Ekf,
}

/// The tables of a chief-deputy scenario, as the scenario file has them.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpacecraftConfig {
    pub chief: ChiefOrbit,
    pub dynamics: Dynamics,
    pub deputy: Deputy,
    pub thruster: Thruster,
    pub gnc: Gnc,
    pub attitude: Attitude,
    pub lqr: Lqr,
    pub navigation: Navigation,
    /// The simulated world's forces (None: the `[dynamics]` zonal model, the onboard one).
    #[serde(default)]
    pub truth: Option<super::truth::TruthTable>,
    pub handoff: super::truth::HandoffTable,
    /// Where the run sits in time: the file's `epoch`, `time_scale` and `eop_file`.
    pub epoch: String,
    pub time_scale: String,
    #[serde(default)]
    pub eop_file: Option<String>,
}

type Tables = serde_json::Map<String, serde_json::Value>;

impl SpacecraftConfig {
    /// A scenario kind's configuration split into the spacecraft tables and the kind's
    /// own `keys` (serde's `flatten` cannot refuse unknown keys; this way every key is
    /// either the kind's or a spacecraft table's).
    pub fn split(value: serde_json::Value, keys: &[&str]) -> Result<(Self, Tables), String> {
        let serde_json::Value::Object(mut all) = value else {
            return Err("a table of the scenario's keys".into());
        };
        let mut own = Tables::new();
        for k in keys {
            let v = all
                .remove(*k)
                .ok_or_else(|| format!("missing field `{k}`"))?;
            own.insert((*k).to_string(), v);
        }
        let sc =
            serde_json::from_value(serde_json::Value::Object(all)).map_err(|e| e.to_string())?;
        Ok((sc, own))
    }
}

/// The kind's own key `key` of `own` (split off by `SpacecraftConfig::split`).
pub fn take<T: serde::de::DeserializeOwned>(own: &mut Tables, key: &str) -> Result<T, String> {
    let v = own
        .remove(key)
        .ok_or_else(|| format!("missing field `{key}`"))?;
    serde_json::from_value(v).map_err(|e| format!("{key}: {e}"))
}

/// `k` a whole number >= 1, to a relative tolerance of 1e-9 (periods given in seconds).
fn whole_multiple(k: f64) -> bool {
    (k - k.round()).abs() <= 1e-9 * k.max(1.0) && k.round() >= 1.0
}

pub(super) fn problem(field: &str, value: f64, allowed: String) -> FfError {
    FfError::invalid(field, fmt_value(value), &allowed)
}

/// A value as the scenario layer prints it (Python's repr of a float).
pub(super) fn fmt_value(v: f64) -> String {
    if v.is_finite() && v == v.trunc() && v.abs() < 1e16 {
        format!("{v:.1}")
    } else {
        format!("{v:?}")
    }
}

/// A period as the messages print it (Python's `:g`).
pub(super) fn g(v: f64) -> String {
    let s = format!("{v}");
    s.strip_suffix(".0").map(str::to_string).unwrap_or(s)
}

impl Gps {
    pub fn problems(&self) -> Vec<FfError> {
        let mut out = Vec::new();
        if self.outages_per_orbit_max < self.outages_per_orbit_min {
            out.push(FfError::invalid(
                "navigation.gps.outages_per_orbit_max",
                self.outages_per_orbit_max,
                &format!(">= outages_per_orbit_min ({})", self.outages_per_orbit_min),
            ));
        }
        for (k, &[a, b]) in self.scheduled_outages_s.iter().enumerate() {
            if !(a.is_finite() && b.is_finite() && a >= 0.0 && b > a) {
                out.push(FfError::invalid(
                    &format!("navigation.gps.scheduled_outages_s[{k}]"),
                    format!("[{}, {}]", fmt_value(a), fmt_value(b)),
                    "[start_s, end_s] with 0 <= start_s < end_s",
                ));
            }
        }
        if self.outage_duration_max_s < self.outage_duration_min_s {
            out.push(problem(
                "navigation.gps.outage_duration_max_s",
                self.outage_duration_max_s,
                format!(
                    ">= outage_duration_min_s ({})",
                    fmt_value(self.outage_duration_min_s)
                ),
            ));
        }
        out
    }
}

impl SpacecraftConfig {
    /// Every rule across keys that this configuration breaks, each naming its key.
    pub fn problems(&self) -> Vec<FfError> {
        let mut out = self.chief.problems();
        out.extend(self.navigation.gps.problems());
        if let Some(t) = &self.truth {
            out.extend(t.problems());
        }
        out.extend(self.handoff.problems());
        let gn = &self.gnc;
        let (pwm, gnc) = (gn.pwm_period_s, gn.gnc_period_s);
        if pwm >= PWM_STABILITY_LIMIT_S && !gn.allow_unstable_pwm {
            out.push(problem(
                "gnc.pwm_period_s",
                pwm,
                format!(
                    "< {} s (above it the PWM loop goes unstable, Eyer 2010 section 6; \
                     gnc.allow_unstable_pwm = true accepts it for a stability sweep)",
                    g(PWM_STABILITY_LIMIT_S)
                ),
            ));
        }
        if !whole_multiple(pwm / gnc) {
            out.push(problem(
                "gnc.pwm_period_s",
                pwm,
                format!("a whole multiple of gnc.gnc_period_s ({} s)", g(gnc)),
            ));
        }
        let step = self.dynamics.step_s;
        if !whole_multiple(gnc / step) {
            out.push(problem(
                "gnc.gnc_period_s",
                gnc,
                format!("a whole multiple of dynamics.step_s ({} s)", g(step)),
            ));
        }
        if let Some(rec) = gn.record_period_s {
            if !whole_multiple(rec / gnc) {
                out.push(problem(
                    "gnc.record_period_s",
                    rec,
                    format!("a whole multiple of gnc.gnc_period_s ({} s)", g(gnc)),
                ));
            }
        }
        let tol = self.attitude.firing_tolerance_deg;
        if !(tol > 0.0 && tol <= 180.0) {
            out.push(problem(
                "attitude.firing_tolerance_deg",
                tol,
                "in (0, 180] deg (180: fire whatever the pointing)".to_string(),
            ));
        }
        let ax = self.attitude.initial_thrust_axis_hill;
        let n = (ax[0] * ax[0] + ax[1] * ax[1] + ax[2] * ax[2]).sqrt();
        if !(n.is_finite() && n > 0.0) {
            out.push(FfError::invalid(
                "attitude.initial_thrust_axis_hill",
                format!(
                    "[{}, {}, {}]",
                    fmt_value(ax[0]),
                    fmt_value(ax[1]),
                    fmt_value(ax[2])
                ),
                "a finite vector of non-zero length (normalized on use)",
            ));
        }
        // Checked whatever the model, so a file's table is right before it is switched on.
        if let Err(e) = self.attitude.rigid_body().validate() {
            out.push(e);
        }
        if let Some(Err(e)) = self.thruster.nozzle_settings().map(|n| n.validate()) {
            out.push(e);
        }
        let horizon = self.attitude.horizon_s;
        if horizon >= pwm {
            out.push(problem(
                "attitude.horizon_s",
                horizon,
                format!(
                    "< gnc.pwm_period_s ({} s); the thrust must fit in the cycle",
                    g(pwm)
                ),
            ));
        }
        let meas = self.navigation.gps.measurement_period_s;
        if (meas - gnc).abs() > 1e-9 * gnc {
            out.push(problem(
                "navigation.gps.measurement_period_s",
                meas,
                format!(
                    "= gnc.gnc_period_s ({} s): a fix arrives at every GNC step",
                    g(gnc)
                ),
            ));
        }
        if horizon < pwm && !whole_multiple(horizon / gnc) {
            out.push(problem(
                "attitude.horizon_s",
                horizon,
                format!(
                    "a whole multiple of gnc.gnc_period_s ({} s): the thrust starts on a GNC step",
                    g(gnc)
                ),
            ));
        }
        let (prop, wet) = (self.thruster.propellant_kg, self.deputy.wet_mass_kg);
        if prop >= wet {
            out.push(problem(
                "thruster.propellant_kg",
                prop,
                format!("< deputy.wet_mass_kg ({} kg)", g(wet)),
            ));
        }
        out
    }

    /// The first rule this configuration breaks, if any.
    pub fn validate(&self) -> crate::FfResult<()> {
        match self.problems().into_iter().next() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The CanX-4&5 tables as `to_core()` gives them for the default scenario.
    const CANX45_TABLES: &str = r#"{
        "chief": {"altitude_m": 650000.0, "a_m": null, "e": 0.001, "inc_deg": 98.0,
                  "raan_deg": 0.0, "argp_deg": 0.0, "nu_deg": 0.0},
        "dynamics": {"gravity_degree": 6, "drag": false, "ballistic_coeff_kg_m2": 80.0, "step_s": 1.0},
        "deputy": {"wet_mass_kg": 7.0, "initial": null},
        "thruster": {"thrust_n": 0.005, "isp_s": 35.0, "min_on_time_s": 0.02, "propellant_kg": 0.284,
                     "magnitude_error_sigma_frac": 0.01, "direction_error_sigma_deg": 0.5},
        "gnc": {"gnc_period_s": 5.0, "pwm_period_s": 65.0, "allow_unstable_pwm": false,
                "record_period_s": null},
        "attitude": {"slew_rate_deg_s": 3.0, "prediction": true, "horizon_s": 50.0},
        "lqr": {"q_pos_scale": 1.0, "q_vel_scale": 1.0, "r_scale": 1.0},
        "navigation": {"mode": "hybrid",
            "gps": {"measurement_period_s": 5.0, "abs_pos_sigma_m": 3.5, "abs_vel_sigma_m_s": 0.075,
                    "rel_pos_sigma_m": 0.035, "rel_vel_sigma_m_s": 0.02, "outages": true,
                    "outages_per_orbit_min": 20, "outages_per_orbit_max": 50,
                    "outage_duration_min_s": 5.0, "outage_duration_max_s": 360.0,
                    "warm_start_s": 30.0, "outage_model": "random", "slew_threshold_deg": 30.0,
                    "antenna_mask_deg": 70.0},
            "ekf": {"chief_accel_noise_m_s2_per_sqrt_hz": 1e-8, "deputy_accel_noise_m_s2_per_sqrt_hz": 1e-8,
                    "burn_error_sigma_frac": 0.01, "measurement_noise_scale": 1.0,
                    "initial_pos_sigma_m": 1.0, "initial_vel_sigma_m_s": 0.01, "propagator_step_s": 5.0}},
        "handoff": {"enabled": true, "saturation_ratio": 2.0, "transfer_orbits": 2.0,
                    "max_transfer_orbits": 3.0, "max_handoffs": 3},
        "epoch": "2010-01-01T00:00:00", "time_scale": "UTC", "eop_file": null
    }"#;

    fn canx45() -> SpacecraftConfig {
        serde_json::from_str(CANX45_TABLES).unwrap()
    }

    fn fields(c: &SpacecraftConfig) -> Vec<String> {
        c.problems()
            .into_iter()
            .map(|e| match e {
                FfError::InvalidInput { field, .. } => field,
                other => panic!("{other:?}"),
            })
            .collect()
    }

    #[test]
    fn paper_settings_break_no_rule() {
        assert!(canx45().validate().is_ok());
    }

    #[test]
    fn each_cross_key_rule_names_its_key() {
        let mut c = canx45();
        c.gnc.pwm_period_s = 67.0; // not a multiple of 5 s
        assert_eq!(fields(&c), ["gnc.pwm_period_s"]);
        let mut c = canx45();
        c.gnc.pwm_period_s = 160.0; // a multiple, but above the 155 s stability limit
        assert_eq!(fields(&c), ["gnc.pwm_period_s"]);
        c.gnc.allow_unstable_pwm = true;
        assert!(fields(&c).is_empty());
        let mut c = canx45();
        c.dynamics.step_s = 2.0; // 5 s GNC is not a multiple of a 2 s step
        assert_eq!(fields(&c), ["gnc.gnc_period_s"]);
        let mut c = canx45();
        c.attitude.horizon_s = 52.0;
        assert_eq!(fields(&c), ["attitude.horizon_s"]);
        let mut c = canx45();
        c.thruster.propellant_kg = 7.0;
        assert_eq!(fields(&c), ["thruster.propellant_kg"]);
        let mut c = canx45();
        c.navigation.gps.outages_per_orbit_min = 60;
        assert_eq!(fields(&c), ["navigation.gps.outages_per_orbit_max"]);
        let mut c = canx45();
        c.handoff.max_transfer_orbits = 1.5; // shorter than the 2-orbit first window
        assert_eq!(fields(&c), ["handoff.max_transfer_orbits"]);
    }

    #[test]
    fn chief_perigee_below_100_km_is_refused() {
        // a = R + 400 km, e = 0.05: perigee altitude 400e3 - 0.05 (R + 400e3) = 61 km.
        let mut c = canx45();
        c.chief.altitude_m = Some(400e3);
        c.chief.e = 0.05;
        assert_eq!(fields(&c), ["chief.altitude_m"]);
    }

    #[test]
    fn unknown_and_missing_keys_are_refused() {
        let extra = CANX45_TABLES.replace("\"step_s\": 1.0", "\"step_s\": 1.0, \"stepsize\": 1.0");
        let e = serde_json::from_str::<SpacecraftConfig>(&extra).unwrap_err();
        assert!(e.to_string().contains("unknown field `stepsize`"), "{e}");
        let missing = CANX45_TABLES.replace("\"isp_s\": 35.0, ", "");
        let e = serde_json::from_str::<SpacecraftConfig>(&missing).unwrap_err();
        assert!(e.to_string().contains("missing field `isp_s`"), "{e}");
    }

    #[test]
    fn mean_motion_is_keplerian() {
        let c = canx45();
        let a: f64 = 6378136.3 + 650e3;
        let n = (3.986004415e14 / (a * a * a)).sqrt();
        assert!((c.chief.mean_motion_rad_s() - n).abs() <= 1e-15 * n);
        assert!((c.chief.period_s() - 2.0 * std::f64::consts::PI / n).abs() < 1e-9);
    }
}
