//! The rule every truth step checks: a run stops, typed and with its time, as soon as a
//! body's state leaves what the models describe (docs/models/resource_limits.md, "Stops").
//!
//! In order: a non-finite state; a body below the impact floor; with drag on, a body below
//! [`REENTRY_ALTITUDE_M`] (re-entered); a state no longer on a bound Earth orbit (specific
//! two-body energy >= 0, or farther than [`MAX_ORBIT_RADIUS_M`]).

use crate::dynamics::{DragModel, ForceModel, TruthWorld};
use crate::error::{FfError, FfResult};
use crate::propagation::impact_floor_radius_m;
use crate::State6;

/// Altitude above the gravity model's equatorial radius below which a body under drag has
/// re-entered [m]. 100 km is the lowest perigee the checker accepts for the chief and the
/// foot of the Harris-Priester table; lower, a spacecraft decays within a revolution and
/// its drag time scale falls below the integration step (RK4 then diverges instead of
/// decaying: a 160 km orbit at B = 1 kg/m^2 reached |r| ~ 1e17 m from 3 km altitude).
pub const REENTRY_ALTITUDE_M: f64 = 100e3;

/// Largest distance from the Earth's centre a state may reach [m]: 1e9 m, 2.6 times the
/// Moon's distance. The Earth-centred truth models describe nothing farther out, and no
/// formation in low Earth orbit gets there except through a numerical blow-up.
pub const MAX_ORBIT_RADIUS_M: f64 = 1.0e9;

/// The stop rule of one force model, built once per run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StopRule {
    floor_m: f64,
    /// Equatorial radius the re-entry altitude is measured from [m].
    radius_m: f64,
    /// Drag on: below the re-entry altitude the run stops (without, an orbit may dip).
    drag: bool,
    mu: f64,
}

impl StopRule {
    /// The rule of `fm`; `drag` says whether the run's truth has an atmosphere (a truth
    /// world may add one that `fm` does not carry).
    pub fn new(fm: &ForceModel, drag: bool) -> Self {
        StopRule {
            floor_m: impact_floor_radius_m(fm),
            radius_m: fm.gravity.radius_m,
            drag,
            mu: fm.gravity.mu,
        }
    }

    /// The rule of `fm` with its own drag setting.
    pub fn of(fm: &ForceModel) -> Self {
        Self::new(fm, fm.drag.is_some())
    }

    /// The rule of a formation's truth: the truth world's atmosphere when it has one (it
    /// then steps the bodies, not `fm`), else `fm`'s.
    pub fn of_truth(fm: &ForceModel, world: Option<&TruthWorld>) -> Self {
        let drag = match world {
            Some(w) => w.forces.config.drag != DragModel::None,
            None => fm.drag.is_some(),
        };
        Self::new(fm, drag)
    }

    /// `Ok` while `x` (of `body`, at `t_s`) is a state the models describe, else the stop.
    pub fn check(&self, body: &str, t_s: f64, x: &State6) -> FfResult<()> {
        if !x.iter().all(|v| v.is_finite()) {
            return Err(FfError::NumericalBlowup {
                t_s,
                state: format!("{body}: {:?}", x.as_slice()),
            });
        }
        let r = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
        if r < self.floor_m {
            return Err(FfError::Impact {
                t_s,
                body: body.into(),
                radius_m: r,
            });
        }
        let altitude_m = r - self.radius_m;
        if self.drag && altitude_m < REENTRY_ALTITUDE_M {
            return Err(FfError::Stopped {
                t_s,
                body: body.into(),
                reason: "re-entered".into(),
                detail: format!(
                    "altitude {:.1} km, below {:.0} km with drag on",
                    altitude_m / 1e3,
                    REENTRY_ALTITUDE_M / 1e3
                ),
            });
        }
        let v2 = x[3] * x[3] + x[4] * x[4] + x[5] * x[5];
        let energy = 0.5 * v2 - self.mu / r;
        if energy >= 0.0 || r > MAX_ORBIT_RADIUS_M {
            return Err(FfError::Stopped {
                t_s,
                body: body.into(),
                reason: "left every bound Earth orbit".into(),
                detail: format!(
                    "|r| = {r:.4e} m, |v| = {:.4e} m/s, specific energy {energy:.4e} J/kg \
                     (allowed: energy < 0 and |r| <= {MAX_ORBIT_RADIUS_M:.0e} m)",
                    v2.sqrt()
                ),
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::kepler::KeplerElements;
    use crate::dynamics::{Atmosphere, Drag, Gravity};

    fn leo(g: &Gravity, alt_m: f64) -> State6 {
        KeplerElements {
            a_m: g.radius_m + alt_m,
            e: 0.0,
            inc: 1.0,
            raan: 0.2,
            argp: 0.0,
            nu: 0.4,
        }
        .to_cartesian(g.mu)
    }

    #[test]
    fn circular_orbit_passes_and_escape_speed_stops() {
        let g = Gravity::egm2008(2).unwrap();
        let rule = StopRule::of(&ForceModel::new(g.clone(), None));
        let mut x = leo(&g, 500e3);
        assert!(rule.check("chief", 1.0, &x).is_ok());
        // sqrt(2) times the circular speed is the escape speed: energy exactly 0.
        let k = 2f64.sqrt() * (1.0 + 1e-12);
        for c in 3..6 {
            x[c] *= k;
        }
        match rule.check("chief", 7.0, &x).unwrap_err() {
            FfError::Stopped {
                t_s, body, reason, ..
            } => {
                assert_eq!((t_s, body.as_str()), (7.0, "chief"));
                assert!(reason.contains("bound"), "{reason}");
            }
            e => panic!("{e}"),
        }
    }

    #[test]
    fn reentry_altitude_applies_only_with_drag() {
        let g = Gravity::egm2008(2).unwrap();
        let drag = Drag::new(50.0, Atmosphere::Vallado, g.radius_m).unwrap();
        let x = leo(&g, 99e3);
        assert!(StopRule::of(&ForceModel::new(g.clone(), None))
            .check("deputy", 2.0, &x)
            .is_ok());
        let e = StopRule::of(&ForceModel::new(g.clone(), Some(drag)))
            .check("deputy", 2.0, &x)
            .unwrap_err();
        assert!(
            e.to_string()
                .starts_with("deputy re-entered at t = 2 s: altitude 99.0 km"),
            "{e}"
        );
    }

    #[test]
    fn far_and_non_finite_states_stop() {
        let g = Gravity::egm2008(2).unwrap();
        let rule = StopRule::of(&ForceModel::new(g, None));
        let mut far = State6::zeros();
        far[0] = 2.0 * MAX_ORBIT_RADIUS_M;
        assert!(matches!(
            rule.check("chief", 0.0, &far),
            Err(FfError::Stopped { .. })
        ));
        far[4] = f64::NAN;
        assert!(matches!(
            rule.check("chief", 0.0, &far),
            Err(FfError::NumericalBlowup { .. })
        ));
    }
}
