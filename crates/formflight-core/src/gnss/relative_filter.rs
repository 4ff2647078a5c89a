//! Relative navigation from single-differenced GPS carrier phase with float ambiguities.
//!
//! State: deputy-minus-chief position and velocity in GCRF [m, m/s], the receiver clock-bias
//! difference and its rate [m, m/s], and per satellite both receivers track three states: the
//! single-difference carrier ambiguity [m] and the single-difference code and carrier multipath
//! [m], first-order Gauss–Markov like the receivers' own (treating time-correlated multipath as
//! white noise would make the filter overconfident: an average NEES of 25 instead of 6 over 30
//! runs of one orbit). Single differences (deputy minus chief, same satellite)
//! cancel the satellite's clock and orbit errors and, over baselines of kilometres, the
//! ionosphere; what remains is the relative geometry, the clock difference, the ambiguity
//! (integer cycles plus the two receivers' phase-bias difference) and the two receivers'
//! multipath and thermal noise. An ambiguity state is created at every (re)acquisition or slip
//! of either receiver from the phase-minus-code difference and removed when the satellite leaves
//! common view. Optionally double-difference ambiguities whose float estimate is within a
//! sigma gate of an integer are fixed (sigma-gated rounding, not a full LAMBDA search).
//!
//! The relative dynamics are the gradient of the onboard gravity model (the paper's J2..J6) at
//! the chief, with white process acceleration noise standing for what the filter does not know
//! (differential drag and radiation pressure, thrust errors, the truth's higher harmonics).
//! The J2 part of the gradient matters: left out, it is a 7e-7 m/s^2 error at 100 m that forces
//! the process noise up to 1e-10 m^2/s^3.

use super::receiver::{Observation, ReceiverSettings, L1_WAVELENGTH_M, SPEED_OF_LIGHT_M_S};
use crate::dynamics::Gravity;
use crate::error::{require_non_negative, require_positive, FfResult};
use crate::Vec3;
use nalgebra::{DMatrix, DVector, Matrix3};

const BASE: usize = 8;
/// States per tracked satellite: ambiguity, code multipath, carrier multipath.
const PER_SAT: usize = 3;
/// Variance of a new ambiguity [m^2]: diffuse against the code (metres) and the phase (mm).
const NEW_AMBIGUITY_VAR_M2: f64 = 1.0e4;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelativeFilterSettings {
    /// White relative-acceleration noise PSD [m^2/s^3].
    pub accel_psd_m2_s3: f64,
    /// Initial 1-sigma of relative position [m] and velocity [m/s].
    pub init_pos_sigma_m: f64,
    pub init_vel_sigma_m_s: f64,
    /// Fix double-difference ambiguities whose float 1-sigma is below `fix_sigma_cycles`
    /// and whose distance to the nearest integer is below `fix_max_fraction`.
    pub fix_ambiguities: bool,
    pub fix_sigma_cycles: f64,
    pub fix_max_fraction: f64,
}

impl Default for RelativeFilterSettings {
    fn default() -> Self {
        RelativeFilterSettings {
            accel_psd_m2_s3: 1e-14,
            init_pos_sigma_m: 5.0,
            init_vel_sigma_m_s: 0.05,
            fix_ambiguities: false,
            fix_sigma_cycles: 0.04,
            fix_max_fraction: 0.12,
        }
    }
}

impl RelativeFilterSettings {
    pub fn validate(&self) -> FfResult<()> {
        require_non_negative("gnss.filter_accel_psd_m2_s3", self.accel_psd_m2_s3)?;
        require_positive("gnss.filter_init_pos_sigma_m", self.init_pos_sigma_m)?;
        require_positive("gnss.filter_init_vel_sigma_m_s", self.init_vel_sigma_m_s)?;
        require_positive("gnss.fix_sigma_cycles", self.fix_sigma_cycles)?;
        require_positive("gnss.fix_max_fraction", self.fix_max_fraction)?;
        Ok(())
    }
}

#[derive(Debug, Clone, Copy)]
struct AmbiguityState {
    sat: usize,
    fixed: bool,
}

/// The filter.
#[derive(Debug, Clone)]
pub struct RelativeCarrierFilter {
    settings: RelativeFilterSettings,
    rx: ReceiverSettings,
    gravity: Gravity,
    x: DVector<f64>,
    p: DMatrix<f64>,
    amb: Vec<AmbiguityState>,
    last_t_s: Option<f64>,
    last_chief_pos: Vec3,
}

