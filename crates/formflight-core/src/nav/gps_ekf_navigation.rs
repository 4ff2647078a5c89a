//! FIONA's navigation (section 7): GPS every GNC tick when both receivers have lock, an
//! EKF with the onboard propagator, and the control state handed to the LQR:
//! - `Gps`: relative position and velocity from GPS (the EKF carries outages);
//! - `Hybrid` (eq. 27): relative position from GPS, relative velocity from the EKF;
//! - `Ekf`: both from the EKF.
//!
//! The Hill rotation always uses the EKF chief state. During an outage every mode falls
//! back to the EKF, which only propagates.

use super::antenna_lock::AntennaLock;
use super::ekf::{EkfTuning, FormationEkf, Mat12, Vec12};
use super::gps::{measure, GpsMeasurement, GpsNoise};
use super::navigator::{KnownBurn, NavDiagnostics, NavEstimate, Navigator};
use super::outages::{OutageSettings, OutageTimeline};
use crate::dynamics::ForceModel;
use crate::error::FfResult;
use crate::frames::hill_from_eci;
use crate::frames::hill_perturbed::{hill_angular_velocity_perturbed, rel_state_hill_model};
use crate::rng::{stream, Component};
use crate::{State6, Vec3};
use rand_distr::{Distribution, StandardNormal};
use rand_pcg::Pcg64Mcg;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ControlState {
    Gps,
    Hybrid,
    Ekf,
}

#[derive(Debug, Clone)]
pub struct NavSettings {
    pub noise: GpsNoise,
    pub outages: OutageSettings,
    pub tuning: EkfTuning,
    pub control_state: ControlState,
    /// Initial estimation error 1-sigmas, used both to draw the initial error and as P0:
    /// position [m] and velocity [m/s] of each spacecraft.
    pub init_pos_sigma_m: f64,
    pub init_vel_sigma_m_s: f64,
    /// Onboard propagator step [s].
    pub propagator_step_s: f64,
    /// Horizon over which random outages are drawn [s].
    pub horizon_s: f64,
    /// Outages at given times [start, end) [s], in addition to the random ones.
    pub scheduled_outages: Vec<(f64, f64)>,
}

impl NavSettings {
    pub fn validate(&self) -> FfResult<()> {
        self.noise.validate()?;
        self.outages.validate()?;
        crate::error::require_non_negative("init_pos_sigma_m", self.init_pos_sigma_m)?;
        crate::error::require_non_negative("init_vel_sigma_m_s", self.init_vel_sigma_m_s)?;
        crate::error::require_positive("propagator_step_s", self.propagator_step_s)?;
        crate::error::require_non_negative("ekf.chief_accel_psd", self.tuning.chief_accel_psd)?;
        crate::error::require_non_negative("ekf.deputy_accel_psd", self.tuning.deputy_accel_psd)?;
        crate::error::require_non_negative("ekf.burn_error_sigma", self.tuning.burn_error_sigma)?;
        let rho = self.tuning.accel_correlation;
        if !(0.0..=1.0).contains(&rho) {
            return Err(crate::FfError::invalid(
                "navigation.ekf.accel_noise_correlation",
                rho,
                "in [0, 1]",
            ));
        }
        crate::error::require_positive("ekf.r_scale", self.tuning.r_scale)?;
        for (k, &(a, b)) in self.scheduled_outages.iter().enumerate() {
            if !(a.is_finite() && b.is_finite() && a >= 0.0 && b > a) {
                return Err(crate::FfError::invalid(
                    &format!("scheduled_outages[{k}]"),
                    format!("({a}, {b})"),
                    "must be (start_s, end_s) with 0 <= start_s < end_s",
                ));
            }
        }
        Ok(())
    }
}

