//! The `[truth]` table as the core's truth world (formflight.scenario.truth.Truth).

use crate::convert::to_py_err;
use formflight_core::config::truth::TruthTable;
use formflight_core::dynamics::TruthWorld;
use formflight_core::real_world::EnvironmentConfig;
use pyo3::prelude::*;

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
    /// The core's `[truth]` table and sky from these keys (the one builder of the world).
    pub fn world(&self) -> PyResult<TruthWorld> {
        let table = TruthTable {
            gravity_degree: self.gravity_degree,
            gravity_order: self.gravity_order,
            sun: self.sun,
            moon: self.moon,
            drag: self.drag.parse().map_err(to_py_err)?,
            harris_priester_exponent: self.harris_priester_exponent,
            srp: self.srp,
            shadow: self.shadow,
            area_model: self.area_model.parse().map_err(to_py_err)?,
            cube_edge_m: self.cube_edge_m,
            area_m2: self.area_m2,
            drag_coefficient: self.drag_coefficient,
            reflectivity_coefficient: self.reflectivity_coefficient,
            specular_reflectivity: self.specular_reflectivity,
            diffuse_reflectivity: self.diffuse_reflectivity,
            chief_mass_kg: self.chief_mass_kg,
            slow_forces_period_s: self.slow_forces_period_s,
        };
        let sky = EnvironmentConfig {
            epoch: self.epoch.clone(),
            time_scale: self.time_scale.clone(),
            eop_file: self.eop_file.clone(),
        };
        table.world(&sky, self.duration_s).map_err(to_py_err)
    }
}
