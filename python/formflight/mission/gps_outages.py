"""GPS outages as a run had them, set beside the paper's STK figures (Eyer et al. 2010,
section 7: 20-50 outages per orbit lasting 5-360 s), and the deputy antenna's angle off
the zenith that drives the geometry outage model (docs/models/gps_outages.md)."""

from __future__ import annotations

import numpy as np

# Eyer et al. (2010), section 7: STK simulations of the flight attitude.
PAPER_OUTAGES_PER_ORBIT = (20, 50)
PAPER_OUTAGE_DURATION_S = (5.0, 360.0)


def antenna_off_zenith_deg(history: dict) -> np.ndarray:
    """The deputy's GPS antenna boresight off its zenith at each record [deg].

    The antenna sits on a face orthogonal to the thrust axis and is turned about that
    axis as near the zenith as it allows, so the angle is asin(|axis . zenith|).

    Parameters
    ----------
    history : dict of str to numpy.ndarray
        Columns ``axis_eci_{x,y,z}`` (unit thrust axis) and ``deputy_pos_eci_{x,y,z}_m`` [m].

    Returns
    -------
    numpy.ndarray
        Shape (N,) [deg].
    """
    axis = np.column_stack([history[f"axis_eci_{c}"] for c in "xyz"])
    r = np.column_stack([history[f"deputy_pos_eci_{c}_m"] for c in "xyz"])
    cos_axis_zenith = np.abs(np.sum(axis * r, axis=1)) / (np.linalg.norm(axis, axis=1) * np.linalg.norm(r, axis=1))
    return np.degrees(np.arcsin(np.clip(cos_axis_zenith, 0.0, 1.0)))


def outage_statistics(history: dict, period_s: float) -> dict | None:
    """Count and durations of the outages in the records (a warm start counts as outage).

    An outage runs from the first record without data to the first record with data
    again, so durations are resolved to the record period; one still running at the end
    counts with its length so far.

    Parameters
    ----------
    history : dict of str to numpy.ndarray
        Columns ``t_s`` [s] and ``gps_available`` (1 with data).
    period_s : float
        The chief's orbital period [s], for the count per orbit.

    Returns
    -------
    dict or None
        ``count``, ``per_orbit``, ``duration_min_s``, ``duration_median_s``,
        ``duration_max_s``, ``fraction_without_data`` and the paper's ranges
        (``paper_per_orbit``, ``paper_duration_s``); None without GPS records.

    Examples
    --------
    >>> import numpy as np
    >>> h = {"t_s": np.arange(0.0, 60.0, 5.0), "gps_available": np.array([1, 0, 0, 1] * 3)}
    >>> outage_statistics(h, 60.0)["per_orbit"], outage_statistics(h, 60.0)["duration_max_s"]
    (3.0, 10.0)
    """
    t = np.asarray(history.get("t_s", []), dtype=float)
    if t.size < 2 or "gps_available" not in history:
        return None
    avail = np.asarray(history["gps_available"]).astype(bool)
    step = np.diff(np.r_[1, avail.astype(int), 1])
    starts, ends = np.flatnonzero(step == -1), np.flatnonzero(step == 1)
    dt = float(np.median(np.diff(t)))
    # End of an outage: the first record with data (or one step past the last record).
    t_end = np.where(ends < t.size, t[np.minimum(ends, t.size - 1)], t[-1] + dt)
    dur = t_end - t[starts]
    orbits = (t[-1] - t[0] + dt) / period_s
    out = {
        "count": int(starts.size),
        "per_orbit": float(starts.size / orbits),
        "duration_min_s": float(dur.min()) if dur.size else None,
        "duration_median_s": float(np.median(dur)) if dur.size else None,
        "duration_max_s": float(dur.max()) if dur.size else None,
        "fraction_without_data": float(1.0 - avail.mean()),
        "paper_per_orbit": list(PAPER_OUTAGES_PER_ORBIT),
        "paper_duration_s": list(PAPER_OUTAGE_DURATION_S),
    }
    return out