pub struct GpsEkfNavigation {
    pub settings: NavSettings,
    pub ekf: FormationEkf,
    pub outages: OutageTimeline,
    /// Geometry-driven lock (None: the timeline alone decides).
    pub antenna: Option<AntennaLock>,
    /// The deputy's thrust axis and antenna boresight for the next update (None: not
    /// told; the antenna counts as in view).
    deputy_axis_eci: Option<Vec3>,
    deputy_antenna_eci: Option<Vec3>,
    /// Separation impulses after the last update (time [s], chief and deputy dV, ECI).
    pending_impulse: Option<(f64, Vec3, Vec3)>,
    rng: Pcg64Mcg,
    last_t_s: f64,
    pub diagnostics: NavDiagnostics,
    last_gps: Option<GpsMeasurement>,
    init_rng: Pcg64Mcg,
    /// The truth of the last update, whose NEES (a Cholesky factorization of P, for the
    /// records only) is computed when the diagnostics are read: a history thinned to a
    /// longer record period does not pay for it at every GNC step.
    nees_truth: Option<Vec12>,
}

/// Estimate drawn around the truth with the initial sigmas, and the matching P0.
fn initial_estimate(
    s: &NavSettings,
    chief: &State6,
    deputy: &State6,
    rng: &mut Pcg64Mcg,
) -> (Vec12, Mat12) {
    let mut x0 = Vec12::zeros();
    let mut p0 = Mat12::zeros();
    for k in 0..6 {
        let sig = if k < 3 {
            s.init_pos_sigma_m
        } else {
            s.init_vel_sigma_m_s
        };
        let e1: f64 = StandardNormal.sample(rng);
        let e2: f64 = StandardNormal.sample(rng);
        x0[k] = chief[k] + sig * e1;
        x0[6 + k] = deputy[k] + sig * e2;
        p0[(k, k)] = (sig * sig).max(1e-12);
        p0[(6 + k, 6 + k)] = (sig * sig).max(1e-12);
    }
    (x0, p0)
}

impl GpsEkfNavigation {
    pub fn new(
        settings: NavSettings,
        model: ForceModel,
        chief0: &State6,
        deputy0: &State6,
        seed: u64,
        run: u64,
    ) -> FfResult<Self> {
        settings.validate()?;
        let mut init_rng = stream(seed, run, Component::InitialDispersion as u64 + 100);
        let (x0, p0) = initial_estimate(&settings, chief0, deputy0, &mut init_rng);
        let ekf = FormationEkf::new(x0, p0, settings.tuning, model, settings.propagator_step_s);
        let mut orng = stream(seed, run, Component::Outages as u64);
        let mut outages = OutageTimeline::random(&settings.outages, settings.horizon_s, &mut orng);
        outages.add_all(&settings.scheduled_outages);
        let antenna = (settings.outages.enabled)
            .then_some(settings.outages.antenna_mask_rad)
            .flatten()
            .map(|m| AntennaLock::new(m, settings.outages.warm_start_s));
        Ok(GpsEkfNavigation {
            settings,
            ekf,
            outages,
            antenna,
            deputy_axis_eci: None,
            deputy_antenna_eci: None,
            pending_impulse: None,
            rng: stream(seed, run, Component::GpsNoise as u64),
            last_t_s: 0.0,
            diagnostics: NavDiagnostics::default(),
            last_gps: None,
            init_rng,
            nees_truth: None,
        })
    }

    fn measurement_variances(&self) -> [f64; 18] {
        let s = self.settings.noise.sigmas();
        let k = self.settings.tuning.r_scale;
        let mut r = [0.0; 18];
        for i in 0..18 {
            r[i] = (k * s[i]).powi(2).max(1e-16);
        }
        r
    }
}

impl GpsEkfNavigation {
    /// The separation springs, known to the flight software as it knows a firing: their
    /// nominal velocity change, with the same relative execution error as covariance.
    fn apply_impulses(&mut self, dv_chief_eci: &Vec3, dv_deputy_eci: &Vec3) {
        let sig = self.settings.tuning.burn_error_sigma;
        for (off, dv) in [(3, dv_chief_eci), (9, dv_deputy_eci)] {
            let var = (sig * dv.norm()).powi(2);
            for k in 0..3 {
                self.ekf.x[off + k] += dv[k];
                self.ekf.p[(off + k, off + k)] += var;
            }
        }
    }

