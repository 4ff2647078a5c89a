//! Two-impulse targeting: the impulses that take a relative state to a target relative
//! state (position and velocity) in a given transfer time under a linear model.
//!
//! With the STM partitioned as [[Prr, Prv], [Pvr, Pvv]], the first impulse sets the
//! velocity v0+ = Prv^-1 (r_t - Prr r0), the coast arrives with v_f- = Pvr r0 + Pvv v0+,
//! and the second impulse matches the target velocity: dv2 = v_t - v_f-. This is
//! Kimmich's deltaV function, in 3D and for a target that need not be at rest.
//!
//! In-plane (x, y) and out-of-plane (z) motion decouple in both HCW and
//! Yamanaka-Ankersen, so each block is solved on its own. When the out-of-plane block is
//! singular (a transfer over a multiple of half an orbit, where z(tf) does not depend on
//! vz(0)) a target that the coast reaches anyway is accepted with no out-of-plane first
//! impulse; any other singular case is an error, never a NaN.

use super::clohessy_wiltshire::hcw_stm;
use super::yamanaka_ankersen::ya_stm;
use super::Mat6;
use crate::error::{require_finite, require_positive, FfError, FfResult};
use crate::{State6, Vec3};
use nalgebra::{Matrix2, Vector2};

/// Reciprocal condition below which a block of Prv is treated as singular.
const SINGULAR_RCOND: f64 = 1e-10;

/// Impulses (dv1 at t = 0, dv2 at t = tf) [m/s, Hill frame] taking `rel0` to `rel_target`
/// in `tf_s` [s] under HCW with chief mean motion `n` [rad/s].
pub fn hcw_two_impulse(
    rel0: &State6,
    rel_target: &State6,
    n: f64,
    tf_s: f64,
) -> FfResult<(Vec3, Vec3)> {
    require_positive("n", n)?;
    require_positive("tf_s", tf_s)?;
    two_impulse_from_stm(&hcw_stm(n, tf_s), rel0, rel_target).map_err(|e| with_time(e, tf_s, n))
}

/// Impulses (dv1 at t = 0, dv2 at t = tf) [m/s, Hill frame] taking `rel0` to
/// `rel_target` in `tf_s` [s] under the Yamanaka-Ankersen model of a chief with
/// eccentricity `e`, true anomaly `nu0` [rad] at the first impulse, semi-major axis
/// `a_m` [m] and gravitational parameter `mu` [m^3/s^2].
pub fn ya_two_impulse(
    rel0: &State6,
    rel_target: &State6,
    e: f64,
    nu0: f64,
    a_m: f64,
    mu: f64,
    tf_s: f64,
) -> FfResult<(Vec3, Vec3)> {
    require_positive("tf_s", tf_s)?;
    let phi = ya_stm(e, nu0, a_m, mu, tf_s)?;
    let n = (mu / a_m.powi(3)).sqrt();
    two_impulse_from_stm(&phi, rel0, rel_target).map_err(|err| with_time(err, tf_s, n))
}

fn with_time(e: FfError, tf_s: f64, n: f64) -> FfError {
    match e {
        FfError::InvalidInput { field, value, allowed } if field == "stm" => FfError::invalid(
            "tf_s",
            tf_s,
            &format!(
                "{value} ({allowed}); n tf = {:.6} rad: pick a transfer time that is not a multiple of the orbital period (in-plane) or of half of it (out-of-plane, unless the coast already meets the target's z)",
                n * tf_s
            ),
        ),
        other => other,
    }
}

/// Two impulses from a given STM of the coast (any linear model with decoupled in-plane
/// x, y and out-of-plane z motion, as HCW and Yamanaka-Ankersen).
pub fn two_impulse_from_stm(
    phi: &Mat6,
    rel0: &State6,
    rel_target: &State6,
) -> FfResult<(Vec3, Vec3)> {
    require_finite("rel0", rel0.as_slice())?;
    require_finite("rel_target", rel_target.as_slice())?;
    require_finite("stm", phi.as_slice())?;
    let (v_in0, v_in_f) = in_plane(phi, rel0, rel_target)?;
    let (vz0, vz_f) = out_of_plane(phi, rel0, rel_target)?;
    let dv1 = Vec3::new(v_in0.x - rel0[3], v_in0.y - rel0[4], vz0 - rel0[5]);
    let dv2 = Vec3::new(
        rel_target[3] - v_in_f.x,
        rel_target[4] - v_in_f.y,
        rel_target[5] - vz_f,
    );
    Ok((dv1, dv2))
}

