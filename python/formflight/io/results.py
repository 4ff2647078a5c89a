"""A run's results directory: time histories (Parquet), summary.json and manifest.json.

Every file is written to a temporary name and renamed into place, and manifest.json is
written last, so a directory with a manifest is complete and an interrupted run leaves no
half-written file."""

from __future__ import annotations

import json
import math
import platform
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from formflight.io.atomic import atomic_write_text
from formflight.io.tables import read_table, write_table

EPHEMERIS_FILE = "ephemeris.parquet"
_AXES = ("x", "y", "z")


def _jsonable(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return _jsonable(value.tolist())
    if isinstance(value, (np.floating,)):
        value = float(value)
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.bool_,)):
        return bool(value)
    if isinstance(value, float) and not math.isfinite(value):
        return None if math.isnan(value) else ("inf" if value > 0 else "-inf")
    return value


def write_json(path: str | Path, data: Mapping[str, Any]) -> Path:
    """A JSON file written atomically (temporary file + rename); NaN becomes null.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    data : mapping
        JSON-able content (numpy scalars and arrays are converted).

    Returns
    -------
    pathlib.Path
        `path`.
    """
    return atomic_write_text(path, json.dumps(_jsonable(data), indent=2, allow_nan=False) + "\n")


def read_json(path: str | Path) -> dict:
    """The JSON object in a file (summary.json, manifest.json, ...).

    Parameters
    ----------
    path : str or pathlib.Path
        The file.

    Returns
    -------
    dict
        Its content.
    """
    return json.loads(Path(path).read_text(encoding="utf-8"))


def state_columns(prefix: str, frame: str, states: np.ndarray) -> dict[str, np.ndarray]:
    """Table columns of states.

    Parameters
    ----------
    prefix : str
        Spacecraft name ("" for none).
    frame : str
        Frame token, e.g. ``"eci"`` or ``"hill"``.
    states : numpy.ndarray
        States, shape (N, 6) [m, m/s].

    Returns
    -------
    dict of str to numpy.ndarray
        ``{prefix}_pos_{frame}_x_m`` ... ``{prefix}_vel_{frame}_z_m_s``, shape (N,) each.

    Examples
    --------
    >>> import numpy as np
    >>> from formflight.io.results import state_columns
    >>> list(state_columns("chief", "eci", np.zeros((1, 6))))[:2]
    ['chief_pos_eci_x_m', 'chief_pos_eci_y_m']
    """
    states = np.asarray(states, dtype=float)
    cols = {}
    pre = f"{prefix}_" if prefix else ""
    for k, ax in enumerate(_AXES):
        cols[f"{pre}pos_{frame}_{ax}_m"] = states[:, k]
    for k, ax in enumerate(_AXES):
        cols[f"{pre}vel_{frame}_{ax}_m_s"] = states[:, 3 + k]
    return cols


def write_ephemerides(out_dir: str | Path, t_s: np.ndarray, states_eci: Mapping[str, np.ndarray],
                      impulses_eci: Mapping[str, np.ndarray] | None = None) -> Path:
    """ECI ephemerides of named spacecraft in `ephemeris.parquet` (what export-oem reads).

    Parameters
    ----------
    out_dir : path
        The results directory.
    t_s : array (N,)
        Sample times since the scenario epoch [s].
    states_eci : mapping of name to array (N, 6)
        ECI states [m, m/s]; at a row with an impulse, the state just before it.
    impulses_eci : mapping of name to array (N, 3), optional
        Impulsive velocity changes applied just after each row's state [m/s] (zero rows
        elsewhere); export-oem starts a new OEM segment at each.

    Returns
    -------
    Path
        The file written: columns t_s, `{name}_pos_eci_x_m` ... `{name}_vel_eci_z_m_s` and,
        for spacecraft with impulses, `{name}_dv_eci_x_m_s` ... `{name}_dv_eci_z_m_s`.
    """
    cols: dict[str, np.ndarray] = {"t_s": np.asarray(t_s, dtype=float)}
    for name, st in states_eci.items():
        cols.update(state_columns(name, "eci", st))
        dv = (impulses_eci or {}).get(name)
        if dv is not None:
            dv = np.asarray(dv, dtype=float)
            for k, ax in enumerate(_AXES):
                cols[f"{name}_dv_eci_{ax}_m_s"] = dv[:, k]
    return write_table(Path(out_dir) / EPHEMERIS_FILE, cols, metadata={"spacecraft": ",".join(states_eci)})


