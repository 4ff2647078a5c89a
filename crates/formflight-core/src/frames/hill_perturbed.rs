//! Hill-frame relative states with the frame's full angular velocity.
//!
//! Under perturbations the Hill frame of the chief turns about its radial axis as well:
//! omega = (r / h) (a . z_hat) x_hat + (h / r^2) z_hat, with a the chief's acceleration
//! (Schaub & Junkins, Analytical Mechanics of Space Systems, sec. 14.2). With J2 the
//! radial term is ~3e-7 rad/s in LEO; dropping it makes a 1 km along-track deputy read an
//! out-of-plane velocity of ~0.3 mm/s that is not there, which a velocity-weighted LQR
//! then fights. These functions take the chief's acceleration and keep that term.

use crate::{State6, Vec3};

use super::hill::hill_from_eci;

/// Angular velocity of the Hill frame in Hill components [rad/s], given the chief's ECI
/// acceleration `a_eci` [m/s^2].
pub fn hill_angular_velocity_perturbed(chief: &State6, a_eci: &Vec3) -> Vec3 {
    let r = Vec3::new(chief[0], chief[1], chief[2]);
    let v = Vec3::new(chief[3], chief[4], chief[5]);
    let h = r.cross(&v);
    let hn = h.norm();
    let rn = r.norm();
    Vec3::new(rn * a_eci.dot(&h) / (hn * hn), 0.0, hn / (rn * rn))
}

/// Deputy relative state in the chief's Hill frame with the full frame rotation.
pub fn rel_state_hill_perturbed(chief: &State6, deputy: &State6, a_chief_eci: &Vec3) -> State6 {
    let c = hill_from_eci(chief);
    let w = hill_angular_velocity_perturbed(chief, a_chief_eci);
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

/// Inverse of [`rel_state_hill_perturbed`].
pub fn eci_state_from_rel_hill_perturbed(
    chief: &State6,
    rel: &State6,
    a_chief_eci: &Vec3,
) -> State6 {
    let c = hill_from_eci(chief).transpose();
    let w = hill_angular_velocity_perturbed(chief, a_chief_eci);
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

/// [`rel_state_hill_perturbed`] with the chief's acceleration from a force model.
pub fn rel_state_hill_model(
    model: &crate::dynamics::ForceModel,
    chief: &State6,
    deputy: &State6,
) -> State6 {
    rel_state_hill_perturbed(chief, deputy, &chief_accel(model, chief))
}

/// [`eci_state_from_rel_hill_perturbed`] with the chief's acceleration from a force model.
pub fn eci_state_from_rel_hill_model(
    model: &crate::dynamics::ForceModel,
    chief: &State6,
    rel: &State6,
) -> State6 {
    eci_state_from_rel_hill_perturbed(chief, rel, &chief_accel(model, chief))
}

fn chief_accel(model: &crate::dynamics::ForceModel, chief: &State6) -> Vec3 {
    model.accel(
        &Vec3::new(chief[0], chief[1], chief[2]),
        &Vec3::new(chief[3], chief[4], chief[5]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::kepler::KeplerElements;
    use crate::dynamics::{ForceModel, Gravity};
    use crate::integrators::rk4_step;

    /// The radial rate must equal the rate at which z_hat turns, d(z_hat)/dt . y_hat = -w_x,
    /// measured by differencing the frame along a J2 trajectory.
    #[test]
    fn radial_rate_matches_frame_motion() {
        let g = Gravity::egm2008(2).unwrap();
        let fm = ForceModel::new(g.clone(), None);
        let el = KeplerElements {
            a_m: 7.028e6,
            e: 0.001,
            inc: 98f64.to_radians(),
            raan: 0.3,
            argp: 0.2,
            nu: 0.7,
        };
        let x0 = el.to_cartesian(g.mu);
        let f = |_t: f64, x: &State6| fm.derivative(x, &Vec3::zeros());
        let h = 0.5;
        let xp = rk4_step(&f, 0.0, &x0, h);
        let xm = rk4_step(&f, 0.0, &x0, -h);
        let mp = hill_from_eci(&xp);
        let mm = hill_from_eci(&xm);
        let m0 = hill_from_eci(&x0);
        let dz = (mp.row(2) - mm.row(2)).transpose() / (2.0 * h);
        let y = m0.row(1).transpose();
        let r = Vec3::new(x0[0], x0[1], x0[2]);
        let v = Vec3::new(x0[3], x0[4], x0[5]);
        let w = hill_angular_velocity_perturbed(&x0, &fm.accel(&r, &v));
        assert!(w.x.abs() > 1e-8, "J2 gives a radial rate: {}", w.x);
        assert!(
            (dz.dot(&y) + w.x).abs() < 1e-4 * w.x.abs(),
            "{} vs {}",
            dz.dot(&y),
            -w.x
        );
        // Round trip.
        let d = State6::new(
            x0[0] + 10.0,
            x0[1] - 900.0,
            x0[2] + 30.0,
            x0[3] + 0.1,
            x0[4],
            x0[5] - 0.2,
        );
        let a = fm.accel(&r, &v);
        let back =
            eci_state_from_rel_hill_perturbed(&x0, &rel_state_hill_perturbed(&x0, &d, &a), &a);
        assert!((back - d).norm() < 1e-8);
    }
}
