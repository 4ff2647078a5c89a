use super::*;
use crate::dynamics::Gravity;

fn sample_positions() -> Vec<Vec3> {
    vec![
        Vec3::new(6_778_137.0, 0.0, 0.0),
        Vec3::new(4.1e6, -3.3e6, 4.4e6),
        Vec3::new(-2.0e6, 1.5e6, -6.6e6),
        Vec3::new(1.0, -2.0, 7.0e6), // over the pole
        Vec3::new(2.6e7, 3.0e7, 1.0e6),
    ]
}

#[test]
fn zonal_field_matches_the_closed_form_zonal_path() {
    // Order 0 to degree 6: the same physics as the closed-form J2..J6 of `Gravity`.
    let f = GravityField::egm2008(6, 0).unwrap();
    let g = Gravity::egm2008(6).unwrap();
    for r in sample_positions() {
        let (a, b) = (f.accel_body(&r), g.accel(&r));
        let pert = (b - Gravity::point_mass().accel(&r)).norm();
        assert!(
            (a - b).norm() <= 1e-15 * b.norm() + 1e-12 * pert,
            "{r}: {a} vs {b}"
        );
    }
}

#[test]
fn acceleration_is_the_gradient_of_the_potential_at_70_x_70() {
    let f = GravityField::egm2008(70, 70).unwrap();
    for r in sample_positions().into_iter().take(4) {
        let a = f.accel_body(&r);
        // Fourth-order central differences of U with a 50 m step: round-off, eps U / h, stays
        // near 1e-10 of the acceleration and the truncation, (h / (r / 70))^4, below it.
        let h = 50.0;
        for c in 0..3 {
            let at = |k: f64| {
                let mut p = r;
                p[c] += k * h;
                f.potential(&p)
            };
            let grad = (8.0 * (at(1.0) - at(-1.0)) - (at(2.0) - at(-2.0))) / (12.0 * h);
            assert!(
                (grad - a[c]).abs() < 1e-9 * a.norm(),
                "{r} axis {c}: {grad} vs {}",
                a[c]
            );
        }
    }
}

#[test]
fn point_mass_term_alone_is_keplerian() {
    let f = GravityField::egm2008(0, 0).unwrap();
    let r = Vec3::new(4.1e6, -3.3e6, 4.4e6);
    let exact = -f.mu / r.norm().powi(3) * r;
    assert!((f.accel_body(&r) - exact).norm() < 1e-15 * exact.norm());
}

#[test]
fn shipped_coefficients_are_egm2008() {
    let f = GravityField::egm2008(70, 70).unwrap();
    // Pavlis et al. (2012) fully normalized values, tide-free.
    assert_eq!(f.coefficient(2, 0).0, -4.84165143790815e-4);
    assert_eq!(
        f.coefficient(2, 2),
        (2.43938357328313e-6, -1.40027370385934e-6)
    );
    assert!(f.coefficient(70, 70).0 != 0.0);
    assert_eq!(f.mu, crate::astro::constants::EGM2008_GM_M3_S2);
    assert_eq!(f.radius_m, crate::astro::constants::EGM2008_RADIUS_M);
}

#[test]
fn truncation_drops_higher_orders() {
    let f = GravityField::egm2008(8, 3).unwrap();
    assert_eq!(f.coefficient(8, 4), (0.0, 0.0));
    assert!(f.coefficient(8, 3).0 != 0.0);
}

#[test]
fn degree_above_the_shipped_field_is_refused_by_name() {
    let e = GravityField::egm2008(71, 0).unwrap_err().to_string();
    assert!(
        e.contains("gravity_degree") && e.contains("71") && e.contains("70"),
        "{e}"
    );
    let e = GravityField::egm2008(10, 11).unwrap_err().to_string();
    assert!(e.contains("gravity_order") && e.contains("11"), "{e}");
}

#[test]
fn coefficient_file_errors_name_the_line_or_the_missing_term() {
    let head = "# gm_m3_s2 3.986004415e14\n# radius_m 6378136.3\n";
    let e = parse_coefficients(&format!("{head}2 0 -4.8e-4\n"), 2)
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.contains("gravity_field_file") && e.contains("line 3"),
        "{e}"
    );
    let e = parse_coefficients(&format!("{head}2 0 -4.8e-4 0\n2 1 0 0\n"), 2)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("n = 2, m = 2"), "{e}");
    let e = parse_coefficients("2 0 1 0\n2 1 0 0\n2 2 0 0\n", 2)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("gm_m3_s2"), "{e}");
}

/// brahe's Clenshaw-kernel evaluation of the same EGM2008 coefficients, stored by
/// `validation/gravity_field/make_brahe_reference.py`.
#[test]
fn val_matches_brahe_spherical_harmonics_to_1e_12() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../validation/gravity_field/brahe_accel_body.csv"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let mut rows = 0;
    let mut worst_total: f64 = 0.0;
    let mut worst_pert: f64 = 0.0;
    for line in text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("degree"))
    {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let f = GravityField::egm2008(v[0] as usize, v[1] as usize).unwrap();
        let r = Vec3::new(v[2], v[3], v[4]);
        let reference = Vec3::new(v[5], v[6], v[7]);
        let a = f.accel_body(&r);
        let central = -f.mu / r.norm().powi(3) * r;
        worst_total = worst_total.max((a - reference).norm() / reference.norm());
        if v[0] >= 2.0 {
            worst_pert = worst_pert.max((a - reference).norm() / (reference - central).norm());
        }
        rows += 1;
    }
    println!("brahe: worst relative total {worst_total:e}, perturbation {worst_pert:e}");
    assert!(rows >= 20, "{rows} rows");
    assert!(
        worst_total < 1e-12,
        "worst relative difference {worst_total:e}"
    );
    // The non-central part alone agrees to 1e-9 of itself (it is 1e-3 of the total).
    assert!(
        worst_pert < 1e-9,
        "worst relative difference of the perturbation {worst_pert:e}"
    );
}
