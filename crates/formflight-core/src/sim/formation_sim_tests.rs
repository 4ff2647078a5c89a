//! Tests of the formation simulation (kept beside it, out of its file).

use super::*;
use crate::actuators::{PwmSettings, ThrusterSettings};
use crate::astro::kepler::KeplerElements;
use crate::control::Lqr;
use crate::dynamics::{ForceModel, Gravity};

pub(in crate::sim) fn config() -> FormationConfig {
    let fm = ForceModel::new(Gravity::egm2008(2).unwrap(), None);
    FormationConfig {
        truth_model: fm.clone(),
        truth_world: None,
        onboard_model: fm,
        step_s: 1.0,
        gnc_period_s: 5.0,
        prediction_step_s: 25.0,
        pwm: PwmSettings {
            period_s: 65.0,
            thrust_window_s: 15.0,
            min_on_time_s: 0.0,
        },
        thruster: ThrusterSettings {
            thrust_n: 0.005,
            isp_s: 35.0,
            wet_mass_kg: 7.0,
            propellant_kg: 0.28,
            magnitude_sigma: 0.0,
            direction_sigma_rad: 0.0,
        },
        slew_rate_rad_s: 0.05,
        firing_tolerance_rad: 2f64.to_radians(),
        initial_axis_hill: Vec3::new(-1.0, 0.0, 0.0),
        attitude_dynamics: None,
        attitude_prediction: true,
        lqr: Lqr::from_row_major(&[0.0; 18]).unwrap(),
        record_period_s: 5.0,
        seed: 1,
        run: 0,
    }
}

/// A chief on a suborbital trajectory stops the run with an impact error at the time
/// it crosses the surface, and the records up to then are kept.
#[test]
fn impact_stops_the_run_and_keeps_the_records() {
    let g = Gravity::egm2008(2).unwrap();
    // Perigee 100 km below the floor: a = R + 50 km, e such that rp = R - 130 km.
    let ra = g.radius_m + 200e3;
    let rp = g.radius_m - 130e3;
    let el = KeplerElements {
        a_m: 0.5 * (ra + rp),
        e: (ra - rp) / (ra + rp),
        inc: 0.5,
        raan: 0.0,
        argp: 0.0,
        nu: std::f64::consts::PI,
    };
    let c0 = el.to_cartesian(g.mu);
    let mut sim = FormationSim::new(config(), c0, c0).unwrap();
    let err = sim.coast(4000.0).unwrap_err();
    match err {
        FfError::Impact { t_s, radius_m, .. } => {
            assert!(
                radius_m < impact_floor_radius_m(&sim.cfg.truth_model)
                    && t_s > 100.0
                    && t_s < 4000.0,
                "{t_s} {radius_m}"
            );
            assert!(sim.history.len() as f64 >= (t_s / 5.0).floor());
        }
        other => panic!("expected an impact, got {other:?}"),
    }
}
