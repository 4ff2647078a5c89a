//! Relative-motion models: STMs, references, rate estimation and targeting, on batches.
//!
//! Every function takes numpy arrays (copied on entry) and loops in Rust; a bad entry
//! raises ValueError naming the argument and its row.

use crate::convert::{states6, states_to_py, to_py_err};
use formflight_core::relative::clohessy_wiltshire as cw;
use formflight_core::relative::reconfiguration::{self, Thrust};
use formflight_core::relative::references::{self, Formation};
use formflight_core::relative::{orbital_rate, two_impulse, yamanaka_ankersen as ya, Mat6, Mat63};
use formflight_core::{FfError, FfResult, State6, Vec3};
use numpy::{
    PyArray1, PyArray2, PyArray3, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, ToPyArray,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

fn at_row(e: FfError, k: usize) -> FfError {
    e.rename_field(|field| format!("{field} (row {k})"))
}

fn vec1(name: &str, a: &PyReadonlyArray1<f64>) -> PyResult<Vec<f64>> {
    a.as_slice()
        .map(|s| s.to_vec())
        .map_err(|_| PyValueError::new_err(format!("{name}: array must be contiguous")))
}

fn mats_to_py<'py, const R: usize, const C: usize>(
    py: Python<'py>,
    ms: &[nalgebra::SMatrix<f64, R, C>],
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let mut flat = Vec::with_capacity(ms.len() * R * C);
    for m in ms {
        for i in 0..R {
            for j in 0..C {
                flat.push(m[(i, j)]);
            }
        }
    }
    PyArray1::from_vec(py, flat).reshape([ms.len(), R, C])
}

fn mat_to_py<'py, const R: usize, const C: usize>(
    py: Python<'py>,
    m: &nalgebra::SMatrix<f64, R, C>,
) -> Bound<'py, PyArray2<f64>> {
    let rows: Vec<Vec<f64>> = (0..R)
        .map(|i| (0..C).map(|j| m[(i, j)]).collect())
        .collect();
    PyArray2::from_vec2(py, &rows).expect("fixed-size rows")
}

fn vec3s_to_py<'py>(py: Python<'py>, vs: &[Vec3]) -> Bound<'py, PyArray2<f64>> {
    if vs.is_empty() {
        return PyArray2::zeros(py, [0, 3], false);
    }
    let rows: Vec<Vec<f64>> = vs.iter().map(|v| vec![v.x, v.y, v.z]).collect();
    PyArray2::from_vec2(py, &rows).expect("rows of 3")
}

fn formation(name: &str) -> PyResult<Formation> {
    Formation::from_name(name).map_err(to_py_err)
}

fn same_len(name: &str, got: usize, want_name: &str, want: usize) -> PyResult<()> {
    if got != want {
        return Err(PyValueError::new_err(format!(
            "{name}: {got} rows is not allowed; expected as many rows as {want_name} ({want})"
        )));
    }
    Ok(())
}

/// HCW system matrix A (6, 6) for mean motion n [rad/s].
#[pyfunction]
fn relative_hcw_system_matrix(py: Python<'_>, n: f64) -> PyResult<Bound<'_, PyArray2<f64>>> {
    formflight_core::error::require_positive("n", n).map_err(to_py_err)?;
    Ok(mat_to_py(py, &cw::hcw_system_matrix(n)))
}

/// HCW input matrix B (6, 3).
#[pyfunction]
fn relative_hcw_input_matrix(py: Python<'_>) -> Bound<'_, PyArray2<f64>> {
    mat_to_py(py, &cw::hcw_input_matrix())
}

/// HCW STMs (N, 6, 6) at times t (N,) [s].
#[pyfunction]
fn relative_hcw_stm<'py>(
    py: Python<'py>,
    n: f64,
    t: PyReadonlyArray1<f64>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    formflight_core::error::require_positive("n", n).map_err(to_py_err)?;
    let ts = vec1("t", &t)?;
    let ms: Vec<Mat6> = ts.iter().map(|&t| cw::hcw_stm(n, t)).collect();
    mats_to_py(py, &ms)
}

/// Finite-burn input matrices G(D) (N, 6, 3) for burn durations (N,) [s].
#[pyfunction]
fn relative_hcw_burn_input_matrix<'py>(
    py: Python<'py>,
    n: f64,
    duration: PyReadonlyArray1<f64>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    formflight_core::error::require_positive("n", n).map_err(to_py_err)?;
    let ds = vec1("duration", &duration)?;
    let ms: Vec<Mat63> = ds
        .iter()
        .map(|&d| cw::hcw_burn_input_matrix(n, d))
        .collect();
    mats_to_py(py, &ms)
}

