//! Yamanaka-Ankersen state transition matrix for relative motion about an elliptic chief
//! orbit (Yamanaka & Ankersen, 2002, J. Guid. Control Dyn. 25(1), 60-66).
//!
//! Linearized about a Keplerian chief with eccentricity e, the relative motion in the
//! Hill frame (x radial, y along-track, z normal; rotating-frame velocity) obeys
//!   x'' = 2 nu' y' + nu'' y + nu'^2 x + 2 mu/r^3 x
//!   y'' = -2 nu' x' - nu'' x + nu'^2 y - mu/r^3 y                 (time derivatives)
//!   z'' = -mu/r^3 z
//! With rho = 1 + e cos(nu), the Tschauner-Hempel variables r~ = rho r and the true
//! anomaly as independent variable (d/dnu written with a prime below), these become
//!   x~'' = 3 x~/rho + 2 y~',   y~'' = -2 x~',   z~'' = -z~,
//! whose fundamental solution Yamanaka and Ankersen write in closed form with the
//! integral J = integral dnu/rho^2 = k^2 (t - t0), k^2 = sqrt(mu/p^3). Their frame has
//! x along-track, y = -normal, z = -radial; this module maps it to the Hill frame.
//! The transformation to physical variables is
//!   r~ = rho r,   r~' = -e sin(nu) r + r_dot / (k^2 rho).

use super::Mat6;
use crate::astro::kepler::{mean_from_true, true_from_mean};
use crate::error::{require_finite, require_positive, FfError, FfResult};
use nalgebra::Matrix4;

/// Check 0 <= e < 1 (the model needs an elliptic chief orbit).
pub fn validate_eccentricity(e: f64) -> FfResult<f64> {
    if e.is_finite() && (0.0..1.0).contains(&e) {
        Ok(e)
    } else {
        Err(FfError::invalid(
            "e",
            e,
            "must satisfy 0 <= e < 1 (elliptic chief orbit)",
        ))
    }
}

/// k^2 = sqrt(mu / p^3) [rad/s], so that nu_dot = k^2 rho^2.
pub fn k_squared(e: f64, a_m: f64, mu: f64) -> FfResult<f64> {
    validate_eccentricity(e)?;
    require_positive("a_m", a_m)?;
    require_positive("mu", mu)?;
    let p = a_m * (1.0 - e * e);
    Ok((mu / (p * p * p)).sqrt())
}

/// The YA in-plane fundamental matrix in their frame, state [x, z, x', z'] (x along-track,
/// z = -radial, transformed variables), at true anomaly `nu` with integral `j`.
fn fundamental_ya(e: f64, nu: f64, j: f64) -> Matrix4<f64> {
    let (sn, cn) = nu.sin_cos();
    let rho = 1.0 + e * cn;
    let s = rho * sn;
    let c = rho * cn;
    let sp = cn + e * (2.0 * nu).cos();
    let cp = -(sn + e * (2.0 * nu).sin());
    #[rustfmt::skip]
    let m = Matrix4::new(
        1.0, -c * (1.0 + 1.0 / rho), s * (1.0 + 1.0 / rho), 3.0 * rho * rho * j,
        0.0, s,                      c,                     2.0 - 3.0 * e * s * j,
        0.0, 2.0 * s,                2.0 * c - e,           3.0 * (1.0 - 2.0 * e * s * j),
        0.0, sp,                     cp,                    -3.0 * e * (sp * j + s / (rho * rho)),
    );
    m
}

/// Closed-form inverse of [`fundamental_ya`] at J = 0 (the initial point).
fn fundamental_ya_inverse_at_start(e: f64, nu0: f64) -> Matrix4<f64> {
    let (sn, cn) = nu0.sin_cos();
    let rho = 1.0 + e * cn;
    let s = rho * sn;
    let c = rho * cn;
    let e2 = e * e;
    #[rustfmt::skip]
    let m = Matrix4::new(
        1.0 - e2, 3.0 * e * s * (1.0 / rho + 1.0 / (rho * rho)),  -e * s * (1.0 + 1.0 / rho),  2.0 - e * c,
        0.0,      -3.0 * s * (1.0 / rho + e2 / (rho * rho)),      s * (1.0 + 1.0 / rho),       c - 2.0 * e,
        0.0,      -3.0 * (c / rho + e),                           c * (1.0 + 1.0 / rho) + e,   -s,
        0.0,      3.0 * rho + e2 - 1.0,                           -rho * rho,                  e * s,
    );
    m / (1.0 - e2)
}

