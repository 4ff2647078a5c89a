//! The complete translational force model of one spacecraft.

use super::{Drag, Gravity};
use crate::integrators::Rhs;
use crate::{State6, Vec3};

#[derive(Debug, Clone, PartialEq)]
pub struct ForceModel {
    pub gravity: Gravity,
    pub drag: Option<Drag>,
}

impl ForceModel {
    pub fn new(gravity: Gravity, drag: Option<Drag>) -> Self {
        ForceModel { gravity, drag }
    }

    /// Natural acceleration (gravity and drag) at ECI position r, velocity v [m/s^2].
    #[inline(always)]
    pub fn accel(&self, r: &Vec3, v: &Vec3) -> Vec3 {
        let mut a = self.gravity.accel(r);
        if let Some(d) = &self.drag {
            a += d.accel(r, v);
        }
        a
    }

    /// State derivative with an added (thrust) acceleration `u_eci` [m/s^2].
    #[inline(always)]
    pub fn derivative(&self, x: &State6, u_eci: &Vec3) -> State6 {
        let r = Vec3::new(x[0], x[1], x[2]);
        let v = Vec3::new(x[3], x[4], x[5]);
        let a = self.accel(&r, &v) + u_eci;
        State6::new(v.x, v.y, v.z, a.x, a.y, a.z)
    }
}

/// The force model with a constant added (thrust) acceleration, as an integrator
/// right-hand side that inlines into the integrator loop.
#[derive(Debug, Clone, Copy)]
pub struct ForceRhs<'a> {
    pub model: &'a ForceModel,
    /// Added acceleration in ECI [m/s^2].
    pub u_eci: Vec3,
}

impl<'a> ForceRhs<'a> {
    /// Natural motion, no added acceleration.
    pub fn coast(model: &'a ForceModel) -> Self {
        ForceRhs {
            model,
            u_eci: Vec3::zeros(),
        }
    }
}

impl Rhs<6> for ForceRhs<'_> {
    #[inline(always)]
    fn eval(&self, _t: f64, x: &State6) -> State6 {
        self.model.derivative(x, &self.u_eci)
    }
}