/// Yamanaka-Ankersen STMs (N, 6, 6) over dt (N,) [s].
#[pyfunction]
fn relative_ya_stm<'py>(
    py: Python<'py>,
    e: f64,
    nu0: f64,
    a_m: f64,
    mu: f64,
    dt: PyReadonlyArray1<f64>,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let ts = vec1("dt", &dt)?;
    let ms: Vec<Mat6> = ts
        .iter()
        .enumerate()
        .map(|(k, &t)| ya::ya_stm(e, nu0, a_m, mu, t).map_err(|e| at_row(e, k)))
        .collect::<FfResult<_>>()
        .map_err(to_py_err)?;
    mats_to_py(py, &ms)
}

/// Linearized eccentric-chief system matrices A (N, 6, 6) at true anomalies nu (N,).
#[pyfunction]
fn relative_lerm_system_matrix<'py>(
    py: Python<'py>,
    e: f64,
    nu: PyReadonlyArray1<f64>,
    a_m: f64,
    mu: f64,
) -> PyResult<Bound<'py, PyArray3<f64>>> {
    let nus = vec1("nu", &nu)?;
    let ms: Vec<Mat6> = nus
        .iter()
        .map(|&v| ya::lerm_system_matrix(e, v, a_m, mu))
        .collect::<FfResult<_>>()
        .map_err(to_py_err)?;
    mats_to_py(py, &ms)
}

/// Keplerian true anomaly (N,) after dt (N,) [s] from nu0, continuous past 2 pi.
#[pyfunction]
fn relative_true_anomaly_after<'py>(
    py: Python<'py>,
    e: f64,
    nu0: f64,
    n: f64,
    dt: PyReadonlyArray1<f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    ya::validate_eccentricity(e).map_err(to_py_err)?;
    let ts = vec1("dt", &dt)?;
    let out: Vec<f64> = ts
        .iter()
        .map(|&t| ya::true_anomaly_after(e, nu0, n, t))
        .collect::<FfResult<_>>()
        .map_err(to_py_err)?;
    Ok(out.to_pyarray(py))
}

/// Circular references (N, 6) at times t (N,) [s].
#[pyfunction]
fn relative_circular_reference<'py>(
    py: Python<'py>,
    formation_name: &str,
    d_m: f64,
    alpha_rad: f64,
    n: f64,
    t: PyReadonlyArray1<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let f = formation(formation_name)?;
    let ts = vec1("t", &t)?;
    let out: Vec<State6> = ts
        .iter()
        .map(|&t| references::circular_reference_checked(f, d_m, alpha_rad, n, t))
        .collect::<FfResult<_>>()
        .map_err(to_py_err)?;
    Ok(states_to_py(py, &out))
}

/// Elliptical (Lawden) references (N, 6) at true anomalies nu (N,) with rates nu_dot (N,).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn relative_elliptical_reference<'py>(
    py: Python<'py>,
    formation_name: &str,
    d_m: f64,
    alpha_rad: f64,
    e: f64,
    nu: PyReadonlyArray1<f64>,
    nu_dot: PyReadonlyArray1<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let f = formation(formation_name)?;
    let nus = vec1("nu", &nu)?;
    let rates = vec1("nu_dot", &nu_dot)?;
    same_len("nu_dot", rates.len(), "nu", nus.len())?;
    let out: Vec<State6> = nus
        .iter()
        .zip(&rates)
        .enumerate()
        .map(|(k, (&v, &w))| {
            references::elliptical_reference_checked(f, d_m, alpha_rad, e, v, w)
                .map_err(|e| at_row(e, k))
        })
        .collect::<FfResult<_>>()
        .map_err(to_py_err)?;
    Ok(states_to_py(py, &out))
}

