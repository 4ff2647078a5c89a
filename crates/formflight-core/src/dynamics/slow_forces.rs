//! Multirate truth: the slowly varying forces sampled along the trajectory, the fast ones
//! at every RK4 stage.
//!
//! Of the full truth, only the central term and the zonal J2..J6 change on the time scale
//! of a 1 s step in a way RK4 must resolve; the rest varies on the time the spacecraft takes
//! to cross the field's shortest wavelength (2 pi R / n: about 270 s for degree 20 in LEO) or
//! the orbit. `SlowForceSampler` holds the last six samples of those slow parts, taken at
//! step starts every `period_s`, and extrapolates them to any stage time with the Lagrange
//! quintic through the samples. Its error grows as (omega T)^6 of a part's amplitude (omega
//! its angular rate along the orbit, T the period); measured over one day in LEO under
//! EGM2008 20 x 20 it moves the orbit by 0.8 mm at T = 10 s (`docs/models/multirate_truth.md`;
//! a cubic gave 3 cm, eight nodes diverge).
//!
//! Slow: the gravity field beyond the closed-form zonals (tesserals and zonals above J6),
//! the Sun and Moon, the atmospheric density, and the solar flux vector behind the shadow.
//! Fast, from the samples: drag and radiation pressure with the spacecraft's attitude (its
//! facets), velocity and mass at the stage. Near the shadow's edge the flux has kinks no
//! polynomial follows, so there every stage is evaluated afresh.

use crate::Vec3;

/// Values of one sample: field remainder (3), third bodies (3), density (1), solar flux
/// vector (3: pressure times the unit Sun direction).
pub const SLOW_VALUES: usize = 10;
/// Samples the extrapolating polynomial passes through.
pub const NODES: usize = 6;

/// The slow parts of the truth at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SlowSample {
    /// Field acceleration beyond the closed-form zonals, GCRF [m/s^2].
    pub field_remainder_gcrf: Vec3,
    /// Sun and Moon perturbation, GCRF [m/s^2].
    pub third_body_gcrf: Vec3,
    /// Atmospheric density [kg/m^3].
    pub density_kg_m3: f64,
    /// Solar radiation pressure times the unit direction to the Sun, GCRF [N/m^2].
    pub solar_flux_gcrf: Vec3,
    /// The spacecraft is within a few periods' motion of the shadow's edge: radiation
    /// pressure is evaluated afresh at every stage instead of from `solar_flux_gcrf`.
    pub near_shadow_edge: bool,
}

impl SlowSample {
    fn values(&self) -> [f64; SLOW_VALUES] {
        let (f, b, s) = (
            self.field_remainder_gcrf,
            self.third_body_gcrf,
            self.solar_flux_gcrf,
        );
        [
            f.x,
            f.y,
            f.z,
            b.x,
            b.y,
            b.z,
            self.density_kg_m3,
            s.x,
            s.y,
            s.z,
        ]
    }

    fn from_values(v: &[f64; SLOW_VALUES], near_shadow_edge: bool) -> Self {
        SlowSample {
            field_remainder_gcrf: Vec3::new(v[0], v[1], v[2]),
            third_body_gcrf: Vec3::new(v[3], v[4], v[5]),
            // A density extrapolated through a steep profile stays physical.
            density_kg_m3: v[6].max(0.0),
            solar_flux_gcrf: Vec3::new(v[7], v[8], v[9]),
            near_shadow_edge,
        }
    }
}

/// The last four samples of one spacecraft's slow forces.
#[derive(Debug, Clone, PartialEq)]
pub struct SlowForceSampler {
    period_s: f64,
    times_s: [f64; NODES],
    values: [[f64; SLOW_VALUES]; NODES],
    len: usize,
    /// The newest sample lies near the shadow's edge: radiation pressure afresh.
    near_shadow_edge: bool,
}

impl SlowForceSampler {
    /// Samples every `period_s` [s] (> 0).
    pub fn new(period_s: f64) -> Self {
        SlowForceSampler {
            period_s,
            times_s: [0.0; NODES],
            values: [[0.0; SLOW_VALUES]; NODES],
            len: 0,
            near_shadow_edge: false,
        }
    }

    /// Whether a step starting at `t_s` takes a new sample: every step until four samples
    /// exist (four samples one step apart extrapolate a period ahead more accurately than
    /// four a period apart), then every period. The spacing stays regular through the
    /// shadow's edge: switching part of the forces to exact evaluation for part of each
    /// orbit would cut the extrapolation error's oscillation short twice per orbit and
    /// leave a net velocity change every orbit (measured: 0.67 m after a day at 10 s,
    /// against 0.03 m without the shadow).
    pub fn due(&self, t_s: f64) -> bool {
        self.len < NODES || t_s >= self.times_s[self.len - 1] + self.period_s - 1e-9
    }

