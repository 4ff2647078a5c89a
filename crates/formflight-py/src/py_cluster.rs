//! Cluster navigation: run a cluster simulation (GIL released), evaluate the field.

use crate::convert::{states6, states_to_py, to_py_err};
use formflight_core::cluster::{
    random_starts, run_cluster, ClusterConfig, ContinuationAnchor, FailureConfig, FieldConstants,
    NetField, TargetVelocity,
};
use formflight_core::dynamics::Gravity;
use formflight_core::{State6, Vec3};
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
    Ok(PyArray1::from_vec_bound(py, flat)
        .reshape([rows.len(), n, 3])?
        .into_any())
}

fn flat1<'py, T: numpy::Element + Copy>(
    py: Python<'py>,
    rows: &[Vec<T>],
    n: usize,
) -> PyResult<Bound<'py, PyAny>> {
    let flat: Vec<T> = rows.iter().flat_map(|r| r.iter().copied()).collect();
    Ok(PyArray1::from_vec_bound(py, flat)
        .reshape([rows.len(), n])?
        .into_any())
}

/// Run a cluster simulation; returns a dict of numpy arrays and scalars (SI units).
#[pyfunction]
#[pyo3(signature = (initial_states, lead, planar, spacing_m, keep_out_m, ridge_length_m, continuation_ratio,
    continuation_anchor, max_step_m, transfer_time_s, max_approach_speed_m_s, guidance_period_s, duration_s, truth_step_s, target_velocity, mu, radius_m,
    zonal, gps_pos_sigma_m, gps_vel_sigma_m_s, rel_pos_sigma_m, sensing_range_m, seed, failure, guard_bound_m))]
#[allow(clippy::too_many_arguments)]
fn cluster_run<'py>(
    py: Python<'py>,
    initial_states: PyReadonlyArray2<f64>,
    lead: usize,
    planar: bool,
    spacing_m: f64,
    keep_out_m: f64,
    ridge_length_m: Option<f64>,
    continuation_ratio: f64,
    continuation_anchor: &str,
    max_step_m: f64,
    transfer_time_s: f64,
    max_approach_speed_m_s: Option<f64>,
    guidance_period_s: f64,
    duration_s: f64,
    truth_step_s: f64,
    target_velocity: &str,
    mu: f64,
    radius_m: f64,
    zonal: Vec<f64>,
    gps_pos_sigma_m: f64,
    gps_vel_sigma_m_s: f64,
    rel_pos_sigma_m: f64,
    sensing_range_m: Option<f64>,
    seed: u64,
    failure: Option<(usize, f64, [f64; 3])>,
    guard_bound_m: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let target_velocity = match target_velocity {
        "comoving" => TargetVelocity::Comoving,
        "circular" => TargetVelocity::Circular,
        "natural" => TargetVelocity::Natural,
        other => {
            return Err(PyValueError::new_err(format!(
                "target_velocity = {other:?}: must be \"comoving\", \"circular\" or \"natural\""
            )))
        }
    };
    let continuation_anchor = match continuation_anchor {
        "lead" => ContinuationAnchor::Lead,
        "farthest" => ContinuationAnchor::Farthest,
        other => {
            return Err(PyValueError::new_err(format!(
                "continuation_anchor = {other:?}: must be \"lead\" or \"farthest\""
            )))
        }
    };
    let cfg = ClusterConfig {
        initial_states_eci: states6("initial_states", &initial_states)?,
        lead,
        planar,
        spacing_m,
        keep_out_m,
        ridge_length_m,
        continuation_ratio,
        continuation_anchor,
        max_step_m,
        transfer_time_s,
        max_approach_speed_m_s,
        guidance_period_s,
        duration_s,
        truth_step_s,
        target_velocity,
        gravity: Gravity::new(mu, radius_m, zonal).map_err(to_py_err)?,
        gps_pos_sigma_m,
        gps_vel_sigma_m_s,
        rel_pos_sigma_m,
        sensing_range_m,
        seed,
        failure: failure.map(|(satellite, t_s, dv)| FailureConfig {
            satellite,
            t_s,
            dv_hill_m_s: Vec3::from(dv),
        }),
        guard_bound_m,
    };
    let res = py.allow_threads(|| run_cluster(&cfg)).map_err(to_py_err)?;
    let n = cfg.initial_states_eci.len();
    let d = PyDict::new_bound(py);
    d.set_item("t_s", res.t_s.to_pyarray_bound(py))?;
    let flat: Vec<f64> = res
        .states
        .iter()
        .flat_map(|r| r.iter().flat_map(|s| s.iter().copied()))
        .collect();
    d.set_item(
        "states",
        PyArray1::from_vec_bound(py, flat).reshape([res.t_s.len(), n, 6])?,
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
    let d = PyDict::new_bound(py);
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
    Ok((vals.to_pyarray_bound(py), g))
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
    Ok(PyArray1::from_slice_bound(py, p.as_slice()))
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
    m.add_function(wrap_pyfunction!(cluster_field_constants, m)?)?;
    m.add_function(wrap_pyfunction!(cluster_field, m)?)?;
    m.add_function(wrap_pyfunction!(cluster_field_peak, m)?)?;
    m.add_function(wrap_pyfunction!(cluster_random_starts, m)?)?;
    Ok(())
}
