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

/// A phase as the JSON of the dict `FormationSimulation.run_phase` reads back (text, so
/// this file needs no Python container API).
fn phase_json(phase: &Phase) -> PyResult<String> {
    let Phase::StationKeeping { segment, settle_s } = phase else {
        return Err(to_py_err(FfError::invalid(
            "phase",
            "not station keeping",
            "the station-keeping phase of a configuration",
        )));
    };
    let kind = match segment.formation {
        Formation::Ato => "ato",
        Formation::Pco => "pco",
    };
    let reference = match segment.reference {
        ReferenceModel::Circular => "circular",
        ReferenceModel::Elliptical => "elliptical",
        ReferenceModel::EllipticalMean => "elliptical_mean",
    };
    // JSON has no infinity: a segment that never hands off leaves the ratio out.
    let ratio = segment.handoff_saturation_ratio;
    Ok(serde_json::json!({
        "kind": "station_keeping",
        "formation": kind,
        "separation_m": segment.d_m,
        "phase_rad": segment.alpha_rad,
        "reference": reference,
        "duration_s": segment.duration_s,
        "start_on_reference": segment.start_on_reference,
        "handoff_saturation_ratio": if ratio.is_finite() { Some(ratio) } else { None },
        "settle_s": settle_s,
    })
    .to_string())
}

/// The simulation a station-keeping configuration (its scenario's `to_core()` as JSON)
/// builds, and the phase it flies as the JSON of a phase dict: (FormationSimulation,
/// phase_json). A `[handoff]` ends the phase early at a saturated command; the caller
/// plans the correction.
#[pyfunction]
fn station_keeping_simulation(
    config_json: &str,
    seed: u64,
    run: u64,
    lqr_gain: Vec<f64>,
) -> PyResult<(PySimulation, String)> {
    let cfg: StationKeepingConfig = crate::py_config::parse("config", config_json)?;
    let inputs = RunInputs {
        seed,
        run,
        lqr_gain,
    };
    let (sim, phase) = cfg.build(&inputs).map_err(to_py_err)?;
    Ok((PySimulation::from_sim(sim), phase_json(&phase)?))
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
