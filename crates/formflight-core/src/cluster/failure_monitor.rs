//! Detecting a failed member from the residual between where a chaser senses it and where
//! it predicts it (`docs/models/cluster_navigation.md`, "Failed satellites").
//!
//! A formed member holds its place relative to the lead (the field or its station keeping
//! keeps it there), so each chaser predicts a member's offset from the lead, in its own
//! Hill axes, as the mean of the offsets it sensed over a window of W cycles that ended W
//! cycles ago: the mean beats the sensor noise down by sqrt(W), and the lag keeps a fresh
//! drift out of the prediction. A member is watched once it has held its place (every
//! residual within `residual_m` for W cycles: a gathering chaser is not yet a member); a
//! watched member whose residual exceeds `residual_m` on `CONFIRM_CYCLES` consecutive cycles
//! is excluded from then on. Whether it stopped navigating or its orbit decays, it then
//! leaves its place: a stopped one drifts under the gravity gradient of its offset, a
//! decaying one under its extra drag, (3/2) a t^2 along-track (HCW).

use crate::{Mat3, Vec3};
use std::collections::VecDeque;

/// Consecutive misses that exclude a watched member: one outlier of the sensor is not a
/// failure, two in a row at a threshold many sigma out is.
pub const CONFIRM_CYCLES: usize = 2;

/// The `[monitor]` table, resolved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MonitorParams {
    /// Residual that counts as a miss [m].
    pub residual_m: f64,
    /// Window of the prediction, and its lag, in planning cycles [-].
    pub window_cycles: usize,
}

/// One chaser's watch over the other members.
#[derive(Debug, Clone)]
pub struct FailureMonitor {
    /// Per satellite, the offsets from the lead of the last 2 W cycles (None: not sensed).
    offsets: Vec<VecDeque<Option<Vec3>>>,
    held: Vec<usize>,
    misses: Vec<usize>,
    /// Members that held their place for a window (their residual is checked).
    pub watched: Vec<bool>,
    /// Members excluded, and when [s].
    pub excluded_t_s: Vec<Option<f64>>,
    /// Each member's last residual [m] (NaN before a prediction exists).
    pub residual_m: Vec<f64>,
}

impl FailureMonitor {
    pub fn new(n_satellites: usize) -> Self {
        FailureMonitor {
            offsets: vec![VecDeque::new(); n_satellites],
            held: vec![0; n_satellites],
            misses: vec![0; n_satellites],
            watched: vec![false; n_satellites],
            excluded_t_s: vec![None; n_satellites],
            residual_m: vec![f64::NAN; n_satellites],
        }
    }

    pub fn is_excluded(&self, j: usize) -> bool {
        self.excluded_t_s[j].is_some()
    }

    /// One planning cycle at `t_s`: `hill_from_eci` the observer's Hill axes, `sensed` its
    /// (index, ECI relative position) of the others. Without the lead sensed there is no
    /// offset to check; every history gets a gap.
    pub fn update(
        &mut self,
        t_s: f64,
        lead: usize,
        hill_from_eci: &Mat3,
        sensed: &[(usize, Vec3)],
        p: &MonitorParams,
    ) {
        let w = p.window_cycles.max(1);
        let lead_rel = sensed.iter().find(|(j, _)| *j == lead).map(|(_, r)| *r);
        for j in 0..self.offsets.len() {
            if j == lead || self.is_excluded(j) {
                continue;
            }
            let off = lead_rel.and_then(|l| {
                sensed
                    .iter()
                    .find(|(k, _)| *k == j)
                    .map(|(_, r)| hill_from_eci * (r - l))
            });
            let hist = &mut self.offsets[j];
            if let (Some(o), Some(pred)) = (off, lagged_mean(hist, w)) {
                let res = (o - pred).norm();
                self.residual_m[j] = res;
                if res <= p.residual_m {
                    self.held[j] += 1;
                    self.misses[j] = 0;
                } else {
                    self.held[j] = 0;
                    self.misses[j] += 1;
                }
                if self.held[j] >= w {
                    self.watched[j] = true;
                }
                if self.watched[j] && self.misses[j] >= CONFIRM_CYCLES {
                    self.excluded_t_s[j] = Some(t_s);
                }
            }
            hist.push_back(off);
            while hist.len() > 2 * w {
                hist.pop_front();
            }
        }
    }
}

