"""Absolute time for formflight runs: a scenario epoch (text in UTC, TAI, TT, GPS or TDB) plus
`t_s`, the seconds of uniform (TAI/TT) time since that epoch, placed on a clock.

UTC labels follow the IERS leap-second table (hifitime's, last entry 2017-01-01,
TAI - UTC = 37 s): the inserted second is labelled 23:59:60, so a state recorded at
t_s after the epoch sits at the right UTC even across a leap second. The work is done in the
Rust core (`formflight._core`), which the simulation uses too.
"""

from __future__ import annotations

from collections.abc import Sequence
from datetime import UTC, date, datetime

import numpy as np

from formflight import _core

TIME_SCALES = ("UTC", "TAI", "TT", "GPS", "TDB")


def epoch_text(value: str | datetime) -> str:
    """An epoch as the ISO text the core reads.

    Parameters
    ----------
    value : str or datetime.datetime
        Text, or a datetime (e.g. a TOML datetime): one with a UTC offset is converted to
        UTC, one without is taken as written.

    Returns
    -------
    str
        ISO 8601 text without offset.

    Raises
    ------
    ValueError
        A date without a time, or not a date-time at all.
    """
    if isinstance(value, datetime):
        if value.tzinfo is not None:
            value = value.astimezone(UTC).replace(tzinfo=None)
        return value.isoformat(timespec="microseconds" if value.microsecond else "seconds")
    if isinstance(value, date) or not isinstance(value, str):
        raise ValueError(f"epoch = {value!r}: must be a date-time (YYYY-MM-DDThh:mm:ss[.f]) as a TOML datetime or string")
    return value


def check_epoch(epoch: str | datetime, time_scale: str = "UTC") -> float:
    """Check that an epoch is a real instant; its TT seconds since J2000.0.

    Parameters
    ----------
    epoch : str or datetime.datetime
        The scenario epoch, ISO 8601 text or a datetime (one with a UTC offset is converted
        to UTC).
    time_scale : {"UTC", "TAI", "TT", "GPS", "TDB"}
        Scale the epoch is written in.

    Returns
    -------
    float
        TT seconds since J2000.0 [s].

    Raises
    ------
    ValueError
        Not a real instant (e.g. 2024-02-30, or 23:59:60 outside a leap second), naming
        `epoch` or `time_scale`.
    """
    return _core.epoch_tt_j2000_s(epoch_text(epoch), time_scale)


def time_labels(epoch: str | datetime, time_scale: str, t_s: Sequence[float] | np.ndarray,
                label_scale: str = "UTC") -> list[str]:
    """Labels of epoch + t_s in a chosen time scale.

    Parameters
    ----------
    epoch : str or datetime.datetime
        The scenario epoch, ISO 8601 text or a datetime (one with a UTC offset is converted
        to UTC).
    time_scale : {"UTC", "TAI", "TT", "GPS", "TDB"}
        Scale the epoch is written in.
    t_s : sequence of float or numpy.ndarray
        Seconds after the epoch [s] (TAI seconds), shape (N,).
    label_scale : {"UTC", "TAI", "TT", "GPS", "TDB"}
        Scale of the labels.

    Returns
    -------
    list of str
        ``YYYY-MM-DDThh:mm:ss.fffffffff`` per time.
    """
    t = np.ascontiguousarray(np.atleast_1d(np.asarray(t_s, dtype=float)))
    return _core.time_labels(epoch_text(epoch), time_scale, t, label_scale)


def utc_labels(epoch: str | datetime, time_scale: str, t_s) -> list[str]:
    """UTC labels (23:59:60 inside a leap second) of epoch + t_s.

    Parameters
    ----------
    epoch : str or datetime.datetime
        The scenario epoch, ISO 8601 text or a datetime (one with a UTC offset is converted
        to UTC).
    time_scale : {"UTC", "TAI", "TT", "GPS", "TDB"}
        Scale the epoch is written in.
    t_s : float or array_like
        Seconds after the epoch [s] (TAI seconds), scalar or shape (N,).

    Returns
    -------
    list of str
        ``YYYY-MM-DDThh:mm:ss.fffffffff`` per time.
    """
    return time_labels(epoch, time_scale, t_s, "UTC")


def tai_labels(epoch: str | datetime, time_scale: str, t_s) -> list[str]:
    """TAI labels (a uniform clock, no leap seconds) of epoch + t_s.

    Parameters
    ----------
    epoch : str or datetime.datetime
        The scenario epoch, ISO 8601 text or a datetime (one with a UTC offset is converted
        to UTC).
    time_scale : {"UTC", "TAI", "TT", "GPS", "TDB"}
        Scale the epoch is written in.
    t_s : float or array_like
        Seconds after the epoch [s] (TAI seconds), scalar or shape (N,).

    Returns
    -------
    list of str
        ``YYYY-MM-DDThh:mm:ss.fffffffff`` per time.
    """
    return time_labels(epoch, time_scale, t_s, "TAI")


def environment(epoch: str | datetime, time_scale: str, t_s, eop_file: str | None = None) -> dict[str, np.ndarray]:
    """Earth orientation and the Sun and Moon at epoch + t_s, from the core's real-world provider.

    Parameters
    ----------
    epoch : str or datetime.datetime
        The scenario epoch, ISO 8601 text or a datetime (one with a UTC offset is converted
        to UTC).
    time_scale : {"UTC", "TAI", "TT", "GPS", "TDB"}
        Scale the epoch is written in.
    t_s : float or array_like
        Seconds after the epoch [s], >= 0, scalar or shape (N,).
    eop_file : str, optional
        An IERS finals2000A file (default: zero EOP, UT1 = UTC).

    Returns
    -------
    dict of str to numpy.ndarray
        ``itrf_from_gcrf`` (N, 3, 3), ``earth_rate_itrf_rad_s``, ``sun_pos_gcrf_m`` and
        ``moon_pos_gcrf_m`` (N, 3).
    """
    t = np.ascontiguousarray(np.atleast_1d(np.asarray(t_s, dtype=float)))
    return _core.environment_samples(epoch_text(epoch), time_scale, t, eop_file)


def seconds_between_utc(a: str, b: str) -> float:
    """SI seconds between two UTC labels, leap seconds counted.

    Parameters
    ----------
    a : str
        Start, UTC.
    b : str
        End, UTC.

    Returns
    -------
    float
        b - a [s].

    Examples
    --------
    >>> from formflight.timescales import seconds_between_utc
    >>> seconds_between_utc("2016-12-31T23:59:59", "2017-01-01T00:00:00")  # a leap second
    2.0
    """
    return check_epoch(b, "UTC") - check_epoch(a, "UTC")


__all__ = ["TIME_SCALES", "check_epoch", "environment", "epoch_text", "seconds_between_utc", "tai_labels",
           "time_labels", "utc_labels"]
