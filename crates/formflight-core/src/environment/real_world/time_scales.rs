//! Simulation epochs and the time scales the environment needs: UTC, TAI, TT, GPS and TDB.
//!
//! The leap-second table is hifitime's built-in one (IERS Bulletin C, last entry
//! 2017-01-01, TAI − UTC = 37 s). The UTC ↔ TAI boundary logic is done here rather than
//! by hifitime's `to_gregorian_utc`: hifitime 4.3 compares a TAI count with leap-second
//! timestamps that are UTC counts, so it switches ΔAT up to 37 s early and cannot name
//! 23:59:60. Here ΔAT changes exactly at 00:00:00 UTC and the inserted second is labelled
//! `23:59:60`. UTC before 1972-01-01 (non-integer ΔAT) is refused.

use crate::error::{FfError, FfResult};
use hifitime::leap_seconds::LatestLeapSeconds;
use hifitime::{Duration, Epoch, TimeScale};

/// TT − TAI [s] (IAU 1991 definition).
pub const TT_MINUS_TAI_S: f64 = 32.184;
/// TAI − GPS time [s] (GPS time was set equal to UTC on 1980-01-06).
pub const TAI_MINUS_GPS_S: f64 = 19.0;
/// Julian date of J2000.0 (2000-01-01T12:00:00 TT).
pub const JD_J2000: f64 = 2_451_545.0;
/// Modified Julian date = JD − this.
pub const MJD_ZERO_JD: f64 = 2_400_000.5;
/// MJD of 1900-01-01T00:00:00.
pub const MJD_J1900: f64 = 15_020.0;
/// Seconds per day.
pub const DAY_S: f64 = 86_400.0;

/// The time scale an epoch is written in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TimeScaleName {
    Utc,
    Tai,
    Tt,
    Gps,
    Tdb,
}

impl TimeScaleName {
    /// Parse "UTC", "TAI", "TT", "GPS" or "TDB" (case-insensitive).
    pub fn parse(field: &str, text: &str) -> FfResult<Self> {
        match text.trim().to_ascii_uppercase().as_str() {
            "UTC" => Ok(Self::Utc),
            "TAI" => Ok(Self::Tai),
            "TT" => Ok(Self::Tt),
            "GPS" | "GPST" => Ok(Self::Gps),
            "TDB" => Ok(Self::Tdb),
            _ => Err(FfError::invalid(
                field,
                format!("{text:?}"),
                "must be one of UTC, TAI, TT, GPS, TDB",
            )),
        }
    }
}

/// Calendar fields of an instant: (year, month, day, hour, minute, second, nanosecond).
pub type Calendar = (i32, u8, u8, u8, u8, u8, u32);

/// IERS leap seconds: (UTC count of the first second after the leap [s since 1900, no
/// leap seconds], TAI − UTC from then on [s]). Only the integer, IERS-announced entries.
fn iers_leaps() -> &'static [(f64, f64)] {
    static LEAPS: std::sync::OnceLock<Vec<(f64, f64)>> = std::sync::OnceLock::new();
    LEAPS.get_or_init(|| {
        LatestLeapSeconds::default()
            .filter(|l| l.announced_by_iers)
            .map(|l| (l.timestamp_tai_s, l.delta_at))
            .collect()
    })
}

/// TAI − UTC [s] at a TAI instant (seconds since 1900-01-01 TAI); the inserted second
/// counts with the old value. `None` before 1972.
pub fn tai_minus_utc_at_tai_j1900_s(tai_s: f64) -> Option<f64> {
    let leaps = iers_leaps();
    leaps
        .iter()
        .rposition(|l| tai_s >= l.0 + l.1)
        .map(|i| leaps[i].1)
}

