use super::*;
use crate::dynamics::validation_csv::rows;

#[test]
fn table_nodes_are_the_extremes_at_the_apex_and_antapex() {
    // At 400 km on the equator, with the apex over the spacecraft: rho_M; opposite: rho_m.
    let r = Vec3::new(WGS84_RADIUS_M + 400e3, 0.0, 0.0);
    let lag = BULGE_LAG_RAD;
    let sun_behind = Vec3::new(lag.cos(), -lag.sin(), 0.0) * 1.5e11;
    let rho = harris_priester_density(&r, &sun_behind, 6.0);
    assert!((rho / 7.492e-12 - 1.0).abs() < 1e-9, "{rho}");
    let rho = harris_priester_density(&r, &-sun_behind, 6.0);
    assert!((rho / 2.249e-12 - 1.0).abs() < 1e-9, "{rho}");
    assert_eq!(harris_priester_density(&(r * 1.2), &sun_behind, 6.0), 0.0);
}

#[test]
fn geodetic_height_at_pole_and_equator() {
    let b = WGS84_RADIUS_M * (1.0 - WGS84_FLATTENING);
    assert!((geodetic_height_m(&Vec3::new(0.0, 0.0, b + 500e3)) - 500e3).abs() < 1e-3);
    assert!((geodetic_height_m(&Vec3::new(0.0, WGS84_RADIUS_M + 500e3, 0.0)) - 500e3).abs() < 1e-6);
}

/// brahe follows M&G's code, whose bulge lag is 0.523599 rad: with that lag the densities
/// agree to round-off; with the exact 30 deg used here (and by Orekit), to 4e-7.
#[test]
#[allow(clippy::approx_constant)] // 0.523599 is the reference's rounded lag, on purpose
fn val_density_matches_brahe() {
    let rows = rows("forces/harris_priester_density.csv");
    assert!(rows.len() >= 20);
    let (mut same_lag, mut exact_lag): (f64, f64) = (0.0, 0.0);
    for v in &rows {
        let (r, s) = (Vec3::new(v[0], v[1], v[2]), Vec3::new(v[3], v[4], v[5]));
        same_lag = same_lag.max((density_with_lag(&r, &s, 6.0, 0.523599) / v[6] - 1.0).abs());
        exact_lag = exact_lag.max((harris_priester_density(&r, &s, 6.0) / v[6] - 1.0).abs());
    }
    println!(
        "Harris-Priester vs brahe: worst relative {same_lag:e} (same lag), {exact_lag:e} (30 deg)"
    );
    assert!(same_lag < 1e-12, "{same_lag}");
    assert!(exact_lag < 1e-6, "{exact_lag}");
}