/// Map Hill in-plane transformed [x~, y~, x~', y~'] to YA's [x, z, x', z'].
fn hill_to_ya() -> Matrix4<f64> {
    #[rustfmt::skip]
    let p = Matrix4::new(
        0.0, 1.0, 0.0, 0.0,
        -1.0, 0.0, 0.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
        0.0, 0.0, -1.0, 0.0,
    );
    p
}

/// STM in the transformed (Tschauner-Hempel) variables [x~, y~, z~, x~', y~', z~'] of the
/// Hill frame, from true anomaly `nu0` to `nu` with J = integral_nu0^nu dnu/rho^2.
pub fn ya_stm_transformed(e: f64, nu0: f64, nu: f64, j: f64) -> Mat6 {
    let p = hill_to_ya();
    let pt = p.transpose(); // P is orthogonal
    let inp = pt * fundamental_ya(e, nu, j) * fundamental_ya_inverse_at_start(e, nu0) * p;
    let idx = [0usize, 1, 3, 4];
    let mut m = Mat6::zeros();
    for (a, &ia) in idx.iter().enumerate() {
        for (b, &ib) in idx.iter().enumerate() {
            m[(ia, ib)] = inp[(a, b)];
        }
    }
    let (sd, cd) = (nu - nu0).sin_cos();
    m[(2, 2)] = cd;
    m[(2, 5)] = sd;
    m[(5, 2)] = -sd;
    m[(5, 5)] = cd;
    m
}

/// Matrix T(nu) with transformed = T physical (rotating-frame velocity [m/s]).
pub fn to_transformed(e: f64, nu: f64, k2: f64) -> Mat6 {
    let (sn, cn) = nu.sin_cos();
    let rho = 1.0 + e * cn;
    let mut t = Mat6::zeros();
    for i in 0..3 {
        t[(i, i)] = rho;
        t[(i + 3, i)] = -e * sn;
        t[(i + 3, i + 3)] = 1.0 / (k2 * rho);
    }
    t
}

/// Inverse of [`to_transformed`]: r = r~/rho, r_dot = k^2 (e sin(nu) r~ + rho r~').
pub fn from_transformed(e: f64, nu: f64, k2: f64) -> Mat6 {
    let (sn, cn) = nu.sin_cos();
    let rho = 1.0 + e * cn;
    let mut t = Mat6::zeros();
    for i in 0..3 {
        t[(i, i)] = 1.0 / rho;
        t[(i + 3, i)] = k2 * e * sn;
        t[(i + 3, i + 3)] = k2 * rho;
    }
    t
}

/// True anomaly after `dt_s` from `nu0` on a Keplerian orbit (Kepler's equation) [rad].
/// The result is continuous in dt (it keeps counting past 2 pi).
pub fn true_anomaly_after(e: f64, nu0: f64, n: f64, dt_s: f64) -> FfResult<f64> {
    let m0 = mean_from_true(nu0, e);
    let dm = n * dt_s;
    let m = m0 + dm;
    let nu = true_from_mean(m, e)?;
    // true_from_mean returns (-pi, pi]; add the whole turns of the mean anomaly back.
    let turns = ((m - nu) / std::f64::consts::TAU).round();
    Ok(nu + turns * std::f64::consts::TAU)
}

/// Yamanaka-Ankersen STM over `dt_s` [s] (any sign) for a chief with eccentricity `e`,
/// true anomaly `nu0` [rad] at the start, semi-major axis `a_m` [m], and `mu` [m^3/s^2].
/// Acts on Hill-frame relative states [m, m/s] with the rotating-frame velocity.
pub fn ya_stm(e: f64, nu0: f64, a_m: f64, mu: f64, dt_s: f64) -> FfResult<Mat6> {
    require_finite("nu0", &[nu0])?;
    require_finite("dt_s", &[dt_s])?;
    let k2 = k_squared(e, a_m, mu)?;
    let n = (mu / a_m.powi(3)).sqrt();
    let nu = true_anomaly_after(e, nu0, n, dt_s)?;
    Ok(ya_stm_between(e, nu0, nu, k2, dt_s))
}

/// YA STM between true anomalies `nu0` and `nu` reached after `dt_s` (J = k^2 dt).
pub fn ya_stm_between(e: f64, nu0: f64, nu: f64, k2: f64, dt_s: f64) -> Mat6 {
    from_transformed(e, nu, k2)
        * ya_stm_transformed(e, nu0, nu, k2 * dt_s)
        * to_transformed(e, nu0, k2)
}

