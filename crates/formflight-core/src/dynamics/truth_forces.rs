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
use super::gravity_field::GravityField;
use super::harris_priester::harris_priester_density;
use super::shadow::{sunlit_fraction, SUN_RADIUS_M};
use super::third_body::{third_body_accel, MOON_GM_M3_S2, SUN_GM_M3_S2};
use crate::environment::{Environment, EnvironmentProvider};
use crate::error::{require_positive, FfError, FfResult};
use crate::integrators::Rhs;
use crate::{Mat3, State6, Vec3};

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
}

impl TruthForces {
    pub fn build(config: TruthForceConfig) -> FfResult<Self> {
        config.validate()?;
        let field = GravityField::egm2008(config.gravity_degree, config.gravity_order)?;
        Ok(TruthForces {
            config,
            field,
            atmosphere_table: Atmosphere::Vallado,
        })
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
