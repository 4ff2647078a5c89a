//! Geocentric Sun and Moon positions in GCRF from SOFA's analytical series (`sofars` crate):
//!
//! - Sun: `epv00` (VSOP2000-fitted series for the Earth, SOFA): the Sun's geocentric
//!   position is minus the Earth's heliocentric position. SOFA states 3.7 km RMS, 11.2 km
//!   max against JPL DE405 over 1900–2100 for the heliocentric Earth (≈ 0.015″ max in
//!   direction).
//! - Moon: `moon98` (Meeus 1998 truncation of ELP2000-82B, SOFA), in GCRS.
//!
//! Both are evaluated at TDB (from TT with SOFA `dtdb`), geometric (no light time or
//! aberration: a force model needs where the body is, not where it is seen). BCRS and GCRS
//! axes are aligned, so a BCRS difference vector is a GCRS vector.

use super::time_scales::Instant;
use nalgebra::Vector3;

/// Astronomical unit [m] (IAU 2012 Resolution B2).
pub const AU_M: f64 = 149_597_870_700.0;

/// Sun position relative to the Earth's centre, GCRF [m]; `None` outside 1900–2100 TDB,
/// where SOFA's series is not fitted.
pub fn sun_pos_gcrf_m(at: &Instant) -> Option<Vector3<f64>> {
    let (d1, d2) = at.tdb_jd();
    let (pvh, _pvb) = sofars::eph::epv00(d1, d2)?;
    Some(-Vector3::new(pvh[0][0], pvh[0][1], pvh[0][2]) * AU_M)
}

/// Moon position relative to the Earth's centre, GCRF [m].
pub fn moon_pos_gcrf_m(at: &Instant) -> Vector3<f64> {
    let (d1, d2) = at.tdb_jd();
    let pv = sofars::eph::moon98(d1, d2);
    Vector3::new(pv[0][0], pv[0][1], pv[0][2]) * AU_M
}
