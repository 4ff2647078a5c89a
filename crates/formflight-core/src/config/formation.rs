//! Station keeping of one formation (`kind = "station_keeping"`): the scenario's tables,
//! their cross-key rules and `build()`, which returns the simulation and the phase to fly.

use super::spacecraft::{take, NavigationMode, OutageModel, SpacecraftConfig};
use crate::actuators::{PwmSettings, ThrusterSettings};
use crate::astro::constants::EGM2008_GM_M3_S2;
use crate::control::Lqr;
use crate::dynamics::{Atmosphere, Drag, ForceModel, Gravity, TruthWorld};
use crate::error::{FfError, FfResult};
use crate::guidance::ReferenceModel;
use crate::nav::ekf::EkfTuning;
use crate::nav::gps::GpsNoise;
use crate::nav::outages::OutageSettings;
use crate::nav::{ControlState, GpsEkfNavigation, NavSettings};
use crate::real_world::EnvironmentConfig;
use crate::relative::references::Formation;
use crate::sim::formation_config::{FormationConfig, FormationSegment};
use crate::sim::formation_sim::FormationSim;
use crate::sim::phases::Phase;
use crate::State6;
use serde::Deserialize;

/// Chief eccentricity from which the elliptical ATO reference beats the circular one
/// (measured sweep, docs/validation.md, "Reference selection").
pub const ATO_ELLIPTICAL_MIN_E: f64 = 0.007;
/// Step of the onboard propagator that predicts the states at the thrust-window start [s].
pub const PREDICTION_STEP_S: f64 = 25.0;
/// Random outages are laid out over the run plus this many orbits, so a run extended by a
/// few orbits (a mission's maneuvers) still sees them.
pub const OUTAGE_MARGIN_ORBITS: f64 = 10.0;
/// Shortest outage the outage process draws [s]: a file may say 0 ("no minimum").
const MIN_OUTAGE_S: f64 = 1e-3;

/// How the reference trajectory is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ReferenceChoice {
    Circular,
    Elliptical,
    /// Elliptical on the chief's one-orbit mean eccentricity vector (guidance/reference_tracker.rs).
    #[serde(rename = "elliptical_mean")]
    EllipticalMean,
    /// The paper's choice (section 4.4): elliptical for ATO, circular for PCO.
    Paper,
    /// As `Paper`, but ATO elliptical only from `ATO_ELLIPTICAL_MIN_E`.
    Auto,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FormationKind {
    Ato,
    Pco,
}

impl From<FormationKind> for Formation {
    fn from(k: FormationKind) -> Self {
        match k {
            FormationKind::Ato => Formation::Ato,
            FormationKind::Pco => Formation::Pco,
        }
    }
}

/// One formation: geometry and reference.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FormationTable {
    pub kind: FormationKind,
    pub separation_m: f64,
    pub phase_deg: f64,
    pub reference: ReferenceChoice,
}

impl FormationTable {
    /// The reference model flown for a chief of eccentricity `e`.
    pub fn reference_model(&self, e: f64) -> ReferenceModel {
        match (self.reference, self.kind) {
            (ReferenceChoice::Circular, _) => ReferenceModel::Circular,
            (ReferenceChoice::Elliptical, _) => ReferenceModel::Elliptical,
            (ReferenceChoice::EllipticalMean, _) => ReferenceModel::EllipticalMean,
            (_, FormationKind::Pco) => ReferenceModel::Circular,
            (ReferenceChoice::Paper, FormationKind::Ato) => ReferenceModel::Elliptical,
            (ReferenceChoice::Auto, FormationKind::Ato) if e >= ATO_ELLIPTICAL_MIN_E => {
                ReferenceModel::Elliptical
            }
            (ReferenceChoice::Auto, FormationKind::Ato) => ReferenceModel::Circular,
        }
    }

    /// The core segment that holds this formation for `duration_s`, handing off at a
    /// command of `handoff_ratio` times the PWM authority.
    pub fn segment(
        &self,
        e: f64,
        duration_s: f64,
        start_on_reference: bool,
        handoff_ratio: f64,
    ) -> FormationSegment {
        FormationSegment {
            formation: self.kind.into(),
            d_m: self.separation_m,
            alpha_rad: self.phase_deg.to_radians(),
            reference: self.reference_model(e),
            duration_s,
            start_on_reference,
            handoff_saturation_ratio: handoff_ratio,
        }
    }
}

/// What a run adds to the scenario: the random streams and the designed LQR gain.
#[derive(Debug, Clone)]
pub struct RunInputs {
    pub seed: u64,
    pub run: u64,
    /// Row-major (3, 6) gain designed from the scenario's `lqr` weights at the chief's
    /// mean motion (the Riccati solution is the design tool's, not the simulation's).
    pub lqr_gain: Vec<f64>,
}

