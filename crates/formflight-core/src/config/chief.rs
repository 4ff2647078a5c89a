//! The chief's orbit at the start: osculating elements, or the GCRF state a TLE, a GCRF
//! table or an OEM/OPM resolves to at the scenario epoch (`chief.gcrf`, keys as the
//! file's `[chief.gcrf]` table).

use super::spacecraft::{
    fmt_value, problem, DEFAULT_ALTITUDE_M, MAX_APOGEE_ALTITUDE_M, MIN_PERIGEE_ALTITUDE_M,
};
use crate::astro::constants::{EGM2008_GM_M3_S2, EGM2008_RADIUS_M};
use crate::astro::kepler::KeplerElements;
use crate::error::{FfError, FfResult};
use crate::State6;
use serde::Deserialize;

/// The chief's Cartesian GCRF state at the scenario epoch [m, m/s].
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GcrfState {
    pub pos_gcrf_x_m: f64,
    pub pos_gcrf_y_m: f64,
    pub pos_gcrf_z_m: f64,
    pub vel_gcrf_x_m_s: f64,
    pub vel_gcrf_y_m_s: f64,
    pub vel_gcrf_z_m_s: f64,
    /// The instant of the state, ISO 8601 UTC (the scenario's epoch).
    pub epoch_utc: String,
}

impl GcrfState {
    pub fn vector(&self) -> State6 {
        State6::new(
            self.pos_gcrf_x_m,
            self.pos_gcrf_y_m,
            self.pos_gcrf_z_m,
            self.vel_gcrf_x_m_s,
            self.vel_gcrf_y_m_s,
            self.vel_gcrf_z_m_s,
        )
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChiefOrbit {
    pub altitude_m: Option<f64>,
    pub a_m: Option<f64>,
    pub e: f64,
    pub inc_deg: f64,
    pub raan_deg: f64,
    pub argp_deg: f64,
    pub nu_deg: f64,
    /// The state a source gives; with it the element keys are not read.
    #[serde(default)]
    pub gcrf: Option<GcrfState>,
}

impl ChiefOrbit {
    /// Osculating elements of a source's state (EGM2008 GM).
    fn source_elements(&self) -> Option<KeplerElements> {
        let g = self.gcrf.as_ref()?;
        KeplerElements::from_cartesian(&g.vector(), EGM2008_GM_M3_S2).ok()
    }

    pub fn semi_major_axis_m(&self) -> f64 {
        if let Some(el) = self.source_elements() {
            return el.a_m;
        }
        match (self.a_m, self.altitude_m) {
            (Some(a), _) => a,
            (None, h) => EGM2008_RADIUS_M + h.unwrap_or(DEFAULT_ALTITUDE_M),
        }
    }

    /// Osculating eccentricity at the start [-].
    pub fn eccentricity(&self) -> f64 {
        self.source_elements().map_or(self.e, |el| el.e)
    }

    /// Keplerian period of the osculating semi-major axis [s].
    pub fn period_s(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.mean_motion_rad_s()
    }

    /// Mean motion [rad/s].
    pub fn mean_motion_rad_s(&self) -> f64 {
        // powf, not powi: the same libm pow the scenario layer's `a**3` uses.
        (EGM2008_GM_M3_S2 / self.semi_major_axis_m().powf(3.0)).sqrt()
    }

    /// The chief's inertial state at the start [m, m/s]: the source's state itself, or the
    /// elements' state.
    pub fn state0(&self) -> FfResult<State6> {
        if let Some(g) = &self.gcrf {
            let x = g.vector();
            crate::error::require_finite("chief.gcrf", x.as_slice())?;
            KeplerElements::from_cartesian(&x, EGM2008_GM_M3_S2)?;
            return Ok(x);
        }
        let el = KeplerElements {
            a_m: self.semi_major_axis_m(),
            e: self.e,
            inc: self.inc_deg.to_radians(),
            raan: self.raan_deg.to_radians(),
            argp: self.argp_deg.to_radians(),
            nu: self.nu_deg.to_radians(),
        };
        el.validate(EGM2008_RADIUS_M)?;
        Ok(el.to_cartesian(EGM2008_GM_M3_S2))
    }

    pub fn problems(&self) -> Vec<FfError> {
        let mut out = Vec::new();
        if self.gcrf.is_some() {
            // A state from a source: its orbit range is checked where it is resolved
            // (formflight.scenario.chief_sources), the elements are the state's.
            return out;
        }
        if let (Some(_), Some(a)) = (self.altitude_m, self.a_m) {
            out.push(problem(
                "chief.a_m",
                a,
                "only one of altitude_m and a_m".into(),
            ));
            return out;
        }
        if self.e >= 1.0 {
            out.push(problem(
                "chief.e",
                self.e,
                "0 <= e < 1 (closed orbits only)".into(),
            ));
            return out;
        }
        let a = self.semi_major_axis_m();
        let (key, value) = match self.a_m {
            Some(v) => ("chief.a_m", Some(v)),
            None => ("chief.altitude_m", self.altitude_m),
        };
        let perigee = a * (1.0 - self.e) - EGM2008_RADIUS_M;
        let apogee = a * (1.0 + self.e) - EGM2008_RADIUS_M;
        let shown = |v: Option<f64>| v.map(fmt_value).unwrap_or_else(|| "None".into());
        if perigee < MIN_PERIGEE_ALTITUDE_M {
            out.push(FfError::invalid(
                key,
                shown(value),
                &format!(
                    "perigee altitude >= {MIN_PERIGEE_ALTITUDE_M:.0} m above the surface \
                     (this orbit's perigee altitude is {perigee:.0} m)"
                ),
            ));
        } else if apogee > MAX_APOGEE_ALTITUDE_M {
            out.push(FfError::invalid(
                key,
                shown(value),
                &format!(
                    "apogee altitude <= {MAX_APOGEE_ALTITUDE_M:.0} m, the LEO range the force \
                     models suit (this orbit's apogee altitude is {apogee:.0} m)"
                ),
            ));
        }
        out
    }
}
