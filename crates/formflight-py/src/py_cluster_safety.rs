//! Safety under navigation uncertainty: the Monte Carlo of the collision-risk check.

use crate::convert::to_py_err;
use formflight_core::cluster::collision_monte_carlo::CollisionMonteCarlo;
use formflight_core::cluster::natural_formation::RelativeRates;
use formflight_core::dynamics::Gravity;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Monte Carlo of navigation errors for the N-sigma collision check
/// (`cluster::collision_monte_carlo`) about a circular equatorial lead of radius
/// `radius_m` under the onboard zonal degree `gravity_degree`; returns the counts
/// unsafe_total, unsafe_passed, safe_total, safe_flagged.
#[pyfunction]
#[pyo3(signature = (keep_out_m, n_sigma, sensing_sigma_m, fit_samples, sample_step_s, horizon_s, check_step_s, geometries, draws, seed, radius_m=6678e3, gravity_degree=2))]
#[allow(clippy::too_many_arguments)]
fn cluster_collision_monte_carlo<'py>(
    py: Python<'py>,
    keep_out_m: f64,
    n_sigma: f64,
    sensing_sigma_m: f64,
    fit_samples: usize,
    sample_step_s: f64,
    horizon_s: f64,
    check_step_s: f64,
    geometries: usize,
    draws: usize,
    seed: u64,
    radius_m: f64,
    gravity_degree: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let g = Gravity::egm2008(gravity_degree).map_err(to_py_err)?;
    let rates = RelativeRates::j2(&g, radius_m, 0.0).map_err(to_py_err)?;
    let mc = CollisionMonteCarlo {
        rates,
        keep_out_m,
        n_sigma,
        sensing_sigma_m,
        fit_samples,
        sample_step_s,
        horizon_s,
        check_step_s,
        geometries,
        draws,
    };
    let c = py.detach(|| mc.run(seed)).map_err(to_py_err)?;
    let d = PyDict::new(py);
    d.set_item("unsafe_total", c.unsafe_total)?;
    d.set_item("unsafe_passed", c.unsafe_passed)?;
    d.set_item("safe_total", c.safe_total)?;
    d.set_item("safe_flagged", c.safe_flagged)?;
    Ok(d)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(cluster_collision_monte_carlo, m)?)?;
    Ok(())
}