/// Mean of the oldest W of the last 2 W offsets, when all 2 W are there and sensed.
fn lagged_mean(hist: &VecDeque<Option<Vec3>>, w: usize) -> Option<Vec3> {
    if hist.len() < 2 * w {
        return None;
    }
    let mut sum = Vec3::zeros();
    for o in hist.iter().take(w) {
        sum += (*o)?;
    }
    Some(sum / w as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};
    use rand_pcg::Pcg64Mcg;

    const N_RAD_S: f64 = 1.1e-3;
    const PERIOD_S: f64 = 30.0;

    /// HCW response, from rest at the origin, to a constant along-track acceleration `f`
    /// (closed form of x'' - 2n y' - 3n^2 x = 0, y'' + 2n x' = f): the along-track term
    /// grows as -(3/2) f t^2 once n t is not small.
    fn hcw_constant_along_track(f: f64, t: f64) -> Vec3 {
        let n = N_RAD_S;
        let nt = n * t;
        Vec3::new(
            2.0 * f / (n * n) * (nt - nt.sin()),
            f / (n * n) * (4.0 * (1.0 - nt.cos()) - 1.5 * nt * nt),
            0.0,
        )
    }

    /// A member held one spacing behind the lead (an HCW equilibrium) that fails at
    /// `t_fail` and from then decelerates at `f` along-track; sensed with `sigma` per axis.
    fn run(f: f64, sigma: f64, seed: u64, p: &MonitorParams) -> (FailureMonitor, f64) {
        let t_fail = 3000.0;
        let place = Vec3::new(0.0, -1000.0, 0.0);
        let mut rng = Pcg64Mcg::seed_from_u64(seed);
        let mut noise = || {
            let mut z = || -> f64 { StandardNormal.sample(&mut rng) };
            Vec3::new(z(), z(), z()) * sigma
        };
        let mut m = FailureMonitor::new(3);
        let lead = Vec3::new(0.0, 500.0, 0.0);
        for k in 0..400 {
            let t = k as f64 * PERIOD_S;
            let drift = if t > t_fail {
                hcw_constant_along_track(f, t - t_fail)
            } else {
                Vec3::zeros()
            };
            let sensed = [(0, lead + noise()), (2, lead + place + drift + noise())];
            m.update(t, 0, &Mat3::identity(), &sensed, p);
        }
        (m, t_fail)
    }

    /// Second method for the detection time: the rule applied to the noise-free closed
    /// form, scanned on the planning grid.
    fn predicted_detection_s(f: f64, t_fail: f64, p: &MonitorParams) -> f64 {
        let w = p.window_cycles;
        let at = |k: i64| {
            let t = k as f64 * PERIOD_S - t_fail;
            if t > 0.0 {
                hcw_constant_along_track(f, t)
            } else {
                Vec3::zeros()
            }
        };
        let mut misses = 0;
        for k in 0..1000i64 {
            let pred: Vec3 = (k - 2 * w as i64..k - w as i64).map(at).sum::<Vec3>() / w as f64;
            misses = if (at(k) - pred).norm() > p.residual_m {
                misses + 1
            } else {
                0
            };
            if misses == CONFIRM_CYCLES {
                return k as f64 * PERIOD_S;
            }
        }
        f64::INFINITY
    }

    #[test]
    fn decaying_member_is_excluded_when_the_hcw_drift_leaves_the_threshold() {
        // A deployed panel: 1e-4 m/s^2 more drag than the lead. The closed form gives the
        // detection time; 1 m sensor noise (0.3 m on a 10-cycle mean) moves it at most a
        // cycle. (Measured: 1440 s after the failure, at n t = 1.6, where the radial drop
        // 2 f / n^2 (n t - sin n t) dominates; the along-track terms nearly cancel there
        // before -(3/2) f t^2 takes over.)
        let p = MonitorParams {
            residual_m: 60.0,
            window_cycles: 10,
        };
        let f = -1e-4;
        let t_pred = predicted_detection_s(f, 3000.0, &p);
        for seed in 0..5 {
            let (m, t_fail) = run(f, 1.0, seed, &p);
            let t_det = m.excluded_t_s[2].expect("the decaying member is excluded");
            assert!((t_det - t_pred).abs() <= PERIOD_S, "{t_det} vs {t_pred}");
            assert!(t_det - t_fail < 1500.0, "{}", t_det - t_fail);
            assert!(m.watched[2]);
        }
    }

    #[test]
    fn member_holding_its_place_is_never_excluded() {
        // No failure (f = 0): over 400 cycles and 20 noise seeds no exclusion (the
        // threshold is 60 m against a residual of ~1.7 m rms).
        let p = MonitorParams {
            residual_m: 60.0,
            window_cycles: 10,
        };
        for seed in 0..20 {
            let (m, _) = run(0.0, 1.0, seed, &p);
            assert!(m.watched[2]);
            assert!(m.excluded_t_s.iter().all(|e| e.is_none()), "seed {seed}");
        }
    }

    #[test]
    fn a_gathering_chaser_is_not_watched_and_the_lead_never_is() {
        // Closing at 5 m/s (150 m per cycle): never held its place, so never excluded.
        let p = MonitorParams {
            residual_m: 60.0,
            window_cycles: 10,
        };
        let mut m = FailureMonitor::new(3);
        for k in 0..100 {
            let t = k as f64 * PERIOD_S;
            let sensed = [(0, Vec3::zeros()), (2, Vec3::new(0.0, 50e3 - 5.0 * t, 0.0))];
            m.update(t, 0, &Mat3::identity(), &sensed, &p);
        }
        assert!(!m.watched[2] && !m.is_excluded(2));
        assert!(!m.watched[0] && !m.is_excluded(0));
    }
}
