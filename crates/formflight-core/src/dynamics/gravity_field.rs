//! Spherical-harmonic gravity field of degree and order n x m, evaluated in the body-fixed
//! (ITRF) frame with the fully normalized Cunningham V/W recursion.
//!
//! The potential U = GM/R sum_nm (Cbar_nm Vbar_nm + Sbar_nm Wbar_nm) is written with
//! Vbar_nm + i Wbar_nm = N_nm (R/r)^(n+1) P_nm(sin phi) e^(i m lambda), N_nm the full
//! normalization. Montenbruck & Gill, "Satellite Orbits" (2000), sec. 3.2.4, give the
//! unnormalized recursion (eqs. 3.29-3.31) and the acceleration (eq. 3.33); carrying the
//! normalization through both keeps every term of order one, so degree 70 and beyond
//! neither overflows nor loses digits, and the Cartesian form has no polar singularity.
//! The coefficients are EGM2008 (tide-free) truncated to 70 x 70, shipped in
//! `data/egm2008_70x70.txt` (provenance in its header and in `validation/gravity_field/`).

use std::sync::OnceLock;

use crate::error::{FfError, FfResult};
use crate::Vec3;

/// The shipped coefficient file: EGM2008 fully normalized, tide-free, n <= 70.
const EGM2008_FILE: &str = include_str!("../../data/egm2008_70x70.txt");
/// Highest degree (and order) of the shipped field.
pub const EGM2008_MAX_DEGREE: usize = 70;

/// A gravity field truncated to degree `degree` and order `order`.
#[derive(Debug, Clone, PartialEq)]
pub struct GravityField {
    /// Gravitational parameter [m^3/s^2].
    pub mu: f64,
    /// Reference radius of the coefficients [m].
    pub radius_m: f64,
    pub degree: usize,
    pub order: usize,
    /// Fully normalized Cbar_nm, Sbar_nm, packed by `idx(n, m)`, for n <= degree.
    cbar: Vec<f64>,
    sbar: Vec<f64>,
    /// Columns of order m = 0..=degree + 1 of the V, W buffers (n = m..=degree + 1),
    /// stored one after the other so the recursion and the sums run through memory in order.
    col_start: Vec<usize>,
    /// Recursion factors a, b of each V entry, in the column layout.
    rec_a: Vec<f64>,
    rec_b: Vec<f64>,
    /// The acceleration terms (n, m), m <= order, n = m..=degree, column by column.
    terms: Vec<Term>,
    term_start: Vec<usize>,
}

/// One (n, m) term of the acceleration sums: its coefficients and normalization factors.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Term {
    c: f64,
    s: f64,
    up: f64,
    down: f64,
    z: f64,
}

/// Normalization-carrying factors of the recursion and of the acceleration sums.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct RecursionFactors {
    /// Vbar_nm = a z rho Vbar_{n-1,m} - b rho R Vbar_{n-2,m} (n > m); diagonal factor in `a`.
    a: f64,
    b: f64,
    /// Acceleration factors of term (n, m): x/y with order m+1, with order m-1, and z.
    up: f64,
    down: f64,
    z: f64,
}

#[inline(always)]
fn idx(n: usize, m: usize) -> usize {
    n * (n + 1) / 2 + m
}

/// The shipped coefficients, parsed once: (GM, R, Cbar, Sbar) packed by `idx`.
struct Egm2008 {
    mu: f64,
    radius_m: f64,
    cbar: Vec<f64>,
    sbar: Vec<f64>,
}

fn egm2008() -> &'static FfResult<Egm2008> {
    static CELL: OnceLock<FfResult<Egm2008>> = OnceLock::new();
    CELL.get_or_init(|| parse_coefficients(EGM2008_FILE, EGM2008_MAX_DEGREE))
}

