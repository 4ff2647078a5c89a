//! Keplerian elements <-> Cartesian state, anomalies, and the true anomaly of a state.
//!
//! Conventions for singular orbits (documented in docs/models/kepler_elements.md):
//! - circular (e < `CIRCULAR_E`): the argument of periapsis is 0 and the true anomaly is
//!   the argument of latitude measured from the ascending node;
//! - equatorial (i < `EQUATORIAL_I_RAD` or i > pi - it): the RAAN is 0 and the argument of
//!   periapsis is measured from the x axis (longitude of periapsis);
//! - circular and equatorial: the true anomaly is the true longitude.

use crate::error::{require_finite, FfError, FfResult};
use crate::{State6, Vec3};
use std::f64::consts::{PI, TAU};

/// Eccentricity below which an orbit is treated as circular [-].
pub const CIRCULAR_E: f64 = 1e-11;
/// Inclination below which an orbit is treated as equatorial [rad].
pub const EQUATORIAL_I_RAD: f64 = 1e-11;

/// Classical Keplerian elements of an elliptic orbit. Angles in rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeplerElements {
    /// Semi-major axis [m].
    pub a_m: f64,
    /// Eccentricity [-], 0 <= e < 1.
    pub e: f64,
    /// Inclination [rad], 0..pi.
    pub inc: f64,
    /// Right ascension of the ascending node [rad].
    pub raan: f64,
    /// Argument of periapsis [rad].
    pub argp: f64,
    /// True anomaly [rad].
    pub nu: f64,
}

/// Wrap an angle to [0, 2 pi).
pub fn wrap_two_pi(x: f64) -> f64 {
    let y = x.rem_euclid(TAU);
    if y >= TAU {
        0.0
    } else {
        y
    }
}

/// Wrap an angle difference to (-pi, pi].
pub fn wrap_pi(x: f64) -> f64 {
    let y = wrap_two_pi(x + PI) - PI;
    if y <= -PI {
        y + TAU
    } else {
        y
    }
}

impl KeplerElements {
    /// Check the elements describe an elliptic orbit whose periapsis clears `min_radius_m`.
    pub fn validate(&self, min_radius_m: f64) -> FfResult<()> {
        require_finite(
            "elements",
            &[self.a_m, self.e, self.inc, self.raan, self.argp, self.nu],
        )?;
        if !(self.e >= 0.0 && self.e < 1.0) {
            return Err(FfError::invalid(
                "e",
                self.e,
                "must satisfy 0 <= e < 1 (parabolic and hyperbolic orbits are not elliptic)",
            ));
        }
        if self.a_m <= 0.0 {
            return Err(FfError::invalid(
                "a_m",
                self.a_m,
                "must be > 0 for an elliptic orbit",
            ));
        }
        let rp = self.a_m * (1.0 - self.e);
        if rp < min_radius_m {
            return Err(FfError::invalid(
                "a_m",
                self.a_m,
                &format!(
                    "periapsis radius a(1-e) = {rp:.1} m is below the surface radius {min_radius_m:.1} m"
                ),
            ));
        }
        if !(0.0..=PI).contains(&self.inc) {
            return Err(FfError::invalid("inc", self.inc, "must lie in [0, pi] rad"));
        }
        Ok(())
    }

    /// Semi-latus rectum [m].
    pub fn p_m(&self) -> f64 {
        self.a_m * (1.0 - self.e * self.e)
    }

    /// Period [s].
    pub fn period_s(&self, mu: f64) -> f64 {
        TAU * (self.a_m.powi(3) / mu).sqrt()
    }

    /// ECI Cartesian state [m, m/s].
    pub fn to_cartesian(&self, mu: f64) -> State6 {
        let p = self.p_m();
        let (snu, cnu) = self.nu.sin_cos();
        let r = p / (1.0 + self.e * cnu);
        // Perifocal position and velocity.
        let r_pf = Vec3::new(r * cnu, r * snu, 0.0);
        let k = (mu / p).sqrt();
        let v_pf = Vec3::new(-k * snu, k * (self.e + cnu), 0.0);
        let rot = perifocal_to_eci(self.raan, self.inc, self.argp);
        let rr = rot * r_pf;
        let vv = rot * v_pf;
        State6::new(rr.x, rr.y, rr.z, vv.x, vv.y, vv.z)
    }

