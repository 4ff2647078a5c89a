"""Fuel-optimal finite-thrust correction as a linear program: many short burns.

A two-burn plan realizes each impulse as one burn. For a correction of metres per
second at 5 mN on 7 kg (7.1e-4 m/s^2) a burn lasts a third of an orbit and the eq. 28
finite burns either cannot stay near the impulses or waste half the propellant. Here the
window is cut into segments of `segment_s`; in each the thruster may fire along one Hill
direction for up to the whole segment. Under HCW a burn in segment k acts, to first
order, as an impulse at its midpoint, so the arrival state is linear in the segment
impulses. Each impulse is a non-negative combination of fixed unit directions d_j
(26: the faces, edges and corners of a cube), and

    minimize  sum_kj m_kj   subject to   sum_kj Phi(T - t_k - segment/2) B d_j m_kj = x_aim - Phi(T) x0,
                                         sum_j m_kj <= U_max segment,   m_kj >= 0

is a linear program (HiGHS). Its cost bounds the flown cost from above: the burn of
segment k delivers |sum_j m_kj d_j| <= sum_j m_kj. With unlimited thrust the program's
optimum is the impulsive multi-impulse optimum over the directions, which is at most the
two-impulse optimum (plus the direction set's covering loss, at most 1 / cos 27.4 deg - 1 =
12.6 % halfway between a face and a corner direction, none for tangential, radial or normal
burns).
The plan is then flown in the J2..J6 propagation and the aim point corrected by the
arrival error (as `optimized` does), so the J2 and nonlinear errors of the linear model
do not reach the arrival.
"""

from __future__ import annotations

import itertools
import time

import numpy as np
from scipy.optimize import linprog

from formflight import relative as rel
from formflight.maneuvers.plans import Burn, ManeuverPlan
from formflight.maneuvers.transfer import TransferProblem, burns_as_core, evaluate

# Shortest burn kept [s]: shorter ones carry < 1.5e-4 m/s and would only multiply the
# re-plans of a closed-loop correction.
_SHORTEST_S = 0.2

_DIRECTIONS = np.array([d for d in itertools.product((-1.0, 0.0, 1.0), repeat=3) if any(d)])
_DIRECTIONS /= np.linalg.norm(_DIRECTIONS, axis=1)[:, None]


