//! The truth floor of a formation run: the yardstick RK4 loop (1 s, J2..J6) flying the
//! given spacecraft one after the other for `steps` steps; the mission benchmark times the
//! mission against it in the same run.
//!
//! Run: cargo run --release -p formflight-bench --bin bench_truth_floor -- STEPS REPEATS X0 [X1 ..]
//! where each Xk is six comma-separated numbers (ECI position [m] and velocity [m/s]).
//! Prints `yardstick_s <best wall time of REPEATS>` and the final states.

use formflight_bench::yardstick::yardstick_rk4;
use formflight_core::astro::constants::{egm2008_zonal, EGM2008_GM_M3_S2, EGM2008_RADIUS_M};
use std::hint::black_box;
use std::time::Instant;

fn parse_state(s: &str) -> Result<[f64; 6], String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| format!("state {s:?}: {e}"))?;
    v.try_into()
        .map_err(|v: Vec<f64>| format!("state {s:?}: {} numbers, expected 6", v.len()))
}

fn main() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 3 {
        return Err("usage: bench_truth_floor STEPS REPEATS X0 [X1 ..]".into());
    }
    let steps: usize = args[0]
        .parse()
        .map_err(|e| format!("STEPS = {:?}: {e}", args[0]))?;
    let repeats: usize = args[1]
        .parse()
        .map_err(|e| format!("REPEATS = {:?}: {e}", args[1]))?;
    let states: Vec<[f64; 6]> = args[2..]
        .iter()
        .map(|s| parse_state(s))
        .collect::<Result<_, _>>()?;
    let zonal = egm2008_zonal();
    let j: [f64; 5] = [zonal[0], zonal[1], zonal[2], zonal[3], zonal[4]];
    let (mu, re) = (EGM2008_GM_M3_S2, EGM2008_RADIUS_M);
    let mut best = f64::INFINITY;
    let mut finals = Vec::new();
    for _ in 0..repeats.max(1) {
        let t0 = Instant::now();
        finals = states
            .iter()
            .map(|x| yardstick_rk4(mu, re, black_box(&j), black_box(x), 1.0, steps))
            .collect();
        best = best.min(t0.elapsed().as_secs_f64());
    }
    println!("yardstick_s {best:.6}");
    for x in &finals {
        println!("final {x:?}");
    }
    Ok(())
}
