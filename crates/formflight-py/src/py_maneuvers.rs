//! Bindings for maneuver planning: fly a phase list and hand back the final states, so
//! the planner can start from exactly the state the simulation reaches (after a
//! separation and its coast, or at a maneuver end for the target formation).

use crate::convert::{state_to_py, to_py_err};
use crate::py_formation::{make_sim, parse_phases, setup, summary_dict, PyFormationConfig};
use formflight_core::sim::phases::run_phases;
use numpy::{PyReadonlyArray1, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

/// Fly `phases` from chief0 and deputy0 (ECI, (6,)) and return {"t_s", "chief",
/// "deputy" (ECI, (6,)), "rel_hill" ((6,), truth, chief Hill frame), "mass_kg",
/// "axis_eci" (the thrust axis, (3,)), "phases" (summaries)}. `axis_eci` (3,): the
/// thrust axis the flight starts with (None: the simulation's own start, nadir). A failure
/// mid-run raises ValueError with the core's message.
#[pyfunction]
#[pyo3(signature = (config, chief0, deputy0, phases, axis_eci=None))]
fn maneuver_final_states<'py>(
    py: Python<'py>,
    config: PyFormationConfig,
    chief0: PyReadonlyArray1<f64>,
    deputy0: PyReadonlyArray1<f64>,
    phases: Bound<'py, PyList>,
    axis_eci: Option<PyReadonlyArray1<f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    let axis0 = crate::convert::direction3("axis_eci", axis_eci.as_ref())?;
    let (cfg, nav, c0, d0) = setup(&config, &chief0, &deputy0)?;
    let ph = parse_phases(&phases)?;
    let res = py.detach(|| -> Result<_, formflight_core::FfError> {
        let mut sim = make_sim(&cfg, &nav, c0, d0)?;
        if let Some(a) = axis0 {
            sim.set_axis_eci(&a)?;
        }
        let (summaries, err) = run_phases(&mut sim, &ph);
        if let Some(e) = err {
            return Err(e);
        }
        Ok((
            sim.t_s(),
            sim.chief,
            sim.deputy,
            sim.rel_hill(),
            sim.thruster.mass_kg,
            sim.axis_eci(),
            summaries,
        ))
    });
    let (t, c, d, rel, mass, axis, summaries) = res.map_err(to_py_err)?;
    let out = PyDict::new(py);
    out.set_item("t_s", t)?;
    out.set_item("chief", state_to_py(py, &c))?;
    out.set_item("deputy", state_to_py(py, &d))?;
    out.set_item("rel_hill", state_to_py(py, &rel))?;
    out.set_item("mass_kg", mass)?;
    out.set_item("axis_eci", axis.as_slice().to_pyarray(py))?;
    let s = PyList::empty(py);
    for x in &summaries {
        s.append(summary_dict(py, x)?)?;
    }
    out.set_item("phases", s)?;
    Ok(out)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(maneuver_final_states, m)?)?;
    Ok(())
}