/// Parse a coefficient text: `# key value` header lines for `gm_m3_s2` and `radius_m`,
/// then rows `n m Cbar Sbar`; every (n, m) up to `max_degree` must appear.
fn parse_coefficients(text: &str, max_degree: usize) -> FfResult<Egm2008> {
    let bad = |what: String| {
        FfError::invalid(
            "gravity_field_file",
            what,
            "EGM2008 coefficient rows `n m Cbar Sbar`",
        )
    };
    let size = idx(max_degree, max_degree) + 1;
    let (mut cbar, mut sbar, mut seen) = (vec![0.0; size], vec![0.0; size], vec![false; size]);
    let (mut mu, mut radius_m) = (None, None);
    for (lineno, line) in text.lines().enumerate() {
        let t = line.trim();
        if let Some(h) = t.strip_prefix('#') {
            let mut it = h.split_whitespace();
            match (it.next(), it.next().map(str::parse::<f64>)) {
                (Some("gm_m3_s2"), Some(Ok(v))) => mu = Some(v),
                (Some("radius_m"), Some(Ok(v))) => radius_m = Some(v),
                _ => {}
            }
            continue;
        }
        if t.is_empty() {
            continue;
        }
        let f: Vec<&str> = t.split_whitespace().collect();
        let row = || bad(format!("line {}: {t:?}", lineno + 1));
        if f.len() != 4 {
            return Err(row());
        }
        let n: usize = f[0].parse().map_err(|_| row())?;
        let m: usize = f[1].parse().map_err(|_| row())?;
        let c: f64 = f[2].parse().map_err(|_| row())?;
        let s: f64 = f[3].parse().map_err(|_| row())?;
        if m > n || !c.is_finite() || !s.is_finite() {
            return Err(row());
        }
        if n <= max_degree {
            cbar[idx(n, m)] = c;
            sbar[idx(n, m)] = s;
            seen[idx(n, m)] = true;
        }
    }
    // Degree 0 is the central term (Cbar_00 = 1); degree 1 vanishes in a geocentric frame.
    for (n, m) in [(0, 0), (1, 0), (1, 1)] {
        seen[idx(n, m)] = true;
    }
    cbar[0] = 1.0;
    if let Some(k) = seen.iter().position(|s| !s) {
        let n = ((((8 * k + 1) as f64).sqrt() - 1.0) / 2.0).floor() as usize;
        return Err(bad(format!(
            "missing coefficient n = {n}, m = {}",
            k - idx(n, 0)
        )));
    }
    match (mu, radius_m) {
        (Some(mu), Some(radius_m)) => Ok(Egm2008 {
            mu,
            radius_m,
            cbar,
            sbar,
        }),
        _ => Err(bad("header without gm_m3_s2 and radius_m".into())),
    }
}

impl GravityField {
    /// EGM2008 truncated to `degree` x `order` (order <= degree <= 70).
    pub fn egm2008(degree: usize, order: usize) -> FfResult<Self> {
        if degree > EGM2008_MAX_DEGREE {
            return Err(FfError::invalid(
                "gravity_degree",
                degree,
                &format!("at most {EGM2008_MAX_DEGREE} (the shipped EGM2008 field is 70 x 70)"),
            ));
        }
        if order > degree {
            return Err(FfError::invalid(
                "gravity_order",
                order,
                &format!("at most the degree ({degree})"),
            ));
        }
        let f = egm2008().as_ref().map_err(Clone::clone)?;
        let size = idx(degree, degree) + 1;
        let mut cbar = f.cbar[..size].to_vec();
        let mut sbar = f.sbar[..size].to_vec();
        for n in 0..=degree {
            for m in (order + 1)..=n {
                cbar[idx(n, m)] = 0.0;
                sbar[idx(n, m)] = 0.0;
            }
        }
        Ok(GravityField::from_normalized(
            f.mu, f.radius_m, degree, order, cbar, sbar,
        ))
    }

