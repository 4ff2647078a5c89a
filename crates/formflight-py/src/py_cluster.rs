//! Cluster navigation: run a cluster simulation (GIL released), evaluate the field.

use crate::convert::{states_to_py, to_py_err};
use formflight_core::cluster::{random_starts, ClusterConfig, FieldConstants, NetField};
use formflight_core::{FfError, State6, Vec3};
use numpy::{
    PyArray1, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods, ToPyArray,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

fn constants(
    spacing_m: f64,
    keep_out_m: f64,
    ridge_length_m: Option<f64>,
) -> PyResult<FieldConstants> {
    match ridge_length_m {
        None => FieldConstants::from_spacing(spacing_m, keep_out_m),
        Some(l) => FieldConstants::with_ridge_length(spacing_m, keep_out_m, l),
    }
    .map_err(to_py_err)
}

fn vec3s(name: &str, a: &PyReadonlyArray2<f64>) -> PyResult<Vec<Vec3>> {
    let shape = a.shape();
    if shape.len() != 2 || shape[1] != 3 {
        return Err(PyValueError::new_err(format!(
            "{name}: shape {shape:?} is not allowed; expected (N, 3) [m]"
        )));
    }
    let arr = a.as_array();
    Ok((0..shape[0])
        .map(|i| Vec3::new(arr[(i, 0)], arr[(i, 1)], arr[(i, 2)]))
        .collect())
}

fn flat3<'py>(py: Python<'py>, rows: &[Vec<Vec3>], n: usize) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<f64> = rows
        .iter()
        .flat_map(|r| r.iter().flat_map(|v| [v.x, v.y, v.z]))
        .collect();
    Ok(PyArray1::from_vec(py, flat)
        .reshape([rows.len(), n, 3])?
        .into_any())
}

fn flat1<'py, T: numpy::Element + Copy>(
    py: Python<'py>,
    rows: &[Vec<T>],
    n: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<T> = rows.iter().flat_map(|r| r.iter().copied()).collect();
    Ok(PyArray1::from_vec(py, flat)
        .reshape([rows.len(), n])?
        .into_any())
}

pub(crate) fn parse_config(config_json: &str) -> PyResult<ClusterConfig> {
    serde_json::from_str(config_json).map_err(|e| {
        PyValueError::new_err(format!(
            "cluster scenario: {e}: allowed: the keys and values of formflight.scenario.ClusterScenario"
        ))
    })
}

/// The first rule across keys that a cluster scenario (its JSON, the scenario's keys)
/// breaks, as (field, value, allowed), or None.
#[pyfunction]
fn cluster_check(config_json: &str) -> PyResult<Option<(String, String, String)>> {
    match parse_config(config_json)?.validate() {
        Ok(_) => Ok(None),
        Err(FfError::InvalidInput {
            field,
            value,
            allowed,
        }) => Ok(Some((field, value, allowed))),
        Err(e) => Err(to_py_err(e)),
    }
}

/// Initial ECI states (N, 6) and names of a cluster scenario for run seed `seed`.
#[pyfunction]
fn cluster_initial_states<'py>(
    py: Python<'py>,
    config_json: &str,
    seed: u64,
) -> PyResult<(Bound<'py, numpy::PyArray2<f64>>, Vec<String>)> {
    let sim = parse_config(config_json)?.build(seed).map_err(to_py_err)?;
    Ok((states_to_py(py, &sim.initial_states_eci), sim.names))
}

