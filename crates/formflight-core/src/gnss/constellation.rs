//! GPS constellations: the nominal 24-slot plan of the GPS SPS Performance Standard and
//! constellations read from a YUMA almanac.
//!
//! The nominal plan (SPS PS 2001, Table 3-1 / Kaplan & Hegarty Table 3.1) gives, per slot, the
//! right ascension of the ascending node and the argument of latitude at its defined epoch,
//! 1993-07-01T00:00Z, in FK5/J2000 coordinates, on circular orbits of semi-major axis 26 559.7 km
//! and inclination 55 deg. Positions are propagated as circular orbits with the secular J2 nodal
//! regression and along-track rate, which keeps the design's relative geometry (the slots are a
//! design, not an ephemeris: real satellites sit within +-2 deg of them).
//!
//! A YUMA almanac gives Keplerian elements per PRN referred to the Earth-fixed frame at the
//! almanac's time of applicability (IS-GPS-200 almanac algorithm); its positions are returned in
//! ITRF and the caller rotates them with the Earth orientation of the same instant.

use crate::astro::constants::{EGM2008_GM_M3_S2, EGM2008_RADIUS_M};
use crate::error::{FfError, FfResult};
use crate::{Mat3, Vec3};
use std::f64::consts::PI;

/// Semi-major axis of the nominal GPS orbits [m] (SPS PS Table 3-1 notes).
pub const GPS_NOMINAL_SMA_M: f64 = 26_559_700.0;
/// Inclination of the nominal GPS orbits [rad] (55 deg).
pub const GPS_NOMINAL_INC_RAD: f64 = 55.0 * PI / 180.0;
/// WGS-84 Earth rotation rate used by the GPS almanac algorithm [rad/s] (IS-GPS-200).
pub const GPS_EARTH_RATE_RAD_S: f64 = 7.292_115_146_7e-5;
/// WGS-84 GM used by the GPS almanac algorithm [m^3/s^2] (IS-GPS-200).
pub const GPS_GM_M3_S2: f64 = 3.986_005e14;
/// Fewest usable satellites a constellation must have for positioning.
pub const MIN_USABLE_SATELLITES: usize = 4;

/// The 24 slots of the SPS PS nominal constellation: (name, RAAN [deg], argument of latitude
/// [deg]) at 1993-07-01T00:00Z, FK5/J2000. D3's argument of latitude is 35.156 deg in the 2001
/// SPS PS (some textbook reprints give 35.136 deg).
pub const SPS_NOMINAL_SLOTS: [(&str, f64, f64); 24] = [
    ("A1", 272.847, 268.126),
    ("A2", 272.847, 161.786),
    ("A3", 272.847, 11.676),
    ("A4", 272.847, 41.806),
    ("B1", 332.847, 80.956),
    ("B2", 332.847, 173.336),
    ("B3", 332.847, 309.976),
    ("B4", 332.847, 204.376),
    ("C1", 32.847, 111.876),
    ("C2", 32.847, 11.796),
    ("C3", 32.847, 339.666),
    ("C4", 32.847, 241.556),
    ("D1", 92.847, 135.226),
    ("D2", 92.847, 265.446),
    ("D3", 92.847, 35.156),
    ("D4", 92.847, 167.356),
    ("E1", 152.847, 197.046),
    ("E2", 152.847, 302.596),
    ("E3", 152.847, 66.066),
    ("E4", 152.847, 333.686),
    ("F1", 212.847, 238.886),
    ("F2", 212.847, 345.226),
    ("F3", 212.847, 105.206),
    ("F4", 212.847, 135.346),
];

/// One satellite on a circular orbit, inertial elements at a reference instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CircularSlot {
    /// Right ascension of the ascending node at the reference instant [rad].
    pub raan_rad: f64,
    /// Argument of latitude at the reference instant [rad].
    pub arg_lat_rad: f64,
    pub sma_m: f64,
    pub inc_rad: f64,
}