    /// Propagate by `dt` with the known firings, through a pending impulse at its time.
    fn propagate(&mut self, dt: f64, burns: &[KnownBurn]) {
        let Some((t_imp, dc, dd)) = self.pending_impulse.take() else {
            self.ekf.time_update(dt, burns);
            return;
        };
        let tau = (t_imp - self.last_t_s).clamp(0.0, dt);
        let (before, after) = split_burns(burns, tau);
        self.ekf.time_update(tau, &before);
        self.apply_impulses(&dc, &dd);
        self.ekf.time_update(dt - tau, &after);
    }
}

/// The firings of an interval split at `tau` [s from its start]: the parts before, and
/// the parts after timed from `tau`.
fn split_burns(burns: &[KnownBurn], tau: f64) -> (Vec<KnownBurn>, Vec<KnownBurn>) {
    let (mut before, mut after) = (Vec::new(), Vec::new());
    for b in burns {
        let end = b.start_s + b.duration_s;
        if b.start_s < tau {
            before.push(KnownBurn {
                duration_s: end.min(tau) - b.start_s,
                ..*b
            });
        }
        if end > tau {
            let s0 = b.start_s.max(tau);
            after.push(KnownBurn {
                start_s: s0 - tau,
                duration_s: end - s0,
                ..*b
            });
        }
    }
    (before, after)
}

impl Navigator for GpsEkfNavigation {
    fn update(
        &mut self,
        t_s: f64,
        chief: &State6,
        deputy: &State6,
        burns: &[KnownBurn],
    ) -> NavEstimate {
        let dt = t_s - self.last_t_s;
        self.propagate(dt, burns);
        self.last_t_s = t_s;
        let mut available = self.outages.available(t_s);
        if let (Some(lock), Some(axis)) = (self.antenna.as_mut(), self.deputy_axis_eci) {
            let r = Vec3::new(deputy[0], deputy[1], deputy[2]);
            // Sampled every update, also inside a scheduled outage, so the warm start
            // counts from the antenna's return.
            available &= match self.deputy_antenna_eci {
                Some(b) => lock.sample_boresight(t_s, &b, &r),
                None => lock.sample(t_s, &axis, &r),
            };
        }
        let mut d = NavDiagnostics {
            gps_available: available,
            ..Default::default()
        };
        self.last_gps = None;
        if available {
            let m = measure(chief, deputy, &self.settings.noise, &mut self.rng);
            let z = m.stacked();
            let pre = self.ekf.deputy() - self.ekf.chief();
            d.rel_pos_residual_m = m.rel_pos - Vec3::new(pre[0], pre[1], pre[2]);
            let r = self.measurement_variances();
            self.ekf.measurement_update(&z, &r);
            self.last_gps = Some(m);
        }
        let c_est = self.ekf.chief();
        let d_est = self.ekf.deputy();
        let mut truth = Vec12::zeros();
        truth.fixed_rows_mut::<6>(0).copy_from(chief);
        truth.fixed_rows_mut::<6>(6).copy_from(deputy);
        d.nees = f64::NAN;
        self.nees_truth = Some(truth);
        let p = &self.ekf.p;
        let mut var = 0.0;
        for k in 0..3 {
            // Var(d - c) = P_dd + P_cc - 2 P_cd, per axis.
            let vp = (p[(6 + k, 6 + k)] + p[(k, k)] - 2.0 * p[(k, 6 + k)]).max(0.0);
            let vv = (p[(9 + k, 9 + k)] + p[(3 + k, 3 + k)] - 2.0 * p[(3 + k, 9 + k)]).max(0.0);
            d.rel_pos_sigma_eci_m[k] = vp.sqrt();
            d.rel_vel_sigma_eci_m_s[k] = vv.sqrt();
            var += vp;
        }
        d.rel_pos_sigma_m = var.max(0.0).sqrt();
        let e = (d_est - c_est) - (deputy - chief);
        d.rel_pos_error_m = Vec3::new(e[0], e[1], e[2]);
        d.rel_vel_error_m_s = Vec3::new(e[3], e[4], e[5]);
        self.diagnostics = d;
        let ekf_rel = rel_state_hill_model(self.ekf.model(), &c_est, &d_est);
        let rel = match (self.settings.control_state, &self.last_gps) {
            (ControlState::Ekf, _) | (_, None) => ekf_rel,
            (mode, Some(m)) => {
                let c = hill_from_eci(&c_est);
                let rho = c * m.rel_pos;
                let a = self.ekf.model().accel(
                    &Vec3::new(c_est[0], c_est[1], c_est[2]),
                    &Vec3::new(c_est[3], c_est[4], c_est[5]),
                );
                let w = hill_angular_velocity_perturbed(&c_est, &a);
                let v_gps = c * m.rel_vel - w.cross(&rho);
                match mode {
                    ControlState::Gps => {
                        State6::new(rho.x, rho.y, rho.z, v_gps.x, v_gps.y, v_gps.z)
                    }
                    _ => State6::new(rho.x, rho.y, rho.z, ekf_rel[3], ekf_rel[4], ekf_rel[5]),
                }
            }
        };
        NavEstimate {
            chief_eci: c_est,
            deputy_eci: d_est,
            rel_hill: rel,
        }
    }