def _segment_matrices(p: TransferProblem, segment_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Segment starts (K,) [s] and the arrival-state effect of a unit impulse along each
    direction in each segment (6, K * 26)."""
    starts = np.arange(0.0, p.duration_s - segment_s + 1e-9, segment_s)
    stm = rel.hcw_stm(p.n_rad_s, p.duration_s - starts - 0.5 * segment_s)  # (K, 6, 6)
    # Phi B d: the velocity columns of the STM times the direction.
    eff = np.einsum("kij,dj->ikd", stm[:, :, 3:], _DIRECTIONS)
    return starts, eff.reshape(6, -1)


def solve_segment_impulses(p: TransferProblem, segment_s: float, aim=None,
                           least_miss: bool = False) -> tuple[np.ndarray, np.ndarray, float]:
    """Solve the linear program of the module notes (HiGHS): the segment impulses taking
    ``p.rel0`` to `aim` at the end under HCW, each segment's impulse at most U_max times
    `segment_s`.

    Parameters
    ----------
    p : TransferProblem
        The transfer (its HCW rate, start state, target and U_max).
    segment_s : float
        Segment length [s]; the segments start every `segment_s` from 0 while a whole
        segment fits in the window.
    aim : array_like, shape (6,), optional
        The Hill relative state aimed at [m, m/s]; default ``p.target_rel_hill``.
    least_miss : bool
        Make the arrival condition a penalty: the program then always has a solution, the
        reachable state nearest the aim (the miss, velocity rows scaled by 1/n, in the L1
        sense, at the least delta-v among the nearest).

    Returns
    -------
    starts : numpy.ndarray
        Segment starts, shape (K,) [s].
    impulses : numpy.ndarray
        Shape (K, 3) [m/s], chief Hill frame.
    cost : float
        The program's cost, the sum of the direction weights [m/s] (an upper bound of
        the sum of |impulse|).

    Raises
    ------
    ValueError
        The thrust cannot reach the aim in the window (without `least_miss`), or the
        solver failed.

    Examples
    --------
    >>> from formflight.fiona.settings import FionaConfig, FormationSpec
    >>> from formflight.maneuvers import formation_start_states, transfer_problem
    >>> cfg = FionaConfig()
    >>> c0, d0 = formation_start_states(cfg, FormationSpec("ato", 1000.0))  # doctest: +SKIP
    >>> p = transfer_problem(cfg, c0, d0, FormationSpec("ato", 500.0), 5800.0)  # doctest: +SKIP
    >>> starts, imp, cost = solve_segment_impulses(p, 60.0)  # doctest: +SKIP
    """
    starts, eff = _segment_matrices(p, segment_s)
    x_aim = p.target_rel_hill if aim is None else np.asarray(aim, dtype=float)
    rhs = x_aim - rel.hcw_stm(p.n_rad_s, p.duration_s) @ p.rel0
    k, nd = len(starts), len(_DIRECTIONS)
    # Rows scaled to comparable size: positions in m, velocities in m/s times 1/n.
    scale = np.array([1.0, 1.0, 1.0, 1 / p.n_rad_s, 1 / p.n_rad_s, 1 / p.n_rad_s])
    a_ub = np.kron(np.eye(k), np.ones((1, nd)))
    cap = p.u_max_m_s2 * segment_s
    a_eq, cost = eff * scale[:, None], np.ones(k * nd)
    if least_miss:
        # Slacks s+ - s- on each scaled arrival row; a metre of miss outweighs any delta-v
        # the window can hold (U_max T m/s), so the miss is minimized first.
        weight = 1.0 + p.u_max_m_s2 * p.duration_s * 1e3
        a_eq = np.hstack([a_eq, np.eye(6), -np.eye(6)])
        a_ub = np.hstack([a_ub, np.zeros((k, 12))])
        cost = np.concatenate([cost, np.full(12, weight)])
    res = linprog(cost, A_ub=a_ub, b_ub=np.full(k, cap), A_eq=a_eq, b_eq=rhs * scale,
                  bounds=(0, None), method="highs")
    if res.status != 0:
        raise ValueError(f"multi-arc plan: no thrust history within U_max = {p.u_max_m_s2:.3g} m/s^2 reaches the "
                         f"target in {p.duration_s:.0f} s ({res.message})")
    m = res.x[:k * nd].reshape(k, nd)
    return starts, m @ _DIRECTIONS, float(m.sum())


def _burns(starts: np.ndarray, impulses: np.ndarray, u_max: float, segment_s: float, min_on_s: float) -> list[dict]:
    """One burn per segment, centred in it, along its impulse; too short ones dropped."""
    mag = np.linalg.norm(impulses, axis=1)
    on = np.minimum(mag / u_max, segment_s)
    keep = on >= max(min_on_s, _SHORTEST_S)
    dirs = impulses[keep] / mag[keep, None]
    return burns_as_core(starts[keep] + 0.5 * (segment_s - on[keep]), on[keep], dirs)


def plan_multi_arc(p: TransferProblem, *, segment_s: float = 60.0, aim_corrections: int = 4,
                   least_miss: bool = False) -> ManeuverPlan:
    """The multi-arc plan of a transfer problem, aim-corrected in the J2..J6 propagation.

    Each pass solves the linear program, flies its burns (one per segment, centred in
    it, shorter than ``max(min_on_time_s, 0.2 s)`` dropped) in the planning propagation
    and moves the aim point by the arrival error; the plan with the smallest arrival
    position error among the passes is returned.

    Parameters
    ----------
    p : TransferProblem
        The transfer.
    segment_s : float
        Segment length [s], > 0 and shorter than the transfer.
    aim_corrections : int
        Aim-point corrections after the first solve [-] (passes: one more).
    least_miss : bool
        Where no thrust history reaches the target in the window, the one that ends
        nearest it (see `solve_segment_impulses`); the plan then misses by its
        `predicted_error_hill`.

    Returns
    -------
    ManeuverPlan
        ``method = "multi_arc"``; `info` holds ``segment_s`` [s], the program's dV
        [m/s], the HCW rate [rad/s], ``least_miss`` and the planning time [s].

    Raises
    ------
    ValueError
        `segment_s` out of range, the target out of reach (without `least_miss`), or
        the propagation of a candidate failed.

    Examples
    --------
    >>> from formflight.fiona.settings import FionaConfig, FormationSpec
    >>> from formflight.maneuvers import formation_start_states, transfer_problem
    >>> cfg = FionaConfig()
    >>> c0, d0 = formation_start_states(cfg, FormationSpec("ato", 1000.0))  # doctest: +SKIP
    >>> p = transfer_problem(cfg, c0, d0, FormationSpec("ato", 500.0), 5800.0)  # doctest: +SKIP
    >>> plan_multi_arc(p, segment_s=60.0).method  # doctest: +SKIP
    'multi_arc'
    """
    t0 = time.perf_counter()
    if not (segment_s > 0 and segment_s < p.duration_s):
        raise ValueError(f"segment_s = {segment_s!r}: must be > 0 and shorter than the transfer ({p.duration_s} s)")
    min_on = float(p.core["min_on_time_s"])
    aim = p.target_rel_hill.copy()
    best = None
    for _ in range(aim_corrections + 1):
        starts, imp, cost = solve_segment_impulses(p, segment_s, aim, least_miss)
        burns = _burns(starts, imp, p.u_max_m_s2, segment_s, min_on)
        err, dvs = evaluate(p, [burns])
        if best is None or np.linalg.norm(err[0][:3]) < np.linalg.norm(best[1][:3]):
            best = (burns, err[0], float(dvs[0]), cost)
        aim = aim - err[0]
    assert best is not None  # the loop runs at least once
    burns, err, dv, cost = best
    return ManeuverPlan(
        burns=[Burn.from_dict(b) for b in burns], duration_s=p.duration_s, method="multi_arc", target=p.target,
        target_rel_hill=p.target_rel_hill, predicted_error_hill=err, predicted_dv_m_s=dv, mass_kg=p.mass_kg,
        info=dict(segment_s=segment_s, program_dv_m_s=cost, hcw_rate_rad_s=p.n_rad_s, least_miss=bool(least_miss),
                  planning_time_s=time.perf_counter() - t0))