    /// Record the sample taken at `t_s`; a sample at a time not after the newest replaces
    /// it (a step repeated from the same start).
    pub fn push(&mut self, t_s: f64, sample: &SlowSample) {
        if self.len > 0 && t_s <= self.times_s[self.len - 1] {
            self.len -= 1;
            while self.len > 0 && t_s <= self.times_s[self.len - 1] {
                self.len -= 1;
            }
        }
        if self.len == NODES {
            self.times_s.copy_within(1..NODES, 0);
            self.values.copy_within(1..NODES, 0);
            self.len = NODES - 1;
        }
        self.times_s[self.len] = t_s;
        self.values[self.len] = sample.values();
        self.len += 1;
        self.near_shadow_edge = sample.near_shadow_edge;
    }

    /// The slow forces at `t_s` from the samples, or `None` before four samples exist
    /// (the stage is then evaluated afresh: a lower-order extrapolation over the first
    /// steps would leave a velocity error that drifts along-track for the rest of the run).
    pub fn at(&self, t_s: f64) -> Option<SlowSample> {
        if self.len < NODES {
            return None;
        }
        let n = self.len;
        let mut out = [0.0; SLOW_VALUES];
        for i in 0..n {
            let mut w = 1.0;
            for j in 0..n {
                if j != i {
                    w *= (t_s - self.times_s[j]) / (self.times_s[i] - self.times_s[j]);
                }
            }
            for (o, v) in out.iter_mut().zip(&self.values[i]) {
                *o += w * v;
            }
        }
        Some(SlowSample::from_values(&out, self.near_shadow_edge))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample(v: f64) -> SlowSample {
        SlowSample {
            field_remainder_gcrf: Vec3::new(v, 2.0 * v, -v),
            third_body_gcrf: Vec3::repeat(v),
            density_kg_m3: v,
            solar_flux_gcrf: Vec3::new(0.0, v, 0.0),
            near_shadow_edge: false,
        }
    }

    /// The Lagrange polynomial through the samples reproduces any polynomial of degree
    /// NODES - 1 exactly, also when extrapolated a period past its last node.
    #[test]
    fn extrapolation_is_exact_for_quintics() {
        let f = |t: f64| {
            1.5 - 0.2 * t + 0.03 * t * t - 1e-3 * t.powi(3) + 2e-5 * t.powi(4) - 1e-7 * t.powi(5)
        };
        let mut s = SlowForceSampler::new(10.0);
        for t in [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 15.0, 25.0] {
            assert!(s.due(t));
            s.push(t, &sample(f(t)));
        }
        assert!(!s.due(30.0) && s.due(35.0));
        for t in [25.5, 30.0, 35.0] {
            let got = s.at(t).unwrap();
            assert!(
                (got.density_kg_m3 - f(t)).abs() < 1e-11 * f(t).abs().max(1.0),
                "{t}"
            );
            assert!((got.field_remainder_gcrf.y - 2.0 * f(t)).abs() < 1e-11);
        }
    }

    #[test]
    fn first_steps_are_exact_and_the_shadow_flag_follows_the_newest_sample() {
        let mut s = SlowForceSampler::new(10.0);
        assert!(s.at(0.0).is_none());
        for t in 0..NODES - 1 {
            assert!(s.due(t as f64));
            s.push(t as f64, &sample(1.0));
            assert!(s.at(t as f64 + 0.5).is_none());
        }
        let last = (NODES - 1) as f64;
        let mut edge = sample(1.0);
        edge.near_shadow_edge = true;
        s.push(last, &edge);
        assert!(s.at(last + 0.5).unwrap().near_shadow_edge && !s.due(last + 1.0));
        s.push(last + 10.0, &sample(1.0));
        assert!(!s.at(last + 10.5).unwrap().near_shadow_edge);
    }

    #[test]
    fn a_repeated_step_replaces_its_sample() {
        let mut s = SlowForceSampler::new(10.0);
        s.push(0.0, &sample(1.0));
        s.push(1.0, &sample(2.0));
        s.push(1.0, &sample(3.0));
        assert_eq!(s.len, 2);
        for t in 2..NODES {
            s.push(t as f64, &sample(3.0));
        }
        assert_eq!(s.at(1.0).unwrap().density_kg_m3, 3.0);
    }
}