impl SpacecraftConfig {
    fn force_models(&self) -> FfResult<(ForceModel, ForceModel)> {
        let d = &self.dynamics;
        let gravity = Gravity::egm2008(d.gravity_degree)
            .map_err(|_| invalid_key("dynamics.gravity_degree", d.gravity_degree, "1 to 6"))?;
        let drag = if d.drag {
            Some(Drag::new(
                d.ballistic_coeff_kg_m2,
                Atmosphere::Vallado,
                gravity.radius_m,
            )?)
        } else {
            None
        };
        Ok((
            ForceModel::new(gravity.clone(), drag),
            ForceModel::new(gravity, None),
        ))
    }

    /// The chief's inertial state at the start [m, m/s].
    pub fn chief_state0(&self) -> FfResult<State6> {
        self.chief.state0()
    }

    /// The `[truth]` world over a run of `duration_s` [s] (None: the zonal truth).
    pub fn truth_world(&self, duration_s: f64) -> FfResult<Option<TruthWorld>> {
        let sky = EnvironmentConfig {
            epoch: self.epoch.clone(),
            time_scale: self.time_scale.clone(),
            eop_file: self.eop_file.clone(),
        };
        self.truth
            .as_ref()
            .map(|t| t.world(&sky, duration_s))
            .transpose()
    }

    /// The simulation's run-wide settings; a `[truth]` world tabulated over
    /// `world_duration_s` [s].
    pub fn formation_config(
        &self,
        inputs: &RunInputs,
        world_duration_s: f64,
    ) -> FfResult<FormationConfig> {
        self.validate()?;
        let (truth, onboard) = self.force_models()?;
        let (g, a, t) = (&self.gnc, &self.attitude, &self.thruster);
        Ok(FormationConfig {
            truth_world: self.truth_world(world_duration_s)?,
            truth_model: truth,
            onboard_model: onboard,
            step_s: self.dynamics.step_s,
            gnc_period_s: g.gnc_period_s,
            prediction_step_s: PREDICTION_STEP_S,
            pwm: PwmSettings {
                period_s: g.pwm_period_s,
                // The thrust window closes the cycle; the attitude has horizon_s to point.
                thrust_window_s: g.pwm_period_s - a.horizon_s,
                min_on_time_s: t.min_on_time_s,
            },
            thruster: ThrusterSettings {
                thrust_n: t.thrust_n,
                isp_s: t.isp_s,
                wet_mass_kg: self.deputy.wet_mass_kg,
                propellant_kg: t.propellant_kg,
                magnitude_sigma: t.magnitude_error_sigma_frac,
                direction_sigma_rad: t.direction_error_sigma_deg.to_radians(),
            },
            slew_rate_rad_s: a.slew_rate_deg_s.to_radians(),
            firing_tolerance_rad: a.firing_tolerance_deg.to_radians(),
            initial_axis_hill: crate::Vec3::from(a.initial_thrust_axis_hill),
            attitude_dynamics: a.dynamics_settings(),
            thruster_set: t.nozzle_settings(),
            attitude_prediction: a.prediction,
            lqr: Lqr::from_row_major(&inputs.lqr_gain)?,
            record_period_s: g.record_period_s(),
            seed: inputs.seed,
            run: inputs.run,
        })
    }

    /// The navigation's settings (None: perfect navigation), random outages drawn over
    /// `horizon_s`.
    pub fn nav_settings(&self, horizon_s: f64) -> Option<NavSettings> {
        let n = &self.navigation;
        let control_state = match n.mode {
            NavigationMode::Perfect => return None,
            NavigationMode::Gps => ControlState::Gps,
            NavigationMode::Hybrid => ControlState::Hybrid,
            NavigationMode::Ekf => ControlState::Ekf,
        };
        let (gp, ek) = (&n.gps, &n.ekf);
        let duration_min_s = gp.outage_duration_min_s.max(MIN_OUTAGE_S);
        Some(NavSettings {
            noise: GpsNoise {
                abs_pos_m: gp.abs_pos_sigma_m,
                abs_vel_m_s: gp.abs_vel_sigma_m_s,
                rel_pos_m: gp.rel_pos_sigma_m,
                rel_vel_m_s: gp.rel_vel_sigma_m_s,
            },
            outages: OutageSettings {
                enabled: gp.outages,
                count_min: gp.outages_per_orbit_min,
                count_max: gp.outages_per_orbit_max,
                duration_min_s,
                duration_max_s: gp.outage_duration_max_s.max(duration_min_s),
                warm_start_s: gp.warm_start_s,
                orbit_period_s: self.chief.period_s(),
                slew_threshold_rad: if gp.outage_model == OutageModel::Slews {
                    gp.slew_threshold_deg.to_radians()
                } else {
                    0.0
                },
                antenna_mask_rad: (gp.outage_model == OutageModel::Geometry)
                    .then(|| gp.antenna_mask_deg.to_radians()),
            },
            tuning: EkfTuning {
                chief_accel_psd: ek.chief_accel_noise_m_s2_per_sqrt_hz,
                deputy_accel_psd: ek.deputy_accel_noise_m_s2_per_sqrt_hz,
                accel_correlation: ek.accel_noise_correlation,
                burn_error_sigma: ek.burn_error_sigma_frac,
                r_scale: ek.measurement_noise_scale,
            },
            control_state,
            init_pos_sigma_m: ek.initial_pos_sigma_m,
            init_vel_sigma_m_s: ek.initial_vel_sigma_m_s,
            propagator_step_s: ek.propagator_step_s,
            horizon_s,
            scheduled_outages: gp
                .scheduled_outages_s
                .iter()
                .map(|&[a, b]| (a, b))
                .collect(),
        })
    }

