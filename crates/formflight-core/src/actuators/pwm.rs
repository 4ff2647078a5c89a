//! Pulse-width modulation of a constant thrust (eqs. 22-24).
//!
//! A commanded acceleration u held over a PWM period T is realized by firing at U_max for
//! t_on = |u| / U_max * T, so that the impulse per period matches |u| T. The firing must
//! fit in the thrust window that the attitude slew leaves at the end of each period;
//! firings shorter than the minimum on-time (the minimum impulse bit over the thrust)
//! are dropped.

use crate::error::{require_non_negative, require_positive, FfError, FfResult};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PwmSettings {
    /// PWM period [s] (CanX-4&5: 65).
    pub period_s: f64,
    /// Time at the end of each period in which the thruster may fire [s]; the rest is
    /// for slewing (CanX-4&5: 65 - 50 = 15).
    pub thrust_window_s: f64,
    /// Shortest firing the valve can make [s].
    pub min_on_time_s: f64,
}

impl PwmSettings {
    pub fn validate(&self) -> FfResult<()> {
        require_positive("pwm_period_s", self.period_s)?;
        require_positive("thrust_window_s", self.thrust_window_s)?;
        require_non_negative("min_on_time_s", self.min_on_time_s)?;
        if self.thrust_window_s > self.period_s {
            return Err(FfError::invalid(
                "thrust_window_s",
                self.thrust_window_s,
                &format!("must not exceed pwm_period_s = {}", self.period_s),
            ));
        }
        Ok(())
    }

    /// Offset of the thrust window from the period start [s].
    pub fn window_start_s(&self) -> f64 {
        self.period_s - self.thrust_window_s
    }
}

/// On-time for command magnitude `u_norm` [m/s^2] with U_max [m/s^2] (eq. 22), clipped
/// to the thrust window and zeroed below the minimum on-time [s].
pub fn on_time_s(u_norm: f64, u_max: f64, pwm: &PwmSettings) -> f64 {
    if !(u_norm.is_finite() && u_max > 0.0) {
        return 0.0;
    }
    let t = (u_norm / u_max * pwm.period_s).min(pwm.thrust_window_s);
    if t < pwm.min_on_time_s {
        0.0
    } else {
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn impulse_matches_command_and_clips() {
        let p = PwmSettings {
            period_s: 65.0,
            thrust_window_s: 15.0,
            min_on_time_s: 0.02,
        };
        let umax = 0.005 / 7.0;
        let u = 1e-5;
        let t = on_time_s(u, umax, &p);
        assert!((t * umax - u * 65.0).abs() < 1e-15);
        assert_eq!(on_time_s(1.0, umax, &p), 15.0);
        assert_eq!(on_time_s(1e-9, umax, &p), 0.0);
    }
}
