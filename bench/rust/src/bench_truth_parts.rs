//! Cost of each part of the full truth per evaluation (the high-fidelity cube truth in the
//! uniformly rotating world), beside the closed-form J2..J6 acceleration (the yardstick),
//! in the same run: where the multirate truth's split (`dynamics/slow_forces.rs`) comes from.
//!
//! Run: cargo run --release -p formflight-bench --bin bench_truth_parts
use formflight_core::dynamics::{
    Gravity, SpacecraftBody, TruthForceConfig, TruthForces, UniformRotationEnvironment,
};
use formflight_core::environment::EnvironmentProvider;
use formflight_core::{Mat3, State6, Vec3};
use std::hint::black_box;
use std::time::Instant;

fn per_call(n: usize, mut f: impl FnMut(usize) -> f64) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..5 {
        let t0 = Instant::now();
        let mut s = 0.0;
        for k in 0..n {
            s += f(k);
        }
        black_box(s);
        best = best.min(t0.elapsed().as_secs_f64());
    }
    1e9 * best / n as f64
}

fn main() {
    let n = 200_000;
    let forces = TruthForces::build(TruthForceConfig::high_fidelity_cube(0.2).unwrap()).unwrap();
    let world = UniformRotationEnvironment::validation_world(0.0);
    let body = SpacecraftBody {
        mass_kg: 6.5,
        body_from_gcrf: Mat3::identity(),
    };
    let grav = Gravity::egm2008(6).unwrap();
    let r = |k: usize| Vec3::new(6.9e6 + k as f64, 1.0e5, 2.0e5 + 0.5 * k as f64);
    let v = Vec3::new(0.0, 7.5e3, 1.0e3);
    let env = world.at(0.0);
    let x0 = State6::new(6.9e6, 1.0e5, 2.0e5, 0.0, 7.5e3, 1.0e3);
    let sample = forces.slow_sample(&env, &x0);
    let surface = forces.step_surface(&body, &sample);
    let yardstick = per_call(n, |k| black_box(&grav).accel(&r(k)).x);
    let rows = [
        ("J2..J6 closed form (yardstick)", yardstick),
        (
            "environment at()",
            per_call(n, |k| black_box(&world).at(k as f64).itrf_from_gcrf[(0, 1)]),
        ),
        (
            "field 20x20 (rotated)",
            per_call(n, |k| black_box(&forces).gravity_accel(&env, &r(k)).x),
        ),
        (
            "third bodies",
            per_call(n, |k| black_box(&forces).third_body_accel(&env, &r(k)).x),
        ),
        (
            "drag (HP, cube)",
            per_call(n, |k| {
                black_box(&forces).drag_accel(&env, &r(k), &v, &body).x
            }),
        ),
        (
            "srp (shadow, cube)",
            per_call(n, |k| black_box(&forces).srp_accel(&env, &r(k), &body).x),
        ),
        (
            "all (accel)",
            per_call(n, |k| black_box(&forces).accel(&env, &r(k), &v, &body).x),
        ),
        (
            "multirate: slow sample",
            per_call(n, |k| {
                let x = State6::new(6.9e6 + k as f64, 1.0e5, 2.0e5, 0.0, 7.5e3, 1.0e3);
                black_box(&forces).slow_sample(&env, &x).density_kg_m3
            }),
        ),
        (
            "multirate: fast part (one stage)",
            per_call(n, |k| {
                black_box(&forces)
                    .accel_from_sample(&env, &r(k), &v, &body, &sample, &surface)
                    .x
            }),
        ),
    ];
    for (name, ns) in rows {
        println!("{name:<34} {ns:8.1} ns  {:6.2}x", ns / yardstick);
    }
}
