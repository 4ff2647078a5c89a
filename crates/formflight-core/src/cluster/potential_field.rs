//! The cluster potential field (Kimmich 2009, eqs. 1-3) with spacing-derived constants.
//!
//! Each sensed satellite j contributes, at distance r from it,
//!   q(r) = -a / r^6 + k exp(-r / L)
//! a valley (eq. 2) ringed by a ridge (eq. 3). The chaser sums the contributions of the
//! satellites it senses and climbs the sum.
//!
//! Constants. The field is written in the dimensionless distance rho = r / s, where s is
//! the working spacing (s = d, the designed spacing, once the cluster has formed):
//!   q(rho) = -c rho^-6 + exp(-rho / lambda),      k = 1,
//! with lambda = L / d the ridge length in spacings. The peak of one satellite's field is
//! placed at rho = 1 (r = s) by q'(1) = 0:
//!   6 c = (1 / lambda) exp(-1 / lambda)        (a = k d^7 exp(-d/L) / (6 L) in metres),
//! and it is a maximum when q''(1) = exp(-1/lambda) (1/lambda)(1/lambda - 7) < 0, that is
//! lambda > 1/7. The ridge length is L = d / 4 (lambda = 1/4), the balance of two needs:
//! - second neighbours in a packed cluster (1.6 d and more away, as the icosahedron's
//!   second shell at 1.618 d) pull with at most exp(-0.6 / lambda) = 9 % of the nearest
//!   neighbour's ridge, which keeps the nearest-neighbour distance of packed clusters
//!   near d (the pull of all the others still compresses it by a few per cent);
//! - the ridge attracts out to the second root rho_2 of q', 7 ln(rho) = (rho - 1) / lambda,
//!   which is 2.81 spacings for lambda = 1/4 and must exceed 2, so that two satellites
//!   one spacing from a third on opposite sides still draw together (Table 1 starts the
//!   chasers on opposite sides of the lead); lambda = 0.2 would give rho_2 = 1.9.
//!
//! The keep-out radius r_ko must satisfy d > 2 r_ko (the peak lies at least twice the
//! keep-out radius from each satellite, the paper's condition on its peak); the field is
//! negative (the avoided area) out to 0.84 d, well beyond r_ko, and the guidance caps its
//! steps with the clearance to the keep-out spheres.
//!
//! Farther out the r^-6 valley wins and the field repels, which is why the paper's
//! constants (L = 2 km, peak at a fraction of a km) give no usable gradient from its
//! starting distances of 200-500 km. The guidance therefore scales the field with a
//! working spacing s tied to the distance of the lead (or of the farthest sensed
//! satellite; see `cluster_guidance`), so the far field always lies inside the reach.

use crate::error::{require_positive, FfError, FfResult};
use crate::{Mat3, Vec3};

/// Field constants in the dimensionless form (distances in working spacings).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FieldConstants {
    /// Designed spacing d: the peak distance of one satellite's field [m].
    pub spacing_m: f64,
    /// Keep-out radius r_ko [m].
    pub keep_out_m: f64,
    /// Ridge decay length L at the designed spacing [m].
    pub ridge_length_m: f64,
    /// lambda = L / d [-].
    pub lambda: f64,
    /// Valley constant c = a / (k d^6) [-].
    pub c: f64,
}

impl FieldConstants {
    /// Constants from the designed spacing and the keep-out radius: L = d / 4, a from
    /// the peak at d; r_ko must be below d / 2.
    pub fn from_spacing(spacing_m: f64, keep_out_m: f64) -> FfResult<Self> {
        require_positive("spacing_m", spacing_m)?;
        require_positive("keep_out_m", keep_out_m)?;
        if keep_out_m >= 0.5 * spacing_m {
            return Err(FfError::invalid(
                "keep_out_m",
                keep_out_m,
                &format!("must be less than half the spacing ({} m) so the peak lies well outside the keep-out sphere", 0.5 * spacing_m),
            ));
        }
        Self::with_ridge_length(spacing_m, keep_out_m, 0.25 * spacing_m)
    }