    /// The simulation from the chief's start state and the deputy's (`deputy.initial` in
    /// the chief's Hill frame; None: on the chief, to be placed on the reference), random
    /// outages drawn over `nav_horizon_s` [s], the truth world tabulated over
    /// `world_duration_s` [s].
    pub fn build(
        &self,
        inputs: &RunInputs,
        nav_horizon_s: f64,
        world_duration_s: f64,
    ) -> FfResult<FormationSim> {
        let cfg = self.formation_config(inputs, world_duration_s)?;
        let c0 = self.chief_state0()?;
        let d0 = match &self.deputy.initial {
            None => c0,
            Some(r) => crate::frames::eci_state_from_rel_hill(&c0, &r.vector()),
        };
        match self.nav_settings(nav_horizon_s) {
            None => FormationSim::new(cfg, c0, d0),
            Some(ns) => {
                let nav = GpsEkfNavigation::new(
                    ns,
                    cfg.onboard_model.clone(),
                    &c0,
                    &d0,
                    inputs.seed,
                    inputs.run,
                )?;
                FormationSim::with_navigator(cfg, c0, d0, Box::new(nav))
            }
        }
    }

    /// The span the truth world's sky is tabulated over for a run of `orbits` orbits: one
    /// orbit more [s].
    pub fn world_duration_s(&self, orbits: f64) -> f64 {
        // As 2 pi sqrt(a^3 / mu), operation for operation, so the table's span is the one
        // the scenario layer computed before the truth went through this configuration.
        let a = self.chief.semi_major_axis_m();
        (orbits + 1.0) * (2.0 * std::f64::consts::PI * (a.powf(3.0) / EGM2008_GM_M3_S2).sqrt())
    }

    /// A whole number of record periods covering `orbits` [s]: the segment ends on the
    /// tick grid.
    pub fn duration_s(&self, orbits: f64) -> f64 {
        let rec = self.gnc.record_period_s();
        (orbits * self.chief.period_s() / rec).ceil() * rec
    }
}

fn invalid_key(field: &str, value: impl std::fmt::Display, allowed: &str) -> FfError {
    FfError::invalid(field, value, allowed)
}

/// `kind = "station_keeping"`: one formation held for `orbits` orbits.
#[derive(Debug, Clone, Deserialize)]
#[serde(try_from = "serde_json::Value")]
pub struct StationKeepingConfig {
    pub spacecraft: SpacecraftConfig,
    pub formation: FormationTable,
    pub orbits: u32,
}

impl TryFrom<serde_json::Value> for StationKeepingConfig {
    type Error = String;
    fn try_from(v: serde_json::Value) -> Result<Self, String> {
        let (spacecraft, mut own) = SpacecraftConfig::split(v, &["formation", "orbits"])?;
        Ok(StationKeepingConfig {
            spacecraft,
            formation: take(&mut own, "formation")?,
            orbits: take(&mut own, "orbits")?,
        })
    }
}

/// Orbits at the start of a station-keeping run left out of its tracking statistics, as
/// the deputy settles into its controlled limit cycle.
pub const SETTLE_ORBITS: f64 = 1.0;

impl StationKeepingConfig {
    pub fn from_json(text: &str) -> FfResult<Self> {
        serde_json::from_str(text)
            .map_err(|e| FfError::invalid("config", e, "a station-keeping scenario"))
    }

    /// The simulation and the one phase it flies. The phase ends early when the command
    /// exceeds the hand-off ratio (`[handoff]`); the correction is the sequencer's.
    pub fn build(&self, inputs: &RunInputs) -> FfResult<(FormationSim, Phase)> {
        let sc = &self.spacecraft;
        if self.orbits < 1 {
            return Err(FfError::invalid(
                "orbits",
                self.orbits,
                "a whole number >= 1",
            ));
        }
        let period = sc.chief.period_s();
        let duration = sc.duration_s(self.orbits as f64);
        let sim = sc.build(
            inputs,
            duration + OUTAGE_MARGIN_ORBITS * period,
            sc.world_duration_s(self.orbits as f64),
        )?;
        let phase = Phase::StationKeeping {
            segment: self.formation.segment(
                sc.chief.eccentricity(),
                duration,
                sc.deputy.initial.is_none(),
                sc.handoff.segment_ratio(),
            ),
            settle_s: SETTLE_ORBITS * period,
        };
        Ok((sim, phase))
    }
}
