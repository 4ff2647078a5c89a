//! The real-world `EnvironmentProvider`: built once from the scenario epoch, the EOP table
//! and the run's length, it tabulates the slow factors of the Earth's orientation (Q from the
//! IAU 2006/2000A series with dX, dY; W, polar motion) and the Sun and Moon series on a
//! 20-minute grid, and interpolates them with 4-point Lagrange polynomials; the Earth rotation
//! angle (from UT1, interpolated in the EOP table) is evaluated at each call. Against
//! computing everything afresh the grid is off by < 1e-3 mas in orientation (the cubic rounds
//! the daily kinks of the linearly interpolated EOP; 5e-8 mas with zero EOP), < 2 mm for the
//! Moon and ~1 cm for the Sun, the series' own time-resolution floor
//! (`grid_matches_direct_computation` measures it).

use super::earth_orientation::{cip_xys, earth_orientation_from_slow, slow_terms, SlowTerms};
use super::eop::EopTable;
use super::ephemerides::{moon_pos_gcrf_m, sun_pos_gcrf_m};
use super::time_scales::{Instant, SimEpoch, TimeScaleName};
use crate::environment::{Environment, EnvironmentProvider};
use crate::error::{FfError, FfResult};
use nalgebra::{Matrix3, Vector3};

/// Spacing of the cached nodes [s].
pub const GRID_STEP_S: f64 = 1200.0;

/// Values per cached node: Q (9, row-major), W (9), Sun (3) [m], Moon (3) [m].
const NV: usize = 24;

/// One cached node.
#[derive(Clone, Copy, Debug)]
struct Node {
    values: [f64; NV],
}

fn node_values(slow: &SlowTerms, sun: &Vector3<f64>, moon: &Vector3<f64>) -> [f64; NV] {
    let mut v = [0.0; NV];
    for i in 0..3 {
        for j in 0..3 {
            v[3 * i + j] = slow.cirs_from_gcrf[(i, j)];
            v[9 + 3 * i + j] = slow.itrf_from_tirs[(i, j)];
        }
    }
    v[18..21].copy_from_slice(sun.as_slice());
    v[21..24].copy_from_slice(moon.as_slice());
    v
}

fn node_at(at: &Instant, eop: &EopTable) -> FfResult<Node> {
    let slow = slow_terms(at, &cip_xys(at), &eop.at(at));
    let sun = sun_pos_gcrf_m(at).ok_or_else(|| outside_series(at))?;
    Ok(Node {
        values: node_values(&slow, &sun, &moon_pos_gcrf_m(at)),
    })
}

fn outside_series(at: &Instant) -> FfError {
    FfError::invalid(
        "epoch",
        at.label(TimeScaleName::Tt)
            .map(|s| format!("{s} TT"))
            .unwrap_or_default(),
        "the Sun and Moon series (SOFA epv00, moon98) cover 1900-2100 TDB; the run must lie inside",
    )
}

/// Earth orientation and Sun/Moon for a run that starts at `epoch`.
#[derive(Clone, Debug)]
pub struct RealWorldEnvironment {
    epoch: SimEpoch,
    eop: EopTable,
    /// t_s of node 0 [s].
    grid_t0_s: f64,
    nodes: Vec<Node>,
}

impl RealWorldEnvironment {
    /// Tabulate `[0, duration_s]` (plus two nodes either side). Errors name `epoch`,
    /// `duration_s` or `eop_file` when the run leaves the EOP table or the series.
    pub fn new(epoch: SimEpoch, eop: EopTable, duration_s: f64) -> FfResult<Self> {
        if !(0.0..=200.0 * 365.25 * 86_400.0).contains(&duration_s) {
            return Err(FfError::invalid(
                "duration_s",
                duration_s,
                "must be finite, >= 0 and at most 200 years",
            ));
        }
        eop.check_covers(&epoch.at(0.0), &epoch.at(duration_s))?;
        let grid_t0_s = -2.0 * GRID_STEP_S;
        let n = (duration_s / GRID_STEP_S).ceil() as usize + 5;
        let nodes = (0..n)
            .map(|k| node_at(&epoch.at(grid_t0_s + k as f64 * GRID_STEP_S), &eop))
            .collect::<FfResult<Vec<_>>>()?;
        Ok(RealWorldEnvironment {
            epoch,
            eop,
            grid_t0_s,
            nodes,
        })
    }

