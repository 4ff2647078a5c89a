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
import math

import numpy as np
from scipy.optimize import minimize

from formflight import _core
from formflight.fiona.handoff import fly_supervised_formation
from formflight.fiona.settings import FionaConfig, FormationSpec
from formflight.frames import eci_from_rel_hill
from formflight.maneuvers.baseline import impulsive_cost
from formflight.maneuvers.transfer import transfer_problem

# Grid extremes (issue 14): along-track +-2 km, radial +-500 m, cross-track +-500 m, 0.5 m/s.
ALONG_TRACK_M = 2000.0
RADIAL_M = 500.0
CROSS_TRACK_M = 500.0
SPEED_M_S = 0.5


def grid_offsets() -> list[np.ndarray]:
    """Initial offsets [m, m/s, Hill] from the reference: every combination of
    {-, 0, +} extreme position offsets (26 without the origin), the six velocity errors
    of 0.5 m/s along the axes, and four position corners with 0.5 m/s along a diagonal."""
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


def reference_start(config: FionaConfig, formation: FormationSpec, chief0) -> np.ndarray:
    """The formation's reference state at the start [m, m/s, Hill]."""
    return np.asarray(_core.formation_reference_state(
        formation.kind, float(formation.separation_m), math.radians(formation.phase_deg),
        formation.reference_model(config.e), np.asarray(chief0, dtype=float), config.gravity.mu))


def two_impulse_optimum_m_s(config: FionaConfig, chief0, deputy0, formation: FormationSpec, duration_s: float) -> float:
    """Fuel-optimal impulsive two-impulse HCW dV [m/s] from (chief0, deputy0) to the
    formation's reference at `duration_s`, the impulse times free in the window."""
    p = transfer_problem(config, chief0, deputy0, formation, duration_s)

    def cost(t):
        return impulsive_cost(p, t, fit=False)

    grid = np.linspace(0.0, p.duration_s, 61)
    best = min(((cost((a, b)), a, b) for i, a in enumerate(grid) for b in grid[i + 1:]), key=lambda r: r[0])
    res = minimize(cost, [best[1], best[2]], method="Nelder-Mead", options=dict(xatol=0.5, fatol=1e-10, maxiter=400))
    return float(min(best[0], res.fun))


def fly_offset(config: FionaConfig, formation: FormationSpec, offset, orbits: int, **handoff) -> dict:
    """Fly `orbits` orbits of supervised station keeping from the reference plus `offset`.
    Returns the convergence time (the last instant the deputy is not yet station keeping
    within 1 m of its reference) and the dV figures."""
    c0 = config.chief_state0()
    x0 = reference_start(config, formation, c0) + np.asarray(offset, dtype=float)
    d0 = eci_from_rel_hill(c0, x0)
    sim = _core.FormationSimulation(config.core_dict(), c0, d0)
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


def station_keeping_cost_per_s(config: FionaConfig, formation: FormationSpec, orbits: int) -> float:
    """dV per second [m/s/s] of holding the formation from its reference (no offset)."""
    r = fly_offset(config, formation, np.zeros(6), orbits)
    return r["dv_m_s"] / (orbits * config.period_s)


def correction_ratio(run: dict, sk_cost_per_s: float) -> float | None:
    """(run dV - station keeping of its station-keeping time) / two-impulse optimum."""
    if run["two_impulse_optimum_m_s"] is None:
        return None
    return (run["dv_m_s"] - sk_cost_per_s * run["station_keeping_s"]) / run["two_impulse_optimum_m_s"]
