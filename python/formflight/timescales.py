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
    """An epoch as the ISO text the core reads. A `datetime` (e.g. a TOML datetime) with a
    UTC offset is converted to UTC; one without is taken as written."""
    if isinstance(value, datetime):
        if value.tzinfo is not None:
            value = value.astimezone(UTC).replace(tzinfo=None)
        return value.isoformat(timespec="microseconds" if value.microsecond else "seconds")
    if isinstance(value, date) or not isinstance(value, str):
        raise ValueError(f"epoch = {value!r}: must be a date-time (YYYY-MM-DDThh:mm:ss[.f]) as a TOML datetime or string")
    return value


def check_epoch(epoch: str | datetime, time_scale: str = "UTC") -> float:
    """Raise ValueError naming `epoch` or `time_scale` if the epoch is not a real instant
    (e.g. 2024-02-30, or 23:59:60 outside a leap second); else its TT seconds since J2000.0."""
    return _core.epoch_tt_j2000_s(epoch_text(epoch), time_scale)


def time_labels(epoch: str | datetime, time_scale: str, t_s: Sequence[float] | np.ndarray,
                label_scale: str = "UTC") -> list[str]:
    """`YYYY-MM-DDThh:mm:ss.fffffffff` in `label_scale` for each epoch + t_s."""
    t = np.ascontiguousarray(np.atleast_1d(np.asarray(t_s, dtype=float)))
    return _core.time_labels(epoch_text(epoch), time_scale, t, label_scale)


def utc_labels(epoch: str | datetime, time_scale: str, t_s) -> list[str]:
    """UTC labels (23:59:60 inside a leap second)."""
    return time_labels(epoch, time_scale, t_s, "UTC")


def tai_labels(epoch: str | datetime, time_scale: str, t_s) -> list[str]:
    """TAI labels (a uniform clock: no leap seconds)."""
    return time_labels(epoch, time_scale, t_s, "TAI")


def environment(epoch: str | datetime, time_scale: str, t_s, eop_file: str | None = None) -> dict[str, np.ndarray]:
    """Earth orientation and the Sun and Moon at epoch + t_s (t_s >= 0), from the core's
    real-world provider: `itrf_from_gcrf` (N, 3, 3), `earth_rate_itrf_rad_s`,
    `sun_pos_gcrf_m`, `moon_pos_gcrf_m` (N, 3). `eop_file`: an IERS finals2000A file
    (default: zero EOP, UT1 = UTC)."""
    t = np.ascontiguousarray(np.atleast_1d(np.asarray(t_s, dtype=float)))
    return _core.environment_samples(epoch_text(epoch), time_scale, t, eop_file)


def seconds_between_utc(a: str, b: str) -> float:
    """SI seconds from UTC label `a` to UTC label `b` (leap seconds counted)."""
    return check_epoch(b, "UTC") - check_epoch(a, "UTC")


__all__ = ["TIME_SCALES", "check_epoch", "environment", "epoch_text", "seconds_between_utc", "tai_labels",
           "time_labels", "utc_labels"]
