use super::*;
use crate::astro::constants::EARTH_ROTATION_RATE_RAD_S;
use crate::dynamics::uniform_rotation_environment::UniformRotationEnvironment;
use crate::dynamics::validation_csv::rows;

fn world(angle0_rad: f64) -> UniformRotationEnvironment {
    UniformRotationEnvironment::validation_world(angle0_rad)
}

fn cannonball(area_m2: f64, cr: f64, cd: f64) -> TruthForceConfig {
    TruthForceConfig {
        gravity_degree: 0,
        gravity_order: 0,
        sun: false,
        moon: false,
        drag: DragModel::None,
        srp: false,
        shadow: false,
        area: AreaModel::Cannonball { area_m2 },
        surface: SurfaceCoefficients::cannonball(cd, cr),
    }
}

fn body(mass_kg: f64) -> SpacecraftBody {
    SpacecraftBody {
        mass_kg,
        body_from_gcrf: Mat3::identity(),
    }
}

#[test]
fn val_cannonball_srp_and_drag_match_brahe() {
    let mut cfg = cannonball(0.04, 1.3, 2.2);
    cfg.srp = true;
    let forces = TruthForces::build(cfg).unwrap();
    let env = world(0.0).at(0.0);
    let rows = rows("forces/srp_drag_accel.csv");
    assert!(rows.len() >= 6);
    for v in rows {
        let r = Vec3::new(v[0], v[1], v[2]);
        let vel = Vec3::new(v[3], v[4], v[5]);
        let env = Environment {
            sun_pos_gcrf_m: Vec3::new(v[6], v[7], v[8]),
            ..env
        };
        let srp = forces.srp_accel(&env, &r, &body(6.5));
        let srp_ref = Vec3::new(v[10], v[11], v[12]);
        assert!(
            (srp - srp_ref).norm() < 1e-12 * srp_ref.norm(),
            "{srp} vs {srp_ref}"
        );
        // Drag at the stored density: rho enters linearly, so scale our unit-density drag.
        let exp = TruthForces {
            atmosphere_table: Atmosphere::Exponential {
                rho0: v[9],
                h0_m: 0.0,
                scale_m: f64::INFINITY,
            },
            config: TruthForceConfig {
                drag: DragModel::ExponentialTable,
                ..forces.config.clone()
            },
            ..forces.clone()
        };
        let drag = exp.drag_accel(&env, &r, &vel, &body(6.5));
        let drag_ref = Vec3::new(v[13], v[14], v[15]);
        assert!(
            (drag - drag_ref).norm() < 1e-12 * drag_ref.norm(),
            "{drag} vs {drag_ref}"
        );
    }
}

#[test]
fn gravity_turns_with_the_earth() {
    // The field evaluated at the same Earth-fixed point must give the same Earth-fixed
    // acceleration whatever the rotation angle.
    let forces = TruthForces::build(TruthForceConfig {
        gravity_degree: 20,
        gravity_order: 20,
        ..cannonball(0.04, 1.0, 2.2)
    })
    .unwrap();
    let r_itrf = Vec3::new(4.1e6, -3.3e6, 4.4e6);
    let a_itrf = forces.field.accel_body(&r_itrf);
    for th in [0.0, 1.0, -2.5] {
        let env = world(th).at(0.0);
        let r_gcrf = env.itrf_from_gcrf.transpose() * r_itrf;
        let back = env.itrf_from_gcrf * forces.gravity_accel(&env, &r_gcrf);
        assert!((back - a_itrf).norm() < 1e-15 * a_itrf.norm());
    }
}

