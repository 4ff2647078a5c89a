//! Point-mass gravity plus zonal harmonics J2..Jn in Cartesian form.
//!
//! The zonal potential is U_n = -(mu/r) J_n (R/r)^n P_n(u) with u = z/r. Its gradient,
//! with r_hat = r/|r| and z_hat the pole, is
//!   a_n = mu J_n R^n / r^(n+2) * [ ((n+1) P_n + u P_n') r_hat - P_n' z_hat ],
//! which for n = 2 is the paper's eq. 3 (whose transcription is garbled:
//! the bracket there is [X(X^2+Y^2-4Z^2), Y(X^2+Y^2-4Z^2), Z(3X^2+3Y^2-2Z^2)]).
//! Legendre values come from Bonnet's recursion n P_n = (2n-1) u P_{n-1} - (n-1) P_{n-2},
//! derivatives from P_n' = u P_{n-1}' + n P_{n-1}.

use crate::astro::constants::{egm2008_zonal, EGM2008_GM_M3_S2, EGM2008_RADIUS_M};
use crate::error::{require_finite, require_positive, FfError, FfResult};
use crate::Vec3;

/// Highest zonal degree supported.
pub const MAX_ZONAL_DEGREE: usize = 32;

#[derive(Debug, Clone, PartialEq)]
pub struct Gravity {
    /// Gravitational parameter [m^3/s^2].
    pub mu: f64,
    /// Reference (equatorial) radius of the harmonics [m].
    pub radius_m: f64,
    /// Zonal coefficients (J2, J3, ..., Jn) [-]; empty for point mass.
    pub zonal: Vec<f64>,
}

impl Gravity {
    pub fn new(mu: f64, radius_m: f64, zonal: Vec<f64>) -> FfResult<Self> {
        require_positive("mu", mu)?;
        require_positive("radius", radius_m)?;
        require_finite("zonal", &zonal)?;
        if zonal.len() + 1 > MAX_ZONAL_DEGREE {
            return Err(FfError::invalid(
                "zonal",
                format!("{} coefficients", zonal.len()),
                &format!("at most {} coefficients (J2..J{MAX_ZONAL_DEGREE})", MAX_ZONAL_DEGREE - 1),
            ));
        }
        Ok(Gravity { mu, radius_m, zonal })
    }

    /// EGM2008 constants truncated to zonal degree `degree` (1 = point mass, 6 = J2..J6).
    pub fn egm2008(degree: usize) -> FfResult<Self> {
        let all = egm2008_zonal();
        if degree < 1 || degree > all.len() + 1 {
            return Err(FfError::invalid(
                "degree",
                degree,
                &format!("must be 1 (point mass) to {} (J2..J{})", all.len() + 1, all.len() + 1),
            ));
        }
        Gravity::new(EGM2008_GM_M3_S2, EGM2008_RADIUS_M, all[..degree - 1].to_vec())
    }

    /// Point-mass gravity with the EGM2008 GM and radius.
    pub fn point_mass() -> Self {
        Gravity { mu: EGM2008_GM_M3_S2, radius_m: EGM2008_RADIUS_M, zonal: vec![] }
    }

    /// Gravitational acceleration at ECI position r [m/s^2].
    #[inline]
    pub fn accel(&self, r: &Vec3) -> Vec3 {
        let r2 = r.norm_squared();
        let rn = r2.sqrt();
        let inv_r = 1.0 / rn;
        let mut a = -self.mu * inv_r * inv_r * inv_r * r;
        if self.zonal.is_empty() {
            return a;
        }
        let u = r.z * inv_r;
        let rhat = r * inv_r;
        // Legendre recursion state.
        let (mut p_nm2, mut p_nm1) = (1.0, u);
        let (mut dp_nm2, mut dp_nm1) = (0.0, 1.0);
        let q = self.radius_m * inv_r;
        let mut qn = q; // (R/r)^1
        let mut radial = 0.0;
        let mut polar = 0.0;
        for (k, jn) in self.zonal.iter().enumerate() {
            let n = (k + 2) as f64;
            let p_n = ((2.0 * n - 1.0) * u * p_nm1 - (n - 1.0) * p_nm2) / n;
            let dp_n = u * dp_nm1 + n * p_nm1;
            qn *= q;
            radial += jn * qn * ((n + 1.0) * p_n + u * dp_n);
            polar += jn * qn * dp_n;
            p_nm2 = p_nm1;
            p_nm1 = p_n;
            dp_nm2 = dp_nm1;
            dp_nm1 = dp_n;
        }
        let _ = dp_nm2;
        let k = self.mu * inv_r * inv_r;
        a += k * (radial * rhat - polar * Vec3::z());
        a
    }

