//! The formation's truth stepping: both spacecraft under the onboard-equal model, or under
//! a `TruthWorld`: both spacecraft under the full
//! truth forces at their own attitude and mass, the Earth orientation and the Sun and Moon
//! taken once per evaluation for both.
//!
//! Attitude for the surface model: the chief holds its Hill frame (body x radial, z along
//! the orbit normal); the deputy's body x is its thrust axis, z the nearest direction to
//! the chief's orbit normal. For a cannonball it does not matter.

use crate::dynamics::{SlowForceSampler, SpacecraftBody, StepSurface, TruthWorld};
use crate::frames::hill::hill_from_eci;
use crate::integrators::rk4::Rhs;
use crate::{Mat3, State6, Vec3};
use nalgebra::SVector;

pub(super) type State12 = SVector<f64, 12>;

/// Chief and deputy stacked in one 12-state, the deputy with a constant thrust
/// acceleration; a struct rather than a closure so RK4 inlines the force model.
pub(super) struct PairRhs<'a> {
    pub(super) model: &'a crate::dynamics::ForceModel,
    pub(super) u_deputy: Vec3,
}

impl Rhs<12> for PairRhs<'_> {
    #[inline(always)]
    fn eval(&self, _t: f64, x: &State12) -> State12 {
        let c = x.fixed_rows::<6>(0).into_owned();
        let d = x.fixed_rows::<6>(6).into_owned();
        let dc = self.model.derivative(&c, &Vec3::zeros());
        let dd = self.model.derivative(&d, &self.u_deputy);
        let mut out = State12::zeros();
        out.fixed_rows_mut::<6>(0).copy_from(&dc);
        out.fixed_rows_mut::<6>(6).copy_from(&dd);
        out
    }
}

/// Chief and deputy stacked in one 12-state under the truth world, the deputy with a
/// constant thrust acceleration; with `slow` (multirate truth) the slow forces come from
/// the samplers of (chief, deputy).
pub(super) struct PairTruthRhs<'a> {
    pub world: &'a TruthWorld,
    pub chief: SpacecraftBody,
    pub deputy: SpacecraftBody,
    pub u_deputy: Vec3,
    pub slow: Option<&'a [SlowForceSampler; 2]>,
    /// The facets' response of (chief, deputy) over the step.
    pub surfaces: [Option<StepSurface>; 2],
}

impl Rhs<12> for PairTruthRhs<'_> {
    #[inline]
    fn eval(&self, t: f64, x: &State12) -> State12 {
        let env = self.world.provider.at(t);
        let f = &self.world.forces;
        let c = x.fixed_rows::<6>(0).into_owned();
        let d = x.fixed_rows::<6>(6).into_owned();
        let (sc, sd) = match self.slow {
            Some([a, b]) => (a.at(t).zip(self.surfaces[0]), b.at(t).zip(self.surfaces[1])),
            None => (None, None),
        };
        let dc = f.derivative_sampled(
            &env,
            &c,
            &self.chief,
            &Vec3::zeros(),
            sc.as_ref().map(|(a, b)| (a, b)),
        );
        let dd = f.derivative_sampled(
            &env,
            &d,
            &self.deputy,
            &self.u_deputy,
            sd.as_ref().map(|(a, b)| (a, b)),
        );
        let mut out = State12::zeros();
        out.fixed_rows_mut::<6>(0).copy_from(&dc);
        out.fixed_rows_mut::<6>(6).copy_from(&dd);
        out
    }
}

