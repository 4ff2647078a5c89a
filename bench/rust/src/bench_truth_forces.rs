//! The full truth against the J2..J6 truth: 2 spacecraft x 200 orbits at RK4 1 s.
//!
//! Full truth: EGM2008 20 x 20 in the rotating Earth frame, Sun, Moon, Harris-Priester
//! drag and SRP with the conical shadow on the 20 cm cube's facets (the canx45 default
//! `[truth]`), in the simple uniformly rotating world. Yardstick in the same run: the
//! closed-form J2..J6 truth (`ForceModel`) the formation flew before.
//!
//! Run: cargo run --release -p formflight-bench --bin bench_truth_forces [orbits]
//! Prints wall time of each (the full truth both with every force at every RK4 stage and
//! multirate, `dynamics/slow_forces.rs`), the ratio full / J2..J6 (the issue asks <= 3), and the
//! time per spacecraft-step for the Orekit comparison in bench/bench_truth_orekit.py.

use formflight_core::astro::kepler::KeplerElements;
use formflight_core::dynamics::truth_propagation::TruthPropagation;
use formflight_core::dynamics::{
    ForceModel, ForceRhs, Gravity, SpacecraftBody, TruthForceConfig, TruthForces,
    UniformRotationEnvironment,
};
use formflight_core::integrators::rk4_step;
use formflight_core::{Mat3, State6};
use std::hint::black_box;
use std::time::Instant;

fn main() {
    let orbits: f64 = std::env::args()
        .nth(1)
        .map(|s| s.parse().expect("orbits: a number"))
        .unwrap_or(200.0);
    let g = Gravity::egm2008(6).unwrap();
    let starts: Vec<State6> = [0.1, 0.1003]
        .iter()
        .map(|nu| {
            KeplerElements {
                a_m: g.radius_m + 650e3,
                e: 0.001,
                inc: 98f64.to_radians(),
                raan: 0.3,
                argp: 0.5,
                nu: *nu,
            }
            .to_cartesian(g.mu)
        })
        .collect();
    let period = 2.0 * std::f64::consts::PI * ((g.radius_m + 650e3).powi(3) / g.mu).sqrt();
    let steps = (orbits * period).round() as usize;

    let zonal = ForceModel::new(g.clone(), None);
    let t = Instant::now();
    let mut end_zonal = Vec::new();
    for x0 in &starts {
        let rhs = ForceRhs::coast(&zonal);
        let mut x = *x0;
        for k in 0..steps {
            x = rk4_step(&rhs, k as f64, &x, 1.0);
        }
        end_zonal.push(black_box(x));
    }
    let t_zonal = t.elapsed().as_secs_f64();

    let multirate = TruthForces::build(TruthForceConfig::high_fidelity_cube(0.2).unwrap()).unwrap();
    let single = multirate.clone().with_slow_forces_period(0.0).unwrap();
    let world = UniformRotationEnvironment::validation_world(0.0);
    let body = SpacecraftBody {
        mass_kg: 6.5,
        body_from_gcrf: Mat3::identity(),
    };
    let run = |forces: &TruthForces| {
        let prop = TruthPropagation {
            forces,
            provider: &world,
            body,
        };
        let t = Instant::now();
        let ends: Vec<State6> = starts
            .iter()
            .map(|x0| black_box(prop.rk4(0.0, x0, 1.0, steps)))
            .collect();
        (t.elapsed().as_secs_f64(), ends)
    };
    let (t_single, end_single) = run(&single);
    let (t_full, end_full) = run(&multirate);

    let sc_steps = (2 * steps) as f64;
    println!("2 spacecraft x {orbits} orbits, RK4 1 s ({steps} steps each)");
    println!(
        "  J2..J6 truth (yardstick): {t_zonal:8.3} s  ({:.3} us per spacecraft-step)",
        1e6 * t_zonal / sc_steps
    );
    println!(
        "  full truth 20x20+Sun+Moon+HP drag+SRP(cube), every force at every stage: {t_single:8.3} s  ({:.3} us per spacecraft-step, ratio {:.2})",
        1e6 * t_single / sc_steps,
        t_single / t_zonal
    );
    println!(
        "  the same, multirate (slow forces sampled every {} s): {t_full:8.3} s  ({:.3} us per spacecraft-step)",
        multirate.slow_forces_period_s(),
        1e6 * t_full / sc_steps
    );
    println!(
        "  ratio multirate full / J2..J6: {:.2}  (asked: <= 3)",
        t_full / t_zonal
    );
    let gap: f64 = (end_full[0] - end_single[0]).fixed_rows::<3>(0).norm();
    println!("  final chief position multirate vs every-stage: {gap:.2e} m");
    let d: f64 = (end_full[0] - end_zonal[0]).fixed_rows::<3>(0).norm();
    println!("  final chief position full vs J2..J6: {d:.1} m (the forces differ; not an error)");
}
