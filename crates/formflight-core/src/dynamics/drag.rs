//! Atmospheric drag with an exponential atmosphere.
//!
//! a = -1/2 rho(h) |v_rel| v_rel / B, with v_rel = v - omega_E x r the velocity relative
//! to the co-rotating atmosphere and B = m / (C_D A) the ballistic coefficient [kg/m^2].
//! Density: piecewise exponential rho = rho_0 exp(-(h - h_0) / H) with the base altitudes,
//! nominal densities and scale heights of Vallado, "Fundamentals of Astrodynamics and
//! Applications", 4th ed., Table 8-4, over a spherical Earth of the gravity model radius.

use crate::astro::constants::EARTH_ROTATION_RATE_RAD_S;
use crate::error::{require_non_negative, require_positive, FfError, FfResult};
use crate::Vec3;

/// (base altitude [km], density [kg/m^3], scale height [km]) — Vallado Table 8-4.
const VALLADO_TABLE: [(f64, f64, f64); 28] = [
    (0.0, 1.225, 7.249),
    (25.0, 3.899e-2, 6.349),
    (30.0, 1.774e-2, 6.682),
    (40.0, 3.972e-3, 7.554),
    (50.0, 1.057e-3, 8.382),
    (60.0, 3.206e-4, 7.714),
    (70.0, 8.770e-5, 6.549),
    (80.0, 1.905e-5, 5.799),
    (90.0, 3.396e-6, 5.382),
    (100.0, 5.297e-7, 5.877),
    (110.0, 9.661e-8, 7.263),
    (120.0, 2.438e-8, 9.473),
    (130.0, 8.484e-9, 12.636),
    (140.0, 3.845e-9, 16.149),
    (150.0, 2.070e-9, 22.523),
    (180.0, 5.464e-10, 29.740),
    (200.0, 2.789e-10, 37.105),
    (250.0, 7.248e-11, 45.546),
    (300.0, 2.418e-11, 53.628),
    (350.0, 9.518e-12, 53.298),
    (400.0, 3.725e-12, 58.515),
    (450.0, 1.585e-12, 60.828),
    (500.0, 6.967e-13, 63.822),
    (600.0, 1.454e-13, 71.835),
    (700.0, 3.614e-14, 88.667),
    (800.0, 1.170e-14, 124.64),
    (900.0, 5.245e-15, 181.05),
    (1000.0, 3.019e-15, 268.00),
];

/// Density model.
#[derive(Debug, Clone, PartialEq)]
pub enum Atmosphere {
    /// One exponential layer: density `rho0` [kg/m^3] at `h0_m`, scale height `scale_m`.
    Exponential { rho0: f64, h0_m: f64, scale_m: f64 },
    /// Vallado's piecewise exponential table (0 to 1000 km; the top layer extends above).
    Vallado,
}

impl Atmosphere {
    /// Density at geometric altitude `h_m` [kg/m^3].
    pub fn density(&self, h_m: f64) -> f64 {
        match self {
            Atmosphere::Exponential {
                rho0,
                h0_m,
                scale_m,
            } => rho0 * (-(h_m - h0_m) / scale_m).exp(),
            Atmosphere::Vallado => {
                let h_km = h_m.max(0.0) / 1000.0;
                let idx = VALLADO_TABLE
                    .partition_point(|row| row.0 <= h_km)
                    .saturating_sub(1);
                let (h0, rho0, hs) = VALLADO_TABLE[idx];
                rho0 * (-(h_km - h0) / hs).exp()
            }
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Drag {
    /// Ballistic coefficient m / (C_D A) [kg/m^2].
    pub ballistic_coeff_kg_m2: f64,
    pub atmosphere: Atmosphere,
    /// Radius of the spherical Earth that altitude is measured from [m].
    pub body_radius_m: f64,
    /// Rotation rate of the atmosphere about +z [rad/s].
    pub rotation_rate_rad_s: f64,
}

impl Drag {
    pub fn new(
        ballistic_coeff_kg_m2: f64,
        atmosphere: Atmosphere,
        body_radius_m: f64,
    ) -> FfResult<Self> {
        require_positive("ballistic_coeff_kg_m2", ballistic_coeff_kg_m2)?;
        require_positive("body_radius_m", body_radius_m)?;
        if let Atmosphere::Exponential {
            rho0,
            h0_m,
            scale_m,
        } = &atmosphere
        {
            require_non_negative("rho0_kg_m3", *rho0)?;
            require_positive("scale_height_m", *scale_m)?;
            if !h0_m.is_finite() {
                return Err(FfError::invalid("h0_m", h0_m, "must be finite"));
            }
        }
        Ok(Drag {
            ballistic_coeff_kg_m2,
            atmosphere,
            body_radius_m,
            rotation_rate_rad_s: EARTH_ROTATION_RATE_RAD_S,
        })
    }

    /// Drag acceleration at ECI position r and velocity v [m/s^2].
    #[inline]
    pub fn accel(&self, r: &Vec3, v: &Vec3) -> Vec3 {
        let h = r.norm() - self.body_radius_m;
        let rho = self.atmosphere.density(h);
        let v_rel = Vec3::new(
            v.x + self.rotation_rate_rad_s * r.y,
            v.y - self.rotation_rate_rad_s * r.x,
            v.z,
        );
        -0.5 * rho * v_rel.norm() / self.ballistic_coeff_kg_m2 * v_rel
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vallado_table_is_continuous_enough_and_matches_nodes() {
        let a = Atmosphere::Vallado;
        assert!((a.density(0.0) - 1.225).abs() < 1e-12);
        assert!((a.density(500e3) - 6.967e-13).abs() < 1e-20);
        // Just below a node, the layer beneath extrapolates to within 10 % of the node.
        let below = a.density(499_999.0);
        assert!((below / 6.967e-13 - 1.0).abs() < 0.1, "{below}");
    }

    #[test]
    fn drag_opposes_relative_velocity() {
        let d = Drag::new(50.0, Atmosphere::Vallado, 6378136.3).unwrap();
        let r = Vec3::new(6378136.3 + 400e3, 0.0, 0.0);
        let v = Vec3::new(0.0, 7670.0, 0.0);
        let a = d.accel(&r, &v);
        assert!(a.y < 0.0 && a.x.abs() < 1e-20);
        // 400 km: rho = 3.725e-12, v_rel = 7670 - 7.292e-5*6778e3.
        let vr = 7670.0 - EARTH_ROTATION_RATE_RAD_S * r.x;
        let expect = 0.5 * 3.725e-12 * vr * vr / 50.0;
        assert!((a.y + expect).abs() < 1e-12 * expect.max(1e-30) + 1e-20);
    }
}
