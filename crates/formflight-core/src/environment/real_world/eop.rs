//! Earth orientation parameters (EOP) from an IERS `finals` file (finals2000A.all /
//! finals2000A.data, the IERS Rapid Service Bulletin A columns), interpolated linearly in TAI.
//!
//! Without a file every parameter is zero: polar motion off, UT1 = UTC, no celestial-pole
//! offsets. That default is exact for the model's shape but mis-orients the Earth by up to
//! 0.9 s of UT1 (≈ 400 m at the equator) and ~0.5″ of polar motion (≈ 15 m at the surface).

use super::time_scales::{tai_minus_utc_at_tai_j1900_s, Instant, TimeScaleName, DAY_S, MJD_J1900};
use crate::error::{FfError, FfResult};
use std::path::Path;

const ARCSEC_RAD: f64 = std::f64::consts::PI / (180.0 * 3600.0);
const MAS_RAD: f64 = ARCSEC_RAD / 1000.0;

/// EOP at one instant, SI units.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EopValues {
    /// Polar motion x_p, y_p [rad].
    pub xp_rad: f64,
    pub yp_rad: f64,
    /// UT1 − TAI [s] (continuous across leap seconds, unlike UT1 − UTC).
    pub ut1_minus_tai_s: f64,
    /// Excess length of day [s].
    pub lod_s: f64,
    /// Celestial pole offsets dX, dY with respect to IAU 2006/2000A [rad].
    pub dx_rad: f64,
    pub dy_rad: f64,
}

/// Daily EOP rows keyed by MJD (TAI).
#[derive(Clone, Debug, PartialEq)]
pub struct EopTable {
    /// Where the rows came from (a file path, or "zeros").
    pub source: String,
    rows: Vec<(f64, EopValues)>,
}

/// Columns (1-based, inclusive) of IERS finals2000A, Bulletin A part.
fn col(line: &str, first: usize, last: usize) -> &str {
    let end = last.min(line.len());
    if first > end {
        return "";
    }
    line.get(first - 1..end).unwrap_or("").trim()
}

impl EopTable {
    /// The documented default: every parameter zero at every epoch.
    pub fn zeros() -> Self {
        EopTable {
            source: "zeros".into(),
            rows: Vec::new(),
        }
    }

