//! Validation against ERFA (pyerfa 2.0.1.5, ERFA 2.0.1): time scales, GCRF → ITRF with the
//! same EOP, Sun and Moon. Reference rows and the script that made them:
//! `validation/erfa/` (`make_reference.py`, `erfa_reference.csv`, finals2000A excerpt).

use super::eop::EopTable;
use super::provider::RealWorldEnvironment;
use super::time_scales::{Instant, SimEpoch, TimeScaleName, DAY_S};
use super::{earth_orientation::earth_orientation, ephemerides};
use crate::environment::EnvironmentProvider;
use nalgebra::{Matrix3, Vector3};
use std::path::PathBuf;

const MAS_RAD: f64 = std::f64::consts::PI / (180.0 * 3600.0 * 1000.0);

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../validation/erfa")
}

struct Row {
    utc: String,
    finals: bool,
    tai_minus_utc_s: f64,
    tt_days: f64,
    tdb_minus_tt_days: f64,
    m: Matrix3<f64>,
    sun: Vector3<f64>,
    moon: Vector3<f64>,
}

fn rows() -> Vec<Row> {
    let text = std::fs::read_to_string(dir().join("erfa_reference.csv")).expect("reference csv");
    text.lines()
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let v = |k: usize| f[k].parse::<f64>().unwrap();
            Row {
                utc: f[0].to_string(),
                finals: f[1] == "finals",
                tai_minus_utc_s: v(2),
                tt_days: v(3),
                tdb_minus_tt_days: v(4),
                m: Matrix3::from_fn(|i, j| v(5 + 3 * i + j)),
                sun: Vector3::new(v(14), v(15), v(16)),
                moon: Vector3::new(v(17), v(18), v(19)),
            }
        })
        .collect()
}

fn finals() -> EopTable {
    EopTable::from_finals_file(&dir().join("finals2000A_2016-06_2017-06.txt")).unwrap()
}

/// Angle of the rotation a · bᵀ [rad].
fn angle_between(a: &Matrix3<f64>, b: &Matrix3<f64>) -> f64 {
    let r = a * b.transpose();
    let skew = Vector3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    );
    (0.5 * skew.norm()).asin()
}

fn direction_angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    a.cross(b).norm().atan2(a.dot(b))
}

#[test]
fn time_scales_match_erfa() {
    for r in rows() {
        let i = Instant::parse_iso("epoch", &r.utc, TimeScaleName::Utc).unwrap();
        assert_eq!(i.tai_minus_utc_s().unwrap(), r.tai_minus_utc_s, "{}", r.utc);
        let dt_s = (i.tt_j2000_s() / DAY_S - r.tt_days) * DAY_S;
        assert!(dt_s.abs() < 1e-6, "{}: TT off by {dt_s} s", r.utc);
        let dtdb_s = i.tdb_minus_tt_s() - r.tdb_minus_tt_days * DAY_S;
        assert!(dtdb_s.abs() < 1e-9, "{}: TDB-TT off by {dtdb_s} s", r.utc);
        // UTC label round trip, including 23:59:60.
        let label = i.label(TimeScaleName::Utc).unwrap();
        let back = Instant::parse_iso("epoch", &label, TimeScaleName::Utc).unwrap();
        assert_eq!(back, i, "{} -> {label}", r.utc);
    }
}

#[test]
fn gcrf_to_itrf_matches_erfa_within_1_mas() {
    let table = finals();
    let mut worst = 0.0f64;
    for r in rows() {
        let i = Instant::parse_iso("epoch", &r.utc, TimeScaleName::Utc).unwrap();
        let eop = if r.finals {
            table.at(&i)
        } else {
            EopTable::zeros().at(&i)
        };
        let eo = earth_orientation(&i, &eop);
        let a = angle_between(&eo.itrf_from_gcrf, &r.m) / MAS_RAD;
        worst = worst.max(a);
        assert!(a <= 1.0, "{}: {a} mas", r.utc);
    }
    println!("GCRF->ITRF vs ERFA: worst {worst:.2e} mas");
}

#[test]
fn sun_and_moon_match_erfa_series() {
    let mut worst = (0.0f64, 0.0f64);
    for r in rows() {
        let i = Instant::parse_iso("epoch", &r.utc, TimeScaleName::Utc).unwrap();
        let sun = ephemerides::sun_pos_gcrf_m(&i).unwrap();
        let moon = ephemerides::moon_pos_gcrf_m(&i);
        worst.0 = worst.0.max((sun - r.sun).norm());
        worst.1 = worst.1.max((moon - r.moon).norm());
        // Same series, same TDB: agreement to well inside a metre (metres to mm).
        assert!(
            (sun - r.sun).norm() < 1.0,
            "{}: Sun off {} m",
            r.utc,
            (sun - r.sun).norm()
        );
        assert!(
            (moon - r.moon).norm() < 1.0,
            "{}: Moon off {} m",
            r.utc,
            (moon - r.moon).norm()
        );
        assert!(direction_angle(&sun, &r.sun) / MAS_RAD < 1.0);
        assert!(direction_angle(&moon, &r.moon) / MAS_RAD < 1.0);
    }
    println!("Sun worst {:.3e} m, Moon worst {:.3e} m", worst.0, worst.1);
}

#[test]
fn provider_across_the_2016_leap_second_matches_erfa() {
    let epoch = SimEpoch::parse("2016-12-31T00:00:00", "UTC").unwrap();
    let env = RealWorldEnvironment::new(epoch, finals(), 2.0 * DAY_S).unwrap();
    let t0_days = epoch.start.tt_j2000_s() / DAY_S;
    let mut n = 0;
    for r in rows()
        .iter()
        .filter(|r| r.utc.starts_with("2016-12-31") || r.utc.starts_with("2017-01-01"))
    {
        let t_s = (r.tt_days - t0_days) * DAY_S;
        let e = env.at(t_s);
        let a = angle_between(&e.itrf_from_gcrf, &r.m) / MAS_RAD;
        assert!(a <= 1.0, "{}: {a} mas", r.utc);
        assert!((e.sun_pos_gcrf_m - r.sun).norm() < 1.0, "{}", r.utc);
        assert!((e.moon_pos_gcrf_m - r.moon).norm() < 1.0, "{}", r.utc);
        n += 1;
    }
    assert_eq!(n, 5);
}
