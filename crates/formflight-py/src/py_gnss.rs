//! Receiver-level GNSS: constellation positions and relative navigation from carrier phase.

use crate::convert::{states6, to_py_err};
use formflight_core::dynamics::Gravity;
use formflight_core::gnss::constellation::NominalConstellation;
use formflight_core::gnss::receiver::ReceiverSettings;
use formflight_core::gnss::relative_filter::RelativeFilterSettings;
use formflight_core::gnss::relative_study::{run_relative_gnss, RelativeGnssInputs};
use formflight_core::gnss::visibility::VisibilitySettings;
use formflight_core::Vec3;
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, ToPyArray};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::collections::HashMap;

fn receiver_settings(over: &HashMap<String, f64>) -> PyResult<ReceiverSettings> {
    let mut s = ReceiverSettings::default();
    let mut mask_deg = s.visibility.mask_rad.to_degrees();
    let mut grazing = s.visibility.grazing_height_m;
    for (k, &v) in over {
        match k.as_str() {
            "mask_angle_deg" => mask_deg = v,
            "grazing_height_m" => grazing = v,
            "code_sigma_zenith_m" => s.code_sigma_zenith_m = v,
            "phase_sigma_zenith_m" => s.phase_sigma_zenith_m = v,
            "code_multipath_sigma_m" => s.code_multipath_sigma_m = v,
            "phase_multipath_sigma_m" => s.phase_multipath_sigma_m = v,
            "multipath_tau_s" => s.multipath_tau_s = v,
            "iono_vertical_delay_m" => s.iono_vertical_delay_m = v,
            "iono_shell_above_receiver_m" => s.iono_shell_above_receiver_m = v,
            "clock_white_freq_m2_s" => s.clock_white_freq_m2_s = v,
            "clock_rw_freq_m2_s3" => s.clock_rw_freq_m2_s3 = v,
            "slip_probability" => s.slip_probability = v,
            "reacquisition_s" => s.reacquisition_s = v,
            "sis_range_sigma_m" => s.sis_range_sigma_m = v,
            "sis_tau_s" => s.sis_tau_s = v,
            other => {
                return Err(PyValueError::new_err(format!(
                    "gnss.{other}: not a receiver setting"
                )))
            }
        }
    }
    s.visibility = VisibilitySettings::new(mask_deg, grazing).map_err(to_py_err)?;
    s.validate().map_err(to_py_err)?;
    Ok(s)
}

fn filter_settings(over: &HashMap<String, f64>) -> PyResult<RelativeFilterSettings> {
    let mut s = RelativeFilterSettings::default();
    for (k, &v) in over {
        match k.as_str() {
            "accel_psd_m2_s3" => s.accel_psd_m2_s3 = v,
            "init_pos_sigma_m" => s.init_pos_sigma_m = v,
            "init_vel_sigma_m_s" => s.init_vel_sigma_m_s = v,
            "fix_ambiguities" => s.fix_ambiguities = v != 0.0,
            "fix_sigma_cycles" => s.fix_sigma_cycles = v,
            "fix_max_fraction" => s.fix_max_fraction = v,
            other => {
                return Err(PyValueError::new_err(format!(
                    "gnss.filter.{other}: not a relative-filter setting"
                )))
            }
        }
    }
    s.validate().map_err(to_py_err)?;
    Ok(s)
}

fn unit_vectors(
    name: &str,
    a: &Option<PyReadonlyArray2<f64>>,
    n: usize,
) -> PyResult<Option<Vec<Vec3>>> {
    let Some(a) = a else { return Ok(None) };
    let arr = a.as_array();
    if arr.shape() != [n, 3] {
        return Err(PyValueError::new_err(format!(
            "{name}: shape {:?} is not allowed; expected ({n}, 3) unit vectors",
            arr.shape()
        )));
    }
    let mut out = Vec::with_capacity(n);
    for row in arr.rows() {
        let v = Vec3::new(row[0], row[1], row[2]);
        let norm = v.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(PyValueError::new_err(format!(
                "{name}: a row of norm {norm} is not allowed; expected nonzero finite vectors"
            )));
        }
        out.push(v / norm);
    }
    Ok(Some(out))
}

fn rows3<'py>(
    py: Python<'py>,
    v: impl Iterator<Item = Vec3>,
    n: usize,
) -> Bound<'py, PyArray2<f64>> {
    let mut flat = Vec::with_capacity(3 * n);
    for x in v {
        flat.extend_from_slice(x.as_slice());
    }
    PyArray1::from_vec(py, flat)
        .reshape([n, 3])
        .expect("3 values per row")
}

