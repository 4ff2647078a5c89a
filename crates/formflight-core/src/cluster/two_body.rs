//! The chasers' onboard two-body model: Kepler propagation and Lambert's problem, both in
//! universal variables (Bate, Mueller & White 1971, ch. 4 and 5; Vallado, *Fundamentals
//! of Astrodynamics and Applications*, algorithms 8 and 58), multi-revolution included.
//!
//! Universal variables are used because the cluster's orbits are near-circular, where
//! element-based propagation loses the argument of perigee.

use crate::error::{FfError, FfResult};
use crate::{State6, Vec3};
use std::f64::consts::PI;

/// Stumpff functions C(z) and S(z).
pub fn stumpff(z: f64) -> (f64, f64) {
    if z > 1e-6 {
        let s = z.sqrt();
        ((1.0 - s.cos()) / z, (s - s.sin()) / (s * z))
    } else if z < -1e-6 {
        let s = (-z).sqrt();
        ((s.cosh() - 1.0) / (-z), (s.sinh() - s) / (s * (-z)))
    } else {
        // Series to z^2: the closed forms lose digits near 0.
        (
            0.5 - z / 24.0 + z * z / 720.0,
            1.0 / 6.0 - z / 120.0 + z * z / 5040.0,
        )
    }
}

fn pos(s: &State6) -> Vec3 {
    Vec3::new(s[0], s[1], s[2])
}

fn vel(s: &State6) -> Vec3 {
    Vec3::new(s[3], s[4], s[5])
}

/// Two-body state after `dt_s` (either sign) from `state`, gravitational parameter `mu`.
pub fn propagate_kepler(state: &State6, dt_s: f64, mu: f64) -> FfResult<State6> {
    if dt_s == 0.0 {
        return Ok(*state);
    }
    let r0v = pos(state);
    let v0v = vel(state);
    let r0 = r0v.norm();
    let v0 = v0v.norm();
    let sqmu = mu.sqrt();
    let alpha = 2.0 / r0 - v0 * v0 / mu; // 1/a
    let rv = r0v.dot(&v0v) / sqmu;
    // Initial guess of the universal anomaly chi (elliptic: sqrt(mu) dt / a).
    let mut chi = if alpha > 1e-12 {
        sqmu * dt_s * alpha
    } else {
        sqmu * dt_s / r0
    };
    let mut converged = false;
    for _ in 0..60 {
        let z = alpha * chi * chi;
        let (c, s) = stumpff(z);
        let chi2 = chi * chi;
        let f_t = rv * chi2 * c + (1.0 - alpha * r0) * chi2 * chi * s + r0 * chi - sqmu * dt_s;
        let r = chi2 * c + rv * chi * (1.0 - z * s) + r0 * (1.0 - z * c);
        let d = f_t / r;
        chi -= d;
        if d.abs() < 1e-12 * chi.abs().max(1.0) {
            converged = true;
            break;
        }
    }
    if !converged || !chi.is_finite() {
        return Err(FfError::invalid(
            "dt_s",
            dt_s,
            "a propagation time for which Kepler's equation converges",
        ));
    }
    let z = alpha * chi * chi;
    let (c, s) = stumpff(z);
    let chi2 = chi * chi;
    let f = 1.0 - chi2 / r0 * c;
    let g = dt_s - chi2 * chi / sqmu * s;
    let rv1 = f * r0v + g * v0v;
    let r = rv1.norm();
    let fdot = sqmu / (r * r0) * chi * (z * s - 1.0);
    let gdot = 1.0 - chi2 / r * c;
    let vv1 = fdot * r0v + gdot * v0v;
    Ok(State6::new(rv1.x, rv1.y, rv1.z, vv1.x, vv1.y, vv1.z))
}

/// Periapsis radius of the two-body orbit through `r` with velocity `v` [m].
pub fn periapsis_radius(r: &Vec3, v: &Vec3, mu: f64) -> f64 {
    let h = r.cross(v);
    let e_vec = v.cross(&h) / mu - r / r.norm();
    let p = h.norm_squared() / mu;
    p / (1.0 + e_vec.norm())
}

/// One solution of Lambert's problem: departure and arrival velocities [m/s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LambertArc {
    pub v1: Vec3,
    pub v2: Vec3,
    pub revolutions: usize,
}

