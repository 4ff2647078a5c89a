//! Harris-Priester atmosphere: density between 100 and 1000 km with the diurnal bulge,
//! for mean solar activity.
//!
//! Montenbruck & Gill, "Satellite Orbits" (2000), sec. 3.5.2 and Table 3.8: at height h the
//! density lies between a night minimum rho_m(h) and a day maximum rho_M(h), each
//! interpolated exponentially between table heights, and
//!   rho = rho_m + (rho_M - rho_m) cos^n(psi / 2),
//! psi the angle between the spacecraft and the apex of the bulge, which trails the Sun by
//! 30 degrees in right ascension. Both are taken in the body-fixed frame, and h is the
//! geodetic height over the WGS84 ellipsoid. n = 2 suits low inclinations, 6 polar orbits.

use crate::Vec3;

/// WGS84 equatorial radius [m] and flattening, the ellipsoid of the geodetic height.
pub const WGS84_RADIUS_M: f64 = 6_378_137.0;
pub const WGS84_FLATTENING: f64 = 1.0 / 298.257_223_563;
/// Lag of the bulge apex behind the Sun in right ascension [rad] (30 deg).
const BULGE_LAG_RAD: f64 = std::f64::consts::PI / 6.0;

/// Height [km], minimum and maximum density [kg/m^3]: M&G Table 3.8 (mean solar activity).
const TABLE: [(f64, f64, f64); 50] = {
    const T: [(f64, f64, f64); 50] = [
        (100.0, 497400.0, 497400.0),
        (120.0, 24900.0, 24900.0),
        (130.0, 8377.0, 8710.0),
        (140.0, 3899.0, 4059.0),
        (150.0, 2122.0, 2215.0),
        (160.0, 1263.0, 1344.0),
        (170.0, 800.8, 875.8),
        (180.0, 528.3, 601.0),
        (190.0, 361.7, 429.7),
        (200.0, 255.7, 316.2),
        (210.0, 183.9, 239.6),
        (220.0, 134.1, 185.3),
        (230.0, 99.49, 145.5),
        (240.0, 74.88, 115.7),
        (250.0, 57.09, 93.08),
        (260.0, 44.03, 75.55),
        (270.0, 34.30, 61.82),
        (280.0, 26.97, 50.95),
        (290.0, 21.39, 42.26),
        (300.0, 17.08, 35.26),
        (320.0, 10.99, 25.11),
        (340.0, 7.214, 18.19),
        (360.0, 4.824, 13.37),
        (380.0, 3.274, 9.955),
        (400.0, 2.249, 7.492),
        (420.0, 1.558, 5.684),
        (440.0, 1.091, 4.355),
        (460.0, 0.7701, 3.362),
        (480.0, 0.5474, 2.612),
        (500.0, 0.3916, 2.042),
        (520.0, 0.2819, 1.605),
        (540.0, 0.2042, 1.267),
        (560.0, 0.1488, 1.005),
        (580.0, 0.1092, 0.7997),
        (600.0, 0.08070, 0.6390),
        (620.0, 0.06012, 0.5123),
        (640.0, 0.04519, 0.4121),
        (660.0, 0.03430, 0.3325),
        (680.0, 0.02632, 0.2691),
        (700.0, 0.02043, 0.2185),
        (720.0, 0.01607, 0.1779),
        (740.0, 0.01281, 0.1452),
        (760.0, 0.01036, 0.1190),
        (780.0, 0.008496, 0.09776),
        (800.0, 0.007069, 0.08059),
        (840.0, 0.004680, 0.05741),
        (880.0, 0.003200, 0.04210),
        (920.0, 0.002210, 0.03130),
        (960.0, 0.001560, 0.02360),
        (1000.0, 0.001150, 0.01810),
    ];
    // The table is in g/km^3 = 1e-12 kg/m^3.
    let mut out = T;
    let mut i = 0;
    while i < out.len() {
        out[i].1 *= 1e-12;
        out[i].2 *= 1e-12;
        i += 1;
    }
    out
};

/// Lowest and highest heights of the table [m].
pub const HARRIS_PRIESTER_MIN_HEIGHT_M: f64 = 100e3;
pub const HARRIS_PRIESTER_MAX_HEIGHT_M: f64 = 1000e3;

/// Geodetic height over the WGS84 ellipsoid of a body-fixed position [m] (the fixed-point
/// iteration of M&G sec. 5.5.1, converged to 1 nm).
pub fn geodetic_height_m(r_itrf: &Vec3) -> f64 {
    let e2 = WGS84_FLATTENING * (2.0 - WGS84_FLATTENING);
    let rho2 = r_itrf.x * r_itrf.x + r_itrf.y * r_itrf.y;
    let mut dz = e2 * r_itrf.z;
    for _ in 0..20 {
        let zdz = r_itrf.z + dz;
        let nh = (rho2 + zdz * zdz).sqrt();
        let sin_phi = zdz / nh;
        let n = WGS84_RADIUS_M / (1.0 - e2 * sin_phi * sin_phi).sqrt();
        let dz_new = n * e2 * sin_phi;
        if (dz_new - dz).abs() < 1e-9 {
            return nh - n;
        }
        dz = dz_new;
    }
    let zdz = r_itrf.z + dz;
    let nh = (rho2 + zdz * zdz).sqrt();
    nh - WGS84_RADIUS_M / (1.0 - e2 * (zdz / nh).powi(2)).sqrt()
}

/// Harris-Priester density [kg/m^3] at body-fixed `r_itrf` [m] with the Sun at body-fixed
/// `sun_itrf` [m] and cosine exponent `n`. Zero above 1000 km; below 100 km the lowest
/// layer is extended (the truth stops a run well before that matters).
pub fn harris_priester_density(r_itrf: &Vec3, sun_itrf: &Vec3, n: f64) -> f64 {
    density_with_lag(r_itrf, sun_itrf, n, BULGE_LAG_RAD)
}

/// The density with the bulge lag `lag_rad` as a parameter (M&G's own code rounds the
/// 30 deg to 0.523599 rad, which implementations that follow it reproduce).
pub(crate) fn density_with_lag(r_itrf: &Vec3, sun_itrf: &Vec3, n: f64, lag_rad: f64) -> f64 {
    let h_km = geodetic_height_m(r_itrf) / 1000.0;
    if h_km > TABLE[TABLE.len() - 1].0 {
        return 0.0;
    }
    let i = TABLE
        .partition_point(|row| row.0 <= h_km)
        .clamp(1, TABLE.len() - 1)
        - 1;
    let (h0, m0, x0) = TABLE[i];
    let (h1, m1, x1) = TABLE[i + 1];
    // Exponential interpolation: scale heights from the two bracketing rows.
    let hm = (h0 - h1) / (m1 / m0).ln();
    let hx = (h0 - h1) / (x1 / x0).ln();
    let rho_min = m0 * ((h0 - h_km) / hm).exp();
    let rho_max = x0 * ((h0 - h_km) / hx).exp();
    let sun_ra = sun_itrf.y.atan2(sun_itrf.x);
    let sun_dec = (sun_itrf.z / sun_itrf.norm()).asin();
    let lag = sun_ra + lag_rad;
    let apex = Vec3::new(
        sun_dec.cos() * lag.cos(),
        sun_dec.cos() * lag.sin(),
        sun_dec.sin(),
    );
    let cos2_half_psi = 0.5 + 0.5 * r_itrf.dot(&apex) / r_itrf.norm();
    rho_min + (rho_max - rho_min) * cos2_half_psi.max(0.0).powf(0.5 * n)
}

#[cfg(test)]
#[path = "harris_priester_tests.rs"]
mod tests;
