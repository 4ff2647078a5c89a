"""The baseline: an impulsive two-burn HCW transfer (in the manner of Vaddi et al., 2005).

Two impulses at times t1 < t2 inside the maneuver window take the deputy from its state
at the start to the target reference at the end under the HCW model (eq. 28 with zero
burn durations). The impulse times are the ones that minimize the impulsive delta-v
|dv1| + |dv2| in that model: the fuel-optimal two-impulse HCW transfer, found by a grid
over the window refined by a local search. Each impulse is then flown as a finite burn of
on-time |dv| / U_max centred on its impulse time, along the impulse direction, in the
high-fidelity propagation. Nothing about the real environment enters the plan, which is
why it overshoots.

Vaddi, S. S., Alfriend, K. T., Vadali, S. R., Sengupta, P. (2005). Formation establishment
and reconfiguration using impulsive control. JGCD 28(2), 262-268.
"""

from __future__ import annotations

import time

import numpy as np
from scipy.optimize import minimize

from formflight.maneuvers.plans import Burn, ManeuverPlan
from formflight.maneuvers.transfer import (
    TransferProblem,
    burns_as_core,
    evaluate,
    impulsive_solution,
)

# Grid over the window for the impulse times [fraction of the duration].
_GRID_POINTS = 40


def _centred_fits(p: TransferProblem, t1: float, t2: float, dv1, dv2) -> bool:
    """Both centred burns inside the window and apart."""
    d1 = np.linalg.norm(dv1) / p.u_max_m_s2
    d2 = np.linalg.norm(dv2) / p.u_max_m_s2
    return bool(t1 - 0.5 * d1 >= 0.0 and t2 + 0.5 * d2 <= p.duration_s and t1 + 0.5 * d1 <= t2 - 0.5 * d2)


def impulsive_cost(p: TransferProblem, t, fit: bool = True) -> float:
    """The impulsive HCW delta-v of a two-impulse transfer at given impulse times.

    Parameters
    ----------
    p : TransferProblem
        The transfer.
    t : sequence of float, length 2
        Impulse times t1, t2 [s] from the maneuver start.
    fit : bool
        Also require both burns of on-time |dv| / U_max, centred on the impulse times, to
        lie inside the window without overlapping.

    Returns
    -------
    float
        |dv1| + |dv2| [m/s]; infinite unless ``0 <= t1 < t2 <= duration_s``, where eq. 28
        is singular, or (with `fit`) where the centred burns do not fit.

    Examples
    --------
    >>> from formflight.fiona.settings import FionaConfig, FormationSpec
    >>> from formflight.maneuvers import formation_start_states, transfer_problem
    >>> cfg = FionaConfig()
    >>> c0, d0 = formation_start_states(cfg, FormationSpec("ato", 1000.0))  # doctest: +SKIP
    >>> p = transfer_problem(cfg, c0, d0, FormationSpec("ato", 500.0), 5800.0)  # doctest: +SKIP
    >>> impulsive_cost(p, (600.0, 5200.0))  # doctest: +SKIP
    """
    t1, t2 = float(t[0]), float(t[1])
    if not (0.0 <= t1 < t2 <= p.duration_s):
        return np.inf
    try:
        dv1, dv2 = impulsive_solution(p, (t1, t2))
    except ValueError:
        return np.inf
    if fit and not _centred_fits(p, t1, t2, dv1, dv2):
        return np.inf
    return float(np.linalg.norm(dv1) + np.linalg.norm(dv2))


