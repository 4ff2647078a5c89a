//! The cluster under a `[truth]` world: the same table, rules and builder as station
//! keeping (`config/truth.rs`), each satellite stepped by the core's truth propagation
//! (`dynamics/truth_propagation.rs`), the chasers' onboard models unchanged
//! (docs/models/truth_and_onboard_models.md, "Clusters").
//!
//! Every satellite is a spacecraft body of `truth.chief_mass_kg` (the cluster's impulses
//! spend no modelled propellant) whose cube, if the surface is one, holds its own Hill
//! frame (body x radial, z along the orbit normal), as the station-keeping chief does.

use super::cluster_config::ClusterConfig;
use crate::dynamics::truth_propagation::TruthPropagation;
use crate::dynamics::{SlowForceSampler, SpacecraftBody, TruthWorld};
use crate::error::{FfError, FfResult};
use crate::frames::hill_from_eci;
use crate::real_world::EnvironmentConfig;
use crate::State6;

impl ClusterConfig {
    /// The `[truth]` table's own rules (as station keeping's), then what a cluster under
    /// it cannot also have: the `[dynamics]` truth it replaces.
    pub(super) fn validate_truth(&self) -> FfResult<()> {
        let Some(t) = &self.truth else {
            return Ok(());
        };
        if let Some(e) = t.problems().into_iter().next() {
            return Err(e);
        }
        if self.dynamics.drag {
            return Err(FfError::invalid(
                "dynamics.drag",
                true,
                "false with a [truth] table (its drag is truth.drag, on the truth's surface)",
            ));
        }
        if self.dynamics.gravity_degree != 1 {
            return Err(FfError::invalid(
                "dynamics.gravity_degree",
                self.dynamics.gravity_degree,
                "1 with a [truth] table (its field is truth.gravity_degree x \
                 truth.gravity_order; the chasers' onboard model is \
                 guidance.onboard_gravity_degree or formation.onboard_gravity_degree)",
            ));
        }
        Ok(())
    }

    /// The `[truth]` world in the sky of the scenario's epoch, tabulated over the run
    /// (None: the `[dynamics]` zonal truth).
    pub(super) fn truth_world(&self) -> FfResult<Option<TruthWorld>> {
        let Some(t) = &self.truth else {
            return Ok(None);
        };
        let d = EnvironmentConfig::default();
        let sky = EnvironmentConfig {
            epoch: self.epoch.clone().unwrap_or(d.epoch),
            time_scale: self.time_scale.clone().unwrap_or(d.time_scale),
            eop_file: self.eop_file.clone(),
        };
        // One cycle past the end: the last step's stages stay inside the tables.
        t.world(&sky, self.duration_s + self.replan_s).map(Some)
    }
}

/// The satellites' truth stepping under a world: one slow-force sampler per satellite,
/// carried from step to step.
pub(super) struct ClusterTruth {
    world: TruthWorld,
    samplers: Vec<Option<SlowForceSampler>>,
}

impl ClusterTruth {
    pub(super) fn new(world: &TruthWorld, n: usize) -> Self {
        ClusterTruth {
            world: world.clone(),
            samplers: (0..n).map(|_| world.forces.sampler()).collect(),
        }
    }

    pub(super) fn world(&self) -> &TruthWorld {
        &self.world
    }

    /// Satellite `i` from `x` at `t_s` [s since the epoch] one RK4 step of `h_s` on.
    pub(super) fn step(&mut self, i: usize, t_s: f64, x: &State6, h_s: f64) -> State6 {
        let body = SpacecraftBody {
            mass_kg: self.world.chief_mass_kg,
            body_from_gcrf: hill_from_eci(x),
        };
        let prop = TruthPropagation {
            forces: &self.world.forces,
            provider: &*self.world.provider,
            body,
        };
        prop.step(self.samplers[i].as_mut(), t_s, x, h_s)
    }
}

#[cfg(test)]
#[path = "cluster_truth_tests.rs"]
mod tests;
