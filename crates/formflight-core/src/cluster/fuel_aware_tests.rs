//! Tests of the fuel-aware planner (a child module: it reaches the private helpers).

use super::*;
use crate::relative::Mat6;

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

mod clearance {
    use super::super::super::fuel_aware_clearance::{arc_clearance, ClearanceSigma};
    use super::*;
    use crate::cluster::cluster_starts::circular_state;

    const R_M: f64 = 6678e3;
    const GAP_M: f64 = 450.0;

    /// The lead on a circular equatorial orbit and a chaser on the same orbit 450 m ahead
    /// (chord): in the lead's Hill frame it stays 450 m away (closed form), planned to
    /// "arrive" there `horizon_s` later.
    fn co_orbiting(horizon_s: f64) -> (RendezvousPlan, State6, State6) {
        let mu = MU;
        let theta = 2.0 * (GAP_M / (2.0 * R_M)).asin();
        let lead = circular_state(&Vec3::new(R_M, 0.0, 0.0), &Vec3::z(), mu).unwrap();
        let ahead = Vec3::new(R_M * theta.cos(), R_M * theta.sin(), 0.0);
        let own = circular_state(&ahead, &Vec3::z(), mu).unwrap();
        let plan = RendezvousPlan {
            t_depart_s: 0.0,
            t_arrive_s: horizon_s,
            slot_hill_m: Vec3::new(0.0, GAP_M, 0.0),
            dv_planned_m_s: 0.0,
            lead_ref: lead,
            t_ref_s: 0.0,
            arc: own,
            t_arc_s: 0.0,
            lead_now: (0.0, lead),
            arc_now: (0.0, own),
        };
        (plan, lead, own)
    }

    #[test]
    fn n_sigma_distance_is_the_closed_form_hcw_spread() {
        // Position covariance sigma^2 I at the check, carried by HCW: the along-track
        // variance at tau is sigma^2 (36 (sin n tau - n tau)^2 + 1) (Vallado's closed-form
        // HCW solution), largest at the arrival; the held other's variance adds.
        let model = OnboardModel::TwoBody { mu: MU };
        let (plan, _, _) = co_orbiting(600.0);
        let det = arc_clearance(&plan, 0.0, &[Vec3::zeros()], &model, None).unwrap();
        assert!((det.min_distance_m - GAP_M).abs() < 1e-3, "{det:?}");
        assert_eq!(det.n_sigma_distance_m, f64::INFINITY);
        let sigma = 20.0;
        let mut cov = Mat6::zeros();
        for k in 0..3 {
            cov[(k, k)] = sigma * sigma;
        }
        let n = (MU / R_M.powi(3)).sqrt();
        let sig = ClearanceSigma {
            rel_cov: Some(cov),
            other_var_m2: 2.0,
            n_sigma: 3.0,
            n_rad_s: n,
        };
        let c = arc_clearance(&plan, 0.0, &[Vec3::zeros()], &model, Some(&sig)).unwrap();
        let nt = n * 600.0;
        let var_y = sigma * sigma * (36.0 * (nt.sin() - nt).powi(2) + 1.0) + 2.0;
        let expect = GAP_M - 3.0 * var_y.sqrt();
        assert!(
            (c.n_sigma_distance_m - expect).abs() < 0.01,
            "{c:?} {expect}"
        );
        assert!(c.passes(300.0, 200.0) == (expect >= 200.0));
    }

    fn coast_one_cycle(n_sigma: f64) -> RendezvousChaser {
        // Coasting on the co-orbiting "arc", the lead sensed where the plan predicts it
        // (no re-plan), 450 m away: clear of keep-out + margin (300 m) as predicted; at
        // 3 sigma of the fits (GPS 5 m / 0.05 m/s, relative sensor 1 m, the lead fitted
        // from two positions 30 s apart) over the 570 s left it is not.
        let (plan, lead, own) = co_orbiting(600.0);
        let model = OnboardModel::TwoBody { mu: MU };
        let t = 30.0;
        let (l1, o1) = (
            model.propagate(&lead, t).unwrap(),
            model.propagate(&own, t).unwrap(),
        );
        let mut c = RendezvousChaser::new();
        c.phase = Phase::Coast;
        c.plan = Some(plan);
        c.lead_samples.push_back((0.0, pos(&lead)));
        c.own_samples.push_back((0.0, pos(&own)));
        c.prev_rel = Some((0.0, pos(&lead) - pos(&own)));
        let p = FuelAwareParams {
            slots_hill_m: vec![None, Some(Vec3::new(0.0, GAP_M, 0.0))],
            field_range_m: 5000.0,
            replan_error_m: 100.0,
            fit_samples: 2,
            settle_s: 0.0,
            search_step_s: 120.0,
            max_revolutions: 1,
            safety_n_sigma: n_sigma,
        };
        let ctx = PlanContext {
            lead: 0,
            model,
            spacing_m: 1000.0,
            keep_out_m: 200.0,
            planar: true,
            guidance_period_s: 30.0,
            duration_s: 10_000.0,
            min_radius_m: 6378e3,
            gps_pos_sigma_m: 5.0,
            gps_vel_sigma_m_s: 0.05,
            rel_pos_sigma_m: 1.0,
        };
        let sensed = [(0usize, pos(&l1) - pos(&o1))];
        c.step(1, t, &o1, &sensed, &p, &ctx).unwrap();
        c
    }

    #[test]
    fn arc_within_n_sigma_is_retimed_or_handed_to_the_field() {
        let off = coast_one_cycle(0.0);
        assert_eq!(
            (off.phase, off.replans, off.sigma_retimes),
            (Phase::Coast, 0, 0)
        );
        assert_eq!(off.plan.as_ref().unwrap().t_arrive_s, 600.0);
        let on = coast_one_cycle(3.0);
        assert_eq!(on.sigma_retimes, 1);
        let retimed = on.plan.as_ref().unwrap().t_arrive_s != 600.0;
        assert!(on.phase == Phase::Field || retimed, "{:?}", on.phase);
    }
}