/// Seconds since 1900-01-01T00:00:00 of a calendar date counted without leap seconds.
fn calendar_count(field: &str, text: &str, c: Calendar) -> FfResult<Duration> {
    let (y, mo, d, h, mi, s, ns) = c;
    let in_range = h <= 23 && mi <= 59 && s <= 59;
    let epoch = if in_range {
        Epoch::maybe_from_gregorian(y, mo, d, h, mi, s, ns, TimeScale::TAI).ok()
    } else {
        None
    };
    epoch.map(|e| e.to_tai_duration()).ok_or_else(|| {
        FfError::invalid(
            field,
            format!("{text:?}"),
            "must be a real calendar date and time (month 1-12, day within the month, \
             hh 0-23, mm 0-59, ss 0-59; 60 only in a UTC leap second)",
        )
    })
}

/// A duration of `s` seconds rounded to the nearest nanosecond (32.184 is not exact in f64).
fn secs(s: f64) -> Duration {
    Duration::from_total_nanoseconds((s * 1e9).round() as i128)
}

fn to_calendar(count: Duration) -> Calendar {
    Epoch::from_tai_duration(count).to_gregorian_tai()
}

/// An instant, held as TAI (nanosecond-exact), from which every scale is derived.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instant {
    tai: Epoch,
}

impl Instant {
    /// From calendar fields written in `scale`. `field`/`text` name the input in errors.
    pub fn from_calendar(
        field: &str,
        text: &str,
        c: Calendar,
        scale: TimeScaleName,
    ) -> FfResult<Self> {
        if c.5 == 60 && scale != TimeScaleName::Utc {
            return Err(FfError::invalid(
                field,
                format!("{text:?}"),
                "second 60 exists only in UTC leap seconds",
            ));
        }
        // Whole-second count first (second 60 read as 59), the nanoseconds added at the end.
        let mut c59 = c;
        c59.5 = c.5.min(59);
        c59.6 = 0;
        if c.6 > 999_999_999 {
            return Err(FfError::invalid(
                field,
                format!("{text:?}"),
                "fraction of a second must be below 1",
            ));
        }
        let count = calendar_count(field, text, c59)?;
        let tai_count = match scale {
            TimeScaleName::Tai => count,
            TimeScaleName::Tt => count - secs(TT_MINUS_TAI_S),
            TimeScaleName::Gps => count + secs(TAI_MINUS_GPS_S),
            TimeScaleName::Tdb => {
                // TDB − TT is below 2 ms; one fixed-point step on the SOFA series is exact to ps.
                let tai_if_tt = count - secs(TT_MINUS_TAI_S);
                let guess = Instant {
                    tai: Epoch::from_tai_duration(tai_if_tt),
                };
                tai_if_tt - secs(guess.tdb_minus_tt_s())
            }
            TimeScaleName::Utc => {
                let leaps = iers_leaps();
                let first = leaps[0].0;
                if count.to_seconds() < first {
                    return Err(FfError::invalid(
                        field,
                        format!("{text:?}"),
                        "UTC epochs must be on or after 1972-01-01 (integer leap seconds); \
                         give earlier epochs in TAI or TT",
                    ));
                }
                if c.5 == 60 {
                    let next = (count + secs(1.0)).to_seconds();
                    match leaps.windows(2).find(|w| w[1].0 == next) {
                        Some(w) => count + secs(1.0 + w[0].1),
                        None => {
                            return Err(FfError::invalid(
                                field,
                                format!("{text:?}"),
                                "second 60 is allowed only at a leap second in the IERS table \
                                 (e.g. 2016-12-31T23:59:60)",
                            ))
                        }
                    }
                } else {
                    let dat = leaps
                        .iter()
                        .rev()
                        .find(|l| l.0 <= count.to_seconds())
                        .map(|l| l.1)
                        .unwrap_or(leaps[0].1);
                    count + secs(dat)
                }
            }
        };
        let tai_count = tai_count + Duration::from_total_nanoseconds(c.6 as i128);
        Ok(Instant {
            tai: Epoch::from_tai_duration(tai_count),
        })
    }

