//! The `[truth]` table as the core's truth world (formflight.scenario.truth.Truth).

use crate::convert::to_py_err;
use formflight_core::astro::constants::EARTH_ROTATION_RATE_RAD_S;
use formflight_core::dynamics::{
    AreaModel, DragModel, SurfaceCoefficients, TruthForceConfig, TruthForces, TruthWorld,
    UniformRotationEnvironment,
};
use formflight_core::{FfError, Vec3};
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
        .map_err(to_py_err)?;
        formflight_core::error::require_positive("truth.chief_mass_kg", self.chief_mass_kg)
            .map_err(to_py_err)?;
        // The simple world until the epoch-driven Earth orientation and ephemerides are
        // wired: the Earth turning uniformly, the Sun at 1 AU on +x, the Moon at its mean
        // distance on +y (documented in docs/models/truth_and_onboard_models.md).
        let provider = UniformRotationEnvironment {
            angle0_rad: 0.0,
            rate_rad_s: EARTH_ROTATION_RATE_RAD_S,
            sun_pos_gcrf_m: Vec3::new(149_597_870_700.0, 0.0, 0.0),
            moon_pos_gcrf_m: Vec3::new(0.0, 384_400e3, 0.0),
        };
        Ok(TruthWorld {
            forces: Arc::new(forces),
            provider: Arc::new(provider),
            chief_mass_kg: self.chief_mass_kg,
        })
    }
}