    /// Constants with an explicit ridge length L (must exceed d / 7 for a peak at d).
    pub fn with_ridge_length(
        spacing_m: f64,
        keep_out_m: f64,
        ridge_length_m: f64,
    ) -> FfResult<Self> {
        require_positive("spacing_m", spacing_m)?;
        require_positive("keep_out_m", keep_out_m)?;
        require_positive("ridge_length_m", ridge_length_m)?;
        if keep_out_m >= spacing_m {
            return Err(FfError::invalid(
                "keep_out_m",
                keep_out_m,
                &format!("must be less than spacing_m = {spacing_m}"),
            ));
        }
        let lambda = ridge_length_m / spacing_m;
        if lambda <= 1.0 / 7.0 * 1.0001 {
            return Err(FfError::invalid(
                "ridge_length_m",
                ridge_length_m,
                &format!(
                    "must exceed spacing_m / 7 = {} m, else the field has no peak at the spacing",
                    spacing_m / 7.0
                ),
            ));
        }
        let c = (-1.0 / lambda).exp() / (6.0 * lambda);
        Ok(FieldConstants {
            spacing_m,
            keep_out_m,
            ridge_length_m,
            lambda,
            c,
        })
    }

    /// Valley constant a [m^6] and ridge height k (= 1) at the designed spacing, eqs. 2-3.
    pub fn physical_a_k(&self) -> (f64, f64) {
        (self.c * self.spacing_m.powi(6), 1.0)
    }

    /// q(rho) of one satellite [-].
    #[inline]
    pub fn q(&self, rho: f64) -> f64 {
        -self.c / rho.powi(6) + (-rho / self.lambda).exp()
    }

    /// dq/drho [-].
    #[inline]
    pub fn dq(&self, rho: f64) -> f64 {
        6.0 * self.c / rho.powi(7) - (-rho / self.lambda).exp() / self.lambda
    }

    /// d2q/drho2 [-].
    #[inline]
    pub fn d2q(&self, rho: f64) -> f64 {
        -42.0 * self.c / rho.powi(8) + (-rho / self.lambda).exp() / (self.lambda * self.lambda)
    }

    /// The far root rho_2 > 1 of q'(rho) = 0: the ridge attracts for 1 < rho < rho_2 and
    /// the valley repels beyond it. Solved by bisection of 7 ln rho - (rho - 1)/lambda.
    pub fn reach(&self) -> f64 {
        // q'(rho) > 0 (valley wins, repulsive) iff
        // g(rho) = ln(6c) - 7 ln rho + rho/lambda + ln lambda > 0; g(1) = 0 and g < 0 just
        // beyond 1, so bracket the next sign change.
        let g =
            |rho: f64| (6.0 * self.c).ln() - 7.0 * rho.ln() + rho / self.lambda + self.lambda.ln();
        let (mut lo, mut hi) = (1.0 + 1e-6, 2.0);
        while g(hi) < 0.0 && hi < 1e6 {
            lo = hi;
            hi *= 2.0;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if g(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }
}

/// The net field of a set of sources (positions in working spacings, relative to the
/// chaser), evaluated at u (also in working spacings).
#[derive(Debug, Clone)]
pub struct NetField<'a> {
    pub constants: &'a FieldConstants,
    pub sources: &'a [Vec3],
    /// Per-source scale sigma_j (its field is q(|u - u_j| / sigma_j)); None = all 1.
    pub scales: Option<&'a [f64]>,
    /// Per-source weight w_j multiplying its field; None = all 1.
    pub weights: Option<&'a [f64]>,
    /// Only x and y vary when true (co-planar cluster, coordinates in the orbit plane).
    pub planar: bool,
}

/// Distances below this many working spacings are clamped (a sensed satellite on top of
/// the evaluation point would otherwise give an infinite field).
const RHO_MIN: f64 = 1e-3;

impl<'a> NetField<'a> {
    #[inline]
    fn sigma(&self, j: usize) -> f64 {
        self.scales.map_or(1.0, |s| s[j])
    }

    #[inline]
    fn weight(&self, j: usize) -> f64 {
        self.weights.map_or(1.0, |w| w[j])
    }

