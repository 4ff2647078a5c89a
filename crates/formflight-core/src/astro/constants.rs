//! Earth constants.
//!
//! Gravity: EGM2008 (Pavlis et al., 2012, J. Geophys. Res. 117, B04406), tide-free,
//! GM = 3.986004415e14 m^3/s^2, a = 6378136.3 m. The unnormalized zonal coefficients are
//! J_n = -sqrt(2n + 1) * Cbar_n0 from the published fully normalized Cbar_n0:
//!   Cbar_20 = -4.84165143790815e-4   Cbar_30 =  9.57161207093473e-7
//!   Cbar_40 =  5.39965866638991e-7   Cbar_50 =  6.86702913736681e-8
//!   Cbar_60 = -1.49953927978527e-7

/// EGM2008 geocentric gravitational constant [m^3/s^2].
pub const EGM2008_GM_M3_S2: f64 = 3.986004415e14;
/// EGM2008 reference equatorial radius [m].
pub const EGM2008_RADIUS_M: f64 = 6378136.3;
/// EGM2008 fully normalized zonal coefficients Cbar_n0 for n = 2..6 [-].
pub const EGM2008_CBAR_N0: [f64; 5] = [
    -4.84165143790815e-4,
    9.57161207093473e-7,
    5.39965866638991e-7,
    6.86702913736681e-8,
    -1.49953927978527e-7,
];

/// EGM2008 unnormalized zonal harmonics (J2, ..., J6) [-], J_n = -sqrt(2n+1) Cbar_n0.
pub fn egm2008_zonal() -> Vec<f64> {
    EGM2008_CBAR_N0
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let n = (k + 2) as f64;
            -(2.0 * n + 1.0).sqrt() * c
        })
        .collect()
}

/// Earth rotation rate (IERS conventional mean) [rad/s].
pub const EARTH_ROTATION_RATE_RAD_S: f64 = 7.292115e-5;

/// Standard gravity used to turn specific impulse into exhaust velocity [m/s^2].
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;
