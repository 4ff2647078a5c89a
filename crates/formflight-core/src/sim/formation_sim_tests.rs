//! Tests of the formation simulation (kept beside it, out of its file).

use super::*;
use crate::actuators::{PwmSettings, ThrusterSettings};
use crate::astro::kepler::KeplerElements;
use crate::control::Lqr;
use crate::dynamics::{ForceModel, Gravity};

pub(crate) fn config() -> FormationConfig {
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
        thruster_set: None,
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

/// One 300 s along-track burn under the rigid body with the cruciform and a centre of mass
/// 3 mm off along body y: the body's total angular momentum (ECI) grows by the torque's
/// time integral, F c_y about body z held nearly fixed in inertial space (the burn turns
/// with the Hill frame by n t = 0.3 rad, so the integral is taken with that turn); off-
/// pulsing leaves none of it and delivers the same impulse.
#[test]
fn nozzle_torque_about_the_centre_of_mass_is_what_the_wheels_take() {
    use crate::actuators::thruster_set::{NozzleLayout, ThrusterSetSettings};
    let g = Gravity::egm2008(2).unwrap();
    let el = KeplerElements {
        a_m: g.radius_m + 650e3,
        e: 0.0,
        inc: 1.7,
        raan: 0.0,
        argp: 0.0,
        nu: 0.0,
    };
    let c0 = el.to_cartesian(g.mu);
    let (cy, t_burn) = (0.003, 300.0);
    let fly = |off_pulsing: bool| {
        let mut cfg = config();
        cfg.initial_axis_hill = Vec3::new(0.0, 1.0, 0.0);
        // The CanX-4&5 body and wheels of the rigid-body tests, perfect knowledge.
        cfg.attitude_dynamics = Some(crate::actuators::attitude_dynamics::tests::settings());
        cfg.thruster_set = Some(ThrusterSetSettings {
            layout: NozzleLayout::Cruciform,
            nozzle_arm_m: 0.07,
            face_offset_m: 0.1,
            com_offset_body_m: Vec3::new(0.0, cy, 0.0),
            bias_sigma_frac: 0.0,
            misalignment_sigma_rad: 0.0,
            impulse_bit_sigma_n_s: 0.0,
            off_pulsing,
            calibration_residual_frac: 1.0,
        });
        let mut sim = FormationSim::new(cfg, c0, c0).unwrap();
        let h0 = sim.body.as_ref().unwrap().angular_momentum_eci();
        let burn = PlannedBurn {
            start_s: 5.0,
            duration_s: t_burn,
            direction_hill: Vec3::new(0.0, 1.0, 0.0),
        };
        sim.run_maneuver(&[burn], 400.0).unwrap();
        let dh = sim.body.as_ref().unwrap().angular_momentum_eci() - h0;
        (dh, sim.thruster.dv_m_s)
    };
    let (dh, dv) = fly(false);
    // F c_y about body z; body z stays near the orbit normal-ish antenna direction, so
    // the magnitude is F c_y t scaled by the mean of cos over the 0.3 rad turn.
    let turn = 1.0715e-3 * t_burn;
    let want = 0.005 * cy * t_burn * (turn / 2.0).sin() / (turn / 2.0);
    assert!(
        (dh.norm() / want - 1.0).abs() < 0.02,
        "{} vs {want}",
        dh.norm()
    );
    let (dh_trim, dv_trim) = fly(true);
    assert!(dh_trim.norm() < 1e-3 * want, "{}", dh_trim.norm());
    // The stretched burn delivers the commanded impulse: F t / m to the rocket equation.
    assert!((dv_trim / dv - 1.0).abs() < 1e-3, "{dv_trim} {dv}");
}