    /// Read an IERS finals file. Errors name `eop_file`, the path and the line.
    pub fn from_finals_file(path: &Path) -> FfResult<Self> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| {
            FfError::invalid(
                "eop_file",
                format!("{name:?}"),
                &format!("cannot be read ({e}); give an IERS finals2000A file"),
            )
        })?;
        Self::from_finals_text(&name, &text)
    }

    /// Parse finals text; `name` labels errors.
    pub fn from_finals_text(name: &str, text: &str) -> FfResult<Self> {
        let err = |line_no: usize, what: &str| {
            FfError::invalid("eop_file", format!("{name:?} line {line_no}"), what)
        };
        let mut rows: Vec<(f64, EopValues)> = Vec::new();
        let mut ended_at: Option<usize> = None;
        for (k, line) in text.lines().enumerate() {
            let n = k + 1;
            if line.trim().is_empty() {
                continue;
            }
            // Rows past the last prediction carry only a date; a row cut short is an error.
            if col(line, 17, 17).is_empty() {
                ended_at.get_or_insert(n);
                continue;
            }
            if line.len() < 68 {
                return Err(err(n, &format!("is truncated ({} columns; a finals row needs at least 68 for x_p, y_p, UT1-UTC)", line.len())));
            }
            if col(line, 58, 58).is_empty() {
                ended_at.get_or_insert(n);
                continue;
            }
            if let Some(e) = ended_at {
                return Err(err(n, &format!("has values after line {e} had none; a finals file holds one unbroken run of daily rows")));
            }
            let num = |first: usize, last: usize, what: &str, optional: bool| -> FfResult<f64> {
                let s = col(line, first, last);
                if s.is_empty() && optional {
                    return Ok(0.0);
                }
                s.parse::<f64>()
                    .ok()
                    .filter(|v| v.is_finite())
                    .ok_or_else(|| {
                        err(
                            n,
                            &format!("columns {first}-{last} ({what}) = {s:?}: must be a number"),
                        )
                    })
            };
            let mjd_utc = num(8, 15, "MJD", false)?;
            let xp = num(19, 27, "PM-x arcsec", false)?;
            let yp = num(38, 46, "PM-y arcsec", false)?;
            let ut1_utc = num(59, 68, "UT1-UTC s", false)?;
            let lod_ms = num(80, 86, "LOD ms", true)?;
            let dx_mas = num(98, 106, "dX mas", true)?;
            let dy_mas = num(117, 125, "dY mas", true)?;
            let dat = tai_minus_utc_at_mjd(mjd_utc).map_err(|_| {
                err(
                    n,
                    &format!("MJD {mjd_utc} is before 1972 (UTC with integer leap seconds)"),
                )
            })?;
            if let Some(&(prev, _)) = rows.last() {
                let step = mjd_utc + dat / DAY_S - prev;
                if (step - 1.0).abs() > 2.0 / DAY_S {
                    return Err(err(n, &format!("MJD {mjd_utc} does not follow the previous row by one day; rows must be daily and in order")));
                }
            }
            rows.push((
                mjd_utc + dat / DAY_S,
                EopValues {
                    xp_rad: xp * ARCSEC_RAD,
                    yp_rad: yp * ARCSEC_RAD,
                    ut1_minus_tai_s: ut1_utc - dat,
                    lod_s: lod_ms * 1e-3,
                    dx_rad: dx_mas * MAS_RAD,
                    dy_rad: dy_mas * MAS_RAD,
                },
            ));
        }
        if rows.len() < 2 {
            return Err(FfError::invalid("eop_file", format!("{name:?}"), "holds fewer than two daily rows with polar motion and UT1-UTC; give an IERS finals2000A file"));
        }
        Ok(EopTable {
            source: name.to_string(),
            rows,
        })
    }

    /// The covered span as MJD (TAI); `None` for the all-zero default.
    pub fn span_mjd_tai(&self) -> Option<(f64, f64)> {
        Some((self.rows.first()?.0, self.rows.last()?.0))
    }

    /// Refuse a run whose instants fall outside the table.
    pub fn check_covers(&self, first: &Instant, last: &Instant) -> FfResult<()> {
        let Some((a, b)) = self.span_mjd_tai() else {
            return Ok(());
        };
        for (what, i) in [("start", first), ("end", last)] {
            let m = i.mjd_tai();
            if m < a || m > b {
                return Err(FfError::invalid(
                    "epoch",
                    format!(
                        "run {what} {} UTC (MJD {m:.3} TAI)",
                        i.label(TimeScaleName::Utc).unwrap_or_default()
                    ),
                    &format!(
                        "must lie inside eop_file {:?}, which covers MJD {a:.3} to {b:.3} (TAI)",
                        self.source
                    ),
                ));
            }
        }
        Ok(())
    }

    /// EOP at an instant. The default table gives zeros with UT1 = UTC (so UT1 − TAI =
    /// −(TAI − UTC); before 1972, UT1 = TAI).
    pub fn at(&self, i: &Instant) -> EopValues {
        self.at_tai_j1900_s(i.tai_j1900_s())
    }

    /// EOP at `tai_s`, TAI seconds since 1900-01-01 TAI (the form the provider's hot path has).
    pub fn at_tai_j1900_s(&self, tai_s: f64) -> EopValues {
        if self.rows.is_empty() {
            let dat = tai_minus_utc_at_tai_j1900_s(tai_s).unwrap_or(0.0);
            return EopValues {
                ut1_minus_tai_s: -dat,
                ..Default::default()
            };
        }
        self.at_mjd_tai(MJD_J1900 + tai_s / DAY_S)
    }

    /// Linear interpolation of the table at `mjd_tai`. Outside the table the end row is held
    /// (callers check coverage first with `check_covers`). Zeros for the default table.
    pub fn at_mjd_tai(&self, mjd_tai: f64) -> EopValues {
        let r = &self.rows;
        if r.is_empty() {
            return EopValues::default();
        }
        if mjd_tai <= r[0].0 {
            return r[0].1;
        }
        if mjd_tai >= r[r.len() - 1].0 {
            return r[r.len() - 1].1;
        }
        let i = r.partition_point(|row| row.0 <= mjd_tai) - 1;
        let (t0, a) = r[i];
        let (t1, b) = r[i + 1];
        let w = (mjd_tai - t0) / (t1 - t0);
        let l = |x: f64, y: f64| x + w * (y - x);
        EopValues {
            xp_rad: l(a.xp_rad, b.xp_rad),
            yp_rad: l(a.yp_rad, b.yp_rad),
            ut1_minus_tai_s: l(a.ut1_minus_tai_s, b.ut1_minus_tai_s),
            lod_s: l(a.lod_s, b.lod_s),
            dx_rad: l(a.dx_rad, b.dx_rad),
            dy_rad: l(a.dy_rad, b.dy_rad),
        }
    }
}

/// TAI − UTC [s] at 0h UTC of an integer MJD (UTC).
fn tai_minus_utc_at_mjd(mjd_utc: f64) -> FfResult<f64> {
    let count = hifitime::Duration::from_seconds((mjd_utc - MJD_J1900) * DAY_S);
    let c = hifitime::Epoch::from_tai_duration(count).to_gregorian_tai();
    Instant::from_calendar("eop_file", "MJD", c, TimeScaleName::Utc)?.tai_minus_utc_s()
}

