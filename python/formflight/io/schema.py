"""Arrow schema of result tables: `t_s` first, then the absolute epoch (`epoch_utc`
timestamp and `epoch_tai_s`), real dtypes (bool flags, whole-number counters), and per-field
`unit` and `frame` metadata read from the unit- and frame-suffixed column names."""

from __future__ import annotations

import contextlib
import contextvars
import json
import re
from collections.abc import Iterator, Mapping

import numpy as np

# The scenario epoch of the results being written (set around a run by `run_scenario`).
_EPOCH: contextvars.ContextVar = contextvars.ContextVar("formflight_result_epoch", default=None)

# Column-name suffix -> unit (longest first, so `_m_s2` wins over `_m_s` and `_m`).
_UNITS = (("_m_s2", "m/s^2"), ("_j_kg", "J/kg"), ("_m_s", "m/s"), ("_kg", "kg"), ("_deg", "deg"),
          ("_rad", "rad"), ("_m", "m"), ("_s", "s"), ("_n", "N"))
_FRAMES = {"eci": "eci", "hill": "hill"}
FRAME_TEXT = {
    "eci": "Earth-centred inertial frame of the simulation",
    "hill": "chief's Hill frame: x radial (outward), z along the orbital angular momentum, y = z x x; "
            "velocities as seen in the rotating frame",
}
# Flags recorded as 0.0/1.0 by the core, and counters recorded as floats.
_BOOL = re.compile(r"^(gps_available|thrusting|.*_(available|active|violated))$")
_INT = re.compile(r"^(phase_index|phase_row|run|firings|.*_(count|index))$")
EPOCH_UTC = "epoch_utc"
EPOCH_TAI = "epoch_tai_s"


@contextlib.contextmanager
def result_epoch(epoch, time_scale: str = "UTC") -> Iterator[None]:
    """Give tables written inside the block absolute epoch columns.

    Parameters
    ----------
    epoch : str or datetime.datetime or None
        The scenario epoch (t_s = 0); None writes no epoch columns.
    time_scale : {"UTC", "TAI", "TT", "GPS", "TDB"}
        Scale the epoch is written in.

    Yields
    ------
    None
        Tables with a ``t_s`` column written in the block get the epoch columns.
    """
    token = _EPOCH.set(None if epoch is None else (epoch, time_scale))
    try:
        yield
    finally:
        _EPOCH.reset(token)


def unit_of(name: str, dtype_kind: str = "f") -> str:
    """The unit of a column from its name's suffix.

    Parameters
    ----------
    name : str
        Column name, e.g. ``"dv_m_s"``.
    dtype_kind : str
        numpy dtype kind of the column (``"f"``, ``"b"``, ...).

    Returns
    -------
    str
        The unit (``"1"`` for a dimensionless number).

    Examples
    --------
    >>> from formflight.io.schema import unit_of
    >>> unit_of("dv_m_s")
    'm/s'
    """
    if name == EPOCH_UTC:
        return "UTC"
    for suffix, unit in _UNITS:
        if name.endswith(suffix):
            return unit
    return "1"


def frame_of(name: str) -> str | None:
    """The frame of a column from an ``_eci_`` or ``_hill_`` part of its name.

    Parameters
    ----------
    name : str
        Column name.

    Returns
    -------
    str or None
        The frame, or None for a column without one.
    """
    for token in name.split("_"):
        if token in _FRAMES:
            return _FRAMES[token]
    return None


def _typed(name: str, values: np.ndarray) -> np.ndarray:
    v = np.asarray(values)
    if v.dtype.kind == "f" and v.size and np.all(np.isfinite(v)):
        if _BOOL.match(name) and np.all((v == 0.0) | (v == 1.0)):
            return v.astype(bool)
        if _INT.match(name) and np.all(v == np.round(v)) and np.all(np.abs(v) < 2**53):
            return v.astype(np.int64)
    return v


def arrow_table(columns: Mapping[str, np.ndarray], metadata: Mapping[str, str] | None = None,
                epoch=None, time_scale: str = "UTC"):
    """A pyarrow Table of `columns` with `t_s` first, epoch columns when an epoch is known
    (argument or `result_epoch`), real dtypes and per-field metadata.

    Parameters
    ----------
    columns : mapping of str to array (N,)
        Unit- and frame-suffixed column names to values of one length.
    metadata : mapping of str to str, optional
        File-level key/values added to the schema metadata.
    epoch : str or datetime, optional
        The epoch of ``t_s = 0`` in `time_scale`; default: the one set by `result_epoch`.
    time_scale : str
        UTC, TAI, TT, GPS or TDB.

    Returns
    -------
    pyarrow.Table
    """
    import pyarrow as pa

    from formflight.io.epochs import tai_seconds, utc_datetime64

    given = (epoch, time_scale) if epoch is not None else _EPOCH.get()
    epoch, time_scale = given if given is not None else (None, "UTC")
    names = list(columns)
    if "t_s" in names:
        names.remove("t_s")
        names.insert(0, "t_s")
    arrays, fields = [], []

    def add(name: str, values: np.ndarray, extra: dict[str, str] | None = None) -> None:
        arr = pa.array(values)
        meta = {"unit": unit_of(name)}
        frame = frame_of(name)
        if frame is not None:
            meta["frame"] = frame
        meta.update(extra or {})
        arrays.append(arr)
        fields.append(pa.field(name, arr.type, metadata=meta))

    for name in names:
        add(name, _typed(name, columns[name]))
        if name == "t_s" and epoch is not None:
            t = np.asarray(columns["t_s"], dtype=float)
            add(EPOCH_UTC, pa.array(utc_datetime64(epoch, t, time_scale), type=pa.timestamp("ns", tz="UTC")),
                {"description": "UTC of the sample: scenario epoch + t_s, leap seconds counted"})
            add(EPOCH_TAI, tai_seconds(epoch, t, time_scale), {"unit": "s", "time_scale": "TAI",
                                                   "description": "seconds of TAI since 1958-01-01T00:00:00 TAI"})
    file_meta = {k: str(v) for k, v in (metadata or {}).items()}
    if epoch is not None:
        from formflight.io.epochs import utc_epoch

        file_meta.setdefault("epoch", str(epoch))
        file_meta.setdefault("time_scale", time_scale)
        file_meta.setdefault("epoch_utc", utc_epoch(epoch, time_scale))
    # The same per-column units and frames as file-level JSON too: readers that drop field
    # metadata (polars, pandas) still see them (`read_parquet_metadata(path)["units"]`).
    file_meta["units"] = json.dumps({f.name: f.metadata[b"unit"].decode() for f in fields})
    frames = {f.name: f.metadata[b"frame"].decode() for f in fields if b"frame" in f.metadata}
    if frames:
        file_meta["frames_of_columns"] = json.dumps(frames)
    used = set(frames.values())
    for fr in sorted(used):
        file_meta.setdefault(f"frame.{fr}", FRAME_TEXT[fr])
    return pa.Table.from_arrays(arrays, schema=pa.schema(fields, metadata=file_meta or None))
