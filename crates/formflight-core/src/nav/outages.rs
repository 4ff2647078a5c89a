//! GPS blackouts (section 7): while the receivers of both spacecraft do not track the same
//! four or more GPS satellites, no absolute or relative data arrive.
//!
//! The random process draws, orbit by orbit, a whole number of outages uniform in
//! [count_min, count_max], each starting at a uniform time within the orbit and lasting a
//! log-uniform time in [duration_min_s, duration_max_s] (short outages are the common
//! case), followed by the receiver warm start. Overlapping outages merge. Optionally,
//! outages are instead tied to attitude slews larger than a threshold angle.

use crate::error::{require_non_negative, require_positive, FfError, FfResult};
use rand::{Rng, RngExt};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutageSettings {
    pub enabled: bool,
    /// Outages per orbit, drawn uniformly between these whole numbers (paper: 20-50).
    pub count_min: u32,
    pub count_max: u32,
    /// Outage durations [s] (paper: 5-360).
    pub duration_min_s: f64,
    pub duration_max_s: f64,
    /// Warm start after each outage before data return [s] (paper: ~30).
    pub warm_start_s: f64,
    /// Orbit period used to lay out the outages [s].
    pub orbit_period_s: f64,
    /// Instead of the random process, start an outage at every slew larger than this [rad]
    /// (0 disables), lasting slew angle / slew rate plus the warm start.
    pub slew_threshold_rad: f64,
    /// Instead of the random process, the deputy's antenna decides: no data while its
    /// boresight is more than this off the zenith, and a warm start after (None: off) [rad].
    pub antenna_mask_rad: Option<f64>,
}

impl OutageSettings {
    pub fn validate(&self) -> FfResult<()> {
        if !self.enabled {
            return Ok(());
        }
        if self.count_min > self.count_max {
            return Err(FfError::invalid(
                "outages.count_min",
                self.count_min,
                &format!("must not exceed count_max = {}", self.count_max),
            ));
        }
        require_positive("outages.duration_min_s", self.duration_min_s)?;
        require_positive("outages.duration_max_s", self.duration_max_s)?;
        if self.duration_min_s > self.duration_max_s {
            return Err(FfError::invalid(
                "outages.duration_min_s",
                self.duration_min_s,
                &format!("must not exceed duration_max_s = {}", self.duration_max_s),
            ));
        }
        require_non_negative("outages.warm_start_s", self.warm_start_s)?;
        require_positive("outages.orbit_period_s", self.orbit_period_s)?;
        require_non_negative("outages.slew_threshold_rad", self.slew_threshold_rad)?;
        if let Some(m) = self.antenna_mask_rad {
            if !(0.0..=std::f64::consts::FRAC_PI_2).contains(&m) {
                return Err(FfError::invalid(
                    "navigation.gps.antenna_mask_deg",
                    m.to_degrees(),
                    "in [0, 90] deg (the boresight's largest angle off the zenith)",
                ));
            }
        }
        Ok(())
    }
}

/// Sorted, merged intervals [start, end) without data [s].
#[derive(Debug, Clone, Default)]
pub struct OutageTimeline {
    pub intervals: Vec<(f64, f64)>,
    cursor: usize,
}

impl OutageTimeline {
    /// Draw the random outages for [0, horizon_s).
    pub fn random<R: Rng>(s: &OutageSettings, horizon_s: f64, rng: &mut R) -> Self {
        let mut iv = Vec::new();
        if s.enabled && s.slew_threshold_rad == 0.0 && s.antenna_mask_rad.is_none() {
            let orbits = (horizon_s / s.orbit_period_s).ceil() as usize;
            let (lo, hi) = (s.duration_min_s.ln(), s.duration_max_s.ln());
            for k in 0..orbits {
                let n = crate::rng::uniform_u32_inclusive(rng, s.count_min, s.count_max);
                for _ in 0..n {
                    let t0 = (k as f64 + rng.random::<f64>()) * s.orbit_period_s;
                    let d = (lo + (hi - lo) * rng.random::<f64>()).exp();
                    iv.push((t0, t0 + d + s.warm_start_s));
                }
            }
        }
        let mut tl = OutageTimeline {
            intervals: iv,
            cursor: 0,
        };
        tl.normalize();
        tl
    }

    fn normalize(&mut self) {
        self.intervals
            .sort_by(|a, b| a.0.partial_cmp(&b.0).unwrap_or(std::cmp::Ordering::Equal));
        let mut merged: Vec<(f64, f64)> = Vec::with_capacity(self.intervals.len());
        for &(a, b) in &self.intervals {
            match merged.last_mut() {
                Some(last) if a <= last.1 => last.1 = last.1.max(b),
                _ => merged.push((a, b)),
            }
        }
        self.intervals = merged;
        self.cursor = 0;
    }

    /// Add outages at given times and re-merge.
    pub fn add_all(&mut self, intervals: &[(f64, f64)]) {
        self.intervals.extend_from_slice(intervals);
        self.normalize();
    }

    /// Add an outage (slew-tied mode); intervals must arrive in time order.
    pub fn push(&mut self, start_s: f64, end_s: f64) {
        if self.intervals.last().is_some_and(|l| start_s < l.0) {
            // Out of order (a scheduled outage lies ahead): insert and re-merge.
            self.add_all(&[(start_s, end_s)]);
            return;
        }
        match self.intervals.last_mut() {
            Some(last) if start_s <= last.1 => last.1 = last.1.max(end_s),
            _ => self.intervals.push((start_s, end_s)),
        }
    }

    /// Whether data are available at t (queries must be non-decreasing in t).
    pub fn available(&mut self, t_s: f64) -> bool {
        while self.cursor < self.intervals.len() && self.intervals[self.cursor].1 <= t_s {
            self.cursor += 1;
        }
        match self.intervals.get(self.cursor) {
            Some(&(a, b)) => !(t_s >= a && t_s < b),
            None => true,
        }
    }

    /// Fraction of [0, horizon) without data.
    pub fn outage_fraction(&self, horizon_s: f64) -> f64 {
        let total: f64 = self
            .intervals
            .iter()
            .map(|&(a, b)| (b.min(horizon_s) - a.max(0.0)).max(0.0))
            .sum();
        total / horizon_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::stream;

    #[test]
    fn counts_and_durations_follow_settings() {
        let s = OutageSettings {
            enabled: true,
            count_min: 20,
            count_max: 50,
            duration_min_s: 5.0,
            duration_max_s: 360.0,
            warm_start_s: 0.0,
            orbit_period_s: 5860.0,
            slew_threshold_rad: 0.0,
            antenna_mask_rad: None,
        };
        let mut rng = stream(1, 0, 3);
        let tl = OutageTimeline::random(&s, 100.0 * 5860.0, &mut rng);
        // Merging only lowers the count; before merging the mean is 35 an orbit.
        let per_orbit = tl.intervals.len() as f64 / 100.0;
        assert!(per_orbit > 10.0 && per_orbit <= 35.0 * 1.1, "{per_orbit}");
        // Log-uniform mean duration: (360 - 5) / ln(72) = 83 s; covered fraction below the
        // 35 * 83 / 5860 = 0.5 of non-overlapping outages.
        let f = tl.outage_fraction(100.0 * 5860.0);
        assert!(f > 0.3 && f < 0.5, "{f}");
    }
}