/// Velocity after the first impulse and velocity on arrival, in-plane block.
fn in_plane(phi: &Mat6, x0: &State6, xt: &State6) -> FfResult<(Vector2<f64>, Vector2<f64>)> {
    let blk = |r: usize, c: usize| {
        Matrix2::new(
            phi[(r, c)],
            phi[(r, c + 1)],
            phi[(r + 1, c)],
            phi[(r + 1, c + 1)],
        )
    };
    let (prr, prv, pvr, pvv) = (blk(0, 0), blk(0, 3), blk(3, 0), blk(3, 3));
    // |det| / (|M|_F^2 / 2) is 1 for a multiple of a rotation and 0 for a singular block.
    let scale = 0.5 * prv.norm_squared();
    let rcond = if scale > 0.0 {
        prv.determinant().abs() / scale
    } else {
        0.0
    };
    if rcond.is_nan() || rcond <= SINGULAR_RCOND {
        return Err(FfError::invalid(
            "stm",
            format!("in-plane position-from-velocity block has reciprocal condition {rcond:.3e}"),
            "the in-plane target cannot be reached: the coast's final position does not depend on the initial velocity in every direction",
        ));
    }
    let r0 = Vector2::new(x0[0], x0[1]);
    let rt = Vector2::new(xt[0], xt[1]);
    let inv = prv
        .try_inverse()
        .ok_or_else(|| FfError::invalid("stm", "singular in-plane block", "must be invertible"))?;
    let v0p = inv * (rt - prr * r0);
    let vf = pvr * r0 + pvv * v0p;
    Ok((v0p, vf))
}

