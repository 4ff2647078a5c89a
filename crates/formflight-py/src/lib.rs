//! formflight._core: thin PyO3 bindings over formflight-core.
//!
//! Arrays cross the boundary as numpy float64 arrays that Rust copies on entry, so no
//! Rust object ever reads memory that Python owns later. Long runs release the GIL.

use pyo3::prelude::*;

mod convert;
mod py_astro;
mod py_cluster;
mod py_cluster_formation;
mod py_cluster_safety;
mod py_config;
mod py_config_sim;
mod py_environment;
mod py_formation;
mod py_gnss;
mod py_maneuvers;
mod py_propagation;
mod py_relative;
mod py_simulation;
mod py_truth;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    py_astro::register(m)?;
    py_propagation::register(m)?;
    py_formation::register(m)?;
    py_relative::register(m)?;
    py_cluster::register(m)?;
    py_cluster_formation::register(m)?;
    py_cluster_safety::register(m)?;
    py_simulation::register(m)?;
    py_config::register(m)?;
    py_config_sim::register(m)?;
    py_maneuvers::register(m)?;
    py_gnss::register(m)?;
    py_environment::register(m)?;
    Ok(())
}
