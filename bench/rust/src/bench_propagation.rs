//! RK4 at 1 s with J2..J6 gravity, one spacecraft, 10 orbits: formflight-core against a
//! minimal hand-written loop of the same force model (the yardstick), in the same binary.
//!
//! Run: cargo run --release -p formflight-bench --bin bench_propagation
//! Prints the best of several repetitions for each path, force evaluations per second,
//! the ratio core / yardstick, and the distance between the two final states.

use formflight_bench::{best_of, yardstick::yardstick_rk4};
use formflight_core::astro::constants::{egm2008_zonal, EGM2008_GM_M3_S2, EGM2008_RADIUS_M};
use formflight_core::astro::kepler::KeplerElements;
use formflight_core::dynamics::{ForceModel, Gravity};
use formflight_core::propagation::{propagate, propagate_final, Integrator};
use formflight_core::State6;
use std::hint::black_box;

const REPEATS: usize = 7;

fn main() {
    let mu = EGM2008_GM_M3_S2;
    let re = EGM2008_RADIUS_M;
    let zonal = egm2008_zonal();
    let j: [f64; 5] = [zonal[0], zonal[1], zonal[2], zonal[3], zonal[4]];
    let el = KeplerElements {
        a_m: re + 650e3,
        e: 0.001,
        inc: 98f64.to_radians(),
        raan: 0.3,
        argp: 0.5,
        nu: 0.1,
    };
    let x0: State6 = el.to_cartesian(mu);
    let period = el.period_s(mu);
    // A whole number of 1 s steps close to 10 orbits, so both paths take the same steps.
    let n = (10.0 * period).round() as usize;
    let duration = n as f64;
    let evals = 4 * n;

    let fm = ForceModel::new(Gravity::egm2008(6).expect("degree 6"), None);
    let integ = Integrator::Rk4 { step_s: 1.0 };
    let x0a: [f64; 6] = x0.as_slice().try_into().expect("6");

    let (t_yard, x_yard) = best_of(REPEATS, || {
        yardstick_rk4(mu, re, black_box(&j), black_box(&x0a), 1.0, n)
    });
    let (t_final, x_final) = best_of(REPEATS, || {
        propagate_final(black_box(&x0), duration, integ, &fm).expect("ok")
    });
    let (t_hist, traj) = best_of(REPEATS, || {
        propagate(black_box(&x0), duration, integ, &fm).expect("ok")
    });

    let diff = |x: &State6| {
        ((x[0] - x_yard[0]).powi(2) + (x[1] - x_yard[1]).powi(2) + (x[2] - x_yard[2]).powi(2))
            .sqrt()
    };
    let x_hist = traj.states.last().copied().expect("states");
    println!("RK4 1 s, EGM2008 J2..J6, 650 km x 98 deg, {n} steps (10 orbits), {evals} force evaluations");
    println!("best of {REPEATS} repetitions");
    println!(
        "{:<38} {:>10} {:>16} {:>8}",
        "path", "time_ms", "evaluations_per_s", "ratio"
    );
    for (name, t) in [
        ("yardstick (hand-written loop)", t_yard),
        ("formflight-core propagate_final", t_final),
        ("formflight-core propagate (history)", t_hist),
    ] {
        println!(
            "{:<38} {:>10.3} {:>16.3e} {:>8.3}",
            name,
            1e3 * t,
            evals as f64 / t,
            t / t_yard
        );
    }
    println!(
        "final position difference core vs yardstick: {:.3e} m (final), {:.3e} m (history)",
        diff(&x_final),
        diff(&x_hist)
    );
}
