"""Absolute epochs of result samples: the one place where the scenario epoch and `t_s`
become time labels (OEM epochs, Parquet timestamp and TAI columns).

`t_s` counts elapsed SI seconds from the scenario epoch. The UTC labels here are the epoch
plus `t_s` on the calendar, so a run that spans a leap second is labelled one second late
after it; the TAI seconds use TAI - UTC at the scenario epoch (IERS Bulletin C), which is
right for any run that does not cross a leap second."""

from __future__ import annotations

from datetime import UTC, datetime

import numpy as np

# TAI - UTC [s] from each date on (IERS Bulletin C; the last leap second was 2016-12-31).
_TAI_MINUS_UTC = (
    ("1972-01-01", 10), ("1972-07-01", 11), ("1973-01-01", 12), ("1974-01-01", 13), ("1975-01-01", 14),
    ("1976-01-01", 15), ("1977-01-01", 16), ("1978-01-01", 17), ("1979-01-01", 18), ("1980-01-01", 19),
    ("1981-07-01", 20), ("1982-07-01", 21), ("1983-07-01", 22), ("1985-07-01", 23), ("1988-01-01", 24),
    ("1990-01-01", 25), ("1991-01-01", 26), ("1992-07-01", 27), ("1993-07-01", 28), ("1994-07-01", 29),
    ("1996-01-01", 30), ("1997-07-01", 31), ("1999-01-01", 32), ("2006-01-01", 33), ("2009-01-01", 34),
    ("2012-07-01", 35), ("2015-07-01", 36), ("2017-01-01", 37),
)
# TAI seconds count from 1958-01-01T00:00:00 TAI, the origin of TAI.
_TAI_ORIGIN = np.datetime64("1958-01-01T00:00:00", "ns")


def parse_epoch(epoch_utc: str | datetime) -> np.datetime64:
    """The scenario epoch as a UTC datetime64[ns].

    Parameters
    ----------
    epoch_utc : str or datetime
        ISO 8601 (``YYYY-MM-DDThh:mm:ss[.fff][Z]`` or with an offset), or an aware or naive
        (taken as UTC) datetime.

    Returns
    -------
    numpy.datetime64
        The epoch in UTC, nanosecond resolution.
    """
    if isinstance(epoch_utc, datetime):
        dt = epoch_utc
    else:
        text = str(epoch_utc).strip()
        text = text[:-1] + "+00:00" if text.endswith("Z") else text
        try:
            dt = datetime.fromisoformat(text)
        except ValueError:
            raise ValueError(f"epoch_utc = {epoch_utc!r}: allowed: an ISO 8601 UTC time, "
                             "YYYY-MM-DDThh:mm:ss[.fff][Z]") from None
    if dt.tzinfo is not None:
        dt = dt.astimezone(UTC).replace(tzinfo=None)
    return np.datetime64(dt.isoformat(), "ns")


def utc_datetime64(epoch_utc: str | datetime, t_s: np.ndarray) -> np.ndarray:
    """UTC labels of the samples `t_s` [s] after `epoch_utc`, datetime64[ns], shape of `t_s`."""
    t = np.asarray(t_s, dtype=float)
    if not np.all(np.isfinite(t)):
        raise ValueError("t_s: holds NaN or infinite times; allowed: finite seconds from the epoch")
    return parse_epoch(epoch_utc) + np.round(t * 1e9).astype("int64").astype("timedelta64[ns]")


def utc_iso(epoch_utc: str | datetime, t_s: np.ndarray) -> list[str]:
    """UTC labels ``YYYY-MM-DDThh:mm:ss.fffffffff`` (nanoseconds: a microsecond label would
    move a LEO state by several millimetres, 7.5 km/s x 1 us)."""
    return list(np.datetime_as_string(utc_datetime64(epoch_utc, np.atleast_1d(t_s)), unit="ns"))


def tai_minus_utc_s(epoch_utc: str | datetime) -> int:
    """TAI - UTC [s] at `epoch_utc` (from 1972 on; earlier epochs are refused)."""
    day = parse_epoch(epoch_utc).astype("datetime64[D]")
    offset = None
    for start, value in _TAI_MINUS_UTC:
        if day >= np.datetime64(start, "D"):
            offset = value
    if offset is None:
        raise ValueError(f"epoch_utc = {epoch_utc!r}: allowed: 1972-01-01 or later (integral leap seconds)")
    return offset


def tai_seconds(epoch_utc: str | datetime, t_s: np.ndarray) -> np.ndarray:
    """Seconds of TAI since 1958-01-01T00:00:00 TAI of the samples `t_s` [s] after `epoch_utc`."""
    epoch = parse_epoch(epoch_utc)
    start_s = (epoch - _TAI_ORIGIN).astype("int64") * 1e-9 + tai_minus_utc_s(epoch_utc)
    return start_s + np.asarray(t_s, dtype=float)


__all__ = ["parse_epoch", "utc_datetime64", "utc_iso", "tai_minus_utc_s", "tai_seconds"]