/// The nominal constellation, its reference instant being the plan's epoch 1993-07-01T00:00Z.
#[derive(Debug, Clone)]
pub struct NominalConstellation {
    pub slots: Vec<CircularSlot>,
    /// Secular rates from J2 [rad/s]: node and argument of latitude (mean motion included).
    raan_rate_rad_s: f64,
    arg_lat_rate_rad_s: f64,
}

impl NominalConstellation {
    /// The SPS PS 24-slot plan.
    pub fn sps_24() -> Self {
        let slots = SPS_NOMINAL_SLOTS
            .iter()
            .map(|&(_, raan, u)| CircularSlot {
                raan_rad: raan.to_radians(),
                arg_lat_rad: u.to_radians(),
                sma_m: GPS_NOMINAL_SMA_M,
                inc_rad: GPS_NOMINAL_INC_RAD,
            })
            .collect();
        let j2 = crate::astro::constants::egm2008_zonal()[0];
        let a = GPS_NOMINAL_SMA_M;
        let n = (EGM2008_GM_M3_S2 / a.powi(3)).sqrt();
        let k = 1.5 * j2 * (EGM2008_RADIUS_M / a).powi(2) * n;
        let (si, ci) = GPS_NOMINAL_INC_RAD.sin_cos();
        // Secular J2 rates of a circular orbit, k = 3/2 J2 (R/a)^2 n: node -k cos i; argument of
        // latitude = argument-of-perigee rate k (2 - 5/2 sin^2 i) plus mean-anomaly rate
        // n + k (1 - 3/2 sin^2 i).
        let raan_rate = -k * ci;
        let u_rate = n + k * (2.0 - 2.5 * si * si) + k * (1.0 - 1.5 * si * si);
        NominalConstellation {
            slots,
            raan_rate_rad_s: raan_rate,
            arg_lat_rate_rad_s: u_rate,
        }
    }

    pub fn len(&self) -> usize {
        self.slots.len()
    }

    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }

    /// Positions in GCRF [m] at `t_s` seconds after the plan's epoch (1993-07-01T00:00Z).
    pub fn positions_gcrf(&self, t_s: f64, out: &mut Vec<Vec3>) {
        out.clear();
        out.extend((0..self.slots.len()).map(|k| self.position_gcrf(k, t_s)));
    }

    /// Position of slot `k` in GCRF [m] at `t_s` seconds after the plan's epoch.
    pub fn position_gcrf(&self, k: usize, t_s: f64) -> Vec3 {
        let s = &self.slots[k];
        let raan = s.raan_rad + self.raan_rate_rad_s * t_s;
        let u = s.arg_lat_rad + self.arg_lat_rate_rad_s * t_s;
        circular_position(s.sma_m, s.inc_rad, raan, u)
    }
}

fn circular_position(a: f64, inc: f64, raan: f64, u: f64) -> Vec3 {
    let (so, co) = raan.sin_cos();
    let (si, ci) = inc.sin_cos();
    let (su, cu) = u.sin_cos();
    Vec3::new(
        a * (co * cu - so * su * ci),
        a * (so * cu + co * su * ci),
        a * su * si,
    )
}

/// One almanac record (YUMA), angles in radians, times in GPS seconds of week.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AlmanacRecord {
    pub prn: u32,
    pub healthy: bool,
    pub e: f64,
    /// Time of applicability [s of GPS week].
    pub toa_s: f64,
    pub inc_rad: f64,
    pub raan_rate_rad_s: f64,
    pub sqrt_a_m05: f64,
    /// Longitude of the ascending node at the start of the GPS week [rad].
    pub omega0_rad: f64,
    pub argp_rad: f64,
    pub m0_rad: f64,
    /// GPS week number (as written: modulo 1024 in most YUMA files).
    pub week: u32,
}

