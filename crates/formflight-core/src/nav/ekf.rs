//! Extended Kalman filter on the inertial states of both spacecraft (eqs. 25-26).
//!
//! State X = [R_c, V_c, R_d, V_d] (ECI, 12). Time update: each spacecraft is propagated by
//! the onboard force model with RK4, known thrust included; the covariance with the
//! transition matrix of the linearized dynamics, F = I + A dt + A^2 dt^2 / 2 with
//! A = [[0, I], [G, 0]] and G the gravity gradient, plus white-acceleration process noise
//! and the noise of the known burns' execution errors. Measurement update: absolute and
//! relative GPS data are linear in X, processed one channel at a time (the channels'
//! noises are independent), each with the Joseph form
//! P+ = (I - k h) P (I - k h)^T + k r k^T, expanded to O(n^2) for a scalar channel.

use super::navigator::KnownBurn;
use crate::dynamics::ForceModel;
use crate::integrators::rk4_advance;
use crate::{State6, Vec3};
use nalgebra::{SMatrix, SVector};

pub type Vec12 = SVector<f64, 12>;
pub type Mat12 = SMatrix<f64, 12, 12>;
type Mat6 = SMatrix<f64, 6, 6>;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EkfTuning {
    /// White process acceleration 1-sigma density of the chief [m/s^2/sqrt(Hz)].
    pub chief_accel_psd: f64,
    /// Same for the deputy.
    pub deputy_accel_psd: f64,
    /// Correlation rho of the two white accelerations [-], in [0, 1]. A model error both
    /// spacecraft feel alike (the field beyond the onboard model, the Sun and Moon) is
    /// common to both: the relative state then gets the density
    /// q_rel^2 = q_c^2 + q_d^2 - 2 rho q_c q_d instead of the sum of the absolute ones.
    pub accel_correlation: f64,
    /// Relative 1-sigma thrust execution error (magnitude and per-axis direction) that
    /// the filter assumes for known burns [-].
    pub burn_error_sigma: f64,
    /// Measurement noise the filter assumes, as a multiple of the true sigmas (> 1
    /// trusts the propagator more, as FIONA does).
    pub r_scale: f64,
}

#[derive(Debug, Clone)]
pub struct FormationEkf {
    pub x: Vec12,
    pub p: Mat12,
    pub tuning: EkfTuning,
    model: ForceModel,
    step_s: f64,
}

fn split(x: &Vec12) -> (State6, State6) {
    (
        State6::from_iterator(x.iter().take(6).copied()),
        State6::from_iterator(x.iter().skip(6).copied()),
    )
}

impl FormationEkf {
    pub fn new(x0: Vec12, p0: Mat12, tuning: EkfTuning, model: ForceModel, step_s: f64) -> Self {
        FormationEkf {
            x: x0,
            p: p0,
            tuning,
            model,
            step_s,
        }
    }

    pub fn model(&self) -> &ForceModel {
        &self.model
    }

    pub fn chief(&self) -> State6 {
        split(&self.x).0
    }

    pub fn deputy(&self) -> State6 {
        split(&self.x).1
    }

