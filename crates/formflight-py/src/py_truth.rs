//! The `[truth]` table as the core's truth world (formflight.scenario.truth.Truth).

use crate::convert::to_py_err;
use formflight_core::dynamics::{
    AreaModel, DragModel, SurfaceCoefficients, TruthForceConfig, TruthForces, TruthWorld,
};
use formflight_core::real_world::EnvironmentConfig;
use formflight_core::FfError;
use pyo3::prelude::*;
use std::sync::Arc;

#[derive(FromPyObject, Clone)]
#[pyo3(from_item_all)]
pub struct PyTruthConfig {
    gravity_degree: usize,
    gravity_order: usize,
    sun: bool,
    moon: bool,
    drag: String,
    harris_priester_exponent: f64,
    srp: bool,
    shadow: bool,
    area_model: String,
    cube_edge_m: f64,
    area_m2: f64,
    drag_coefficient: f64,
    reflectivity_coefficient: f64,
    specular_reflectivity: f64,
    diffuse_reflectivity: f64,
    chief_mass_kg: f64,
    slow_forces_period_s: f64,
    /// The scenario's `epoch`, `time_scale` and `eop_file`.
    epoch: String,
    time_scale: String,
    eop_file: Option<String>,
    /// Length of the run the environment is tabulated over [s] (beyond it, computed afresh).
    duration_s: f64,
}

impl PyTruthConfig {
    pub fn world(&self) -> PyResult<TruthWorld> {
        let drag = match self.drag.as_str() {
            "none" => DragModel::None,
            "harris_priester" => DragModel::HarrisPriester {
                exponent: self.harris_priester_exponent,
            },
            "exponential" => DragModel::ExponentialTable,
            other => {
                return Err(to_py_err(FfError::invalid(
                    "truth.drag",
                    other,
                    "\"none\", \"harris_priester\" or \"exponential\"",
                )))
            }
        };
        let area = match self.area_model.as_str() {
            "cube" => AreaModel::cube(self.cube_edge_m).map_err(to_py_err)?,
            "cannonball" => AreaModel::Cannonball {
                area_m2: self.area_m2,
            },
            other => {
                return Err(to_py_err(FfError::invalid(
                    "truth.area_model",
                    other,
                    "\"cube\" or \"cannonball\"",
                )))
            }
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
        })
        .and_then(|f| f.with_slow_forces_period(self.slow_forces_period_s))
        .map_err(to_py_err)?;
        formflight_core::error::require_positive("truth.chief_mass_kg", self.chief_mass_kg)
            .map_err(to_py_err)?;
        // The real sky at the scenario's epoch: IAU 2006/2000A Earth orientation with the
        // EOP file (zeros by default), the Sun and Moon series.
        let provider = EnvironmentConfig {
            epoch: self.epoch.clone(),
            time_scale: self.time_scale.clone(),
            eop_file: self.eop_file.clone(),
        }
        .build(self.duration_s)
        .map_err(to_py_err)?;
        Ok(TruthWorld {
            forces: Arc::new(forces),
            provider: Arc::new(provider),
            chief_mass_kg: self.chief_mass_kg,
        })
    }
}