    pub fn value(&self, u: &Vec3) -> f64 {
        self.sources
            .iter()
            .enumerate()
            .map(|(j, p)| {
                let sg = self.sigma(j);
                self.weight(j) * self.constants.q(((u - p).norm() / sg).max(RHO_MIN))
            })
            .sum()
    }

    pub fn gradient(&self, u: &Vec3) -> Vec3 {
        let mut g = Vec3::zeros();
        for (j, p) in self.sources.iter().enumerate() {
            let sg = self.sigma(j);
            let d = u - p;
            let r = d.norm().max(RHO_MIN * sg);
            g += self.weight(j) * self.constants.dq(r / sg) / (sg * r) * d;
        }
        if self.planar {
            g.z = 0.0;
        }
        g
    }

    /// Hessian: q''/sigma^2 r_hat r_hat^T + (q'/(sigma r))(I - r_hat r_hat^T) per source.
    pub fn hessian(&self, u: &Vec3) -> Mat3 {
        let mut h = Mat3::zeros();
        for (j, p) in self.sources.iter().enumerate() {
            let sg = self.sigma(j);
            let d = u - p;
            let r = d.norm().max(RHO_MIN * sg);
            let e = d / r;
            let ee = e * e.transpose();
            let t = self.constants.dq(r / sg) / (sg * r);
            h += self.weight(j)
                * (self.constants.d2q(r / sg) / (sg * sg) * ee + t * (Mat3::identity() - ee));
        }
        if self.planar {
            for k in 0..3 {
                h[(2, k)] = 0.0;
                h[(k, 2)] = 0.0;
            }
            h[(2, 2)] = -1.0;
        }
        h
    }

    /// Climb from `u0` to the peak the gradient leads to (Newton steps where the field is
    /// concave, otherwise short gradient steps; each step is backtracked until the field
    /// rises). Returns the peak in working spacings.
    pub fn ascend(&self, u0: &Vec3) -> Vec3 {
        const MAX_STEP: f64 = 0.25;
        let mut u = *u0;
        let mut f = self.value(&u);
        for _ in 0..200 {
            let g = self.gradient(&u);
            let gn = g.norm();
            if gn < 1e-10 {
                break;
            }
            let h = self.hessian(&u);
            // Newton step on the Hessian with its eigenvalues forced negative (a flat or
            // convex direction, such as along the ring of one satellite's peak, gets a
            // small curvature instead), so every step climbs.
            let eig = h.symmetric_eigen();
            let scale = eig
                .eigenvalues
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()))
                .max(1e-12);
            let mut p = Vec3::zeros();
            for k in 0..3 {
                let e = eig.eigenvectors.column(k).into_owned();
                let lam = eig.eigenvalues[k].min(-1e-3 * scale);
                p -= e.dot(&g) / lam * e;
            }
            if self.planar {
                p.z = 0.0;
            }
            let pn = p.norm();
            if pn > MAX_STEP {
                p *= MAX_STEP / pn;
            }
            let slope = p.dot(&g);
            let mut accepted = false;
            for _ in 0..40 {
                let un = u + p;
                let fnew = self.value(&un);
                if fnew >= f + 1e-4 * slope {
                    u = un;
                    f = fnew;
                    accepted = true;
                    break;
                }
                p *= 0.5;
            }
            if !accepted || p.norm() < 1e-9 {
                break;
            }
        }
        u
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn consts() -> FieldConstants {
        FieldConstants::from_spacing(1000.0, 200.0).unwrap()
    }

    #[test]
    fn single_peak_sits_at_the_spacing() {
        // Closed form: q'(1) = 0 by construction; check the maximum of q on a fine grid
        // and with ascent from both sides.
        let k = consts();
        let (mut best, mut arg) = (f64::NEG_INFINITY, 0.0);
        for i in 1..400_000 {
            let rho = 0.3 + i as f64 * 1e-5;
            if k.q(rho) > best {
                best = k.q(rho);
                arg = rho;
            }
        }
        assert!((arg - 1.0).abs() < 2e-5, "grid peak at {arg}");
        let src = [Vec3::zeros()];
        let f = NetField {
            constants: &k,
            sources: &src,
            scales: None,
            weights: None,
            planar: false,
        };
        for start in [Vec3::new(0.6, 0.1, 0.0), Vec3::new(1.8, -0.4, 0.3)] {
            let p = f.ascend(&start);
            assert!((p.norm() - 1.0).abs() < 1e-8, "ascent peak at {}", p.norm());
        }
        assert!(k.d2q(1.0) < 0.0);
        let expected = (-1.0 / k.lambda).exp() / k.lambda * (1.0 / k.lambda - 7.0);
        assert!((k.d2q(1.0) - expected).abs() < 1e-12);
    }

