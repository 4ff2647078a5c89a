//! The yardstick: a minimal hand-written RK4 loop of the point mass plus J2..J6, `[f64; 6]`
//! states, nothing else. The benchmarks time formflight against it in the same run.

/// The yardstick force model: point mass plus J2..J6, Legendre polynomials written out.
#[inline(always)]
pub fn yardstick_accel(mu: f64, re: f64, j: &[f64; 5], p: &[f64; 3]) -> [f64; 3] {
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
pub fn yardstick_deriv(mu: f64, re: f64, j: &[f64; 5], x: &[f64; 6]) -> [f64; 6] {
    let a = yardstick_accel(mu, re, j, &[x[0], x[1], x[2]]);
    [x[3], x[4], x[5], a[0], a[1], a[2]]
}

#[inline(always)]
pub fn axpy(x: &[f64; 6], h: f64, k: &[f64; 6]) -> [f64; 6] {
    let mut y = [0.0; 6];
    for i in 0..6 {
        y[i] = x[i] + h * k[i];
    }
    y
}

/// The yardstick loop: classical RK4 with the step `h`, `n` steps.
pub fn yardstick_rk4(mu: f64, re: f64, j: &[f64; 5], x0: &[f64; 6], h: f64, n: usize) -> [f64; 6] {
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
