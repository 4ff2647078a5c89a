//! Tests of the natural-formation design against independent truths.

use super::*;
use crate::dynamics::ForceModel;
use crate::frames::{eci_state_from_rel_hill, rel_state_hill};
use crate::integrators::rk4_step;
use crate::relative::clohessy_wiltshire::hcw_stm;

const R_LEAD_M: f64 = 6678e3;

/// The lead on the circular equatorial orbit of the J2 field (v = omega r).
fn j2_circular_lead(g: &Gravity) -> (State6, RelativeRates) {
    let rates = RelativeRates::j2(g, R_LEAD_M, 0.0).unwrap();
    let v = rates.circular_speed(R_LEAD_M);
    (State6::new(R_LEAD_M, 0.0, 0.0, 0.0, v, 0.0), rates)
}

#[test]
fn without_j2_the_model_is_clohessy_wiltshire() {
    let g = Gravity::point_mass();
    let r = RelativeRates::j2(&g, R_LEAD_M, 0.3).unwrap();
    let n = (g.mu / R_LEAD_M.powi(3)).sqrt();
    for t in [10.0, 900.0, 4000.0] {
        let d = r.stm(t) - hcw_stm(n, t);
        assert!(d.abs().max() < 1e-9 * hcw_stm(n, t).abs().max(), "{t}: {d}");
    }
}

#[test]
fn closed_form_solves_the_linear_j2_equations() {
    // Second method: RK4 on x'' = 2w y' + (4w^2 - k^2) x, y'' = -2w x', z'' = -nu^2 z.
    let g = Gravity::egm2008(2).unwrap();
    let r = RelativeRates::j2(&g, R_LEAD_M, 0.0).unwrap();
    assert!(r.kappa < r.omega && r.omega < r.nu);
    let x0 = State6::new(120.0, -300.0, 50.0, 0.05, -0.2, 0.1);
    let f = |_t: f64, s: &State6| {
        State6::new(
            s[3],
            s[4],
            s[5],
            2.0 * r.omega * s[4] + (4.0 * r.omega.powi(2) - r.kappa.powi(2)) * s[0],
            -2.0 * r.omega * s[3],
            -r.nu.powi(2) * s[2],
        )
    };
    let mut s = x0;
    let h = 1.0;
    for k in 0..6000 {
        s = rk4_step(&f, k as f64 * h, &s, h);
    }
    let e = r.propagate(&x0, 6000.0);
    assert!((s - e).fixed_rows::<3>(0).norm() < 1e-6, "{s} vs {e}");
}

#[test]
fn drift_free_condition_holds_under_the_j2_to_j6_truth() {
    // Derived condition y'0 = -2 omega x0 (J2 rates) against RK4 of the J2..J6 truth
    // over 20 orbits, beside the Clohessy-Wiltshire condition y'0 = -2 n x0, whose drift
    // the linear model predicts: mean along-track rate C (1 - 4 w^2 / k^2), C = 2 (w - n) x0.
    let onboard = Gravity::egm2008(2).unwrap();
    let truth = ForceModel::new(Gravity::egm2008(6).unwrap(), None);
    let (lead, rates) = j2_circular_lead(&onboard);
    let design =
        FormationDesign::new(FormationShape::Circular, rates, 1000.0, 3, 0, 0.0, vec![]).unwrap();
    let rel_j2 = rel_state_hill(&lead, &design.initial_states_eci(&lead, &onboard)[1]);
    let n = (onboard.mu / R_LEAD_M.powi(3)).sqrt();
    // The CW condition differs from the J2 one by dy' = 2 (omega - n) x0.
    let mut rel_cw = rel_j2;
    rel_cw[4] += 2.0 * (rates.omega - n) * rel_cw[0];
    let period = 2.0 * PI / n;
    let f = |_t: f64, s: &State6| truth.derivative(s, &Vec3::zeros());
    let drift_per_orbit = |rel: &State6| -> f64 {
        let mut a = lead;
        let mut b = eci_state_from_rel_hill(&lead, rel);
        let h = 5.0;
        let steps = (period / h).round() as usize;
        let mut means = Vec::new();
        for _orbit in 0..20 {
            let mut sum = 0.0;
            for _ in 0..steps {
                a = rk4_step(&f, 0.0, &a, h);
                b = rk4_step(&f, 0.0, &b, h);
                sum += rel_state_hill(&a, &b)[1];
            }
            means.push(sum / steps as f64);
        }
        (means[19] - means[0]) / 19.0
    };
    let d_j2 = drift_per_orbit(&rel_j2);
    let d_cw = drift_per_orbit(&rel_cw);
    eprintln!("drift per orbit: J2-aware {d_j2} m, CW {d_cw} m");
    let c = 2.0 * (rates.omega - n) * rel_cw[0];
    let predicted_cw = c * (1.0 - 4.0 * (rates.omega / rates.kappa).powi(2)) * period;
    assert!(
        ((d_cw - d_j2) / predicted_cw - 1.0).abs() < 0.05,
        "CW drift {d_cw} m/orbit, linear J2 prediction {predicted_cw}"
    );
    assert!(d_j2.abs() < 0.5, "J2-aware drift {d_j2} m/orbit");
    assert!(d_j2.abs() < 0.1 * d_cw.abs(), "{d_j2} vs {d_cw}");
}