    /// Elements of an ECI state; errors for a non-elliptic or degenerate state.
    pub fn from_cartesian(state: &State6, mu: f64) -> FfResult<Self> {
        require_finite("state", state.as_slice())?;
        let r = Vec3::new(state[0], state[1], state[2]);
        let v = Vec3::new(state[3], state[4], state[5]);
        let rn = r.norm();
        if rn == 0.0 {
            return Err(FfError::invalid(
                "state",
                "|r| = 0",
                "position must be non-zero",
            ));
        }
        let h = r.cross(&v);
        let hn = h.norm();
        if hn <= 1e-12 * rn * v.norm().max(1e-300) {
            return Err(FfError::invalid(
                "state",
                "r parallel to v",
                "rectilinear orbits have no Keplerian elements",
            ));
        }
        let energy = 0.5 * v.norm_squared() - mu / rn;
        if energy >= 0.0 {
            return Err(FfError::invalid(
                "state",
                format!("specific energy {energy:.6e} J/kg"),
                "must be < 0 (parabolic and hyperbolic orbits are not elliptic)",
            ));
        }
        let a = -mu / (2.0 * energy);
        let e_vec = v.cross(&h) / mu - r / rn;
        let e = e_vec.norm();
        // atan2 keeps full precision near i = 0 and i = pi, where acos(h_z/|h|) loses it.
        let inc = h.x.hypot(h.y).atan2(h.z);
        let node = Vec3::new(-h.y, h.x, 0.0);
        let node_n = node.norm();
        let equatorial = node_n <= hn * EQUATORIAL_I_RAD.sin();
        let circular = e < CIRCULAR_E;
        let raan = if equatorial {
            0.0
        } else {
            wrap_two_pi(node.y.atan2(node.x))
        };
        // Reference direction in the orbit plane from which angles are measured.
        let n_hat = if equatorial {
            Vec3::new(1.0, 0.0, 0.0)
        } else {
            node / node_n
        };
        let h_hat = h / hn;
        let m_hat = h_hat.cross(&n_hat);
        let angle_from_ref = |w: &Vec3| wrap_two_pi(w.dot(&m_hat).atan2(w.dot(&n_hat)));
        let (argp, nu) = if circular {
            (0.0, angle_from_ref(&r))
        } else {
            let argp = angle_from_ref(&e_vec);
            let u = angle_from_ref(&r);
            (argp, wrap_two_pi(u - argp))
        };
        // A retrograde equatorial orbit measures angles about -z, so h_hat handles the sense.
        Ok(KeplerElements {
            a_m: a,
            e,
            inc,
            raan,
            argp,
            nu,
        })
    }
}

/// Rotation from the perifocal frame to ECI (3-1-3 with RAAN, inc, argp).
pub fn perifocal_to_eci(raan: f64, inc: f64, argp: f64) -> crate::Mat3 {
    let (so, co) = raan.sin_cos();
    let (si, ci) = inc.sin_cos();
    let (sw, cw) = argp.sin_cos();
    crate::Mat3::new(
        co * cw - so * sw * ci,
        -co * sw - so * cw * ci,
        so * si,
        so * cw + co * sw * ci,
        -so * sw + co * cw * ci,
        -co * si,
        sw * si,
        cw * si,
        ci,
    )
}

/// Eccentric anomaly from mean anomaly (Newton on Kepler's equation), e < 1 [rad].
pub fn eccentric_from_mean(m: f64, e: f64) -> FfResult<f64> {
    if !(0.0..1.0).contains(&e) {
        return Err(FfError::invalid("e", e, "must satisfy 0 <= e < 1"));
    }
    let m = wrap_pi(m);
    let mut ea = if e < 0.8 { m } else { PI.copysign(m) };
    for _ in 0..50 {
        let f = ea - e * ea.sin() - m;
        let d = f / (1.0 - e * ea.cos());
        ea -= d;
        if d.abs() < 1e-15 {
            break;
        }
    }
    Ok(ea)
}

/// True anomaly from eccentric anomaly [rad].
pub fn true_from_eccentric(ea: f64, e: f64) -> f64 {
    let beta = (1.0 - e * e).sqrt();
    let (s, c) = ea.sin_cos();
    (beta * s).atan2(c - e)
}

/// Eccentric anomaly from true anomaly [rad].
pub fn eccentric_from_true(nu: f64, e: f64) -> f64 {
    let beta = (1.0 - e * e).sqrt();
    let (s, c) = nu.sin_cos();
    (beta * s).atan2(e + c)
}

/// Mean anomaly from true anomaly [rad].
pub fn mean_from_true(nu: f64, e: f64) -> f64 {
    let ea = eccentric_from_true(nu, e);
    ea - e * ea.sin()
}

/// True anomaly from mean anomaly (Kepler's equation) [rad].
pub fn true_from_mean(m: f64, e: f64) -> FfResult<f64> {
    Ok(true_from_eccentric(eccentric_from_mean(m, e)?, e))
}

