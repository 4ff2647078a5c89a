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
                &format!(
                    "at most {} coefficients (J2..J{MAX_ZONAL_DEGREE})",
                    MAX_ZONAL_DEGREE - 1
                ),
            ));
        }
        Ok(Gravity {
            mu,
            radius_m,
            zonal,
        })
    }

    /// EGM2008 constants truncated to zonal degree `degree` (1 = point mass, 6 = J2..J6).
    pub fn egm2008(degree: usize) -> FfResult<Self> {
        let all = egm2008_zonal();
        if degree < 1 || degree > all.len() + 1 {
            return Err(FfError::invalid(
                "degree",
                degree,
                &format!(
                    "must be 1 (point mass) to {} (J2..J{})",
                    all.len() + 1,
                    all.len() + 1
                ),
            ));
        }
        Gravity::new(
            EGM2008_GM_M3_S2,
            EGM2008_RADIUS_M,
            all[..degree - 1].to_vec(),
        )
    }

    /// Point-mass gravity with the EGM2008 GM and radius.
    pub fn point_mass() -> Self {
        Gravity {
            mu: EGM2008_GM_M3_S2,
            radius_m: EGM2008_RADIUS_M,
            zonal: vec![],
        }
    }

    /// Gravitational acceleration at ECI position r [m/s^2].
    #[inline(always)]
    pub fn accel(&self, r: &Vec3) -> Vec3 {
        let r2 = r.norm_squared();
        let inv_r = 1.0 / r2.sqrt();
        let k = self.mu * inv_r * inv_r;
        let u = r.z * inv_r;
        let q = self.radius_m * inv_r;
        let (radial, polar) = if self.zonal.is_empty() {
            (0.0, 0.0)
        } else {
            zonal_sums(&self.zonal, u, q)
        };
        Vec3::from(accel_from_sums(k, inv_r, radial, polar, r.x, r.y, r.z))
    }

    /// Jacobian d(accel)/d(r) by central differences of the analytic acceleration.
    ///
    /// The step, 5e-6 |r| (about 35 m in LEO), balances the truncation error, of relative
    /// size (h/r)^2, against round-off, eps |a| / h: both near 1e-11 relative.
    pub fn accel_jacobian(&self, r: &Vec3) -> crate::Mat3 {
        let h = 5e-6 * r.norm();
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

/// Bonnet recursion coefficients (2n-1)/n and (n-1)/n for n = 2..=MAX_ZONAL_DEGREE,
/// tabulated so the loop has no division.
const BONNET: [(f64, f64); MAX_ZONAL_DEGREE - 1] = {
    let mut t = [(0.0, 0.0); MAX_ZONAL_DEGREE - 1];
    let mut k = 0;
    while k < MAX_ZONAL_DEGREE - 1 {
        let n = (k + 2) as f64;
        t[k] = ((2.0 * n - 1.0) / n, (n - 1.0) / n);
        k += 1;
    }
    t
};

/// The zonal sums of the acceleration for the coefficients (J2, ..., Jn):
/// radial = sum J_n (R/r)^n ((n+1) P_n + u P_n') and polar = sum J_n (R/r)^n P_n'.
///
/// Degrees 2..6 use the Legendre polynomials written out in u^2: their terms are
/// independent of each other, so the evaluation is not one long chain of dependent
/// multiplications (the recursion's), which made the force model twice as slow.
/// Higher degrees continue with Bonnet's recursion from P_5, P_6.
#[inline(always)]
fn zonal_sums(zonal: &[f64], u: f64, q: f64) -> (f64, f64) {
    let j: [f64; 5] = if zonal.len() >= 5 {
        [zonal[0], zonal[1], zonal[2], zonal[3], zonal[4]]
    } else {
        let jn = |k: usize| zonal.get(k).copied().unwrap_or(0.0);
        [jn(0), jn(1), jn(2), jn(3), jn(4)]
    };
    let low = zonal_sums_2_to_6(&j, u, q);
    let (mut radial, mut polar) = (low.radial, low.polar);
    if zonal.len() > 5 {
        let (mut p_nm2, mut p_nm1, mut dp_nm1, mut qn) = (low.p5, low.p6, low.d6, low.q6);
        for (k, jn) in zonal.iter().enumerate().skip(5) {
            let n = (k + 2) as f64;
            let (a, b) = BONNET[k];
            let p_n = a * u * p_nm1 - b * p_nm2;
            let dp_n = u * dp_nm1 + n * p_nm1;
            qn *= q;
            let t = jn * qn;
            radial += t * ((n + 1.0) * p_n + u * dp_n);
            polar += t * dp_n;
            p_nm2 = p_nm1;
            p_nm1 = p_n;
            dp_nm1 = dp_n;
        }
    }
    (radial, polar)
}

/// The zonal sums of degrees 2..6 for (J2..J6) = `j` (zeros for absent degrees), and the
/// values the recursion of higher degrees continues from.
pub(crate) struct ZonalLow {
    pub radial: f64,
    pub polar: f64,
    pub p5: f64,
    pub p6: f64,
    pub d6: f64,
    pub q6: f64,
}

/// Branch-free, so that a loop over several spacecraft calling it vectorizes
/// (`propagation_lanes`), with the same arithmetic as the one-spacecraft path.
#[inline(always)]
pub(crate) fn zonal_sums_2_to_6(j: &[f64; 5], u: f64, q: f64) -> ZonalLow {
    let u2 = u * u;
    let q2 = q * q;
    let q3 = q2 * q;
    let q4 = q2 * q2;
    let q5 = q4 * q;
    let q6 = q3 * q3;
    let p2 = 1.5 * u2 - 0.5;
    let p3 = u * (2.5 * u2 - 1.5);
    let p4 = (4.375 * u2 - 3.75) * u2 + 0.375;
    let p5 = u * ((7.875 * u2 - 8.75) * u2 + 1.875);
    let p6 = ((14.4375 * u2 - 19.6875) * u2 + 6.5625) * u2 - 0.3125;
    let d2 = 3.0 * u;
    let d3 = 7.5 * u2 - 1.5;
    let d4 = u * (17.5 * u2 - 7.5);
    let d5 = (39.375 * u2 - 26.25) * u2 + 1.875;
    let d6 = u * ((86.625 * u2 - 78.75) * u2 + 13.125);
    let (t2, t3, t4, t5, t6) = (j[0] * q2, j[1] * q3, j[2] * q4, j[3] * q5, j[4] * q6);
    let radial = t2 * (3.0 * p2 + u * d2)
        + t3 * (4.0 * p3 + u * d3)
        + t4 * (5.0 * p4 + u * d4)
        + t5 * (6.0 * p5 + u * d5)
        + t6 * (7.0 * p6 + u * d6);
    let polar = t2 * d2 + t3 * d3 + t4 * d4 + t5 * d5 + t6 * d6;
    ZonalLow {
        radial,
        polar,
        p5,
        p6,
        d6,
        q6,
    }
}

/// The acceleration [m/s^2] at (x, y, z) from the zonal sums, given 1/|r| and mu/|r|^2:
/// a = -mu r / |r|^3 + (mu/r^2) (radial r_hat - polar z_hat).
#[inline(always)]
pub(crate) fn accel_from_sums(
    k: f64,
    inv_r: f64,
    radial: f64,
    polar: f64,
    x: f64,
    y: f64,
    z: f64,
) -> [f64; 3] {
    let c = k * inv_r * (radial - 1.0);
    [c * x, c * y, c * z - k * polar]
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
            assert!(
                (a - b).norm() <= 1e-13 * b.norm().max(1e-30) + 1e-18,
                "{a} vs {b}"
            );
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
            assert!(
                (grad - a[c]).abs() < 1e-9 * a.norm(),
                "{c}: {grad} vs {}",
                a[c]
            );
        }
    }

    #[test]
    fn egm2008_j2_value() {
        // J2 = 1.08262617e-3 (EGM2008; the paper quotes 1.0826269e-3).
        let g = Gravity::egm2008(6).unwrap();
        assert!((g.zonal[0] - 1.082_626_173_852e-3).abs() < 1e-14);
        assert!((g.zonal[1] + 2.532_410_518_6e-6).abs() < 1e-15);
    }

    /// The zonal sums by Bonnet's recursion alone, every degree (the second method for the
    /// written-out polynomials of degrees 2..6).
    fn sums_by_recursion(zonal: &[f64], u: f64, q: f64) -> (f64, f64) {
        let (mut p2, mut p1, mut dp1, mut qn) = (1.0, u, 1.0, q);
        let (mut radial, mut polar) = (0.0, 0.0);
        for (k, jn) in zonal.iter().enumerate() {
            let n = (k + 2) as f64;
            let p = ((2.0 * n - 1.0) * u * p1 - (n - 1.0) * p2) / n;
            let dp = u * dp1 + n * p1;
            qn *= q;
            radial += jn * qn * ((n + 1.0) * p + u * dp);
            polar += jn * qn * dp;
            p2 = p1;
            p1 = p;
            dp1 = dp;
        }
        (radial, polar)
    }

    #[test]
    fn written_out_degrees_and_recursion_tail_match_plain_recursion() {
        // Degrees 2..12 with made-up coefficients: the head (2..6) and the tail (7..12).
        let zonal: Vec<f64> = (2..=12)
            .map(|n| if n % 2 == 0 { 1e-3 } else { -1e-3 } / (n * n * n) as f64)
            .collect();
        for len in [1, 3, 5, 6, 11] {
            for u in [-1.0, -0.71, -0.2, 0.0, 0.33, 0.9, 1.0] {
                let (r1, p1) = zonal_sums(&zonal[..len], u, 0.93);
                let (r2, p2) = sums_by_recursion(&zonal[..len], u, 0.93);
                let scale = r2.abs().max(p2.abs());
                assert!(
                    (r1 - r2).abs() <= 1e-13 * scale && (p1 - p2).abs() <= 1e-13 * scale,
                    "len {len}, u {u}: ({r1}, {p1}) vs ({r2}, {p2})"
                );
            }
        }
    }

    #[test]
    fn jacobian_matches_point_mass_closed_form() {
        // Point mass: d a / d r = -mu / r^3 (I - 3 r_hat r_hat^T).
        let g = Gravity::point_mass();
        for r in [
            Vec3::new(7.0e6, 1.0e5, 2.0e6),
            Vec3::new(-3.0e6, 5.5e6, -4.0e6),
            Vec3::new(4.2e7, 0.0, 1.0),
        ] {
            let rn = r.norm();
            let rh = r / rn;
            let exact = -g.mu / rn.powi(3) * (crate::Mat3::identity() - 3.0 * rh * rh.transpose());
            let num = g.accel_jacobian(&r);
            assert!(
                (num - exact).norm() < 1e-9 * exact.norm(),
                "{num} vs {exact}"
            );
        }
        // With J2..J6 it stays symmetric (a gradient field) to the same accuracy.
        let g6 = Gravity::egm2008(6).unwrap();
        let j = g6.accel_jacobian(&Vec3::new(4.1e6, -3.3e6, 4.4e6));
        assert!((j - j.transpose()).norm() < 1e-9 * j.norm());
    }

    #[test]
    fn rejects_bad_degree() {
        assert!(Gravity::egm2008(0).is_err());
        assert!(Gravity::egm2008(7).is_err());
        assert!(Gravity::new(f64::NAN, 1.0, vec![]).is_err());
    }
}
