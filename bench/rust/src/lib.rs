//! Shared pieces of the benchmarks.

pub mod yardstick;

use std::hint::black_box;
use std::time::Instant;

/// Best wall time [s] of `repeats` calls of `f` (after one warm-up call) and the last result.
pub fn best_of<T>(repeats: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut out = f();
    for _ in 0..repeats {
        let t0 = Instant::now();
        out = black_box(f());
        best = best.min(t0.elapsed().as_secs_f64());
    }
    (best, out)
}