def impulse_time_grid(p: TransferProblem) -> list[tuple[float, float, float]]:
    """The impulsive cost over a grid of impulse-time pairs (39 interior points of the
    window, t1 < t2), where both centred burns fit.

    Parameters
    ----------
    p : TransferProblem
        The transfer.

    Returns
    -------
    list of tuple of (float, float, float)
        (impulsive delta-v [m/s], t1 [s], t2 [s]), cheapest first.

    Raises
    ------
    ValueError
        No pair of grid times fits both burns in the window.

    Examples
    --------
    >>> from formflight.fiona.settings import FionaConfig, FormationSpec
    >>> from formflight.maneuvers import formation_start_states, transfer_problem
    >>> cfg = FionaConfig()
    >>> c0, d0 = formation_start_states(cfg, FormationSpec("ato", 1000.0))  # doctest: +SKIP
    >>> p = transfer_problem(cfg, c0, d0, FormationSpec("ato", 500.0), 5800.0)  # doctest: +SKIP
    >>> cost, t1, t2 = impulse_time_grid(p)[0]  # doctest: +SKIP
    """
    T = p.duration_s
    grid = np.linspace(0.0, T, _GRID_POINTS + 1)[1:-1]
    out = []
    for i, t1 in enumerate(grid):
        for t2 in grid[i + 1:]:
            c = impulsive_cost(p, (t1, t2))
            if np.isfinite(c):
                out.append((c, float(t1), float(t2)))
    if not out:
        raise ValueError(f"duration_s = {T}: no pair of impulse times fits both burns in the window")
    return sorted(out)


def refine_impulse_times(p: TransferProblem, t) -> tuple[float, float]:
    """Local refinement of impulse times by Nelder-Mead on `impulsive_cost` (derivative
    free: the cost has kinks where a burn touches the window edge).

    Parameters
    ----------
    p : TransferProblem
        The transfer.
    t : sequence of float, length 2
        Impulse times to start from [s].

    Returns
    -------
    tuple of (float, float)
        The refined times [s]; `t` itself if the search found nothing cheaper.

    Examples
    --------
    >>> from formflight.fiona.settings import FionaConfig, FormationSpec
    >>> from formflight.maneuvers import formation_start_states, transfer_problem
    >>> cfg = FionaConfig()
    >>> c0, d0 = formation_start_states(cfg, FormationSpec("ato", 1000.0))  # doctest: +SKIP
    >>> p = transfer_problem(cfg, c0, d0, FormationSpec("ato", 500.0), 5800.0)  # doctest: +SKIP
    >>> refine_impulse_times(p, (600.0, 5200.0))  # doctest: +SKIP
    """
    T = p.duration_s
    t = np.asarray(t, dtype=float)
    res = minimize(lambda x: impulsive_cost(p, x), t, method="Nelder-Mead",
                   options=dict(xatol=0.5, fatol=1e-9, maxiter=400,
                                initial_simplex=t + np.array([[0, 0], [T / 80, 0], [0, T / 80]])))
    best = res.x if np.isfinite(res.fun) and res.fun <= impulsive_cost(p, t) else t
    return float(best[0]), float(best[1])


def optimal_impulse_times(p: TransferProblem) -> tuple[float, float]:
    """Impulse times minimizing the impulsive HCW delta-v over the window: the grid's
    cheapest pair (`impulse_time_grid`), refined (`refine_impulse_times`).

    Parameters
    ----------
    p : TransferProblem
        The transfer.

    Returns
    -------
    tuple of (float, float)
        t1, t2 [s] from the maneuver start.

    Raises
    ------
    ValueError
        No pair of impulse times fits both burns in the window.

    Examples
    --------
    >>> from formflight.fiona.settings import FionaConfig, FormationSpec
    >>> from formflight.maneuvers import formation_start_states, transfer_problem
    >>> cfg = FionaConfig()
    >>> c0, d0 = formation_start_states(cfg, FormationSpec("ato", 1000.0))  # doctest: +SKIP
    >>> p = transfer_problem(cfg, c0, d0, FormationSpec("ato", 500.0), 5800.0)  # doctest: +SKIP
    >>> t1, t2 = optimal_impulse_times(p)  # doctest: +SKIP
    """
    _, t1, t2 = impulse_time_grid(p)[0]
    return refine_impulse_times(p, (t1, t2))


