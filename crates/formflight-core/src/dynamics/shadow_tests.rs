use super::*;
use crate::dynamics::validation_csv::{named_rows, rows};

/// Earth radius of brahe's shadow function, the reference's (EGM2008's) [m].
const EARTH_R: f64 = 6_378_136.3;

#[test]
fn limits_full_sun_umbra_and_half_disk() {
    let s = Vec3::new(1.496e11, 0.0, 0.0);
    assert_eq!(
        sunlit_fraction(&Vec3::new(7e6, 0.0, 0.0), &s, EARTH_R, SUN_RADIUS_M),
        1.0
    );
    assert_eq!(
        sunlit_fraction(&Vec3::new(-7e6, 0.0, 0.0), &s, EARTH_R, SUN_RADIUS_M),
        0.0
    );
    // Where the Earth's limb crosses the Sun's centre (c = b), about half the disk shows:
    // the Earth's limb is nearly straight against the small solar disk (b >> a).
    let r = 7e6;
    let b = (EARTH_R / r).asin();
    let p = Vec3::new(
        -r * (std::f64::consts::FRAC_PI_2 - b).sin(),
        r * (std::f64::consts::FRAC_PI_2 - b).cos(),
        0.0,
    );
    let nu = sunlit_fraction(&p, &(s + p), EARTH_R, SUN_RADIUS_M);
    assert!((nu - 0.5).abs() < 0.01, "{nu}");
}

#[test]
fn val_shadow_fraction_matches_brahe() {
    let rows = rows("forces/conical_shadow.csv");
    assert!(rows.len() > 100);
    let mut worst: f64 = 0.0;
    for v in &rows {
        let nu = sunlit_fraction(
            &Vec3::new(v[0], v[1], v[2]),
            &Vec3::new(v[3], v[4], v[5]),
            EARTH_R,
            SUN_RADIUS_M,
        );
        worst = worst.max((nu - v[6]).abs());
    }
    println!("shadow fraction: worst difference to brahe {worst:e}");
    assert!(worst < 1e-9, "{worst}");
}

/// The circular orbit of `validation/forces/eclipse_times.csv`.
fn circular_position(t: f64) -> Vec3 {
    let (a, inc, raan) = (6_928_136.3_f64, 97.6_f64.to_radians(), 0.4_f64);
    let u = (3.986004415e14 / a.powi(3)).sqrt() * t;
    let p = Vec3::new(raan.cos(), raan.sin(), 0.0);
    let q = Vec3::new(-raan.sin() * inc.cos(), raan.cos() * inc.cos(), inc.sin());
    a * (u.cos() * p + u.sin() * q)
}

#[test]
fn val_eclipse_entry_and_exit_times_within_1_s_of_brahe() {
    let sun = Vec3::new(1.2e11, -0.8e11, 0.35e11);
    let nu = |t: f64| sunlit_fraction(&circular_position(t), &sun, EARTH_R, SUN_RADIUS_M);
    // Our own event search: 1 s scan, bisection to 1e-6 s.
    let find = |lo: f64, hi: f64, inside: &dyn Fn(f64) -> bool| {
        let (mut a, mut b) = (lo, hi);
        let ia = inside(a);
        while b - a > 1e-6 {
            let m = 0.5 * (a + b);
            if inside(m) == ia {
                a = m
            } else {
                b = m
            }
        }
        0.5 * (a + b)
    };
    let reference = named_rows("forces/eclipse_times.csv");
    assert_eq!(reference.len(), 12);
    let mut worst: f64 = 0.0;
    for (name, t_ref) in &reference {
        let inside: Box<dyn Fn(f64) -> bool> = if name.starts_with("penumbra") {
            Box::new(|t| nu(t) >= 1.0)
        } else {
            Box::new(|t| nu(t) > 0.0)
        };
        let t = find(t_ref - 30.0, t_ref + 30.0, &*inside);
        worst = worst.max((t - t_ref).abs());
    }
    println!("eclipse events: worst time difference to brahe {worst:e} s");
    // The requirement is 1 s; the two evaluations of one geometry agree far closer.
    assert!(worst < 1e-3, "{worst}");
}
