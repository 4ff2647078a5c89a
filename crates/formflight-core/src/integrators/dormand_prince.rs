//! Dormand-Prince 8(5,3) (DOP853) with adaptive step size, for reference runs.
//!
//! Error control follows Hairer, Norsett & Wanner: the 5th-order estimate, corrected by
//! the 3rd-order one, err = e5^2 / sqrt(e5^2 + 0.01 e3^2), each an RMS norm scaled by
//! atol + rtol * max(|x_n|, |x_n+1|). Steps land exactly on every requested output time.

use super::dop853_tableau::{A, B, C, E3, E5, STAGES};
use super::rk4::Rhs;
use crate::error::{FfError, FfResult};
use nalgebra::SVector;

#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Dop853Stats {
    pub accepted: usize,
    pub rejected: usize,
    pub evaluations: usize,
}

const SAFETY: f64 = 0.9;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;

/// Integrate from (t0, x0) and return the state at each time of `t_out` (ascending, all
/// >= t0). `h0` is the first trial step (0 picks one from the scales of the problem).
pub fn dop853_integrate<const N: usize, F>(
    f: &F,
    t0: f64,
    x0: &SVector<f64, N>,
    t_out: &[f64],
    rtol: f64,
    atol: f64,
    h0: f64,
) -> FfResult<(Vec<SVector<f64, N>>, Dop853Stats)>
where
    F: Rhs<N> + ?Sized,
{
    if !(rtol > 0.0 && rtol.is_finite()) {
        return Err(FfError::invalid(
            "rtol",
            rtol,
            "must be a finite number > 0",
        ));
    }
    if !(atol > 0.0 && atol.is_finite()) {
        return Err(FfError::invalid(
            "atol",
            atol,
            "must be a finite number > 0",
        ));
    }
    let mut stats = Dop853Stats::default();
    let mut out = crate::limits::try_vec("t_out", t_out.len(), t_out.len())?;
    let mut t = t0;
    let mut x = *x0;
    let mut k0 = f.eval(t, &x);
    stats.evaluations += 1;
    let mut h = if h0 > 0.0 {
        h0
    } else {
        initial_step(&x, &k0, rtol, atol)
    };
    let mut k: [SVector<f64, N>; 13] = [SVector::<f64, N>::zeros(); 13];
    for &t_target in t_out {
        if t_target < t {
            return Err(FfError::invalid(
                "t_out",
                t_target,
                "output times must be ascending and >= t0",
            ));
        }
        while t < t_target {
            let last = t + h >= t_target;
            let h_try = if last { t_target - t } else { h };
            // Stages.
            k[0] = k0;
            for s in 1..STAGES {
                let mut xs = x;
                for (j, kj) in k.iter().enumerate().take(s) {
                    let a = A[s][j];
                    if a != 0.0 {
                        xs += (h_try * a) * kj;
                    }
                }
                k[s] = f.eval(t + C[s] * h_try, &xs);
            }
            let mut x_new = x;
            for (s, ks) in k.iter().enumerate().take(STAGES) {
                if B[s] != 0.0 {
                    x_new += (h_try * B[s]) * ks;
                }
            }
            let k_new = f.eval(t + h_try, &x_new);
            k[12] = k_new;
            stats.evaluations += STAGES;
            // Error estimate.
            let mut e5 = 0.0;
            let mut e3 = 0.0;
            for i in 0..N {
                let sc = atol + rtol * x[i].abs().max(x_new[i].abs());
                let mut s5 = 0.0;
                let mut s3 = 0.0;
                for s in 0..13 {
                    s5 += E5[s] * k[s][i];
                    s3 += E3[s] * k[s][i];
                }
                e5 += (s5 / sc).powi(2);
                e3 += (s3 / sc).powi(2);
            }
            let denom = e5 + 0.01 * e3;
            let err = if denom > 0.0 {
                h_try.abs() * e5 / (denom * N as f64).sqrt()
            } else {
                0.0
            };
            if !err.is_finite() || !x_new.iter().all(|v| v.is_finite()) {
                return Err(FfError::NumericalBlowup {
                    t_s: t,
                    state: format!("{:?}", x.as_slice()),
                });
            }
            if err <= 1.0 {
                t = if last { t_target } else { t + h_try };
                x = x_new;
                k0 = k_new;
                stats.accepted += 1;
                // The step may shrink after an accepted step too (err close to 1), which
                // avoids a rejection on the next one.
                let factor = if err == 0.0 {
                    MAX_FACTOR
                } else {
                    (SAFETY * err.powf(-1.0 / 8.0)).clamp(MIN_FACTOR, MAX_FACTOR)
                };
                if !last {
                    h = h_try * factor;
                }
            } else {
                stats.rejected += 1;
                h = h_try * (SAFETY * err.powf(-1.0 / 8.0)).max(MIN_FACTOR);
                if h < 1e-12 * t.abs().max(1.0) {
                    return Err(FfError::NumericalBlowup {
                        t_s: t,
                        state: "step size underflow".into(),
                    });
                }
            }
        }
        out.push(x);
    }
    Ok((out, stats))
}

/// Starting step from the scales of x and x' (Hairer's simple heuristic).
fn initial_step<const N: usize>(
    x: &SVector<f64, N>,
    dx: &SVector<f64, N>,
    rtol: f64,
    atol: f64,
) -> f64 {
    let mut d0 = 0.0;
    let mut d1 = 0.0;
    for i in 0..N {
        let sc = atol + rtol * x[i].abs();
        d0 += (x[i] / sc).powi(2);
        d1 += (dx[i] / sc).powi(2);
    }
    let (d0, d1) = ((d0 / N as f64).sqrt(), (d1 / N as f64).sqrt());
    if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn oscillator_to_tolerance() {
        let f = |_t: f64, x: &Vector2<f64>| Vector2::new(x[1], -x[0]);
        let (xs, stats) = dop853_integrate(
            &f,
            0.0,
            &Vector2::new(1.0, 0.0),
            &[5.0, 50.0],
            1e-12,
            1e-12,
            0.0,
        )
        .unwrap();
        assert!((xs[0][0] - 5f64.cos()).abs() < 1e-10);
        assert!((xs[1][0] - 50f64.cos()).abs() < 1e-9);
        assert!(stats.accepted > 10);
    }

    #[test]
    fn order_eight_convergence_with_fixed_steps() {
        // With tolerances loose enough, each requested interval is one step: error ~ h^8
        // globally, so halving h should cut the error ~256x.
        let f = |_t: f64, x: &Vector2<f64>| Vector2::new(x[1], -x[0]);
        let run = |h: f64| {
            let n = (4.0 / h).round() as usize;
            let times: Vec<f64> = (1..=n).map(|k| k as f64 * h).collect();
            let (xs, _) =
                dop853_integrate(&f, 0.0, &Vector2::new(1.0, 0.0), &times, 1.0, 1.0, h).unwrap();
            (xs[n - 1][0] - 4f64.cos()).abs()
        };
        let ratio = run(0.4) / run(0.2);
        assert!(ratio > 150.0 && ratio < 400.0, "ratio {ratio}");
    }
}