def centred_burns(p: TransferProblem, times_s) -> tuple[list[dict], np.ndarray, np.ndarray]:
    """Core burns realizing the impulses at `times_s` as finite burns centred on them,
    each of on-time |dv| / U_max along its impulse (zero impulses give no burn).

    Parameters
    ----------
    p : TransferProblem
        The transfer.
    times_s : sequence of float, length 2
        Impulse times [s] from the maneuver start.

    Returns
    -------
    burns : list of dict
        Core burn dicts (``start_s``, ``duration_s`` [s], ``direction_hill`` unit vector).
    impulses : numpy.ndarray
        Shape (2, 3) [m/s], chief Hill frame.
    on_times : numpy.ndarray
        Shape (2,) [s].

    Examples
    --------
    >>> from formflight.fiona.settings import FionaConfig, FormationSpec
    >>> from formflight.maneuvers import formation_start_states, transfer_problem
    >>> cfg = FionaConfig()
    >>> c0, d0 = formation_start_states(cfg, FormationSpec("ato", 1000.0))  # doctest: +SKIP
    >>> p = transfer_problem(cfg, c0, d0, FormationSpec("ato", 500.0), 5800.0)  # doctest: +SKIP
    >>> burns, dv, on = centred_burns(p, optimal_impulse_times(p))  # doctest: +SKIP
    """
    dv1, dv2 = impulsive_solution(p, times_s)
    dv = np.vstack([dv1, dv2])
    mag = np.linalg.norm(dv, axis=1)
    on = mag / p.u_max_m_s2
    dirs = dv / np.where(mag > 0, mag, 1.0)[:, None]
    starts = [times_s[0] - 0.5 * on[0], times_s[1] - 0.5 * on[1]]
    return burns_as_core(starts, on, dirs), dv, on


def plan_baseline(p: TransferProblem) -> ManeuverPlan:
    """The baseline plan of a transfer problem: the fuel-optimal impulsive HCW times,
    flown as centred finite burns, with the arrival error of the J2..J6 planning
    propagation (thrust errors off).

    Parameters
    ----------
    p : TransferProblem
        The transfer.

    Returns
    -------
    ManeuverPlan
        ``method = "baseline"``; `info` holds the impulse times [s], the impulses [m/s,
        Hill], the impulsive dV [m/s], the HCW rate [rad/s] and the planning time [s].

    Raises
    ------
    ValueError
        No pair of impulse times fits both burns in the window, or the propagation of the
        plan failed.

    Examples
    --------
    >>> from formflight.fiona.settings import FionaConfig, FormationSpec
    >>> from formflight.maneuvers import formation_start_states, transfer_problem
    >>> cfg = FionaConfig()
    >>> c0, d0 = formation_start_states(cfg, FormationSpec("ato", 1000.0))  # doctest: +SKIP
    >>> p = transfer_problem(cfg, c0, d0, FormationSpec("ato", 500.0), 5800.0)  # doctest: +SKIP
    >>> plan_baseline(p).method  # doctest: +SKIP
    'baseline'
    """
    t0 = time.perf_counter()
    times = optimal_impulse_times(p)
    burns, dv, on = centred_burns(p, times)
    err, dvs = evaluate(p, [burns])
    return ManeuverPlan(
        burns=[Burn.from_dict(b) for b in burns], duration_s=p.duration_s, method="baseline", target=p.target,
        target_rel_hill=p.target_rel_hill, predicted_error_hill=err[0], predicted_dv_m_s=float(dvs[0]),
        mass_kg=p.mass_kg, info=dict(impulse_times_s=list(times), impulses_hill_m_s=dv.tolist(),
                  impulsive_dv_m_s=float(np.linalg.norm(dv, axis=1).sum()), hcw_rate_rad_s=p.n_rad_s,
                  planning_time_s=time.perf_counter() - t0),
    )