    /// The epoch the run starts at.
    pub fn epoch(&self) -> &SimEpoch {
        &self.epoch
    }

    /// The EOP table in use.
    pub fn eop(&self) -> &EopTable {
        &self.eop
    }

    /// Every term computed afresh at `t_s` (the reference the grid is checked against).
    /// Outside 1900–2100 TDB the Sun series is not available and its position is NaN,
    /// which stops a run as a numerical blow-up; `new` refuses such runs up front.
    pub fn direct(&self, t_s: f64) -> Environment {
        let at = self.epoch.at(t_s);
        let slow = slow_terms(&at, &cip_xys(&at), &self.eop.at(&at));
        let sun = sun_pos_gcrf_m(&at).unwrap_or(Vector3::repeat(f64::NAN));
        let v = node_values(&slow, &sun, &moon_pos_gcrf_m(&at));
        self.assemble(&at, &v)
    }

    /// Instants stay nanosecond-exact (hifitime) so the ERA keeps full precision.
    fn assemble(&self, at: &Instant, v: &[f64; NV]) -> Environment {
        let eop = self.eop.at(at);
        let slow = SlowTerms {
            cirs_from_gcrf: Matrix3::from_row_slice(&v[0..9]),
            itrf_from_tirs: Matrix3::from_row_slice(&v[9..18]),
        };
        let eo = earth_orientation_from_slow(at.tt_j2000_s(), &slow, &eop);
        Environment {
            itrf_from_gcrf: eo.itrf_from_gcrf,
            earth_rate_itrf_rad_s: eo.earth_rate_itrf_rad_s,
            sun_pos_gcrf_m: Vector3::new(v[18], v[19], v[20]),
            moon_pos_gcrf_m: Vector3::new(v[21], v[22], v[23]),
        }
    }

    /// 4-point Lagrange interpolation on nodes k-1..k+2 around `t_s`; `None` off the grid.
    fn interpolated(&self, t_s: f64) -> Option<[f64; NV]> {
        let u = (t_s - self.grid_t0_s) / GRID_STEP_S;
        if !u.is_finite() {
            return None;
        }
        let k = u.floor();
        if k < 1.0 || k + 2.0 > (self.nodes.len() - 1) as f64 {
            return None;
        }
        let k = k as usize;
        let x = u - k as f64;
        // Weights of nodes at offsets -1, 0, 1, 2 for a point x in [0, 1).
        let w = [
            -x * (x - 1.0) * (x - 2.0) / 6.0,
            (x + 1.0) * (x - 1.0) * (x - 2.0) / 2.0,
            -(x + 1.0) * x * (x - 2.0) / 2.0,
            (x + 1.0) * x * (x - 1.0) / 6.0,
        ];
        let mut out = [0.0; NV];
        for (j, wj) in w.iter().enumerate() {
            let n = &self.nodes[k - 1 + j].values;
            for (o, v) in out.iter_mut().zip(n) {
                *o += wj * v;
            }
        }
        Some(out)
    }
}

