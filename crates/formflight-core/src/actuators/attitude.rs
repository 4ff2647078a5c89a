//! Single-axis attitude slew model: the thrust axis turns toward its target along the
//! great circle at a bounded rate. Only the pointing of the thrust axis matters to the
//! translational dynamics, so roll about it is not modelled.

use crate::error::{require_positive, FfResult};
use crate::Vec3;

/// Default angle within which the thrust axis must be of its commanded direction before a
/// firing starts [deg]: twice the CanX-4&5 ADCS pointing accuracy of "better than 1 deg"
/// (Eyer 2010, section 2.4), so a settled axis passes and a slewing one does not.
pub const DEFAULT_FIRING_TOLERANCE_DEG: f64 = 2.0;

/// The deputy's thrust axis at the start unless a scenario says otherwise: radially
/// inward in the chief's Hill frame.
pub const DEFAULT_INITIAL_AXIS_HILL: [f64; 3] = [-1.0, 0.0, 0.0];

#[derive(Debug, Clone)]
pub struct SlewModel {
    /// Maximum slew rate [rad/s].
    pub rate_rad_s: f64,
    /// Current thrust axis (ECI unit vector).
    pub axis_eci: Vec3,
    /// Current target (ECI unit vector).
    pub target_eci: Vec3,
}

impl SlewModel {
    pub fn new(rate_rad_s: f64, axis_eci: Vec3) -> FfResult<Self> {
        require_positive("slew_rate", rate_rad_s)?;
        let a = if axis_eci.norm() > 0.0 {
            axis_eci.normalize()
        } else {
            Vec3::x()
        };
        Ok(SlewModel {
            rate_rad_s,
            axis_eci: a,
            target_eci: a,
        })
    }

    pub fn set_target(&mut self, target_eci: &Vec3) {
        if target_eci.norm() > 0.0 {
            self.target_eci = target_eci.normalize();
        }
    }

    /// Angle between axis and target [rad].
    pub fn error_rad(&self) -> f64 {
        angle_between(&self.axis_eci, &self.target_eci)
    }

    /// The axis is within `tolerance_rad` of its target.
    pub fn on_target(&self, tolerance_rad: f64) -> bool {
        self.error_rad() <= tolerance_rad
    }

    /// Advance the slew by dt [s].
    pub fn advance(&mut self, dt_s: f64) {
        let ang = self.error_rad();
        if ang <= 1e-15 {
            self.axis_eci = self.target_eci;
            return;
        }
        let step = self.rate_rad_s * dt_s;
        if step >= ang {
            self.axis_eci = self.target_eci;
            return;
        }
        // Rotate about n = axis x target by `step` (Rodrigues; n is perpendicular to axis).
        let mut n = self.axis_eci.cross(&self.target_eci);
        if n.norm() < 1e-15 {
            // Antiparallel: any perpendicular axis will do.
            n = crate::actuators::thruster::perpendicular_basis(&self.axis_eci).0;
        }
        let n = n.normalize();
        let (s, c) = step.sin_cos();
        self.axis_eci = (self.axis_eci * c + n.cross(&self.axis_eci) * s).normalize();
    }
}

/// Angle between two vectors [rad], accurate for small and large angles.
pub fn angle_between(a: &Vec3, b: &Vec3) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slews_at_rate_then_holds() {
        let mut m = SlewModel::new(1f64.to_radians(), Vec3::x()).unwrap();
        m.set_target(&Vec3::y());
        m.advance(30.0);
        assert!((m.error_rad() - 60f64.to_radians()).abs() < 1e-12);
        m.advance(100.0);
        assert!(m.error_rad() < 1e-15);
    }
}
