//! GPS outages from geometry (Eyer et al. 2010, sections 2.3 and 7): the deputy's GPS
//! antenna sits on a face orthogonal to its thrust axis, and the attitude turns it about
//! that axis as near the zenith as the axis allows. A slew that takes the axis toward the
//! radial takes the antenna toward the horizon; with its boresight more than a mask angle
//! off the zenith the receiver keeps too few satellites in common view with the chief, and
//! after the antenna returns it needs the warm start (~30 s) before data flow again.
//!
//! The chief does not thrust and keeps its antenna at the zenith, so the deputy's antenna
//! alone decides. The availability is sampled at the navigation updates (the GPS rate).

use crate::Vec3;

/// Smallest angle [rad] between the zenith (`r_eci` normalized) and a boresight on the
/// great circle orthogonal to `axis_eci`: asin(|axis . zenith|). The best boresight is the
/// zenith's projection onto the plane orthogonal to the axis, whose cosine with the zenith
/// is sqrt(1 - (axis . zenith)^2).
pub fn antenna_off_zenith_rad(axis_eci: &Vec3, r_eci: &Vec3) -> f64 {
    let (na, nr) = (axis_eci.norm(), r_eci.norm());
    if na == 0.0 || nr == 0.0 {
        return std::f64::consts::FRAC_PI_2;
    }
    (axis_eci.dot(r_eci) / (na * nr)).abs().min(1.0).asin()
}

/// The receiver's lock as the antenna geometry allows it.
#[derive(Debug, Clone)]
pub struct AntennaLock {
    /// Largest boresight angle off the zenith at which the receiver keeps lock [rad].
    pub mask_rad: f64,
    /// Time from the antenna's return to data [s].
    pub warm_start_s: f64,
    /// Since when the antenna has been inside the mask (None: outside).
    visible_since_s: Option<f64>,
}

impl AntennaLock {
    /// A receiver in lock at the start (a run starts from a converged fix).
    pub fn new(mask_rad: f64, warm_start_s: f64) -> Self {
        AntennaLock {
            mask_rad,
            warm_start_s,
            visible_since_s: Some(f64::NEG_INFINITY),
        }
    }

    /// Sample the geometry at `t_s` (non-decreasing), the antenna turned as near the zenith
    /// as the thrust axis allows, and tell whether data arrive.
    pub fn sample(&mut self, t_s: f64, axis_eci: &Vec3, r_eci: &Vec3) -> bool {
        self.sample_off_zenith(t_s, antenna_off_zenith_rad(axis_eci, r_eci))
    }

    /// As [`Self::sample`] with the antenna's boresight given (a simulated attitude).
    pub fn sample_boresight(&mut self, t_s: f64, boresight_eci: &Vec3, r_eci: &Vec3) -> bool {
        let off = crate::actuators::attitude::angle_between(boresight_eci, r_eci);
        self.sample_off_zenith(t_s, off)
    }

    fn sample_off_zenith(&mut self, t_s: f64, off: f64) -> bool {
        if off > self.mask_rad {
            self.visible_since_s = None;
        } else if self.visible_since_s.is_none() {
            self.visible_since_s = Some(t_s);
        }
        self.visible_since_s
            .is_some_and(|t0| t_s - t0 >= self.warm_start_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn off_zenith_angle_is_the_complement_of_the_axis_angle() {
        let r = Vec3::new(7.0e6, 0.0, 0.0);
        // Axis along-track: the antenna can point at the zenith exactly.
        assert!(antenna_off_zenith_rad(&Vec3::y(), &r).abs() < 1e-15);
        // Axis radial (either sign): the antenna lies on the horizon.
        let half_pi = std::f64::consts::FRAC_PI_2;
        assert!((antenna_off_zenith_rad(&Vec3::x(), &r) - half_pi).abs() < 1e-15);
        assert!((antenna_off_zenith_rad(&-Vec3::x(), &r) - half_pi).abs() < 1e-15);
        // Axis at theta from the zenith: 90 deg - theta, checked by brute force over the
        // boresights orthogonal to the axis.
        for deg in [10.0_f64, 35.0, 60.0, 80.0, 125.0] {
            let th = deg.to_radians();
            let axis = Vec3::new(th.cos(), th.sin() * 0.6, th.sin() * 0.8);
            let (u, w) = {
                let u = axis.cross(&Vec3::z()).normalize();
                (u, axis.cross(&u).normalize())
            };
            let best = (0..36000)
                .map(|k| {
                    let p = k as f64 * std::f64::consts::TAU / 36000.0;
                    let b = u * p.cos() + w * p.sin();
                    b.dot(&r.normalize()).clamp(-1.0, 1.0).acos()
                })
                .fold(f64::INFINITY, f64::min);
            let got = antenna_off_zenith_rad(&axis, &r);
            assert!((got - best).abs() < 1e-4, "{deg}: {got} vs {best}");
        }
    }

    #[test]
    fn lock_returns_one_warm_start_after_the_antenna() {
        let r = Vec3::new(7.0e6, 0.0, 0.0);
        let (zen, rad) = (Vec3::y(), Vec3::x());
        let mut l = AntennaLock::new(60f64.to_radians(), 30.0);
        let mut avail = Vec::new();
        // Antenna out from t = 10 s to t = 40 s, sampled every 5 s.
        for k in 0..30 {
            let t = 5.0 * k as f64;
            let axis = if (10.0..40.0).contains(&t) { rad } else { zen };
            avail.push((t, l.sample(t, &axis, &r)));
        }
        let first_out = avail.iter().find(|a| !a.1).unwrap().0;
        let back = avail
            .iter()
            .filter(|a| a.0 > first_out)
            .find(|a| a.1)
            .unwrap()
            .0;
        assert_eq!(first_out, 10.0);
        // Visible again at 40 s, data after the 30 s warm start.
        assert_eq!(back, 70.0);
        // One outage only.
        let flips = avail.windows(2).filter(|w| w[0].1 != w[1].1).count();
        assert_eq!(flips, 2);
    }
}