/// Out-of-plane block: (vz after the first impulse, vz on arrival).
fn out_of_plane(phi: &Mat6, x0: &State6, xt: &State6) -> FfResult<(f64, f64)> {
    let (prr, prv, pvr, pvv) = (phi[(2, 2)], phi[(2, 5)], phi[(5, 2)], phi[(5, 5)]);
    let (z0, vz0, zt) = (x0[2], x0[5], xt[2]);
    // Scale-free measure: sin^2 of the transfer angle for HCW.
    let coupling = (prv * pvr).abs();
    let rcond = coupling / (coupling + (prr * pvv).abs()).max(f64::MIN_POSITIVE);
    if rcond > SINGULAR_RCOND * SINGULAR_RCOND && prv != 0.0 {
        let vz0p = (zt - prr * z0) / prv;
        return Ok((vz0p, pvr * z0 + pvv * vz0p));
    }
    // z(tf) does not depend on vz(0): reachable only if the coast already arrives there.
    let z_coast = prr * z0 + prv * vz0;
    let tol = 1e-9 * (z0.abs() + zt.abs()) + 1e-12;
    if (z_coast - zt).abs() <= tol {
        return Ok((vz0, pvr * z0 + pvv * vz0));
    }
    Err(FfError::invalid(
        "stm",
        format!("out-of-plane block is singular and the coast reaches z = {z_coast:.6e} m, not the target z = {zt:.6e} m"),
        "the out-of-plane target cannot be reached in this transfer time",
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn arrive(n: f64, tf: f64, x0: &State6, dv1: &Vec3, dv2: &Vec3) -> State6 {
        let mut x = *x0;
        for k in 0..3 {
            x[3 + k] += dv1[k];
        }
        let mut xf = hcw_stm(n, tf) * x;
        for k in 0..3 {
            xf[3 + k] += dv2[k];
        }
        xf
    }

    #[test]
    fn reaches_a_moving_target_in_3d() {
        let n = 1.1e-3;
        let x0 = State6::new(120.0, -800.0, 35.0, 0.05, -0.2, 0.01);
        let xt = State6::new(-40.0, 500.0, -60.0, 0.1, 0.02, -0.03);
        for &tf in &[300.0, 1500.0, PI / n, 4000.0, 9000.0] {
            let (dv1, dv2) = if (tf - PI / n).abs() < 1e-6 {
                // Half an orbit: z must satisfy z(tf) = -z0 for the coast; use a planar target.
                let mut xt2 = xt;
                xt2[2] = -x0[2];
                let r = hcw_two_impulse(&x0, &xt2, n, tf).unwrap();
                let xf = arrive(n, tf, &x0, &r.0, &r.1);
                assert!((xf - xt2).abs().max() < 1e-9, "tf = {tf}: {:?}", xf - xt2);
                continue;
            } else {
                hcw_two_impulse(&x0, &xt, n, tf).unwrap()
            };
            let xf = arrive(n, tf, &x0, &dv1, &dv2);
            let pos_err = (xf - xt).fixed_rows::<3>(0).norm();
            let vel_err = (xf - xt).fixed_rows::<3>(3).norm();
            assert!(
                pos_err < 1e-9 && vel_err < 1e-12,
                "tf = {tf}: {pos_err:e} m {vel_err:e} m/s"
            );
        }
    }

    #[test]
    fn matches_kimmich_planar_formula() {
        // Kimmich (2009) deltaV, target at the origin: dv = -(PHIrv^-1 PHIrr) dr0 - dv0.
        let n: f64 = 1.07e-3;
        let tf: f64 = 1200.0;
        let a = n * tf;
        let prr = Matrix2::new(4.0 - 3.0 * a.cos(), 0.0, 6.0 * (a.sin() - a), 1.0);
        let prv = Matrix2::new(
            a.sin(),
            2.0 - 2.0 * a.cos(),
            2.0 * a.cos() - 2.0,
            4.0 * a.sin() - 3.0 * a,
        ) / n;
        let dr0 = Vector2::new(0.3e3, -1.2e3);
        let dv0 = Vector2::new(0.4, -0.1);
        let want = -(prv.try_inverse().unwrap() * prr) * dr0 - dv0;
        let x0 = State6::new(dr0.x, dr0.y, 0.0, dv0.x, dv0.y, 0.0);
        let (dv1, _) = hcw_two_impulse(&x0, &State6::zeros(), n, tf).unwrap();
        assert!((dv1.x - want.x).abs() < 1e-12 && (dv1.y - want.y).abs() < 1e-12 && dv1.z == 0.0);
    }

    #[test]
    fn yamanaka_ankersen_targeting_reaches_its_target() {
        let (e, a, nu0, mu): (f64, f64, f64, f64) = (0.1, 7.4e6, 0.6, 3.986004415e14);
        let x0 = State6::new(120.0, -800.0, 35.0, 0.05, -0.2, 0.01);
        let xt = State6::new(-40.0, 500.0, -60.0, 0.1, 0.02, -0.03);
        let tf = 2000.0;
        let (dv1, dv2) = ya_two_impulse(&x0, &xt, e, nu0, a, mu, tf).unwrap();
        let mut x = x0;
        for k in 0..3 {
            x[3 + k] += dv1[k];
        }
        let mut xf = ya_stm(e, nu0, a, mu, tf).unwrap() * x;
        for k in 0..3 {
            xf[3 + k] += dv2[k];
        }
        assert!((xf - xt).fixed_rows::<3>(0).norm() < 1e-9);
        assert!((xf - xt).fixed_rows::<3>(3).norm() < 1e-12);
        // A full orbit is singular in-plane for the elliptic model too.
        let period = 2.0 * PI * (a.powi(3) / mu).sqrt();
        assert!(ya_two_impulse(&x0, &xt, e, nu0, a, mu, period).is_err());
        assert!(ya_two_impulse(&x0, &xt, 1.2, nu0, a, mu, tf).is_err());
    }

    #[test]
    fn singular_transfer_times_are_errors() {
        let n = 1.1e-3;
        let x0 = State6::new(10.0, 20.0, 30.0, 0.0, 0.0, 0.0);
        let xt = State6::new(0.0, 100.0, 5.0, 0.0, 0.0, 0.0);
        let period = 2.0 * PI / n;
        for tf in [period, 2.0 * period, 0.5 * period] {
            let e = hcw_two_impulse(&x0, &xt, n, tf).unwrap_err();
            assert!(e.to_string().contains("tf_s"), "{e}");
        }
        assert!(hcw_two_impulse(&x0, &xt, n, 0.0).is_err());
        assert!(hcw_two_impulse(&x0, &xt, n, -5.0).is_err());
        assert!(hcw_two_impulse(&x0, &xt, -n, 100.0).is_err());
        let mut bad = x0;
        bad[1] = f64::NAN;
        assert!(hcw_two_impulse(&bad, &xt, n, 100.0).is_err());
    }
}
