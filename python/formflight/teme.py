"""TLE states: SGP4 (the `sgp4` package) in TEME, rotated to GCRF.

TEME's z axis is the true pole of date and its x axis the mean equinox measured along the
true equator (GMST instead of GAST). So ``r_GCRF = PN^T R3(-Eq) r_TEME``, with PN the
bias-precession-nutation matrix (IAU 2006/2000A, GCRS -> true equator and equinox of date)
and Eq the angle from the true equinox to TEME's x axis, GAST - GMST (Vallado, Crawford, Hujsak & Kelso 2006, "Revisiting
Spacetrack Report #3", AIAA 2006-6753, section on TEME). The rotation changes slowly enough
(precession, ~1e-11 rad/s) that velocities take the same matrix. UT1 does not enter."""

from __future__ import annotations

from datetime import datetime

import numpy as np

_EXTRA = "pip install 'formflight[tle]'"


def _erfa():
    try:
        import erfa
    except ImportError:
        raise ValueError(f"chief.tle: TLE starts need the pyerfa package ({_EXTRA})") from None
    return erfa


def _utc_parts(epoch_utc) -> tuple[int, int, int, int, int, float]:
    from formflight.io.epochs import parse_epoch

    dt = parse_epoch(epoch_utc).astype("datetime64[us]").astype(datetime)
    return dt.year, dt.month, dt.day, dt.hour, dt.minute, dt.second + dt.microsecond * 1e-6


def julian_utc(epoch_utc) -> tuple[float, float]:
    """Two-part Julian date (UTC) of an ISO 8601 UTC epoch.

    Parameters
    ----------
    epoch_utc : str or datetime.datetime
        The epoch, UTC.

    Returns
    -------
    tuple of (float, float)
        The two parts of the Julian date (their sum is the date).
    """
    return _erfa().dtf2d("UTC", *_utc_parts(epoch_utc))


def gcrf_from_teme_matrix(epoch_utc) -> np.ndarray:
    """The rotation that takes TEME vectors to GCRF.

    Parameters
    ----------
    epoch_utc : str or datetime.datetime
        The epoch, UTC.

    Returns
    -------
    numpy.ndarray
        Rotation matrix, shape (3, 3).
    """
    erfa = _erfa()
    u1, u2 = julian_utc(epoch_utc)
    a1, a2 = erfa.utctai(u1, u2)
    t1, t2 = erfa.taitt(a1, a2)
    pn = erfa.pnm06a(t1, t2)  # GCRS -> true of date
    # Angle from the true equinox to TEME's x axis along the true equator: GAST (IAU 2006/
    # 2000A) - GMST (IAU 1982, the one SGP4 uses). Both advance with UT1 at the same rate,
    # so UT1 = UTC (|UT1 - UTC| < 0.9 s) changes their difference by < 1e-12 rad.
    ee = erfa.gst06a(u1, u2, t1, t2) - erfa.gmst82(u1, u2)
    ee = (ee + np.pi) % (2 * np.pi) - np.pi
    c, s = np.cos(ee), np.sin(ee)
    r3_minus_ee = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])  # TEME -> true of date
    return pn.T @ r3_minus_ee


def tle_epoch_utc(line1: str, line2: str) -> str:
    """The epoch of a TLE.

    Parameters
    ----------
    line1 : str
        First line of the TLE.
    line2 : str
        Second line of the TLE.

    Returns
    -------
    str
        ISO 8601 UTC with microseconds.
    """
    sat = _satrec(line1, line2)
    iy, im, iday, hmsf = _erfa().d2dtf("UTC", 6, sat.jdsatepoch, sat.jdsatepochF)
    hh, mm, ss, frac = (int(v) for v in hmsf)
    return f"{int(iy):04d}-{int(im):02d}-{int(iday):02d}T{hh:02d}:{mm:02d}:{ss:02d}.{frac:06d}"


def _sgp4_api():
    try:
        from sgp4 import api
    except ImportError:
        raise ValueError(f"chief.tle: TLE starts need the sgp4 package ({_EXTRA})") from None
    return api


def _satrec(line1: str, line2: str):
    api = _sgp4_api()
    try:
        return api.Satrec.twoline2rv(line1, line2)
    except (ValueError, IndexError) as exc:
        raise ValueError(f"chief.tle: the lines do not parse as a TLE ({exc})") from None


def tle_checksum_ok(line: str) -> bool:
    """Whether a TLE line's modulo-10 checksum (column 69) holds.

    Digits count their value and '-' counts 1.

    Parameters
    ----------
    line : str
        One TLE line, 69 characters.

    Returns
    -------
    bool
        True when the checksum matches.

    Examples
    --------
    >>> from formflight.teme import tle_checksum_ok
    >>> tle_checksum_ok("1 25544U 98067A   08264.51782528 -.00002182  00000-0 -11606-4 0  2927")
    True
    """
    if len(line) != 69 or not line[68].isdigit():
        return False
    total = sum(int(ch) if ch.isdigit() else (1 if ch == "-" else 0) for ch in line[:68])
    return total % 10 == int(line[68])


def tle_state_teme(line1: str, line2: str, epoch_utc) -> np.ndarray:
    """SGP4 state in TEME at an epoch.

    Parameters
    ----------
    line1 : str
        First line of the TLE.
    line2 : str
        Second line of the TLE.
    epoch_utc : str or datetime.datetime
        The epoch, UTC.

    Returns
    -------
    numpy.ndarray
        TEME state, shape (6,) [m, m/s].

    Raises
    ------
    ValueError
        SGP4 fails at that epoch (naming ``chief.tle``).
    """
    sat = _satrec(line1, line2)
    jd, fr = julian_utc(epoch_utc)
    err, r_km, v_km_s = sat.sgp4(jd, fr)
    if err != 0:
        from sgp4.api import SGP4_ERRORS

        raise ValueError(f"chief.tle: SGP4 fails at epoch_utc = {str(epoch_utc)!r} "
                         f"({SGP4_ERRORS.get(err, err)}); allowed: an epoch near the TLE's")
    return np.concatenate([np.asarray(r_km) * 1e3, np.asarray(v_km_s) * 1e3])


def tle_state_gcrf(line1: str, line2: str, epoch_utc) -> np.ndarray:
    """SGP4 state (6,) [m, m/s] at `epoch_utc`, in GCRF.

    Parameters
    ----------
    line1, line2 : str
        The two 69-character lines of the TLE.
    epoch_utc : str
        ISO 8601 UTC time to evaluate SGP4 at.

    Returns
    -------
    numpy.ndarray, shape (6,)
        Position [m] and velocity [m/s] in GCRF.

    Examples
    --------
    >>> l1 = "1 25544U 98067A   19343.69339541  .00001764  00000-0  38792-4 0  9991"
    >>> l2 = "2 25544  51.6439 211.2001 0007417  17.6667  85.6398 15.50103472202482"
    >>> x = tle_state_gcrf(l1, l2, "2019-12-09T16:38:29.363")
    >>> 6.7e6 < float(np.linalg.norm(x[:3])) < 6.9e6
    True
    """
    teme = tle_state_teme(line1, line2, epoch_utc)
    m = gcrf_from_teme_matrix(epoch_utc)
    return np.concatenate([m @ teme[:3], m @ teme[3:]])