impl AlmanacRecord {
    /// ITRF position [m] at `tk_s` seconds after the time of applicability (IS-GPS-200
    /// Table 20-IV with the almanac's parameters).
    pub fn position_itrf(&self, tk_s: f64) -> FfResult<Vec3> {
        let a = self.sqrt_a_m05 * self.sqrt_a_m05;
        let n = (GPS_GM_M3_S2 / a.powi(3)).sqrt();
        let m = self.m0_rad + n * tk_s;
        let ea = crate::astro::kepler::eccentric_from_mean(m, self.e)?;
        let nu = crate::astro::kepler::true_from_eccentric(ea, self.e);
        let u = nu + self.argp_rad;
        let r = a * (1.0 - self.e * ea.cos());
        let omega = self.omega0_rad + (self.raan_rate_rad_s - GPS_EARTH_RATE_RAD_S) * tk_s
            - GPS_EARTH_RATE_RAD_S * self.toa_s;
        let (so, co) = omega.sin_cos();
        let (si, ci) = self.inc_rad.sin_cos();
        let (su, cu) = u.sin_cos();
        let (xp, yp) = (r * cu, r * su);
        Ok(Vec3::new(
            xp * co - yp * ci * so,
            xp * so + yp * ci * co,
            yp * si,
        ))
    }
}

/// A constellation read from an almanac.
#[derive(Debug, Clone)]
pub struct AlmanacConstellation {
    pub records: Vec<AlmanacRecord>,
}

impl AlmanacConstellation {
    /// Parse a YUMA almanac. `source` names the file in errors. At least
    /// `MIN_USABLE_SATELLITES` healthy records are required, all of one week.
    pub fn from_yuma(text: &str, source: &str) -> FfResult<Self> {
        let mut records = Vec::new();
        let mut cur: Vec<(String, String)> = Vec::new();
        let flush =
            |cur: &mut Vec<(String, String)>, out: &mut Vec<AlmanacRecord>| -> FfResult<()> {
                if !cur.is_empty() {
                    out.push(parse_yuma_record(cur, source, out.len() + 1)?);
                    cur.clear();
                }
                Ok(())
            };
        for (lineno, raw) in text.lines().enumerate() {
            let line = raw.trim();
            if line.is_empty() {
                continue;
            }
            if line.starts_with("****") {
                flush(&mut cur, &mut records)?;
                continue;
            }
            let Some((key, value)) = line.split_once(':') else {
                return Err(FfError::invalid(
                    &format!("{source}: line {}", lineno + 1),
                    truncate(line),
                    "a YUMA almanac line `Key: value`",
                ));
            };
            cur.push((key.trim().to_ascii_lowercase(), value.trim().to_string()));
        }
        flush(&mut cur, &mut records)?;
        if records.is_empty() {
            return Err(FfError::invalid(
                source,
                "no records",
                "a YUMA almanac with records",
            ));
        }
        let week = records[0].week;
        if let Some(r) = records.iter().find(|r| r.week != week) {
            return Err(FfError::invalid(
                &format!("{source}: PRN {} week", r.prn),
                r.week,
                &format!("the almanac's week ({week}) for every record"),
            ));
        }
        let healthy = records.iter().filter(|r| r.healthy).count();
        if healthy < MIN_USABLE_SATELLITES {
            return Err(FfError::invalid(
                source,
                format!("{healthy} healthy satellites"),
                "at least 4 healthy satellites",
            ));
        }
        Ok(AlmanacConstellation { records })
    }

    /// Week of the almanac as written in the file.
    pub fn week(&self) -> u32 {
        self.records[0].week
    }
}

fn truncate(s: &str) -> String {
    if s.len() > 60 {
        format!(
            "{}...",
            &s[..s.char_indices().nth(57).map(|c| c.0).unwrap_or(s.len())]
        )
    } else {
        s.to_string()
    }
}

