//! A stateful formation simulation for Python sequencers (the mission runner): fly one
//! phase at a time, read the states between phases, collect the records at the end.

use crate::convert::{state_to_py, to_py_err};
use crate::py_formation::{make_sim, parse_phases, setup, summary_dict, PyFormationConfig};
use formflight_core::sim::formation_sim::FormationSim;
use formflight_core::sim::phases::run_phases_indexed;
use numpy::{PyArray1, PyReadonlyArray1, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use std::sync::{Mutex, MutexGuard};

#[pyclass(name = "FormationSimulation", module = "formflight._core")]
pub struct PySimulation {
    // A class may be shared between threads; the simulation's navigator is Send, not Sync.
    sim: Mutex<FormationSim>,
    phases_flown: usize,
}

impl PySimulation {
    fn sim(&self) -> MutexGuard<'_, FormationSim> {
        // After a panic in a phase (raised to Python as PanicException) the records kept
        // so far stay readable.
        self.sim
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }

    /// A simulation built elsewhere (from a scenario's core configuration).
    pub fn from_sim(sim: FormationSim) -> Self {
        PySimulation {
            sim: Mutex::new(sim),
            phases_flown: 0,
        }
    }
}

#[pymethods]
impl PySimulation {
    #[new]
    fn new(
        config: PyFormationConfig,
        chief0: PyReadonlyArray1<f64>,
        deputy0: PyReadonlyArray1<f64>,
    ) -> PyResult<Self> {
        let (cfg, nav, c0, d0) = setup(&config, &chief0, &deputy0)?;
        let sim = make_sim(&cfg, &nav, c0, d0).map_err(to_py_err)?;
        Ok(PySimulation {
            sim: Mutex::new(sim),
            phases_flown: 0,
        })
    }

    /// Fly one phase dict (see run_formation); returns its summary. The GIL is released.
    /// A failure mid-phase raises and keeps everything recorded so far.
    fn run_phase<'py>(
        &mut self,
        py: Python<'py>,
        phase: Bound<'py, PyDict>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let list = PyList::new(py, [phase])?;
        let ph = parse_phases(&list)?;
        let k = self.phases_flown;
        let sim = self.sim.get_mut().unwrap_or_else(|p| p.into_inner());
        let (summaries, err) = py.detach(move || run_phases_indexed(sim, &ph, k));
        self.phases_flown += 1;
        if let Some(e) = err {
            // Typed as the core said: InputError for a bad phase, SimulationStopped for a
            // run that could not go on (the records so far stay in the simulation).
            return Err(to_py_err(e));
        }
        summary_dict(py, &summaries[0])
    }

    /// Current time since the start [s].
    fn t_s(&self) -> f64 {
        self.sim().t_s()
    }

    /// Truth chief ECI state (6,).
    fn chief<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        state_to_py(py, &self.sim().chief)
    }

    /// Truth deputy ECI state (6,).
    fn deputy<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        state_to_py(py, &self.sim().deputy)
    }

    /// Truth relative state in the chief's Hill frame (6,).
    fn rel_hill<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        state_to_py(py, &self.sim().rel_hill())
    }

    /// The flight software's estimates of the chief and deputy ECI states at the last
    /// navigation update: (chief (6,), deputy (6,)). Truth under perfect navigation.
    fn estimate<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        let sim = self.sim();
        let e = sim.nav_estimate();
        (
            state_to_py(py, &e.chief_eci),
            state_to_py(py, &e.deputy_eci),
        )
    }

    /// The thrust axis (ECI unit vector, (3,)).
    fn axis_eci<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.sim().axis_eci().as_slice().to_pyarray(py)
    }

    /// The largest wheel momentum so far, of any wheel [N m s] (None: kinematic attitude).
    fn wheel_momentum_peak_n_m_s(&self) -> Option<f64> {
        self.sim().wheel_momentum_peak_n_m_s()
    }

    /// Deputy mass [kg] and the dV delivered so far [m/s].
    fn mass_kg(&self) -> f64 {
        self.sim().thruster.mass_kg
    }

    fn dv_m_s(&self) -> f64 {
        self.sim().thruster.dv_m_s
    }

    /// The time history and the firing log recorded so far: two dicts of numpy arrays.
    fn records<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyDict>)> {
        let sim = self.sim();
        let h = PyDict::new(py);
        for (k, v) in sim.history.clone().into_map() {
            h.set_item(k, v.to_pyarray(py))?;
        }
        let f = PyDict::new(py);
        for (k, v) in sim.firings.clone().into_map() {
            f.set_item(k, v.to_pyarray(py))?;
        }
        Ok((h, f))
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PySimulation>()
}