    fn from_normalized(
        mu: f64,
        radius_m: f64,
        degree: usize,
        order: usize,
        cbar: Vec<f64>,
        sbar: Vec<f64>,
    ) -> Self {
        let nmax = degree + 1;
        let mut rec = vec![RecursionFactors::default(); idx(nmax, nmax) + 1];
        for n in 0..=nmax {
            for m in 0..=n {
                let (nf, mf) = (n as f64, m as f64);
                let mut k = RecursionFactors::default();
                if n == m && m > 0 {
                    // N_mm / N_{m-1,m-1} (2m-1): sqrt(3) for m = 1, sqrt((2m+1)/(2m)) after.
                    k.a = if m == 1 {
                        3f64.sqrt()
                    } else {
                        ((2.0 * mf + 1.0) / (2.0 * mf)).sqrt()
                    };
                } else if n > m {
                    k.a = ((2.0 * nf + 1.0) * (2.0 * nf - 1.0) / ((nf - mf) * (nf + mf))).sqrt();
                    k.b = if n >= m + 2 {
                        ((2.0 * nf + 1.0) * (nf + mf - 1.0) * (nf - mf - 1.0)
                            / ((2.0 * nf - 3.0) * (nf + mf) * (nf - mf)))
                            .sqrt()
                    } else {
                        0.0
                    };
                }
                // N_nm / N_{n+1,m+1} (x 1/2 for m > 0 in eq. 3.33), and the (n-m+2)!/(n-m)!
                // and (n-m+1) factors of the lower-order and z terms, with their ratios.
                let ratio = (2.0 * nf + 1.0) / (2.0 * nf + 3.0);
                let d_m0 = if m == 0 { 1.0 } else { 2.0 };
                k.up = (d_m0 / 2.0 * ratio * (nf + mf + 1.0) * (nf + mf + 2.0)).sqrt();
                if m > 0 {
                    k.up *= 0.5;
                    let d_m1 = if m == 1 { 1.0 } else { 2.0 };
                    k.down = 0.5 * (2.0 * ratio * (nf - mf + 1.0) * (nf - mf + 2.0) / d_m1).sqrt();
                }
                k.z = (ratio * (nf + mf + 1.0) * (nf - mf + 1.0)).sqrt();
                rec[idx(n, m)] = k;
            }
        }
        let mut col_start = Vec::with_capacity(nmax + 2);
        let (mut rec_a, mut rec_b) = (Vec::new(), Vec::new());
        for m in 0..=nmax {
            col_start.push(rec_a.len());
            for n in m..=nmax {
                rec_a.push(rec[idx(n, m)].a);
                rec_b.push(rec[idx(n, m)].b);
            }
        }
        col_start.push(rec_a.len());
        let (mut terms, mut term_start) = (Vec::new(), Vec::new());
        for m in 0..=order {
            term_start.push(terms.len());
            for n in m..=degree {
                let k = rec[idx(n, m)];
                terms.push(Term {
                    c: cbar[idx(n, m)],
                    s: sbar[idx(n, m)],
                    up: k.up,
                    down: k.down,
                    z: k.z,
                });
            }
        }
        term_start.push(terms.len());
        GravityField {
            mu,
            radius_m,
            degree,
            order,
            cbar,
            sbar,
            col_start,
            rec_a,
            rec_b,
            terms,
            term_start,
        }
    }

    /// Acceleration at body-fixed position `r_itrf` [m], in the body-fixed frame [m/s^2]
    /// (central term included).
    pub fn accel_body(&self, r_itrf: &Vec3) -> Vec3 {
        thread_local! {
            static SCRATCH: std::cell::RefCell<(Vec<f64>, Vec<f64>)> =
                const { std::cell::RefCell::new((Vec::new(), Vec::new())) };
        }
        SCRATCH.with(|cell| {
            let (v, w) = &mut *cell.borrow_mut();
            self.vw_into(r_itrf, (self.order + 1).min(self.degree + 1), v, w);
            let (mut ax, mut ay, mut az) = (0.0, 0.0, 0.0);
            for m in 0..=self.order.min(self.degree) {
                let terms = &self.terms[self.term_start[m]..self.term_start[m + 1]];
                // With k = n - m: V_{n+1,m+1} is entry k of column m+1, V_{n+1,m} entry
                // k+1 of column m, V_{n+1,m-1} entry k+2 of column m-1.
                let (vu, wu) = (&v[self.col_start[m + 1]..], &w[self.col_start[m + 1]..]);
                let (vs, ws) = (&v[self.col_start[m] + 1..], &w[self.col_start[m] + 1..]);
                if m == 0 {
                    for (k, t) in terms.iter().enumerate() {
                        ax -= t.up * t.c * vu[k];
                        ay -= t.up * t.c * wu[k];
                        az += t.z * (-t.c * vs[k] - t.s * ws[k]);
                    }
                } else {
                    let (vd, wd) = (
                        &v[self.col_start[m - 1] + 2..],
                        &w[self.col_start[m - 1] + 2..],
                    );
                    for (k, t) in terms.iter().enumerate() {
                        ax += t.up * (-t.c * vu[k] - t.s * wu[k])
                            + t.down * (t.c * vd[k] + t.s * wd[k]);
                        ay += t.up * (-t.c * wu[k] + t.s * vu[k])
                            + t.down * (-t.c * wd[k] + t.s * vd[k]);
                        az += t.z * (-t.c * vs[k] - t.s * ws[k]);
                    }
                }
            }
            let g = self.mu / (self.radius_m * self.radius_m);
            Vec3::new(g * ax, g * ay, g * az)
        })
    }