/// Elliptical references (N, 6) from chief ECI states (N, 6) and rates nu_dot (N,).
#[pyfunction]
fn relative_elliptical_reference_from_chief<'py>(
    py: Python<'py>,
    formation_name: &str,
    d_m: f64,
    chief: PyReadonlyArray2<f64>,
    mu: f64,
    nu_dot: PyReadonlyArray1<f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let f = formation(formation_name)?;
    let cs = states6("chief", &chief)?;
    let rates = vec1("nu_dot", &nu_dot)?;
    same_len("nu_dot", rates.len(), "chief", cs.len())?;
    let out: Vec<State6> = cs
        .iter()
        .zip(&rates)
        .enumerate()
        .map(|(k, (c, &w))| {
            references::elliptical_reference_from_chief(f, d_m, c, mu, w).map_err(|e| at_row(e, k))
        })
        .collect::<FfResult<_>>()
        .map_err(to_py_err)?;
    Ok(states_to_py(py, &out))
}

/// FIONA's backward-differenced true-anomaly rate (N,) [rad/s] over samples t, nu (N,).
#[pyfunction]
fn relative_backward_difference_rates<'py>(
    py: Python<'py>,
    t: PyReadonlyArray1<f64>,
    nu: PyReadonlyArray1<f64>,
    interval_s: f64,
    rate0: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let ts = vec1("t", &t)?;
    let nus = vec1("nu", &nu)?;
    let out =
        orbital_rate::backward_difference_rates(&ts, &nus, interval_s, rate0).map_err(to_py_err)?;
    Ok(out.to_pyarray(py))
}

/// True anomalies nu (N,) [rad] and their rates nu_dot (N,) [rad/s].
type AnomalyRates<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// Eq. 17 on the osculating elements of ECI states (N, 6): (nu (N,), nu_dot (N,)).
#[pyfunction]
fn relative_eq17_rates_of_states<'py>(
    py: Python<'py>,
    states: PyReadonlyArray2<f64>,
    mu: f64,
) -> PyResult<AnomalyRates<'py>> {
    let xs = states6("states", &states)?;
    let pairs: Vec<(f64, f64)> = xs
        .iter()
        .enumerate()
        .map(|(k, x)| orbital_rate::eq17_rate_of_state(x, mu).map_err(|e| at_row(e, k)))
        .collect::<FfResult<_>>()
        .map_err(to_py_err)?;
    let nu: Vec<f64> = pairs.iter().map(|p| p.0).collect();
    let rate: Vec<f64> = pairs.iter().map(|p| p.1).collect();
    Ok((nu.to_pyarray(py), rate.to_pyarray(py)))
}

type Impulses<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>);

fn two_impulse_batch<'py>(
    py: Python<'py>,
    rel0: &PyReadonlyArray2<f64>,
    target: &PyReadonlyArray2<f64>,
    tf: &PyReadonlyArray1<f64>,
    solve: impl Fn(&State6, &State6, f64) -> FfResult<(Vec3, Vec3)>,
) -> PyResult<Impulses<'py>> {
    let x0 = states6("rel0", rel0)?;
    let xt = states6("rel_target", target)?;
    let tfs = vec1("tf_s", tf)?;
    same_len("rel_target", xt.len(), "rel0", x0.len())?;
    same_len("tf_s", tfs.len(), "rel0", x0.len())?;
    let mut dv1 = Vec::with_capacity(x0.len());
    let mut dv2 = Vec::with_capacity(x0.len());
    for k in 0..x0.len() {
        let (a, b) = solve(&x0[k], &xt[k], tfs[k]).map_err(|e| to_py_err(at_row(e, k)))?;
        dv1.push(a);
        dv2.push(b);
    }
    Ok((vec3s_to_py(py, &dv1), vec3s_to_py(py, &dv2)))
}

/// HCW two-impulse targeting on rows of rel0, rel_target (N, 6) and tf_s (N,).
#[pyfunction]
fn relative_hcw_two_impulse<'py>(
    py: Python<'py>,
    rel0: PyReadonlyArray2<f64>,
    rel_target: PyReadonlyArray2<f64>,
    n: f64,
    tf_s: PyReadonlyArray1<f64>,
) -> PyResult<Impulses<'py>> {
    two_impulse_batch(py, &rel0, &rel_target, &tf_s, |a, b, tf| {
        two_impulse::hcw_two_impulse(a, b, n, tf)
    })
}

