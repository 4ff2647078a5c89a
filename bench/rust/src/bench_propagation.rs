//! RK4 at 1 s with J2..J6 gravity, one spacecraft, 10 orbits: formflight-core against a
//! minimal hand-written loop of the same force model (the yardstick), in the same binary.
//!
//! Run: cargo run --release -p formflight-bench --bin bench_propagation
//! Prints the best of several repetitions for each path, force evaluations per second,
//! the ratio core / yardstick, and the distance between the two final states.

use formflight_core::astro::constants::{egm2008_zonal, EGM2008_GM_M3_S2, EGM2008_RADIUS_M};
use formflight_core::astro::kepler::KeplerElements;
use formflight_core::dynamics::{ForceModel, Gravity};
use formflight_core::propagation::{propagate, propagate_final, Integrator};
use formflight_core::State6;
use std::hint::black_box;
use std::time::Instant;

const REPEATS: usize = 7;

/// The yardstick force model: point mass plus J2..J6, Legendre polynomials written out.
#[inline(always)]
fn yardstick_accel(mu: f64, re: f64, j: &[f64; 5], p: &[f64; 3]) -> [f64; 3] {
    let r2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
    let r = r2.sqrt();
    let ir = 1.0 / r;
    let u = p[2] * ir;
    let u2 = u * u;
    let q = re * ir;
    let q2 = q * q;
    let q3 = q2 * q;
    let q4 = q2 * q2;
    let q5 = q4 * q;
    let q6 = q3 * q3;
    // P_n(u) and P_n'(u), n = 2..6.
    let p2 = 1.5 * u2 - 0.5;
    let p3 = u * (2.5 * u2 - 1.5);
    let p4 = (35.0 * u2 * u2 - 30.0 * u2 + 3.0) / 8.0;
    let p5 = u * (63.0 * u2 * u2 - 70.0 * u2 + 15.0) / 8.0;
    let p6 = (((231.0 * u2 - 315.0) * u2 + 105.0) * u2 - 5.0) / 16.0;
    let d2 = 3.0 * u;
    let d3 = 7.5 * u2 - 1.5;
    let d4 = u * (17.5 * u2 - 7.5);
    let d5 = (315.0 * u2 * u2 - 210.0 * u2 + 15.0) / 8.0;
    let d6 = u * ((1386.0 * u2 - 1260.0) * u2 + 210.0) / 16.0;
    let (t2, t3, t4, t5, t6) = (j[0] * q2, j[1] * q3, j[2] * q4, j[3] * q5, j[4] * q6);
    let radial = t2 * (3.0 * p2 + u * d2)
        + t3 * (4.0 * p3 + u * d3)
        + t4 * (5.0 * p4 + u * d4)
        + t5 * (6.0 * p5 + u * d5)
        + t6 * (7.0 * p6 + u * d6);
    let polar = t2 * d2 + t3 * d3 + t4 * d4 + t5 * d5 + t6 * d6;
    let k = mu * ir * ir;
    let c = (-1.0 + radial) * k * ir;
    [c * p[0], c * p[1], c * p[2] - k * polar]
}

#[inline(always)]
fn yardstick_deriv(mu: f64, re: f64, j: &[f64; 5], x: &[f64; 6]) -> [f64; 6] {
    let a = yardstick_accel(mu, re, j, &[x[0], x[1], x[2]]);
    [x[3], x[4], x[5], a[0], a[1], a[2]]
}

#[inline(always)]
fn axpy(x: &[f64; 6], h: f64, k: &[f64; 6]) -> [f64; 6] {
    let mut y = [0.0; 6];
    for i in 0..6 {
        y[i] = x[i] + h * k[i];
    }
    y
}

/// The yardstick loop: classical RK4 with the step `h`, `n` steps.
fn yardstick_rk4(mu: f64, re: f64, j: &[f64; 5], x0: &[f64; 6], h: f64, n: usize) -> [f64; 6] {
    let mut x = *x0;
    for _ in 0..n {
        let k1 = yardstick_deriv(mu, re, j, &x);
        let k2 = yardstick_deriv(mu, re, j, &axpy(&x, 0.5 * h, &k1));
        let k3 = yardstick_deriv(mu, re, j, &axpy(&x, 0.5 * h, &k2));
        let k4 = yardstick_deriv(mu, re, j, &axpy(&x, h, &k3));
        for i in 0..6 {
            x[i] += h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
        }
    }
    x
}

fn best_of<T>(mut f: impl FnMut() -> T) -> (f64, T) {
    let mut best = f64::INFINITY;
    let mut out = f();
    for _ in 0..REPEATS {
        let t0 = Instant::now();
        out = black_box(f());
        best = best.min(t0.elapsed().as_secs_f64());
    }
    (best, out)
}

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

    let (t_yard, x_yard) =
        best_of(|| yardstick_rk4(mu, re, black_box(&j), black_box(&x0a), 1.0, n));
    let (t_final, x_final) =
        best_of(|| propagate_final(black_box(&x0), duration, integ, &fm).expect("ok"));
    let (t_hist, traj) = best_of(|| propagate(black_box(&x0), duration, integ, &fm).expect("ok"));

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
