//! A constant-magnitude thruster on one body axis, with propellant consumption and
//! seeded Gaussian magnitude and direction errors drawn once per firing.

use crate::astro::constants::STANDARD_GRAVITY_M_S2;
use crate::error::{require_non_negative, require_positive, FfError, FfResult};
use crate::Vec3;
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

#[derive(Debug, Clone, PartialEq)]
pub struct ThrusterSettings {
    /// Thrust magnitude [N] (CanX-4&5 CNAPS: 0.005).
    pub thrust_n: f64,
    /// Specific impulse [s] (CNAPS: 35).
    pub isp_s: f64,
    /// Wet mass at the start [kg] (CanX-4&5: 7).
    pub wet_mass_kg: f64,
    /// Propellant on board at the start [kg]; thrust stops when it runs out.
    pub propellant_kg: f64,
    /// 1-sigma relative thrust magnitude error [-].
    pub magnitude_sigma: f64,
    /// 1-sigma thrust direction error, per axis perpendicular to the thrust [rad].
    pub direction_sigma_rad: f64,
}

impl ThrusterSettings {
    pub fn validate(&self) -> FfResult<()> {
        require_positive("thrust_n", self.thrust_n)?;
        require_positive("isp_s", self.isp_s)?;
        require_positive("wet_mass_kg", self.wet_mass_kg)?;
        require_non_negative("propellant_kg", self.propellant_kg)?;
        if self.propellant_kg >= self.wet_mass_kg {
            return Err(FfError::invalid(
                "propellant_kg",
                self.propellant_kg,
                "must be less than wet_mass_kg",
            ));
        }
        require_non_negative("magnitude_sigma", self.magnitude_sigma)?;
        require_non_negative("direction_sigma_rad", self.direction_sigma_rad)?;
        Ok(())
    }

    /// Exhaust mass flow while firing [kg/s].
    pub fn mass_flow_kg_s(&self) -> f64 {
        self.thrust_n / (self.isp_s * STANDARD_GRAVITY_M_S2)
    }
}

/// Thruster state during a run.
#[derive(Debug, Clone)]
pub struct Thruster {
    pub settings: ThrusterSettings,
    /// Current mass [kg].
    pub mass_kg: f64,
    /// Total delta-v delivered [m/s] (integral of thrust / mass).
    pub dv_m_s: f64,
    /// Total firing time [s].
    pub on_time_total_s: f64,
}

/// One firing as executed: the actual thrust magnitude factor and direction (ECI unit vector).
#[derive(Debug, Clone, Copy)]
pub struct Firing {
    pub magnitude_factor: f64,
    pub direction_eci: Vec3,
}

impl Thruster {
    pub fn new(settings: ThrusterSettings) -> FfResult<Self> {
        settings.validate()?;
        let m = settings.wet_mass_kg;
        Ok(Thruster {
            settings,
            mass_kg: m,
            dv_m_s: 0.0,
            on_time_total_s: 0.0,
        })
    }

    /// Propellant left [kg].
    pub fn propellant_left_kg(&self) -> f64 {
        self.settings.propellant_kg - (self.settings.wet_mass_kg - self.mass_kg)
    }

    /// Maximum acceleration at the current mass [m/s^2] (U_max of eq. 22).
    pub fn max_accel_m_s2(&self) -> f64 {
        self.settings.thrust_n / self.mass_kg
    }

    /// Draw the errors of one firing along the pointed axis `axis_eci` (unit vector).
    pub fn draw_firing<R: Rng>(&self, axis_eci: &Vec3, rng: &mut R) -> Firing {
        let s = &self.settings;
        let z0: f64 = StandardNormal.sample(rng);
        let z1: f64 = StandardNormal.sample(rng);
        let z2: f64 = StandardNormal.sample(rng);
        let mag = 1.0 + s.magnitude_sigma * z0;
        let (e1, e2) = perpendicular_basis(axis_eci);
        let a = s.direction_sigma_rad * z1;
        let b = s.direction_sigma_rad * z2;
        let dir = (axis_eci + a * e1 + b * e2).normalize();
        Firing {
            magnitude_factor: mag.max(0.0),
            direction_eci: dir,
        }
    }

    /// Firing time available before the propellant runs out [s].
    pub fn burn_time_left_s(&self, magnitude_factor: f64) -> f64 {
        let flow = self.settings.mass_flow_kg_s() * magnitude_factor.max(1e-12);
        self.propellant_left_kg().max(0.0) / flow
    }

    /// Account for a firing of `dt_s` with magnitude factor `f`: mass falls at
    /// F f / (Isp g0); the delta-v is the rocket equation over that interval.
    pub fn consume(&mut self, dt_s: f64, f: f64) {
        if dt_s <= 0.0 {
            return;
        }
        let m0 = self.mass_kg;
        let m1 = m0 - self.settings.mass_flow_kg_s() * f * dt_s;
        self.dv_m_s += self.settings.isp_s * STANDARD_GRAVITY_M_S2 * (m0 / m1).ln();
        self.mass_kg = m1;
        self.on_time_total_s += dt_s;
    }
}

/// Two unit vectors perpendicular to `a` and to each other.
pub fn perpendicular_basis(a: &Vec3) -> (Vec3, Vec3) {
    let helper = if a.x.abs() < 0.9 {
        Vec3::x()
    } else {
        Vec3::y()
    };
    let e1 = a.cross(&helper).normalize();
    let e2 = a.cross(&e1);
    (e1, e2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rocket_equation_and_mass_flow() {
        let s = ThrusterSettings {
            thrust_n: 0.005,
            isp_s: 35.0,
            wet_mass_kg: 7.0,
            propellant_kg: 0.3,
            magnitude_sigma: 0.0,
            direction_sigma_rad: 0.0,
        };
        let mut t = Thruster::new(s).unwrap();
        for _ in 0..1000 {
            t.consume(1.0, 1.0);
        }
        let m_expect = 7.0 - 0.005 / (35.0 * 9.80665) * 1000.0;
        assert!((t.mass_kg - m_expect).abs() < 1e-12);
        let dv = 35.0 * 9.80665 * (7.0 / m_expect).ln();
        assert!((t.dv_m_s - dv).abs() < 1e-10);
        // Nearly F t / m for a small burn.
        assert!((t.dv_m_s - 0.005 * 1000.0 / 7.0).abs() / t.dv_m_s < 2e-3);
    }
}