fn pair_distances(d: &FormationDesign, i: usize, j: usize) -> (f64, f64) {
    let period = 2.0 * PI / d.rates.kappa;
    (0..4000)
        .map(|k| {
            let t = period * k as f64 / 4000.0;
            (d.reference(i, t) - d.reference(j, t))
                .fixed_rows::<3>(0)
                .norm()
        })
        .fold((f64::INFINITY, 0.0), |(lo, hi), v| (lo.min(v), hi.max(v)))
}

#[test]
fn shapes_keep_their_designed_sides() {
    // Closed forms: the circle's sides are 2 rho sin(pi/N) = d (to the ratio omega/kappa
    // of the along-track axis, 1 + O(J2)); the e/i ellipses' between d and
    // d sqrt(1 + 4 (omega/kappa)^2) ~ sqrt(5) d.
    let g = Gravity::egm2008(2).unwrap();
    let rates = RelativeRates::j2(&g, R_LEAD_M, 0.0).unwrap();
    let q = rates.omega / rates.kappa;
    let circ =
        FormationDesign::new(FormationShape::Circular, rates, 1000.0, 3, 0, 0.4, vec![]).unwrap();
    let ei = FormationDesign::new(
        FormationShape::EiSeparated,
        rates,
        1000.0,
        3,
        0,
        0.4,
        vec![],
    )
    .unwrap();
    for (i, j) in [(0, 1), (0, 2), (1, 2)] {
        let (lo, hi) = pair_distances(&circ, i, j);
        assert!(
            lo > 1000.0 * (1.0 - 1e-6) && hi < 1000.0 * q * (1.0 + 1e-6),
            "{lo} {hi}"
        );
        let (lo, hi) = pair_distances(&ei, i, j);
        assert!((lo / 1000.0 - 1.0).abs() < 1e-5, "{lo}");
        assert!(
            (hi / (1000.0 * (1.0 + 4.0 * q * q).sqrt()) - 1.0).abs() < 1e-5,
            "{hi}"
        );
    }
    // The lead's reference is the origin.
    assert!(circ.reference(0, 123.0).norm() == 0.0);
}

#[test]
fn ei_separation_matches_the_closed_forms() {
    let g = Gravity::egm2008(2).unwrap();
    let rates = RelativeRates::j2(&g, R_LEAD_M, 0.0).unwrap();
    let pm = RelativeRates::j2(&Gravity::point_mass(), R_LEAD_M, 0.0).unwrap();
    let circ =
        FormationDesign::new(FormationShape::Circular, pm, 1000.0, 3, 0, 0.0, vec![]).unwrap();
    let ei = FormationDesign::new(
        FormationShape::EiSeparated,
        rates,
        1000.0,
        3,
        0,
        0.0,
        vec![],
    )
    .unwrap();
    for (i, j) in [(0, 1), (1, 2)] {
        let rel_c = circ.reference(j, 0.0) - circ.reference(i, 0.0);
        let rel_e = ei.reference(j, 0.0) - ei.reference(i, 0.0);
        // Circle: radial and cross-track vanish together (sampling resolves it to the
        // step's arc, 2 pi / 720 of the pair's 866 m amplitude).
        assert!(ei_separation_m(&rel_c, &pm) < 1000.0 * PI / 720.0);
        // e/i ellipses: x = d sin, z = d cos about the pair's offset: d, but for the
        // cross-track amplitude z'0 / nu (the reference's z'0 is set with kappa) and the
        // phase phi the cross-track motion gains on the radial over the period sampled,
        // phi = 2 pi (nu - kappa) / kappa: sin^2 t + cos^2 (t + phi) >= 1 - sin phi.
        let sep = ei_separation_m(&rel_e, &rates);
        let phi = 2.0 * PI * (rates.nu - rates.kappa) / rates.kappa;
        let lo = 1000.0 * rates.kappa / rates.nu * (1.0 - phi.sin()).sqrt();
        assert!(
            sep > lo * (1.0 - 1e-4) && sep < 1000.0 * (1.0 + 1e-4),
            "{sep}"
        );
    }
    // Without J2 (one ellipse in x-z), the minimum is the smallest singular value of
    // [[x0, x'0 / n], [z0, z'0 / n]] for a drift-free state.
    let n = pm.kappa;
    let rel = State6::new(300.0, 0.0, -100.0, 0.2, -2.0 * n * 300.0, 0.15);
    let m = nalgebra::Matrix2::new(rel[0], rel[3] / n, rel[2], rel[5] / n);
    let sv = m.singular_values();
    let smin = sv[0].min(sv[1]);
    assert!((ei_separation_m(&rel, &pm) / smin - 1.0).abs() < 1e-4);
}
