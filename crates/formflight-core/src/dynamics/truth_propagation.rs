//! Propagating one spacecraft under the truth: a tight adaptive run for references, and
//! the fixed-step RK4 the simulations use.

use super::truth_forces::{SpacecraftBody, TruthForces, TruthRhs};
use crate::environment::EnvironmentProvider;
use crate::error::FfResult;
use crate::integrators::{dop853_integrate, rk4_step};
use crate::{State6, Vec3};

/// One spacecraft in a truth world.
#[derive(Clone, Copy)]
pub struct TruthPropagation<'a> {
    pub forces: &'a TruthForces,
    pub provider: &'a dyn EnvironmentProvider,
    pub body: SpacecraftBody,
}

impl TruthPropagation<'_> {
    fn rhs(&self) -> TruthRhs<'_> {
        TruthRhs {
            forces: self.forces,
            provider: self.provider,
            body: self.body,
            u_gcrf: Vec3::zeros(),
        }
    }

    /// States at each time of `t_out` [s since the provider's epoch] from `x0` at `t0_s`,
    /// with DOP853 at relative tolerance `rtol` and absolute tolerance `atol`.
    pub fn dop853(
        &self,
        t0_s: f64,
        x0: &State6,
        t_out: &[f64],
        rtol: f64,
        atol: f64,
    ) -> FfResult<Vec<State6>> {
        Ok(dop853_integrate(&self.rhs(), t0_s, x0, t_out, rtol, atol, 0.0)?.0)
    }

    /// The state after `steps` RK4 steps of `h_s` from `x0` at `t0_s`.
    pub fn rk4(&self, t0_s: f64, x0: &State6, h_s: f64, steps: usize) -> State6 {
        let rhs = self.rhs();
        let mut x = *x0;
        for k in 0..steps {
            x = rk4_step(&rhs, t0_s + k as f64 * h_s, &x, h_s);
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::truth_forces::{DragModel, TruthForceConfig};
    use crate::dynamics::validation_csv::rows;
    use crate::dynamics::{AreaModel, SurfaceCoefficients, UniformRotationEnvironment};
    use crate::Mat3;

    /// The world and spacecraft of `validation/orekit/make_truth_day_reference.py`.
    fn orekit_case() -> (TruthForces, UniformRotationEnvironment, SpacecraftBody) {
        let forces = TruthForces::build(TruthForceConfig {
            gravity_degree: 20,
            gravity_order: 20,
            sun: true,
            moon: true,
            drag: DragModel::HarrisPriester { exponent: 6.0 },
            srp: true,
            shadow: true,
            area: AreaModel::Cannonball { area_m2: 0.04 },
            surface: SurfaceCoefficients::cannonball(2.2, 1.3),
        })
        .unwrap();
        let world = UniformRotationEnvironment::validation_world(1.0);
        let body = SpacecraftBody {
            mass_kg: 6.5,
            body_from_gcrf: Mat3::identity(),
        };
        (forces, world, body)
    }

    #[test]
    fn val_one_day_leo_full_truth_matches_orekit_within_1_m() {
        let reference = rows("orekit/truth_day_leo.csv");
        let (forces, world, body) = orekit_case();
        let x0 = State6::from_row_slice(&reference[0][1..7]);
        let t_out: Vec<f64> = reference.iter().map(|r| r[0]).collect();
        // Without event location at the shadow boundaries the adaptive run needs a tight
        // tolerance to step through the penumbra's kinks (at 1e-13 the SRP part alone
        // differs by 0.21 m, at 1e-14 by 0.06 m; gravity and third bodies by 0.1 mm).
        let prop = TruthPropagation {
            forces: &forces,
            provider: &world,
            body,
        };
        let states = prop.dop853(0.0, &x0, &t_out, 1e-14, 1e-10).unwrap();
        let mut worst: f64 = 0.0;
        for (x, r) in states.iter().zip(&reference) {
            let d =
                (x.fixed_rows::<3>(0) - State6::from_row_slice(&r[1..7]).fixed_rows::<3>(0)).norm();
            worst = worst.max(d);
        }
        println!("one day, full truth vs Orekit: worst position difference {worst:.4e} m");
        assert!(worst <= 1.0, "{worst} m");
    }
}
