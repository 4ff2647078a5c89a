//! Cost of the real-world environment per call, beside the J2..J6 gravity evaluation that
//! every RK4 stage already pays (the yardstick), measured in the same run.
//!
//! Run: cargo run --release -p formflight-bench --bin bench_environment
//! Prints: the one-off grid build for 200 LEO orbits, ns per `at()` (cached grid), ns per
//! `direct()` (every series term afresh), ns per J2..J6 acceleration, and the ratios.

use formflight_core::dynamics::Gravity;
use formflight_core::environment::EnvironmentProvider;
use formflight_core::real_world::{EopTable, RealWorldEnvironment, SimEpoch};
use formflight_core::Vec3;
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

const REPEATS: usize = 5;

fn best_of<T>(mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut out = None;
    for _ in 0..REPEATS {
        let t0 = Instant::now();
        let v = f();
        best = best.min(t0.elapsed().as_secs_f64());
        out = Some(v);
    }
    (best, out.expect("ran"))
}

fn main() {
    let finals = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../validation/erfa/finals2000A_2016-06_2017-06.txt");
    let eop = EopTable::from_finals_file(&finals).expect("finals excerpt");
    let epoch = SimEpoch::parse("2017-01-01T00:00:00", "UTC").expect("epoch");
    let orbit_s = 5_880.0;
    let duration = 200.0 * orbit_s;
    let (t_build, env) =
        best_of(|| RealWorldEnvironment::new(epoch, eop.clone(), duration).expect("env"));

    // RK4 stage times of a 1 s step through the run (t, t + 0.5, t + 1).
    let n = 200_000usize;
    let times: Vec<f64> = (0..n).map(|k| (k as f64 * 0.5) % duration).collect();
    let (t_at, s_at) = best_of(|| {
        let mut s = 0.0;
        for &t in &times {
            s += black_box(&env).at(black_box(t)).itrf_from_gcrf[(0, 1)];
        }
        s
    });
    let n_direct = 2_000usize;
    let (t_direct, s_direct) = best_of(|| {
        let mut s = 0.0;
        for &t in times.iter().take(n_direct) {
            s += black_box(&env).direct(black_box(t)).itrf_from_gcrf[(0, 1)];
        }
        s
    });
    let grav = Gravity::egm2008(6).expect("J2..J6");
    let (t_grav, s_grav) = best_of(|| {
        let mut s = 0.0;
        for k in 0..n {
            let r = Vec3::new(6.9e6 + k as f64, 1.0e5, 2.0e5);
            s += black_box(&grav).accel(black_box(&r)).x;
        }
        s
    });
    let ns = |t: f64, m: usize| 1e9 * t / m as f64;
    println!("real-world environment, 200 orbits ({:.0} h) from 2017-01-01 UTC, finals EOP; best of {REPEATS}", duration / 3600.0);
    println!("grid build (one-off): {:.1} ms", 1e3 * t_build);
    println!("{:<44} {:>10} {:>8}", "per call", "ns", "ratio");
    println!(
        "{:<44} {:>10.1} {:>8.2}",
        "yardstick: J2..J6 gravity acceleration",
        ns(t_grav, n),
        1.0
    );
    println!(
        "{:<44} {:>10.1} {:>8.2}",
        "environment at() (cached grid)",
        ns(t_at, n),
        ns(t_at, n) / ns(t_grav, n)
    );
    println!(
        "{:<44} {:>10.1} {:>8.2}",
        "environment direct() (all series afresh)",
        ns(t_direct, n_direct),
        ns(t_direct, n_direct) / ns(t_grav, n)
    );
    println!("(checksums {s_at:.3e} {s_direct:.3e} {s_grav:.3e})");
}