#[cfg(test)]
mod tests {
    use super::*;

    const ROWS: &str = "\
161230 57752.00 I  0.082883 0.000052  0.263539 0.000038  I-0.4069180 0.0000079  0.8286 0.0056  I     0.022    0.119    -0.155
161231 57753.00 I  0.081400 0.000052  0.263094 0.000039  I-0.4077601 0.0000078  0.8842 0.0055  I     0.025    0.119    -0.169
17 1 1 57754.00 I  0.080504 0.000028  0.263145 0.000028  I 0.5912821 0.0000077  1.0342 0.0050  I     0.012    0.119    -0.168
";

    fn table() -> EopTable {
        EopTable::from_finals_text("rows", ROWS).unwrap()
    }

    #[test]
    fn ut1_minus_tai_is_continuous_across_the_leap_second() {
        let t = table();
        // UT1 − UTC jumps by +1 s at the leap; UT1 − TAI does not: −0.4077601 − 36 and
        // 0.5912821 − 37 differ only by the day's LOD-driven drift (≈ 1 ms).
        let i = Instant::parse_iso("epoch", "2016-12-31T12:00:00", TimeScaleName::Utc).unwrap();
        let v = t.at(&i);
        // Rows sit at 0h UTC = 00:00:36 and 00:00:37 TAI, so noon UTC is 43 200 s into a
        // 86 401 s interval.
        let w = 43_200.0 / 86_401.0;
        let lerp = |a: f64, b: f64| a + w * (b - a);
        let expect = lerp(-0.4077601 - 36.0, 0.5912821 - 37.0);
        assert!(
            (v.ut1_minus_tai_s - expect).abs() < 1e-12,
            "{}",
            v.ut1_minus_tai_s
        );
        assert!((v.xp_rad / ARCSEC_RAD - lerp(0.081400, 0.080504)).abs() < 1e-12);
        assert!((v.dy_rad / MAS_RAD - lerp(-0.169, -0.168)).abs() < 1e-12);
    }

    #[test]
    fn default_is_zero_with_ut1_equal_to_utc() {
        let i = Instant::parse_iso("epoch", "2010-01-01T00:00:00", TimeScaleName::Utc).unwrap();
        let v = EopTable::zeros().at(&i);
        assert_eq!(
            v,
            EopValues {
                ut1_minus_tai_s: -34.0,
                ..Default::default()
            }
        );
    }

    #[test]
    fn bad_files_are_refused_naming_file_and_line() {
        let missing = EopTable::from_finals_file(Path::new("/nonexistent/finals2000A.all"))
            .unwrap_err()
            .to_string();
        assert!(
            missing.starts_with("eop_file = \"/nonexistent/finals2000A.all\"")
                && missing.contains("cannot be read"),
            "{missing}"
        );
        let lines: Vec<&str> = ROWS.lines().collect();
        let truncated = format!("{}\n{}\n", lines[0], &lines[1][..50]);
        let e = EopTable::from_finals_text("f.txt", &truncated)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("\"f.txt\" line 2") && e.contains("truncated"),
            "{e}"
        );
        let gap = format!("{}\n{}\n", lines[0], lines[2]);
        let e = EopTable::from_finals_text("f.txt", &gap)
            .unwrap_err()
            .to_string();
        assert!(e.contains("line 2") && e.contains("daily"), "{e}");
        let garbled = lines[1].replace("0.081400", "0.08x400");
        let e = EopTable::from_finals_text("f.txt", &format!("{}\n{garbled}\n", lines[0]))
            .unwrap_err()
            .to_string();
        assert!(e.contains("columns 19-27") && e.contains("0.08x400"), "{e}");
        let e = EopTable::from_finals_text("f.txt", "")
            .unwrap_err()
            .to_string();
        assert!(e.contains("fewer than two daily rows"), "{e}");
    }

    #[test]
    fn epochs_outside_the_table_are_refused() {
        let t = table();
        let a = Instant::parse_iso("epoch", "2016-12-30T06:00:00", TimeScaleName::Utc).unwrap();
        let b = Instant::parse_iso("epoch", "2017-01-02T00:00:00", TimeScaleName::Utc).unwrap();
        let e = t.check_covers(&a, &b).unwrap_err().to_string();
        assert!(
            e.starts_with("epoch = run end 2017-01-02T00:00:00") && e.contains("eop_file \"rows\""),
            "{e}"
        );
        assert!(t.check_covers(&a, &a.plus_seconds(3600.0)).is_ok());
    }
}
