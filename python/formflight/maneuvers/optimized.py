"""The optimized method (paper section 8): eq. 28 burns, SQP-optimized start times.

Design variables: the two burn start times (scaled by the transfer duration). For given
start times eq. 28 with finite burns gives the thrust directions and on-times
(`transfer.finite_burn_solution`); the candidate is flown in the J2..J6 propagation with
the constant-thrust thruster, and its arrival error is constrained per component:
|error position| <= 2.5 m, |error velocity| <= 0.1 m/s, written as the 12 smooth
inequalities 1 -+ e_k / tol_k >= 0. The objective is the total on-time. The burns must
not overlap and must end by the maneuver end (linear-model constraints, exact).

scipy's SLSQP needs gradients: the high-fidelity constraints are differentiated by
forward differences whose stencil (the point and one shifted start time per variable) is
flown as one batch in the core, in parallel. The on-time and the burn-fit constraints
come from the linear model and are differenced in Python at no cost.

Every high-fidelity evaluation is kept; the plan returned is the one of least on-time
among those that meet the constraints (the SLSQP answer, unless it ended infeasible).
When no start times meet them (a larger model error than the times can trade away: a
more eccentric chief, a re-plan from a drifting state), the aim point of eq. 28 is
corrected by the measured miss at the best times (`aim_corrections`), so the plan
still arrives within the constraints; `info["aim_corrections"]` says how many were used.
"""

from __future__ import annotations

import time

import numpy as np
from scipy.optimize import minimize

from formflight.frames import hill_from_eci
from formflight.maneuvers.baseline import centred_burns, impulse_time_grid, optimal_impulse_times
from formflight.maneuvers.plans import (
    POSITION_TOLERANCE_M,
    VELOCITY_TOLERANCE_M_S,
    Burn,
    ManeuverPlan,
)
from formflight.maneuvers.transfer import (
    TransferProblem,
    burns_as_core,
    evaluate,
    finite_burn_solution,
    impulsive_solution,
)

# Least margin of the burns from the window edges [s].
_EDGE_S = 2.0
_TOL = np.array([POSITION_TOLERANCE_M] * 3 + [VELOCITY_TOLERANCE_M_S] * 3)


