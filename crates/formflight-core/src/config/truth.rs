//! The `[truth]` table: the force model of the simulated world, chosen apart from the
//! onboard zonal model the flight software carries, and evaluated in the real sky of the
//! scenario's `epoch` (keys as the file's; docs/models/truth_and_onboard_models.md).

use super::spacecraft::{g, problem};
use crate::dynamics::{
    AreaModel, DragModel, SurfaceCoefficients, TruthForceConfig, TruthForces, TruthWorld,
};
use crate::error::{FfError, FfResult};
use crate::real_world::EnvironmentConfig;
use serde::Deserialize;
use std::sync::Arc;

/// `truth.drag`: the density model of the truth's drag.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TruthDrag {
    None,
    HarrisPriester,
    Exponential,
}

/// `truth.area_model`: the surface drag and radiation pressure act on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AreaChoice {
    /// The cube's six facets at the spacecraft's attitude.
    Cube,
    /// One area for every direction.
    Cannonball,
}

/// A key's enum from the text the file uses (`"harris_priester"`), erring with the key.
fn from_key<T: serde::de::DeserializeOwned>(key: &str, text: &str, allowed: &str) -> FfResult<T> {
    serde_json::from_value(serde_json::Value::String(text.to_string()))
        .map_err(|_| FfError::invalid(key, format!("{text:?}"), allowed))
}

impl std::str::FromStr for TruthDrag {
    type Err = FfError;
    fn from_str(s: &str) -> FfResult<Self> {
        from_key(
            "truth.drag",
            s,
            "\"none\", \"harris_priester\" or \"exponential\"",
        )
    }
}

impl std::str::FromStr for AreaChoice {
    type Err = FfError;
    fn from_str(s: &str) -> FfResult<Self> {
        from_key("truth.area_model", s, "\"cube\" or \"cannonball\"")
    }
}

#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TruthTable {
    pub gravity_degree: usize,
    pub gravity_order: usize,
    pub sun: bool,
    pub moon: bool,
    pub drag: TruthDrag,
    pub harris_priester_exponent: f64,
    pub srp: bool,
    pub shadow: bool,
    pub area_model: AreaChoice,
    pub cube_edge_m: f64,
    pub area_m2: f64,
    pub drag_coefficient: f64,
    pub reflectivity_coefficient: f64,
    pub specular_reflectivity: f64,
    pub diffuse_reflectivity: f64,
    pub chief_mass_kg: f64,
    /// Multirate truth: sample period of the slow forces [s] (0: every force at every
    /// stage; docs/models/multirate_truth.md).
    pub slow_forces_period_s: f64,
}

impl TruthTable {
    /// Every rule across the table's keys it breaks, each naming its key.
    pub fn problems(&self) -> Vec<FfError> {
        let mut out = Vec::new();
        if self.gravity_order > self.gravity_degree {
            out.push(FfError::invalid(
                "truth.gravity_order",
                self.gravity_order,
                &format!("<= gravity_degree ({})", self.gravity_degree),
            ));
        }
        if self.specular_reflectivity + self.diffuse_reflectivity > 1.0 {
            out.push(problem(
                "truth.specular_reflectivity",
                self.specular_reflectivity,
                format!(
                    "specular + diffuse <= 1 (diffuse_reflectivity is {})",
                    g(self.diffuse_reflectivity)
                ),
            ));
        }
        out
    }

