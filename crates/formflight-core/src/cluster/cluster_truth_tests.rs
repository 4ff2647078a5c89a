//! The cluster under a `[truth]` world against the other paths through the core that fly
//! the same world: station keeping's pair stepping (`sim/truth_stepping.rs`) and the
//! closed-form zonal force model.

use super::super::cluster_config::{ClusterConfig, FailureConfig, GuidanceMode};
use super::super::test_support::table1;
use crate::config::truth::TruthTable;
use crate::dynamics::UniformRotationEnvironment;
use crate::error::FfError;
use crate::sim::formation_sim::{tests::config, FormationSim};
use crate::Vec3;
use std::sync::Arc;

/// The scenario's `[truth]` defaults (formflight.scenario.truth.Truth): EGM2008 20 x 20,
/// Sun, Moon, Harris-Priester, SRP behind the conical shadow, the 20 cm cube, 6.5 kg,
/// slow forces every 10 s.
const DEFAULT_TRUTH: &str = r#"{"gravity_degree": 20, "gravity_order": 20, "sun": true,
    "moon": true, "drag": "harris_priester", "harris_priester_exponent": 6.0, "srp": true,
    "shadow": true, "area_model": "cube", "cube_edge_m": 0.2, "area_m2": 0.04,
    "drag_coefficient": 2.2, "reflectivity_coefficient": 1.3, "specular_reflectivity": 0.1,
    "diffuse_reflectivity": 0.2, "chief_mass_kg": 6.5, "slow_forces_period_s": 10.0}"#;

fn truth(edit: &[(&str, serde_json::Value)]) -> TruthTable {
    let mut v: serde_json::Value = serde_json::from_str(DEFAULT_TRUTH).unwrap();
    for (k, x) in edit {
        v[*k] = x.clone();
    }
    serde_json::from_value(v).unwrap()
}

/// Table 1 under `t`, chaser1 failed (coasting) from t = 0, for `duration_s`.
fn coasting_table1(t: TruthTable, duration_s: f64) -> ClusterConfig {
    let mut c = table1(GuidanceMode::Field);
    c.duration_s = duration_s;
    c.truth = Some(t);
    c.failure = Some(FailureConfig {
        satellite: "chaser1".into(),
        t_s: 0.0,
        dv_hill_x_m_s: 0.0,
        dv_hill_y_m_s: 0.0,
        dv_hill_z_m_s: 0.0,
        ballistic_coeff_kg_m2: None,
    });
    c
}

/// The lead and a failed chaser coast; station keeping's truth stepping, from the same
/// state in the same world (its chief: the same mass, the cube in its Hill frame), must
/// put each where the cluster does, for the multirate truth and for every force at every
/// stage.
#[test]
fn a_coasting_satellite_flies_the_station_keeping_truth_of_the_same_world() {
    for period_s in [10.0, 0.0] {
        coast_against_station_keeping(truth(&[("slow_forces_period_s", period_s.into())]));
    }
}

fn coast_against_station_keeping(t: TruthTable) {
    // Three orbits of the 300 km lead (5431 s each).
    let duration_s = 16_500.0;
    let sim = coasting_table1(t, duration_s).build(1).unwrap();
    let r = sim.run().unwrap();
    assert!(r.error.is_none(), "{:?}", r.error);
    let check_every_s = 1500.0;
    let rows_per_check = (check_every_s / sim.guidance_period_s).round() as usize;
    for i in [sim.lead, 1] {
        let mut fc = config();
        fc.truth_world = sim.truth_world.clone();
        let x0 = sim.initial_states_eci[i];
        let mut d0 = x0;
        d0[1] += 500.0;
        let mut sk = FormationSim::new(fc, x0, d0).unwrap();
        let mut worst: f64 = 0.0;
        for k in 1..=(duration_s / check_every_s) as usize {
            sk.coast(check_every_s).unwrap();
            let x = r.states[k * rows_per_check][i];
            worst = worst.max((sk.chief - x).fixed_rows::<3>(0).norm());
        }
        // The coast must also be one: the truth moved it off its two-body start.
        let moved = (r.states.last().unwrap()[i] - x0).fixed_rows::<3>(0).norm();
        println!("satellite {i}: worst {worst:.3e} m over {duration_s} s");
        assert!(
            worst <= 1e-6 && moved > 1e3,
            "{i}: {worst} m, moved {moved} m"
        );
    }
}

