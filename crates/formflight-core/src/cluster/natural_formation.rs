//! Natural formations: the cluster's satellites on passive relative orbits about a
//! virtual centre, designed with the onboard J2 model (`docs/models/natural_formations.md`).
//!
//! Linear relative motion about a circular reference orbit in an axisymmetric field, in a
//! Hill frame turning at the reference's angular rate omega:
//!   x'' = 2 omega y' + (4 omega^2 - kappa^2) x,   y'' = -2 omega x',   z'' = -nu^2 z,
//! with kappa the in-plane (epicyclic) and nu the cross-track frequency. Integrating the
//! second equation, y' + 2 omega x = C is constant and the mean along-track rate is
//! C (1 - 4 omega^2 / kappa^2): the relative orbit is drift-free iff y'0 = -2 omega x0.
//! Under J2 (Schweighart & Sedwick 2002, s = 3 J2 R^2 / (8 r^2) (1 + 3 cos 2i)):
//! omega = n sqrt(1 + s), kappa = n sqrt(1 - s); nu = n sqrt(1 + 3 s) is the vertical
//! frequency of the J2 field at the equator (exact there; away from it the nodal terms
//! of Schweighart & Sedwick's cross-track solution are left to the station keeping).
//! With J2 = 0 all three are n and the equations are Clohessy-Wiltshire.

use crate::dynamics::Gravity;
use crate::error::{require_positive, FfError, FfResult};
use crate::frames::{eci_from_hill, eci_state_from_rel_hill};
use crate::relative::Mat6;
use crate::{State6, Vec3};
use serde::Deserialize;
use std::f64::consts::PI;

/// Shape of the held formation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FormationShape {
    /// Every satellite on one circle about the virtual centre (x = rho/2 cos, y = -rho
    /// sin, z = sqrt(3)/2 rho cos), phased 360/N deg: a rigidly turning regular polygon,
    /// sides constant, but radial and cross-track separations vanish together.
    Circular,
    /// 2:1 ellipses phased 360/N deg with the cross-track motion a quarter period from
    /// the radial (parallel relative e- and i-vectors): sides breathe between d and
    /// sqrt(5) d, every pair keeps d of radial/cross-track separation (passive safety).
    EiSeparated,
    /// Fixed offsets from the lead (the slots): not a natural orbit, held by thrust.
    Rigid,
}

/// Rates of the linear J2 relative motion about a circular reference [rad/s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelativeRates {
    /// Hill-frame (reference orbit) angular rate.
    pub omega: f64,
    /// In-plane oscillation frequency.
    pub kappa: f64,
    /// Cross-track oscillation frequency.
    pub nu: f64,
}

impl RelativeRates {
    /// Rates at radius `r_m` and inclination `inc_rad` under the J2 of `gravity` (point
    /// mass when it has none).
    pub fn j2(gravity: &Gravity, r_m: f64, inc_rad: f64) -> FfResult<Self> {
        require_positive("r_m", r_m)?;
        let n = (gravity.mu / r_m.powi(3)).sqrt();
        let j2 = gravity.zonal.first().copied().unwrap_or(0.0);
        let s = 3.0 * j2 * gravity.radius_m.powi(2) / (8.0 * r_m * r_m)
            * (1.0 + 3.0 * (2.0 * inc_rad).cos());
        Ok(RelativeRates {
            omega: n * (1.0 + s).sqrt(),
            kappa: n * (1.0 - s).sqrt(),
            nu: n * (1.0 + 3.0 * s).sqrt(),
        })
    }

    /// Rates of the circular reference through `lead` (its radius and inclination).
    pub fn of_lead(gravity: &Gravity, lead: &State6) -> FfResult<Self> {
        let r = Vec3::new(lead[0], lead[1], lead[2]);
        let h = r.cross(&Vec3::new(lead[3], lead[4], lead[5]));
        if h.norm() == 0.0 {
            return Err(FfError::invalid(
                "satellites.lead",
                format!("{lead:?}"),
                "a lead state with non-zero angular momentum",
            ));
        }
        Self::j2(gravity, r.norm(), (h.z / h.norm()).clamp(-1.0, 1.0).acos())
    }