    /// Parse `YYYY-MM-DDThh:mm:ss[.f…][Z]` (a space may replace `T`) written in `scale`.
    pub fn parse_iso(field: &str, text: &str, scale: TimeScaleName) -> FfResult<Self> {
        let c = parse_iso_fields(field, text)?;
        Self::from_calendar(field, text, c, scale)
    }

    /// This instant moved by `dt_s` seconds of TAI (uniform time).
    pub fn plus_seconds(&self, dt_s: f64) -> Instant {
        Instant {
            tai: self.tai + secs(dt_s),
        }
    }

    /// TAI seconds since 1900-01-01T00:00:00 TAI.
    pub fn tai_j1900_s(&self) -> f64 {
        self.tai.to_tai_duration().to_seconds()
    }

    /// TT seconds since J2000.0 (2000-01-01T12:00:00 TT).
    pub fn tt_j2000_s(&self) -> f64 {
        let j2000_tai_j1900_s = 36_524.5 * DAY_S - TT_MINUS_TAI_S;
        (self.tai.to_tai_duration() - secs(j2000_tai_j1900_s)).to_seconds()
    }

    /// TT as a two-part Julian date (J2000.0, days since J2000.0).
    pub fn tt_jd(&self) -> (f64, f64) {
        (JD_J2000, self.tt_j2000_s() / DAY_S)
    }

    /// TAI − UTC at this instant [s] (the inserted second counts with the old value).
    pub fn tai_minus_utc_s(&self) -> FfResult<f64> {
        Ok(self.utc_parts()?.1)
    }

    /// TAI as a Modified Julian Date (uniform; EOP tables are interpolated on it).
    pub fn mjd_tai(&self) -> f64 {
        MJD_J1900 + self.tai_j1900_s() / DAY_S
    }

    /// TDB − TT [s] at the geocentre (SOFA `dtdb`, Fairhead & Bretagnon 1990; ≤ 1.7 ms).
    pub fn tdb_minus_tt_s(&self) -> f64 {
        let (d1, d2) = self.tt_jd();
        sofars::ts::dtdb(d1, d2, 0.0, 0.0, 0.0, 0.0)
    }

    /// TDB as a two-part Julian date.
    pub fn tdb_jd(&self) -> (f64, f64) {
        let (d1, d2) = self.tt_jd();
        (d1, d2 + self.tdb_minus_tt_s() / DAY_S)
    }

    /// UTC calendar fields (second 60 inside a leap second) and TAI − UTC [s].
    fn utc_parts(&self) -> FfResult<(Calendar, f64)> {
        let leaps = iers_leaps();
        let tai_s = self.tai_j1900_s();
        let Some(i) = leaps.iter().rposition(|l| tai_s >= l.0 + l.1) else {
            return Err(FfError::invalid(
                "epoch",
                format!("TAI {:?}", self.tai),
                "UTC labels exist only from 1972-01-01 (integer leap seconds)",
            ));
        };
        let dat = leaps[i].1;
        let tai = self.tai.to_tai_duration();
        if let Some(next) = leaps.get(i + 1) {
            let leap_start = next.0 + dat;
            if tai_s >= leap_start {
                // Inside the inserted second: 23:59:60.f of the day before `next`.
                let frac = tai - secs(leap_start);
                let mut c = to_calendar(secs(next.0 - 1.0));
                c.5 = 60;
                c.6 = frac.total_nanoseconds().clamp(0, 999_999_999) as u32;
                return Ok((c, dat));
            }
        }
        Ok((to_calendar(tai - secs(dat)), dat))
    }

    /// Label in `scale`: `YYYY-MM-DDThh:mm:ss.fffffffff` (UTC shows 23:59:60 in a leap second).
    pub fn label(&self, scale: TimeScaleName) -> FfResult<String> {
        let tai = self.tai.to_tai_duration();
        let c = match scale {
            TimeScaleName::Utc => self.utc_parts()?.0,
            TimeScaleName::Tai => to_calendar(tai),
            TimeScaleName::Tt => to_calendar(tai + secs(TT_MINUS_TAI_S)),
            TimeScaleName::Gps => to_calendar(tai - secs(TAI_MINUS_GPS_S)),
            TimeScaleName::Tdb => to_calendar(tai + secs(TT_MINUS_TAI_S + self.tdb_minus_tt_s())),
        };
        Ok(format!(
            "{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:09}",
            c.0, c.1, c.2, c.3, c.4, c.5, c.6
        ))
    }
}

