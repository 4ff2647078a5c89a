//! Hill-Clohessy-Wiltshire (HCW) relative motion about a circular chief orbit.
//!
//! In the Hill frame (x radial, y along-track, z orbit normal) with chief mean motion n:
//!   x'' - 2 n y' - 3 n^2 x = 0
//!   y'' + 2 n x'          = 0      (the paper's eq. 7 prints a minus sign; the Coriolis
//!   z'' + n^2 z           = 0       term of a frame turning about +z makes it a plus)
//! The closed-form state transition matrix (paper eq. 29, whose transcription drops
//! several factors) is derived from the general solution and checked against the matrix
//! exponential of the system matrix in the tests below.

use super::{Mat6, Mat63};
use crate::error::{require_finite, require_non_negative, require_positive, FfError, FfResult};
use crate::State6;

/// System matrix A of x' = A x + B u (eqs. 6-8) [1/s, 1/s^2].
pub fn hcw_system_matrix(n: f64) -> Mat6 {
    let mut a = Mat6::zeros();
    a[(0, 3)] = 1.0;
    a[(1, 4)] = 1.0;
    a[(2, 5)] = 1.0;
    a[(3, 0)] = 3.0 * n * n;
    a[(3, 4)] = 2.0 * n;
    a[(4, 3)] = -2.0 * n;
    a[(5, 2)] = -n * n;
    a
}

/// Input matrix B = [0; I]: a Hill-frame acceleration [m/s^2] drives the velocity.
pub fn hcw_input_matrix() -> Mat63 {
    let mut b = Mat63::zeros();
    b[(3, 0)] = 1.0;
    b[(4, 1)] = 1.0;
    b[(5, 2)] = 1.0;
    b
}

/// State transition matrix Phi(t) = exp(A t) of the HCW equations (eq. 29).
/// `n` [rad/s], `t` [s] (any sign: negative t propagates backwards).
pub fn hcw_stm(n: f64, t: f64) -> Mat6 {
    let th = n * t;
    let (s, c) = th.sin_cos();
    let omc = one_minus_cos(th);
    let tms = theta_minus_sin(th);
    #[rustfmt::skip]
    let m = Mat6::new(
        1.0 + 3.0 * omc,       0.0, 0.0,     s / n,               2.0 * omc / n,               0.0,
        -6.0 * tms,            1.0, 0.0,     -2.0 * omc / n,      (4.0 * s - 3.0 * th) / n,    0.0,
        0.0,                   0.0, c,       0.0,                 0.0,                         s / n,
        3.0 * n * s,           0.0, 0.0,     c,                   2.0 * s,                     0.0,
        -6.0 * n * omc,        0.0, 0.0,     -2.0 * s,            1.0 - 4.0 * omc,             0.0,
        0.0,                   0.0, -n * s,  0.0,                 0.0,                         c,
    );
    m
}

/// G(T) = integral_0^T Phi(sigma) B d sigma: the state reached after a constant Hill-frame
/// acceleration u [m/s^2] held for `duration_s` from rest at the origin is G u.
/// Closed form of the integral of the velocity columns of [`hcw_stm`].
pub fn hcw_burn_input_matrix(n: f64, duration_s: f64) -> Mat63 {
    let t = duration_s;
    let th = n * t;
    let s = th.sin();
    let omc = one_minus_cos(th);
    let tms = theta_minus_sin(th);
    let n2 = n * n;
    #[rustfmt::skip]
    let g = Mat63::new(
        omc / n2,                2.0 * tms / n2,                          0.0,
        -2.0 * tms / n2,         4.0 * omc / n2 - 1.5 * t * t,            0.0,
        0.0,                     0.0,                                     omc / n2,
        s / n,                   2.0 * omc / n,                           0.0,
        -2.0 * omc / n,          4.0 * s / n - 3.0 * t,                   0.0,
        0.0,                     0.0,                                     s / n,
    );
    g
}

