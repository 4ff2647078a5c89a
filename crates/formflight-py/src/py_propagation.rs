//! Force models and propagation, single and batched (GIL released).

use crate::convert::{state6, states6, states_to_py, to_py_err};
use formflight_core::dynamics::{Atmosphere, Drag, ForceModel, Gravity};
use formflight_core::propagation::{self, Integrator};
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, ToPyArray};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// Drag of a force model: None, or (ballistic_coeff_kg_m2, atmosphere) with atmosphere
/// None for Vallado's table or (rho0_kg_m3, h0_m, scale_height_m) for an exponential.
pub type DragSpec = Option<(f64, Option<(f64, f64, f64)>)>;

/// Samples of one propagation: (t (N,), states (N, 6), evaluations, error message).
type Trajectory<'py> = (
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray2<f64>>,
    usize,
    Option<String>,
);

/// Build a force model from plain values (the Python layer validates and documents them).
/// `drag` is None or (ballistic_coeff_kg_m2, atmosphere) with atmosphere "vallado" or
/// (rho0_kg_m3, h0_m, scale_height_m).
pub fn force_model(
    mu: f64,
    radius_m: f64,
    zonal: Vec<f64>,
    drag: DragSpec,
) -> PyResult<ForceModel> {
    let g = Gravity::new(mu, radius_m, zonal).map_err(to_py_err)?;
    let d = match drag {
        None => None,
        Some((b, atm)) => {
            let atmosphere = match atm {
                None => Atmosphere::Vallado,
                Some((rho0, h0_m, scale_m)) => Atmosphere::Exponential {
                    rho0,
                    h0_m,
                    scale_m,
                },
            };
            Some(Drag::new(b, atmosphere, radius_m).map_err(to_py_err)?)
        }
    };
    Ok(ForceModel::new(g, d))
}

pub fn integrator(
    name: &str,
    step: Option<f64>,
    rtol: Option<f64>,
    atol: Option<f64>,
) -> PyResult<Integrator> {
    match name {
        "rk4" => Ok(Integrator::Rk4 {
            step_s: step.unwrap_or(1.0),
        }),
        "dop853" => Ok(Integrator::Dop853 {
            rtol: rtol.unwrap_or(1e-12),
            atol: atol.unwrap_or(1e-6),
            output_step_s: step.unwrap_or(60.0),
        }),
        other => Err(PyValueError::new_err(format!(
            "integrator = {other:?}: must be one of \"rk4\", \"dop853\""
        ))),
    }
}

/// Propagate one state; returns (t (N,), states (N, 6), evaluations, error). A run that
/// stops mid-way returns what it computed and the error's message.
#[pyfunction]
#[pyo3(signature = (state0, duration, integrator_name, step, rtol, atol, mu, radius_m, zonal, drag))]
#[allow(clippy::too_many_arguments)]
fn propagate<'py>(
    py: Python<'py>,
    state0: PyReadonlyArray1<f64>,
    duration: f64,
    integrator_name: &str,
    step: Option<f64>,
    rtol: Option<f64>,
    atol: Option<f64>,
    mu: f64,
    radius_m: f64,
    zonal: Vec<f64>,
    drag: DragSpec,
) -> PyResult<Trajectory<'py>> {
    let x0 = state6("state0", &state0)?;
    let fm = force_model(mu, radius_m, zonal, drag)?;
    let integ = integrator(integrator_name, step, rtol, atol)?;
    let (traj, error) = py
        .detach(|| propagation::propagate_keeping(&x0, duration, integ, &fm))
        .map_err(to_py_err)?;
    Ok((
        traj.t_s.to_pyarray(py),
        states_to_py(py, &traj.states),
        traj.evaluations,
        error.map(|e| e.to_string()),
    ))
}

/// Propagate many states (N, 6) in parallel; returns the final states (N, 6).
#[pyfunction]
#[pyo3(signature = (states0, duration, integrator_name, step, rtol, atol, mu, radius_m, zonal, drag, threads))]
#[allow(clippy::too_many_arguments)]
fn propagate_batch<'py>(
    py: Python<'py>,
    states0: PyReadonlyArray2<f64>,
    duration: f64,
    integrator_name: &str,
    step: Option<f64>,
    rtol: Option<f64>,
    atol: Option<f64>,
    mu: f64,
    radius_m: f64,
    zonal: Vec<f64>,
    drag: DragSpec,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let x0s = states6("states0", &states0)?;
    let fm = force_model(mu, radius_m, zonal, drag)?;
    let integ = integrator(integrator_name, step, rtol, atol)?;
    let out = py.detach(|| match threads {
        None | Some(0) => propagation::propagate_batch_final(&x0s, duration, integ, &fm),
        Some(n) => match rayon::ThreadPoolBuilder::new().num_threads(n).build() {
            Ok(pool) => {
                pool.install(|| propagation::propagate_batch_final(&x0s, duration, integ, &fm))
            }
            Err(e) => Err(formflight_core::FfError::invalid(
                "threads",
                n,
                &format!("thread pool failed: {e}"),
            )),
        },
    });
    Ok(states_to_py(py, &out.map_err(to_py_err)?))
}

/// Natural acceleration at ECI positions (N, 3) [m/s^2], for checks and plots.
#[pyfunction]
#[pyo3(signature = (positions, mu, radius_m, zonal))]
fn gravity_accel<'py>(
    py: Python<'py>,
    positions: PyReadonlyArray2<f64>,
    mu: f64,
    radius_m: f64,
    zonal: Vec<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let g = Gravity::new(mu, radius_m, zonal).map_err(to_py_err)?;
    let arr = positions.as_array();
    if arr.ncols() != 3 {
        return Err(PyValueError::new_err(format!(
            "positions: shape {:?} is not allowed; expected (N, 3) [m]",
            arr.shape()
        )));
    }
    let rows: Vec<Vec<f64>> = arr
        .rows()
        .into_iter()
        .map(|r| {
            let a = g.accel(&formflight_core::Vec3::new(r[0], r[1], r[2]));
            vec![a.x, a.y, a.z]
        })
        .collect();
    if rows.is_empty() {
        return Ok(PyArray2::zeros(py, [0, 3], false));
    }
    Ok(PyArray2::from_vec2(py, &rows).expect("rows"))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(propagate, m)?)?;
    m.add_function(wrap_pyfunction!(propagate_batch, m)?)?;
    m.add_function(wrap_pyfunction!(gravity_accel, m)?)?;
    let _ = states6;
    Ok(())
}
