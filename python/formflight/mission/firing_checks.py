"""Checks of a flown mission's records: how far the thrust axis was from each firing's
direction when it started, and how long the filter's NEES stayed above its bound."""

from __future__ import annotations

import numpy as np
from scipy.stats import chi2

# State dimension of the formation EKF (chief and deputy inertial states): the NEES's
# degrees of freedom.
NEES_DOF = 12


def firing_axis_errors_deg(history: dict, firings: dict) -> np.ndarray:
    """Per firing: the angle [deg] between its thrust direction (the thruster's errors
    included) and the recorded thrust axis at the first record at or after its start."""
    t = np.asarray(history["t_s"])
    axis = np.column_stack([history[f"axis_eci_{a}"] for a in "xyz"])
    d = np.column_stack([firings[f"dir_eci_{a}"] for a in "xyz"])
    k = np.clip(np.searchsorted(t, np.asarray(firings["t_start_s"]) - 1e-9), 0, len(t) - 1)
    c = np.einsum("ij,ij->i", axis[k], d) / (np.linalg.norm(axis[k], axis=1) * np.linalg.norm(d, axis=1))
    return np.degrees(np.arccos(np.clip(c, -1.0, 1.0)))


def nees_excursions(history: dict, probability: float = 0.999) -> list[tuple[float, float, int]]:
    """Runs of consecutive records with the NEES above its chi-square bound at
    `probability`: (start [s], peak NEES, length in records). Records without a finite NEES
    end a run."""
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