/// All prograde (about `normal`) transfers from r1 to r2 in `tof_s` with at most
/// `max_revolutions` whole revolutions: one arc with none, up to two per revolution count.
/// Geometries with the transfer angle within 1e-6 rad of 0 or pi (the transfer plane is
/// undefined) give no arcs.
pub fn lambert(
    r1v: &Vec3,
    r2v: &Vec3,
    tof_s: f64,
    mu: f64,
    normal: &Vec3,
    max_revolutions: usize,
) -> Vec<LambertArc> {
    let mut out = Vec::new();
    let r1 = r1v.norm();
    let r2 = r2v.norm();
    if tof_s.is_nan() || tof_s <= 0.0 || r1 == 0.0 || r2 == 0.0 {
        return out;
    }
    let cos_dnu = (r1v.dot(r2v) / (r1 * r2)).clamp(-1.0, 1.0);
    let mut dnu = cos_dnu.acos();
    if r1v.cross(r2v).dot(normal) < 0.0 {
        dnu = 2.0 * PI - dnu;
    }
    if dnu.sin().abs() < 1e-6 {
        return out;
    }
    let a_const = dnu.sin() * (r1 * r2 / (1.0 - cos_dnu)).sqrt();
    let sqmu = mu.sqrt();
    let y_of = |z: f64| {
        let (c, s) = stumpff(z);
        r1 + r2 + a_const * (z * s - 1.0) / c.sqrt()
    };
    let tof_of = |z: f64| {
        let (c, s) = stumpff(z);
        let y = r1 + r2 + a_const * (z * s - 1.0) / c.sqrt();
        if y < 0.0 {
            return f64::NAN;
        }
        let chi = (y / c).sqrt();
        (chi.powi(3) * s + a_const * y.sqrt()) / sqmu
    };
    let arc = |z: f64, revs: usize| -> Option<LambertArc> {
        let y = y_of(z);
        if y.is_nan() || y <= 0.0 {
            return None;
        }
        let f = 1.0 - y / r1;
        let g = a_const * (y / mu).sqrt();
        let gdot = 1.0 - y / r2;
        let v1 = (r2v - f * r1v) / g;
        let v2 = (gdot * r2v - r1v) / g;
        (v1.iter().chain(v2.iter()).all(|x| x.is_finite())).then_some(LambertArc {
            v1,
            v2,
            revolutions: revs,
        })
    };
    // Bisection on a bracket where tof - tof_s changes sign (tof monotone in it).
    let bisect = |mut lo: f64, mut hi: f64, rising: bool| -> f64 {
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            let t = tof_of(mid);
            let below = if t.is_nan() { rising } else { t < tof_s };
            if below == rising {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo < 1e-13 * hi.abs().max(1.0) {
                break;
            }
        }
        0.5 * (lo + hi)
    };
    // No whole revolution: tof rises with z from the lowest z with y >= 0 (or the
    // hyperbolic limit) to infinity at z = (2 pi)^2.
    let top = 4.0 * PI * PI * (1.0 - 1e-6);
    let mut lo = -4.0 * PI * PI;
    let mut valid = top;
    loop {
        let t = tof_of(lo);
        if t.is_nan() {
            // y < 0 below some z (transfer angle under pi): the valid range starts where
            // y = 0, where the flight time tends to 0 (y rises with z).
            let (mut a, mut b) = (lo, valid);
            for _ in 0..200 {
                let mid = 0.5 * (a + b);
                if y_of(mid) < 0.0 {
                    a = mid;
                } else {
                    b = mid;
                }
            }
            lo = b;
            break;
        }
        if t < tof_s || lo < -1e6 {
            break;
        }
        valid = lo;
        lo *= 2.0;
    }
    if tof_of(lo) < tof_s && tof_of(top) > tof_s {
        if let Some(a) = arc(bisect(lo, top, true), 0) {
            out.push(a);
        }
    }
    // N revolutions: z in ((2 pi N)^2, (2 pi (N+1))^2), tof convex with one minimum.
    for n in 1..=max_revolutions {
        let zl = (2.0 * PI * n as f64).powi(2) * (1.0 + 1e-6);
        let zh = (2.0 * PI * (n + 1) as f64).powi(2) * (1.0 - 1e-6);
        let (mut a, mut b) = (zl, zh);
        let gr = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..100 {
            let c1 = b - gr * (b - a);
            let c2 = a + gr * (b - a);
            let (t1, t2) = (tof_of(c1), tof_of(c2));
            if t1.is_nan() || (!t2.is_nan() && t1 > t2) {
                a = c1;
            } else {
                b = c2;
            }
            if b - a < 1e-10 * b {
                break;
            }
        }
        let zmin = 0.5 * (a + b);
        let tmin = tof_of(zmin);
        if tmin.is_nan() || tmin >= tof_s {
            continue;
        }
        for z in [bisect(zmin, zh, true), bisect(zl, zmin, false)] {
            if let Some(a) = arc(z, n) {
                out.push(a);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const MU: f64 = 3.986004415e14;

    fn circular(r: f64, angle: f64) -> State6 {
        let v = (MU / r).sqrt();
        State6::new(
            r * angle.cos(),
            r * angle.sin(),
            0.0,
            -v * angle.sin(),
            v * angle.cos(),
            0.0,
        )
    }

    #[test]
    fn kepler_moves_a_circular_orbit_by_its_mean_motion() {
        // Closed form: a circular orbit turns n dt.
        let r: f64 = 6878e3;
        let n = (MU / r.powi(3)).sqrt();
        for dt in [10.0, 3000.0, -2000.0, 20000.0] {
            let s = propagate_kepler(&circular(r, 0.3), dt, MU).unwrap();
            let e = circular(r, 0.3 + n * dt);
            assert!((s - e).norm() < 1e-6 * r, "{dt}: {}", (s - e).norm());
        }
    }

    #[test]
    fn kepler_conserves_energy_and_momentum_on_an_ellipse() {
        let s0 = State6::new(7000e3, 0.0, 0.0, 0.0, 8.0e3, 1.0e3);
        let e = |s: &State6| vel(s).norm_squared() / 2.0 - MU / pos(s).norm();
        let h = |s: &State6| pos(s).cross(&vel(s));
        let s1 = propagate_kepler(&s0, 4321.0, MU).unwrap();
        assert!((e(&s1) / e(&s0) - 1.0).abs() < 1e-10);
        assert!((h(&s1) - h(&s0)).norm() < 1e-10 * h(&s0).norm());
        // And it comes back.
        let back = propagate_kepler(&s1, -4321.0, MU).unwrap();
        assert!((pos(&back) - pos(&s0)).norm() < 1e-4);
    }

    #[test]
    fn lambert_arcs_fly_to_the_target_under_kepler() {
        // Second method: each arc's v1, propagated by the universal Kepler solver for the
        // flight time, must reach r2 with velocity v2.
        let s1 = circular(6978e3, 0.0);
        let s2 = circular(6678e3, 1.0);
        let (r1, r2) = (pos(&s1), pos(&s2));
        let period = 2.0 * PI * (6800e3f64.powi(3) / MU).sqrt();
        for tof in [900.0, 3500.0, 1.6 * period, 2.4 * period] {
            let arcs = lambert(&r1, &r2, tof, MU, &Vec3::z(), 2);
            assert!(!arcs.is_empty(), "{tof}");
            for a in &arcs {
                let st = State6::new(r1.x, r1.y, r1.z, a.v1.x, a.v1.y, a.v1.z);
                let end = propagate_kepler(&st, tof, MU).unwrap();
                assert!(
                    (pos(&end) - r2).norm() < 1e-3,
                    "{tof} {} {}",
                    a.revolutions,
                    (pos(&end) - r2).norm()
                );
                assert!((vel(&end) - a.v2).norm() < 1e-6);
            }
            // One arc without a whole revolution, two per revolution count; N
            // revolutions take at least N periods of the minimum-energy ellipse.
            assert_eq!(arcs.len() % 2, 1);
            assert_eq!(arcs.iter().filter(|a| a.revolutions == 0).count(), 1);
            let s_half = 0.5 * (r1.norm() + r2.norm() + (r2 - r1).norm());
            let p_min = 2.0 * PI * ((0.5 * s_half).powi(3) / MU).sqrt();
            for a in &arcs {
                assert!(a.revolutions as f64 * p_min < tof);
                let rp = periapsis_radius(&r1, &a.v1, MU);
                assert!(rp > 0.0 && rp <= r1.norm().min(r2.norm()) * (1.0 + 1e-9));
            }
        }
        // A Hohmann half-orbit lies on the singular angle pi: no arc, no NaN.
        let far = -r1 * 6678.0 / 6978.0;
        assert!(lambert(&r1, &far, 2800.0, MU, &Vec3::z(), 1).is_empty());
    }
}
