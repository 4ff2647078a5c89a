//! Conical Earth shadow: the fraction of the solar disk a spacecraft sees (umbra 0,
//! penumbra between, sunlight 1).
//!
//! Montenbruck & Gill, "Satellite Orbits" (2000), sec. 3.4.2: with the apparent radii of
//! the Sun, a = asin(R_sun / |s - r|), and of the Earth, b = asin(R_earth / |r|), and their
//! apparent separation c, the occulted part of the solar disk is the overlap of two circles
//! of radii a and b at distance c (eq. 3.82-3.85); the Earth is a sphere.

use crate::Vec3;

/// Sun radius (IAU 2015 nominal) [m].
pub const SUN_RADIUS_M: f64 = 6.957e8;

/// Fraction of the Sun's disk visible from geocentric `r` [m] with the Sun at geocentric
/// `s` [m], behind an Earth sphere of radius `earth_radius_m`; in [0, 1].
pub fn sunlit_fraction(r: &Vec3, s: &Vec3, earth_radius_m: f64, sun_radius_m: f64) -> f64 {
    let Some((a, b, c)) = apparent_angles(r, s, earth_radius_m, sun_radius_m) else {
        return 0.0;
    };
    if c >= a + b {
        1.0
    } else if c <= b - a {
        0.0
    } else if c <= a - b {
        // The Earth's disk lies inside the Sun's (an annular eclipse, far from the Earth).
        1.0 - (b * b) / (a * a)
    } else {
        let x = (c * c + a * a - b * b) / (2.0 * c);
        let y = (a * a - x * x).max(0.0).sqrt();
        let overlap = a * a * (x / a).clamp(-1.0, 1.0).acos()
            + b * b * ((c - x) / b).clamp(-1.0, 1.0).acos()
            - c * y;
        (1.0 - overlap / (std::f64::consts::PI * a * a)).clamp(0.0, 1.0)
    }
}

/// Apparent radii of the Sun (a) and the Earth (b) and their separation (c) [rad] seen
/// from `r`; `None` inside the Earth.
fn apparent_angles(
    r: &Vec3,
    s: &Vec3,
    earth_radius_m: f64,
    sun_radius_m: f64,
) -> Option<(f64, f64, f64)> {
    let to_sun = s - r;
    let (rn, dn) = (r.norm(), to_sun.norm());
    if rn <= earth_radius_m {
        return None;
    }
    let a = (sun_radius_m / dn).asin();
    let b = (earth_radius_m / rn).asin();
    let c = (-r.dot(&to_sun) / (rn * dn)).clamp(-1.0, 1.0).acos();
    Some((a, b, c))
}

/// Angular distance [rad] of the apparent Sun-Earth separation from the penumbra band
/// (b - a <= c <= a + b in the notation above): 0 in the penumbra, positive in full
/// sunlight or umbra. A spacecraft sweeping omega rad/s reaches the shadow's edge no
/// sooner than this over omega seconds.
pub fn shadow_edge_distance_rad(r: &Vec3, s: &Vec3, earth_radius_m: f64, sun_radius_m: f64) -> f64 {
    let Some((a, b, c)) = apparent_angles(r, s, earth_radius_m, sun_radius_m) else {
        return 0.0;
    };
    if c > a + b {
        c - (a + b)
    } else if c < b - a {
        (b - a) - c
    } else {
        0.0
    }
}

#[cfg(test)]
#[path = "shadow_tests.rs"]
mod tests;
