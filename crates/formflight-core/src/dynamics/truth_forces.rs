//! The truth force model: what the simulated world applies to each spacecraft, chosen
//! apart from the onboard model the flight software carries.
//!
//! Gravity field n x m in ITRF, Sun and Moon point masses, drag (Harris-Priester or the
//! exponential table, co-rotating atmosphere), solar radiation pressure behind a conical
//! Earth shadow, each with a cannonball or a flat-plate surface at the spacecraft's
//! attitude and current mass. Earth orientation and the Sun and Moon come from an
//! `Environment` at the instant of evaluation.

use super::area_model::{AreaModel, SurfaceCoefficients};
use super::drag::Atmosphere;
use super::gravity::Gravity;
use super::gravity_field::GravityField;
use super::harris_priester::harris_priester_density;
use super::shadow::{shadow_edge_distance_rad, sunlit_fraction, SUN_RADIUS_M};
use super::slow_forces::SlowSample;
use super::third_body::{third_body_accel, MOON_GM_M3_S2, SUN_GM_M3_S2};
use crate::environment::{Environment, EnvironmentProvider};
use crate::error::{require_positive, FfError, FfResult};
use crate::integrators::Rhs;
use crate::{Mat3, State6, Vec3};

/// Default period of the multirate truth's slow-force samples [s] (`slow_forces.rs`).
pub const DEFAULT_SLOW_FORCES_PERIOD_S: f64 = 10.0;
/// Longest sample period accepted [s]: a quarter of the ~270 s on which the degree-20
/// field changes, beyond which the extrapolation error grows as (omega T)^4 past 1e-7.
pub const MAX_SLOW_FORCES_PERIOD_S: f64 = 60.0;

/// Solar radiation pressure at 1 AU [N/m^2] (Montenbruck & Gill 2000, eq. 3.69).
pub const SOLAR_PRESSURE_1AU_N_M2: f64 = 4.56e-6;
/// Astronomical unit (IAU 2012) [m].
pub const ASTRONOMICAL_UNIT_M: f64 = 149_597_870_700.0;

/// Density model of the truth's drag.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DragModel {
    None,
    /// Harris-Priester with the diurnal bulge; `exponent` n of cos^n(psi/2).
    HarrisPriester {
        exponent: f64,
    },
    /// Vallado's piecewise exponential table over a spherical Earth (no bulge).
    ExponentialTable,
}

/// Settings of the truth force model; field names are the scenario's `[truth]` keys.
#[derive(Debug, Clone, PartialEq)]
pub struct TruthForceConfig {
    pub gravity_degree: usize,
    pub gravity_order: usize,
    pub sun: bool,
    pub moon: bool,
    pub drag: DragModel,
    pub srp: bool,
    /// Conical Earth shadow on the SRP (off: always lit).
    pub shadow: bool,
    pub area: AreaModel,
    pub surface: SurfaceCoefficients,
}

impl TruthForceConfig {
    /// The high-fidelity truth for a 20 cm cube: EGM2008 20 x 20, Sun, Moon,
    /// Harris-Priester (n = 6, polar orbit), SRP with conical shadow, cube facets.
    pub fn high_fidelity_cube(edge_m: f64) -> FfResult<Self> {
        Ok(TruthForceConfig {
            gravity_degree: 20,
            gravity_order: 20,
            sun: true,
            moon: true,
            drag: DragModel::HarrisPriester { exponent: 6.0 },
            srp: true,
            shadow: true,
            area: AreaModel::cube(edge_m)?,
            surface: SurfaceCoefficients {
                drag_coefficient: 2.2,
                reflectivity_coefficient: 1.3,
                specular_reflectivity: 0.1,
                diffuse_reflectivity: 0.2,
            },
        })
    }

    pub fn validate(&self) -> FfResult<()> {
        self.area.validate()?;
        self.surface.validate()?;
        if let DragModel::HarrisPriester { exponent } = self.drag {
            if !(exponent.is_finite() && (2.0..=12.0).contains(&exponent)) {
                return Err(FfError::invalid(
                    "harris_priester_exponent",
                    exponent,
                    "must lie in [2, 12] (2 low inclination, 6 polar)",
                ));
            }
        }
        Ok(())
    }
}

/// The facets' response held over one truth step (`TruthForces::step_surface`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSurface {
    /// Radiation force per unit pressure, GCRF [m^2].
    pub radiation_force_per_pressure_m2: Vec3,
}

/// What the truth needs to know of one spacecraft at an instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpacecraftBody {
    pub mass_kg: f64,
    /// Attitude: `v_body = body_from_gcrf * v_gcrf` (ignored by a cannonball).
    pub body_from_gcrf: Mat3,
}