    /// Gradient and Hessian of `f` at `u` against central differences of its value and
    /// gradient.
    fn check_against_finite_differences(f: &NetField, u: &Vec3) {
        let h = 1e-6;
        let g = f.gradient(u);
        let hs = f.hessian(u);
        for c in 0..3 {
            let mut up = *u;
            let mut um = *u;
            up[c] += h;
            um[c] -= h;
            let fd = (f.value(&up) - f.value(&um)) / (2.0 * h);
            assert!(
                (fd - g[c]).abs() < 1e-6 * g.norm().max(1.0),
                "grad {c}: {fd} vs {}",
                g[c]
            );
            let gd = (f.gradient(&up) - f.gradient(&um)) / (2.0 * h);
            for r in 0..3 {
                assert!(
                    (gd[r] - hs[(r, c)]).abs() < 1e-5 * hs.norm().max(1.0),
                    "H {r}{c}"
                );
            }
        }
    }

    #[test]
    fn gradient_and_hessian_match_finite_differences() {
        let k = consts();
        let src = [
            Vec3::new(1.0, 0.2, -0.1),
            Vec3::new(-0.4, 0.9, 0.5),
            Vec3::new(0.3, -1.1, 0.2),
        ];
        let f = NetField {
            constants: &k,
            sources: &src,
            scales: None,
            weights: None,
            planar: false,
        };
        check_against_finite_differences(&f, &Vec3::new(0.1, 0.05, 0.3));
    }

    #[test]
    fn scaled_sources_match_finite_differences() {
        let k = consts();
        let src = [Vec3::new(1.0, 0.2, -0.1), Vec3::new(-0.4, 0.9, 0.5)];
        let sc = [3.0, 0.4];
        let f = NetField {
            constants: &k,
            sources: &src,
            scales: Some(&sc),
            weights: Some(&[2.0, 0.5]),
            planar: false,
        };
        check_against_finite_differences(&f, &Vec3::new(0.1, 0.05, 0.3));
        // One source of scale 3: its peak lies 3 units away.
        let one = [Vec3::zeros()];
        let f1 = NetField {
            constants: &k,
            sources: &one,
            scales: Some(&sc[..1]),
            weights: None,
            planar: false,
        };
        assert!((f1.ascend(&Vec3::new(1.0, 1.0, 0.0)).norm() - 3.0).abs() < 1e-8);
    }

    #[test]
    fn reach_is_the_far_root() {
        let k = consts();
        let r2 = k.reach();
        assert!(
            k.dq(r2 * 0.999) < 0.0 && k.dq(r2 * 1.001) > 0.0,
            "reach {r2}"
        );
        assert!(r2 > 2.0, "reach {r2}");
        assert!((r2 - 2.81).abs() < 0.01, "reach {r2}");
    }

    #[test]
    fn two_sources_peak_is_the_equilateral_apex() {
        // Two satellites one spacing apart: the net field peaks where the chaser is one
        // spacing from both (apex of the equilateral triangle).
        let k = consts();
        let src = [Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0)];
        let f = NetField {
            constants: &k,
            sources: &src,
            scales: None,
            weights: None,
            planar: true,
        };
        let p = f.ascend(&Vec3::new(0.3, 0.6, 0.0));
        assert!(
            (p - Vec3::new(0.5, 0.75f64.sqrt(), 0.0)).norm() < 1e-8,
            "{p}"
        );
    }

    #[test]
    fn rejects_bad_constants() {
        assert!(FieldConstants::from_spacing(1000.0, 600.0).is_err());
        assert!(FieldConstants::from_spacing(-1.0, 1.0).is_err());
        assert!(FieldConstants::with_ridge_length(1000.0, 100.0, 100.0).is_err());
    }
}