/// Time-varying system matrix A(t) of the linearized equations above (Keplerian chief at
/// true anomaly `nu`), so that x_dot = A x; used to check the STM and the references.
pub fn lerm_system_matrix(e: f64, nu: f64, a_m: f64, mu: f64) -> FfResult<Mat6> {
    let k2 = k_squared(e, a_m, mu)?;
    let (sn, cn) = nu.sin_cos();
    let rho = 1.0 + e * cn;
    let p = a_m * (1.0 - e * e);
    let r = p / rho;
    let w = k2 * rho * rho; // nu_dot
    let wd = -2.0 * k2 * k2 * e * rho * rho * rho * sn; // nu_ddot
    let g = mu / (r * r * r);
    let mut a = Mat6::zeros();
    a[(0, 3)] = 1.0;
    a[(1, 4)] = 1.0;
    a[(2, 5)] = 1.0;
    a[(3, 0)] = w * w + 2.0 * g;
    a[(3, 1)] = wd;
    a[(3, 4)] = 2.0 * w;
    a[(4, 0)] = -wd;
    a[(4, 1)] = w * w - g;
    a[(4, 3)] = -2.0 * w;
    a[(5, 2)] = -g;
    Ok(a)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrators::rk4_step;
    use crate::relative::clohessy_wiltshire::hcw_stm;
    use crate::State6;

    const MU: f64 = 3.986004415e14;

    #[test]
    fn closed_form_inverse_is_the_inverse() {
        for &e in &[0.0, 0.1, 0.5, 0.9] {
            for &nu in &[0.0, 0.7, 2.5, 4.0, 6.0] {
                let p = fundamental_ya(e, nu, 0.0) * fundamental_ya_inverse_at_start(e, nu);
                let err = (p - Matrix4::identity()).abs().max();
                assert!(err < 1e-13, "e = {e}, nu = {nu}: {err:e}");
            }
        }
    }

    #[test]
    fn fundamental_matrix_solves_tschauner_hempel() {
        // Columns of the Hill-frame fundamental matrix obey x'' = 3x/rho + 2y', y'' = -2x'
        // (derivatives in nu by fourth-order central differences; dJ/dnu = 1/rho^2).
        let e: f64 = 0.3;
        let nu0 = 0.4;
        let h = 1e-3;
        let jf = |nu: f64| {
            // J by Simpson's rule on a fine grid (independent of the closed form).
            let n = 2000;
            let dh = (nu - nu0) / n as f64;
            let f = |v: f64| 1.0 / (1.0 + e * v.cos()).powi(2);
            let mut s = f(nu0) + f(nu);
            for k in 1..n {
                s += f(nu0 + k as f64 * dh) * if k % 2 == 1 { 4.0 } else { 2.0 };
            }
            s * dh / 3.0
        };
        let phi = |nu: f64| ya_stm_transformed(e, nu0, nu, jf(nu));
        for &nu in &[1.0, 2.7, 5.0] {
            let d1 = (phi(nu - 2.0 * h) - 8.0 * phi(nu - h) + 8.0 * phi(nu + h)
                - phi(nu + 2.0 * h))
                / (12.0 * h);
            let rho = 1.0 + e * nu.cos();
            let m = phi(nu);
            // First rows (positions) differentiate to the derivative rows.
            for c in 0..6 {
                for r in 0..3 {
                    assert!(
                        (d1[(r, c)] - m[(r + 3, c)]).abs() < 1e-8,
                        "nu {nu} r {r} c {c}"
                    );
                }
                // Second derivative rows: x~'' and y~'' from the derivative rows.
                let xpp = d1[(3, c)];
                let ypp = d1[(4, c)];
                let zpp = d1[(5, c)];
                assert!((xpp - (3.0 * m[(0, c)] / rho + 2.0 * m[(4, c)])).abs() < 1e-8);
                assert!((ypp + 2.0 * m[(3, c)]).abs() < 1e-8);
                assert!((zpp + m[(2, c)]).abs() < 1e-8);
            }
        }
    }

    #[test]
    fn reduces_to_hcw_for_a_circular_chief() {
        let a: f64 = 7.0e6;
        let n = (MU / a.powi(3)).sqrt();
        for &dt in &[10.0, 900.0, 3000.0, 6000.0, 12000.0] {
            let ya = ya_stm(0.0, 1.3, a, MU, dt).unwrap();
            let hcw = hcw_stm(n, dt);
            let err = (ya - hcw).abs().max() / hcw.abs().max();
            assert!(err < 1e-9, "dt = {dt}: {err:e}");
        }
    }

    #[test]
    fn matches_integrated_linearized_equations() {
        // RK4 integration of x_dot = A(t) x with nu(t) from Kepler's equation.
        let (e, a, nu0): (f64, f64, f64) = (0.2, 7.5e6, 0.9);
        let n = (MU / a.powi(3)).sqrt();
        let period = std::f64::consts::TAU / n;
        let x0 = State6::new(50.0, -120.0, 30.0, 0.02, -0.1, 0.05);
        let f = |t: f64, x: &State6| {
            let nu = true_anomaly_after(e, nu0, n, t).unwrap();
            lerm_system_matrix(e, nu, a, MU).unwrap() * x
        };
        let steps = 20000;
        let h = 1.3 * period / steps as f64;
        let mut x = x0;
        for k in 0..steps {
            x = rk4_step(&f, k as f64 * h, &x, h);
        }
        let y = ya_stm(e, nu0, a, MU, 1.3 * period).unwrap() * x0;
        let err = (x - y).fixed_rows::<3>(0).norm() / x0.fixed_rows::<3>(0).norm();
        assert!(err < 1e-9, "relative position difference {err:e}");
    }

    /// Position error of YA against two-body propagation of both spacecraft after one
    /// orbit, deputy started `d` metres away along a fixed direction with zero
    /// rotating-frame velocity; returns (error [m], separation [m]).
    fn nonlinear_miss(d: f64) -> (f64, f64) {
        use crate::astro::kepler::KeplerElements;
        use crate::dynamics::{ForceModel, Gravity};
        use crate::frames::{eci_state_from_rel_hill, rel_state_hill};
        use crate::propagation::{propagate_final, Integrator};
        let (a, e, nu0) = (7.5e6, 0.1, 0.4);
        let el = KeplerElements {
            a_m: a,
            e,
            inc: 0.9,
            raan: 0.3,
            argp: 0.5,
            nu: nu0,
        };
        let fm = ForceModel::new(Gravity::point_mass(), None);
        let chief0 = el.to_cartesian(fm.gravity.mu);
        let dir = nalgebra::Vector3::new(0.3, 0.9, 0.3).normalize() * d;
        let rel0 = State6::new(dir.x, dir.y, dir.z, 0.0, 0.0, 0.0);
        let dep0 = eci_state_from_rel_hill(&chief0, &rel0);
        let period = std::f64::consts::TAU * (a.powi(3) / fm.gravity.mu).sqrt();
        let integ = Integrator::Dop853 {
            rtol: 1e-13,
            atol: 1e-9,
            output_step_s: period,
        };
        let c = propagate_final(&chief0, period, integ, &fm).unwrap();
        let dd = propagate_final(&dep0, period, integ, &fm).unwrap();
        let truth = rel_state_hill(&c, &dd);
        let pred = ya_stm(e, nu0, a, fm.gravity.mu, period).unwrap() * rel0;
        (
            (truth - pred).fixed_rows::<3>(0).norm(),
            truth.fixed_rows::<3>(0).norm(),
        )
    }

    #[test]
    fn predicts_nonlinear_two_body_with_second_order_error() {
        let (m100, s100) = nonlinear_miss(100.0);
        let (m50, _) = nonlinear_miss(50.0);
        assert!(m100 / s100 < 1e-2, "{m100} m of {s100} m");
        let ratio = m100 / m50;
        assert!((ratio - 4.0).abs() < 0.05, "ratio {ratio}");
    }

    #[test]
    fn composes_and_rejects_bad_input() {
        let (e, a, nu0): (f64, f64, f64) = (0.15, 7.2e6, 2.0);
        let n = (MU / a.powi(3)).sqrt();
        let (t1, t2) = (1500.0, 4200.0);
        let nu1 = true_anomaly_after(e, nu0, n, t1).unwrap();
        let lhs = ya_stm(e, nu0, a, MU, t1 + t2).unwrap();
        let rhs = ya_stm(e, nu1, a, MU, t2).unwrap() * ya_stm(e, nu0, a, MU, t1).unwrap();
        assert!((lhs - rhs).abs().max() / lhs.abs().max() < 1e-11);
        assert!(ya_stm(1.0, 0.0, a, MU, 10.0).is_err());
        assert!(ya_stm(-0.1, 0.0, a, MU, 10.0).is_err());
        assert!(ya_stm(0.1, f64::NAN, a, MU, 10.0).is_err());
        assert!(ya_stm(0.1, 0.0, -a, MU, 10.0).is_err());
    }
}
