//! The Hill frame (also RTN / RIC / Orekit's QSW) of a chief, and relative states.
//!
//! Axes, from the chief's ECI position r and velocity v, with h = r x v:
//!   x = r / |r|            (radial, outward)
//!   z = h / |h|            (orbit normal)
//!   y = z x x              (along-track for a circular orbit)
//! The frame turns about z at the rate |h| / |r|^2 (the osculating true-anomaly rate);
//! the small rotation about x caused by out-of-plane perturbations is neglected, as in
//! the paper's eq. 5 and every HCW-based design.

use crate::{Mat3, State6, Vec3};

/// Deputy relative to chief in the chief's Hill frame [m, m/s].
/// The velocity is the one seen in the rotating frame (includes -omega x r).
pub type RelState = State6;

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
    let dr = Vec3::new(deputy[0] - chief[0], deputy[1] - chief[1], deputy[2] - chief[2]);
    let dv = Vec3::new(deputy[3] - chief[3], deputy[4] - chief[4], deputy[5] - chief[5]);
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