/// What the filter reports after an epoch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelativeEstimate {
    pub rel_pos_gcrf_m: Vec3,
    pub rel_vel_gcrf_m_s: Vec3,
    /// Covariance of [rel_pos, rel_vel], row-major.
    pub cov6: [f64; 36],
    pub n_common: usize,
    pub n_ambiguities: usize,
    pub n_fixed: usize,
}

impl RelativeCarrierFilter {
    pub fn new(
        settings: RelativeFilterSettings,
        rx: ReceiverSettings,
        gravity: Gravity,
        rel_pos0: Vec3,
        rel_vel0: Vec3,
    ) -> FfResult<Self> {
        settings.validate()?;
        rx.validate()?;
        let mut x = DVector::zeros(BASE);
        let mut p = DMatrix::zeros(BASE, BASE);
        for k in 0..3 {
            x[k] = rel_pos0[k];
            x[3 + k] = rel_vel0[k];
            p[(k, k)] = settings.init_pos_sigma_m.powi(2);
            p[(3 + k, 3 + k)] = settings.init_vel_sigma_m_s.powi(2);
        }
        // The clock difference is unknown to within the receivers' initial offsets.
        p[(6, 6)] = 1e8;
        p[(7, 7)] = 1e2;
        Ok(RelativeCarrierFilter {
            settings,
            rx,
            gravity,
            x,
            p,
            amb: Vec::new(),
            last_t_s: None,
            last_chief_pos: Vec3::zeros(),
        })
    }

    fn time_update(&mut self, dt: f64, chief_from: &Vec3, chief_to: &Vec3, known_dv: &Vec3) {
        // The gradient rotates with the chief (38 km per 5 s step): held at one end it leaves
        // a 1e-6 m/s^2 error at 100 m; the average of both ends leaves 3e-9 m/s^2.
        let g =
            (self.gravity.accel_jacobian(chief_from) + self.gravity.accel_jacobian(chief_to)) * 0.5;
        // Second-order transition of [dr, dv] under dv' = G dr, and of the clock pair; the
        // ambiguity and multipath blocks are handled below, so only the first BASE rows and
        // columns of P see a dense transition.
        let mut phi = nalgebra::SMatrix::<f64, BASE, BASE>::identity();
        let i3 = Matrix3::identity();
        let a = i3 + g * (dt * dt / 2.0);
        let b = i3 * dt + g * (dt.powi(3) / 6.0);
        let c = g * dt;
        phi.fixed_view_mut::<3, 3>(0, 0).copy_from(&a);
        phi.fixed_view_mut::<3, 3>(0, 3).copy_from(&b);
        phi.fixed_view_mut::<3, 3>(3, 0).copy_from(&c);
        phi.fixed_view_mut::<3, 3>(3, 3).copy_from(&a);
        phi[(6, 7)] = dt;
        let head = phi * self.x.fixed_rows::<BASE>(0);
        self.x.fixed_rows_mut::<BASE>(0).copy_from(&head);
        let rows = phi * self.p.rows(0, BASE);
        self.p.rows_mut(0, BASE).copy_from(&rows);
        let cols = self.p.columns(0, BASE) * phi.transpose();
        self.p.columns_mut(0, BASE).copy_from(&cols);
        for k in 0..3 {
            self.x[3 + k] += known_dv[k];
        }
        let q = self.settings.accel_psd_m2_s3;
        for k in 0..3 {
            self.p[(k, k)] += q * dt.powi(3) / 3.0;
            self.p[(k, 3 + k)] += q * dt * dt / 2.0;
            self.p[(3 + k, k)] += q * dt * dt / 2.0;
            self.p[(3 + k, 3 + k)] += q * dt;
        }
        // Two independent receiver clocks.
        let (qf, qg) = (
            2.0 * self.rx.clock_white_freq_m2_s,
            2.0 * self.rx.clock_rw_freq_m2_s3,
        );
        self.p[(6, 6)] += qf * dt + qg * dt.powi(3) / 3.0;
        self.p[(6, 7)] += qg * dt * dt / 2.0;
        self.p[(7, 6)] += qg * dt * dt / 2.0;
        self.p[(7, 7)] += qg * dt;
        // Single-difference multipath: two independent receivers' Gauss–Markov processes.
        let phi_mp = (-dt / self.rx.multipath_tau_s).exp();
        let q_scale = 1.0 - phi_mp * phi_mp;
        for k in 0..self.amb.len() {
            for (off, sigma) in [
                (1, self.rx.code_multipath_sigma_m),
                (2, self.rx.phase_multipath_sigma_m),
            ] {
                let j = BASE + PER_SAT * k + off;
                self.x[j] *= phi_mp;
                self.p.row_mut(j).scale_mut(phi_mp);
                self.p.column_mut(j).scale_mut(phi_mp);
                self.p[(j, j)] += 2.0 * sigma * sigma * q_scale;
            }
        }
    }

