//! Which GPS satellites a receiver's antenna can track.
//!
//! A satellite is in view when (1) the line of sight from the receiver clears the Earth and the
//! lower atmosphere (a sphere of radius R_E + `grazing_height_m`: signals grazing lower are lost
//! to the troposphere and ionosphere), and (2) its elevation above the antenna's horizon plane
//! (the plane normal to the boresight) is at least the mask angle. A zenith-pointing antenna on a
//! LEO spacecraft sees some satellites below the local horizontal, down to the Earth's limb.

use crate::error::{FfError, FfResult};
use crate::Vec3;

/// Earth radius used for blockage [m] (spherical Earth, WGS-84 equatorial radius).
pub const BLOCKAGE_EARTH_RADIUS_M: f64 = 6_378_137.0;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VisibilitySettings {
    /// Elevation mask above the antenna plane [rad], in [0, pi/2].
    pub mask_rad: f64,
    /// Height above the Earth's surface below which a line of sight is blocked [m].
    pub grazing_height_m: f64,
}

impl VisibilitySettings {
    pub fn new(mask_deg: f64, grazing_height_m: f64) -> FfResult<Self> {
        if !(mask_deg.is_finite() && (0.0..=90.0).contains(&mask_deg)) {
            return Err(FfError::invalid(
                "gnss.mask_angle_deg",
                mask_deg,
                "an elevation mask in [0, 90] deg",
            ));
        }
        if !(grazing_height_m.is_finite() && (0.0..=1.0e6).contains(&grazing_height_m)) {
            return Err(FfError::invalid(
                "gnss.grazing_height_m",
                grazing_height_m,
                "a height in [0, 1e6] m",
            ));
        }
        Ok(VisibilitySettings {
            mask_rad: mask_deg.to_radians(),
            grazing_height_m,
        })
    }
}

/// Elevation of `sat` above the antenna plane of a receiver at `rcv` with unit boresight `bore`
/// [rad], in [-pi/2, pi/2].
pub fn antenna_elevation_rad(rcv: &Vec3, bore: &Vec3, sat: &Vec3) -> f64 {
    let los = (sat - rcv).normalize();
    los.dot(bore).clamp(-1.0, 1.0).asin()
}

/// Whether the segment from `rcv` to `sat` stays outside the sphere of radius `radius_m`.
pub fn line_of_sight_clear(rcv: &Vec3, sat: &Vec3, radius_m: f64) -> bool {
    // Closest approach of the segment to the Earth's centre: the parameter of the foot of the
    // perpendicular, clamped to the segment.
    let d = sat - rcv;
    let s = (-rcv.dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
    (rcv + d * s).norm() > radius_m
}

/// Indices of the satellites in view of one receiver.
pub fn satellites_in_view(
    rcv: &Vec3,
    bore: &Vec3,
    sats: &[Vec3],
    settings: &VisibilitySettings,
    out: &mut Vec<usize>,
) {
    out.clear();
    let radius = BLOCKAGE_EARTH_RADIUS_M + settings.grazing_height_m;
    for (k, sat) in sats.iter().enumerate() {
        if antenna_elevation_rad(rcv, bore, sat) >= settings.mask_rad
            && line_of_sight_clear(rcv, sat, radius)
        {
            out.push(k);
        }
    }
}

/// Indices in both sorted lists.
pub fn common_view(a: &[usize], b: &[usize], out: &mut Vec<usize>) {
    out.clear();
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        match a[i].cmp(&b[j]) {
            std::cmp::Ordering::Less => i += 1,
            std::cmp::Ordering::Greater => j += 1,
            std::cmp::Ordering::Equal => {
                out.push(a[i]);
                i += 1;
                j += 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gnss::constellation::NominalConstellation;
    use rand::{RngExt, SeedableRng};

    /// Brute force: march along the line of sight in small steps.
    fn brute_clear(rcv: &Vec3, sat: &Vec3, radius: f64) -> bool {
        (0..=20_000).all(|k| (rcv + (sat - rcv) * (k as f64 / 20_000.0)).norm() > radius)
    }

    #[test]
    fn visibility_matches_a_brute_force_check() {
        let c = NominalConstellation::sps_24();
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(3);
        let settings = VisibilitySettings::new(10.0, 50e3).unwrap();
        let radius = BLOCKAGE_EARTH_RADIUS_M + 50e3;
        let (mut sats, mut seen) = (Vec::new(), Vec::new());
        let mut checked = 0;
        for _ in 0..200 {
            c.positions_gcrf(rng.random_range(0.0..1e7), &mut sats);
            let dir = Vec3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            )
            .normalize();
            let rcv = dir * (BLOCKAGE_EARTH_RADIUS_M + 650e3);
            // Boresight within 60 deg of zenith.
            let tilt = Vec3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            );
            let bore = (dir + tilt * 0.6).normalize();
            satellites_in_view(&rcv, &bore, &sats, &settings, &mut seen);
            for (k, sat) in sats.iter().enumerate() {
                let los = sat - rcv;
                let elev = (los.dot(&bore) / los.norm()).asin();
                let brute = elev >= 10f64.to_radians() && brute_clear(&rcv, sat, radius);
                assert_eq!(seen.contains(&k), brute, "sat {k}");
                checked += 1;
            }
        }
        assert_eq!(checked, 200 * 24);
    }

    #[test]
    fn a_leo_zenith_antenna_sees_below_the_local_horizontal() {
        // From 650 km the limb is 25.4 deg below the local horizontal (cos = R / (R + h)).
        let r = BLOCKAGE_EARTH_RADIUS_M;
        let rcv = Vec3::new(r + 650e3, 0.0, 0.0);
        let dip = (r / (r + 650e3)).acos();
        let at =
            |angle_below: f64| rcv + Vec3::new(-angle_below.sin(), angle_below.cos(), 0.0) * 2.0e7;
        assert!(line_of_sight_clear(&rcv, &at(dip - 0.01), r));
        assert!(!line_of_sight_clear(&rcv, &at(dip + 0.01), r));
    }

    #[test]
    fn common_view_is_the_intersection() {
        let mut out = Vec::new();
        common_view(&[1, 3, 4, 8, 9], &[0, 3, 8, 10], &mut out);
        assert_eq!(out, vec![3, 8]);
    }

    #[test]
    fn mask_outside_its_range_is_refused() {
        let e = VisibilitySettings::new(95.0, 50e3).unwrap_err();
        assert!(e.to_string().contains("gnss.mask_angle_deg"));
        assert!(VisibilitySettings::new(-1.0, 50e3).is_err());
        assert!(VisibilitySettings::new(f64::NAN, 50e3).is_err());
    }
}