/// Response matrix at time `t_s` of a constant acceleration that starts at `burn_start_s`
/// and lasts `burn_duration_s` (0 = an impulse [m/s] at `burn_start_s`): the state at t_s
/// is `hcw_stm(n, t_s) x0 + R u` with u [m/s^2] (or [m/s] for an impulse).
/// A burn not yet started contributes nothing; one under way counts up to t_s.
pub fn hcw_forced_response(
    n: f64,
    t_s: f64,
    burn_start_s: f64,
    burn_duration_s: f64,
) -> FfResult<Mat63> {
    require_positive("n", n)?;
    require_finite("t_s", &[t_s])?;
    require_finite("burn_start_s", &[burn_start_s])?;
    require_non_negative("burn_duration_s", burn_duration_s)?;
    if t_s < burn_start_s {
        return Ok(Mat63::zeros());
    }
    if burn_duration_s == 0.0 {
        return Ok(hcw_stm(n, t_s - burn_start_s) * hcw_input_matrix());
    }
    let end = (burn_start_s + burn_duration_s).min(t_s);
    Ok(hcw_stm(n, t_s - end) * hcw_burn_input_matrix(n, end - burn_start_s))
}

/// 1 - cos(x) without cancellation for small x.
#[inline]
pub(crate) fn one_minus_cos(x: f64) -> f64 {
    let h = (0.5 * x).sin();
    2.0 * h * h
}

/// x - sin(x) without cancellation for small x (Taylor series below |x| = 0.5, where the
/// terms to x^17 leave a truncation far below one ulp).
#[inline]
pub(crate) fn theta_minus_sin(x: f64) -> f64 {
    if x.abs() >= 0.5 {
        return x - x.sin();
    }
    let x2 = x * x;
    let mut term = x * x2 / 6.0;
    let mut sum = term;
    let mut k = 3.0;
    while k < 17.0 {
        term *= -x2 / ((k + 1.0) * (k + 2.0));
        sum += term;
        k += 2.0;
    }
    sum
}

/// Relative state after time `t_s` [s] from `x0` under HCW with mean motion `n` [rad/s].
pub fn hcw_propagate(x0: &State6, n: f64, t_s: f64) -> FfResult<State6> {
    require_positive("n", n)?;
    require_finite("t_s", &[t_s])?;
    require_finite("x0", x0.as_slice())?;
    Ok(hcw_stm(n, t_s) * x0)
}