fn parse_yuma_record(
    kv: &[(String, String)],
    source: &str,
    index: usize,
) -> FfResult<AlmanacRecord> {
    let get = |prefix: &str| -> FfResult<f64> {
        let (k, v) = kv
            .iter()
            .find(|(k, _)| k.starts_with(prefix))
            .ok_or_else(|| {
                FfError::invalid(
                    &format!("{source}: record {index}"),
                    format!("no `{prefix}` line"),
                    "every YUMA field (ID, Health, Eccentricity, Time of Applicability, Orbital \
                 Inclination, Rate of Right Ascen, SQRT(A), Right Ascen at Week, Argument of \
                 Perigee, Mean Anom, week)",
                )
            })?;
        let x: f64 = v.parse().map_err(|_| {
            FfError::invalid(
                &format!("{source}: record {index} `{k}`"),
                truncate(v),
                "a number",
            )
        })?;
        if !x.is_finite() {
            return Err(FfError::invalid(
                &format!("{source}: record {index} `{k}`"),
                v,
                "a finite number",
            ));
        }
        Ok(x)
    };
    let rec = AlmanacRecord {
        prn: get("id")? as u32,
        healthy: get("health")? == 0.0,
        e: get("eccentricity")?,
        toa_s: get("time of applicability")?,
        inc_rad: get("orbital inclination")?,
        raan_rate_rad_s: get("rate of right ascen")?,
        sqrt_a_m05: get("sqrt(a)")?,
        omega0_rad: get("right ascen at week")?,
        argp_rad: get("argument of perigee")?,
        m0_rad: get("mean anom")?,
        week: get("week")? as u32,
    };
    let field = |name: &str| format!("{source}: PRN {} {name}", rec.prn);
    if !(0.0..0.1).contains(&rec.e) {
        return Err(FfError::invalid(
            &field("Eccentricity"),
            rec.e,
            "a GPS eccentricity in [0, 0.1)",
        ));
    }
    let a = rec.sqrt_a_m05 * rec.sqrt_a_m05;
    if !(2.0e7..3.2e7).contains(&a) {
        return Err(FfError::invalid(
            &field("SQRT(A)"),
            rec.sqrt_a_m05,
            "a GPS orbit (semi-major axis 20 000-32 000 km)",
        ));
    }
    if !(0.0..604_800.0).contains(&rec.toa_s) {
        return Err(FfError::invalid(
            &field("Time of Applicability"),
            rec.toa_s,
            "seconds of a GPS week, [0, 604800)",
        ));
    }
    Ok(rec)
}

