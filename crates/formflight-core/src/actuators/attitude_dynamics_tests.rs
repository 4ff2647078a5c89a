use super::*;
use crate::actuators::attitude::angle_between;
use crate::nav::antenna_lock::antenna_off_zenith_rad;
use crate::rng::stream;

/// A 7 kg, 20 cm cube: J = m a^2 / 6 = 0.0467 kg m^2 about every axis.
pub(crate) fn settings() -> AttitudeDynamicsSettings {
    AttitudeDynamicsSettings {
        inertia_kg_m2: Mat3::identity() * (7.0 * 0.2 * 0.2 / 6.0),
        wheel_torque_max_n_m: 2e-3,
        wheel_momentum_max_n_m_s: 30e-3,
        rate_max_rad_s: 3f64.to_radians(),
        bandwidth_rad_s: 0.5,
        control_period_s: 0.5,
        knowledge_sigma_rad: 0.0,
        knowledge_tau_s: 600.0,
    }
}

fn zenith() -> Vec3 {
    Vec3::new(7.0e6, 0.0, 0.0)
}

#[test]
fn free_body_conserves_momentum_and_energy() {
    // Asymmetric body spinning about an intermediate axis plus a wobble, no torque: the
    // inertial angular momentum and the kinetic energy are constants of the motion.
    let mut s = settings();
    s.inertia_kg_m2 = Mat3::new(0.05, 0.002, 0.0, 0.002, 0.04, 0.001, 0.0, 0.001, 0.03);
    let mut a = RigidBodyAttitude::new(s, &Vec3::y(), &zenith(), stream(1, 0, 9)).unwrap();
    a.rate_body_rad_s = Vec3::new(0.01, 0.3, 0.02);
    let (h0, e0) = (a.angular_momentum_eci(), energy(&a));
    for _ in 0..2000 {
        a.rk4(0.05, &Vec3::zeros());
    }
    let (h1, e1) = (a.angular_momentum_eci(), energy(&a));
    assert!((h1 - h0).norm() / h0.norm() < 1e-9, "{h0} {h1}");
    assert!((e1 - e0).abs() / e0 < 1e-9, "{e0} {e1}");
    assert!((a.q_eci_from_body.norm() - 1.0).abs() < 1e-12);
}

fn energy(a: &RigidBodyAttitude) -> f64 {
    let w = a.rate_body_rad_s;
    0.5 * w.dot(&(a.settings.inertia_kg_m2 * w))
}

#[test]
fn wheel_torque_is_internal() {
    // The wheels trade momentum with the body: the total stays what it was, up to the
    // integrator's truncation, which falls as the fourth power of the step.
    let drift = |h: f64| {
        let mut a =
            RigidBodyAttitude::new(settings(), &Vec3::y(), &zenith(), stream(1, 0, 9)).unwrap();
        a.rate_body_rad_s = Vec3::new(0.0, 0.0, 0.05);
        let h0 = a.angular_momentum_eci();
        for _ in 0..(20.0 / h) as usize {
            a.rk4(h, &Vec3::new(1e-3, -5e-4, 2e-4));
        }
        assert!(a.wheel_momentum_body.norm() > 1e-2);
        (a.angular_momentum_eci() - h0).norm() / h0.norm()
    };
    let (coarse, fine) = (drift(0.05), drift(0.025));
    assert!(coarse < 1e-8, "{coarse}");
    assert!(coarse / fine > 12.0, "{coarse} {fine}");
}