impl EnvironmentProvider for RealWorldEnvironment {
    /// Interpolated inside the tabulated run; computed afresh (slower) outside it.
    fn at(&self, t_s: f64) -> Environment {
        match self.interpolated(t_s) {
            Some(v) => self.assemble(&self.epoch.at(t_s), &v),
            None => self.direct(t_s),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::Environment;

    fn env(epoch: &str, days: f64) -> RealWorldEnvironment {
        RealWorldEnvironment::new(
            SimEpoch::parse(epoch, "UTC").unwrap(),
            EopTable::zeros(),
            days * 86_400.0,
        )
        .unwrap()
    }

    fn rotation_angle_rad(a: &Environment, b: &Environment) -> f64 {
        let r = a.itrf_from_gcrf * b.itrf_from_gcrf.transpose();
        let skew = Vector3::new(
            r[(2, 1)] - r[(1, 2)],
            r[(0, 2)] - r[(2, 0)],
            r[(1, 0)] - r[(0, 1)],
        );
        (0.5 * skew.norm()).asin()
    }

    fn finals() -> EopTable {
        let dir =
            std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../validation/erfa");
        EopTable::from_finals_file(&dir.join("finals2000A_2016-06_2017-06.txt")).unwrap()
    }

    #[test]
    fn grid_matches_direct_computation() {
        let mas = std::f64::consts::PI / (180.0 * 3600.0 * 1000.0);
        let with_eop = RealWorldEnvironment::new(
            SimEpoch::parse("2016-12-30T04:00:00", "UTC").unwrap(),
            finals(),
            3.0 * 86_400.0,
        );
        for (e, rot_max) in [
            (env("2024-03-10T04:00:00", 3.0), 1e-6),
            (with_eop.unwrap(), 1e-3),
        ] {
            let (mut rot, mut sun, mut moon, mut rate) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
            // Off-node instants through the whole run, including the first and last seconds.
            let mut t = 0.0;
            while t <= 3.0 * 86_400.0 {
                let (g, d) = (e.at(t), e.direct(t));
                rot = rot.max(rotation_angle_rad(&g, &d) / mas);
                sun = sun.max((g.sun_pos_gcrf_m - d.sun_pos_gcrf_m).norm());
                moon = moon.max((g.moon_pos_gcrf_m - d.moon_pos_gcrf_m).norm());
                rate = rate.max((g.earth_rate_itrf_rad_s - d.earth_rate_itrf_rad_s).norm());
                t += 1234.567;
            }
            println!("grid vs direct ({}): rotation {rot:.2e} mas, Sun {sun:.2e} m, Moon {moon:.2e} m, rate {rate:.1e} rad/s", e.eop().source);
            // With EOP, W and dX, dY are linear between daily rows and the cubic grid rounds the
            // daily kinks (~1e-4 mas). The Sun's floor is the series' own time resolution: a
            // two-part JD resolves ~0.2 µs, and the Sun moves 30 km/s relative to the Earth.
            assert!(
                rot < rot_max && sun < 0.03 && moon < 0.01 && rate < 1e-15,
                "{rot} mas {sun} m {moon} m {rate}"
            );
            // Off the grid the provider still answers, by direct computation.
            assert_eq!(e.at(10.0 * 86_400.0), e.direct(10.0 * 86_400.0));
        }
    }

    #[test]
    fn earth_rate_is_the_rotation_rate_of_itrf_from_gcrf() {
        // d(itrf_from_gcrf)/dt · itrf_from_gcrfᵀ = −[ω×] in ITRF (central difference, ±1 s).
        let e = env("2020-05-01T00:00:00", 1.0);
        let (m, p, c) = (e.at(999.0), e.at(1001.0), e.at(1000.0));
        let d = (p.itrf_from_gcrf - m.itrf_from_gcrf) / 2.0 * c.itrf_from_gcrf.transpose();
        let w = Vector3::new(
            d[(1, 2)] - d[(2, 1)],
            d[(2, 0)] - d[(0, 2)],
            d[(0, 1)] - d[(1, 0)],
        ) / 2.0;
        // Precession-nutation adds ~1e-11 rad/s that the Earth's spin vector leaves out.
        assert!(
            (w - c.earth_rate_itrf_rad_s).norm() < 1e-10,
            "{w} vs {}",
            c.earth_rate_itrf_rad_s
        );
        // The Sun sits 1 au away within the yearly 1.7 % eccentricity band.
        let au = super::super::ephemerides::AU_M;
        assert!((c.sun_pos_gcrf_m.norm() / au - 1.0).abs() < 0.0175);
        // The Moon: perigee 356 400 km to apogee 406 700 km.
        let rm = c.moon_pos_gcrf_m.norm();
        assert!((3.56e8..4.07e8).contains(&rm), "{rm}");
    }

    #[test]
    fn bad_runs_are_refused_naming_the_field() {
        let ep = SimEpoch::parse("2016-12-31T00:00:00", "UTC").unwrap();
        let e = RealWorldEnvironment::new(ep, EopTable::zeros(), -1.0)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("duration_s = -1"), "{e}");
        let e = RealWorldEnvironment::new(ep, EopTable::zeros(), f64::NAN)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("duration_s = NaN"), "{e}");
        let far = SimEpoch::parse("2150-01-01T00:00:00", "TT").unwrap();
        let e = RealWorldEnvironment::new(far, EopTable::zeros(), 60.0)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("epoch = 2149-12-31T23:20:00") && e.contains("1900-2100"),
            "{e}"
        );
    }
}
