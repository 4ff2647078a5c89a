//! Elements, anomalies and Hill-frame transforms.

use crate::convert::{state6, state_to_py, states6, states_to_py, to_py_err};
use formflight_core::astro::kepler::{self, KeplerElements};
use formflight_core::frames;
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, ToPyArray};
use pyo3::prelude::*;

/// Keplerian elements (a_m, e, inc, raan, argp, nu) [m, -, rad...] -> ECI state (6,).
#[pyfunction]
#[pyo3(signature = (a_m, e, inc, raan, argp, nu, mu, min_radius_m))]
#[allow(clippy::too_many_arguments)]
fn elements_to_state<'py>(
    py: Python<'py>,
    a_m: f64,
    e: f64,
    inc: f64,
    raan: f64,
    argp: f64,
    nu: f64,
    mu: f64,
    min_radius_m: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let el = KeplerElements {
        a_m,
        e,
        inc,
        raan,
        argp,
        nu,
    };
    el.validate(min_radius_m).map_err(to_py_err)?;
    Ok(state_to_py(py, &el.to_cartesian(mu)))
}

/// ECI state (6,) -> (a_m, e, inc, raan, argp, nu).
#[pyfunction]
fn state_to_elements(
    state: PyReadonlyArray1<f64>,
    mu: f64,
) -> PyResult<(f64, f64, f64, f64, f64, f64)> {
    let s = state6("state", &state)?;
    let el = KeplerElements::from_cartesian(&s, mu).map_err(to_py_err)?;
    Ok((el.a_m, el.e, el.inc, el.raan, el.argp, el.nu))
}

/// True anomaly of each state (N, 6) from eqs. 15-16 [rad].
#[pyfunction]
fn true_anomaly_of_states<'py>(
    py: Python<'py>,
    states: PyReadonlyArray2<f64>,
    mu: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let xs = states6("states", &states)?;
    let nu: Vec<f64> = xs
        .iter()
        .map(|x| kepler::true_anomaly_of_state(x, mu))
        .collect::<Result<_, _>>()
        .map_err(to_py_err)?;
    Ok(nu.to_pyarray(py))
}

/// True anomaly from mean anomaly (Kepler's equation) [rad].
#[pyfunction]
fn true_from_mean(m: f64, e: f64) -> PyResult<f64> {
    kepler::true_from_mean(m, e).map_err(to_py_err)
}

/// Mean anomaly from true anomaly [rad].
#[pyfunction]
fn mean_from_true(nu: f64, e: f64) -> f64 {
    kepler::mean_from_true(nu, e)
}

/// Rotation hill_from_eci (3, 3) of a chief state (6,).
#[pyfunction]
fn hill_from_eci<'py>(
    py: Python<'py>,
    chief: PyReadonlyArray1<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let c = state6("chief", &chief)?;
    frames::validate_chief("chief", &c).map_err(to_py_err)?;
    let m = frames::hill_from_eci(&c);
    let rows: Vec<Vec<f64>> = (0..3)
        .map(|i| (0..3).map(|j| m[(i, j)]).collect())
        .collect();
    Ok(PyArray2::from_vec2(py, &rows).expect("3x3"))
}

/// Deputy states (N, 6) relative to chief states (N, 6), in the chief's Hill frame.
#[pyfunction]
fn rel_states_hill<'py>(
    py: Python<'py>,
    chief: PyReadonlyArray2<f64>,
    deputy: PyReadonlyArray2<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let c = states6("chief", &chief)?;
    validate_chiefs(&c)?;
    let d = states6("deputy", &deputy)?;
    if c.len() != d.len() {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "deputy: {} rows is not allowed; expected as many rows as chief ({})",
            d.len(),
            c.len()
        )));
    }
    let out: Vec<_> = c
        .iter()
        .zip(&d)
        .map(|(c, d)| frames::rel_state_hill(c, d))
        .collect();
    Ok(states_to_py(py, &out))
}

/// Deputy ECI states (N, 6) from chief states (N, 6) and Hill relative states (N, 6).
#[pyfunction]
fn eci_states_from_rel_hill<'py>(
    py: Python<'py>,
    chief: PyReadonlyArray2<f64>,
    rel: PyReadonlyArray2<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let c = states6("chief", &chief)?;
    validate_chiefs(&c)?;
    let r = states6("rel", &rel)?;
    if c.len() != r.len() {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "rel: {} rows is not allowed; expected as many rows as chief ({})",
            r.len(),
            c.len()
        )));
    }
    let out: Vec<_> = c
        .iter()
        .zip(&r)
        .map(|(c, r)| frames::eci_state_from_rel_hill(c, r))
        .collect();
    Ok(states_to_py(py, &out))
}

fn validate_chiefs(chiefs: &[formflight_core::State6]) -> PyResult<()> {
    for (k, c) in chiefs.iter().enumerate() {
        let field = if chiefs.len() == 1 {
            "chief".to_string()
        } else {
            format!("chief[{k}]")
        };
        frames::validate_chief(&field, c).map_err(to_py_err)?;
    }
    Ok(())
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    use formflight_core::astro::constants as k;
    // The constants the Python layer needs, from their one home in the core.
    m.add("EGM2008_GM_M3_S2", k::EGM2008_GM_M3_S2)?;
    m.add("EGM2008_RADIUS_M", k::EGM2008_RADIUS_M)?;
    m.add("EGM2008_ZONAL", k::egm2008_zonal())?;
    m.add("STANDARD_GRAVITY_M_S2", k::STANDARD_GRAVITY_M_S2)?;
    m.add_function(wrap_pyfunction!(elements_to_state, m)?)?;
    m.add_function(wrap_pyfunction!(state_to_elements, m)?)?;
    m.add_function(wrap_pyfunction!(true_anomaly_of_states, m)?)?;
    m.add_function(wrap_pyfunction!(true_from_mean, m)?)?;
    m.add_function(wrap_pyfunction!(mean_from_true, m)?)?;
    m.add_function(wrap_pyfunction!(hill_from_eci, m)?)?;
    m.add_function(wrap_pyfunction!(rel_states_hill, m)?)?;
    m.add_function(wrap_pyfunction!(eci_states_from_rel_hill, m)?)?;
    Ok(())
}
