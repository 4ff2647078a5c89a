//! Several spacecraft per vector register: fixed-step RK4 of zonal gravity (degree <= 6,
//! no drag) over `LANES` spacecraft at once, structure of arrays.
//!
//! Each quantity is an array over the lanes and every operation is a loop over them with
//! no branch, which the compiler turns into vector instructions (4 lanes per AVX2
//! register, the kernel compiled for AVX2 when the processor has it, SSE2 otherwise).
//! Per lane, the arithmetic is the one-spacecraft path's, operation for operation (the
//! zonal sums are the same function, there is no fused multiply-add), so the final
//! states are bit-identical to [`crate::propagation::propagate_final`].

use crate::dynamics::gravity::{accel_from_sums, zonal_sums_2_to_6};
use crate::dynamics::ForceModel;
use crate::propagation::{rk4_step_count, Integrator};
use crate::State6;

/// Spacecraft per kernel call: two AVX2 registers per quantity, so that two independent
/// chains of the long division/square-root latency overlap.
pub const LANES: usize = 8;

type Lanes = [f64; LANES];
type LaneState = [Lanes; 6];

/// The gravity field as the lane kernel needs it; None where the lane path does not
/// apply (drag, zonal degree above 6, an adaptive integrator).
#[derive(Debug, Clone, Copy)]
pub struct LaneModel {
    mu: f64,
    radius_m: f64,
    j: [f64; 5],
    step_s: f64,
}

impl LaneModel {
    pub fn new(fm: &ForceModel, integ: Integrator) -> Option<Self> {
        let Integrator::Rk4 { step_s } = integ else {
            return None;
        };
        let z = &fm.gravity.zonal;
        if fm.drag.is_some() || z.len() > 5 {
            return None;
        }
        let mut j = [0.0; 5];
        j[..z.len()].copy_from_slice(z);
        Some(LaneModel {
            mu: fm.gravity.mu,
            radius_m: fm.gravity.radius_m,
            j,
            step_s,
        })
    }
}

#[inline(always)]
fn derivative(m: &LaneModel, x: &LaneState) -> LaneState {
    let mut out = [[0.0; LANES]; 6];
    for l in 0..LANES {
        let (px, py, pz) = (x[0][l], x[1][l], x[2][l]);
        // As Gravity::accel: |r|^2 summed x, y, z in that order.
        let r2 = px * px + py * py + pz * pz;
        let inv_r = 1.0 / r2.sqrt();
        let k = m.mu * inv_r * inv_r;
        let u = pz * inv_r;
        let q = m.radius_m * inv_r;
        let s = zonal_sums_2_to_6(&m.j, u, q);
        let a = accel_from_sums(k, inv_r, s.radial, s.polar, px, py, pz);
        out[0][l] = x[3][l];
        out[1][l] = x[4][l];
        out[2][l] = x[5][l];
        // ForceModel::derivative adds the (zero) thrust acceleration.
        out[3][l] = a[0] + 0.0;
        out[4][l] = a[1] + 0.0;
        out[5][l] = a[2] + 0.0;
    }
    out
}

#[inline(always)]
fn axpy(x: &LaneState, h: f64, k: &LaneState) -> LaneState {
    let mut y = [[0.0; LANES]; 6];
    for i in 0..6 {
        for l in 0..LANES {
            y[i][l] = x[i][l] + h * k[i][l];
        }
    }
    y
}

/// One RK4 step, as `integrators::rk4_step`.
#[inline(always)]
fn rk4_step(m: &LaneModel, x: &LaneState, h: f64) -> LaneState {
    let half = 0.5 * h;
    let k1 = derivative(m, x);
    let k2 = derivative(m, &axpy(x, half, &k1));
    let k3 = derivative(m, &axpy(x, half, &k2));
    let k4 = derivative(m, &axpy(x, h, &k3));
    let w = h / 6.0;
    let mut y = [[0.0; LANES]; 6];
    for i in 0..6 {
        for l in 0..LANES {
            y[i][l] = x[i][l] + w * (k1[i][l] + 2.0 * (k2[i][l] + k3[i][l]) + k4[i][l]);
        }
    }
    y
}

