"""Absolute epochs of result samples: the one place where the scenario epoch (in its time
scale) and `t_s` become time labels for the writers (OEM epochs, the Parquet timestamp and
TAI columns). The clock arithmetic, leap seconds included, is `formflight.timescales`'."""

from __future__ import annotations

from datetime import UTC, datetime

import numpy as np

from formflight import timescales

# TAI seconds count from 1958-01-01T00:00:00 TAI, the origin of TAI.
_TAI_ORIGIN = np.datetime64("1958-01-01T00:00:00", "ns")


def parse_epoch(epoch_utc: str | datetime) -> np.datetime64:
    """A UTC time as numpy datetime64[ns].

    A leap second 23:59:60 maps onto 23:59:59 plus its fraction.

    Parameters
    ----------
    epoch_utc : str or datetime.datetime
        ISO 8601 UTC (``YYYY-MM-DDThh:mm:ss[.fff][Z]`` or with an offset), or a datetime.

    Returns
    -------
    numpy.datetime64
        The instant, nanosecond resolution.

    Raises
    ------
    ValueError
        Text that is not an ISO 8601 time.
    """
    if isinstance(epoch_utc, datetime):
        dt = epoch_utc
    else:
        text = str(epoch_utc).strip()
        text = text[:-1] + "+00:00" if text.endswith("Z") else text
        text = text.replace(":60", ":59", 1) if text[17:19] == "60" else text
        try:
            dt = datetime.fromisoformat(text)
        except ValueError:
            raise ValueError(f"epoch = {epoch_utc!r}: allowed: an ISO 8601 UTC time, "
                             "YYYY-MM-DDThh:mm:ss[.fff][Z]") from None
    if dt.tzinfo is not None:
        dt = dt.astimezone(UTC).replace(tzinfo=None)
    return np.datetime64(dt.isoformat(), "ns")


def utc_iso(epoch: str | datetime, t_s: np.ndarray, time_scale: str = "UTC") -> list[str]:
    """UTC labels of samples after the epoch, leap seconds counted (23:59:60 inside one).

    Nanosecond labels: a microsecond label would move a LEO state by several millimetres
    (7.5 km/s x 1 us).

    Parameters
    ----------
    epoch : str or datetime.datetime
        The scenario epoch (t_s = 0).
    t_s : numpy.ndarray
        Sample times after the epoch [s], shape (N,).
    time_scale : {"UTC", "TAI", "TT", "GPS", "TDB"}
        Scale the epoch is written in.

    Returns
    -------
    list of str
        ``YYYY-MM-DDThh:mm:ss.fffffffff`` per sample.

    Raises
    ------
    ValueError
        NaN or infinite times.
    """
    t = np.asarray(np.atleast_1d(t_s), dtype=float)
    if not np.all(np.isfinite(t)):
        raise ValueError("t_s: holds NaN or infinite times; allowed: finite seconds from the epoch")
    return timescales.utc_labels(epoch, time_scale, t)


def utc_datetime64(epoch: str | datetime, t_s: np.ndarray, time_scale: str = "UTC") -> np.ndarray:
    """The UTC labels of `utc_iso` as datetime64[ns].

    POSIX-style: no 23:59:60, a sample inside a leap second reads 23:59:59 plus its fraction.

    Parameters
    ----------
    epoch : str or datetime.datetime
        The scenario epoch (t_s = 0).
    t_s : numpy.ndarray
        Sample times after the epoch [s], shape (N,).
    time_scale : {"UTC", "TAI", "TT", "GPS", "TDB"}
        Scale the epoch is written in.

    Returns
    -------
    numpy.ndarray
        datetime64[ns], shape (N,).
    """
    labels = utc_iso(epoch, t_s, time_scale)
    return np.array([s[:17] + "59" + s[19:] if s[17:19] == "60" else s for s in labels], dtype="datetime64[ns]")


def tai_seconds(epoch: str | datetime, t_s: np.ndarray, time_scale: str = "UTC") -> np.ndarray:
    """Seconds of TAI since 1958-01-01T00:00:00 TAI of samples after the epoch.

    Parameters
    ----------
    epoch : str or datetime.datetime
        The scenario epoch (t_s = 0).
    t_s : numpy.ndarray
        Sample times after the epoch [s], shape (N,).
    time_scale : {"UTC", "TAI", "TT", "GPS", "TDB"}
        Scale the epoch is written in.

    Returns
    -------
    numpy.ndarray
        TAI seconds [s], shape (N,).
    """
    start = np.datetime64(timescales.tai_labels(epoch, time_scale, [0.0])[0], "ns")
    return float((start - _TAI_ORIGIN).astype("int64")) * 1e-9 + np.asarray(t_s, dtype=float)


def utc_epoch(epoch: str | datetime, time_scale: str = "UTC") -> str:
    """The scenario epoch as a UTC label.

    Parameters
    ----------
    epoch : str or datetime.datetime
        The scenario epoch.
    time_scale : {"UTC", "TAI", "TT", "GPS", "TDB"}
        Scale the epoch is written in.

    Returns
    -------
    str
        ``YYYY-MM-DDThh:mm:ss.fffffffff``, UTC.

    Examples
    --------
    >>> from formflight.io.epochs import utc_epoch
    >>> utc_epoch("2017-01-01T00:00:37", "TAI")
    '2017-01-01T00:00:00.000000000'
    """
    return timescales.utc_labels(epoch, time_scale, [0.0])[0]


__all__ = ["parse_epoch", "utc_iso", "utc_datetime64", "tai_seconds", "utc_epoch"]