    /// Remove the block of tracked satellite number `k`.
    fn remove_block(&mut self, k: usize) {
        let idx = BASE + PER_SAT * k;
        self.x = self.x.clone().remove_rows(idx, PER_SAT);
        self.p = self
            .p
            .clone()
            .remove_rows(idx, PER_SAT)
            .remove_columns(idx, PER_SAT);
        self.amb.remove(k);
    }

    /// Append a block for `sat` with the ambiguity's first guess and variance; returns the
    /// ambiguity's state index.
    fn add_block(&mut self, sat: usize, value: f64, var: f64) -> usize {
        let n = self.x.len();
        self.x = self.x.clone().insert_rows(n, PER_SAT, 0.0);
        self.p = self
            .p
            .clone()
            .insert_rows(n, PER_SAT, 0.0)
            .insert_columns(n, PER_SAT, 0.0);
        self.x[n] = value;
        self.p[(n, n)] = var;
        self.p[(n + 1, n + 1)] = 2.0 * self.rx.code_multipath_sigma_m.powi(2);
        self.p[(n + 2, n + 2)] = 2.0 * self.rx.phase_multipath_sigma_m.powi(2);
        self.amb.push(AmbiguityState { sat, fixed: false });
        n
    }

    fn scalar_update(&mut self, h: &DVector<f64>, innovation: f64, r: f64) {
        let ph = &self.p * h;
        let s = h.dot(&ph) + r;
        if !(s.is_finite() && s > 0.0) {
            return;
        }
        let k = &ph / s;
        self.x += &k * innovation;
        // P - K S K^T in O(n^2), symmetrized.
        self.p -= &k * ph.transpose();
        let sym = (&self.p + self.p.transpose()) * 0.5;
        self.p = sym;
    }