#[test]
fn face_on_cube_drag_equals_a_cannonball_of_one_face_and_scales_with_mass() {
    let env = world(0.0).at(0.0);
    let r = Vec3::new(6.9e6, 0.0, 0.0);
    // Velocity chosen so the flow relative to the rotating air is exactly along +y.
    let v = Vec3::new(0.0, 7600.0 + EARTH_ROTATION_RATE_RAD_S * r.x, 0.0);
    let mut cube_cfg = TruthForceConfig::high_fidelity_cube(0.2).unwrap();
    cube_cfg.gravity_degree = 0;
    cube_cfg.gravity_order = 0;
    let cube = TruthForces::build(cube_cfg.clone()).unwrap();
    let ball = TruthForces::build(TruthForceConfig {
        area: AreaModel::Cannonball { area_m2: 0.04 },
        ..cube_cfg
    })
    .unwrap();
    let (a_cube, a_ball) = (
        cube.drag_accel(&env, &r, &v, &body(6.5)),
        ball.drag_accel(&env, &r, &v, &body(6.5)),
    );
    assert!(a_ball.norm() > 0.0 && (a_cube - a_ball).norm() < 1e-15 * a_ball.norm());
    // Turned 45 deg about z the cube shows sqrt(2) faces to the flow.
    let turned = SpacecraftBody {
        mass_kg: 6.5,
        body_from_gcrf: nalgebra::Rotation3::from_axis_angle(
            &Vec3::z_axis(),
            0.25 * std::f64::consts::PI,
        )
        .into_inner(),
    };
    let ratio = cube.drag_accel(&env, &r, &v, &turned).norm() / a_ball.norm();
    assert!((ratio - 2f64.sqrt()).abs() < 1e-12, "{ratio}");
    // Lighter deputy (propellant spent): acceleration scales as 1/m.
    let lighter = cube.drag_accel(&env, &r, &v, &body(6.0)).norm() / a_cube.norm();
    assert!((lighter - 6.5 / 6.0).abs() < 1e-12);
}

#[test]
fn srp_vanishes_in_umbra_and_bad_settings_are_refused() {
    let mut cfg = cannonball(0.04, 1.3, 2.2);
    cfg.srp = true;
    cfg.shadow = true;
    let forces = TruthForces::build(cfg.clone()).unwrap();
    let env = world(0.0).at(0.0);
    let behind = -env.sun_pos_gcrf_m.normalize() * 7.0e6;
    assert_eq!(forces.srp_accel(&env, &behind, &body(6.5)), Vec3::zeros());
    let e = TruthForces::build(TruthForceConfig {
        gravity_degree: 90,
        ..cfg.clone()
    })
    .unwrap_err();
    assert!(e.to_string().contains("gravity_degree"), "{e}");
    let e = TruthForces::build(TruthForceConfig {
        drag: DragModel::HarrisPriester { exponent: 1.0 },
        ..cfg
    })
    .unwrap_err();
    assert!(e.to_string().contains("harris_priester_exponent"), "{e}");
}

/// At the state a sample was taken from, the multirate acceleration (closed-form zonals +
/// sampled slow parts + facets' response) is the full truth's, to rounding: the split
/// loses nothing, whatever the attitude.
#[test]
fn multirate_split_reproduces_the_full_truth_at_the_sample() {
    use crate::dynamics::UniformRotationEnvironment;
    use crate::environment::EnvironmentProvider;
    let forces = TruthForces::build(TruthForceConfig::high_fidelity_cube(0.2).unwrap()).unwrap();
    let env = UniformRotationEnvironment::validation_world(0.7).at(100.0);
    let att = *nalgebra::Rotation3::from_euler_angles(0.3, -0.5, 1.1).matrix();
    let sc = SpacecraftBody {
        mass_kg: 6.1,
        body_from_gcrf: att,
    };
    for x in [
        State6::new(6.9e6, 1.0e5, 2.0e5, 10.0, 7.5e3, 1.0e3),
        State6::new(-1.0e6, 6.6e6, -1.5e6, -7.0e3, -1.0e3, 2.0e3),
    ] {
        let r = Vec3::new(x[0], x[1], x[2]);
        let v = Vec3::new(x[3], x[4], x[5]);
        let exact = forces.accel(&env, &r, &v, &sc);
        let slow = forces.slow_sample(&env, &x);
        let surface = forces.step_surface(&sc, &slow);
        let split = forces.accel_from_sample(&env, &r, &v, &sc, &slow, &surface);
        assert!((split - exact).norm() < 1e-14, "{split} vs {exact}");
    }
}
