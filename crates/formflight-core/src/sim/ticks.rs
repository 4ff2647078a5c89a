//! Integer-tick time base for the multi-rate scheduler.
//!
//! Time is counted in nanoseconds so that rate groups of 1 s, 5 s, 30 s and 65 s fire
//! exactly on their multiples forever; float seconds only appear in outputs.

use crate::error::{FfError, FfResult};

/// Ticks per second.
pub const TICKS_PER_S: i64 = 1_000_000_000;

/// Convert seconds to ticks, rejecting values that are not a whole number of microseconds.
pub fn ticks_from_s(field: &str, s: f64) -> FfResult<i64> {
    if !s.is_finite() || s <= 0.0 || s > 1e9 {
        return Err(FfError::invalid(
            field,
            s,
            "must be a finite number of seconds in (0, 1e9]",
        ));
    }
    let us = (s * 1e6).round();
    if ((s * 1e6) - us).abs() > 1e-6 {
        return Err(FfError::invalid(
            field,
            s,
            "must be a whole number of microseconds",
        ));
    }
    Ok(us as i64 * 1000)
}

/// The tick nearest to `s` seconds (a time that need not be a whole microsecond).
pub fn ticks_nearest(s: f64) -> i64 {
    (s * TICKS_PER_S as f64).round() as i64
}

pub fn s_from_ticks(t: i64) -> f64 {
    t as f64 / TICKS_PER_S as f64
}

/// A rate group that fires every `period` ticks, starting at tick 0.
#[derive(Debug, Clone, Copy)]
pub struct RateGroup {
    pub period: i64,
}

impl RateGroup {
    pub fn new(field: &str, period_s: f64) -> FfResult<Self> {
        Ok(RateGroup {
            period: ticks_from_s(field, period_s)?,
        })
    }

    #[inline]
    pub fn fires(&self, t: i64) -> bool {
        t.rem_euclid(self.period) == 0
    }

    /// Start tick of the period containing t.
    #[inline]
    pub fn period_start(&self, t: i64) -> i64 {
        t - t.rem_euclid(self.period)
    }
}

/// Require that `slow` is a whole multiple of `fast` (e.g. the PWM period of the GNC period).
pub fn require_multiple(field: &str, slow: RateGroup, fast: RateGroup) -> FfResult<()> {
    if slow.period % fast.period != 0 {
        return Err(FfError::invalid(
            field,
            s_from_ticks(slow.period),
            &format!(
                "must be a whole multiple of {} s",
                s_from_ticks(fast.period)
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rates_never_drift() {
        let g = RateGroup::new("gnc", 5.0).unwrap();
        let p = RateGroup::new("pwm", 65.0).unwrap();
        // After 200 orbits (~1.2e6 s) in 1 s steps, 65 s and 5 s groups still coincide every 65 s.
        let one = ticks_from_s("step", 1.0).unwrap();
        let mut both = 0;
        let n = 1_200_000;
        for k in 0..n {
            let t = k * one;
            if p.fires(t) {
                assert!(g.fires(t));
                both += 1;
            }
        }
        assert_eq!(both, (n + 64) / 65);
        assert!(require_multiple("pwm", p, g).is_ok());
        assert!(require_multiple("pwm", RateGroup::new("x", 7.0).unwrap(), g).is_err());
        assert!(ticks_from_s("step", 0.0).is_err());
    }
}