#[test]
fn slew_of_90_deg_at_the_rate_limit_then_settles() {
    // Rest to rest: about 90 deg / 3 deg/s = 30 s at the rate limit, then the critically
    // damped approach; never faster than the limit.
    let mut a = RigidBodyAttitude::new(settings(), &Vec3::y(), &zenith(), stream(1, 0, 9)).unwrap();
    let target = Vec3::z();
    let (mut t, mut t_within_2deg, mut peak_rate) = (0.0, f64::NAN, 0.0_f64);
    while t < 80.0 {
        a.advance(0.5, &target, &zenith());
        t += 0.5;
        peak_rate = peak_rate.max(a.rate_body_rad_s.norm());
        if t_within_2deg.is_nan() && angle_between(&a.axis_eci(), &target) < 2f64.to_radians() {
            t_within_2deg = t;
        }
    }
    assert!(
        peak_rate <= 3f64.to_radians() * 1.01,
        "{}",
        peak_rate.to_degrees()
    );
    assert!((30.0..=40.0).contains(&t_within_2deg), "{t_within_2deg}");
    assert!(angle_between(&a.axis_eci(), &target) < 1e-3f64.to_radians());
    assert!(a.rate_body_rad_s.norm() < 1e-6);
}

#[test]
fn commanded_roll_puts_the_antenna_nearest_the_zenith() {
    // The settled antenna's angle off the zenith is the geometry model's asin(|a . z|).
    let z = zenith();
    for deg in [0.0_f64, 20.0, 55.0, 89.0] {
        let th = deg.to_radians();
        let axis = Vec3::new(th.sin(), th.cos() * 0.6, th.cos() * 0.8);
        let q = target_attitude(&axis, &z, None);
        let ant = q * Vec3::z();
        assert!(angle_between(&(q * Vec3::x()), &axis) < 1e-12);
        let got = angle_between(&ant, &z);
        assert!(
            (got - antenna_off_zenith_rad(&axis, &z)).abs() < 1e-9,
            "{deg}"
        );
    }
}

#[test]
fn knowledge_error_is_a_gauss_markov_process() {
    // Stationary variance sigma^2 and autocorrelation exp(-lag / tau), over 2e4 samples.
    let mut s = settings();
    s.knowledge_sigma_rad = 0.01;
    s.knowledge_tau_s = 20.0;
    let mut a = RigidBodyAttitude::new(s, &Vec3::y(), &zenith(), stream(4, 0, 9)).unwrap();
    let n = 20_000;
    let mut x = Vec::with_capacity(n);
    for _ in 0..n {
        a.advance(1.0, &Vec3::y(), &zenith());
        x.push(a.knowledge_error_body[0]);
    }
    let var = x.iter().map(|v| v * v).sum::<f64>() / n as f64;
    assert!((var.sqrt() / 0.01 - 1.0).abs() < 0.1, "{}", var.sqrt());
    let lag = 20;
    let cov = (0..n - lag).map(|k| x[k] * x[k + lag]).sum::<f64>() / (n - lag) as f64;
    assert!((cov / var - (-1.0f64).exp()).abs() < 0.1, "{}", cov / var);
    // The controller points the estimate: with a knowledge error that holds still, the
    // settled true axis is off the target by its part across the axis.
    let mut s = settings();
    s.knowledge_sigma_rad = 0.01;
    s.knowledge_tau_s = 1e12;
    let mut a = RigidBodyAttitude::new(s, &Vec3::y(), &zenith(), stream(5, 0, 9)).unwrap();
    for _ in 0..60 {
        a.advance(1.0, &Vec3::y(), &zenith());
    }
    let err = angle_between(&a.axis_eci(), &Vec3::y());
    let k = a.knowledge_error_body;
    let expect = (k[1] * k[1] + k[2] * k[2]).sqrt();
    assert!((err - expect).abs() < 1e-3 * expect, "{err} {expect}");
}

#[test]
fn bad_settings_name_their_field() {
    type Spoil = fn(&mut AttitudeDynamicsSettings);
    let cases: [(Spoil, &str); 5] = [
        (
            |s| s.bandwidth_rad_s = 1.2,
            "attitude.dynamics.bandwidth_rad_s",
        ),
        (
            |s| s.inertia_kg_m2[(2, 2)] = -0.01,
            "attitude.dynamics.inertia_kg_m2",
        ),
        (
            |s| s.inertia_kg_m2[(0, 1)] = 0.01,
            "attitude.dynamics.inertia_kg_m2",
        ),
        (
            |s| s.wheel_torque_max_n_m = 0.0,
            "attitude.dynamics.wheel_torque_max_n_m",
        ),
        (
            |s| s.wheel_momentum_max_n_m_s = -1.0,
            "attitude.dynamics.wheel_momentum_max_n_m_s",
        ),
    ];
    for (f, field) in cases {
        let mut s = settings();
        f(&mut s);
        let e = s.validate().unwrap_err().to_string();
        assert!(e.contains(field), "{e}");
    }
}