/// Rotate ITRF positions into GCRF with `itrf_from_gcrf` of the same instant.
pub fn gcrf_from_itrf_all(itrf_from_gcrf: &Mat3, itrf: &[Vec3], out: &mut Vec<Vec3>) {
    out.clear();
    let gcrf_from_itrf = itrf_from_gcrf.transpose();
    out.extend(itrf.iter().map(|r| gcrf_from_itrf * r));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nominal_slots_sit_on_their_orbits_at_the_plan_epoch() {
        let c = NominalConstellation::sps_24();
        let mut p = Vec::new();
        c.positions_gcrf(0.0, &mut p);
        assert_eq!(p.len(), 24);
        for (r, &(_, raan, u)) in p.iter().zip(SPS_NOMINAL_SLOTS.iter()) {
            assert!((r.norm() - GPS_NOMINAL_SMA_M).abs() < 1e-6);
            // sin(latitude) = sin(u) sin(i): independent of the node.
            let lat_sin = r.z / r.norm();
            assert!((lat_sin - u.to_radians().sin() * GPS_NOMINAL_INC_RAD.sin()).abs() < 1e-12);
            // The ascending node lies along (cos RAAN, sin RAAN, 0): r . node = a cos u.
            let node = Vec3::new(raan.to_radians().cos(), raan.to_radians().sin(), 0.0);
            assert!((r.dot(&node) - GPS_NOMINAL_SMA_M * u.to_radians().cos()).abs() < 1e-4);
        }
    }

    #[test]
    fn nominal_period_and_node_rate_match_closed_forms() {
        // Half a sidereal day period (11 h 58 min) and the J2 nodal regression of about
        // -0.039 deg/day at 55 deg inclination.
        let c = NominalConstellation::sps_24();
        let period_s = 2.0 * PI / c.arg_lat_rate_rad_s;
        assert!((period_s - 43_082.0).abs() < 20.0, "period {period_s}");
        let node_deg_day = c.raan_rate_rad_s.to_degrees() * 86_400.0;
        assert!(
            (node_deg_day + 0.0389).abs() < 0.002,
            "node rate {node_deg_day}"
        );
    }

    fn yuma_record(prn: u32, week: u32, health: u32) -> String {
        format!(
            "******** Week {week} almanac for PRN-{prn:02} ********\n\
             ID:                         {prn:02}\n\
             Health:                     {health:03}\n\
             Eccentricity:               0.5E-002\n\
             Time of Applicability(s):  405504.0000\n\
             Orbital Inclination(rad):   0.9599310886\n\
             Rate of Right Ascen(r/s):  -0.7771752138E-008\n\
             SQRT(A)  (m 1/2):           5153.6\n\
             Right Ascen at Week(rad):   {:.10}\n\
             Argument of Perigee(rad):   0.5\n\
             Mean Anom(rad):             {:.10}\n\
             Af0(s):                     0.0\n\
             Af1(s/s):                   0.0\n\
             week:                        {week}\n\n",
            0.3 * prn as f64,
            0.7 * prn as f64
        )
    }

    #[test]
    fn yuma_almanac_positions_follow_the_orbit() {
        let text: String = (1..=6).map(|p| yuma_record(p, 187, 0)).collect();
        let c = AlmanacConstellation::from_yuma(&text, "test.alm").unwrap();
        assert_eq!(c.records.len(), 6);
        assert_eq!(c.week(), 187);
        let rec = c.records[2];
        let a = rec.sqrt_a_m05.powi(2);
        // At the time of applicability the radius is a (1 - e cos E).
        let r0 = rec.position_itrf(0.0).unwrap();
        let ea = crate::astro::kepler::eccentric_from_mean(rec.m0_rad, rec.e).unwrap();
        assert!((r0.norm() - a * (1.0 - rec.e * ea.cos())).abs() < 1e-6);
        // The Earth-fixed orbit repeats after a sidereal-ish ground-track day only approximately;
        // the radius after one period repeats exactly.
        let n = (GPS_GM_M3_S2 / a.powi(3)).sqrt();
        let r1 = rec.position_itrf(2.0 * PI / n).unwrap();
        assert!((r1.norm() - r0.norm()).abs() < 1e-5);
    }

    #[test]
    fn yuma_errors_name_the_problem() {
        let text: String = (1..=3).map(|p| yuma_record(p, 187, 0)).collect();
        let e = AlmanacConstellation::from_yuma(&text, "few.alm").unwrap_err();
        assert!(e.to_string().contains("3 healthy satellites"), "{e}");
        let mixed: String = (1..=5)
            .map(|p| yuma_record(p, 187 + (p == 4) as u32, 0))
            .collect();
        let e = AlmanacConstellation::from_yuma(&mixed, "mixed.alm").unwrap_err();
        assert!(e.to_string().contains("PRN 4 week"), "{e}");
        let bad = yuma_record(1, 187, 0).replace("5153.6", "51x3.6");
        let e = AlmanacConstellation::from_yuma(&bad, "bad.alm").unwrap_err();
        assert!(e.to_string().contains("sqrt(a)"), "{e}");
        let e = AlmanacConstellation::from_yuma("garbage line\n", "junk.alm").unwrap_err();
        assert!(e.to_string().contains("junk.alm: line 1"), "{e}");
    }
}
