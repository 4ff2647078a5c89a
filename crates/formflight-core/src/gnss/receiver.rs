//! A GPS receiver as the navigation software sees it: L1 pseudorange and carrier phase per
//! tracked satellite.
//!
//! For satellite j at receive time t (all ranges in metres):
//!   P_j = rho_j + b + I_j + m_j + e_j
//!   L_j = rho_j + b - I_j + lambda N_j + beta + mu_j + eps_j
//! rho_j: geometric range to the satellite's position at the transmit time (one light-time
//! iteration, in GCRF, so no Sagnac term); b: receiver clock bias, a two-state random walk
//! (bias and drift); I_j: ionospheric group delay (thin shell above the receiver, below);
//! m_j, mu_j: code and phase multipath, first-order Gauss–Markov per channel; e_j, eps_j:
//! thermal noise, white, scaled by 1 / sin(elevation above the antenna plane); N_j: an integer
//! ambiguity drawn at every (re)acquisition and at every cycle slip; beta: a receiver phase bias
//! common to all channels. Satellite clock and orbit errors are left out: they cancel in the
//! differences between two receivers a few kilometres apart that relative navigation uses, and
//! `sis_range_sigma_m` adds their effect on an absolute solution as one Gauss–Markov error
//! per satellite shared by both receivers.

use super::gauss_markov::GaussMarkov;
use super::visibility::{antenna_elevation_rad, satellites_in_view, VisibilitySettings};
use crate::error::{require_non_negative, require_positive, FfResult};
use crate::Vec3;
use rand::{Rng, RngExt};
use rand_distr::{Distribution, StandardNormal};

/// Speed of light [m/s].
pub const SPEED_OF_LIGHT_M_S: f64 = 299_792_458.0;
/// GPS L1 carrier wavelength [m] (c / 1575.42 MHz).
pub const L1_WAVELENGTH_M: f64 = SPEED_OF_LIGHT_M_S / 1_575.42e6;

/// Receiver error model; defaults in `ReceiverSettings::default` are documented in
/// `docs/models/gnss_receiver.md`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReceiverSettings {
    pub visibility: VisibilitySettings,
    /// Thermal code noise 1-sigma at 90 deg antenna elevation [m].
    pub code_sigma_zenith_m: f64,
    /// Thermal carrier-phase noise 1-sigma at 90 deg antenna elevation [m].
    pub phase_sigma_zenith_m: f64,
    /// Code multipath 1-sigma [m] and correlation time [s].
    pub code_multipath_sigma_m: f64,
    pub multipath_tau_s: f64,
    /// Carrier multipath 1-sigma [m].
    pub phase_multipath_sigma_m: f64,
    /// Ionospheric vertical delay above the receiver at L1 [m] (0 switches it off).
    pub iono_vertical_delay_m: f64,
    /// Thin-shell height of the ionosphere above the receiver for the mapping function [m].
    pub iono_shell_above_receiver_m: f64,
    /// White-frequency and random-walk-frequency clock noise [m^2/s and m^2/s^3].
    pub clock_white_freq_m2_s: f64,
    pub clock_rw_freq_m2_s3: f64,
    /// Probability of a cycle slip per tracked channel per epoch [-].
    pub slip_probability: f64,
    /// Continuous visibility needed before a satellite is tracked again (re-acquisition) [s].
    pub reacquisition_s: f64,
    /// Signal-in-space range error (orbit and clock) of each satellite, 1-sigma [m], and its
    /// correlation time [s]; common to all receivers.
    pub sis_range_sigma_m: f64,
    pub sis_tau_s: f64,
}

impl Default for ReceiverSettings {
    fn default() -> Self {
        ReceiverSettings {
            visibility: VisibilitySettings {
                mask_rad: 5f64.to_radians(),
                grazing_height_m: 50e3,
            },
            code_sigma_zenith_m: 0.5,
            phase_sigma_zenith_m: 0.0015,
            code_multipath_sigma_m: 0.3,
            multipath_tau_s: 60.0,
            phase_multipath_sigma_m: 0.003,
            iono_vertical_delay_m: 1.0,
            iono_shell_above_receiver_m: 400e3,
            clock_white_freq_m2_s: 0.009,
            clock_rw_freq_m2_s3: 0.036,
            slip_probability: 0.0,
            reacquisition_s: 10.0,
            sis_range_sigma_m: 0.8,
            sis_tau_s: 1800.0,
        }
    }
}