    /// Potential per unit mass U (positive, U = GM/r for a point mass) [J/kg].
    pub fn potential(&self, r_itrf: &Vec3) -> f64 {
        let (mut v, mut w) = (Vec::new(), Vec::new());
        self.vw_into(
            r_itrf,
            (self.order + 1).min(self.degree + 1),
            &mut v,
            &mut w,
        );
        let mut u = 0.0;
        for m in 0..=self.order.min(self.degree) {
            let terms = &self.terms[self.term_start[m]..self.term_start[m + 1]];
            let c0 = self.col_start[m];
            for (k, t) in terms.iter().enumerate() {
                u += t.c * v[c0 + k] + t.s * w[c0 + k];
            }
        }
        self.mu / self.radius_m * u
    }

    /// Vbar, Wbar for degrees up to degree + 1 and orders up to `mmax`, in the column
    /// layout (columns of higher order left as they were).
    fn vw_into(&self, r_itrf: &Vec3, mmax: usize, v: &mut Vec<f64>, w: &mut Vec<f64>) {
        // Every entry read later (orders <= mmax) is written below, so the buffers are only
        // grown, never cleared: zeroing them cost as much as the recursion.
        let size = self.rec_a.len();
        if v.len() < size {
            v.resize(size, 0.0);
            w.resize(size, 0.0);
        }
        let r2 = r_itrf.norm_squared();
        let rho = self.radius_m / r2;
        let (x0, y0, z0) = (r_itrf.x * rho, r_itrf.y * rho, r_itrf.z * rho);
        let rho_r = self.radius_m * rho;
        let (mut vd, mut wd) = (self.radius_m / r2.sqrt(), 0.0);
        for m in 0..=mmax {
            let c = self.col_start[m];
            if m > 0 {
                let k = self.rec_a[c];
                (vd, wd) = (k * (x0 * vd - y0 * wd), k * (x0 * wd + y0 * vd));
            }
            let len = self.col_start[m + 1] - c;
            let (vc, wc) = (&mut v[c..c + len], &mut w[c..c + len]);
            let (a, b) = (&self.rec_a[c..c + len], &self.rec_b[c..c + len]);
            vc[0] = vd;
            wc[0] = wd;
            if len > 1 {
                vc[1] = a[1] * z0 * vd;
                wc[1] = a[1] * z0 * wd;
            }
            for k in 2..len {
                vc[k] = a[k] * z0 * vc[k - 1] - b[k] * rho_r * vc[k - 2];
                wc[k] = a[k] * z0 * wc[k - 1] - b[k] * rho_r * wc[k - 2];
            }
        }
    }

    /// Fully normalized Cbar_nm, Sbar_nm of the truncated field (zero beyond it).
    pub fn coefficient(&self, n: usize, m: usize) -> (f64, f64) {
        if n > self.degree || m > n {
            return (0.0, 0.0);
        }
        (self.cbar[idx(n, m)], self.sbar[idx(n, m)])
    }
}

#[cfg(test)]
#[path = "gravity_field_tests.rs"]
mod tests;