/// The built truth force model.
#[derive(Debug, Clone, PartialEq)]
pub struct TruthForces {
    pub config: TruthForceConfig,
    pub field: GravityField,
    atmosphere_table: Atmosphere,
    /// The field's closed-form zonal part (J2..J6 at most), evaluated at every stage.
    zonal: Gravity,
    /// Sample period of the slow forces [s]; 0: every stage evaluates every force.
    slow_forces_period_s: f64,
}

impl TruthForces {
    pub fn build(config: TruthForceConfig) -> FfResult<Self> {
        config.validate()?;
        let field = GravityField::egm2008(config.gravity_degree, config.gravity_order)?;
        let zonal = Gravity::egm2008(config.gravity_degree.clamp(1, 6))?;
        Ok(TruthForces {
            config,
            field,
            atmosphere_table: Atmosphere::Vallado,
            zonal,
            slow_forces_period_s: DEFAULT_SLOW_FORCES_PERIOD_S,
        })
    }

    /// The same forces with the slow ones sampled every `period_s` [s] (0: all of them
    /// at every stage, the single-rate truth).
    pub fn with_slow_forces_period(mut self, period_s: f64) -> FfResult<Self> {
        if !(period_s.is_finite() && (0.0..=MAX_SLOW_FORCES_PERIOD_S).contains(&period_s)) {
            return Err(FfError::invalid(
                "slow_forces_period_s",
                period_s,
                &format!(
                    "must lie in [0, {MAX_SLOW_FORCES_PERIOD_S}] s (0: every force at every stage)"
                ),
            ));
        }
        self.slow_forces_period_s = period_s;
        Ok(self)
    }

    /// Sample period of the slow forces [s] (0: single rate).
    pub fn slow_forces_period_s(&self) -> f64 {
        self.slow_forces_period_s
    }

    /// The slow parts of the truth at state `x` (multirate truth, `slow_forces.rs`).
    pub fn slow_sample(&self, env: &Environment, x: &State6) -> SlowSample {
        let r = Vec3::new(x[0], x[1], x[2]);
        let r_itrf = env.itrf_from_gcrf * r;
        let remainder = self.field.accel_body(&r_itrf) - self.zonal.accel(&r_itrf);
        let mut flux = Vec3::zeros();
        let mut near_edge = false;
        if self.config.srp {
            let nu = if self.config.shadow {
                let speed = Vec3::new(x[3], x[4], x[5]).norm();
                // The angle swept in four periods (and one more step) with a margin.
                let sweep = 2.0 * (4.0 * self.slow_forces_period_s + 1.0) * speed / r.norm();
                near_edge = shadow_edge_distance_rad(
                    &r,
                    &env.sun_pos_gcrf_m,
                    self.field.radius_m,
                    SUN_RADIUS_M,
                ) < sweep;
                sunlit_fraction(&r, &env.sun_pos_gcrf_m, self.field.radius_m, SUN_RADIUS_M)
            } else {
                1.0
            };
            let to_sun = env.sun_pos_gcrf_m - r;
            let d = to_sun.norm();
            flux = nu * SOLAR_PRESSURE_1AU_N_M2 * (ASTRONOMICAL_UNIT_M / d).powi(2) / d * to_sun;
        }
        SlowSample {
            field_remainder_gcrf: env.itrf_from_gcrf.transpose() * remainder,
            third_body_gcrf: self.third_body_accel(env, &r),
            density_kg_m3: self.density(env, &r),
            solar_flux_gcrf: flux,
            near_shadow_edge: near_edge,
        }
    }

    /// The facets' radiation response over one step (attitude held over the step): the
    /// force per unit pressure along the sampled flux. The Sun's direction turns by 5e-8 rad
    /// within a 1 s step. (The drag area is not held: the air-relative velocity turns by
    /// 1e-3 rad per step, and holding the cube's area over the step moved a one-day orbit
    /// at 500 km by 8 cm, against 0.8 mm evaluated at every stage.)
    pub fn step_surface(&self, sc: &SpacecraftBody, slow: &SlowSample) -> StepSurface {
        let p = slow.solar_flux_gcrf.norm();
        let radiation_force_per_pressure_m2 = if p > 0.0 {
            self.config.area.radiation_force_per_pressure(
                &(slow.solar_flux_gcrf / p),
                &sc.body_from_gcrf,
                &self.config.surface,
            )
        } else {
            Vec3::zeros()
        };
        StepSurface {
            radiation_force_per_pressure_m2,
        }
    }

