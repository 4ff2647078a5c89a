"""CCSDS Orbit Ephemeris Messages (OEM 2.0, KVN) of the ECI ephemerides in a results
directory: one file per spacecraft (an OEM holds one object, CCSDS 502.0-B-2 section 5.1),
a new segment at every impulsive velocity change (so no consumer interpolates across it),
Hermite interpolation keys, decimation and a time window, written as a stream."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

import numpy as np

from formflight.io.atomic import atomic_open
from formflight.io.epochs import utc_epoch
from formflight.io.results import EPHEMERIS_FILE, read_ephemerides_with_impulses, read_json
from formflight.timescales import TIME_SCALES as TIME_SYSTEMS
from formflight.timescales import time_labels

DEFAULT_EPOCH_UTC = "2010-01-01T00:00:00"
# Chiefs given by elements (and clusters) use the realisation of formflight's validation data.
DEFAULT_REF_FRAME = "EME2000"
# Hermite interpolation uses positions and velocities: degree 5 takes 3 samples, and the
# 5 s to 60 s sampling of formflight's results keeps it well under a millimetre in LEO.
INTERPOLATION = "HERMITE"
DEFAULT_DEGREE = 5
_CHUNK_ROWS = 20_000


@dataclass(frozen=True)
class Segment:
    """One OEM segment: sample times [s] and ECI states (M, 6) [m, m/s]."""

    t_s: np.ndarray
    states: np.ndarray


def split_at_impulses(t_s: np.ndarray, states: np.ndarray, impulses: np.ndarray) -> list[Segment]:
    """Segments of one spacecraft's ephemeris, broken at each impulse.

    Parameters
    ----------
    t_s : array (N,)
        Sample times [s].
    states : array (N, 6)
        ECI states [m, m/s]; at a row with an impulse, the state just before it.
    impulses : array (N, 3)
        Velocity change applied just after each row's state [m/s].

    Returns
    -------
    list of Segment
        A segment ends at an impulse row with the state before the impulse; the next one
        starts at the same epoch with the state after it (velocity + dv).
    """
    t = np.asarray(t_s, dtype=float)
    x = np.asarray(states, dtype=float)
    dv = np.asarray(impulses, dtype=float)
    rows = [int(k) for k in np.flatnonzero(np.any(dv != 0.0, axis=1)) if k < len(t) - 1]
    segments, start, first = [], 0, None
    for k in rows:
        if k > start or first is not None:
            seg_x = x[start:k + 1].copy()
            if first is not None:
                seg_x[0] = first
            segments.append(Segment(t[start:k + 1], seg_x))
        first = x[k].copy()
        first[3:] += dv[k]
        start = k
    seg_x = x[start:].copy()
    if first is not None:
        seg_x[0] = first
    segments.append(Segment(t[start:], seg_x))
    return [s for s in segments if len(s.t_s)]


def _window(seg: Segment, start_s: float | None, stop_s: float | None, step_s: float | None,
            sample_s: float) -> Segment | None:
    t = seg.t_s
    keep = np.ones(len(t), dtype=bool)
    if start_s is not None:
        keep &= t >= start_s - 1e-9
    if stop_s is not None:
        keep &= t <= stop_s + 1e-9
    if step_s is not None:
        k = step_s / sample_s
        on_grid = np.abs(t / step_s - np.round(t / step_s)) < 1e-6 * max(1.0, k)
        inside = np.flatnonzero(keep)
        if len(inside):
            on_grid[inside[0]] = on_grid[inside[-1]] = True  # keep the segment's ends
        keep &= on_grid
    if not keep.any():
        return None
    return Segment(t[keep], seg.states[keep])


def sampling_interval_s(t_s: np.ndarray) -> float:
    """The results' sampling interval: the most common spacing of the samples.

    Parameters
    ----------
    t_s : numpy.ndarray
        Sample times [s], shape (N,).

    Returns
    -------
    float
        Interval [s]; 0 when there are fewer than two distinct times.
    """
    d = np.diff(np.asarray(t_s, dtype=float))
    d = d[d > 0]
    if not len(d):
        return 0.0
    vals, counts = np.unique(np.round(d, 9), return_counts=True)
    return float(vals[np.argmax(counts)])


def write_oem(path: Path, name: str, segments: list[Segment], epoch_utc: str, *, comment: str = "",
              degree: int = DEFAULT_DEGREE, ref_frame: str = "EME2000", time_system: str = "UTC",
              progress: Callable[[int], None] | None = None) -> Path:
    """Stream the OEM of one spacecraft to a file (atomically).

    Parameters
    ----------
    path : pathlib.Path
        The .oem file to write.
    name : str
        Spacecraft name (OBJECT_NAME, upper-cased).
    segments : list of Segment
        States [m, m/s], written in km and km/s; one OEM segment each.
    epoch_utc : str
        The scenario epoch (t_s = 0) as a UTC label; labels count leap seconds from it.
    comment : str
        Header COMMENT (default "formflight ephemeris").
    degree : int
        INTERPOLATION_DEGREE of Hermite interpolation (odd; lowered for short segments).
    ref_frame : str
        REF_FRAME: the realisation of the simulation's inertial frame the initial states were
        given in (GCRF, ICRF or EME2000).
    time_system : {"UTC", "TAI", "TT", "GPS", "TDB"}
        TIME_SYSTEM of the epochs (UTC labels count leap seconds, 23:59:60 inside one).
    progress : callable, optional
        Called with the number of states written after each chunk.

    Returns
    -------
    pathlib.Path
        `path`.

    Raises
    ------
    ValueError
        NaN or infinite states.
    """
    if time_system not in TIME_SYSTEMS:
        raise ValueError(f"--time-system = {time_system!r}: allowed: one of {', '.join(TIME_SYSTEMS)}")

    def labels(t: np.ndarray) -> list[str]:
        return time_labels(epoch_utc, "UTC", t, time_system)

    obj = name.upper()
    with atomic_open(path, encoding="ascii") as f:
        now = datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%S")
        f.write(f"CCSDS_OEM_VERS = 2.0\nCOMMENT {comment or 'formflight ephemeris'}\n"
                f"CREATION_DATE = {now}\nORIGINATOR = formflight\n")
        for seg in segments:
            st = seg.states
            if not np.all(np.isfinite(st)):
                raise ValueError(f"{name}: ephemeris holds NaN or infinite states; an OEM needs finite states")
            ends = labels(seg.t_s[[0, -1]])
            f.write("\nMETA_START\n")
            f.write("COMMENT The simulation's inertial frame, in the realisation its initial states were given in.\n")
            f.write(f"OBJECT_NAME = {obj}\nOBJECT_ID = FORMFLIGHT-{obj}\nCENTER_NAME = EARTH\n"
                    f"REF_FRAME = {ref_frame}\nTIME_SYSTEM = {time_system}\nSTART_TIME = {ends[0]}\nSTOP_TIME = {ends[1]}\n")
            n = len(seg.t_s)
            if n >= 2:
                f.write(f"INTERPOLATION = {INTERPOLATION}\nINTERPOLATION_DEGREE = {min(degree, 2 * n - 1)}\n")
            f.write("META_STOP\n\n")
            for lo in range(0, n, _CHUNK_ROWS):
                hi = min(n, lo + _CHUNK_ROWS)
                stamps = labels(seg.t_s[lo:hi])
                km = (st[lo:hi] / 1000.0).tolist()
                f.write("".join(f"{e} {r[0]:.9f} {r[1]:.9f} {r[2]:.9f} {r[3]:.12f} {r[4]:.12f} {r[5]:.12f}\n"
                                for e, r in zip(stamps, km)))
                if progress is not None:
                    progress(hi - lo)
    return path


def _time_arg(value: str | float | None, flag: str, epoch_utc: str) -> float | None:
    """--start/--stop: seconds since the epoch, or an ISO 8601 UTC time."""
    if value is None:
        return None
    try:
        return float(value)
    except (TypeError, ValueError):
        pass
    from formflight.timescales import seconds_between_utc

    text = str(value).strip()
    try:
        return float(seconds_between_utc(epoch_utc, text[:-1] if text.endswith("Z") else text))
    except ValueError:
        raise ValueError(f"{flag} = {value!r}: allowed: seconds since the scenario epoch, or an ISO 8601 "
                         "UTC time YYYY-MM-DDThh:mm:ss[.fff]") from None


def plan_export(results_dir: str | Path, out: str | Path | None = None, *, spacecraft: str | None = None,
                step_s: float | None = None, start: str | float | None = None,
                stop: str | float | None = None) -> Iterator[tuple[Path, str, list[Segment], str, str, str]]:
    """What `export_oem` writes: one OEM per spacecraft, split at impulses.

    Parameters
    ----------
    results_dir : str or pathlib.Path
        A results directory (with ephemeris.parquet, and manifest.json for the epoch).
    out : str or pathlib.Path, optional
        A directory, or one .oem file when one spacecraft is written (default: results_dir).
    spacecraft : str, optional
        Only this spacecraft (default: all).
    step_s : float, optional
        Output step [s], a whole multiple of the results' sampling interval (default: every
        sample).
    start : str or float, optional
        First time: a UTC label or seconds after the epoch (default: the first sample).
    stop : str or float, optional
        Last time, same forms (default: the last sample).

    Yields
    ------
    tuple
        (file, spacecraft, segments, epoch UTC label, comment, REF_FRAME) per OEM.

    Raises
    ------
    ValueError
        Not a results directory, an unknown spacecraft, a step, start or stop not allowed,
        naming the flag.
    """
    results_dir = Path(results_dir)
    if not (results_dir / EPHEMERIS_FILE).is_file():
        raise ValueError(f"DIR = {str(results_dir)!r}: must be a results directory holding ephemeris.parquet "
                         "(written by `formflight run`)")
    epoch_utc, scenario_name, frame = DEFAULT_EPOCH_UTC, "", DEFAULT_REF_FRAME
    if (results_dir / "manifest.json").is_file():
        manifest = read_json(results_dir / "manifest.json")
        man = manifest.get("scenario", {})
        # Manifests written before `epoch` + `time_scale` carry `epoch_utc`.
        epoch = man.get("epoch", man.get("epoch_utc", epoch_utc))
        epoch_utc = utc_epoch(epoch, man.get("time_scale", "UTC"))
        scenario_name = man.get("name", "")
        frame = (manifest.get("chief_start") or {}).get("frame", frame)
    t, states, impulses = read_ephemerides_with_impulses(results_dir)
    names = list(states)
    if spacecraft is not None and spacecraft not in states:
        raise ValueError(f"--spacecraft = {spacecraft!r}: allowed: one of {', '.join(names)}")
    chosen = [spacecraft] if spacecraft is not None else names
    out = Path(out) if out is not None else None
    if out is not None and out.suffix == ".oem" and len(chosen) != 1:
        raise ValueError(f"--out = {str(out)!r}: one .oem file holds one spacecraft; allowed: a directory, "
                         f"or --spacecraft with one of {', '.join(names)}")
    sample = sampling_interval_s(t)
    if step_s is not None:
        k = step_s / sample if sample > 0 else 0.0
        if not (step_s > 0 and k >= 1 - 1e-9 and abs(k - round(k)) < 1e-6):
            raise ValueError(f"--step-s = {step_s!r}: allowed: a whole multiple of the results' sampling "
                             f"interval, {sample:g} s")
    t0, t1 = _time_arg(start, "--start", epoch_utc), _time_arg(stop, "--stop", epoch_utc)
    if t0 is not None and t1 is not None and t1 < t0:
        raise ValueError(f"--stop = {stop!r}: allowed: a time at or after --start = {start!r}")
    comment = f"formflight scenario {scenario_name}".strip()
    for name in chosen:
        segs = [w for s in split_at_impulses(t, states[name], impulses[name])
                if (w := _window(s, t0, t1, step_s, sample)) is not None]
        if not segs:
            raise ValueError(f"--start = {start!r} / --stop = {stop!r}: allowed: a window that holds samples "
                             f"(the results span t_s = {t[0]:g} to {t[-1]:g} s)")
        path = out if out is not None and out.suffix == ".oem" else (out or results_dir) / f"ephemeris_{name}.oem"
        yield path, name, segs, epoch_utc, comment, frame


def export_oem(results_dir: str | Path, out: str | Path | None = None, *, spacecraft: str | None = None,
               step_s: float | None = None, start: str | float | None = None, stop: str | float | None = None,
               degree: int = DEFAULT_DEGREE, time_system: str = "UTC",
               progress: Callable[[int, int], None] | None = None) -> list[Path]:
    """Write one OEM per spacecraft of a results directory.

    Parameters
    ----------
    results_dir : path
        A directory written by `formflight run` (holding ephemeris.parquet).
    out : path, optional
        A directory for ``ephemeris_<name>.oem`` files (default `results_dir`), or one
        ``.oem`` file when one spacecraft is exported.
    spacecraft : str, optional
        Export only this spacecraft.
    step_s : float, optional
        Output spacing [s], a whole multiple of the results' sampling (segment ends are kept).
    start, stop : str or float, optional
        Time window: seconds since the scenario epoch, or ISO 8601 UTC times.
    degree : int
        Hermite INTERPOLATION_DEGREE (odd, >= 1).
    time_system : {"UTC", "TAI", "TT", "GPS", "TDB"}
        TIME_SYSTEM of the epochs written (``--start``/``--stop`` stay UTC or seconds).
    progress : callable, optional
        ``progress(done, total)`` in states written.

    Returns
    -------
    list of Path
        The files written.

    Examples
    --------
    >>> export_oem("results/", spacecraft="deputy", step_s=30.0)  # doctest: +SKIP
    [PosixPath('results/ephemeris_deputy.oem')]
    """
    if not (isinstance(degree, int) and degree >= 1 and degree % 2 == 1):
        raise ValueError(f"--degree = {degree!r}: allowed: an odd whole number >= 1 (Hermite interpolation)")
    if time_system not in TIME_SYSTEMS:
        raise ValueError(f"--time-system = {time_system!r}: allowed: one of {', '.join(TIME_SYSTEMS)}")
    plans = list(plan_export(results_dir, out, spacecraft=spacecraft, step_s=step_s, start=start, stop=stop))
    total = sum(len(s.t_s) for _, _, segs, _, _, _ in plans for s in segs)
    done = 0

    def tick(n: int) -> None:
        nonlocal done
        done += n
        if progress is not None:
            progress(done, total)

    return [write_oem(path, name, segs, epoch, comment=comment, degree=degree, ref_frame=frame,
                      time_system=time_system, progress=tick)
            for path, name, segs, epoch, comment, frame in plans]
