//! Point-mass attraction of a third body (Sun, Moon) on a spacecraft orbiting the Earth.
//!
//! The perturbing acceleration is the difference between the body's pull on the spacecraft
//! and on the Earth, a = GM_b [ (s - r)/|s - r|^3 - s/|s|^3 ], with s the body's and r the
//! spacecraft's geocentric position. For r << s the two terms nearly cancel (a LEO
//! spacecraft and the Sun: a 1e-4 relative difference loses four digits), so it is
//! evaluated in Battin's form ("An Introduction to the Mathematics and Methods of
//! Astrodynamics", 1999, sec. 8.4): with d = s - r and q = r.(r - 2s)/s^2,
//!   a = -GM_b/|d|^3 (r + F(q) s),  F(q) = (1+q)^(3/2) - 1 = q (3 + 3q + q^2) / (1 + (1+q)^(3/2)),
//! which has no cancellation.

use crate::Vec3;

/// Sun's gravitational parameter (DE440, Park et al. 2021) [m^3/s^2].
pub const SUN_GM_M3_S2: f64 = 1.327_124_400_412_794e20;
/// Moon's gravitational parameter (DE440) [m^3/s^2].
pub const MOON_GM_M3_S2: f64 = 4.902_800_118e12;

/// Third-body perturbing acceleration on a spacecraft at geocentric `r` [m] from a body of
/// parameter `gm` [m^3/s^2] at geocentric `s` [m], in the frame of `r` and `s` [m/s^2].
#[inline]
pub fn third_body_accel(gm: f64, r: &Vec3, s: &Vec3) -> Vec3 {
    let s2 = s.norm_squared();
    let q = r.dot(&(r - 2.0 * s)) / s2;
    let root = (1.0 + q).powf(1.5);
    let f = q * (3.0 + q * (3.0 + q)) / (1.0 + root);
    let d = s - r;
    let d3 = d.norm_squared() * d.norm();
    -gm / d3 * (r + f * s)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The direct difference of the two attractions, for a case where it loses few digits.
    fn direct(gm: f64, r: &Vec3, s: &Vec3) -> Vec3 {
        let d = s - r;
        gm * (d / d.norm().powi(3) - s / s.norm().powi(3))
    }

    #[test]
    fn equals_the_direct_difference_where_that_is_accurate() {
        // Spacecraft at a third of the body's distance: the direct form keeps 15 digits.
        let s = Vec3::new(3.0e8, -1.0e8, 0.5e8);
        let r = Vec3::new(-0.4e8, 0.9e8, 0.3e8);
        let (a, b) = (
            third_body_accel(MOON_GM_M3_S2, &r, &s),
            direct(MOON_GM_M3_S2, &r, &s),
        );
        assert!((a - b).norm() < 1e-14 * b.norm(), "{a} vs {b}");
    }

    #[test]
    fn tidal_limit_for_a_leo_spacecraft_and_the_sun() {
        // r << s: a -> GM/s^3 (3 (r.s_hat) s_hat - r) (the tidal term), with relative
        // corrections of order r/s = 5e-5 that this bound leaves room for.
        let s = Vec3::new(1.0e11, 1.1e11, -0.2e11);
        let r = Vec3::new(6.9e6, 0.0, 1.0e5);
        let a = third_body_accel(SUN_GM_M3_S2, &r, &s);
        let sh = s / s.norm();
        let tidal = SUN_GM_M3_S2 / s.norm().powi(3) * (3.0 * r.dot(&sh) * sh - r);
        assert!((a - tidal).norm() < 2e-4 * tidal.norm(), "{a} vs {tidal}");
    }

    /// Values stored by `validation/third_body/make_reference.py`: the direct difference
    /// evaluated with 50-digit decimal arithmetic, which has no cancellation problem.
    #[test]
    fn val_matches_high_precision_direct_difference() {
        let mut rows = 0;
        for v in crate::dynamics::validation_csv::rows("third_body/high_precision_reference.csv") {
            let r = Vec3::new(v[1], v[2], v[3]);
            let s = Vec3::new(v[4], v[5], v[6]);
            let reference = Vec3::new(v[7], v[8], v[9]);
            let a = third_body_accel(v[0], &r, &s);
            assert!(
                (a - reference).norm() < 1e-14 * reference.norm(),
                "row {rows}: {a} vs {reference}"
            );
            rows += 1;
        }
        assert!(rows >= 8);
    }
}
