//! Tests of the fuel-aware planner (a child module: it reaches the private helpers).

use super::*;

const MU: f64 = 3.986004415e14;

#[test]
fn orbit_fit_recovers_the_orbit_from_positions_only() {
    // Closed-form truth: five positions of a known ellipse (Kepler propagation) and
    // a first guess 5 m/s and 1 km off; the fit must return the state at t_ref.
    let truth = State6::new(6.9e6, 1.0e5, 2.0e4, -100.0, 7.6e3, 300.0);
    let samples: Vec<(f64, Vec3)> = (0..5)
        .map(|k| {
            let t = -30.0 * k as f64;
            (
                t,
                pos(&super::super::two_body::propagate_kepler(&truth, t, MU).unwrap()),
            )
        })
        .collect();
    let guess = truth + State6::new(1e3, -500.0, 200.0, 5.0, -3.0, 2.0);
    let model = OnboardModel::TwoBody { mu: MU };
    let fit = fit_orbit(&samples, 0.0, &guess, &model).unwrap();
    assert!(
        (pos(&fit) - pos(&truth)).norm() < 1e-3,
        "{}",
        (fit - truth).norm()
    );
    assert!(
        (vel(&fit) - vel(&truth)).norm() < 1e-5,
        "{}",
        (fit - truth).norm()
    );
}

#[test]
fn field_view_drops_a_satellite_passing_at_speed() {
    let mut c = RendezvousChaser::new();
    let a = [
        (0usize, Vec3::new(0.0, 1000.0, 0.0)),
        (2, Vec3::new(5000.0, 0.0, 0.0)),
    ];
    assert_eq!(c.field_view(0.0, &a, 0, 400.0).len(), 2);
    // Satellite 2 moves 3 km in 30 s (100 m/s): dropped; the lead never is.
    let b = [
        (0usize, Vec3::new(0.0, 1010.0, 0.0)),
        (2, Vec3::new(2000.0, 0.0, 0.0)),
    ];
    let v = c.field_view(30.0, &b, 0, 400.0);
    assert_eq!(v.iter().map(|(j, _)| *j).collect::<Vec<_>>(), vec![0]);
    // Within the guard distance it is kept whatever its speed.
    let d = [
        (0usize, Vec3::new(0.0, 1010.0, 0.0)),
        (2, Vec3::new(300.0, 0.0, 0.0)),
    ];
    assert_eq!(c.field_view(60.0, &d, 0, 400.0).len(), 2);
}