def read_ephemerides(out_dir: str | Path) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Ephemerides of a results directory.

    Parameters
    ----------
    out_dir : str or pathlib.Path
        A results directory (with ephemeris.parquet).

    Returns
    -------
    t_s : numpy.ndarray
        Sample times [s], shape (N,).
    states : dict of str to numpy.ndarray
        ECI states per spacecraft, shape (N, 6) [m, m/s].
    """
    t, states, _ = read_ephemerides_with_impulses(out_dir)
    return t, states


def read_ephemerides_with_impulses(out_dir: str | Path) -> tuple[np.ndarray, dict[str, np.ndarray],
                                                                 dict[str, np.ndarray]]:
    """Ephemerides and impulses of a results directory.

    Parameters
    ----------
    out_dir : str or pathlib.Path
        A results directory (with ephemeris.parquet).

    Returns
    -------
    t_s : numpy.ndarray
        Sample times [s], shape (N,).
    states : dict of str to numpy.ndarray
        ECI states per spacecraft, shape (N, 6) [m, m/s].
    impulses : dict of str to numpy.ndarray
        Velocity change after each row per spacecraft, shape (N, 3) [m/s, ECI]; zeros for
        spacecraft without recorded impulses.
    """
    cols = read_table(Path(out_dir) / EPHEMERIS_FILE)
    names = [c[: -len("_pos_eci_x_m")] for c in cols if c.endswith("_pos_eci_x_m")]
    n = len(cols["t_s"])
    states, impulses = {}, {}
    for nm in names:
        states[nm] = np.column_stack([cols[f"{nm}_pos_eci_{a}_m"] for a in _AXES] +
                                     [cols[f"{nm}_vel_eci_{a}_m_s"] for a in _AXES])
        impulses[nm] = (np.column_stack([cols[f"{nm}_dv_eci_{a}_m_s"] for a in _AXES])
                        if f"{nm}_dv_eci_x_m_s" in cols else np.zeros((n, 3)))
    return np.asarray(cols["t_s"], dtype=float), states, impulses


def write_manifest(out_dir: str | Path, *, scenario: Mapping[str, Any], seed: int, wall_time_s: float,
                   files: list[str] | None = None, extra: Mapping[str, Any] | None = None) -> Path:
    """Write manifest.json: the scenario as run, the seed, the version and the wall time.

    Parameters
    ----------
    out_dir : str or pathlib.Path
        The results directory.
    scenario : mapping
        The scenario as run (its dump).
    seed : int
        Root seed of the run.
    wall_time_s : float
        Wall time of the run [s].
    files : list of str, optional
        Files to list (default: every visible file in out_dir).
    extra : mapping, optional
        More top-level entries.

    Returns
    -------
    pathlib.Path
        The manifest's path.
    """
    from formflight import __version__

    out_dir = Path(out_dir)
    listed = sorted(files) if files is not None else sorted(
        p.name for p in out_dir.iterdir() if p.is_file() and not p.name.startswith(".") and p.name != "manifest.json")
    data = {"formflight_version": __version__, "scenario": dict(scenario), "seed": int(seed),
            "wall_time_s": float(wall_time_s), "python": platform.python_version(), "files": listed}
    if extra:
        data.update(extra)
    return write_json(out_dir / "manifest.json", data)
