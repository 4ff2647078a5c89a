"""Checks of a flown mission's records: how far the thrust axis was from each firing's
direction when it started, and how long the filter's NEES stayed above its bound."""

from __future__ import annotations

import numpy as np
from scipy.stats import chi2

# State dimension of the formation EKF (chief and deputy inertial states): the NEES's
# degrees of freedom.
NEES_DOF = 12


def firing_axis_errors_deg(history: dict, firings: dict) -> np.ndarray:
    """Per firing: the angle between its thrust direction (the thruster's errors
    included) and the recorded thrust axis at the first record at or after its start
    (the last record for a firing after it).

    Parameters
    ----------
    history : dict of str to numpy.ndarray
        Columns ``t_s`` (N,) [s] and ``axis_eci_{x,y,z}`` (N,) (the thrust axis, ECI).
    firings : dict of str to numpy.ndarray
        Columns ``t_start_s`` (M,) [s] and ``dir_eci_{x,y,z}`` (M,) (each firing's thrust
        direction, ECI).

    Returns
    -------
    numpy.ndarray
        Shape (M,) [deg].

    Examples
    --------
    >>> import numpy as np
    >>> h = {"t_s": np.array([0.0, 5.0]), "axis_eci_x": np.array([1.0, 0.0]),
    ...      "axis_eci_y": np.array([0.0, 1.0]), "axis_eci_z": np.zeros(2)}
    >>> f = {"t_start_s": np.array([3.0]), "dir_eci_x": np.array([1.0]),
    ...      "dir_eci_y": np.array([1.0]), "dir_eci_z": np.array([0.0])}
    >>> firing_axis_errors_deg(h, f).round(6).tolist()
    [45.0]
    """
    t = np.asarray(history["t_s"])
    axis = np.column_stack([history[f"axis_eci_{a}"] for a in "xyz"])
    d = np.column_stack([firings[f"dir_eci_{a}"] for a in "xyz"])
    k = np.clip(np.searchsorted(t, np.asarray(firings["t_start_s"]) - 1e-9), 0, len(t) - 1)
    c = np.einsum("ij,ij->i", axis[k], d) / (np.linalg.norm(axis[k], axis=1) * np.linalg.norm(d, axis=1))
    return np.degrees(np.arccos(np.clip(c, -1.0, 1.0)))


def nees_excursions(history: dict, probability: float = 0.999) -> list[tuple[float, float, int]]:
    """Runs of consecutive records with the NEES above its chi-square bound (12 degrees
    of freedom, `NEES_DOF`) at `probability`. Records without a finite NEES end a run.

    Parameters
    ----------
    history : dict of str to numpy.ndarray
        Columns ``t_s`` (N,) [s] and ``nees`` (N,) [-].
    probability : float
        Probability of the chi-square bound [-], in (0, 1).

    Returns
    -------
    list of tuple of (float, float, int)
        Per run: its start time [s], its peak NEES [-] and its length [records].

    Examples
    --------
    >>> import numpy as np
    >>> h = {"t_s": np.arange(5.0) * 5.0, "nees": np.array([10.0, 40.0, 50.0, np.nan, 12.0])}
    >>> nees_excursions(h)
    [(5.0, 50.0, 2)]
    """
    bound = chi2.ppf(probability, NEES_DOF)
    t = np.asarray(history["t_s"])
    nees = np.asarray(history["nees"])
    above = np.isfinite(nees) & (nees > bound)
    out: list[tuple[float, float, int]] = []
    k = 0
    while k < len(t):
        if not above[k]:
            k += 1
            continue
        j = k
        while j + 1 < len(t) and above[j + 1]:
            j += 1
        out.append((float(t[k]), float(nees[k:j + 1].max()), j - k + 1))
        k = j + 1
    return out