class _Problem:
    """Caches the eq. 28 solution and the high-fidelity errors per design point."""

    def __init__(self, p: TransferProblem, step_s: float, gap_s: float, tolerance_scale: float):
        self.p = p
        self.scale = p.duration_s
        self.h = step_s / self.scale
        self.gap = gap_s
        self.tol = _TOL * tolerance_scale
        self.lin: dict[tuple, tuple] = {}
        self.hifi: dict[tuple, tuple] = {}
        self.n_evaluations = 0
        self.n_batches = 0

    def starts(self, x) -> tuple[float, float]:
        return float(x[0]) * self.scale, float(x[1]) * self.scale

    def linear(self, x):
        key = tuple(np.round(x, 15))
        if key not in self.lin:
            try:
                dirs, dur, _ = finite_burn_solution(self.p, self.starts(x), max_iter=40)
            except ValueError:
                dirs, dur = None, None
            self.lin[key] = (dirs, dur)
        return self.lin[key]

    def _durations_unchecked(self, x):
        """On-times even where the burns do not fit (for the fit constraints)."""
        d = self.linear(x)[1]
        if d is not None:
            return d
        try:
            dv1, dv2 = impulsive_solution(self.p, self.starts(x))
        except ValueError:
            return np.array([self.p.duration_s, self.p.duration_s])
        return np.array([np.linalg.norm(dv1), np.linalg.norm(dv2)]) / self.p.u_max_m_s2

    def candidate(self, x) -> list[dict]:
        dirs, dur = self.linear(x)
        s1, s2 = self.starts(x)
        if dur is None:
            # Burns that do not fit: fly them clipped, the fit constraints push back.
            dur = self._durations_unchecked(x)
            try:
                dv1, dv2 = impulsive_solution(self.p, (s1, s2))
                u = np.vstack([dv1, dv2])
                dirs = u / np.maximum(np.linalg.norm(u, axis=1), 1e-30)[:, None]
            except ValueError:
                dirs = np.array([[0.0, 1.0, 0.0], [0.0, 1.0, 0.0]])
        T = self.p.duration_s
        s1 = min(max(s1, 0.0), T)
        s2 = min(max(s2, s1), T)
        d1 = max(0.0, min(dur[0], T - s1))
        d2 = max(0.0, min(dur[1], T - s2))
        return burns_as_core([s1, s2], [d1, d2], dirs)

    def ensure(self, points):
        todo = [x for x in points if tuple(np.round(x, 15)) not in self.hifi]
        if todo:
            err, dv = evaluate(self.p, [self.candidate(x) for x in todo])
            self.n_evaluations += len(todo)
            self.n_batches += 1
            for x, e, d in zip(todo, err, dv):
                self.hifi[tuple(np.round(x, 15))] = (e, float(d))

    def error(self, x) -> np.ndarray:
        self.ensure([x])
        return self.hifi[tuple(np.round(x, 15))][0]

    # --- SLSQP callbacks
    def on_time(self, x) -> float:
        return float(self._durations_unchecked(x).sum()) / 100.0

    def on_time_grad(self, x) -> np.ndarray:
        f0 = self.on_time(x)
        return np.array([(self.on_time(x + self.h * e) - f0) / self.h for e in np.eye(2)])

    def hifi_cons(self, x) -> np.ndarray:
        e = self.error(x) / self.tol
        return np.concatenate([1.0 - e, 1.0 + e])

    def hifi_jac(self, x) -> np.ndarray:
        pts = [x] + [x + self.h * e for e in np.eye(2)]
        self.ensure(pts)
        c0 = self.hifi_cons(x)
        return np.column_stack([(self.hifi_cons(q) - c0) / self.h for q in pts[1:]])

    def fit_cons(self, x) -> np.ndarray:
        s1, s2 = self.starts(x)
        d = self._durations_unchecked(x)
        return np.array([s2 - s1 - d[0] - self.gap, self.p.duration_s - s2 - d[1] - _EDGE_S, s1 - _EDGE_S]) / self.scale

    def fit_jac(self, x) -> np.ndarray:
        c0 = self.fit_cons(x)
        return np.column_stack([(self.fit_cons(x + self.h * e) - c0) / self.h for e in np.eye(2)])


def _initial_starts(p: TransferProblem, gap_s: float) -> tuple[list[float], float]:
    """Burn starts to begin from, and the earliest first start [s]: the baseline's centred
    burns at the impulsive optimum, moved a little inside the window (finite burns are
    slightly longer than the impulses' on-times) and the first no earlier than the slew
    onto it allows (then the second earlier while the finite burns do not fit). Near a
    singular pair of times (half a period apart, where the out-of-plane impulses barely
    reach the target) the finite burns of eq. 28 can need far more than the impulses; then
    the next-cheapest grid pairs are tried."""
    pairs = [optimal_impulse_times(p)] + [(t1, t2) for _, t1, t2 in impulse_time_grid(p)[:40]]
    for times in pairs:
        burns, dv, on = centred_burns(p, times)
        if len(burns) < 2:
            continue
        lo = _slew_start_s(p, burns[0]["direction_hill"])
        s1 = max(burns[0]["start_s"], _EDGE_S, lo)
        s2 = min(burns[1]["start_s"], p.duration_s - 1.05 * burns[1]["duration_s"] - _EDGE_S)
        s2 = max(s2, s1 + burns[0]["duration_s"] + gap_s)
        for back_s in (0.0, 20.0, 40.0, 80.0, 160.0):
            starts = [s1, s2 - back_s]
            try:
                _, dur, _ = finite_burn_solution(p, starts)
            except ValueError:
                continue
            if dur.sum() <= 1.2 * on.sum():
                return starts, lo
            break
    raise ValueError("optimized plan: no start times found where the finite burns of eq. 28 stay near the impulses")