/// Split `YYYY-MM-DDThh:mm:ss[.f…][Z]` into calendar fields (range checks come later).
fn parse_iso_fields(field: &str, text: &str) -> FfResult<Calendar> {
    let bad = || {
        FfError::invalid(
            field,
            format!("{text:?}"),
            "must be an ISO 8601 date-time YYYY-MM-DDThh:mm:ss[.fffffffff][Z]",
        )
    };
    let t = text.trim();
    let t = t.strip_suffix('Z').unwrap_or(t);
    let (date, time) = t.split_once(['T', ' ']).ok_or_else(bad)?;
    let d: Vec<&str> = date.split('-').collect();
    let (hms, frac) = match time.split_once('.') {
        Some((a, b)) => (a, b),
        None => (time, ""),
    };
    let h: Vec<&str> = hms.split(':').collect();
    let digits = |s: &str, n: usize| s.len() == n && s.bytes().all(|b| b.is_ascii_digit());
    if d.len() != 3 || h.len() != 3 || !digits(d[0], 4) || !digits(d[1], 2) || !digits(d[2], 2) {
        return Err(bad());
    }
    if !h.iter().all(|p| digits(p, 2))
        || frac.len() > 9
        || !frac.bytes().all(|b| b.is_ascii_digit())
    {
        return Err(bad());
    }
    if time.contains('.') && frac.is_empty() {
        return Err(bad());
    }
    let ns = if frac.is_empty() {
        0
    } else {
        format!("{frac:0<9}").parse::<u32>().map_err(|_| bad())?
    };
    let p = |s: &str| s.parse::<u8>().map_err(|_| bad());
    Ok((
        d[0].parse().map_err(|_| bad())?,
        p(d[1])?,
        p(d[2])?,
        p(h[0])?,
        p(h[1])?,
        p(h[2])?,
        ns,
    ))
}

/// The simulation epoch: the instant at t_s = 0, with the scale it was written in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimEpoch {
    pub start: Instant,
    pub written_in: TimeScaleName,
}

impl SimEpoch {
    /// From the scenario's `epoch` text and `time_scale` name.
    pub fn parse(epoch: &str, time_scale: &str) -> FfResult<Self> {
        let scale = TimeScaleName::parse("time_scale", time_scale)?;
        Ok(SimEpoch {
            start: Instant::parse_iso("epoch", epoch, scale)?,
            written_in: scale,
        })
    }

