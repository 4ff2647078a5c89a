use super::*;
use rand::SeedableRng;
use rand_pcg::Pcg64Mcg;

fn settings(layout: NozzleLayout) -> ThrusterSetSettings {
    ThrusterSetSettings {
        layout,
        nozzle_arm_m: 0.07,
        face_offset_m: 0.1,
        com_offset_body_m: Vec3::zeros(),
        bias_sigma_frac: 0.0,
        misalignment_sigma_rad: 0.0,
        impulse_bit_sigma_n_s: 0.0,
        off_pulsing: true,
        calibration_residual_frac: 1.0,
    }
}

fn rng() -> Pcg64Mcg {
    Pcg64Mcg::seed_from_u64(7)
}

#[test]
fn single_nozzle_torque_is_the_lever_arm_cross_the_thrust() {
    let mut s = settings(NozzleLayout::Single);
    s.com_offset_body_m = Vec3::new(0.01, 0.002, -0.003);
    let f = ThrusterSet::new(s, &mut rng())
        .unwrap()
        .fire(0.005, 1.0, &mut rng());
    assert!((f.force_body - Vec3::x()).norm() < 1e-15);
    // (r - c) x x_hat = (0, r_z - c_z, -(r_y - c_y)) with the nozzle on the axis.
    assert!((f.torque_body_m - Vec3::new(0.0, 0.003, 0.002)).norm() < 1e-15);
}

#[test]
fn centred_cruciform_fires_all_four_with_no_torque() {
    let set = ThrusterSet::new(settings(NozzleLayout::Cruciform), &mut rng()).unwrap();
    assert_eq!(set.duties(), &[1.0; 4]);
    let f = set.fire(0.005, 1.0, &mut rng());
    assert!((f.force_body - Vec3::x()).norm() < 1e-15);
    assert!(f.torque_body_m.norm() < 1e-15);
}

#[test]
fn off_pulsing_meets_the_closed_form_trim_of_an_offset_centre_of_mass() {
    // Centre of mass c_y along +y (c_y <= arm / 3): both z nozzles and the +y nozzle fire
    // whole, the -y nozzle at (a - 3 c_y) / (a + c_y), which zeroes sum w (y_i - c_y).
    let (a, cy) = (0.07, 0.005);
    let mut s = settings(NozzleLayout::Cruciform);
    s.com_offset_body_m = Vec3::new(0.0, cy, 0.0);
    let set = ThrusterSet::new(s, &mut rng()).unwrap();
    let w_minus_y = (a - 3.0 * cy) / (a + cy);
    let want = [1.0, w_minus_y, 1.0, 1.0];
    for (got, w) in set.duties().iter().zip(want) {
        assert!((got - w).abs() < 1e-12, "{:?}", set.duties());
    }
    let f = set.fire(0.005, 1.0, &mut rng());
    assert!((f.force_body.x - (3.0 + w_minus_y) / 4.0).abs() < 1e-12);
    assert!(f.torque_body_m.norm() < 1e-15);
    // Untrimmed, the same offset leaves |torque| = c_y per newton.
    let mut u = settings(NozzleLayout::Cruciform);
    u.com_offset_body_m = Vec3::new(0.0, cy, 0.0);
    u.off_pulsing = false;
    let f = ThrusterSet::new(u, &mut rng())
        .unwrap()
        .fire(0.005, 1.0, &mut rng());
    assert!((f.torque_body_m - Vec3::new(0.0, 0.0, cy)).norm() < 1e-15);
}

#[test]
fn a_calibrated_set_trims_its_misalignment_and_bias_an_uncalibrated_one_does_not() {
    let mut s = settings(NozzleLayout::Cruciform);
    s.bias_sigma_frac = 0.05;
    s.misalignment_sigma_rad = 1f64.to_radians();
    s.com_offset_body_m = Vec3::new(0.0, 0.002, -0.001);
    s.calibration_residual_frac = 0.0;
    let f = ThrusterSet::new(s.clone(), &mut rng())
        .unwrap()
        .fire(0.005, 1.0, &mut rng());
    assert!(f.torque_body_m.y.abs() < 1e-15 && f.torque_body_m.z.abs() < 1e-15);
    assert!((f.force_body - f.known_force_body).norm() < 1e-15);
    s.calibration_residual_frac = 1.0;
    let f = ThrusterSet::new(s, &mut rng())
        .unwrap()
        .fire(0.005, 1.0, &mut rng());
    // Same draws: a misalignment of 1 deg at 0.1 m and 5 % bias at 0.07 m leave mm-size
    // lever arms; the flight software expects nominal nozzles.
    let t = f.torque_body_m;
    assert!(t.y.abs().max(t.z.abs()) > 1e-4, "{t:?}");
    assert!((f.known_force_body.normalize() - Vec3::x()).norm() < 1e-15);
}

#[test]
fn biases_are_drawn_with_their_sigma() {
    let mut s = settings(NozzleLayout::Cruciform);
    s.bias_sigma_frac = 0.03;
    s.off_pulsing = false;
    let mut r = rng();
    let n = 4000;
    let mut sum2 = 0.0;
    for _ in 0..n {
        let set = ThrusterSet::new(s.clone(), &mut r).unwrap();
        for nz in &set.truth {
            sum2 += (nz.share * 4.0 - 1.0).powi(2);
        }
    }
    let sd = (sum2 / (4 * n) as f64).sqrt();
    // 16,000 samples: the sample sd lies within 2 % of sigma with > 99.9 % probability.
    assert!((sd / 0.03 - 1.0).abs() < 0.02, "{sd}");
}

#[test]
fn impulse_bit_error_grows_as_one_over_the_on_time() {
    let mut s = settings(NozzleLayout::Cruciform);
    s.impulse_bit_sigma_n_s = 2.5e-5;
    let set = ThrusterSet::new(s, &mut rng()).unwrap();
    let mut r = rng();
    for on_time in [0.1, 1.0, 10.0] {
        let n = 20000;
        let mut sum2 = 0.0;
        for _ in 0..n {
            sum2 += set.fire(0.005, on_time, &mut r).impulse_bit_frac.powi(2);
        }
        // Four independent nozzle errors: sigma sqrt(4) / (F t).
        let want = 2.5e-5 * 2.0 / (0.005 * on_time);
        let sd = (sum2 / n as f64).sqrt();
        assert!((sd / want - 1.0).abs() < 0.03, "{on_time}: {sd} vs {want}");
    }
}

#[test]
fn bad_settings_are_refused_by_key() {
    let mut s = settings(NozzleLayout::Cruciform);
    s.com_offset_body_m = Vec3::new(0.0, 0.05, 0.03);
    let e = ThrusterSet::new(s, &mut rng()).unwrap_err().to_string();
    assert!(e.contains("thruster.nozzles.com_offset_body_m"), "{e}");
    let mut s = settings(NozzleLayout::Cruciform);
    s.calibration_residual_frac = 1.5;
    let e = ThrusterSet::new(s, &mut rng()).unwrap_err().to_string();
    assert!(
        e.contains("thruster.nozzles.calibration_residual_frac"),
        "{e}"
    );
    let mut s = settings(NozzleLayout::Cruciform);
    s.nozzle_arm_m = 0.0;
    let e = ThrusterSet::new(s, &mut rng()).unwrap_err().to_string();
    assert!(e.contains("thruster.nozzles.arm_m"), "{e}");
}
