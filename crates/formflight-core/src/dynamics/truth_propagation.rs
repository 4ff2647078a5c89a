//! Propagating one spacecraft under the truth: a tight adaptive run for references, and
//! the fixed-step RK4 the simulations use.

use super::slow_forces::SlowForceSampler;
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

    /// The state after `steps` RK4 steps of `h_s` from `x0` at `t0_s`: the multirate
    /// truth at the model's slow-force period (`slow_forces.rs`), or every force at every
    /// stage when that period is 0.
    pub fn rk4(&self, t0_s: f64, x0: &State6, h_s: f64, steps: usize) -> State6 {
        let end = t0_s + steps as f64 * h_s;
        self.rk4_states(t0_s, x0, h_s, &[end])[0]
    }

    /// States at the times `t_out` (ascending, each a whole number of steps `h_s` after
    /// `t0_s`) along one RK4 run, its slow-force samples kept from one output to the next.
    pub fn rk4_states(&self, t0_s: f64, x0: &State6, h_s: f64, t_out: &[f64]) -> Vec<State6> {
        let mut sampler = self.forces.sampler();
        let (mut x, mut k) = (*x0, 0usize);
        let mut out = Vec::with_capacity(t_out.len());
        for &t_end in t_out {
            let k_end = ((t_end - t0_s) / h_s).round().max(0.0) as usize;
            while k < k_end {
                let t = t0_s + k as f64 * h_s;
                x = self.step(sampler.as_mut(), t, &x, h_s);
                k += 1;
            }
            out.push(x);
        }
        out
    }

    /// One RK4 step of `h_s` from `x` at `t_s`: with `sampler` (this model's, from
    /// `TruthForces::sampler`, carried from step to step) the multirate truth, without it
    /// every force at every stage. The body is held over the step.
    pub fn step(
        &self,
        sampler: Option<&mut SlowForceSampler>,
        t_s: f64,
        x: &State6,
        h_s: f64,
    ) -> State6 {
        let Some(sampler) = sampler else {
            return rk4_step(&self.rhs(), t_s, x, h_s);
        };
        let zero = Vec3::zeros();
        let surface = self
            .forces
            .start_step(sampler, &self.provider.at(t_s), t_s, x, &self.body);
        let sampler = &*sampler;
        let f = |ts: f64, xs: &State6| {
            let slow = surface.and_then(|s| Some((sampler.at(ts)?, s)));
            self.forces.derivative_sampled(
                &self.provider.at(ts),
                xs,
                &self.body,
                &zero,
                slow.as_ref().map(|(a, b)| (a, b)),
            )
        };
        rk4_step(&f, t_s, x, h_s)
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

    /// Worst position difference [m] of two runs sampled at the reference's times.
    fn worst(a: &[State6], b: &[State6]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x.fixed_rows::<3>(0) - y.fixed_rows::<3>(0)).norm())
            .fold(0.0, f64::max)
    }

    fn one_day_rk4(period_s: f64) -> (Vec<State6>, Vec<State6>) {
        let reference = rows("orekit/truth_day_leo.csv");
        let (forces, world, body) = orekit_case();
        let forces = forces.with_slow_forces_period(period_s).unwrap();
        let x0 = State6::from_row_slice(&reference[0][1..7]);
        let t_out: Vec<f64> = reference.iter().map(|r| r[0]).collect();
        let prop = TruthPropagation {
            forces: &forces,
            provider: &world,
            body,
        };
        let states = prop.rk4_states(0.0, &x0, 1.0, &t_out);
        let orekit = reference
            .iter()
            .map(|r| State6::from_row_slice(&r[1..7]))
            .collect();
        (states, orekit)
    }

    /// The multirate truth (slow forces sampled every 10 s) against the same RK4 at 1 s
    /// with every force at every stage, and both against Orekit, over one day.
    #[test]
    fn val_multirate_truth_follows_single_rate_and_orekit_over_one_day() {
        let (single, orekit) = one_day_rk4(0.0);
        let (multi, _) = one_day_rk4(10.0);
        let (d_single, d_multi, d_pair) = (
            worst(&single, &orekit),
            worst(&multi, &orekit),
            worst(&multi, &single),
        );
        println!(
            "one day RK4 1 s: single rate vs Orekit {d_single:.3e} m, multirate vs Orekit \
             {d_multi:.3e} m, multirate vs single rate {d_pair:.3e} m"
        );
        assert!(d_single <= 1.0 && d_multi <= 1.0, "{d_single} {d_multi}");
        // A hundredth of the 1 m agreement with an established tool.
        assert!(d_pair <= 0.01, "{d_pair} m");
    }

    #[test]
    #[ignore = "measurement: cargo test --release slow_forces_period_sweep -- --ignored --nocapture"]
    fn slow_forces_period_sweep() {
        let (single, _) = one_day_rk4(0.0);
        for p in [2.0, 5.0, 10.0, 20.0, 30.0, 60.0] {
            let (multi, _) = one_day_rk4(p);
            println!(
                "period {p:4} s: worst over one day {:.3e} m",
                worst(&multi, &single)
            );
        }
    }
}
