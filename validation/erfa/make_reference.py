"""Reference Earth orientation, time scales, Sun and Moon from ERFA (pyerfa), for the Rust
tests in crates/formflight-core/src/environment/real_world/validation_erfa.rs.

Run: python validation/erfa/make_reference.py   (needs pyerfa; writes erfa_reference.csv)

Each row is one UTC instant. Rows with eop=finals use the IERS finals2000A excerpt in this
folder, interpolated linearly in TAI (x_p, y_p, UT1-TAI, dX, dY), the scheme formflight
documents; rows with eop=zeros use all-zero EOP (formflight's default). The rotation is
built the IERS 2010 / SOFA CIO way from ERFA's own routines:
    GCRS->ITRS = POM00(xp, yp, SP00) . R3(ERA00(UT1)) . C2IXYS(X + dX, Y + dY, s),
    X, Y, s = XYS06A(TT).
Time: UTC -> TAI (erfa.utctai, ERFA's leap-second table), TAI -> TT (erfa.taitt),
TDB = TT + erfa.dtdb (geocentre). Sun: minus the heliocentric Earth of erfa.epv00(TDB);
Moon: erfa.moon98(TDB). Positions in metres (1 au = 149 597 870 700 m).
"""

from __future__ import annotations

import csv
from pathlib import Path

import erfa
import numpy as np

HERE = Path(__file__).resolve().parent
FINALS = HERE / "finals2000A_2016-06_2017-06.txt"
AU_M = 149_597_870_700.0
ARCSEC = np.pi / (180 * 3600)

INSTANTS = [
    ("2016-06-15T00:00:00", "finals"),
    ("2016-09-01T12:34:56.789", "finals"),
    ("2016-12-31T23:59:59", "finals"),
    ("2016-12-31T23:59:60", "finals"),
    ("2016-12-31T23:59:60.5", "finals"),
    ("2017-01-01T00:00:00", "finals"),
    ("2017-01-01T00:00:00.5", "finals"),
    ("2017-03-20T10:29:00", "finals"),
    ("2017-06-28T18:00:00", "finals"),
    ("1995-03-01T00:00:00", "zeros"),
    ("2010-01-01T00:00:00", "zeros"),
    ("2024-02-29T06:00:00", "zeros"),
    ("2050-07-01T00:00:00", "zeros"),
]


def parse_utc(text: str):
    date, time = text.split("T")
    y, mo, d = (int(v) for v in date.split("-"))
    h, mi, s = time.split(":")
    return y, mo, d, int(h), int(mi), float(s)


def read_finals(path: Path):
    """(MJD TAI, xp rad, yp rad, UT1-TAI s, dX rad, dY rad) per row, columns of finals2000A."""
    rows = []
    for line in path.read_text().splitlines():
        mjd = float(line[7:15])
        y, mo, d, _ = erfa.jd2cal(2400000.5, mjd)
        dat = erfa.dat(y, mo, d, 0.0)
        xp = float(line[18:27]) * ARCSEC
        yp = float(line[37:46]) * ARCSEC
        ut1_utc = float(line[58:68])
        dx = float(line[97:106] or 0) * ARCSEC / 1000
        dy = float(line[116:125] or 0) * ARCSEC / 1000
        rows.append((mjd + dat / 86400.0, xp, yp, ut1_utc - dat, dx, dy))
    return np.array(rows)


def main() -> None:
    table = read_finals(FINALS)
    out = []
    for text, eop in INSTANTS:
        u1, u2 = erfa.dtf2d("UTC", *parse_utc(text))
        a1, a2 = erfa.utctai(u1, u2)
        t1, t2 = erfa.taitt(a1, a2)
        # TAI - UTC at this instant: inside 23:59:60 ERFA's dat still gives the old value.
        y, mo, d, fd = erfa.jd2cal(u1, u2)
        dat = erfa.dat(y, mo, d, fd)
        mjd_tai = (a1 - 2400000.5) + a2
        if eop == "finals":
            xp, yp, ut1_tai, dx, dy = (np.interp(mjd_tai, table[:, 0], table[:, k]) for k in range(1, 6))
        else:
            xp = yp = dx = dy = 0.0
            ut1_tai = -dat
        # UT1 = TAI + (UT1 - TAI), as a two-part JD.
        b1, b2 = a1, a2 + ut1_tai / 86400.0
        x, yc, s = erfa.xys06a(t1, t2)
        rc2i = erfa.c2ixys(x + dx, yc + dy, s)
        era = erfa.era00(b1, b2)
        rpom = erfa.pom00(xp, yp, erfa.sp00(t1, t2))
        rc2t = erfa.c2tcio(rc2i, era, rpom)
        # Geocentric TDB - TT (ut argument only matters for topocentric terms).
        d1, d2 = t1, t2 + erfa.dtdb(t1, t2, 0.0, 0.0, 0.0, 0.0) / 86400.0
        pvh, _pvb = erfa.epv00(d1, d2)
        sun = -np.asarray(pvh["p"] if pvh.dtype.names else pvh[0]) * AU_M
        moon_pv = erfa.moon98(d1, d2)
        moon = np.asarray(moon_pv["p"] if moon_pv.dtype.names else moon_pv[0]) * AU_M
        tt_days_j2000 = (t1 - 2451545.0) + t2
        out.append([text, eop, f"{dat:.1f}", f"{tt_days_j2000:.15f}", f"{d2 - t2:.17e}"]
                   + [f"{v:.17e}" for v in np.asarray(rc2t).ravel()]
                   + [f"{v:.6f}" for v in sun] + [f"{v:.6f}" for v in moon])
    header = (["utc", "eop", "tai_minus_utc_s", "tt_days_since_j2000", "tdb_minus_tt_days"]
              + [f"itrf_from_gcrf_{i}{j}" for i in range(3) for j in range(3)]
              + ["sun_x_m", "sun_y_m", "sun_z_m", "moon_x_m", "moon_y_m", "moon_z_m"])
    with open(HERE / "erfa_reference.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(out)
    print(f"wrote {len(out)} rows with pyerfa {erfa.__version__} (ERFA {erfa.version.erfa_version})")


if __name__ == "__main__":
    main()
