//! Tests of the onboard model against independent truths: the core's DOP853 truth
//! propagator with the J2..J6 field cut to J2, and the closed-form secular J2 rates.

use super::*;
use crate::cluster::two_body::lambert;
use crate::dynamics::{ForceModel, ForceRhs};
use crate::integrators::dop853_integrate;
use std::f64::consts::PI;

fn j2() -> OnboardModel {
    OnboardModel::of_degree(2).unwrap()
}

/// A circular orbit of radius `r`, inclination `inc`, node on the x axis, at argument of
/// latitude `u`.
fn circular(r: f64, inc: f64, u: f64, mu: f64) -> State6 {
    let v = (mu / r).sqrt();
    let p = Vec3::new(u.cos(), u.sin() * inc.cos(), u.sin() * inc.sin()) * r;
    let w = Vec3::new(-u.sin(), u.cos() * inc.cos(), u.cos() * inc.sin()) * v;
    State6::new(p.x, p.y, p.z, w.x, w.y, w.z)
}

/// The core's reference propagator (DOP853, rtol 1e-12) with point mass plus J2.
fn dop853_j2(x0: &State6, t_out: &[f64]) -> Vec<State6> {
    let fm = ForceModel::new(Gravity::egm2008(2).unwrap(), None);
    dop853_integrate(&ForceRhs::coast(&fm), 0.0, x0, t_out, 1e-12, 1e-6, 0.0)
        .unwrap()
        .0
}

#[test]
fn j2_propagation_matches_the_truth_propagator_cut_to_j2() {
    // The Table 1 lead's radius, equatorial and inclined: RK4 at 10 s within 0.1 m (a
    // tenth of the relative sensor's 1 m noise) of DOP853 over the 10 000 s window
    // (measured 4 cm), and back to the start within 1 cm.
    let m = j2();
    for inc in [0.0, 1.2] {
        let x0 = circular(6678e3, inc, 0.3, m.mu());
        let times = [30.0, 3500.0, 10_000.0];
        let truth = dop853_j2(&x0, &times);
        let sampled = m.sample(&x0, &times).unwrap();
        for (k, t) in times.iter().enumerate() {
            let x = m.propagate(&x0, *t).unwrap();
            let e = (pos(&x) - pos(&truth[k])).norm();
            let ev = (vel(&x) - vel(&truth[k])).norm();
            assert!(e < 0.1 && ev < 1e-4, "inc {inc}, t {t}: {e} m, {ev} m/s");
            assert!((pos(&sampled[k]) - pos(&truth[k])).norm() < 0.1);
        }
        let back = m
            .propagate(&m.propagate(&x0, 5000.0).unwrap(), -5000.0)
            .unwrap();
        assert!((pos(&back) - pos(&x0)).norm() < 0.01);
    }
    // The J2 model is not the two-body one: over the window they part by kilometres.
    let x0 = circular(6678e3, 0.0, 0.0, j2().mu());
    let kep = OnboardModel::of_degree(1)
        .unwrap()
        .propagate(&x0, 10_000.0)
        .unwrap();
    assert!((pos(&kep) - pos(&j2().propagate(&x0, 10_000.0).unwrap())).norm() > 10e3);
}

