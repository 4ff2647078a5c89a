"""The scenario's place in absolute time: `epoch`, `time_scale` and the optional `eop_file`."""

from __future__ import annotations

from collections.abc import Iterator
from datetime import date, datetime
from pathlib import Path
from typing import Any, Literal

from formflight.scenario.common import Problem

TimeScale = Literal["UTC", "TAI", "TT", "GPS", "TDB"]
DEFAULT_EPOCH = "2010-01-01T00:00:00"


def epoch_before(value: Any) -> Any:
    """A TOML datetime as the ISO text the core reads; text passes through.

    Parameters
    ----------
    value : object
        The ``epoch`` as read from the file.

    Returns
    -------
    object
        ISO text for a datetime, else `value` unchanged.
    """
    if isinstance(value, datetime):
        from formflight.timescales import epoch_text

        return epoch_text(value)
    if isinstance(value, date):
        return value.isoformat()  # refused below with the date-time rule
    return value


def legacy_epoch_utc(data: Any) -> Any:
    """Read a file's former ``epoch_utc`` key as a UTC ``epoch``.

    Parameters
    ----------
    data : object
        The scenario's raw table.

    Returns
    -------
    object
        The table with ``epoch`` and ``time_scale = "UTC"`` in place of ``epoch_utc``.
    """
    if isinstance(data, dict) and "epoch_utc" in data and "epoch" not in data:
        data = dict(data)
        data["epoch"] = data.pop("epoch_utc")
        data.setdefault("time_scale", "UTC")
    return data


def epoch_problems(epoch: str, time_scale: str, eop_file: str | None) -> Iterator[Problem]:
    """Problems of a scenario epoch.

    The epoch must be a real instant in its scale (no 2024-02-30, 23:59:60 only at a leap
    second), and the EOP file readable and covering it.

    Parameters
    ----------
    epoch : str
        The ``epoch`` key.
    time_scale : str
        The ``time_scale`` key.
    eop_file : str or None
        The ``eop_file`` key.

    Yields
    ------
    Problem
        Each rule broken.
    """
    from formflight import timescales

    try:
        timescales.check_epoch(epoch, time_scale)
    except ValueError as exc:
        # The core says `field = "value": rule`; the Problem carries the value itself.
        field, _, rest = str(exc).partition(" = ")
        rule = rest.partition(": ")[2] or str(exc)
        if field == "time_scale":
            yield Problem("time_scale", time_scale, rule)
        else:
            yield Problem("epoch", epoch, rule)
        return
    if eop_file is not None:
        if not Path(eop_file).is_file():
            yield Problem("eop_file", eop_file, "an existing IERS finals2000A file (finals2000A.all / .data)")
            return
        try:
            timescales.environment(epoch, time_scale, [0.0], eop_file)
        except ValueError as exc:
            yield Problem("eop_file", eop_file, str(exc))