    /// Speed of the circular orbit of radius `r_m` these rates describe [m/s].
    pub fn circular_speed(&self, r_m: f64) -> f64 {
        self.omega * r_m
    }

    /// Relative state after `t_s` from `rel0` under the linear J2 model (closed form).
    pub fn propagate(&self, rel0: &State6, t_s: f64) -> State6 {
        let (w, k, nu) = (self.omega, self.kappa, self.nu);
        let (x0, y0, z0, vx0, vy0, vz0) = (rel0[0], rel0[1], rel0[2], rel0[3], rel0[4], rel0[5]);
        let c = vy0 + 2.0 * w * x0;
        let x_eq = 2.0 * w * c / (k * k);
        let (sk, ck) = (k * t_s).sin_cos();
        let (sn, cn) = (nu * t_s).sin_cos();
        let x = x_eq + (x0 - x_eq) * ck + vx0 / k * sk;
        let vx = -(x0 - x_eq) * k * sk + vx0 * ck;
        let y = y0 + (c - 2.0 * w * x_eq) * t_s
            - 2.0 * w * ((x0 - x_eq) * sk / k + vx0 * (1.0 - ck) / (k * k));
        let vy = c - 2.0 * w * x;
        let z = z0 * cn + vz0 / nu * sn;
        let vz = -z0 * nu * sn + vz0 * cn;
        State6::new(x, y, z, vx, vy, vz)
    }

    /// State transition matrix of [`propagate`](Self::propagate) over `t_s`.
    pub fn stm(&self, t_s: f64) -> Mat6 {
        let mut phi = Mat6::zeros();
        for j in 0..6 {
            let mut e = State6::zeros();
            e[j] = 1.0;
            phi.set_column(j, &self.propagate(&e, t_s));
        }
        phi
    }
}

/// A resolved formation design: every satellite's reference about the virtual centre.
#[derive(Debug, Clone, PartialEq)]
pub struct FormationDesign {
    pub shape: FormationShape,
    pub rates: RelativeRates,
    /// Radius of the circle (circular), radial amplitude (ei_separated) [m].
    pub size_m: f64,
    /// Phase of each satellite at t = 0 [rad] (the lead first in list order).
    pub phases_rad: Vec<f64>,
    /// Offsets from the lead of the rigid shape, per satellite [m, lead Hill].
    pub offsets_hill_m: Vec<Vec3>,
    pub lead: usize,
}

impl FormationDesign {
    /// `count` satellites (the lead at `lead`), neighbours `spacing_m` apart at their
    /// closest, the lead at phase `phase0_rad`, the others following 2 pi / count apart
    /// in list order; `offsets_hill_m` gives the rigid shape's slots.
    pub fn new(
        shape: FormationShape,
        rates: RelativeRates,
        spacing_m: f64,
        count: usize,
        lead: usize,
        phase0_rad: f64,
        offsets_hill_m: Vec<Vec3>,
    ) -> FfResult<Self> {
        require_positive("spacing_m", spacing_m)?;
        if count < 2 {
            return Err(FfError::invalid(
                "satellites",
                count,
                "at least two satellites in a formation",
            ));
        }
        let chord = 2.0 * (PI / count as f64).sin();
        // Circular: neighbours a chord of the circle apart. EiSeparated: two satellites
        // dphi apart on the ellipse are never closer than chord * A (radial amplitude).
        let size_m = spacing_m / chord;
        let phases_rad = (0..count)
            .map(|i| {
                let k = (i + count - lead) % count;
                phase0_rad + 2.0 * PI * k as f64 / count as f64
            })
            .collect();
        Ok(FormationDesign {
            shape,
            rates,
            size_m,
            phases_rad,
            offsets_hill_m,
            lead,
        })
    }

