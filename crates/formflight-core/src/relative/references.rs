//! Reference trajectories for formation keeping: circular ones from the HCW solution
//! (paper eqs. 9-11) and elliptical ones from Lawden's / Tschauner-Hempel's periodic
//! solution (eqs. 12-14), each with position AND velocity in the Hill frame.
//!
//! Circular (phase phi = n t + alpha):
//!   x = c1/2 sin(phi),  y = c1 cos(phi) + c3,  z = c2 sin(phi)
//! ATO: c1 = c2 = 0, c3 = d (a constant along-track offset d);
//! PCO: c1 = c2 = d, c3 = 0 (y^2 + z^2 = d^2, a circle of radius d projected on y-z).
//!
//! Elliptical (rho = 1 + e cos(nu)): the bounded solutions of the Tschauner-Hempel
//! equations are
//!   x = -(D1 sin(nu) + D2 cos(nu))
//!   y = (1 + 1/rho) (D2 sin(nu) - D1 cos(nu)) + D0/rho
//!   z = (A cos(nu) + B sin(nu)) / rho
//! The paper's eqs. 12-14 are the case D1 = B = 0 with d1 = D2, d2 = D0, d3 = A (eq. 13
//! as converted prints 1/(1 + cos(nu)) where 1/(1 + e cos(nu)) belongs). With the paper's
//! PCO choice d1 = d3 = d the in-plane ellipse at e = 0 is twice as large as the circular
//! PCO and turns the other way relative to z, so it is not the PCO of radius d; the
//! constants that tend to the circular PCO of radius d are d1 = -d/2, d3 = d, which give
//! the circular trajectory with the phase offset alpha = pi/2 that the paper names.
//! [`elliptical_reference_phased`] gives any phase alpha the same way.
//! Velocities are d(position)/d(nu) times the true-anomaly rate nu_dot supplied by the
//! caller (FIONA's backward-differenced estimate, or eq. 17).

use crate::astro::kepler::{true_anomaly_of_state, KeplerElements};
use crate::error::{require_finite, require_positive, FfResult};
use crate::relative::yamanaka_ankersen::validate_eccentricity;
use crate::State6;
use std::f64::consts::FRAC_PI_2;

/// Formation geometry of a reference trajectory.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Formation {
    /// Along-track orbit: the deputy holds station d ahead (d > 0) or behind (d < 0).
    Ato,
    /// Projected circular orbit: the deputy circles the chief, radius d in the y-z plane.
    Pco,
}

impl Formation {
    /// Parse "ato" or "pco" (any case).
    pub fn from_name(name: &str) -> FfResult<Self> {
        match name.to_ascii_lowercase().as_str() {
            "ato" => Ok(Formation::Ato),
            "pco" => Ok(Formation::Pco),
            _ => Err(crate::FfError::invalid(
                "formation",
                format!("{name:?}"),
                "must be \"ato\" or \"pco\"",
            )),
        }
    }
}

/// Circular reference (eqs. 9-11) with velocity for any constants c1, c2, c3 [m].
pub fn circular_reference_constants(
    c1: f64,
    c2: f64,
    c3: f64,
    alpha_rad: f64,
    n: f64,
    t_s: f64,
) -> State6 {
    let (s, c) = (n * t_s + alpha_rad).sin_cos();
    State6::new(
        0.5 * c1 * s,
        c1 * c + c3,
        c2 * s,
        0.5 * c1 * n * c,
        -c1 * n * s,
        c2 * n * c,
    )
}

/// Eqs. 9-11 with velocity; ATO: c1 = c2 = 0, c3 = d; PCO: c1 = c2 = d, c3 = 0.
/// `d_m` [m], `alpha_rad` phase [rad], `n` chief mean motion [rad/s], `t_s` since the
/// reference epoch [s]. Returns the Hill-frame relative state [m, m/s].
pub fn circular_reference(
    formation: Formation,
    d_m: f64,
    alpha_rad: f64,
    n: f64,
    t_s: f64,
) -> State6 {
    match formation {
        Formation::Ato => circular_reference_constants(0.0, 0.0, d_m, alpha_rad, n, t_s),
        Formation::Pco => circular_reference_constants(d_m, d_m, 0.0, alpha_rad, n, t_s),
    }
}

/// [`circular_reference`] with its inputs checked.
pub fn circular_reference_checked(
    formation: Formation,
    d_m: f64,
    alpha_rad: f64,
    n: f64,
    t_s: f64,
) -> FfResult<State6> {
    require_finite("d_m", &[d_m])?;
    require_finite("alpha_rad", &[alpha_rad])?;
    require_positive("n", n)?;
    require_finite("t_s", &[t_s])?;
    Ok(circular_reference(formation, d_m, alpha_rad, n, t_s))
}

