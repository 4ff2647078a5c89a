"""Region of attraction of the supervised station keeping: a grid of initial offsets from
a formation's reference, each flown with the hand-off sequencer, with its convergence
time and its correction dV beside the HCW two-impulse optimum for the same correction.

The correction's dV is the run's dV minus the station-keeping cost of the orbits spent
station keeping (measured on the same formation started on its reference), so the cost
of holding the formation against J2 during the transfer is charged to the correction.
The yardstick is the fuel-optimal impulsive two-impulse HCW transfer from the true start
state to the reference over the same window as the flown correction (impulse times free
in the window), found by a grid of time pairs refined by Nelder-Mead.
"""

from __future__ import annotations

import itertools
import json
import math

import numpy as np
from scipy.optimize import minimize

from formflight import _core
from formflight.fiona.handoff import fly_supervised_formation
from formflight.fiona.settings import FionaConfig, FormationSpec
from formflight.gravity import Gravity
from formflight.maneuvers.baseline import impulsive_cost
from formflight.maneuvers.transfer import transfer_problem
from formflight.runners.chief_start import chief_start
from formflight.scenario.common import EARTH_MU_M3_S2, RelativeState
from formflight.scenario.station_keeping import Formation, StationKeepingScenario

_REL_KEYS = tuple(RelativeState.model_fields)
# Grid extremes (issue 14): along-track +-2 km, radial +-500 m, cross-track +-500 m, 0.5 m/s.
ALONG_TRACK_M = 2000.0
RADIAL_M = 500.0
CROSS_TRACK_M = 500.0
SPEED_M_S = 0.5


def grid_offsets() -> list[np.ndarray]:
    """The grid of initial offsets from the reference a region-of-attraction study flies.

    Every combination of {-, 0, +} extreme position offsets (radial `RADIAL_M`, along
    track `ALONG_TRACK_M`, cross track `CROSS_TRACK_M`; 26 without the origin), the six
    velocity errors of `SPEED_M_S` along the axes, and four position corners with
    `SPEED_M_S` along a diagonal.

    Returns
    -------
    list of numpy.ndarray
        36 offsets, each shape (6,) [m, m/s], chief Hill frame.

    Examples
    --------
    >>> g = grid_offsets()
    >>> len(g), g[0].tolist()
    (36, [-500.0, -2000.0, -500.0, 0.0, 0.0, 0.0])
    """
    out = []
    for x, y, z in itertools.product((-RADIAL_M, 0.0, RADIAL_M), (-ALONG_TRACK_M, 0.0, ALONG_TRACK_M),
                                     (-CROSS_TRACK_M, 0.0, CROSS_TRACK_M)):
        if x or y or z:
            out.append(np.array([x, y, z, 0.0, 0.0, 0.0]))
    for k in range(3):
        for s in (-1.0, 1.0):
            v = np.zeros(6)
            v[3 + k] = s * SPEED_M_S
            out.append(v)
    for sx, sy, sz in ((1, 1, 1), (-1, 1, -1), (1, -1, -1), (-1, -1, 1)):
        d = np.array([sx, sy, sz], dtype=float) / math.sqrt(3.0)
        out.append(np.concatenate([[sx * RADIAL_M, sy * ALONG_TRACK_M, sz * CROSS_TRACK_M], SPEED_M_S * d]))
    return out


def study_scenario(formation: Formation, scenario: StationKeepingScenario | None = None) -> StationKeepingScenario:
    """The scenario of a region-of-attraction run: `scenario` (default the paper's
    settings, perfect navigation) holding `formation`.

    Parameters
    ----------
    formation : Formation
        The formation the offsets are taken from.
    scenario : StationKeepingScenario, optional
        The other settings.

    Returns
    -------
    StationKeepingScenario

    Examples
    --------
    >>> study_scenario(Formation(kind="pco", separation_m=100.0)).formation.kind
    'pco'
    """
    sc = StationKeepingScenario() if scenario is None else scenario
    return sc.model_copy(update={"formation": formation})


def reference_start(scenario: StationKeepingScenario) -> np.ndarray:
    """The formation's reference state at the chief's start.

    Parameters
    ----------
    scenario : StationKeepingScenario
        Its chief and formation.

    Returns
    -------
    numpy.ndarray, shape (6,)
        Relative state in the chief's Hill frame [m, m/s], as the station keeping's first
        tick computes it.
    """
    f = scenario.formation
    c0 = chief_start(scenario, Gravity.egm2008(scenario.dynamics.gravity_degree)).state_eci
    return np.asarray(_core.formation_reference_state(
        f.kind, float(f.separation_m), math.radians(f.phase_deg), f.resolved_reference(scenario.chief.e),
        np.asarray(c0, dtype=float), EARTH_MU_M3_S2))