    /// Total natural acceleration in GCRF [m/s^2] with the slow parts taken from `slow`
    /// and the facets' response from `surface`: the closed-form zonals, and drag and
    /// radiation pressure at the stage's velocity, density, flux and mass, are evaluated
    /// here.
    pub fn accel_from_sample(
        &self,
        env: &Environment,
        r: &Vec3,
        v: &Vec3,
        sc: &SpacecraftBody,
        slow: &SlowSample,
        surface: &StepSurface,
    ) -> Vec3 {
        let r_itrf = env.itrf_from_gcrf * r;
        let mut a = env.itrf_from_gcrf.transpose() * self.zonal.accel(&r_itrf)
            + slow.field_remainder_gcrf
            + slow.third_body_gcrf;
        if self.config.drag != DragModel::None && slow.density_kg_m3 > 0.0 {
            a += self.drag_with_density(env, r, v, sc, slow.density_kg_m3);
        }
        if !self.config.srp {
            return a;
        }
        if slow.near_shadow_edge {
            return a + self.srp_accel(env, r, sc);
        }
        a + slow.solar_flux_gcrf.norm() / sc.mass_kg * surface.radiation_force_per_pressure_m2
    }

    /// Gravity-field acceleration in GCRF [m/s^2].
    #[inline]
    pub fn gravity_accel(&self, env: &Environment, r_gcrf: &Vec3) -> Vec3 {
        let r_itrf = env.itrf_from_gcrf * r_gcrf;
        env.itrf_from_gcrf.transpose() * self.field.accel_body(&r_itrf)
    }

    /// Sun and Moon point-mass perturbations in GCRF [m/s^2].
    #[inline]
    pub fn third_body_accel(&self, env: &Environment, r_gcrf: &Vec3) -> Vec3 {
        let mut a = Vec3::zeros();
        if self.config.sun {
            a += third_body_accel(SUN_GM_M3_S2, r_gcrf, &env.sun_pos_gcrf_m);
        }
        if self.config.moon {
            a += third_body_accel(MOON_GM_M3_S2, r_gcrf, &env.moon_pos_gcrf_m);
        }
        a
    }

    /// Atmospheric density at the spacecraft [kg/m^3].
    pub fn density(&self, env: &Environment, r_gcrf: &Vec3) -> f64 {
        match self.config.drag {
            DragModel::None => 0.0,
            DragModel::HarrisPriester { exponent } => harris_priester_density(
                &(env.itrf_from_gcrf * r_gcrf),
                &(env.itrf_from_gcrf * env.sun_pos_gcrf_m),
                exponent,
            ),
            DragModel::ExponentialTable => self
                .atmosphere_table
                .density(r_gcrf.norm() - self.field.radius_m),
        }
    }

    /// Drag in GCRF [m/s^2], the atmosphere co-rotating with the Earth.
    pub fn drag_accel(&self, env: &Environment, r: &Vec3, v: &Vec3, sc: &SpacecraftBody) -> Vec3 {
        let rho = self.density(env, r);
        if rho == 0.0 {
            return Vec3::zeros();
        }
        self.drag_with_density(env, r, v, sc, rho)
    }

    fn drag_with_density(
        &self,
        env: &Environment,
        r: &Vec3,
        v: &Vec3,
        sc: &SpacecraftBody,
        rho: f64,
    ) -> Vec3 {
        let omega_gcrf = env.itrf_from_gcrf.transpose() * env.earth_rate_itrf_rad_s;
        let v_rel = v - omega_gcrf.cross(r);
        let speed = v_rel.norm();
        if speed == 0.0 {
            return Vec3::zeros();
        }
        let area = self
            .config
            .area
            .projected_area_m2(&(v_rel / speed), &sc.body_from_gcrf);
        -0.5 * rho * self.config.surface.drag_coefficient * area / sc.mass_kg * speed * v_rel
    }

    /// Solar radiation pressure in GCRF [m/s^2], behind the conical shadow if enabled.
    pub fn srp_accel(&self, env: &Environment, r: &Vec3, sc: &SpacecraftBody) -> Vec3 {
        let nu = if self.config.shadow {
            sunlit_fraction(r, &env.sun_pos_gcrf_m, self.field.radius_m, SUN_RADIUS_M)
        } else {
            1.0
        };
        if nu == 0.0 {
            return Vec3::zeros();
        }
        let to_sun = env.sun_pos_gcrf_m - r;
        let d = to_sun.norm();
        let pressure = nu * SOLAR_PRESSURE_1AU_N_M2 * (ASTRONOMICAL_UNIT_M / d).powi(2);
        let f = self.config.area.radiation_force_per_pressure(
            &(to_sun / d),
            &sc.body_from_gcrf,
            &self.config.surface,
        );
        pressure / sc.mass_kg * f
    }