/// Constants (D0, D1, D2, A, B) [m] of the bounded Tschauner-Hempel solution above.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LawdenConstants {
    pub d0: f64,
    pub d1: f64,
    pub d2: f64,
    pub a: f64,
    pub b: f64,
}

impl LawdenConstants {
    /// Constants that tend to `circular_reference(formation, d, alpha, n, nu / n)` as e -> 0.
    pub fn for_formation(formation: Formation, d_m: f64, alpha_rad: f64) -> Self {
        match formation {
            Formation::Ato => LawdenConstants {
                d0: d_m,
                d1: 0.0,
                d2: 0.0,
                a: 0.0,
                b: 0.0,
            },
            Formation::Pco => {
                let (sa, ca) = alpha_rad.sin_cos();
                LawdenConstants {
                    d0: 0.0,
                    d1: -0.5 * d_m * ca,
                    d2: -0.5 * d_m * sa,
                    a: d_m * sa,
                    b: d_m * ca,
                }
            }
        }
    }

    /// Hill-frame state at true anomaly `nu` [rad] with rate `nu_dot` [rad/s].
    pub fn state(&self, e: f64, nu: f64, nu_dot: f64) -> State6 {
        let (sn, cn) = nu.sin_cos();
        let rho = 1.0 + e * cn;
        let inv = 1.0 / rho;
        let drho_inv = e * sn * inv * inv; // d(1/rho)/dnu
        let LawdenConstants { d0, d1, d2, a, b } = *self;
        let x = -(d1 * sn + d2 * cn);
        let in_phase = d2 * sn - d1 * cn;
        let y = (1.0 + inv) * in_phase + d0 * inv;
        let zc = a * cn + b * sn;
        let z = zc * inv;
        let dx = -(d1 * cn - d2 * sn);
        let dy = drho_inv * in_phase + (1.0 + inv) * (d2 * cn + d1 * sn) + d0 * drho_inv;
        let dz = (b * cn - a * sn) * inv + zc * drho_inv;
        State6::new(x, y, z, dx * nu_dot, dy * nu_dot, dz * nu_dot)
    }
}

/// Lawden-based elliptical reference (eqs. 12-14, corrected), position and velocity in the
/// Hill frame, for chief eccentricity `e`, true anomaly `nu` [rad] and its rate `nu_dot`
/// [rad/s]. ATO: d2 = d (x = z = 0, y = d / (1 + e cos nu)); PCO: d1 = -d/2, d3 = d.
/// As e -> 0 this is the circular reference with phase alpha = pi/2 and n t = nu.
pub fn elliptical_reference(
    formation: Formation,
    d_m: f64,
    e: f64,
    nu: f64,
    nu_dot: f64,
) -> State6 {
    LawdenConstants::for_formation(formation, d_m, FRAC_PI_2).state(e, nu, nu_dot)
}

/// Elliptical reference that tends to the circular one of phase `alpha_rad` as e -> 0.
pub fn elliptical_reference_phased(
    formation: Formation,
    d_m: f64,
    alpha_rad: f64,
    e: f64,
    nu: f64,
    nu_dot: f64,
) -> State6 {
    LawdenConstants::for_formation(formation, d_m, alpha_rad).state(e, nu, nu_dot)
}

/// [`elliptical_reference_phased`] with its inputs checked.
pub fn elliptical_reference_checked(
    formation: Formation,
    d_m: f64,
    alpha_rad: f64,
    e: f64,
    nu: f64,
    nu_dot: f64,
) -> FfResult<State6> {
    require_finite("d_m", &[d_m])?;
    require_finite("alpha_rad", &[alpha_rad])?;
    validate_eccentricity(e)?;
    require_finite("nu", &[nu])?;
    require_finite("nu_dot", &[nu_dot])?;
    Ok(elliptical_reference_phased(
        formation, d_m, alpha_rad, e, nu, nu_dot,
    ))
}

