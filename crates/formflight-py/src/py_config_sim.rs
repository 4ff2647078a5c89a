//! A stateful simulation built from a scenario's core configuration, for the sequencers
//! that plan between phases in Python (the hand-off of large station-keeping errors).

use crate::convert::to_py_err;
use crate::py_simulation::PySimulation;
use formflight_core::config::{MissionConfig, RunInputs, StationKeepingConfig};
use formflight_core::guidance::ReferenceModel;
use formflight_core::relative::references::Formation;
use formflight_core::sim::phases::Phase;
use formflight_core::FfError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A phase as the dict `FormationSimulation.run_phase` reads back.
fn phase_dict<'py>(py: Python<'py>, phase: &Phase) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new_bound(py);
    match phase {
        Phase::StationKeeping { segment, settle_s } => {
            d.set_item("kind", "station_keeping")?;
            let kind = match segment.formation {
                Formation::Ato => "ato",
                Formation::Pco => "pco",
            };
            let reference = match segment.reference {
                ReferenceModel::Circular => "circular",
                ReferenceModel::Elliptical => "elliptical",
            };
            d.set_item("formation", kind)?;
            d.set_item("separation_m", segment.d_m)?;
            d.set_item("phase_rad", segment.alpha_rad)?;
            d.set_item("reference", reference)?;
            d.set_item("duration_s", segment.duration_s)?;
            d.set_item("start_on_reference", segment.start_on_reference)?;
            d.set_item("handoff_saturation_ratio", segment.handoff_saturation_ratio)?;
            d.set_item("settle_s", *settle_s)?;
        }
        _ => {
            return Err(to_py_err(FfError::invalid(
                "phase",
                "not station keeping",
                "the station-keeping phase of a configuration",
            )))
        }
    }
    Ok(d)
}

/// The simulation a station-keeping configuration (its scenario's `to_core()` as JSON)
/// builds, and the phase it flies as a dict: (FormationSimulation, phase). A `[handoff]`
/// ends the phase early at a saturated command; the caller plans the correction.
#[pyfunction]
fn station_keeping_simulation<'py>(
    py: Python<'py>,
    config_json: &str,
    seed: u64,
    run: u64,
    lqr_gain: Vec<f64>,
) -> PyResult<(PySimulation, Bound<'py, PyDict>)> {
    let cfg: StationKeepingConfig = crate::py_config::parse("config", config_json)?;
    let inputs = RunInputs {
        seed,
        run,
        lqr_gain,
    };
    let (sim, phase) = cfg.build(&inputs).map_err(to_py_err)?;
    Ok((PySimulation::from_sim(sim), phase_dict(py, &phase)?))
}

/// The simulation a mission configuration (its scenario's `to_core()` as JSON) builds;
/// the mission sequencer flies its phases one at a time.
#[pyfunction]
fn mission_simulation(
    config_json: &str,
    seed: u64,
    run: u64,
    lqr_gain: Vec<f64>,
) -> PyResult<PySimulation> {
    let cfg: MissionConfig = crate::py_config::parse("config", config_json)?;
    let inputs = RunInputs {
        seed,
        run,
        lqr_gain,
    };
    Ok(PySimulation::from_sim(
        cfg.build(&inputs).map_err(to_py_err)?,
    ))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(station_keeping_simulation, m)?)?;
    m.add_function(wrap_pyfunction!(mission_simulation, m)?)?;
    Ok(())
}