    /// Process one epoch. `chief_pos_gcrf_m`: the chief position as the flight software knows it
    /// (an absolute solution); `sat_at(k, t)`: the broadcast position of satellite k at time t;
    /// observations of the two receivers, sorted by satellite; `known_dv_gcrf_m_s`: the
    /// deputy-minus-chief velocity change commanded since the previous epoch.
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        t_s: f64,
        chief_pos_gcrf_m: &Vec3,
        sat_at: &dyn Fn(usize, f64) -> Vec3,
        chief_obs: &[Observation],
        deputy_obs: &[Observation],
        known_dv_gcrf_m_s: &Vec3,
    ) -> RelativeEstimate {
        if let Some(t0) = self.last_t_s {
            let from = self.last_chief_pos;
            self.time_update(t_s - t0, &from, chief_pos_gcrf_m, known_dv_gcrf_m_s);
        }
        self.last_t_s = Some(t_s);
        self.last_chief_pos = *chief_pos_gcrf_m;
        // Pair the observations by satellite.
        let mut pairs: Vec<(&Observation, &Observation)> = Vec::new();
        let (mut i, mut j) = (0, 0);
        while i < chief_obs.len() && j < deputy_obs.len() {
            match chief_obs[i].sat.cmp(&deputy_obs[j].sat) {
                std::cmp::Ordering::Less => i += 1,
                std::cmp::Ordering::Greater => j += 1,
                std::cmp::Ordering::Equal => {
                    pairs.push((&chief_obs[i], &deputy_obs[j]));
                    i += 1;
                    j += 1;
                }
            }
        }
        // Drop the blocks of satellites out of common view or re-acquired.
        let mut k = 0;
        while k < self.amb.len() {
            let sat = self.amb[k].sat;
            let keep = pairs
                .iter()
                .any(|(c, d)| c.sat == sat && !c.new_ambiguity && !d.new_ambiguity);
            if keep {
                k += 1;
            } else {
                self.remove_block(k);
            }
        }
        let rx = self.rx;
        for (c, d) in &pairs {
            let deputy_pos = chief_pos_gcrf_m + Vec3::new(self.x[0], self.x[1], self.x[2]);
            let range = |rcv: &Vec3| {
                let tau = (sat_at(c.sat, t_s) - rcv).norm() / SPEED_OF_LIGHT_M_S;
                let s = sat_at(c.sat, t_s - tau);
                ((s - rcv).norm(), (s - rcv).normalize())
            };
            let (rho_c, _) = range(chief_pos_gcrf_m);
            let (rho_d, los_d) = range(&deputy_pos);
            let var = |zen: f64, mp: f64, el_c: f64, el_d: f64| {
                rx.thermal_sigma_m(zen, el_c).powi(2)
                    + rx.thermal_sigma_m(zen, el_d).powi(2)
                    + 2.0 * mp * mp
            };
            let r_code = var(
                rx.code_sigma_zenith_m,
                0.0,
                c.elevation_rad,
                d.elevation_rad,
            );
            let r_phase = var(
                rx.phase_sigma_zenith_m,
                0.0,
                c.elevation_rad,
                d.elevation_rad,
            );
            let z_code = d.pseudorange_m - c.pseudorange_m;
            let z_phase = d.carrier_m - c.carrier_m;
            let n = self.x.len();
            let mut h = DVector::zeros(n);
            for k in 0..3 {
                h[k] = -los_d[k];
            }
            h[6] = 1.0;
            // A new ambiguity starts diffuse about the phase residual of the prior state: a first
            // guess from phase minus code would share the code noise of this epoch's code update
            // and bias the solution (an unmodelled correlation).
            let slot = match self.amb.iter().position(|a| a.sat == c.sat) {
                Some(k) => BASE + PER_SAT * k,
                None => self.add_block(
                    c.sat,
                    z_phase - (rho_d - rho_c + self.x[6]),
                    NEW_AMBIGUITY_VAR_M2,
                ),
            };
            let n = self.x.len();
            let mut h = DVector::zeros(n);
            for k in 0..3 {
                h[k] = -los_d[k];
            }
            h[6] = 1.0;
            h[slot + 1] = 1.0;
            let pred = rho_d - rho_c + self.x[6] + self.x[slot + 1];
            self.scalar_update(&h, z_code - pred, r_code);
            let mut h = DVector::zeros(n);
            for k in 0..3 {
                h[k] = -los_d[k];
            }
            h[6] = 1.0;
            h[slot] = 1.0;
            h[slot + 2] = 1.0;
            // Re-linearize the range after the code update.
            let deputy_pos = chief_pos_gcrf_m + Vec3::new(self.x[0], self.x[1], self.x[2]);
            let (rho_d, _) = range(&deputy_pos);
            let pred = rho_d - rho_c + self.x[6] + self.x[slot] + self.x[slot + 2];
            self.scalar_update(&h, z_phase - pred, r_phase);
        }
        if self.settings.fix_ambiguities {
            self.fix_ambiguities();
        }
        let mut cov6 = [0.0; 36];
        for r in 0..6 {
            for k in 0..6 {
                cov6[6 * r + k] = self.p[(r, k)];
            }
        }
        RelativeEstimate {
            rel_pos_gcrf_m: Vec3::new(self.x[0], self.x[1], self.x[2]),
            rel_vel_gcrf_m_s: Vec3::new(self.x[3], self.x[4], self.x[5]),
            cov6,
            n_common: pairs.len(),
            n_ambiguities: self.amb.len(),
            n_fixed: self.amb.iter().filter(|a| a.fixed).count(),
        }
    }

    /// Sigma-gated rounding of double differences against the best-determined ambiguity.
    fn fix_ambiguities(&mut self) {
        if self.amb.len() < 2 {
            return;
        }
        let lam = L1_WAVELENGTH_M;
        let at = |k: usize| BASE + PER_SAT * k;
        let reference = (0..self.amb.len())
            .min_by(|&a, &b| self.p[(at(a), at(a))].total_cmp(&self.p[(at(b), at(b))]))
            .unwrap_or(0);
        let r = at(reference);
        for k in 0..self.amb.len() {
            if k == reference || self.amb[k].fixed {
                continue;
            }
            let j = at(k);
            let dd = (self.x[j] - self.x[r]) / lam;
            let var = (self.p[(j, j)] + self.p[(r, r)] - 2.0 * self.p[(j, r)]) / (lam * lam);
            if var.sqrt() < self.settings.fix_sigma_cycles
                && (dd - dd.round()).abs() < self.settings.fix_max_fraction
            {
                let n = self.x.len();
                let mut h = DVector::zeros(n);
                h[j] = 1.0;
                h[r] = -1.0;
                let innovation = lam * dd.round() - (self.x[j] - self.x[r]);
                self.scalar_update(&h, innovation, (1e-4 * lam).powi(2));
                self.amb[k].fixed = true;
                self.amb[reference].fixed = true;
            }
        }
    }
}