/// Run a cluster scenario (its JSON, the scenario's keys) for run seed `seed`; returns a
/// dict of numpy arrays and scalars (SI units).
#[pyfunction]
fn cluster_run<'py>(py: Python<'py>, config_json: &str, seed: u64) -> PyResult<Bound<'py, PyDict>> {
    let sim = parse_config(config_json)?.build(seed).map_err(to_py_err)?;
    let res = py.detach(|| sim.run()).map_err(to_py_err)?;
    let n = sim.initial_states_eci.len();
    let d = PyDict::new(py);
    d.set_item("names", sim.names.clone())?;
    d.set_item("lead", sim.lead)?;
    d.set_item("failed", sim.failure.as_ref().map(|f| f.satellite))?;
    d.set_item("t_s", res.t_s.to_pyarray(py))?;
    let flat: Vec<f64> = res
        .states
        .iter()
        .flat_map(|r| r.iter().flat_map(|s| s.iter().copied()))
        .collect();
    d.set_item(
        "states",
        PyArray1::from_vec(py, flat).reshape([res.t_s.len(), n, 6])?,
    )?;
    d.set_item("dv_eci_m_s", flat3(py, &res.dv_eci, n)?)?;
    d.set_item("dv_cum_m_s", flat1(py, &res.dv_cum_m_s, n)?)?;
    d.set_item("step_eci_m", flat3(py, &res.step_eci, n)?)?;
    d.set_item("peak_eci_m", flat3(py, &res.peak_eci, n)?)?;
    d.set_item("working_spacing_m", flat1(py, &res.working_spacing_m, n)?)?;
    let ign: Vec<Vec<i64>> = res
        .ignored_count
        .iter()
        .map(|r| r.iter().map(|&v| v as i64).collect())
        .collect();
    d.set_item("ignored_count", flat1(py, &ign, n)?)?;
    let phase: Vec<Vec<i64>> = res
        .phase
        .iter()
        .map(|r| r.iter().map(|&v| v as i64).collect())
        .collect();
    d.set_item("phase", flat1(py, &phase, n)?)?;
    d.set_item("planned_dv_m_s", res.planned_dv_m_s.to_pyarray(py))?;
    d.set_item("replans", res.replans.clone())?;
    d.set_item("safety_vetoes", res.safety_vetoes.clone())?;
    let arrived: Vec<f64> = res
        .arrived_t_s
        .iter()
        .map(|a| a.unwrap_or(f64::NAN))
        .collect();
    d.set_item("arrived_t_s", arrived.to_pyarray(py))?;
    d.set_item("min_distance_m", res.min_distance_m)?;
    d.set_item("min_distance_t_s", res.min_distance_t_s)?;
    d.set_item("min_distance_pair", res.min_distance_pair)?;
    d.set_item("error", res.error.map(|e| e.to_string()))?;
    Ok(d)
}

/// Field constants: dict with lambda, c, a_m6, ridge_length_m, reach (in spacings).
#[pyfunction]
#[pyo3(signature = (spacing_m, keep_out_m, ridge_length_m=None))]
fn cluster_field_constants<'py>(
    py: Python<'py>,
    spacing_m: f64,
    keep_out_m: f64,
    ridge_length_m: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let k = constants(spacing_m, keep_out_m, ridge_length_m)?;
    let d = PyDict::new(py);
    d.set_item("lambda", k.lambda)?;
    d.set_item("c", k.c)?;
    d.set_item("a_m6", k.physical_a_k().0)?;
    d.set_item("ridge_length_m", k.ridge_length_m)?;
    d.set_item("reach", k.reach())?;
    Ok(d)
}

/// Net field value (M,) and gradient (M, 3) [1/m] at points (M, 3) [m] from sources
/// (S, 3) [m], with the field scaled to `working_spacing_m` (default: the spacing).
#[pyfunction]
#[pyo3(signature = (points, sources, spacing_m, keep_out_m, ridge_length_m=None, working_spacing_m=None))]
#[allow(clippy::type_complexity)]
fn cluster_field<'py>(
    py: Python<'py>,
    points: PyReadonlyArray2<f64>,
    sources: PyReadonlyArray2<f64>,
    spacing_m: f64,
    keep_out_m: f64,
    ridge_length_m: Option<f64>,
    working_spacing_m: Option<f64>,
) -> PyResult<(Bound<'py, PyArray1<f64>>, Bound<'py, PyAny>)> {
    let k = constants(spacing_m, keep_out_m, ridge_length_m)?;
    let s = working_spacing_m.unwrap_or(spacing_m);
    formflight_core::error::require_positive("working_spacing_m", s).map_err(to_py_err)?;
    let pts = vec3s("points", &points)?;
    let src: Vec<Vec3> = vec3s("sources", &sources)?.iter().map(|p| p / s).collect();
    let f = NetField {
        constants: &k,
        sources: &src,
        scales: None,
        weights: None,
        planar: false,
    };
    let vals: Vec<f64> = pts.iter().map(|p| f.value(&(p / s))).collect();
    let grads: Vec<Vec<Vec3>> = vec![pts.iter().map(|p| f.gradient(&(p / s)) / s).collect()];
    let g = flat3(py, &grads, pts.len())?.call_method1("reshape", ((pts.len(), 3),))?;
    Ok((vals.to_pyarray(py), g))
}

