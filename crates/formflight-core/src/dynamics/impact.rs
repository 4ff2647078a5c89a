//! One impact rule for every simulation: a body whose distance from the Earth's centre
//! falls below the reference (equatorial) radius less `IMPACT_FLOOR_DEPTH_M` has hit the
//! Earth and the run stops there.
//!
//! The floor lies 30 km below the equatorial radius because the polar radius is 21.4 km
//! shorter: a floor at the equatorial radius would declare a satellite over the poles
//! crashed while it still flies above the surface.

use super::Gravity;
use crate::error::{FfError, FfResult};
use crate::{State6, Vec3};

/// Depth of the impact floor below the reference radius [m].
pub const IMPACT_FLOOR_DEPTH_M: f64 = 30e3;

/// Distance from the Earth's centre below which a body has hit the Earth [m].
pub fn impact_floor_m(gravity: &Gravity) -> f64 {
    gravity.radius_m - IMPACT_FLOOR_DEPTH_M
}

/// `FfError::Impact` if `state` lies below the impact floor at `t_s`.
pub fn check_impact(body: &str, t_s: f64, state: &State6, gravity: &Gravity) -> FfResult<()> {
    let r = Vec3::new(state[0], state[1], state[2]).norm();
    if r < impact_floor_m(gravity) {
        return Err(FfError::Impact {
            t_s,
            body: body.to_string(),
            radius_m: r,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floor_lies_below_the_polar_radius() {
        // WGS-84 polar radius 6356752.3 m: the floor must be below it, the equatorial
        // radius above it.
        let g = Gravity::point_mass();
        assert!(impact_floor_m(&g) < 6_356_752.3);
        let s = |r: f64| State6::new(0.0, 0.0, r, 7.5e3, 0.0, 0.0);
        assert!(check_impact("x", 1.0, &s(6_356_752.3), &g).is_ok());
        match check_impact("sat", 2.0, &s(6.3e6), &g) {
            Err(FfError::Impact {
                t_s,
                body,
                radius_m,
            }) => {
                assert_eq!((t_s, body.as_str(), radius_m), (2.0, "sat", 6.3e6))
            }
            other => panic!("{other:?}"),
        }
    }
}