    /// Reference state of satellite `i` about the virtual centre at `t_s` [m, m/s, Hill].
    fn about_centre(&self, i: usize, t_s: f64) -> State6 {
        let r = &self.rates;
        let th = self.phases_rad[i] + r.kappa * t_s;
        let (s, c) = th.sin_cos();
        let a = self.size_m;
        match self.shape {
            FormationShape::Circular => {
                let h = 0.5 * 3f64.sqrt();
                State6::new(
                    0.5 * a * c,
                    -r.omega / r.kappa * a * s,
                    h * a * c,
                    -0.5 * a * r.kappa * s,
                    -r.omega * a * c,
                    -h * a * r.kappa * s,
                )
            }
            FormationShape::EiSeparated => State6::new(
                a * c,
                -2.0 * r.omega / r.kappa * a * s,
                a * s,
                -a * r.kappa * s,
                -2.0 * r.omega * a * c,
                a * r.kappa * c,
            ),
            FormationShape::Rigid => {
                let o = self.offsets_hill_m[i];
                State6::new(o.x, o.y, o.z, 0.0, 0.0, 0.0)
            }
        }
    }

    /// Reference of satellite `i` relative to the lead at `t_s`, in the lead's Hill frame.
    pub fn reference(&self, i: usize, t_s: f64) -> State6 {
        self.about_centre(i, t_s) - self.about_centre(self.lead, t_s)
    }

    /// ECI states at t = 0 of every satellite about the lead state `lead_eci`: the
    /// references, and for the natural shapes the along-track speed set so that each
    /// satellite's energy in `onboard` equals the lead's. The linear condition is the
    /// first-order form of that equality (dE = omega r C); the energy also carries the
    /// second-order terms of the geometry, which read as Cartesian offsets drift about
    /// 1 m per orbit at 1 km (Kepler's period depends on the energy alone).
    pub fn initial_states_eci(&self, lead_eci: &State6, onboard: &Gravity) -> Vec<State6> {
        let energy = |s: &State6| {
            0.5 * Vec3::new(s[3], s[4], s[5]).norm_squared()
                + onboard.potential(&Vec3::new(s[0], s[1], s[2]))
        };
        let along = eci_from_hill(lead_eci).column(1).into_owned();
        (0..self.phases_rad.len())
            .map(|i| {
                if i == self.lead {
                    return *lead_eci;
                }
                let mut s = eci_state_from_rel_hill(lead_eci, &self.reference(i, 0.0));
                if self.shape != FormationShape::Rigid {
                    // |v + l t|^2 = 2 (E_lead - U(r)), the root nearest l = 0.
                    let v = Vec3::new(s[3], s[4], s[5]);
                    let need = 2.0 * (energy(lead_eci) - energy(&s)) + v.norm_squared();
                    let b = v.dot(&along);
                    let disc = b * b - v.norm_squared() + need;
                    if disc >= 0.0 {
                        let l = -b + b.signum() * disc.sqrt();
                        for k in 0..3 {
                            s[3 + k] += l * along[k];
                        }
                    }
                }
                s
            })
            .collect()
    }
}

/// Smallest radial/cross-track distance of relative state `rel` over one in-plane period
/// of the linear J2 motion [m] (along-track left out): the e/i-vector separation. A pair
/// whose value exceeds the keep-out radius cannot meet whatever its along-track drift.
pub fn ei_separation_m(rel: &State6, rates: &RelativeRates) -> f64 {
    const SAMPLES: usize = 720;
    let period = 2.0 * PI / rates.kappa;
    (0..SAMPLES)
        .map(|k| {
            let s = rates.propagate(rel, period * k as f64 / SAMPLES as f64);
            s[0].hypot(s[2])
        })
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
#[path = "natural_formation_tests.rs"]
mod tests;
