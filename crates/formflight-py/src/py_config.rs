//! Typed configurations from the scenario models: the model's `to_core()` dict arrives as
//! JSON and is deserialized into the core config of its kind, whose keys are the file's.

use crate::convert::to_py_err;
use crate::py_formation::{fly, output_to_py};
use formflight_core::config::spacecraft::ChiefOrbit;
use formflight_core::config::{RunInputs, SpacecraftConfig, StationKeepingConfig};
use formflight_core::FfError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

pub(crate) fn parse<T: serde::de::DeserializeOwned>(what: &str, json: &str) -> PyResult<T> {
    serde_json::from_str(json).map_err(|e| {
        to_py_err(FfError::invalid(
            what,
            e,
            "the scenario model's to_core() dict",
        ))
    })
}

type Problems = Vec<(String, String, String)>;

fn as_tuples(errors: Vec<FfError>) -> Problems {
    errors
        .into_iter()
        .filter_map(|e| match e {
            FfError::InvalidInput {
                field,
                value,
                allowed,
            } => Some((field, value, allowed)),
            _ => None,
        })
        .collect()
}

/// The rules across keys a chief-deputy configuration breaks: [(key, value, allowed)].
#[pyfunction]
fn spacecraft_problems(config_json: &str) -> PyResult<Problems> {
    let cfg: SpacecraftConfig = parse("config", config_json)?;
    Ok(as_tuples(cfg.problems()))
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct ChiefTable {
    chief: ChiefOrbit,
}

/// The rules across keys a chief orbit {"chief": {...}} breaks: [(key, value, allowed)].
#[pyfunction]
fn chief_orbit_problems(config_json: &str) -> PyResult<Problems> {
    let cfg: ChiefTable = parse("config", config_json)?;
    Ok(as_tuples(cfg.chief.problems()))
}

/// Fly a station-keeping configuration; returns {"history", "firings", "phases", "error"}
/// as run_formation does. A run that stops raises SimulationStopped whose `.partial` is
/// that dict up to the stop.
#[pyfunction]
fn run_station_keeping_config<'py>(
    py: Python<'py>,
    config_json: &str,
    seed: u64,
    run: u64,
    lqr_gain: Vec<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let cfg: StationKeepingConfig = parse("config", config_json)?;
    let inputs = RunInputs {
        seed,
        run,
        lqr_gain,
    };
    let (sim, phase) = cfg.build(&inputs).map_err(to_py_err)?;
    let mut out = py.detach(|| fly(Ok(sim), &[phase]));
    let error = out.error.take();
    let records = output_to_py(py, out)?;
    match error {
        None => Ok(records),
        Some(e) => Err(stopped_with(py, e, &records)),
    }
}

/// The typed error of `e` carrying the records kept up to the stop as `.partial`.
pub fn stopped_with(py: Python<'_>, e: FfError, records: &Bound<'_, PyDict>) -> PyErr {
    let err = to_py_err(e);
    let _ = err.value(py).setattr("partial", records);
    err
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(spacecraft_problems, m)?)?;
    m.add_function(wrap_pyfunction!(chief_orbit_problems, m)?)?;
    m.add_function(wrap_pyfunction!(run_station_keeping_config, m)?)?;
    Ok(())
}