/// Mean motion of a circular orbit of radius `a_m` [rad/s].
pub fn mean_motion(mu: f64, a_m: f64) -> FfResult<f64> {
    require_positive("mu", mu)?;
    require_positive("a_m", a_m)?;
    let n = (mu / a_m.powi(3)).sqrt();
    if n.is_finite() && n > 0.0 {
        Ok(n)
    } else {
        Err(FfError::invalid("a_m", a_m, "gives no finite mean motion"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn rel_err(a: &Mat6, b: &Mat6) -> f64 {
        (a - b).abs().max() / b.abs().max()
    }

    #[test]
    fn stm_equals_matrix_exponential() {
        // Second method: nalgebra's Pade scaling-and-squaring exponential of A t.
        for &n in &[1.0, 1.1e-3] {
            let a = hcw_system_matrix(n);
            let mut worst: f64 = 0.0;
            for k in 0..=64 {
                let t = 4.0 * PI * k as f64 / 64.0 / n;
                let e = (a * t).exp();
                worst = worst.max(rel_err(&hcw_stm(n, t), &e));
            }
            assert!(
                worst < 1e-12,
                "n = {n}: worst relative difference {worst:e}"
            );
        }
    }

    #[test]
    fn stm_composes_and_inverts() {
        let n = 1.1e-3;
        for &(t1, t2) in &[(100.0, 2500.0), (3000.0, -700.0), (5700.0, 5700.0)] {
            let lhs = hcw_stm(n, t1 + t2);
            let rhs = hcw_stm(n, t2) * hcw_stm(n, t1);
            assert!(rel_err(&rhs, &lhs) < 1e-13, "{t1} {t2}");
        }
        let p = hcw_stm(n, 1234.0) * hcw_stm(n, -1234.0);
        assert!((p - Mat6::identity()).abs().max() < 1e-12);
    }

    #[test]
    fn burn_matrix_equals_quadrature_and_augmented_exponential() {
        // exp([[A, B], [0, 0]] T) holds G(T) in its upper-right block.
        let n = 1.1e-3;
        for &t in &[1.0, 60.0, 900.0, 5000.0] {
            let mut m = nalgebra::SMatrix::<f64, 9, 9>::zeros();
            m.fixed_view_mut::<6, 6>(0, 0)
                .copy_from(&hcw_system_matrix(n));
            m.fixed_view_mut::<6, 3>(0, 6)
                .copy_from(&hcw_input_matrix());
            let e = (m * t).exp();
            let g_ref: Mat63 = e.fixed_view::<6, 3>(0, 6).into();
            let g = hcw_burn_input_matrix(n, t);
            let err = (g - g_ref).abs().max() / g_ref.abs().max();
            assert!(err < 1e-12, "T = {t}: {err:e}");
        }
    }

    #[test]
    fn forced_response_splits_a_burn() {
        // A burn seen part-way equals the full burn propagated when it ends: linearity check.
        let n = 1.1e-3;
        let full = hcw_forced_response(n, 800.0, 100.0, 300.0).unwrap();
        let direct = hcw_stm(n, 400.0) * hcw_burn_input_matrix(n, 300.0);
        assert!((full - direct).abs().max() < 1e-9);
        let before = hcw_forced_response(n, 50.0, 100.0, 300.0).unwrap();
        assert_eq!(before, Mat63::zeros());
        let part = hcw_forced_response(n, 250.0, 100.0, 300.0).unwrap();
        assert!((part - hcw_burn_input_matrix(n, 150.0)).abs().max() < 1e-9);
        assert!(hcw_forced_response(n, 1.0, 0.0, -1.0).is_err());
        assert!(hcw_forced_response(0.0, 1.0, 0.0, 1.0).is_err());
    }

    #[test]
    fn small_angle_helpers_match_series_and_direct_forms() {
        // Where the direct forms are still accurate (|x| >= 0.1) they must agree.
        for &x in &[0.499999f64, -0.3, 0.1] {
            let direct = x - x.sin();
            assert!(
                (theta_minus_sin(x) - direct).abs() / direct.abs() < 1e-13,
                "x = {x}"
            );
        }
        // For small x, the first three Taylor terms.
        for &x in &[1e-3f64, -1e-5, 1e-8] {
            let want = x * x * x / 6.0 - x.powi(5) / 120.0 + x.powi(7) / 5040.0;
            assert!(
                (theta_minus_sin(x) - want).abs() <= 1e-15 * want.abs(),
                "x = {x}"
            );
            let want_c = 0.5 * x * x - x.powi(4) / 24.0 + x.powi(6) / 720.0;
            assert!(
                (one_minus_cos(x) - want_c).abs() <= 1e-15 * want_c,
                "x = {x}"
            );
        }
    }

    #[test]
    fn stm_solves_the_ode() {
        // d Phi / dt = A Phi, by a fourth-order central difference.
        let n = 1.0;
        let a = hcw_system_matrix(n);
        let h = 1e-3;
        for &t in &[0.3, 2.0, 9.0] {
            let d = (hcw_stm(n, t - 2.0 * h) - 8.0 * hcw_stm(n, t - h) + 8.0 * hcw_stm(n, t + h)
                - hcw_stm(n, t + 2.0 * h))
                / (12.0 * h);
            let r = (d - a * hcw_stm(n, t)).abs().max();
            assert!(r < 1e-9, "t = {t}: residual {r:e}");
        }
    }
}