#[test]
fn a_full_wheel_stops_taking_momentum_and_nothing_is_created() {
    // Wheels nearly full along the slew's axis: the controller may not drive them past
    // their limit, and the body's and wheels' total momentum stays what it was.
    let mut s = settings();
    s.wheel_momentum_max_n_m_s = 2.5e-3;
    let mut a = RigidBodyAttitude::new(s, &Vec3::y(), &zenith(), stream(1, 0, 9)).unwrap();
    a.wheel_momentum_body = Vec3::new(0.0, 0.0, -2.4e-3);
    let h0 = a.angular_momentum_eci();
    let mut peak = 0.0_f64;
    for _ in 0..120 {
        a.advance(0.5, &Vec3::new(1.0, 1.0, 0.0), &zenith());
        peak = peak.max(a.wheel_momentum_body.abs().max());
    }
    assert!(peak <= 2.5e-3 * (1.0 + 1e-9), "{peak}");
    let dh = (a.angular_momentum_eci() - h0).norm() / h0.norm();
    assert!(dh < 1e-8, "{dh}");
}

#[test]
fn an_external_torque_held_by_the_controller_goes_into_the_wheels() {
    // The nozzles' torque about the centre of mass is the only external torque: the total
    // angular momentum grows by its time integral (dH/dt = tau, inertial), and with the
    // attitude held the body stays near rest, so the wheels take it all.
    let mut a = RigidBodyAttitude::new(settings(), &Vec3::y(), &zenith(), stream(1, 0, 9)).unwrap();
    let tau = Vec3::new(2e-6, -5e-6, 1e-6);
    a.external_torque_body_n_m = tau;
    let q0 = a.q_eci_from_body;
    let h0 = a.angular_momentum_eci();
    let t_s = 600.0;
    for _ in 0..60 {
        a.advance(10.0, &Vec3::y(), &zenith());
    }
    let gained = a.angular_momentum_eci() - h0;
    let want = q0 * (tau * t_s);
    assert!(
        (gained - want).norm() / want.norm() < 1e-3,
        "{gained} {want}"
    );
    assert!((a.wheel_momentum_body - tau * t_s).norm() / (tau * t_s).norm() < 1e-2);
    // The steady pointing error of a PD loop under a constant torque stays small.
    assert!(angle_between(&a.axis_eci(), &Vec3::y()) < 1e-3);
}

#[test]
fn tip_off_rates_are_damped_into_the_wheels() {
    // No external torque: the body's momentum J w0 after the springs ends in the wheels
    // once the controller has brought the body back to rest on its target (|h| = |J w0|,
    // the total being conserved), within the wheel torque limit's time.
    let mut a = RigidBodyAttitude::new(settings(), &Vec3::y(), &zenith(), stream(1, 0, 9)).unwrap();
    let w0 = Vec3::new(2.0, -3.0, 1.5).map(f64::to_radians);
    a.rate_body_rad_s = w0;
    let h0 = a.angular_momentum_eci();
    let j = a.settings.inertia_kg_m2;
    for _ in 0..12 {
        a.advance(10.0, &Vec3::y(), &zenith());
    }
    assert!((a.angular_momentum_eci() - h0).norm() / h0.norm() < 1e-6);
    assert!(
        a.rate_body_rad_s.norm() < 1e-4,
        "{}",
        a.rate_body_rad_s.norm()
    );
    assert!((a.wheel_momentum_body.norm() / (j * w0).norm() - 1.0).abs() < 1e-3);
    assert!(angle_between(&a.axis_eci(), &Vec3::y()) < 1e-3);
}