def _slew_start_s(p: TransferProblem, dir_hill) -> float:
    """Earliest start [s] of the first burn along `dir_hill` (the chief's Hill frame at the
    start): the slew from the deputy's start axis onto it, plus one GNC period because the
    direction moves a little as the optimizer moves the times. A firing starts only on
    target, so an earlier start would only wait, where the start time has no gradient.
    0 without a start axis (the plan assumes the spacecraft turned)."""
    if p.axis0_eci is None or dir_hill is None:
        return 0.0
    d = hill_from_eci(p.chief0).T @ np.asarray(dir_hill, dtype=float)
    a = p.axis0_eci / np.linalg.norm(p.axis0_eci)
    angle_deg = float(np.degrees(np.arccos(np.clip(a @ d / np.linalg.norm(d), -1.0, 1.0))))
    if angle_deg <= p.config.firing_tolerance_deg:
        return 0.0
    return angle_deg / p.config.slew_rate_deg_s + p.config.gnc_period_s


def _aim_corrected(p: TransferProblem, prob: _Problem, x, n_max: int):
    """Differential correction of the aim point at fixed start times x; returns
    (burns, errors, dv, corrections, feasible) or None where eq. 28 has no solution."""
    try:
        dirs, dur, _ = finite_burn_solution(p, prob.starts(x))
    except ValueError:
        return None
    burns = burns_as_core(prob.starts(x), dur, dirs)
    err, dvs = evaluate(p, [burns])
    aim = p.target_rel_hill.copy()
    k = 0
    while k < n_max and not np.all(np.abs(err[0]) <= 0.5 * prob.tol):
        aim = aim - err[0]
        try:
            dirs, dur, _ = finite_burn_solution(p, prob.starts(x), aim=aim)
        except ValueError:
            break
        burns = burns_as_core(prob.starts(x), dur, dirs)
        err, dvs = evaluate(p, [burns])
        k += 1
    return burns, err, dvs, k, bool(np.all(np.abs(err[0]) <= prob.tol))


