//! Conversions between numpy arrays and core types, with shape checks that name the argument.

use formflight_core::{FfError, State6, Vec3};
use numpy::{
    PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods,
};
use pyo3::exceptions::{PyFloatingPointError, PyValueError};
use pyo3::prelude::*;

/// Map a core error to its typed Python exception (`formflight.errors`): InputError
/// (a ValueError) with .field/.value/.allowed, or SimulationStopped (a FloatingPointError)
/// with .t_s/.reason; the structure of the error crosses the boundary.
pub fn to_py_err(e: FfError) -> PyErr {
    let message = e.to_string();
    Python::attach(|py| {
        let typed = || -> PyResult<PyErr> {
            let errors = py.import("formflight.errors")?;
            let obj = match &e {
                FfError::InvalidInput {
                    field,
                    value,
                    allowed,
                } => errors
                    .getattr("InputError")?
                    .call1((&message, field, value, allowed))?,
                FfError::Impact { t_s, body, .. } => errors
                    .getattr("SimulationStopped")?
                    .call1((&message, *t_s, format!("{body} below the surface")))?,
                FfError::NumericalBlowup { t_s, .. } => errors
                    .getattr("SimulationStopped")?
                    .call1((&message, *t_s, "non-finite state"))?,
                FfError::Stopped {
                    t_s, body, reason, ..
                } => errors.getattr("SimulationStopped")?.call1((
                    &message,
                    *t_s,
                    format!("{body} {reason}"),
                ))?,
            };
            Ok(PyErr::from_value(obj))
        };
        typed().unwrap_or_else(|_| match e {
            FfError::InvalidInput { .. } => PyValueError::new_err(message.clone()),
            _ => PyFloatingPointError::new_err(message.clone()),
        })
    })
}

pub fn state6(name: &str, a: &PyReadonlyArray1<f64>) -> PyResult<State6> {
    let s = a
        .as_slice()
        .map_err(|_| PyValueError::new_err(format!("{name}: array must be contiguous")))?;
    if s.len() != 6 {
        return Err(PyValueError::new_err(format!(
            "{name}: shape ({},) is not allowed; expected shape (6,) [m, m/s]",
            s.len()
        )));
    }
    Ok(State6::from_column_slice(s))
}

/// An optional direction (3,) (a thrust axis, ECI); None when not given.
pub fn direction3(name: &str, a: Option<&PyReadonlyArray1<f64>>) -> PyResult<Option<Vec3>> {
    let Some(a) = a else { return Ok(None) };
    let s = a
        .as_slice()
        .map_err(|_| PyValueError::new_err(format!("{name}: array must be contiguous")))?;
    if s.len() != 3 {
        return Err(PyValueError::new_err(format!(
            "{name}: shape ({},) is not allowed; expected shape (3,)",
            s.len()
        )));
    }
    Ok(Some(Vec3::from_column_slice(s)))
}

pub fn states6(name: &str, a: &PyReadonlyArray2<f64>) -> PyResult<Vec<State6>> {
    let shape = a.shape();
    if shape.len() != 2 || shape[1] != 6 {
        return Err(PyValueError::new_err(format!(
            "{name}: shape {:?} is not allowed; expected shape (N, 6) [m, m/s]",
            shape
        )));
    }
    let arr = a.as_array();
    Ok((0..shape[0])
        .map(|i| State6::from_iterator(arr.row(i).iter().copied()))
        .collect())
}

pub fn states_to_py<'py>(py: Python<'py>, states: &[State6]) -> Bound<'py, PyArray2<f64>> {
    // One flat buffer handed to numpy and viewed as (N, 6): no per-row allocation.
    let mut flat = Vec::with_capacity(6 * states.len());
    for s in states {
        flat.extend_from_slice(s.as_slice());
    }
    PyArray1::from_vec(py, flat)
        .reshape([states.len(), 6])
        .expect("6 values per state")
}

pub fn state_to_py<'py>(py: Python<'py>, s: &State6) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, s.as_slice())
}