    /// Jacobian d(accel)/d(r) by central differences of the analytic acceleration.
    ///
    /// The step is scaled to |r| so the truncation and round-off errors balance
    /// (relative accuracy ~1e-10, far below what a filter's process noise absorbs).
    pub fn accel_jacobian(&self, r: &Vec3) -> crate::Mat3 {
        let h = 1e-3 * (r.norm() / 7.0e6).max(1e-6);
        let mut j = crate::Mat3::zeros();
        for c in 0..3 {
            let mut dp = *r;
            let mut dm = *r;
            dp[c] += h;
            dm[c] -= h;
            let col = (self.accel(&dp) - self.accel(&dm)) / (2.0 * h);
            j.set_column(c, &col);
        }
        j
    }

    /// Gravitational potential energy per unit mass (negative) [J/kg].
    pub fn potential(&self, r: &Vec3) -> f64 {
        let rn = r.norm();
        let u = r.z / rn;
        let (mut p_nm2, mut p_nm1) = (1.0, u);
        let mut sum = 0.0;
        let q = self.radius_m / rn;
        let mut qn = q;
        for (k, jn) in self.zonal.iter().enumerate() {
            let n = (k + 2) as f64;
            let p_n = ((2.0 * n - 1.0) * u * p_nm1 - (n - 1.0) * p_nm2) / n;
            qn *= q;
            sum += jn * qn * p_n;
            p_nm2 = p_nm1;
            p_nm1 = p_n;
        }
        -self.mu / rn * (1.0 - sum)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Schaub & Junkins (2003), eq. for the J2 acceleration in Cartesian form.
    fn j2_closed_form(g: &Gravity, r: &Vec3) -> Vec3 {
        let rn = r.norm();
        let k = -1.5 * g.mu * g.zonal[0] * g.radius_m.powi(2) / rn.powi(7);
        let s = r.x * r.x + r.y * r.y;
        let z2 = r.z * r.z;
        Vec3::new(
            k * r.x * (s - 4.0 * z2),
            k * r.y * (s - 4.0 * z2),
            k * r.z * (3.0 * s - 2.0 * z2),
        )
    }

    #[test]
    fn j2_matches_closed_form() {
        let g = Gravity::egm2008(2).unwrap();
        let pm = Gravity::point_mass();
        for r in [
            Vec3::new(7.0e6, 1.0e5, 2.0e6),
            Vec3::new(-3.0e6, 5.5e6, -4.0e6),
            Vec3::new(1.0, 2.0, 7.1e6),
        ] {
            let a = g.accel(&r) - pm.accel(&r);
            let b = j2_closed_form(&g, &r);
            assert!((a - b).norm() <= 1e-13 * b.norm().max(1e-30) + 1e-18, "{a} vs {b}");
        }
    }

    #[test]
    fn acceleration_is_gradient_of_potential() {
        let g = Gravity::egm2008(6).unwrap();
        let r = Vec3::new(4.1e6, -3.3e6, 4.4e6);
        let h = 1.0;
        let a = g.accel(&r);
        for c in 0..3 {
            let mut rp = r;
            let mut rm = r;
            rp[c] += h;
            rm[c] -= h;
            let grad = -(g.potential(&rp) - g.potential(&rm)) / (2.0 * h);
            assert!((grad - a[c]).abs() < 1e-9 * a.norm(), "{c}: {grad} vs {}", a[c]);
        }
    }

    #[test]
    fn egm2008_j2_value() {
        // J2 = 1.08262617e-3 (EGM2008; the paper quotes 1.0826269e-3).
        let g = Gravity::egm2008(6).unwrap();
        assert!((g.zonal[0] - 1.082_626_173_852e-3).abs() < 1e-14);
        assert!((g.zonal[1] + 2.532_410_518_6e-6).abs() < 1e-15);
    }

    #[test]
    fn rejects_bad_degree() {
        assert!(Gravity::egm2008(0).is_err());
        assert!(Gravity::egm2008(7).is_err());
        assert!(Gravity::new(f64::NAN, 1.0, vec![]).is_err());
    }
}
