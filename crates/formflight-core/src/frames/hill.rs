//! The Hill frame (also RTN / RIC / Orekit's QSW) of a chief, and relative states.
//!
//! Axes, from the chief's ECI position r and velocity v, with h = r x v:
//!   x = r / |r|            (radial, outward)
//!   z = h / |h|            (orbit normal)
//!   y = z x x              (along-track for a circular orbit)
//! The frame turns about z at the rate |h| / |r|^2 (the osculating true-anomaly rate);
//! the small rotation about x caused by out-of-plane perturbations is neglected, as in
//! the paper's eq. 5 and every HCW-based design.

use crate::error::{require_finite, FfError, FfResult};
use crate::{Mat3, State6, Vec3};

/// Deputy relative to chief in the chief's Hill frame [m, m/s].
/// The velocity is the one seen in the rotating frame (includes -omega x r).
pub type RelState = State6;

/// Check that a chief state defines a Hill frame: finite, |r| > 0 and r x v != 0
/// (the frame functions below assume it and would return NaN otherwise).
pub fn validate_chief(field: &str, chief: &State6) -> FfResult<()> {
    require_finite(field, chief.as_slice())?;
    let r = Vec3::new(chief[0], chief[1], chief[2]);
    let v = Vec3::new(chief[3], chief[4], chief[5]);
    let h = r.cross(&v).norm();
    // Written so that a NaN norm also fails the test.
    if r.norm() == 0.0
        || h.partial_cmp(&(1e-12 * r.norm() * v.norm())) != Some(std::cmp::Ordering::Greater)
    {
        return Err(FfError::invalid(
            field,
            format!("{:?}", chief.as_slice()),
            "needs |r| > 0 and a velocity not parallel to r (the Hill frame is undefined)",
        ));
    }
    Ok(())
}

/// Rotation `hill_from_eci` (rows are the Hill axes in ECI), so v_hill = M v_eci.
pub fn hill_from_eci(chief: &State6) -> Mat3 {
    let r = Vec3::new(chief[0], chief[1], chief[2]);
    let v = Vec3::new(chief[3], chief[4], chief[5]);
    let x = r.normalize();
    let z = r.cross(&v).normalize();
    let y = z.cross(&x);
    Mat3::from_rows(&[x.transpose(), y.transpose(), z.transpose()])
}

/// Rotation `eci_from_hill`, the transpose of [`hill_from_eci`].
pub fn eci_from_hill(chief: &State6) -> Mat3 {
    hill_from_eci(chief).transpose()
}

/// Angular velocity of the Hill frame expressed in the Hill frame [rad/s].
pub fn hill_angular_velocity(chief: &State6) -> Vec3 {
    let r = Vec3::new(chief[0], chief[1], chief[2]);
    let v = Vec3::new(chief[3], chief[4], chief[5]);
    Vec3::new(0.0, 0.0, r.cross(&v).norm() / r.norm_squared())
}

/// Deputy state relative to the chief, in the chief's Hill frame.
pub fn rel_state_hill(chief: &State6, deputy: &State6) -> RelState {
    let c = hill_from_eci(chief);
    let w = hill_angular_velocity(chief);
    let dr = Vec3::new(
        deputy[0] - chief[0],
        deputy[1] - chief[1],
        deputy[2] - chief[2],
    );
    let dv = Vec3::new(
        deputy[3] - chief[3],
        deputy[4] - chief[4],
        deputy[5] - chief[5],
    );
    let rho = c * dr;
    let rho_dot = c * dv - w.cross(&rho);
    State6::new(rho.x, rho.y, rho.z, rho_dot.x, rho_dot.y, rho_dot.z)
}

/// Deputy ECI state from the chief's ECI state and the Hill relative state.
pub fn eci_state_from_rel_hill(chief: &State6, rel: &RelState) -> State6 {
    let c = eci_from_hill(chief);
    let w = hill_angular_velocity(chief);
    let rho = Vec3::new(rel[0], rel[1], rel[2]);
    let rho_dot = Vec3::new(rel[3], rel[4], rel[5]);
    let dr = c * rho;
    let dv = c * (rho_dot + w.cross(&rho));
    State6::new(
        chief[0] + dr.x,
        chief[1] + dr.y,
        chief[2] + dr.z,
        chief[3] + dv.x,
        chief[4] + dv.y,
        chief[5] + dv.z,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::kepler::KeplerElements;

    const MU: f64 = 3.986004415e14;

    #[test]
    fn round_trip_and_deputy_behind() {
        let a = 6378136.3 + 650e3;
        let el = KeplerElements {
            a_m: a,
            e: 0.0,
            inc: 1.7,
            raan: 0.4,
            argp: 0.0,
            nu: 1.3,
        };
        let chief = el.to_cartesian(MU);
        let theta = 1000.0 / a;
        let deputy = KeplerElements {
            nu: 1.3 - theta,
            ..el
        }
        .to_cartesian(MU);
        let rel = rel_state_hill(&chief, &deputy);
        assert!((rel[0] - a * (theta.cos() - 1.0)).abs() < 1e-6, "{rel}");
        assert!((rel[1] + a * theta.sin()).abs() < 1e-6, "{rel}");
        assert!(
            rel[2].abs() < 1e-6 && rel.fixed_rows::<3>(3).norm() < 1e-9,
            "{rel}"
        );
        let rel2 = RelState::new(120.0, -3000.0, 45.0, 0.2, -0.1, 0.05);
        let dep = eci_state_from_rel_hill(&chief, &rel2);
        let back = rel_state_hill(&chief, &dep);
        assert!((back - rel2).fixed_rows::<3>(0).norm() < 1e-9);
        assert!((back - rel2).fixed_rows::<3>(3).norm() < 1e-12);
        assert!(validate_chief("chief", &chief).is_ok());
        let radial = State6::new(7e6, 0.0, 0.0, 10.0, 0.0, 0.0);
        assert!(validate_chief("chief", &radial).is_err());
        assert!(validate_chief("chief", &State6::zeros()).is_err());
    }
}
