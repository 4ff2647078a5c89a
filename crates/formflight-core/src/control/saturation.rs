//! Saturation of the station-keeping command by the PWM authority, and the test that
//! hands a large error from the LQR to a planned two-impulse correction.
//!
//! PWM can realize at most the average acceleration U_max T_w / T (the whole thrust
//! window every period). A larger LQR command is flown at that magnitude along its own
//! direction, which scales the feedback by c = authority / |K e| < 1. The in-plane HCW
//! loop with the gain c K is unstable for c below about 0.2 (docs/models/
//! saturation_station_keeping.md), so an error whose command exceeds the authority by
//! more than the hand-off ratio is not left to the LQR.

use crate::actuators::PwmSettings;
use crate::error::{FfError, FfResult};
use crate::Vec3;

/// Largest average acceleration PWM can realize [m/s^2]: U_max over the thrust window of
/// every period.
pub fn pwm_authority_m_s2(max_accel_m_s2: f64, pwm: &PwmSettings) -> f64 {
    max_accel_m_s2 * pwm.thrust_window_s / pwm.period_s
}

/// The command scaled down to `limit` [m/s^2] when it is larger, its direction kept.
pub fn limit_keeping_direction(u: &Vec3, limit: f64) -> Vec3 {
    let m = u.norm();
    if m > limit && m > 0.0 {
        u * (limit / m)
    } else {
        *u
    }
}

/// Command magnitude over the PWM authority [-]; above 1 the PWM saturates.
pub fn saturation_ratio(u: &Vec3, authority_m_s2: f64) -> f64 {
    if authority_m_s2 > 0.0 {
        u.norm() / authority_m_s2
    } else {
        f64::INFINITY
    }
}

/// A hand-off ratio: > 0, or infinite for "never hand off".
pub fn validate_handoff_ratio(ratio: f64) -> FfResult<f64> {
    if ratio > 0.0 && !ratio.is_nan() {
        Ok(ratio)
    } else {
        Err(FfError::invalid(
            "handoff_saturation_ratio",
            ratio,
            "must be > 0 (command over PWM authority; inf never hands off)",
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limit_keeps_direction_and_caps_magnitude() {
        let pwm = PwmSettings {
            period_s: 65.0,
            thrust_window_s: 15.0,
            min_on_time_s: 0.0,
        };
        // 5 mN on 7 kg: 7.142857e-4 m/s^2, times 15/65.
        let a = pwm_authority_m_s2(0.005 / 7.0, &pwm);
        assert!((a - 0.005 / 7.0 * 15.0 / 65.0).abs() < 1e-18);
        let u = Vec3::new(3e-3, -4e-3, 1e-3);
        let l = limit_keeping_direction(&u, a);
        assert!((l.norm() - a).abs() < 1e-18);
        assert!((l.normalize() - u.normalize()).norm() < 1e-15);
        // Below the limit the command is untouched.
        let s = Vec3::new(1e-5, 0.0, 0.0);
        assert_eq!(limit_keeping_direction(&s, a), s);
        assert!((saturation_ratio(&u, a) - u.norm() / a).abs() < 1e-12);
        assert!(validate_handoff_ratio(0.0).is_err());
        assert!(validate_handoff_ratio(f64::NAN).is_err());
        assert!(validate_handoff_ratio(f64::INFINITY).is_ok());
    }
}
