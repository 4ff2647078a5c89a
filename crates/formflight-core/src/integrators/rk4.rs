//! Classical fixed-step fourth-order Runge-Kutta.

use nalgebra::SVector;

/// A right-hand side x' = f(t, x) of dimension N.
///
/// Every closure `Fn(f64, &SVector) -> SVector` is one. A type can implement it with an
/// `#[inline(always)]` `eval` (as `ForceModel` does): on stable Rust a closure cannot be
/// marked so, and LLVM calls a large closure out of line at each of the four RK4 stages,
/// which spills every float register and cost a factor 1.8 in propagation speed.
pub trait Rhs<const N: usize> {
    fn eval(&self, t: f64, x: &SVector<f64, N>) -> SVector<f64, N>;
}

impl<const N: usize, F> Rhs<N> for F
where
    F: Fn(f64, &SVector<f64, N>) -> SVector<f64, N> + ?Sized,
{
    #[inline(always)]
    fn eval(&self, t: f64, x: &SVector<f64, N>) -> SVector<f64, N> {
        self(t, x)
    }
}

/// One RK4 step of size h from (t, x).
#[inline(always)]
pub fn rk4_step<const N: usize, F>(f: &F, t: f64, x: &SVector<f64, N>, h: f64) -> SVector<f64, N>
where
    F: Rhs<N> + ?Sized,
{
    let half = 0.5 * h;
    let k1 = f.eval(t, x);
    let k2 = f.eval(t + half, &(x + half * k1));
    let k3 = f.eval(t + half, &(x + half * k2));
    let k4 = f.eval(t + h, &(x + h * k3));
    x + (h / 6.0) * (k1 + 2.0 * (k2 + k3) + k4)
}

/// Advance from t0 to t1 with steps of at most `h_max`, splitting steps so that every
/// time in `events` that lies inside (t0, t1) is hit exactly (a discontinuity in f,
/// such as a thruster switching, then falls on a step boundary and RK4 keeps its order).
/// `f(t, x, t_mid)` also receives the midpoint of the current sub-interval, so a caller
/// with a discontinuous right-hand side picks its branch from the sub-interval, not from
/// the stage time (the last stage of a sub-interval sits exactly on the event).
/// `h_max` [s] must be > 0 (validate it with `require_positive`).
pub fn rk4_advance<const N: usize, F>(
    f: &F,
    t0: f64,
    x: &SVector<f64, N>,
    t1: f64,
    h_max: f64,
    events: &[f64],
) -> SVector<f64, N>
where
    F: Fn(f64, &SVector<f64, N>, f64) -> SVector<f64, N>,
{
    let mut t = t0;
    let mut xs = *x;
    let mut cuts: Vec<f64> = events
        .iter()
        .copied()
        .filter(|&e| e > t0 && e < t1)
        .collect();
    cuts.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    cuts.push(t1);
    for &end in &cuts {
        let span = end - t;
        if span <= 0.0 {
            continue;
        }
        // Callers validate h_max (`require_positive`); a non-positive or NaN value here
        // takes one step per interval rather than looping without end.
        let n = if h_max > 0.0 {
            (span / h_max).ceil().max(1.0) as usize
        } else {
            1
        };
        let h = span / n as f64;
        let mid = t + 0.5 * span;
        let g = |tt: f64, xx: &SVector<f64, N>| f(tt, xx, mid);
        for k in 0..n {
            let ts = t + k as f64 * h;
            xs = rk4_step(&g, ts, &xs, h);
        }
        t = end;
    }
    xs
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn harmonic_oscillator_fourth_order() {
        // x'' = -x; error after t = 10 must fall ~16x when h halves.
        let f = |_t: f64, x: &Vector2<f64>| Vector2::new(x[1], -x[0]);
        let err = |h: f64| {
            let n = (10.0 / h).round() as usize;
            let mut x = Vector2::new(1.0, 0.0);
            for k in 0..n {
                x = rk4_step(&f, k as f64 * h, &x, h);
            }
            (x[0] - 10f64.cos()).abs()
        };
        let ratio = err(0.02) / err(0.01);
        assert!((ratio - 16.0).abs() < 0.5, "ratio {ratio}");
    }

    #[test]
    fn closures_and_trait_objects_are_right_hand_sides() {
        let f = |_t: f64, x: &Vector2<f64>| Vector2::new(x[1], -x[0]);
        let d: &dyn Fn(f64, &Vector2<f64>) -> Vector2<f64> = &f;
        let x0 = Vector2::new(1.0, 0.0);
        assert_eq!(rk4_step(&f, 0.0, &x0, 0.1), rk4_step(d, 0.0, &x0, 0.1));
    }

    #[test]
    fn split_at_event_keeps_accuracy() {
        // x' = 1 for t < 0.35, 0 after: exact x(1) = 0.35 only if the step splits at 0.35.
        let f = |_t: f64, _x: &nalgebra::Vector1<f64>, mid: f64| {
            nalgebra::Vector1::new(if mid < 0.35 { 1.0 } else { 0.0 })
        };
        let x = rk4_advance(&f, 0.0, &nalgebra::Vector1::new(0.0), 1.0, 0.1, &[0.35]);
        assert!((x[0] - 0.35).abs() < 1e-14, "{}", x[0]);
    }
}