    fn transition(&self, s: &State6, dt: f64) -> Mat6 {
        let g = self
            .model
            .gravity
            .accel_jacobian(&Vec3::new(s[0], s[1], s[2]));
        let mut a = Mat6::zeros();
        a.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&nalgebra::Matrix3::identity());
        a.fixed_view_mut::<3, 3>(3, 0).copy_from(&g);
        Mat6::identity() + a * dt + a * a * (0.5 * dt * dt)
    }

    fn white_accel_q(psd: f64, dt: f64) -> Mat6 {
        let q = psd * psd;
        let mut m = Mat6::zeros();
        for k in 0..3 {
            m[(k, k)] = q * dt.powi(3) / 3.0;
            m[(k, k + 3)] = q * dt * dt / 2.0;
            m[(k + 3, k)] = q * dt * dt / 2.0;
            m[(k + 3, k + 3)] = q * dt;
        }
        m
    }

    /// Propagate by dt with the known deputy burns.
    pub fn time_update(&mut self, dt: f64, burns: &[KnownBurn]) {
        if dt <= 0.0 {
            return;
        }
        let (c, d) = split(&self.x);
        let fc = self.transition(&c, dt);
        let fd = self.transition(&d, dt);
        let zero = Vec3::zeros();
        let m = &self.model;
        let gc = |_t: f64, x: &State6, _mid: f64| m.derivative(x, &zero);
        let mut events = Vec::with_capacity(2 * burns.len());
        for b in burns {
            events.push(b.start_s);
            events.push(b.start_s + b.duration_s);
        }
        let gd = |_t: f64, x: &State6, mid: f64| {
            let mut u = zero;
            for b in burns {
                if mid > b.start_s && mid < b.start_s + b.duration_s {
                    u += b.accel_eci;
                }
            }
            m.derivative(x, &u)
        };
        let c1 = rk4_advance(&gc, 0.0, &c, dt, self.step_s, &[]);
        let d1 = rk4_advance(&gd, 0.0, &d, dt, self.step_s, &events);
        self.x.fixed_rows_mut::<6>(0).copy_from(&c1);
        self.x.fixed_rows_mut::<6>(6).copy_from(&d1);
        // Covariance: F block-diagonal, so transform each 6x6 block.
        let pcc = self.p.fixed_view::<6, 6>(0, 0).into_owned();
        let pcd = self.p.fixed_view::<6, 6>(0, 6).into_owned();
        let pdd = self.p.fixed_view::<6, 6>(6, 6).into_owned();
        let mut qd = Self::white_accel_q(self.tuning.deputy_accel_psd, dt);
        for b in burns {
            // Execution error of a firing: a velocity error of sigma |a| D per axis for a
            // firing of on-time D. A part of length du carries the share du / D of that
            // variance, so the parts of a firing add up to the whole; each part has
            // moved the position by its error times the time left after its midpoint.
            let (s0, du) = (b.start_s, b.duration_s);
            let whole = b.firing_duration_s.max(du);
            let s2 = (self.tuning.burn_error_sigma * b.accel_eci.norm()).powi(2) * du * whole;
            let tau = (dt - (s0 + 0.5 * du)).max(0.0);
            for k in 0..3 {
                qd[(k, k)] += s2 * tau * tau;
                qd[(k, k + 3)] += s2 * tau;
                qd[(k + 3, k)] += s2 * tau;
                qd[(k + 3, k + 3)] += s2;
            }
        }
        let ncc = fc * pcc * fc.transpose() + Self::white_accel_q(self.tuning.chief_accel_psd, dt);
        let ncd = fc * pcd * fd.transpose()
            + Self::white_accel_q(
                (self.tuning.accel_correlation
                    * self.tuning.chief_accel_psd
                    * self.tuning.deputy_accel_psd)
                    .sqrt(),
                dt,
            );
        let ndd = fd * pdd * fd.transpose() + qd;
        self.p.fixed_view_mut::<6, 6>(0, 0).copy_from(&ncc);
        self.p.fixed_view_mut::<6, 6>(0, 6).copy_from(&ncd);
        self.p
            .fixed_view_mut::<6, 6>(6, 0)
            .copy_from(&ncd.transpose());
        self.p.fixed_view_mut::<6, 6>(6, 6).copy_from(&ndd);
    }

    /// Process the 18 GPS channels [chief(6), deputy(6), rel pos(3), rel vel(3)] with
    /// variances `r` (already scaled). Channels with a non-positive variance are skipped.
    pub fn measurement_update(&mut self, z: &[f64; 18], r: &[f64; 18]) {
        for ch in 0..18 {
            if r[ch] <= 0.0 {
                continue;
            }
            // h has one or two non-zero entries: +1 on a state, or (+1 deputy, -1 chief).
            // Relative channel k (0..2 position, 3..5 velocity) reads deputy[k] - chief[k].
            let (i_pos, i_neg) = if ch < 12 {
                (ch, None)
            } else {
                (6 + ch - 12, Some(ch - 12))
            };
            let hx = self.x[i_pos] - i_neg.map_or(0.0, |j| self.x[j]);
            // ph = P h^T
            let mut ph = Vec12::zeros();
            for i in 0..12 {
                ph[i] = self.p[(i, i_pos)] - i_neg.map_or(0.0, |j| self.p[(i, j)]);
            }
            let hph = ph[i_pos] - i_neg.map_or(0.0, |j| ph[j]);
            let s = hph + r[ch];
            if s.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
                continue;
            }
            let k = ph / s;
            self.x += k * (z[ch] - hx);
            // Joseph form for a scalar channel: P - k ph^T - ph k^T + s k k^T, element by
            // element in place (the same operations in the same order as the matrix
            // expression, without its four 12x12 temporaries).
            for j in 0..12 {
                let (kj, phj) = (k[j], ph[j]);
                for i in 0..12 {
                    let v = self.p[(i, j)] - k[i] * phj - ph[i] * kj + (k[i] * kj) * s;
                    self.p[(i, j)] = v;
                }
            }
        }
        // Keep exact symmetry against round-off.
        for j in 0..12 {
            for i in 0..j {
                let v = (self.p[(i, j)] + self.p[(j, i)]) * 0.5;
                self.p[(i, j)] = v;
                self.p[(j, i)] = v;
            }
        }
    }

    /// Normalized estimation error squared against a truth state.
    pub fn nees(&self, truth: &Vec12) -> f64 {
        let e = self.x - truth;
        match self.p.cholesky() {
            Some(ch) => e.dot(&ch.solve(&e)),
            None => f64::NAN,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn correlated_accelerations_give_the_relative_state_the_difference_density() {
        // From P = 0 one time update leaves P = Q, so the relative velocity's variance per
        // axis is the relative density times dt: (q_c^2 + q_d^2 - 2 rho q_c q_d) dt.
        let (qc, qd, rho, dt) = (1.7e-3, 1.2e-3, 0.93, 5.0);
        let mut x = Vec12::zeros();
        x[0] = 7.0e6;
        x[4] = 7.546e3;
        x[6] = 7.0e6;
        x[7] = 100.0;
        x[10] = 7.546e3;
        let tuning = EkfTuning {
            chief_accel_psd: qc,
            deputy_accel_psd: qd,
            accel_correlation: rho,
            burn_error_sigma: 0.0,
            r_scale: 1.0,
        };
        let mut f = FormationEkf::new(
            x,
            Mat12::zeros(),
            tuning,
            ForceModel::new(crate::dynamics::Gravity::point_mass(), None),
            1.0,
        );
        f.time_update(dt, &[]);
        let p = &f.p;
        for k in 0..3 {
            let (vc, vd) = (3 + k, 9 + k);
            let rel_vel = p[(vd, vd)] + p[(vc, vc)] - 2.0 * p[(vc, vd)];
            let want = (qc * qc + qd * qd - 2.0 * rho * qc * qd) * dt;
            assert!(
                (rel_vel - want).abs() <= 1e-12 * want,
                "{rel_vel} vs {want}"
            );
            assert!((p[(vc, vc)] - qc * qc * dt).abs() <= 1e-12 * qc * qc * dt);
            let (pc, pd) = (k, 6 + k);
            let rel_pos = p[(pd, pd)] + p[(pc, pc)] - 2.0 * p[(pc, pd)];
            let want_pos = (qc * qc + qd * qd - 2.0 * rho * qc * qd) * dt.powi(3) / 3.0;
            assert!((rel_pos - want_pos).abs() <= 1e-12 * want_pos);
        }
    }
    use nalgebra::Matrix1;

    #[test]
    fn scalar_joseph_matches_full_form() {
        // Random SPD P and the first relative-position channel.
        let mut p = Mat12::identity();
        for i in 0..12 {
            for j in 0..12 {
                p[(i, j)] += 0.1 * ((i * 7 + j * 3) % 5) as f64 / 5.0
                    * if i == j { 1.0 } else { 0.0 }
                    + 0.01 * ((i + j) % 3) as f64;
            }
        }
        p = p * p.transpose();
        let mut h = SMatrix::<f64, 1, 12>::zeros();
        h[6] = 1.0;
        h[0] = -1.0;
        let r = 0.3;
        let s = (h * p * h.transpose())[0] + r;
        let k = p * h.transpose() / s;
        let a = Mat12::identity() - k * h;
        let full = a * p * a.transpose() + k * Matrix1::new(r) * k.transpose();
        let tuning = EkfTuning {
            chief_accel_psd: 0.0,
            deputy_accel_psd: 0.0,
            accel_correlation: 0.0,
            burn_error_sigma: 0.0,
            r_scale: 1.0,
        };
        let mut f = FormationEkf::new(
            Vec12::zeros(),
            p,
            tuning,
            ForceModel::new(crate::dynamics::Gravity::point_mass(), None),
            1.0,
        );
        let mut z = [0.0; 18];
        let mut rr = [0.0; 18];
        z[12] = 1.0;
        rr[12] = r;
        f.measurement_update(&z, &rr);
        assert!((f.p - full).norm() < 1e-12 * full.norm());
        assert!(((f.x - k * 1.0).norm()) < 1e-12);
    }
}
