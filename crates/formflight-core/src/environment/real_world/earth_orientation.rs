//! GCRF → ITRF with the IAU 2006/2000A precession–nutation (CIO based), the Earth rotation
//! angle and polar motion (IERS Conventions 2010, ch. 5), from the SOFA routines of the
//! `sofars` crate (a pure-Rust port of IAU SOFA):
//!
//! `itrf_from_gcrf = W(x_p, y_p, s') · R3(ERA) · Q(X + dX, Y + dY, s)`.
//!
//! Q (from the celestial-pole coordinates X, Y, s: `xys06a`, ~1600 series terms) is the
//! expensive part; Q and W vary slowly, so the provider caches them on a grid. ERA is
//! evaluated at every call.

use super::eop::EopValues;
use super::time_scales::{Instant, DAY_S, JD_J2000, TT_MINUS_TAI_S};
use nalgebra::{Matrix3, Vector3};

/// Earth's nominal rotation rate [rad/s]: 2π × 1.002 737 811 911 354 48 per UT1 day
/// (the ERA rate, IERS Conventions 2010 eq. 5.15).
pub const EARTH_RATE_NOMINAL_RAD_S: f64 =
    2.0 * std::f64::consts::PI * 1.002_737_811_911_354_5 / DAY_S;

/// CIP coordinates in the GCRS and the CIO locator [rad], IAU 2006/2000A, without dX, dY.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CipXys {
    pub x_rad: f64,
    pub y_rad: f64,
    pub s_rad: f64,
}

/// X, Y, s at a TT instant (the full series; tens of microseconds).
pub fn cip_xys(at: &Instant) -> CipXys {
    let (d1, d2) = at.tt_jd();
    let (x, y, s) = sofars::pnp::xys06a(d1, d2);
    CipXys {
        x_rad: x,
        y_rad: y,
        s_rad: s,
    }
}

/// UT1 as a two-part Julian date (J2000.0 + days).
pub fn ut1_jd(tt_j2000_s: f64, eop: &EopValues) -> (f64, f64) {
    let ut1_j2000_s = tt_j2000_s - TT_MINUS_TAI_S + eop.ut1_minus_tai_s;
    (JD_J2000, ut1_j2000_s / DAY_S)
}

fn to_matrix(m: [[f64; 3]; 3]) -> Matrix3<f64> {
    Matrix3::new(
        m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2],
    )
}

/// Earth orientation at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EarthOrientation {
    /// `r_itrf = itrf_from_gcrf * r_gcrf`.
    pub itrf_from_gcrf: Matrix3<f64>,
    /// Earth's angular velocity in ITRF [rad/s]: along the CIP, rate from the LOD.
    pub earth_rate_itrf_rad_s: Vector3<f64>,
}

/// The slowly varying factors of `itrf_from_gcrf = W · R3(ERA) · Q`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlowTerms {
    /// Q: GCRS → CIRS, from X + dX, Y + dY and s.
    pub cirs_from_gcrf: Matrix3<f64>,
    /// W: TIRS → ITRS, polar motion x_p, y_p and the TIO locator s'.
    pub itrf_from_tirs: Matrix3<f64>,
}

/// Q and W at an instant from X, Y, s (cached or fresh) and the EOP.
pub fn slow_terms(at: &Instant, cip: &CipXys, eop: &EopValues) -> SlowTerms {
    let (t1, t2) = at.tt_jd();
    let q = sofars::pnp::c2ixys(cip.x_rad + eop.dx_rad, cip.y_rad + eop.dy_rad, cip.s_rad);
    let sp = sofars::pnp::sp00(t1, t2);
    let w = sofars::pnp::pom00(eop.xp_rad, eop.yp_rad, sp);
    SlowTerms {
        cirs_from_gcrf: to_matrix(q),
        itrf_from_tirs: to_matrix(w),
    }
}

/// Assemble the rotation at `tt_j2000_s` (TT seconds since J2000.0): the fast factor
/// R3(ERA) from UT1 at this instant.
pub fn earth_orientation_from_slow(
    tt_j2000_s: f64,
    slow: &SlowTerms,
    eop: &EopValues,
) -> EarthOrientation {
    let (u1, u2) = ut1_jd(tt_j2000_s, eop);
    let (s, c) = sofars::erst::era00(u1, u2).sin_cos();
    // R3(θ) as SOFA's `rz`: a rotation of the axes by θ about z.
    let r3 = Matrix3::new(c, s, 0.0, -s, c, 0.0, 0.0, 0.0, 1.0);
    // The CIP is the rotation axis; in ITRF its direction is W · ẑ (the TIRS z axis).
    let rate = EARTH_RATE_NOMINAL_RAD_S * (1.0 - eop.lod_s / DAY_S);
    EarthOrientation {
        itrf_from_gcrf: slow.itrf_from_tirs * (r3 * slow.cirs_from_gcrf),
        earth_rate_itrf_rad_s: slow.itrf_from_tirs.column(2) * rate,
    }
}

/// The full computation at one instant, no caching.
pub fn earth_orientation(at: &Instant, eop: &EopValues) -> EarthOrientation {
    earth_orientation_from_slow(at.tt_j2000_s(), &slow_terms(at, &cip_xys(at), eop), eop)
}