/// The peak reached by climbing the field from `start` [m] (sources (S, 3) [m]).
#[pyfunction]
#[pyo3(signature = (start, sources, spacing_m, keep_out_m, ridge_length_m=None, working_spacing_m=None, planar=false))]
#[allow(clippy::too_many_arguments)]
fn cluster_field_peak<'py>(
    py: Python<'py>,
    start: PyReadonlyArray1<f64>,
    sources: PyReadonlyArray2<f64>,
    spacing_m: f64,
    keep_out_m: f64,
    ridge_length_m: Option<f64>,
    working_spacing_m: Option<f64>,
    planar: bool,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let k = constants(spacing_m, keep_out_m, ridge_length_m)?;
    let s = working_spacing_m.unwrap_or(spacing_m);
    formflight_core::error::require_positive("working_spacing_m", s).map_err(to_py_err)?;
    let st = start
        .as_slice()
        .map_err(|_| PyValueError::new_err("start: array must be contiguous"))?;
    if st.len() != 3 {
        return Err(PyValueError::new_err(format!(
            "start: shape ({},) is not allowed; expected (3,) [m]",
            st.len()
        )));
    }
    let src: Vec<Vec3> = vec3s("sources", &sources)?.iter().map(|p| p / s).collect();
    let f = NetField {
        constants: &k,
        sources: &src,
        scales: None,
        weights: None,
        planar,
    };
    let p = f.ascend(&(Vec3::new(st[0], st[1], st[2]) / s)) * s;
    Ok(PyArray1::from_slice(py, p.as_slice()))
}

/// ECI state (6,) of the circular orbit through `position_m` (3,) with velocity along
/// normal x r (`cluster::circular_state`).
#[pyfunction]
fn cluster_circular_state<'py>(
    py: Python<'py>,
    position_m: [f64; 3],
    normal: [f64; 3],
    mu: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let s =
        formflight_core::cluster::circular_state(&Vec3::from(position_m), &Vec3::from(normal), mu)
            .map_err(to_py_err)?;
    Ok(PyArray1::from_slice(py, s.as_slice()))
}

/// Random initial states around a lead (lead first), see `cluster::random_starts`.
#[pyfunction]
#[pyo3(signature = (lead, count, radius_m, min_separation_m, planar, mu, seed))]
#[allow(clippy::too_many_arguments)]
fn cluster_random_starts<'py>(
    py: Python<'py>,
    lead: PyReadonlyArray1<f64>,
    count: usize,
    radius_m: f64,
    min_separation_m: f64,
    planar: bool,
    mu: f64,
    seed: u64,
) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
    let l = crate::convert::state6("lead", &lead)?;
    let s: Vec<State6> = random_starts(&l, count, radius_m, min_separation_m, planar, mu, seed)
        .map_err(to_py_err)?;
    Ok(states_to_py(py, &s))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(cluster_run, m)?)?;
    m.add_function(wrap_pyfunction!(cluster_check, m)?)?;
    m.add_function(wrap_pyfunction!(cluster_circular_state, m)?)?;
    m.add_function(wrap_pyfunction!(cluster_initial_states, m)?)?;
    m.add_function(wrap_pyfunction!(cluster_field_constants, m)?)?;
    m.add_function(wrap_pyfunction!(cluster_field, m)?)?;
    m.add_function(wrap_pyfunction!(cluster_field_peak, m)?)?;
    m.add_function(wrap_pyfunction!(cluster_random_starts, m)?)?;
    Ok(())
}