/// Yamanaka-Ankersen two-impulse targeting on rows (N, 6), (N, 6), (N,).
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn relative_ya_two_impulse<'py>(
    py: Python<'py>,
    rel0: PyReadonlyArray2<f64>,
    rel_target: PyReadonlyArray2<f64>,
    e: f64,
    nu0: f64,
    a_m: f64,
    mu: f64,
    tf_s: PyReadonlyArray1<f64>,
) -> PyResult<Impulses<'py>> {
    two_impulse_batch(py, &rel0, &rel_target, &tf_s, |a, b, tf| {
        two_impulse::ya_two_impulse(a, b, e, nu0, a_m, mu, tf)
    })
}

fn thrust_pair(starts: (f64, f64), durations: (f64, f64)) -> [Thrust; 2] {
    [
        Thrust {
            start_s: starts.0,
            duration_s: durations.0,
        },
        Thrust {
            start_s: starts.1,
            duration_s: durations.1,
        },
    ]
}

/// Eq. 28 solve on rows of x0, x_target (N, 6): (u1 (N, 3), u2 (N, 3)).
#[pyfunction]
fn relative_solve_two_thrusts<'py>(
    py: Python<'py>,
    x0: PyReadonlyArray2<f64>,
    x_target: PyReadonlyArray2<f64>,
    n: f64,
    t_end_s: f64,
    starts_s: (f64, f64),
    durations_s: (f64, f64),
) -> PyResult<Impulses<'py>> {
    let a = states6("x0", &x0)?;
    let b = states6("x_target", &x_target)?;
    same_len("x_target", b.len(), "x0", a.len())?;
    let th = thrust_pair(starts_s, durations_s);
    let mut u1 = Vec::with_capacity(a.len());
    let mut u2 = Vec::with_capacity(a.len());
    for k in 0..a.len() {
        let (p, q) = reconfiguration::solve_two_thrusts(&a[k], &b[k], n, t_end_s, th)
            .map_err(|e| to_py_err(at_row(e, k)))?;
        u1.push(p);
        u2.push(q);
    }
    Ok((vec3s_to_py(py, &u1), vec3s_to_py(py, &u2)))
}

/// HCW states (N, 6) at times t (N,) from x0 (6,) with two thrusts u1, u2 (3,) applied.
#[pyfunction]
#[allow(clippy::too_many_arguments)]
fn relative_hcw_state_with_thrusts<'py>(
    py: Python<'py>,
    x0: PyReadonlyArray1<f64>,
    n: f64,
    t: PyReadonlyArray1<f64>,
    starts_s: (f64, f64),
    durations_s: (f64, f64),
    u1: [f64; 3],
    u2: [f64; 3],
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let x = crate::convert::state6("x0", &x0)?;
    let ts = vec1("t", &t)?;
    let th = thrust_pair(starts_s, durations_s);
    let u = [Vec3::from(u1), Vec3::from(u2)];
    let out: Vec<State6> = ts
        .iter()
        .map(|&t| reconfiguration::hcw_state_with_thrusts(&x, n, t, &th, &u))
        .collect::<FfResult<_>>()
        .map_err(to_py_err)?;
    Ok(states_to_py(py, &out))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(relative_hcw_system_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(relative_hcw_input_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(relative_hcw_stm, m)?)?;
    m.add_function(wrap_pyfunction!(relative_hcw_burn_input_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(relative_ya_stm, m)?)?;
    m.add_function(wrap_pyfunction!(relative_lerm_system_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(relative_true_anomaly_after, m)?)?;
    m.add_function(wrap_pyfunction!(relative_circular_reference, m)?)?;
    m.add_function(wrap_pyfunction!(relative_elliptical_reference, m)?)?;
    m.add_function(wrap_pyfunction!(
        relative_elliptical_reference_from_chief,
        m
    )?)?;
    m.add_function(wrap_pyfunction!(relative_backward_difference_rates, m)?)?;
    m.add_function(wrap_pyfunction!(relative_eq17_rates_of_states, m)?)?;
    m.add_function(wrap_pyfunction!(relative_hcw_two_impulse, m)?)?;
    m.add_function(wrap_pyfunction!(relative_ya_two_impulse, m)?)?;
    m.add_function(wrap_pyfunction!(relative_solve_two_thrusts, m)?)?;
    m.add_function(wrap_pyfunction!(relative_hcw_state_with_thrusts, m)?)?;
    Ok(())
}