/// Least-squares slope of `y` against `t`.
fn slope(t: &[f64], y: &[f64]) -> f64 {
    let n = t.len() as f64;
    let (mt, my) = (t.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = t.iter().zip(y).map(|(a, b)| (a - mt) * (b - my)).sum();
    let sxx: f64 = t.iter().map(|a| (a - mt).powi(2)).sum();
    sxy / sxx
}

#[test]
fn j2_propagation_has_the_closed_form_secular_node_and_perigee_rates() {
    // Closed form (first order in J2): RAAN rate -3/2 n J2 (R/p)^2 cos i, perigee rate
    // 3/4 n J2 (R/p)^2 (5 cos^2 i - 1). A 7000 km ellipse (e = 0.05) at 40 deg, sampled
    // every 60 s over 3 days; the slopes of the osculating angles (the short-period terms
    // average out) within 1 % of the secular rates.
    let m = j2();
    let OnboardModel::J2 { gravity } = &m else {
        unreachable!()
    };
    let (mu, r_eq, j2c) = (gravity.mu, gravity.radius_m, gravity.zonal[0]);
    let (a, e, inc) = (7000e3, 0.05, 40f64.to_radians());
    // Perigee on the node line (x axis): r = a(1 - e), speed from vis-viva.
    let rp = a * (1.0 - e);
    let vp = (mu * (2.0 / rp - 1.0 / a)).sqrt();
    let x0 = State6::new(rp, 0.0, 0.0, 0.0, vp * inc.cos(), vp * inc.sin());
    let dts: Vec<f64> = (1..=3 * 1440).map(|k| 60.0 * k as f64).collect();
    let xs = m.sample(&x0, &dts).unwrap();
    let (mut raan, mut argp) = (Vec::new(), Vec::new());
    for x in &xs {
        let (r, v) = (pos(x), vel(x));
        let h = r.cross(&v);
        let node = Vec3::z().cross(&h);
        let ev = v.cross(&h) / mu - r / r.norm();
        raan.push(node.y.atan2(node.x));
        let w = (node.normalize().dot(&ev.normalize()))
            .clamp(-1.0, 1.0)
            .acos();
        argp.push(if ev.z < 0.0 { 2.0 * PI - w } else { w });
    }
    // Unwrap the perigee angle (it turns about 14 deg in 3 days: no wrap expected, but
    // keep the test honest if it crosses 0).
    for k in 1..argp.len() {
        while argp[k] - argp[k - 1] > PI {
            argp[k] -= 2.0 * PI;
        }
        while argp[k] - argp[k - 1] < -PI {
            argp[k] += 2.0 * PI;
        }
    }
    let n = (mu / a.powi(3)).sqrt();
    let p = a * (1.0 - e * e);
    let k = n * j2c * (r_eq / p).powi(2);
    let raan_rate = -1.5 * k * inc.cos();
    let argp_rate = 0.75 * k * (5.0 * inc.cos().powi(2) - 1.0);
    let got_raan = slope(&dts, &raan);
    let got_argp = slope(&dts, &argp);
    assert!(
        (got_raan / raan_rate - 1.0).abs() < 0.01,
        "{got_raan} {raan_rate}"
    );
    assert!(
        (got_argp / argp_rate - 1.0).abs() < 0.01,
        "{got_argp} {argp_rate}"
    );
}

#[test]
fn corrected_arc_reaches_its_target_under_j2() {
    // The Table 1 chaser1 start to a point near the lead 3500 s later: the two-body
    // Lambert velocity, flown under J2, misses by kilometres; the corrected one reaches
    // the point within 1 cm under the model and within 5 cm under the DOP853 truth cut
    // to J2 (second method).
    let m = j2();
    let mu = m.mu();
    let c = circular(6970e3, 0.0, 20e3 / 6970e3, mu);
    let l = m
        .propagate(&circular(6678e3, 0.0, 0.0, mu), 3500.0)
        .unwrap();
    let r2 = pos(&l) + Vec3::new(0.0, 0.0, 0.0);
    let arc = lambert(&pos(&c), &r2, 3500.0, mu, &Vec3::z(), 0)[0];
    let start = |v: &Vec3| State6::new(c[0], c[1], c[2], v.x, v.y, v.z);
    let miss_two_body = (pos(&m.propagate(&start(&arc.v1), 3500.0).unwrap()) - r2).norm();
    assert!(miss_two_body > 1e3, "{miss_two_body}");
    let (v1, v2) = m.correct_arc(&pos(&c), &arc.v1, &r2, 3500.0).unwrap();
    let end = m.propagate(&start(&v1), 3500.0).unwrap();
    assert!((pos(&end) - r2).norm() < 0.01);
    assert!((vel(&end) - v2).norm() < 1e-9);
    let truth = dop853_j2(&start(&v1), &[3500.0]);
    assert!((pos(&truth[0]) - r2).norm() < 0.05);
    // Two-body: the Lambert arc itself.
    let kep = OnboardModel::of_degree(1).unwrap();
    let (w1, w2) = kep.correct_arc(&pos(&c), &arc.v1, &r2, 3500.0).unwrap();
    assert_eq!(w1, arc.v1);
    assert!((w2 - arc.v2).norm() < 1e-6);
}

#[test]
fn onboard_degree_other_than_one_or_two_is_refused_by_key() {
    for d in [0, 3] {
        match OnboardModel::of_degree(d) {
            Err(FfError::InvalidInput { field, .. }) => {
                assert_eq!(field, "guidance.onboard_gravity_degree")
            }
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn j2_planned_table1_arc_arrives_under_the_j2_to_j6_truth() {
    // Table 1's chaser1 flying open loop (exact start states, no re-plans) to its slot
    // (500, 866, 0) m in the lead's Hill frame 3500 s later, the arc planned by each
    // onboard model: the endpoints predicted by the model, the Lambert arc between them,
    // corrected under J2 for the J2 model. Independent truth: the core's DOP853 with the
    // J2..J6 field flies the arc and the lead. The two-body plan misses the true slot by
    // kilometres; the J2 plan by what J3..J6 do over the arc (under 100 m).
    use super::super::cluster_starts::circular_state;
    use crate::frames::eci_state_from_rel_hill;
    let mu = Gravity::point_mass().mu;
    let lead0 = circular_state(&Vec3::new(6678e3, 0.0, 0.0), &Vec3::z(), mu).unwrap();
    let chaser0 = circular_state(&Vec3::new(6970e3, 20e3, 0.0), &Vec3::z(), mu).unwrap();
    let slot = State6::new(500.0, 866.0, 0.0, 0.0, 0.0, 0.0);
    let tof = 3500.0;
    let fm = ForceModel::new(Gravity::egm2008(6).unwrap(), None);
    let truth = |x: &State6| {
        dop853_integrate(&ForceRhs::coast(&fm), 0.0, x, &[tof], 1e-12, 1e-6, 0.0)
            .unwrap()
            .0[0]
    };
    let true_slot = pos(&eci_state_from_rel_hill(&truth(&lead0), &slot));
    let miss = |m: &OnboardModel| {
        let aim = pos(&eci_state_from_rel_hill(
            &m.propagate(&lead0, tof).unwrap(),
            &slot,
        ));
        let arc = lambert(&pos(&chaser0), &aim, tof, mu, &Vec3::z(), 0)[0];
        let (v1, _) = m.correct_arc(&pos(&chaser0), &arc.v1, &aim, tof).unwrap();
        let x = State6::new(chaser0[0], chaser0[1], chaser0[2], v1.x, v1.y, v1.z);
        (pos(&truth(&x)) - true_slot).norm()
    };
    let two_body = miss(&OnboardModel::of_degree(1).unwrap());
    let j2_miss = miss(&j2());
    eprintln!("open-loop arrival miss: two-body {two_body:.1} m, J2 {j2_miss:.1} m");
    assert!(two_body > 1e3, "{two_body}");
    assert!(j2_miss < 100.0, "{j2_miss}");
}