impl ReceiverSettings {
    pub fn validate(&self) -> FfResult<()> {
        require_positive("gnss.code_sigma_zenith_m", self.code_sigma_zenith_m)?;
        require_positive("gnss.phase_sigma_zenith_m", self.phase_sigma_zenith_m)?;
        require_non_negative("gnss.code_multipath_sigma_m", self.code_multipath_sigma_m)?;
        require_non_negative("gnss.phase_multipath_sigma_m", self.phase_multipath_sigma_m)?;
        require_positive("gnss.multipath_tau_s", self.multipath_tau_s)?;
        require_non_negative("gnss.iono_vertical_delay_m", self.iono_vertical_delay_m)?;
        require_positive(
            "gnss.iono_shell_above_receiver_m",
            self.iono_shell_above_receiver_m,
        )?;
        require_non_negative("gnss.clock_white_freq_m2_s", self.clock_white_freq_m2_s)?;
        require_non_negative("gnss.clock_rw_freq_m2_s3", self.clock_rw_freq_m2_s3)?;
        if !(self.slip_probability.is_finite() && (0.0..=1.0).contains(&self.slip_probability)) {
            return Err(crate::FfError::invalid(
                "gnss.slip_probability",
                self.slip_probability,
                "a probability in [0, 1]",
            ));
        }
        require_non_negative("gnss.reacquisition_s", self.reacquisition_s)?;
        require_non_negative("gnss.sis_range_sigma_m", self.sis_range_sigma_m)?;
        require_positive("gnss.sis_tau_s", self.sis_tau_s)?;
        Ok(())
    }

    /// Thermal noise 1-sigma at antenna elevation `el` [rad] for code or phase.
    pub fn thermal_sigma_m(&self, zenith_sigma_m: f64, el: f64) -> f64 {
        // Bounded at 10 deg so that a channel tracked near a zero mask stays finite.
        zenith_sigma_m / el.sin().max(10f64.to_radians().sin())
    }
}

/// Ionospheric group delay [m] at L1 along a line of sight with zenith angle `zenith_rad` (from
/// the local vertical at the receiver): thin-shell mapping 1 / cos z' with
/// sin z' = r / (r + h_shell) sin z. Lines of sight below the local horizontal (z > 90 deg)
/// cross the shell twice at most; the mapping is then bounded by its horizontal value.
pub fn iono_delay_m(
    vertical_m: f64,
    receiver_radius_m: f64,
    shell_above_m: f64,
    zenith_rad: f64,
) -> f64 {
    let s = receiver_radius_m / (receiver_radius_m + shell_above_m) * zenith_rad.sin();
    vertical_m / (1.0 - s * s).sqrt()
}

/// One tracked channel.
#[derive(Debug, Clone, Copy)]
struct Channel {
    tracked: bool,
    visible_since_s: f64,
    ambiguity_cycles: i64,
    code_mp: GaussMarkov,
    phase_mp: GaussMarkov,
}

/// One observation of one satellite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// Index of the satellite in the constellation.
    pub sat: usize,
    pub pseudorange_m: f64,
    pub carrier_m: f64,
    /// Elevation above the antenna plane [rad].
    pub elevation_rad: f64,
    /// True when the ambiguity changed since the previous epoch (acquisition or slip).
    pub new_ambiguity: bool,
}

/// The receiver's state across epochs.
#[derive(Debug, Clone)]
pub struct Receiver {
    pub settings: ReceiverSettings,
    clock_bias_m: f64,
    clock_drift_m_s: f64,
    phase_bias_m: f64,
    channels: Vec<Channel>,
    last_t_s: Option<f64>,
    in_view: Vec<usize>,
}

impl Receiver {
    pub fn new<R: Rng>(settings: ReceiverSettings, n_sats: usize, rng: &mut R) -> FfResult<Self> {
        settings.validate()?;
        let mut channels = Vec::with_capacity(n_sats);
        for _ in 0..n_sats {
            channels.push(Channel {
                tracked: false,
                visible_since_s: f64::NAN,
                ambiguity_cycles: 0,
                code_mp: GaussMarkov::new(
                    "gnss.code_multipath",
                    settings.code_multipath_sigma_m,
                    settings.multipath_tau_s,
                    rng,
                )?,
                phase_mp: GaussMarkov::new(
                    "gnss.phase_multipath",
                    settings.phase_multipath_sigma_m,
                    settings.multipath_tau_s,
                    rng,
                )?,
            });
        }
        let n: f64 = StandardNormal.sample(rng);
        Ok(Receiver {
            settings,
            clock_bias_m: 1.0e3 * n,
            clock_drift_m_s: 0.0,
            phase_bias_m: rng.random_range(0.0..L1_WAVELENGTH_M),
            channels,
            last_t_s: None,
            in_view: Vec::new(),
        })
    }