def two_impulse_optimum_m_s(config: FionaConfig, chief0, deputy0, formation: FormationSpec, duration_s: float) -> float:
    """Fuel-optimal impulsive two-impulse HCW dV to the formation's reference, the
    impulse times free in the window: the best of a 61-point grid of time pairs, refined
    by Nelder-Mead (no check that finite burns would fit).

    Parameters
    ----------
    config : FionaConfig
        The settings (the HCW rate is the Keplerian mean motion).
    chief0, deputy0 : array_like, shape (6,)
        ECI states at the start [m, m/s].
    formation : FormationSpec
        The target formation; its reference is taken at the window's end.
    duration_s : float
        Window [s], a whole multiple of `config.step_s`.

    Returns
    -------
    float
        |dv1| + |dv2| [m/s].

    Examples
    --------
    >>> two_impulse_optimum_m_s(config, c0, d0, FormationSpec("ato", 1000.0), 5800.0)  # doctest: +SKIP
    """
    p = transfer_problem(config, chief0, deputy0, formation, duration_s)

    def cost(t):
        return impulsive_cost(p, t, fit=False)

    grid = np.linspace(0.0, p.duration_s, 61)
    best = min(((cost((a, b)), a, b) for i, a in enumerate(grid) for b in grid[i + 1:]), key=lambda r: r[0])
    res = minimize(cost, [best[1], best[2]], method="Nelder-Mead", options=dict(xatol=0.5, fatol=1e-10, maxiter=400))
    return float(min(best[0], res.fun))


def fly_offset(scenario: StationKeepingScenario, offset, orbits: int, **handoff) -> dict:
    """Fly `orbits` orbits of supervised station keeping from the reference plus `offset`.

    Parameters
    ----------
    scenario : StationKeepingScenario
        The settings and the formation (see `study_scenario`); the simulation is the one
        its core configuration builds, the deputy started at the offset.
    offset : array_like, shape (6,)
        Start minus the reference, chief Hill frame [m, m/s].
    orbits : int
        Orbits flown [-].
    **handoff
        Keyword arguments of `fly_supervised_formation` (default: its defaults).

    Returns
    -------
    dict
        The convergence time (the last instant the deputy is not yet station keeping
        within 1 m of its reference) in `converged_orbits`, the run's `dv_m_s` [m/s], the
        hand-off count, the correction window [s] and the two-impulse optimum [m/s] for it.
    """
    from formflight.runners.fiona_runner import fiona_config, lqr_gain_of

    x0 = reference_start(scenario) + np.asarray(offset, dtype=float)
    deputy = scenario.deputy.model_copy(update={"initial": RelativeState(**dict(zip(_REL_KEYS, map(float, x0))))})
    sc = scenario.model_copy(update={"orbits": int(orbits), "deputy": deputy})
    sim, _ = _core.station_keeping_simulation(json.dumps(sc.to_core()), 0, 0, lqr_gain_of(sc))
    # The planner's settings (timing, thruster, onboard model) until it reads the core's.
    config = fiona_config(sc, 0)
    c0, d0 = sim.chief(), sim.deputy()
    formation = sc.formation.spec()
    spans = []

    def fly(phase):
        s = sim.run_phase(phase)
        spans.append((phase["kind"], s["start_s"], s["end_s"]))
        return s

    period = config.period_s
    summary = fly_supervised_formation(sim, config, formation, orbits * period, period, fly=fly, **handoff)
    h, _ = sim.records()
    t, err = h["t_s"], h["tracking_error_m"]
    k = h["phase_index"].astype(int)
    kinds = np.array([spans[i][0] for i in k])
    bad = (kinds != "station_keeping") | (err >= 1.0)
    t_conv = float(t[bad][-1]) if bad.any() else 0.0
    sk_s = sum(b - a for kind, a, b in spans if kind == "station_keeping")
    out = dict(offset=[float(v) for v in offset], dv_m_s=summary.dv_m_s, handoffs=len(summary.handoffs),
               converged_orbits=t_conv / period, final_max_error_m=float(err[t > t[-1] - period].max()),
               station_keeping_s=sk_s, correction_window_s=None, two_impulse_optimum_m_s=None)
    if summary.handoffs:
        w = summary.handoffs[0].duration_s
        out["correction_window_s"] = w
        out["two_impulse_optimum_m_s"] = two_impulse_optimum_m_s(config, c0, d0, formation, w)
    return out


def station_keeping_cost_per_s(scenario: StationKeepingScenario, orbits: int) -> float:
    """The cost of holding the scenario's formation from its reference (no offset).

    Parameters
    ----------
    scenario : StationKeepingScenario
        The settings and the formation.
    orbits : int
        Orbits flown [-].

    Returns
    -------
    float
        dV per second of station keeping [m/s per s].

    Examples
    --------
    >>> sc = study_scenario(Formation(kind="ato", separation_m=1000.0))
    >>> station_keeping_cost_per_s(sc, 3)  # doctest: +SKIP
    """
    from formflight.runners.fiona_runner import fiona_config

    r = fly_offset(scenario, np.zeros(6), orbits)
    return r["dv_m_s"] / (orbits * fiona_config(scenario, 0).period_s)


def correction_ratio(run: dict, sk_cost_per_s: float) -> float | None:
    """The correction's dV over the two-impulse optimum for it.

    Parameters
    ----------
    run : dict
        A record of `fly_offset` (``dv_m_s`` [m/s], ``station_keeping_s`` [s],
        ``two_impulse_optimum_m_s`` [m/s]).
    sk_cost_per_s : float
        Station-keeping cost [m/s per s] (`station_keeping_cost_per_s`).

    Returns
    -------
    float or None
        (run dV - `sk_cost_per_s` x its station-keeping time) / the optimum [-]; None for
        a run without a hand-off.

    Examples
    --------
    >>> correction_ratio({"dv_m_s": 1.0, "station_keeping_s": 1000.0,
    ...                   "two_impulse_optimum_m_s": 0.5}, 1e-4)
    1.8
    """
    if run["two_impulse_optimum_m_s"] is None:
        return None
    return (run["dv_m_s"] - sk_cost_per_s * run["station_keeping_s"]) / run["two_impulse_optimum_m_s"]