    /// The truth world in the sky of `sky`, its Earth orientation and ephemerides
    /// tabulated over `duration_s` [s] (beyond it, computed afresh).
    pub fn world(&self, sky: &EnvironmentConfig, duration_s: f64) -> FfResult<TruthWorld> {
        if let Some(e) = self.problems().into_iter().next() {
            return Err(e);
        }
        let drag = match self.drag {
            TruthDrag::None => DragModel::None,
            TruthDrag::HarrisPriester => DragModel::HarrisPriester {
                exponent: self.harris_priester_exponent,
            },
            TruthDrag::Exponential => DragModel::ExponentialTable,
        };
        let area = match self.area_model {
            AreaChoice::Cube => AreaModel::cube(self.cube_edge_m)?,
            AreaChoice::Cannonball => AreaModel::Cannonball {
                area_m2: self.area_m2,
            },
        };
        let forces = TruthForces::build(TruthForceConfig {
            gravity_degree: self.gravity_degree,
            gravity_order: self.gravity_order,
            sun: self.sun,
            moon: self.moon,
            drag,
            srp: self.srp,
            shadow: self.shadow,
            area,
            surface: SurfaceCoefficients {
                drag_coefficient: self.drag_coefficient,
                reflectivity_coefficient: self.reflectivity_coefficient,
                specular_reflectivity: self.specular_reflectivity,
                diffuse_reflectivity: self.diffuse_reflectivity,
            },
        })?
        .with_slow_forces_period(self.slow_forces_period_s)
        .map_err(|_| {
            FfError::invalid(
                "truth.slow_forces_period_s",
                self.slow_forces_period_s,
                "must lie in [0, 60] s (0: every force at every stage)",
            )
        })?;
        crate::error::require_positive("truth.chief_mass_kg", self.chief_mass_kg)?;
        // IAU 2006/2000A Earth orientation with the EOP file (zeros by default), the Sun
        // and Moon series.
        let provider = sky.build(duration_s)?;
        Ok(TruthWorld {
            forces: Arc::new(forces),
            provider: Arc::new(provider),
            chief_mass_kg: self.chief_mass_kg,
        })
    }
}

/// `[handoff]`: errors too large for the LQR handed to a planned correction
/// (docs/models/saturation_station_keeping.md). The planner is the scenario layer's
/// (formflight.fiona.handoff); the simulation ends a station-keeping segment when the
/// command exceeds `saturation_ratio` times the PWM authority.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandoffTable {
    pub enabled: bool,
    pub saturation_ratio: f64,
    pub transfer_orbits: f64,
    pub max_transfer_orbits: f64,
    pub max_handoffs: u32,
}

impl HandoffTable {
    pub fn problems(&self) -> Vec<FfError> {
        let mut out = Vec::new();
        if self.max_transfer_orbits < self.transfer_orbits {
            out.push(problem(
                "handoff.max_transfer_orbits",
                self.max_transfer_orbits,
                format!(">= transfer_orbits ({})", g(self.transfer_orbits)),
            ));
        }
        out
    }

    /// The command-to-authority ratio a station-keeping segment hands off at (infinite:
    /// never).
    pub fn segment_ratio(&self) -> f64 {
        if self.enabled && self.max_handoffs > 0 {
            self.saturation_ratio
        } else {
            f64::INFINITY
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FULL: &str = r#"{"gravity_degree": 20, "gravity_order": 20, "sun": true, "moon": true,
        "drag": "harris_priester", "harris_priester_exponent": 6.0, "srp": true, "shadow": true,
        "area_model": "cube", "cube_edge_m": 0.2, "area_m2": 0.04, "drag_coefficient": 2.2,
        "reflectivity_coefficient": 1.3, "specular_reflectivity": 0.1,
        "diffuse_reflectivity": 0.2, "chief_mass_kg": 6.5, "slow_forces_period_s": 10.0}"#;

    #[test]
    fn enums_cross_as_the_file_spells_them() {
        let t: TruthTable = serde_json::from_str(FULL).unwrap();
        assert_eq!(t.drag, TruthDrag::HarrisPriester);
        assert_eq!(t.area_model, AreaChoice::Cube);
        let bad = FULL.replace("harris_priester\"", "msis\"");
        let e = serde_json::from_str::<TruthTable>(&bad).unwrap_err();
        assert!(e.to_string().contains("unknown variant `msis`"), "{e}");
        assert_eq!(
            "exponential".parse::<TruthDrag>().unwrap(),
            TruthDrag::Exponential
        );
        let e = "msis".parse::<TruthDrag>().unwrap_err().to_string();
        assert!(e.starts_with("truth.drag = \"msis\""), "{e}");
    }

    #[test]
    fn cross_key_rules_name_their_keys() {
        let mut t: TruthTable = serde_json::from_str(FULL).unwrap();
        assert!(t.problems().is_empty());
        t.gravity_order = 21;
        t.specular_reflectivity = 0.9;
        let keys: Vec<String> = t
            .problems()
            .into_iter()
            .map(|e| match e {
                FfError::InvalidInput { field, .. } => field,
                other => panic!("{other:?}"),
            })
            .collect();
        assert_eq!(keys, ["truth.gravity_order", "truth.specular_reflectivity"]);
    }
}