/// Attitude and mass of (chief, deputy) for one truth step.
pub(super) fn pair_bodies(
    world: &TruthWorld,
    chief: &State6,
    thrust_axis_eci: &Vec3,
    deputy_mass_kg: f64,
) -> (SpacecraftBody, SpacecraftBody) {
    let hill = hill_from_eci(chief);
    let normal: Vec3 = hill.row(2).transpose();
    let x = thrust_axis_eci.normalize();
    let z_raw = normal - normal.dot(&x) * x;
    // With the axis along the normal, any perpendicular completes the frame.
    let z = if z_raw.norm() > 1e-6 {
        z_raw.normalize()
    } else {
        hill.row(0).transpose()
    };
    let y = z.cross(&x);
    let deputy_att = Mat3::from_rows(&[x.transpose(), y.transpose(), z.transpose()]);
    (
        SpacecraftBody {
            mass_kg: world.chief_mass_kg,
            body_from_gcrf: hill,
        },
        SpacecraftBody {
            mass_kg: deputy_mass_kg,
            body_from_gcrf: deputy_att,
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::kepler::KeplerElements;
    use crate::dynamics::{
        AreaModel, DragModel, ForceModel, Gravity, SurfaceCoefficients, TruthForceConfig,
        TruthForces, UniformRotationEnvironment,
    };
    use crate::sim::formation_sim::{tests::config, FormationSim};
    use std::sync::Arc;

    fn zonal_world(degree: usize) -> TruthWorld {
        let forces = TruthForces::build(TruthForceConfig {
            gravity_degree: degree,
            gravity_order: 0,
            sun: false,
            moon: false,
            drag: DragModel::None,
            srp: false,
            shadow: false,
            area: AreaModel::cube(0.2).unwrap(),
            surface: SurfaceCoefficients::cannonball(2.2, 1.3),
        })
        .unwrap();
        TruthWorld {
            forces: Arc::new(forces),
            provider: Arc::new(UniformRotationEnvironment {
                angle0_rad: 0.3,
                rate_rad_s: 7.292115e-5,
                sun_pos_gcrf_m: Vec3::new(1.5e11, 0.0, 0.0),
                moon_pos_gcrf_m: Vec3::new(0.0, 3.8e8, 0.0),
            }),
            chief_mass_kg: 6.5,
        }
    }

    fn start() -> (State6, State6) {
        let g = Gravity::egm2008(6).unwrap();
        let el = KeplerElements {
            a_m: g.radius_m + 650e3,
            e: 0.001,
            inc: 98f64.to_radians(),
            raan: 0.3,
            argp: 0.5,
            nu: 0.1,
        };
        let c0 = el.to_cartesian(g.mu);
        let mut d0 = c0;
        d0[1] += 500.0;
        (c0, d0)
    }

    /// The truth world's spherical-harmonic field, cut to the zonal J2..J6, flies the
    /// formation the same as the closed-form zonal truth (a second method for the hook).
    #[test]
    fn zonal_truth_world_flies_like_the_zonal_force_model() {
        let (c0, d0) = start();
        let mut zonal = config();
        zonal.truth_model = ForceModel::new(Gravity::egm2008(6).unwrap(), None);
        let mut world = zonal.clone();
        world.truth_world = Some(zonal_world(6));
        let mut a = FormationSim::new(zonal, c0, d0).unwrap();
        let mut b = FormationSim::new(world, c0, d0).unwrap();
        a.coast(6000.0).unwrap();
        b.coast(6000.0).unwrap();
        let dc = (a.chief - b.chief).fixed_rows::<3>(0).norm();
        let dd = (a.deputy - b.deputy).fixed_rows::<3>(0).norm();
        assert!(dc < 1e-5 && dd < 1e-5, "chief {dc} m, deputy {dd} m");
    }

    #[test]
    fn full_truth_moves_the_formation_off_the_zonal_one() {
        // EGM2008 20 x 20 against J2..J6 over 6000 s in LEO: the tesserals alone move
        // the chief by tens of metres (a few 1e-5 m/s^2 of extra acceleration).
        let (c0, d0) = start();
        let mut zonal = config();
        zonal.truth_model = ForceModel::new(Gravity::egm2008(6).unwrap(), None);
        let mut full = zonal.clone();
        let mut w = zonal_world(20);
        w.forces = Arc::new(
            TruthForces::build(TruthForceConfig::high_fidelity_cube(0.2).unwrap()).unwrap(),
        );
        full.truth_world = Some(w);
        let mut a = FormationSim::new(zonal, c0, d0).unwrap();
        let mut b = FormationSim::new(full, c0, d0).unwrap();
        a.coast(6000.0).unwrap();
        b.coast(6000.0).unwrap();
        let dc = (a.chief - b.chief).fixed_rows::<3>(0).norm();
        assert!(dc > 5.0 && dc < 5e3, "{dc} m");
    }

    /// The multirate truth (slow forces sampled every 10 s) flies the formation like the
    /// same truth with every force at every stage (a second method), chief and relative.
    #[test]
    fn multirate_truth_world_flies_the_formation_like_every_stage_evaluation() {
        let (c0, d0) = start();
        let hifi = TruthForces::build(TruthForceConfig::high_fidelity_cube(0.2).unwrap()).unwrap();
        let mut sims = Vec::new();
        for forces in [hifi.clone(), hifi.with_slow_forces_period(0.0).unwrap()] {
            let mut cfg = config();
            let mut w = zonal_world(20);
            w.forces = Arc::new(forces);
            cfg.truth_world = Some(w);
            let mut sim = FormationSim::new(cfg, c0, d0).unwrap();
            sim.coast(12_000.0).unwrap();
            sims.push(sim);
        }
        let (m, e) = (&sims[0], &sims[1]);
        let dc = (m.chief - e.chief).fixed_rows::<3>(0).norm();
        let rel = ((m.deputy - m.chief) - (e.deputy - e.chief))
            .fixed_rows::<3>(0)
            .norm();
        println!("two orbits: chief {dc:.3e} m, relative {rel:.3e} m");
        assert!(dc < 1e-3 && rel < 1e-4, "chief {dc} m, relative {rel} m");
    }
}
