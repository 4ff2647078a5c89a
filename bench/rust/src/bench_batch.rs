//! Batch propagation on one core: 1,000 spacecraft for one orbit, RK4 1 s, J2..J6,
//! one spacecraft at a time (`propagate_final`, the path `propagate_batch` took per
//! spacecraft before) against several spacecraft per vector register
//! (`propagation_lanes`, the path it takes now), in the same run.
//!
//! Run: cargo run --release -p formflight-bench --bin bench_batch
//! Prints the best of several repetitions, force evaluations per second, the speed-up
//! and the largest final-position difference between the two paths.

use formflight_bench::best_of;
use formflight_core::astro::kepler::KeplerElements;
use formflight_core::dynamics::{ForceModel, Gravity};
use formflight_core::propagation::{propagate_final, Integrator};
use formflight_core::propagation_lanes::{propagate_lanes_final, LaneModel, LANES};
use formflight_core::State6;

const REPEATS: usize = 4;
const N: usize = 1000;

fn main() {
    let g = Gravity::egm2008(6).expect("degree 6");
    let fm = ForceModel::new(g.clone(), None);
    let el = |k: usize| KeplerElements {
        a_m: g.radius_m + 650e3 + 10.0 * k as f64,
        e: 0.001,
        inc: 98f64.to_radians(),
        raan: 0.3 + 1e-3 * k as f64,
        argp: 0.5,
        nu: 0.1 + 6e-3 * k as f64,
    };
    let x0s: Vec<State6> = (0..N).map(|k| el(k).to_cartesian(g.mu)).collect();
    let duration = el(0).period_s(g.mu).round();
    let integ = Integrator::Rk4 { step_s: 1.0 };
    let evals = (4.0 * duration * N as f64) as usize;
    let lanes = LaneModel::new(&fm, integ).expect("lane path applies");

    let (t_one, one) = best_of(REPEATS, || -> Vec<State6> {
        x0s.iter()
            .map(|x| propagate_final(x, duration, integ, &fm).expect("ok"))
            .collect()
    });
    let (t_lanes, many) = best_of(REPEATS, || -> Vec<State6> {
        x0s.chunks(LANES)
            .flat_map(|c| propagate_lanes_final(&lanes, c, duration))
            .collect()
    });
    let max_diff = one
        .iter()
        .zip(&many)
        .map(|(a, b)| (a.fixed_rows::<3>(0) - b.fixed_rows::<3>(0)).norm())
        .fold(0.0, f64::max);
    let avx2 = cfg!(target_arch = "x86_64") && std::arch::is_x86_feature_detected!("avx2");
    println!(
        "{N} spacecraft, {duration} s (one orbit), RK4 1 s, J2..J6, one thread, best of {REPEATS}"
    );
    println!(
        "{:<44} {:>9} {:>16} {:>8}",
        "path", "time_s", "evaluations_per_s", "speed-up"
    );
    println!(
        "{:<44} {:>9.4} {:>16.3e} {:>8.2}",
        "one spacecraft at a time (propagate_final)",
        t_one,
        evals as f64 / t_one,
        1.0
    );
    println!(
        "{:<44} {:>9.4} {:>16.3e} {:>8.2}",
        format!("{LANES} lanes (propagation_lanes, AVX2: {avx2})"),
        t_lanes,
        evals as f64 / t_lanes,
        t_one / t_lanes
    );
    println!("largest final position difference: {max_diff:.3e} m");
}