    /// Total natural acceleration in GCRF [m/s^2].
    #[inline]
    pub fn accel(&self, env: &Environment, r: &Vec3, v: &Vec3, sc: &SpacecraftBody) -> Vec3 {
        let mut a = self.gravity_accel(env, r) + self.third_body_accel(env, r);
        if self.config.drag != DragModel::None {
            a += self.drag_accel(env, r, v, sc);
        }
        if self.config.srp {
            a += self.srp_accel(env, r, sc);
        }
        a
    }

    /// State derivative with an added (thrust) acceleration `u_gcrf` [m/s^2].
    #[inline]
    pub fn derivative(
        &self,
        env: &Environment,
        x: &State6,
        sc: &SpacecraftBody,
        u_gcrf: &Vec3,
    ) -> State6 {
        let r = Vec3::new(x[0], x[1], x[2]);
        let v = Vec3::new(x[3], x[4], x[5]);
        let a = self.accel(env, &r, &v, sc) + u_gcrf;
        State6::new(v.x, v.y, v.z, a.x, a.y, a.z)
    }

    /// `derivative` with the slow forces from `slow` and the facets' response from
    /// `surface` when given (multirate truth).
    #[inline]
    pub fn derivative_sampled(
        &self,
        env: &Environment,
        x: &State6,
        sc: &SpacecraftBody,
        u_gcrf: &Vec3,
        slow: Option<(&SlowSample, &StepSurface)>,
    ) -> State6 {
        let Some((slow, surface)) = slow else {
            return self.derivative(env, x, sc, u_gcrf);
        };
        let r = Vec3::new(x[0], x[1], x[2]);
        let v = Vec3::new(x[3], x[4], x[5]);
        let a = self.accel_from_sample(env, &r, &v, sc, slow, surface) + u_gcrf;
        State6::new(v.x, v.y, v.z, a.x, a.y, a.z)
    }

    /// A sampler for one spacecraft at this model's period, or `None` for the single-rate
    /// truth (period 0).
    pub fn sampler(&self) -> Option<super::slow_forces::SlowForceSampler> {
        (self.slow_forces_period_s > 0.0)
            .then(|| super::slow_forces::SlowForceSampler::new(self.slow_forces_period_s))
    }

    /// At the start `t_s` of a step: take a sample if one is due, and return the facets'
    /// response for the step (`None` while the sampler has too few samples, when every
    /// force is evaluated afresh).
    pub fn start_step(
        &self,
        sampler: &mut super::slow_forces::SlowForceSampler,
        env: &Environment,
        t_s: f64,
        x: &State6,
        sc: &SpacecraftBody,
    ) -> Option<StepSurface> {
        if sampler.due(t_s) {
            sampler.push(t_s, &self.slow_sample(env, x));
        }
        sampler.at(t_s).map(|slow| self.step_surface(sc, &slow))
    }
}

/// One spacecraft under the truth as an integrator right-hand side; `t` is seconds since
/// the provider's epoch.
pub struct TruthRhs<'a> {
    pub forces: &'a TruthForces,
    pub provider: &'a dyn EnvironmentProvider,
    pub body: SpacecraftBody,
    pub u_gcrf: Vec3,
}

impl Rhs<6> for TruthRhs<'_> {
    #[inline]
    fn eval(&self, t: f64, x: &State6) -> State6 {
        let env = self.provider.at(t);
        self.forces.derivative(&env, x, &self.body, &self.u_gcrf)
    }
}

/// Shared truth of a formation: the model, the world it is evaluated in, and what the
/// formation's own state does not carry.
#[derive(Clone)]
pub struct TruthWorld {
    pub forces: std::sync::Arc<TruthForces>,
    pub provider: std::sync::Arc<dyn EnvironmentProvider>,
    /// Chief mass [kg] (the chief does not thrust; the deputy's mass is its thruster's).
    pub chief_mass_kg: f64,
}

impl std::fmt::Debug for TruthWorld {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TruthWorld")
            .field("forces", &self.forces.config)
            .field("chief_mass_kg", &self.chief_mass_kg)
            .finish_non_exhaustive()
    }
}

/// Mass must stay positive for the area-to-mass ratio.
pub fn require_body(sc: &SpacecraftBody) -> FfResult<()> {
    require_positive("mass_kg", sc.mass_kg).map(|_| ())
}

#[cfg(test)]
#[path = "truth_forces_tests.rs"]
mod tests;