    fn reset(&mut self, t_s: f64, chief: &State6, deputy: &State6) {
        // The last update's NEES belongs to the filter state before the reset.
        if let Some(truth) = self.nees_truth.take() {
            self.diagnostics.nees = self.ekf.nees(&truth);
        }
        let (x0, p0) = initial_estimate(&self.settings, chief, deputy, &mut self.init_rng);
        self.ekf.x = x0;
        self.ekf.p = p0;
        self.last_t_s = t_s;
    }

    fn notify_slew(&mut self, t_s: f64, angle_rad: f64, rate_rad_s: f64) {
        let s = &self.settings.outages;
        if s.enabled && s.slew_threshold_rad > 0.0 && angle_rad > s.slew_threshold_rad {
            self.outages
                .push(t_s, t_s + angle_rad / rate_rad_s + s.warm_start_s);
        }
    }

    fn notify_impulses(&mut self, t_s: f64, dv_chief_eci: &Vec3, dv_deputy_eci: &Vec3) {
        if t_s > self.last_t_s {
            // Applied at the next update, inside its interval (with the firings of that
            // interval timed from its start).
            let (dc, dd) = self
                .pending_impulse
                .map_or((Vec3::zeros(), Vec3::zeros()), |p| (p.1, p.2));
            self.pending_impulse = Some((t_s, dc + dv_chief_eci, dd + dv_deputy_eci));
            return;
        }
        self.apply_impulses(dv_chief_eci, dv_deputy_eci);
    }

    fn observe_attitude(&mut self, deputy_axis_eci: &Vec3, antenna_eci: Option<&Vec3>) {
        self.deputy_axis_eci = Some(*deputy_axis_eci);
        self.deputy_antenna_eci = antenna_eci.copied();
    }

    fn diagnostics(&self) -> NavDiagnostics {
        let mut d = self.diagnostics;
        if let Some(truth) = &self.nees_truth {
            d.nees = self.ekf.nees(truth);
        }
        d
    }
}

#[cfg(test)]
mod split_tests {
    use super::*;

    #[test]
    fn burns_split_at_an_impulse_keep_their_times_and_lengths() {
        let b = |s: f64, d: f64| KnownBurn {
            start_s: s,
            duration_s: d,
            accel_eci: Vec3::x(),
            firing_duration_s: 10.0,
        };
        // One before, one across, one after the impulse at 2 s.
        let (before, after) = split_burns(&[b(0.0, 1.0), b(1.5, 1.0), b(3.0, 0.5)], 2.0);
        let parts = |v: &[KnownBurn]| {
            v.iter()
                .map(|k| (k.start_s, k.duration_s))
                .collect::<Vec<_>>()
        };
        assert_eq!(parts(&before), vec![(0.0, 1.0), (1.5, 0.5)]);
        assert_eq!(parts(&after), vec![(0.0, 0.5), (1.0, 0.5)]);
    }
}
