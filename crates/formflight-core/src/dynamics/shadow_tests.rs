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

/// The edge distance vanishes exactly where the sunlit fraction lies strictly between 0
/// and 1, and on a circular orbit changes at most by the angle swept (a Lipschitz bound of
/// 1, which the multirate truth's margin relies on).
#[test]
fn edge_distance_is_zero_in_the_penumbra_and_bounded_by_the_angle_swept() {
    let s = Vec3::new(1.496e11, 0.0, 0.0);
    let r = 6.9e6;
    let mut prev: Option<(f64, f64)> = None;
    for k in 0..200_000 {
        let th = 2.0 * std::f64::consts::PI * k as f64 / 200_000.0;
        let p = r * Vec3::new(th.cos(), 0.95 * th.sin(), 0.312_25 * th.sin());
        let nu = sunlit_fraction(&p, &s, EARTH_R, SUN_RADIUS_M);
        let d = shadow_edge_distance_rad(&p, &s, EARTH_R, SUN_RADIUS_M);
        assert_eq!(
            d == 0.0,
            nu > 0.0 && nu < 1.0,
            "theta {th}: nu {nu}, distance {d}"
        );
        if let Some((th0, d0)) = prev {
            let p0 = r * Vec3::new(th0.cos(), 0.95 * th0.sin(), 0.312_25 * th0.sin());
            let swept = p0.angle(&p);
            // On a circle b is constant; the Sun's direction from the spacecraft moves by
            // the parallax r / |s| of the angle swept.
            assert!((d - d0).abs() <= swept * (1.0 + 1e-4) + 1e-12, "{th}");
        }
        prev = Some((th, d));
    }
}
