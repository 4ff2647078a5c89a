//! Held formations of the cluster: the designed starts and the e/i-vector separations.

use crate::convert::{states_to_py, to_py_err};
use crate::py_cluster::parse_config;
use formflight_core::cluster::natural_formation::ei_separation_m;
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The `[formation]` design of a cluster scenario (its JSON) for the lead's listed
/// start: dict with `states` (N, 6) ECI starts on the designed relative orbits, `rates`
/// (omega, kappa, nu) [rad/s], `size_m` and `ei_separation_m` (N, N), the smallest
/// radial/cross-track distance of each pair over one period of the onboard model [m].
#[pyfunction]
fn cluster_formation_design<'py>(
    py: Python<'py>,
    config_json: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg = parse_config(config_json)?;
    let sim = cfg.build(0).map_err(to_py_err)?;
    let Some(held) = &sim.formation else {
        return Err(PyValueError::new_err(
            "formation: None is not allowed; expected a [formation] table (guidance.mode = \"hold\")",
        ));
    };
    let onboard = cfg
        .formation
        .as_ref()
        .map(|f| f.onboard_gravity())
        .transpose()
        .map_err(to_py_err)?
        .expect("a [formation] table");
    let design = &held.design;
    let lead = sim.initial_states_eci[sim.lead];
    let states = design.initial_states_eci(&lead, &onboard);
    let n = states.len();
    let mut sep = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            if i != j {
                let rel = design.reference(j, 0.0) - design.reference(i, 0.0);
                sep[i * n + j] = ei_separation_m(&rel, &design.rates);
            }
        }
    }
    let d = PyDict::new(py);
    d.set_item("states", states_to_py(py, &states))?;
    let r = design.rates;
    d.set_item("rates", (r.omega, r.kappa, r.nu))?;
    d.set_item("size_m", design.size_m)?;
    d.set_item(
        "ei_separation_m",
        PyArray1::from_vec(py, sep).reshape([n, n])?,
    )?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(cluster_formation_design, m)?)?;
    Ok(())
}