/// Fly the constellation, both receivers and the relative filter over given truth states.
#[pyfunction]
#[pyo3(signature = (t_s, chief, deputy, epoch_offset_s, seed, run, receiver, filter, chief_pos_sigma_m, chief_boresight=None, deputy_boresight=None))]
#[allow(clippy::too_many_arguments)]
fn gnss_relative_run<'py>(
    py: Python<'py>,
    t_s: PyReadonlyArray1<f64>,
    chief: PyReadonlyArray2<f64>,
    deputy: PyReadonlyArray2<f64>,
    epoch_offset_s: f64,
    seed: u64,
    run: u64,
    receiver: HashMap<String, f64>,
    filter: HashMap<String, f64>,
    chief_pos_sigma_m: f64,
    chief_boresight: Option<PyReadonlyArray2<f64>>,
    deputy_boresight: Option<PyReadonlyArray2<f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    let t: Vec<f64> = t_s.as_array().to_vec();
    let c = states6("chief", &chief)?;
    let d = states6("deputy", &deputy)?;
    let bc = unit_vectors("chief_boresight", &chief_boresight, t.len())?;
    let bd = unit_vectors("deputy_boresight", &deputy_boresight, t.len())?;
    let rx = receiver_settings(&receiver)?;
    let fl = filter_settings(&filter)?;
    let gravity = Gravity::egm2008(6).map_err(to_py_err)?;
    let out = py
        .detach(|| {
            run_relative_gnss(&RelativeGnssInputs {
                t_s: &t,
                epoch_offset_s,
                chief: &c,
                deputy: &d,
                chief_boresight: bc.as_deref(),
                deputy_boresight: bd.as_deref(),
                receiver: rx,
                filter: fl,
                onboard_gravity: gravity,
                chief_pos_sigma_m,
                seed,
                run,
            })
        })
        .map_err(to_py_err)?;
    let n = t.len();
    let e = &out.estimates;
    let dict = PyDict::new(py);
    dict.set_item(
        "rel_pos_est_gcrf_m",
        rows3(py, e.iter().map(|x| x.rel_pos_gcrf_m), n),
    )?;
    dict.set_item(
        "rel_vel_est_gcrf_m_s",
        rows3(py, e.iter().map(|x| x.rel_vel_gcrf_m_s), n),
    )?;
    dict.set_item(
        "rel_pos_true_gcrf_m",
        rows3(py, out.truth_rel_pos_gcrf_m.iter().copied(), n),
    )?;
    dict.set_item(
        "rel_vel_true_gcrf_m_s",
        rows3(py, out.truth_rel_vel_gcrf_m_s.iter().copied(), n),
    )?;
    let cov: Vec<f64> = e.iter().flat_map(|x| x.cov6).collect();
    dict.set_item("cov6", PyArray1::from_vec(py, cov).reshape([n, 6, 6])?)?;
    let ints = |f: &dyn Fn(usize) -> usize| (0..n).map(f).map(|v| v as i64).collect::<Vec<i64>>();
    dict.set_item("n_common", ints(&|k| e[k].n_common).to_pyarray(py))?;
    dict.set_item(
        "n_ambiguities",
        ints(&|k| e[k].n_ambiguities).to_pyarray(py),
    )?;
    dict.set_item("n_fixed", ints(&|k| e[k].n_fixed).to_pyarray(py))?;
    dict.set_item(
        "chief_tracked",
        ints(&|k| out.chief_tracked[k]).to_pyarray(py),
    )?;
    dict.set_item(
        "deputy_tracked",
        ints(&|k| out.deputy_tracked[k]).to_pyarray(py),
    )?;
    Ok(dict)
}

/// GCRF positions (24, 3) [m] of the SPS PS nominal constellation `t_s` seconds after its
/// epoch 1993-07-01T00:00Z.
#[pyfunction]
fn gnss_nominal_constellation_gcrf(py: Python<'_>, t_s: f64) -> Bound<'_, PyArray2<f64>> {
    let c = NominalConstellation::sps_24();
    let mut p = Vec::new();
    c.positions_gcrf(t_s, &mut p);
    rows3(py, p.into_iter(), c.len())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(gnss_relative_run, m)?)?;
    m.add_function(wrap_pyfunction!(gnss_nominal_constellation_gcrf, m)?)?;
    Ok(())
}