/// True anomaly of a state from the osculating geometry (paper eqs. 15-16).
///
/// Both equations are multiplied through by e, `e cos(nu) = p/R - 1` and
/// `e sin(nu) = p (R.V) / (h R)`, so the angle comes from atan2 without dividing by e.
/// Below `CIRCULAR_E` the periapsis is undefined and the argument of latitude is
/// returned instead (the same convention as [`KeplerElements::from_cartesian`]).
pub fn true_anomaly_of_state(state: &State6, mu: f64) -> FfResult<f64> {
    let r = Vec3::new(state[0], state[1], state[2]);
    let v = Vec3::new(state[3], state[4], state[5]);
    require_finite("state", state.as_slice())?;
    let rn = r.norm();
    let h = r.cross(&v).norm();
    if rn == 0.0 || h == 0.0 {
        return Err(FfError::invalid(
            "state",
            "degenerate",
            "needs |r| > 0 and r x v != 0",
        ));
    }
    let p = h * h / mu;
    let ecos = p / rn - 1.0;
    let esin = p * r.dot(&v) / (h * rn);
    if ecos.hypot(esin) < CIRCULAR_E {
        return Ok(KeplerElements::from_cartesian(state, mu)?.nu);
    }
    Ok(wrap_two_pi(esin.atan2(ecos)))
}

/// Orbital rate from eq. 17: n (1 + e cos nu)^2 / (1 - e^2)^(3/2) [rad/s].
pub fn true_anomaly_rate_kepler(a_m: f64, e: f64, nu: f64, mu: f64) -> f64 {
    let n = (mu / a_m.powi(3)).sqrt();
    n * (1.0 + e * nu.cos()).powi(2) / (1.0 - e * e).powf(1.5)
}

#[cfg(test)]
mod tests {
    use super::*;

    const MU: f64 = 3.986004415e14;

    #[test]
    fn round_trip_through_cartesian() {
        for &e in &[0.0, 1e-9, 1e-4, 0.3, 0.8] {
            for &inc in &[0.0, 1e-9, 0.7, PI / 2.0, 2.8, PI] {
                let el = KeplerElements {
                    a_m: 3.0e7,
                    e,
                    inc,
                    raan: 1.2,
                    argp: 4.0,
                    nu: 2.2,
                };
                let x = el.to_cartesian(MU);
                let back = KeplerElements::from_cartesian(&x, MU).unwrap();
                assert!((back.a_m / el.a_m - 1.0).abs() < 1e-9);
                assert!((back.inc - inc).abs() < 1e-9, "inc {inc} -> {}", back.inc);
                let y = back.to_cartesian(MU);
                let dr = (y - x).fixed_rows::<3>(0).norm() / x.fixed_rows::<3>(0).norm();
                let dv = (y - x).fixed_rows::<3>(3).norm() / x.fixed_rows::<3>(3).norm();
                assert!(dr < 1e-9 && dv < 1e-9, "e {e} inc {inc}: {dr} {dv}");
            }
        }
    }

    #[test]
    fn rejects_non_elliptic() {
        let x = State6::new(7e6, 0.0, 0.0, 0.0, 12e3, 0.0);
        assert!(KeplerElements::from_cartesian(&x, MU).is_err());
        let el = KeplerElements {
            a_m: 7e6,
            e: 1.0,
            inc: 0.1,
            raan: 0.0,
            argp: 0.0,
            nu: 0.0,
        };
        assert!(
            matches!(el.validate(6.4e6), Err(FfError::InvalidInput { field, .. }) if field == "e")
        );
        assert!(eccentric_from_mean(0.3, 1.2).is_err());
    }

    #[test]
    fn true_anomaly_of_state_and_circular_convention() {
        let el = KeplerElements {
            a_m: 8e6,
            e: 0.2,
            inc: 0.5,
            raan: 0.1,
            argp: 1.0,
            nu: 3.5,
        };
        let nu = true_anomaly_of_state(&el.to_cartesian(MU), MU).unwrap();
        assert!(wrap_pi(nu - 3.5).abs() < 1e-12);
        let circ = KeplerElements {
            e: 0.0,
            argp: 0.0,
            ..el
        };
        let nu = true_anomaly_of_state(&circ.to_cartesian(MU), MU).unwrap();
        assert!(wrap_pi(nu - 3.5).abs() < 1e-12);
    }

    #[test]
    fn wrap_pi_range_and_signs() {
        assert_eq!(wrap_pi(PI), PI);
        assert_eq!(wrap_pi(-PI), PI);
        assert!((wrap_pi(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15);
        assert!((wrap_pi(-3.0 * PI / 2.0) - PI / 2.0).abs() < 1e-15);
    }
}
