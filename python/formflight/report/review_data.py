"""The numbers of a review report, from a run's summary, time history, firing log and
scenario: configuration and provenance, navigation consistency, the burn log in the Hill
frame, tracking error per Hill axis, and propellant over time.

Nothing here reruns anything: every figure is read from the recorded columns (the names
are the runners': `est_err_rel_pos_eci_*_m`, `est_sigma_rel_pos_eci_*_m`, `nees`,
`rel_pos_hill_*_m`, `ref_pos_hill_*_m`, `mass_kg`, firings' `t_start_s`, `on_time_s`,
`dir_eci_*`, `cmd_hill_*_m_s2`)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

AXES = "xyz"
HILL_AXIS_NAMES = {"x": "radial", "y": "along-track", "z": "orbit normal"}
# The navigation filter's state: chief and deputy ECI position and velocity.
NEES_DOF = 12
NEES_PROBABILITY = 0.95


def flatten(d: Any, prefix: str = "") -> dict[str, Any]:
    """Dotted keys of a nested dict/list (scenario-file spelling: `navigation.gps.rel_pos_sigma_m`,
    `phases.3.formation.separation_m`).

    A list is walked by index only when it holds a dict or a list; a list of plain values
    (a vector such as a position) stays one leaf.

    Parameters
    ----------
    d : object
        Nested dicts and lists (a scenario's ``model_dump``), or a leaf value.
    prefix : str
        Put before every key: the path walked so far, ending with a dot when not empty.

    Returns
    -------
    dict of str to object
        Dotted key to leaf value.

    Examples
    --------
    >>> from formflight.report.review_data import flatten
    >>> flatten({"navigation": {"gps": {"rel_pos_sigma_m": 0.02}}, "phases": [{"orbits": 3}], "v": [1, 2]})
    {'navigation.gps.rel_pos_sigma_m': 0.02, 'phases.0.orbits': 3, 'v': [1, 2]}
    """
    out: dict[str, Any] = {}
    if isinstance(d, dict):
        for k, v in d.items():
            out.update(flatten(v, f"{prefix}{k}."))
    elif isinstance(d, list) and d and any(isinstance(v, (dict, list)) for v in d):
        for k, v in enumerate(d):
            out.update(flatten(v, f"{prefix}{k}."))
    else:
        out[prefix[:-1]] = d
    return out


def non_default_settings(scenario) -> dict[str, Any]:
    """Every setting of `scenario` whose value differs from the scenario model's default.

    Parameters
    ----------
    scenario : ScenarioBase
        A loaded scenario (a pydantic model).

    Returns
    -------
    dict of str to object
        Dotted key in the scenario file's spelling (see `flatten`) to its value in JSON form.
    """
    return {k: v for k, v in flatten(scenario.model_dump(mode="json", exclude_defaults=True)).items()
            if not (isinstance(v, dict) and not v)}


def _described(model, keys: tuple[str, ...], prefix: str) -> list[tuple[str, Any, str]]:
    fields = type(model).model_fields
    return [(f"{prefix}{k}", getattr(model, k), fields[k].description or "") for k in keys]


def noise_and_errors(scenario) -> list[tuple[str, Any, str]]:
    """(key, value, description) of every noise and error size the run drew from, and of the
    two worlds (truth and onboard models).

    Parameters
    ----------
    scenario : StationKeepingScenario or MissionScenario
        The scenario run; its ``navigation`` (the mode, and the GPS and EKF settings unless
        the mode is ``"perfect"``), ``thruster`` (magnitude and direction error sigmas, minimum
        on-time), ``dynamics`` (gravity degree, drag, step) and ``truth`` are read when present.

    Returns
    -------
    list of tuple of (str, object, str)
        Dotted key, value and the field's description, in that order; the last row, key
        ``"truth"``, gives the truth force model's settings, or says that the truth is the
        onboard model when the scenario has none.
    """
    rows: list[tuple[str, Any, str]] = []
    nav = getattr(scenario, "navigation", None)
    if nav is not None:
        rows.append(("navigation.mode", nav.mode, type(nav).model_fields["mode"].description or ""))
        if nav.mode != "perfect":
            rows += _described(nav.gps, tuple(type(nav.gps).model_fields), "navigation.gps.")
            rows += _described(nav.ekf, tuple(type(nav.ekf).model_fields), "navigation.ekf.")
    th = getattr(scenario, "thruster", None)
    if th is not None:
        rows += _described(th, ("magnitude_error_sigma_frac", "direction_error_sigma_deg", "min_on_time_s"), "thruster.")
    dyn = getattr(scenario, "dynamics", None)
    if dyn is not None:
        rows += _described(dyn, tuple(k for k in ("gravity_degree", "drag", "step_s") if k in type(dyn).model_fields),
                           "dynamics.")
    truth = getattr(scenario, "truth", None)
    rows.append(("truth", "as dynamics (the onboard model)" if truth is None else
                 ", ".join(f"{k} = {v}" for k, v in flatten(truth.model_dump(mode="json")).items()),
                 "Truth force model of the simulated world"))
    return rows


def caveats(scenario) -> list[str]:
    """Conditions a reader must know before comparing the figures with a flight or a paper.

    Parameters
    ----------
    scenario : StationKeepingScenario or MissionScenario
        The scenario run: a ``truth`` of None (the truth world is the onboard model) and
        perfect navigation each give a caveat.

    Returns
    -------
    list of str
        One sentence per caveat; empty when none applies.
    """
    out = []
    if getattr(scenario, "truth", "absent") is None:
        out.append("The truth world is the onboard model ([dynamics] zonal gravity): the flight software "
                   "knows the forces exactly, so navigation and tracking errors exclude model error.")
    nav = getattr(scenario, "navigation", None)
    if nav is not None and nav.mode == "perfect":
        out.append("Perfect navigation: the controller is given the true relative state; no estimation "
                   "error enters the tracking figures.")
    return out


@dataclass
class NavigationStats:
    """Estimation error of the relative position against the filter's own sigma."""

    samples: int
    rms_err_m: dict[str, float]          # per ECI axis
    within_3sigma: dict[str, float]      # fraction of samples with |error| <= 3 sigma
    nees_samples: int
    nees_mean: float
    nees_bounds: tuple[float, float]     # two-sided NEES_PROBABILITY interval of chi-square(12)
    nees_inside: float                   # fraction of NEES samples inside the bounds


def nees_bounds(dof: int = NEES_DOF, probability: float = NEES_PROBABILITY) -> tuple[float, float]:
    """Two-sided, equal-tailed interval of the chi-square distribution holding `probability`
    of the NEES samples of a consistent filter.

    Parameters
    ----------
    dof : int
        Degrees of freedom: the filter's state dimension (12: chief and deputy ECI position
        and velocity).
    probability : float
        Probability inside the interval [-], between 0 and 1.

    Returns
    -------
    tuple of (float, float)
        Lower and upper bound [-].

    Examples
    --------
    >>> from formflight.report.review_data import nees_bounds
    >>> tuple(round(b, 3) for b in nees_bounds(12, 0.95))
    (4.404, 23.337)
    """
    from scipy.stats import chi2

    tail = 0.5 * (1.0 - probability)
    return float(chi2.ppf(tail, dof)), float(chi2.ppf(1.0 - tail, dof))


def navigation_stats(history: dict) -> NavigationStats | None:
    """Estimation error of the relative position against the filter's sigma, and NEES
    consistency; None when the run had no filter (perfect navigation records no sigma).

    Parameters
    ----------
    history : dict of str to numpy.ndarray
        The run's time history, columns of shape (N,): ``est_err_rel_pos_eci_{x,y,z}_m``
        (estimate minus truth, deputy minus chief) [m], ``est_sigma_rel_pos_eci_{x,y,z}_m``
        (the filter's standard deviation) [m] and ``nees`` [-].

    Returns
    -------
    NavigationStats or None
        RMS error per ECI axis [m] and the fraction of samples within 3 sigma, over the
        records whose error is finite and whose three sigmas are positive; the NEES mean and
        the fraction inside `nees_bounds`, over the finite NEES samples (NaN when there is
        none). None when no sigma column is recorded or none is positive.
    """
    sig = np.column_stack([history.get(f"est_sigma_rel_pos_eci_{a}_m", np.zeros(0)) for a in AXES])
    if sig.size == 0 or not np.any(sig > 0):
        return None
    err = np.column_stack([history[f"est_err_rel_pos_eci_{a}_m"] for a in AXES])
    ok = np.all(np.isfinite(err), axis=1) & np.all(sig > 0, axis=1)
    e, s = err[ok], sig[ok]
    nees = np.asarray(history["nees"], dtype=float)
    nees = nees[np.isfinite(nees)]
    lo, hi = nees_bounds()
    return NavigationStats(
        samples=int(ok.sum()),
        rms_err_m={a: float(np.sqrt(np.mean(e[:, k] ** 2))) for k, a in enumerate(AXES)},
        within_3sigma={a: float(np.mean(np.abs(e[:, k]) <= 3 * s[:, k])) for k, a in enumerate(AXES)},
        nees_samples=int(nees.size), nees_mean=float(nees.mean()) if nees.size else math.nan,
        nees_bounds=(lo, hi), nees_inside=float(np.mean((nees >= lo) & (nees <= hi))) if nees.size else math.nan)


def hill_axes(chief_pos: np.ndarray, chief_vel: np.ndarray) -> np.ndarray:
    """(N, 3, 3) rows x radial, y = z x x, z along r x v: hill_from_eci per state.

    Parameters
    ----------
    chief_pos : numpy.ndarray, shape (N, 3)
        The chief's ECI position [m].
    chief_vel : numpy.ndarray, shape (N, 3)
        The chief's ECI velocity [m/s].

    Returns
    -------
    numpy.ndarray, shape (N, 3, 3)
        Per state the rotation from ECI to the chief's Hill frame [-]: its rows are the Hill
        unit vectors in ECI, so ``R @ v_eci`` gives a vector's Hill components.

    Examples
    --------
    >>> import numpy as np
    >>> from formflight.report.review_data import hill_axes
    >>> hill_axes(np.array([[7.0e6, 0.0, 0.0]]), np.array([[0.0, 7.5e3, 0.0]]))[0]
    array([[1., 0., 0.],
           [0., 1., 0.],
           [0., 0., 1.]])
    """
    x = chief_pos / np.linalg.norm(chief_pos, axis=1, keepdims=True)
    h = np.cross(chief_pos, chief_vel)
    z = h / np.linalg.norm(h, axis=1, keepdims=True)
    return np.stack([x, np.cross(z, x), z], axis=1)


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v, axis=1, keepdims=True)
    return np.divide(v, n, out=np.zeros_like(v), where=n > 0)