/// The step sequence of `propagate_final`: steps of `step_s`, a shorter last one.
#[inline(always)]
fn run(m: &LaneModel, x0: &LaneState, duration_s: f64) -> LaneState {
    let n = rk4_step_count(duration_s, m.step_s);
    let mut x = *x0;
    for k in 0..n {
        let t0 = k as f64 * m.step_s;
        let t1 = if k + 1 == n {
            duration_s
        } else {
            (k + 1) as f64 * m.step_s
        };
        x = rk4_step(m, &x, t1 - t0);
    }
    x
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn run_avx2(m: &LaneModel, x0: &LaneState, duration_s: f64) -> LaneState {
    run(m, x0, duration_s)
}

fn run_dispatch(m: &LaneModel, x0: &LaneState, duration_s: f64) -> LaneState {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the processor has AVX2 (checked just above).
            return unsafe { run_avx2(m, x0, duration_s) };
        }
    }
    run(m, x0, duration_s)
}

/// Final states of up to `LANES` validated spacecraft after `duration_s` [s]; unused
/// lanes fly a copy of the first spacecraft and are dropped.
pub fn propagate_lanes_final(m: &LaneModel, x0s: &[State6], duration_s: f64) -> Vec<State6> {
    assert!(!x0s.is_empty() && x0s.len() <= LANES, "1..=LANES states");
    let mut x = [[0.0; LANES]; 6];
    for l in 0..LANES {
        let s = &x0s[l.min(x0s.len() - 1)];
        for i in 0..6 {
            x[i][l] = s[i];
        }
    }
    let y = run_dispatch(m, &x, duration_s);
    (0..x0s.len())
        .map(|l| State6::from_fn(|i, _| y[i][l]))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::astro::kepler::KeplerElements;
    use crate::dynamics::{Drag, Gravity};
    use crate::propagation::propagate_final;

    fn states(g: &Gravity, n: usize) -> Vec<State6> {
        (0..n)
            .map(|k| {
                let f = k as f64;
                KeplerElements {
                    a_m: g.radius_m + 500e3 + 20e3 * f,
                    e: 0.001 + 0.004 * (f / n as f64),
                    inc: (30.0 + 7.0 * f).to_radians(),
                    raan: 0.1 * f,
                    argp: 0.3 + 0.05 * f,
                    nu: 0.7 * f,
                }
                .to_cartesian(g.mu)
            })
            .collect()
    }

    #[test]
    fn lanes_give_the_scalar_final_states_bit_for_bit() {
        // Degrees 1 (point mass), 2 and 6, a non-integer step (uneven last step), and a
        // partly filled register.
        for (degree, step, duration, n) in [
            (6, 1.0, 5864.0, LANES),
            (2, 0.7, 1000.3, 3),
            (1, 10.0, 3000.0, LANES - 1),
        ] {
            let g = Gravity::egm2008(degree).unwrap();
            let fm = ForceModel::new(g.clone(), None);
            let integ = Integrator::Rk4 { step_s: step };
            let m = LaneModel::new(&fm, integ).unwrap();
            let x0s = states(&g, n);
            let lanes = propagate_lanes_final(&m, &x0s, duration);
            for (x0, y) in x0s.iter().zip(&lanes) {
                let scalar = propagate_final(x0, duration, integ, &fm).unwrap();
                assert_eq!(scalar, *y, "degree {degree}, step {step}");
            }
        }
    }

    #[test]
    fn lane_path_only_where_it_is_exact() {
        let g6 = Gravity::egm2008(6).unwrap();
        let rk4 = Integrator::Rk4 { step_s: 1.0 };
        assert!(LaneModel::new(&ForceModel::new(g6.clone(), None), rk4).is_some());
        let mut j7 = g6.zonal.clone();
        j7.push(1e-7);
        let g7 = Gravity::new(g6.mu, g6.radius_m, j7).unwrap();
        assert!(LaneModel::new(&ForceModel::new(g7, None), rk4).is_none());
        let d = Drag::new(80.0, crate::dynamics::Atmosphere::Vallado, g6.radius_m).unwrap();
        assert!(LaneModel::new(&ForceModel::new(g6.clone(), Some(d)), rk4).is_none());
        let dop = Integrator::Dop853 {
            rtol: 1e-10,
            atol: 1e-6,
            output_step_s: 60.0,
        };
        assert!(LaneModel::new(&ForceModel::new(g6, None), dop).is_none());
    }
}
