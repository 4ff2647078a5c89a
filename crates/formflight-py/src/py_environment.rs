//! Time scales and the real-world environment (Earth orientation, Sun, Moon) for Python.

use crate::convert::to_py_err;
use formflight_core::environment::EnvironmentProvider;
use formflight_core::real_world::{EopTable, RealWorldEnvironment, SimEpoch, TimeScaleName};
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::Path;

fn finite_times(t_s: &PyReadonlyArray1<f64>) -> PyResult<Vec<f64>> {
    let t = t_s
        .as_slice()
        .map_err(|_| PyValueError::new_err("t_s: array must be contiguous"))?
        .to_vec();
    if let Some(k) = t.iter().position(|v| !v.is_finite()) {
        return Err(PyValueError::new_err(format!(
            "t_s[{k}] = {}: must be finite",
            t[k]
        )));
    }
    Ok(t)
}

/// Check a scenario epoch; returns its TT seconds since J2000.0.
#[pyfunction]
fn epoch_tt_j2000_s(epoch: &str, time_scale: &str) -> PyResult<f64> {
    Ok(SimEpoch::parse(epoch, time_scale)
        .map_err(to_py_err)?
        .start
        .tt_j2000_s())
}

/// Labels `YYYY-MM-DDThh:mm:ss.fffffffff` in `label_scale` of epoch + t_s (TAI seconds).
#[pyfunction]
fn time_labels(
    epoch: &str,
    time_scale: &str,
    t_s: PyReadonlyArray1<f64>,
    label_scale: &str,
) -> PyResult<Vec<String>> {
    let ep = SimEpoch::parse(epoch, time_scale).map_err(to_py_err)?;
    let scale = TimeScaleName::parse("label_scale", label_scale).map_err(to_py_err)?;
    finite_times(&t_s)?
        .into_iter()
        .map(|t| ep.at(t).label(scale).map_err(to_py_err))
        .collect()
}

/// Earth orientation and Sun/Moon at epoch + t_s, as numpy arrays in a dict:
/// `itrf_from_gcrf` (N, 3, 3), `earth_rate_itrf_rad_s`, `sun_pos_gcrf_m`, `moon_pos_gcrf_m` (N, 3).
#[pyfunction]
#[pyo3(signature = (epoch, time_scale, t_s, eop_file=None))]
fn environment_samples<'py>(
    py: Python<'py>,
    epoch: &str,
    time_scale: &str,
    t_s: PyReadonlyArray1<f64>,
    eop_file: Option<&str>,
) -> PyResult<Bound<'py, PyDict>> {
    let ep = SimEpoch::parse(epoch, time_scale).map_err(to_py_err)?;
    let t = finite_times(&t_s)?;
    if let Some(k) = t.iter().position(|v| *v < 0.0) {
        return Err(PyValueError::new_err(format!(
            "t_s[{k}] = {}: must be >= 0 (seconds after the epoch)",
            t[k]
        )));
    }
    let eop = match eop_file {
        Some(p) => EopTable::from_finals_file(Path::new(p)).map_err(to_py_err)?,
        None => EopTable::zeros(),
    };
    let span = t.iter().copied().fold(0.0, f64::max);
    let env = RealWorldEnvironment::new(ep, eop, span).map_err(to_py_err)?;
    let n = t.len();
    let (mut rot, mut rate, mut sun, mut moon) = (
        Vec::with_capacity(9 * n),
        Vec::with_capacity(3 * n),
        Vec::with_capacity(3 * n),
        Vec::with_capacity(3 * n),
    );
    for &ti in &t {
        let e = env.at(ti);
        // Row-major, as numpy reads it.
        rot.extend(e.itrf_from_gcrf.transpose().iter().copied());
        rate.extend(e.earth_rate_itrf_rad_s.iter().copied());
        sun.extend(e.sun_pos_gcrf_m.iter().copied());
        moon.extend(e.moon_pos_gcrf_m.iter().copied());
    }
    let out = PyDict::new(py);
    out.set_item(
        "itrf_from_gcrf",
        PyArray1::from_vec(py, rot).reshape([n, 3, 3])?,
    )?;
    out.set_item(
        "earth_rate_itrf_rad_s",
        PyArray1::from_vec(py, rate).reshape([n, 3])?,
    )?;
    out.set_item(
        "sun_pos_gcrf_m",
        PyArray1::from_vec(py, sun).reshape([n, 3])?,
    )?;
    out.set_item(
        "moon_pos_gcrf_m",
        PyArray1::from_vec(py, moon).reshape([n, 3])?,
    )?;
    Ok(out)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(epoch_tt_j2000_s, m)?)?;
    m.add_function(wrap_pyfunction!(time_labels, m)?)?;
    m.add_function(wrap_pyfunction!(environment_samples, m)?)?;
    Ok(())
}