    pub fn clock_bias_m(&self) -> f64 {
        self.clock_bias_m
    }

    /// Observe the satellites at receive time `t_s`. `sat_at(k, t)` gives satellite k's GCRF
    /// position at time t (for the light-time correction); `sis_error_m[k]` its signal-in-space
    /// range error. `out` receives the tracked observations, sorted by satellite.
    #[allow(clippy::too_many_arguments)]
    pub fn observe<R: Rng>(
        &mut self,
        t_s: f64,
        rcv_gcrf_m: &Vec3,
        boresight: &Vec3,
        sats_now: &[Vec3],
        sat_at: &dyn Fn(usize, f64) -> Vec3,
        sis_error_m: &[f64],
        rng: &mut R,
        out: &mut Vec<Observation>,
    ) {
        out.clear();
        let s = self.settings;
        let dt = self.last_t_s.map_or(0.0, |t0| t_s - t0);
        self.last_t_s = Some(t_s);
        if dt > 0.0 {
            self.advance_clock(dt, rng);
        }
        let mut in_view = std::mem::take(&mut self.in_view);
        satellites_in_view(rcv_gcrf_m, boresight, sats_now, &s.visibility, &mut in_view);
        let zenith = rcv_gcrf_m.normalize();
        let mut next = 0;
        for k in 0..self.channels.len() {
            let visible = next < in_view.len() && in_view[next] == k;
            if visible {
                next += 1;
            }
            let ch = &mut self.channels[k];
            if dt > 0.0 {
                ch.code_mp.step(dt, rng);
                ch.phase_mp.step(dt, rng);
            }
            if !visible {
                ch.tracked = false;
                ch.visible_since_s = f64::NAN;
                continue;
            }
            if ch.visible_since_s.is_nan() {
                ch.visible_since_s = t_s;
            }
            let mut new_ambiguity = false;
            if !ch.tracked {
                if t_s - ch.visible_since_s < s.reacquisition_s {
                    continue;
                }
                ch.tracked = true;
                ch.ambiguity_cycles = crate::rng::uniform_i64(rng, -1_000_000, 1_000_000);
                new_ambiguity = true;
            } else if s.slip_probability > 0.0 && rng.random::<f64>() < s.slip_probability {
                ch.ambiguity_cycles +=
                    crate::rng::uniform_i64(rng, 1, 20) * if rng.random::<bool>() { 1 } else { -1 };
                new_ambiguity = true;
            }
            let sat_now = sats_now[k];
            let tau = (sat_now - rcv_gcrf_m).norm() / SPEED_OF_LIGHT_M_S;
            let rho = (sat_at(k, t_s - tau) - rcv_gcrf_m).norm();
            let el = antenna_elevation_rad(rcv_gcrf_m, boresight, &sat_now);
            let los = (sat_now - rcv_gcrf_m).normalize();
            let iono = iono_delay_m(
                s.iono_vertical_delay_m,
                rcv_gcrf_m.norm(),
                s.iono_shell_above_receiver_m,
                los.dot(&zenith).clamp(-1.0, 1.0).acos(),
            );
            let e: f64 = StandardNormal.sample(rng);
            let eps: f64 = StandardNormal.sample(rng);
            let common = rho + self.clock_bias_m + sis_error_m[k];
            out.push(Observation {
                sat: k,
                pseudorange_m: common
                    + iono
                    + ch.code_mp.value
                    + s.thermal_sigma_m(s.code_sigma_zenith_m, el) * e,
                carrier_m: common - iono
                    + L1_WAVELENGTH_M * ch.ambiguity_cycles as f64
                    + self.phase_bias_m
                    + ch.phase_mp.value
                    + s.thermal_sigma_m(s.phase_sigma_zenith_m, el) * eps,
                elevation_rad: el,
                new_ambiguity,
            });
        }
        self.in_view = in_view;
    }

