//! Initial states of a cluster: circular orbits through given positions, and chasers
//! placed at random around the lead from the run seed.

use crate::error::{require_finite, require_non_negative, require_positive, FfError, FfResult};
use crate::rng::{stream, Component};
use crate::{State6, Vec3};
use rand::RngExt;

/// A circular orbit through ECI position `r` [m] in the plane normal to `r x (normal x r)`,
/// i.e. velocity along normal x r, speed sqrt(mu / |r|).
pub fn circular_state(r: &Vec3, normal: &Vec3, mu: f64) -> FfResult<State6> {
    let dir = normal.cross(r);
    if dir.norm() < 1e-12 * r.norm() * normal.norm() || r.norm() == 0.0 {
        return Err(FfError::invalid(
            "position",
            format!("{r:?}"),
            "must not be parallel to the orbit normal",
        ));
    }
    let v = (mu / r.norm()).sqrt() * dir.normalize();
    Ok(State6::new(r.x, r.y, r.z, v.x, v.y, v.z))
}

/// `count` satellites placed uniformly in a ball (or, planar, a disk in the lead's orbit
/// plane) of `radius_m` around the lead, each at least `min_separation_m` from the lead
/// and from every other, each on a circular orbit through its position with velocity
/// along (lead orbit normal) x r. The lead is returned first.
pub fn random_starts(
    lead: &State6,
    count: usize,
    radius_m: f64,
    min_separation_m: f64,
    planar: bool,
    mu: f64,
    seed: u64,
) -> FfResult<Vec<State6>> {
    require_positive("radius_m", radius_m)?;
    require_non_negative("min_separation_m", min_separation_m)?;
    require_finite("lead", lead.as_slice())?;
    let r0 = Vec3::new(lead[0], lead[1], lead[2]);
    let v0 = Vec3::new(lead[3], lead[4], lead[5]);
    let hill_from_eci = crate::frames::hill_from_eci(lead);
    let eci_from_hill = hill_from_eci.transpose();
    let normal = r0.cross(&v0);
    let mut rng = stream(seed, 0, Component::InitialDispersion as u64);
    let mut rel: Vec<Vec3> = vec![Vec3::zeros()];
    let mut attempts = 0usize;
    while rel.len() < count + 1 {
        attempts += 1;
        if attempts > 200_000 {
            return Err(FfError::invalid(
                "min_separation_m",
                min_separation_m,
                &format!("too large to place {count} satellites {min_separation_m} m apart within {radius_m} m"),
            ));
        }
        let mut p = Vec3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        if planar {
            p.z = 0.0;
        }
        if p.norm() > 1.0 {
            continue;
        }
        p *= radius_m;
        if rel.iter().all(|q| (p - q).norm() >= min_separation_m) {
            rel.push(p);
        }
    }
    let mut out = vec![*lead];
    for p in rel.iter().skip(1) {
        out.push(circular_state(&(r0 + eci_from_hill * p), &normal, mu)?);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn random_starts_respect_bounds() {
        let mu = 3.986004415e14;
        let lead = circular_state(&Vec3::new(6.878e6, 0.0, 0.0), &Vec3::z(), mu).unwrap();
        let s = random_starts(&lead, 12, 50e3, 5e3, false, mu, 3).unwrap();
        assert_eq!(s.len(), 13);
        for (i, a) in s.iter().enumerate() {
            let ra = Vec3::new(a[0], a[1], a[2]);
            assert!((ra - Vec3::new(lead[0], lead[1], lead[2])).norm() <= 50e3 * (1.0 + 1e-12));
            // Circular: |v|^2 |r| = mu, and v perpendicular to r.
            let va = Vec3::new(a[3], a[4], a[5]);
            assert!((va.norm_squared() * ra.norm() / mu - 1.0).abs() < 1e-12);
            assert!(va.dot(&ra).abs() < 1e-9 * va.norm() * ra.norm());
            for b in s.iter().skip(i + 1) {
                assert!((ra - Vec3::new(b[0], b[1], b[2])).norm() >= 5e3);
            }
        }
        assert_eq!(
            s,
            random_starts(&lead, 12, 50e3, 5e3, false, mu, 3).unwrap()
        );
        assert!(random_starts(&lead, 50, 10e3, 9e3, false, mu, 3).is_err());
    }
}
