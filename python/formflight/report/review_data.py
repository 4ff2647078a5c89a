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
    `phases.3.formation.separation_m`)."""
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
    """Every setting of `scenario` whose value differs from the scenario model's default."""
    return {k: v for k, v in flatten(scenario.model_dump(mode="json", exclude_defaults=True)).items()
            if not (isinstance(v, dict) and not v)}


def _described(model, keys: tuple[str, ...], prefix: str) -> list[tuple[str, Any, str]]:
    fields = type(model).model_fields
    return [(f"{prefix}{k}", getattr(model, k), fields[k].description or "") for k in keys]


def noise_and_errors(scenario) -> list[tuple[str, Any, str]]:
    """(key, value, description) of every noise and error size the run drew from, and of the
    two worlds (truth and onboard models)."""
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
    """Conditions a reader must know before comparing the figures with a flight or a paper."""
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
    from scipy.stats import chi2

    tail = 0.5 * (1.0 - probability)
    return float(chi2.ppf(tail, dof)), float(chi2.ppf(1.0 - tail, dof))


def navigation_stats(history: dict) -> NavigationStats | None:
    """None when the run had no filter (perfect navigation records no sigma)."""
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
    """(N, 3, 3) rows x radial, y = z x x, z along r x v: hill_from_eci per state."""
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
    started on); dV = thrust * on-time / mass at the start (nominal thrust magnitude)."""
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
    """(N, 3) deputy position minus reference in the Hill frame [m]."""
    return np.column_stack([history[f"rel_pos_hill_{a}_m"] - history[f"ref_pos_hill_{a}_m"] for a in AXES])


@dataclass
class AxisRms:
    name: str
    rms_all_m: dict[str, float]         # over the whole formation
    rms_after_entry_m: dict[str, float]  # first orbit skipped (the summary's convention)


def tracking_rms_by_axis(history: dict, formations: list[tuple[str, np.ndarray]], period_s: float) -> list[AxisRms]:
    """Per formation (name, record mask): RMS per Hill axis over all of it and after its first orbit."""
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
    """(thrust [N], wet mass [kg], propellant [kg]) of the deputy."""
    return float(scenario.thruster.thrust_n), float(scenario.deputy.wet_mass_kg), float(scenario.thruster.propellant_kg)