    fn advance_clock<R: Rng>(&mut self, dt: f64, rng: &mut R) {
        // Exact discretization of bias' = drift + w_f, drift' = w_g.
        let (qf, qg) = (
            self.settings.clock_white_freq_m2_s,
            self.settings.clock_rw_freq_m2_s3,
        );
        let q11 = qf * dt + qg * dt.powi(3) / 3.0;
        let q12 = qg * dt * dt / 2.0;
        let q22 = qg * dt;
        let n1: f64 = StandardNormal.sample(rng);
        let n2: f64 = StandardNormal.sample(rng);
        // Cholesky factor of [[q11, q12], [q12, q22]].
        let l11 = q11.sqrt();
        let l21 = if l11 > 0.0 { q12 / l11 } else { 0.0 };
        let l22 = (q22 - l21 * l21).max(0.0).sqrt();
        self.clock_bias_m += self.clock_drift_m_s * dt + l11 * n1;
        self.clock_drift_m_s += l21 * n1 + l22 * n2;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gnss::constellation::NominalConstellation;
    use rand::SeedableRng;

    fn quiet() -> ReceiverSettings {
        ReceiverSettings {
            code_sigma_zenith_m: 1e-300,
            phase_sigma_zenith_m: 1e-300,
            code_multipath_sigma_m: 0.0,
            phase_multipath_sigma_m: 0.0,
            iono_vertical_delay_m: 0.0,
            clock_white_freq_m2_s: 0.0,
            clock_rw_freq_m2_s3: 0.0,
            reacquisition_s: 0.0,
            ..ReceiverSettings::default()
        }
    }

    #[test]
    fn noise_free_ranges_equal_an_independent_light_time_solution() {
        // Independent: iterate the light-time equation to convergence on the exact orbit.
        let c = NominalConstellation::sps_24();
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(5);
        let mut rx = Receiver::new(quiet(), 24, &mut rng).unwrap();
        let t = 9.87e8;
        let rcv = Vec3::new(7.028e6, 1.0e5, -2.0e5);
        let mut now = Vec::new();
        c.positions_gcrf(t, &mut now);
        let at = |k: usize, tt: f64| {
            let mut v = Vec::new();
            c.positions_gcrf(tt, &mut v);
            v[k]
        };
        let mut obs = Vec::new();
        let sis = vec![0.0; 24];
        rx.observe(
            t,
            &rcv,
            &rcv.normalize(),
            &now,
            &at,
            &sis,
            &mut rng,
            &mut obs,
        );
        assert!(obs.len() >= 6, "{} in view", obs.len());
        for o in &obs {
            let mut tau = 0.0;
            for _ in 0..6 {
                tau = (at(o.sat, t - tau) - rcv).norm() / SPEED_OF_LIGHT_M_S;
            }
            let rho = tau * SPEED_OF_LIGHT_M_S;
            let code = o.pseudorange_m - rx.clock_bias_m();
            // One iteration is within a millimetre for a satellite at 3.9 km/s.
            assert!((code - rho).abs() < 1e-3, "code {code} vs {rho}");
            let cycles = (o.carrier_m - o.pseudorange_m - rx.phase_bias_m) / L1_WAVELENGTH_M;
            assert!((cycles - cycles.round()).abs() < 1e-3);
        }
    }

    #[test]
    fn ionosphere_maps_with_the_thin_shell() {
        // Straight up: the vertical delay; at the receiver's horizontal: 1 / sqrt(1 - s^2).
        let r = 7.0e6;
        assert!((iono_delay_m(1.0, r, 4e5, 0.0) - 1.0).abs() < 1e-15);
        let s: f64 = r / (r + 4e5);
        let horizontal = iono_delay_m(1.0, r, 4e5, std::f64::consts::FRAC_PI_2);
        assert!((horizontal - 1.0 / (1.0 - s * s).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn bad_settings_name_their_key() {
        let s = ReceiverSettings {
            slip_probability: 2.0,
            ..ReceiverSettings::default()
        };
        assert!(s
            .validate()
            .unwrap_err()
            .to_string()
            .contains("gnss.slip_probability"));
        let s = ReceiverSettings {
            multipath_tau_s: 0.0,
            ..ReceiverSettings::default()
        };
        assert!(s
            .validate()
            .unwrap_err()
            .to_string()
            .contains("gnss.multipath_tau_s"));
    }
}