@dataclass
class BurnLog:
    """One row per firing: start [s], on-time [s], actual direction in Hill (unit), angle
    between it and the commanded direction [deg], nominal dV [m/s], and the summary row."""

    t_start_s: np.ndarray
    on_time_s: np.ndarray
    dir_hill: np.ndarray
    angle_deg: np.ndarray
    dv_m_s: np.ndarray
    phase_row: np.ndarray


def burn_log(history: dict, firings: dict, thrust_n: float) -> BurnLog:
    """The firing log in the chief's Hill frame (the true chief at the record the firing
    started on); dV = thrust * on-time / mass at the start (nominal thrust magnitude).

    The record a firing started on is the last one at or before its start time.

    Parameters
    ----------
    history : dict of str to numpy.ndarray
        The run's time history, columns of shape (N,): ``t_s`` [s],
        ``chief_pos_eci_{x,y,z}_m`` [m], ``chief_vel_eci_{x,y,z}_m_s`` [m/s], ``mass_kg``
        (the deputy's) [kg].
    firings : dict of str to numpy.ndarray
        The firing log, columns of shape (F,): ``t_start_s`` [s], ``on_time_s`` [s],
        ``dir_eci_{x,y,z}`` (the thrust direction as fired, ECI) [-],
        ``cmd_hill_{x,y,z}_m_s2`` (the commanded acceleration, Hill frame) [m/s^2] and,
        when present, ``phase_row`` (the summary row of each firing; 0 when absent).
    thrust_n : float
        The thruster's nominal thrust [N].

    Returns
    -------
    BurnLog
        One row per firing (empty arrays when the log has none); the angle to the command
        is NaN where the commanded acceleration is zero.
    """
    t0 = np.asarray(firings.get("t_start_s", np.zeros(0)), dtype=float)
    n = t0.size
    if n == 0:
        z = np.zeros(0)
        return BurnLog(z, z, np.zeros((0, 3)), z, z, z)
    t = np.asarray(history["t_s"], dtype=float)
    i = np.clip(np.searchsorted(t, t0, side="right") - 1, 0, t.size - 1)
    pos = np.column_stack([history[f"chief_pos_eci_{a}_m"][i] for a in AXES])
    vel = np.column_stack([history[f"chief_vel_eci_{a}_m_s"][i] for a in AXES])
    rot = hill_axes(pos, vel)
    d_eci = np.column_stack([firings[f"dir_eci_{a}"] for a in AXES])
    d_hill = _unit(np.einsum("nij,nj->ni", rot, d_eci))
    cmd = _unit(np.column_stack([firings[f"cmd_hill_{a}_m_s2"] for a in AXES]))
    cosang = np.clip(np.sum(d_hill * cmd, axis=1), -1.0, 1.0)
    angle = np.where(np.linalg.norm(cmd, axis=1) > 0, np.degrees(np.arccos(cosang)), np.nan)
    on = np.asarray(firings["on_time_s"], dtype=float)
    dv = thrust_n * on / np.asarray(history["mass_kg"], dtype=float)[i]
    row = np.asarray(firings.get("phase_row", np.zeros(n)), dtype=float)
    return BurnLog(t0, on, d_hill, angle, dv, row)