/// The truth world's field cut to J2..J6 (order 0, no Sun, Moon, drag or SRP) flies the
/// lead as the cluster's closed-form zonal truth of degree 6 does, in a sky whose pole is
/// the ECI z axis (the real sky's precession tilts it by 0.14 deg in 2010: 43 m in 6000 s).
#[test]
fn a_zonal_truth_world_flies_the_lead_like_the_zonal_force_model() {
    let duration_s = 6000.0;
    let zonal_world = truth(&[
        ("gravity_degree", 6.into()),
        ("gravity_order", 0.into()),
        ("sun", false.into()),
        ("moon", false.into()),
        ("drag", "none".into()),
        ("srp", false.into()),
    ]);
    let mut a = coasting_table1(zonal_world, duration_s).build(1).unwrap();
    if let Some(w) = a.truth_world.as_mut() {
        w.provider = Arc::new(UniformRotationEnvironment {
            angle0_rad: 0.3,
            rate_rad_s: 7.292115e-5,
            sun_pos_gcrf_m: Vec3::new(1.5e11, 0.0, 0.0),
            moon_pos_gcrf_m: Vec3::new(0.0, 3.8e8, 0.0),
        });
    }
    let mut zonal = coasting_table1(truth(&[]), duration_s);
    zonal.truth = None;
    zonal.dynamics.gravity_degree = 6;
    let b = zonal.build(1).unwrap();
    let (ra, rb) = (a.run().unwrap(), b.run().unwrap());
    let (xa, xb) = (ra.states.last().unwrap(), rb.states.last().unwrap());
    let d = (xa[0] - xb[0]).fixed_rows::<3>(0).norm();
    println!("zonal world vs zonal model after {duration_s} s: {d:.3e} m");
    assert!(d < 1e-5, "{d} m");
}

fn refused_key(c: &ClusterConfig) -> String {
    match c.validate() {
        Err(FfError::InvalidInput { field, .. }) => field,
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_truth_table_refuses_what_it_replaces_and_keeps_its_own_rules() {
    let mut c = coasting_table1(truth(&[]), 3000.0);
    assert!(c.validate().is_ok());
    c.dynamics.drag = true;
    assert_eq!(refused_key(&c), "dynamics.drag");
    c.dynamics.drag = false;
    c.dynamics.gravity_degree = 6;
    assert_eq!(refused_key(&c), "dynamics.gravity_degree");
    let c = coasting_table1(truth(&[("gravity_order", 21.into())]), 3000.0);
    assert_eq!(refused_key(&c), "truth.gravity_order");
    let c = coasting_table1(truth(&[("slow_forces_period_s", 90.0.into())]), 3000.0);
    match c.build(0) {
        Err(FfError::InvalidInput { field, .. }) => assert_eq!(field, "truth.slow_forces_period_s"),
        other => panic!("{other:?}"),
    }
}

/// A second integrator: the lead of a cannonball world (its attitude then irrelevant),
/// every force at every stage, against the core's adaptive DOP853 reference propagation
/// of the same world over three orbits.
#[test]
fn the_coasting_lead_follows_the_adaptive_reference_of_the_same_world() {
    let duration_s = 16_500.0;
    let t = truth(&[
        ("area_model", "cannonball".into()),
        ("slow_forces_period_s", 0.0.into()),
    ]);
    let sim = coasting_table1(t, duration_s).build(1).unwrap();
    let r = sim.run().unwrap();
    let w = sim.truth_world.as_ref().unwrap();
    let prop = crate::dynamics::truth_propagation::TruthPropagation {
        forces: &w.forces,
        provider: &*w.provider,
        body: crate::dynamics::SpacecraftBody {
            mass_kg: w.chief_mass_kg,
            body_from_gcrf: crate::Mat3::identity(),
        },
    };
    let x0 = sim.initial_states_eci[sim.lead];
    let end = prop.dop853(0.0, &x0, &[duration_s], 1e-14, 1e-10).unwrap()[0];
    let d = (end - r.states.last().unwrap()[sim.lead])
        .fixed_rows::<3>(0)
        .norm();
    println!("RK4 1 s cluster lead vs DOP853 after {duration_s} s: {d:.3e} m");
    // Ten times the 0.5 mm measured: RK4 at 1 s and the shadow's kinks stepped through.
    assert!(d < 5e-3, "{d} m");
}
