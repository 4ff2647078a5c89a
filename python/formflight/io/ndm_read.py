"""Read a spacecraft state from a CCSDS OEM or OPM (KVN text): the initial conditions of a
scenario taken from another tool's file. Units in the files are km and km/s."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

# Frames read as the simulation's inertial frame (GCRF/ICRF; EME2000 differs from them by
# the ~23 mas frame bias, < 1 m in LEO), and TEME, rotated to GCRF.
INERTIAL_FRAMES = ("GCRF", "ICRF", "EME2000", "TEME")


@dataclass(frozen=True)
class NdmState:
    """One state from a file: object, frame, UTC epoch (ISO 8601), state (6,) [m, m/s]."""

    object_name: str
    ref_frame: str
    epoch_utc: str
    state: np.ndarray


def _kv(line: str) -> tuple[str, str] | None:
    if "=" not in line:
        return None
    key, _, value = line.partition("=")
    return key.strip().upper(), value.split("[")[0].strip()


def read_ndm_states(path: str | Path) -> list[NdmState]:
    """Every state of an OEM (each data line) or OPM (its state vector), in file order.

    Parameters
    ----------
    path : path
        A KVN ``.oem`` or ``.opm`` file.

    Returns
    -------
    list of NdmState

    Raises
    ------
    ValueError
        The file cannot be read, is neither an OEM nor an OPM, or uses a time system other
        than UTC or a frame formflight does not take.
    """
    path = Path(path)
    try:
        lines = path.read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError as exc:
        raise ValueError(f"chief.ndm.file = {str(path)!r}: cannot be read ({exc.strerror})") from None
    first = next((ln.split("=")[0].strip().upper() for ln in lines if ln.strip()), "")
    if first not in ("CCSDS_OEM_VERS", "CCSDS_OPM_VERS"):
        raise ValueError(f"chief.ndm.file = {str(path)!r}: allowed: a CCSDS OEM or OPM in KVN "
                         "(first key CCSDS_OEM_VERS or CCSDS_OPM_VERS)")
    meta: dict[str, str] = {}
    states: list[NdmState] = []
    opm: dict[str, str] = {}
    in_meta = False
    for raw in lines:
        line = raw.strip()
        if not line or line.startswith("COMMENT"):
            continue
        if line == "META_START":
            in_meta, meta = True, {}
            continue
        if line == "META_STOP":
            in_meta = False
            continue
        kv = _kv(line)
        if in_meta or (first == "CCSDS_OPM_VERS" and kv is not None):
            if kv is not None:
                (meta if in_meta or kv[0] in ("OBJECT_NAME", "REF_FRAME", "TIME_SYSTEM", "CENTER_NAME")
                 else opm)[kv[0]] = kv[1]
            continue
        if first == "CCSDS_OEM_VERS" and kv is None and meta:
            fields = line.split()
            if len(fields) in (7, 10) and line[0].isdigit():
                states.append(_state(path, meta, fields[0], fields[1:7]))
    if first == "CCSDS_OPM_VERS":
        keys = ("X", "Y", "Z", "X_DOT", "Y_DOT", "Z_DOT")
        missing = [k for k in ("EPOCH", *keys) if k not in opm]
        if missing:
            raise ValueError(f"chief.ndm.file = {str(path)!r}: the OPM has no {', '.join(missing)}")
        states.append(_state(path, meta, opm["EPOCH"], [opm[k] for k in keys]))
    if not states:
        raise ValueError(f"chief.ndm.file = {str(path)!r}: holds no state vectors")
    return states


def _state(path: Path, meta: dict[str, str], epoch: str, values: list[str]) -> NdmState:
    frame = meta.get("REF_FRAME", "").upper()
    if frame not in INERTIAL_FRAMES:
        raise ValueError(f"chief.ndm.file = {str(path)!r}: REF_FRAME = {frame!r}; allowed: "
                         f"{', '.join(INERTIAL_FRAMES)}")
    if meta.get("TIME_SYSTEM", "").upper() != "UTC":
        raise ValueError(f"chief.ndm.file = {str(path)!r}: TIME_SYSTEM = {meta.get('TIME_SYSTEM')!r}; "
                         "allowed: UTC")
    center = meta.get("CENTER_NAME", "EARTH").upper()
    if center != "EARTH":
        raise ValueError(f"chief.ndm.file = {str(path)!r}: CENTER_NAME = {center!r}; allowed: EARTH")
    try:
        km = np.array([float(v) for v in values])
    except ValueError:
        raise ValueError(f"chief.ndm.file = {str(path)!r}: a state at {epoch} is not numeric") from None
    return NdmState(meta.get("OBJECT_NAME", ""), frame, epoch, km * 1000.0)