def tracking_by_axis(history: dict) -> np.ndarray:
    """(N, 3) deputy position minus reference in the Hill frame [m].

    Parameters
    ----------
    history : dict of str to numpy.ndarray
        The run's time history, columns of shape (N,): ``rel_pos_hill_{x,y,z}_m`` and
        ``ref_pos_hill_{x,y,z}_m`` [m].

    Returns
    -------
    numpy.ndarray, shape (N, 3)
        Tracking error per Hill axis (x radial, y along-track, z orbit normal) [m].
    """
    return np.column_stack([history[f"rel_pos_hill_{a}_m"] - history[f"ref_pos_hill_{a}_m"] for a in AXES])


@dataclass
class AxisRms:
    """RMS tracking error per Hill axis of one formation [m], keyed by axis letter."""

    name: str
    rms_all_m: dict[str, float]         # over the whole formation
    rms_after_entry_m: dict[str, float]  # first orbit skipped (the summary's convention)


def tracking_rms_by_axis(history: dict, formations: list[tuple[str, np.ndarray]], period_s: float) -> list[AxisRms]:
    """Per formation (name, record mask): RMS per Hill axis over all of it and after its first orbit.

    Parameters
    ----------
    history : dict of str to numpy.ndarray
        The run's time history, columns of shape (N,): ``t_s`` [s],
        ``rel_pos_hill_{x,y,z}_m`` and ``ref_pos_hill_{x,y,z}_m`` [m].
    formations : list of tuple of (str, numpy.ndarray)
        Each formation's name and boolean mask over the records, shape (N,).
    period_s : float
        The chief's orbital period [s]: the span skipped after a formation's first record.

    Returns
    -------
    list of AxisRms
        One per formation with at least one record, in the given order; a formation shorter
        than one orbit has its "after entry" RMS over all its records.
    """
    e = tracking_by_axis(history)
    t = np.asarray(history["t_s"], dtype=float)
    out = []
    for name, m in formations:
        idx = np.flatnonzero(m)
        if idx.size == 0:
            continue
        late = idx[t[idx] >= t[idx[0]] + period_s]
        late = late if late.size else idx
        out.append(AxisRms(name, {a: float(np.sqrt(np.mean(e[idx, k] ** 2))) for k, a in enumerate(AXES)},
                           {a: float(np.sqrt(np.mean(e[late, k] ** 2))) for k, a in enumerate(AXES)}))
    return out


def vehicle(scenario) -> tuple[float, float, float]:
    """(thrust [N], wet mass [kg], propellant [kg]) of the deputy.

    Parameters
    ----------
    scenario : StationKeepingScenario or MissionScenario
        The scenario run (``thruster.thrust_n``, ``deputy.wet_mass_kg``,
        ``thruster.propellant_kg``).

    Returns
    -------
    tuple of (float, float, float)
        Thrust [N], wet mass [kg] and propellant mass at the start [kg].
    """
    return float(scenario.thruster.thrust_n), float(scenario.deputy.wet_mass_kg), float(scenario.thruster.propellant_kg)