    /// The instant `t_s` seconds (TAI/TT-uniform) after the epoch.
    pub fn at(&self, t_s: f64) -> Instant {
        self.start.plus_seconds(t_s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn utc(text: &str) -> Instant {
        Instant::parse_iso("epoch", text, TimeScaleName::Utc).unwrap()
    }

    #[test]
    fn leap_second_2016_follows_bulletin_c_52() {
        // IERS Bulletin C 52: TAI − UTC = 36 s until 2016-12-31T23:59:60, 37 s from 2017-01-01.
        let before = utc("2016-12-31T23:59:59");
        assert_eq!(before.tai_minus_utc_s().unwrap(), 36.0);
        assert_eq!(
            before.plus_seconds(1.0).label(TimeScaleName::Utc).unwrap(),
            "2016-12-31T23:59:60.000000000"
        );
        assert_eq!(
            before.plus_seconds(1.5).label(TimeScaleName::Utc).unwrap(),
            "2016-12-31T23:59:60.500000000"
        );
        let after = before.plus_seconds(2.0);
        assert_eq!(
            after.label(TimeScaleName::Utc).unwrap(),
            "2017-01-01T00:00:00.000000000"
        );
        assert_eq!(after.tai_minus_utc_s().unwrap(), 37.0);
        // 30 s before the leap hifitime 4.3's own conversion already says 37; here it is 36.
        assert_eq!(utc("2016-12-31T23:59:30").tai_minus_utc_s().unwrap(), 36.0);
        // Ten UTC clock seconds across the leap hold eleven SI seconds.
        let dt =
            utc("2017-01-01T00:00:05").tai_j1900_s() - utc("2016-12-31T23:59:55").tai_j1900_s();
        assert_eq!(dt, 11.0);
    }

    #[test]
    fn fixed_offsets_between_tai_tt_and_gps() {
        let i = utc("2017-06-01T00:00:00");
        assert_eq!(
            i.label(TimeScaleName::Tai).unwrap(),
            "2017-06-01T00:00:37.000000000"
        );
        assert_eq!(
            i.label(TimeScaleName::Tt).unwrap(),
            "2017-06-01T00:01:09.184000000"
        );
        // GPS − UTC = 18 s since 2017 (GPS time = UTC at 1980-01-06, 19 s behind TAI).
        assert_eq!(
            i.label(TimeScaleName::Gps).unwrap(),
            "2017-06-01T00:00:18.000000000"
        );
        let g = Instant::parse_iso("epoch", "1980-01-06T00:00:00", TimeScaleName::Gps).unwrap();
        assert_eq!(g, utc("1980-01-06T00:00:00"));
        // J2000.0 is 2000-01-01T12:00:00 TT.
        let j2000 = Instant::parse_iso("epoch", "2000-01-01T12:00:00", TimeScaleName::Tt).unwrap();
        assert_eq!(j2000.tt_j2000_s(), 0.0);
    }

    #[test]
    fn tdb_epochs_round_trip() {
        let i = Instant::parse_iso("epoch", "2021-03-04T05:06:07.125", TimeScaleName::Tdb).unwrap();
        assert_eq!(
            i.label(TimeScaleName::Tdb).unwrap(),
            "2021-03-04T05:06:07.125000000"
        );
        let tt_minus_tai =
            Instant::parse_iso("epoch", "2021-03-04T05:06:07.125", TimeScaleName::Tt).unwrap();
        // |TDB − TT| < 1.7 ms.
        assert!((i.tai_j1900_s() - tt_minus_tai.tai_j1900_s()).abs() < 1.7e-3);
    }

    #[test]
    fn bad_epochs_name_the_key_and_the_rule() {
        for (text, scale, rule) in [
            (
                "2024-02-30T00:00:00",
                TimeScaleName::Utc,
                "real calendar date",
            ),
            (
                "2023-02-29T00:00:00",
                TimeScaleName::Tai,
                "real calendar date",
            ),
            (
                "2024-13-01T00:00:00",
                TimeScaleName::Utc,
                "real calendar date",
            ),
            (
                "2024-01-01T24:00:00",
                TimeScaleName::Utc,
                "real calendar date",
            ),
            (
                "2017-06-30T23:59:60",
                TimeScaleName::Utc,
                "only at a leap second",
            ),
            ("2016-12-31T23:59:60", TimeScaleName::Tai, "only in UTC"),
            ("1970-01-01T00:00:00", TimeScaleName::Utc, "1972-01-01"),
            ("2024-01-01", TimeScaleName::Utc, "ISO 8601"),
            ("2024-01-01T00:00:00.", TimeScaleName::Utc, "ISO 8601"),
            ("2024-1-01T00:00:00", TimeScaleName::Utc, "ISO 8601"),
        ] {
            let e = Instant::parse_iso("epoch", text, scale)
                .unwrap_err()
                .to_string();
            assert!(
                e.starts_with("epoch = ") && e.contains(text) && e.contains(rule),
                "{text}: {e}"
            );
        }
        let e = SimEpoch::parse("2024-01-01T00:00:00", "UT1")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("time_scale") && e.contains("UTC, TAI, TT, GPS, TDB"),
            "{e}"
        );
    }
}