/// Elliptical reference driven by the chief's ECI state: e is the osculating
/// eccentricity and nu the true anomaly of eqs. 15-16; `nu_dot` [rad/s] comes from the
/// caller (e.g. a [`super::orbital_rate::TrueAnomalyRateEstimator`]).
pub fn elliptical_reference_from_chief(
    formation: Formation,
    d_m: f64,
    chief: &State6,
    mu: f64,
    nu_dot: f64,
) -> FfResult<State6> {
    let el = KeplerElements::from_cartesian(chief, mu)?;
    let nu = true_anomaly_of_state(chief, mu)?;
    elliptical_reference_checked(formation, d_m, FRAC_PI_2, el.e, nu, nu_dot)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::relative::clohessy_wiltshire::hcw_system_matrix;
    use crate::relative::yamanaka_ankersen::{lerm_system_matrix, true_anomaly_after};
    use std::f64::consts::PI;

    fn d4<F: Fn(f64) -> State6>(f: F, t: f64, h: f64) -> State6 {
        (f(t - 2.0 * h) - 8.0 * f(t - h) + 8.0 * f(t + h) - f(t + 2.0 * h)) / (12.0 * h)
    }

    #[test]
    fn circular_references_satisfy_hcw_and_their_geometry() {
        // Scaled units: n = 1, d = 1.
        for form in [Formation::Ato, Formation::Pco] {
            for &t in &[0.0, 1.0, 2.5, 5.0] {
                let f = |t: f64| circular_reference(form, 1.0, 0.4, 1.0, t);
                let r = (d4(f, t, 1e-3) - hcw_system_matrix(1.0) * f(t)).abs().max();
                assert!(r < 1e-9, "{form:?} t = {t}: residual {r:e}");
            }
        }
        for k in 0..50 {
            let t = k as f64 * 130.0;
            let ato = circular_reference(Formation::Ato, 750.0, 0.3, 1.1e-3, t);
            assert_eq!(ato, State6::new(0.0, 750.0, 0.0, 0.0, 0.0, 0.0));
            let pco = circular_reference(Formation::Pco, 100.0, 0.3, 1.1e-3, t);
            assert!(((pco[1].powi(2) + pco[2].powi(2)).sqrt() - 100.0).abs() < 1e-12);
        }
    }

    #[test]
    fn elliptical_references_satisfy_the_linearized_eccentric_dynamics() {
        // Scaled units mu = a = 1: x_dot = A(t) x with nu(t) from Kepler, nu_dot exact.
        let e: f64 = 0.3;
        let n = 1.0;
        let k2 = 1.0 / (1.0 - e * e).powf(1.5);
        for form in [Formation::Ato, Formation::Pco] {
            let f = |t: f64| {
                let nu = true_anomaly_after(e, 0.2, n, t).unwrap();
                let rho = 1.0 + e * nu.cos();
                elliptical_reference_phased(form, 1.0, 0.7, e, nu, k2 * rho * rho)
            };
            for &t in &[0.1, 1.7, 4.0] {
                let nu = true_anomaly_after(e, 0.2, n, t).unwrap();
                let a = lerm_system_matrix(e, nu, 1.0, 1.0).unwrap();
                let r = (d4(f, t, 1e-3) - a * f(t)).abs().max();
                assert!(r < 1e-9, "{form:?} t = {t}: residual {r:e}");
            }
        }
    }

    #[test]
    fn elliptical_tends_to_circular_with_a_quarter_period_offset() {
        let n = 1.1e-3;
        for form in [Formation::Ato, Formation::Pco] {
            let mut prev = f64::INFINITY;
            for &e in &[1e-2, 1e-3, 1e-4] {
                let mut worst: f64 = 0.0;
                for k in 0..36 {
                    let nu = k as f64 * PI / 18.0;
                    let circ = circular_reference(form, 100.0, PI / 2.0, n, nu / n);
                    let ell = elliptical_reference(form, 100.0, e, nu, n);
                    let mut d = circ - ell;
                    for i in 3..6 {
                        d[i] /= n; // velocities in metres per radian
                    }
                    worst = worst.max(d.abs().max());
                }
                // The difference is first order in e: about e * d * O(1).
                assert!(worst < 3.0 * 100.0 * e, "{form:?} e = {e}: {worst}");
                assert!(worst < prev / 5.0);
                prev = worst;
            }
            // At e = 0 it is exact.
            let circ = circular_reference(form, 100.0, PI / 2.0, n, 1.234 / n);
            let ell = elliptical_reference(form, 100.0, 0.0, 1.234, n);
            assert!((circ - ell).abs().max() < 1e-12);
        }
    }

    #[test]
    fn checked_versions_reject_bad_input() {
        assert!(circular_reference_checked(Formation::Pco, f64::NAN, 0.0, 1e-3, 0.0).is_err());
        assert!(circular_reference_checked(Formation::Pco, 1.0, 0.0, 0.0, 0.0).is_err());
        assert!(elliptical_reference_checked(Formation::Ato, 1.0, 0.0, 1.0, 0.0, 1e-3).is_err());
        assert!(Formation::from_name("PCO").unwrap() == Formation::Pco);
        assert!(Formation::from_name("leader").is_err());
    }
}