def plan_optimized(p: TransferProblem, *, initial_starts_s=None, fd_step_s: float = 2.0, gap_s: float = 10.0,
                   tolerance_scale: float = 1.0, max_iter: int = 60, aim_corrections: int = 8) -> ManeuverPlan:
    """Optimize the burn start times of a transfer problem by SLSQP (see the module notes).

    The candidates are SLSQP's best feasible point and, unless `aim_corrections` is 0
    (and SLSQP found a feasible point), the aim-point correction at the initial times and
    at SLSQP's last point; the plan of least on-time among those meeting the constraints
    wins, else the one of least on-time.

    Parameters
    ----------
    p : TransferProblem
        The transfer.
    initial_starts_s : sequence of float, length 2, optional
        Burn start times to begin from [s]; by default those of the baseline's centred
        burns at the impulsive HCW optimum, moved inside the window and after the slew
        onto the first burn.
    fd_step_s : float
        Finite-difference step of the start times [s].
    gap_s : float
        Least coast between the two burns [s].
    tolerance_scale : float
        Factor on the 2.5 m / 0.1 m/s arrival constraints [-] (1: the paper's).
    max_iter : int
        SLSQP iterations at most [-].
    aim_corrections : int
        Differential corrections of eq. 28's aim point at fixed start times, at most [-]
        (0: the paper's method only).

    Returns
    -------
    ManeuverPlan
        ``method = "optimized"``; `info` holds ``feasible`` (the constraints met),
        ``aim_corrections`` used, SLSQP's success, message and iterations, the
        high-fidelity evaluations and batches, the initial starts [s], the HCW rate
        [rad/s] and the optimization time [s].

    Raises
    ------
    ValueError
        No start times where eq. 28's finite burns stay near the impulses, or no
        candidate plan at all.

    Examples
    --------
    >>> from formflight.fiona.settings import FionaConfig, FormationSpec
    >>> from formflight.maneuvers import formation_start_states, transfer_problem
    >>> cfg = FionaConfig()
    >>> c0, d0 = formation_start_states(cfg, FormationSpec("ato", 1000.0))  # doctest: +SKIP
    >>> p = transfer_problem(cfg, c0, d0, FormationSpec("ato", 500.0), 5800.0)  # doctest: +SKIP
    >>> plan_optimized(p).method  # doctest: +SKIP
    'optimized'
    """
    t0 = time.perf_counter()
    prob = _Problem(p, fd_step_s, gap_s, tolerance_scale)
    # The first burn starts once the deputy can have turned onto it.
    if initial_starts_s is None:
        initial_starts_s, lo_s = _initial_starts(p, gap_s)
    else:
        dirs0 = prob.linear(np.asarray(initial_starts_s, dtype=float) / prob.scale)[0]
        lo_s = _slew_start_s(p, None if dirs0 is None else dirs0[0])
    x0 = np.array(initial_starts_s, dtype=float) / prob.scale
    lo = min(lo_s / prob.scale, float(x0[0]))
    cons = [dict(type="ineq", fun=prob.hifi_cons, jac=prob.hifi_jac),
            dict(type="ineq", fun=prob.fit_cons, jac=prob.fit_jac)]
    res = minimize(prob.on_time, x0, jac=prob.on_time_grad, constraints=cons, method="SLSQP",
                   bounds=[(lo, 1.0), (0.0, 1.0)], options=dict(maxiter=max_iter, ftol=1e-8))
    prob.ensure([res.x])
    # The best feasible point flown (SLSQP's answer when it ended feasible).
    best = None
    for key, (e, _dv) in prob.hifi.items():
        x = np.array(key)
        dirs, dur = prob.linear(x)
        if dur is None or np.any(np.abs(e) > prob.tol) or np.any(prob.fit_cons(x) < -1e-12):
            continue
        if best is None or dur.sum() < best[1]:
            best = (x, dur.sum())
    # Candidates: SLSQP's best feasible point (the paper's method) and, unless disabled,
    # the aim-point correction at the initial times (the impulsive optimum) and at
    # SLSQP's last point. SLSQP can end at a feasible but expensive corner (long burns
    # trading dV for arrival error); the cheapest plan that meets the constraints wins.
    candidates = []
    if best is not None:
        xb = best[0]
        dirs, dur = prob.linear(xb)
        burns_b = burns_as_core(prob.starts(xb), dur, dirs)
        err_b, dvs_b = evaluate(p, [burns_b])
        candidates.append((burns_b, err_b, dvs_b, 0, bool(np.all(np.abs(err_b[0]) <= prob.tol))))
    if aim_corrections > 0 or best is None:
        for xs in (x0, res.x):
            got = _aim_corrected(p, prob, xs, aim_corrections)
            if got is not None:
                candidates.append(got)
    if not candidates:
        raise ValueError(f"optimized plan: no feasible burn times found ({res.message})")
    ok = [c for c in candidates if c[4]]
    burns, err, dvs, corrections, feasible = min(ok or candidates, key=lambda c: sum(b["duration_s"] for b in c[0]))
    x = np.array([burns[0]["start_s"], burns[-1]["start_s"]]) / prob.scale
    return ManeuverPlan(
        burns=[Burn.from_dict(b) for b in burns], duration_s=p.duration_s, method="optimized", target=p.target,
        target_rel_hill=p.target_rel_hill, predicted_error_hill=err[0], predicted_dv_m_s=float(dvs[0]),
        mass_kg=p.mass_kg, info=dict(feasible=bool(feasible), aim_corrections=int(corrections), slsqp_success=bool(res.success), slsqp_message=str(res.message),
                  slsqp_iterations=int(res.nit), evaluations=prob.n_evaluations, batches=prob.n_batches,
                  initial_starts_s=[float(v) for v in np.asarray(x0) * prob.scale],
                  hcw_rate_rad_s=p.n_rad_s, optimization_time_s=time.perf_counter() - t0),
    )
