"""The paper's cluster field re-derived in numpy, and each satellite's peak found by scipy.

An independent check of where the field guidance should leave a cluster: it shares no code
with formflight's core (crates/formflight-core/src/cluster/potential_field.rs, whose
Newton climb `ascend` goes through nalgebra's SymmetricEigen) and is written from the
equations of docs/models/potential_field.md and docs/models/cluster_navigation.md:

- one satellite's field at distance r, in units of a scale s:  q(rho) = -c rho^-6 + exp(-rho/lam),
  rho = r/s, lam = L/d = 1/4 (the default ridge length L = d/4), and c from q'(1) = 0:
  6 c = exp(-1/lam)/lam, so the peak of one satellite's field lies one scale away;
- a chaser i at distance r_L from the lead uses the working spacing s = max(d, r_L / 1.3)
  (continuation anchor "lead", ratio 1.3); the lead's field is stretched to s and, when
  s > d, weighted by (s/d)^2; every other satellite's field keeps the designed scale d:
      F_i(x) = w_L q(|x - x_L| / s) + sum_{j != i, L} q(|x - x_j| / d).

A cluster is a fixed point of the guidance when every chaser sits at the local maximum of
its F_i (built from the others' positions, s frozen at its own) that an ascent from its
position reaches. `peak_offsets` returns each chaser's distance to that maximum, found by
scipy's BFGS on -F_i with the analytic gradient below from the chaser's own position.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.optimize import minimize

LAM = 0.25  # L / d, the default ridge length d / 4
C = math.exp(-1.0 / LAM) / (6.0 * LAM)  # q'(1) = 0: the single-satellite peak at one scale
RATIO = 1.3  # default field.continuation_ratio
RHO_MIN = 1e-3  # as the core, a source on top of the point gives a large finite field


def q(rho: np.ndarray) -> np.ndarray:
    """One satellite's field at rho scales from it [-]."""
    rho = np.maximum(rho, RHO_MIN)
    return -C * rho**-6 + np.exp(-rho / LAM)


def dq(rho: np.ndarray) -> np.ndarray:
    """dq/drho [-]."""
    rho = np.maximum(rho, RHO_MIN)
    return 6.0 * C * rho**-7 - np.exp(-rho / LAM) / LAM


def chaser_field(i: int, pos: np.ndarray, spacing: float, lead: int = 0):
    """Scales and weights of the sources of chaser i's field.

    Parameters
    ----------
    i : int
        The chaser (not the lead).
    pos : numpy.ndarray
        (N, 3) positions of all satellites, any common origin and axes [m].
    spacing : float
        Designed spacing d [m].
    lead : int
        The lead's index.

    Returns
    -------
    src, scale, weight : numpy.ndarray
        (N-1, 3) source positions [m], (N-1,) scale of each source's field [m] and its
        weight [-].
    """
    others = [j for j in range(len(pos)) if j != i]
    s = max(spacing, np.linalg.norm(pos[lead] - pos[i]) / RATIO)
    scale = np.array([s if j == lead else spacing for j in others])
    # The weight lifts the stretched lead field over the unstretched ones (its gradient
    # falls as 1/s); with s = d every field is the designed one, weight 1.
    stretched = s > spacing and len(others) > 1
    weight = np.array([(s / spacing) ** 2 if (j == lead and stretched) else 1.0 for j in others])
    return pos[others], scale, weight


def value_and_gradient(x: np.ndarray, src: np.ndarray, scale: np.ndarray, weight: np.ndarray):
    """F(x) = sum w_j q(|x - x_j| / s_j) and its gradient [1/m]."""
    delta = x[None, :] - src
    r = np.maximum(np.linalg.norm(delta, axis=1), RHO_MIN * scale)
    f = float(np.sum(weight * q(r / scale)))
    g = np.sum((weight * dq(r / scale) / (scale * r))[:, None] * delta, axis=0)
    return f, g


def peak(i: int, pos: np.ndarray, spacing: float, lead: int = 0) -> np.ndarray:
    """The local maximum of chaser i's field that scipy reaches from its position [m]."""
    src, scale, weight = chaser_field(i, pos, spacing, lead)
    # Work in spacings about the chaser, so that the tolerances mean the same at any d.
    origin = pos[i]

    def neg(u):
        f, g = value_and_gradient(origin + u * spacing, src, scale, weight)
        return -f, -g * spacing

    res = minimize(neg, np.zeros(3), jac=True, method="BFGS", options={"gtol": 1e-10, "maxiter": 2000})
    return origin + res.x * spacing


def peak_offsets(pos: np.ndarray, spacing: float, lead: int = 0) -> np.ndarray:
    """Each chaser's distance to its own field peak, (N,) [m], 0 for the lead."""
    out = np.zeros(len(pos))
    for i in range(len(pos)):
        if i != lead:
            out[i] = np.linalg.norm(peak(i, pos, spacing, lead) - pos[i])
    return out


def relax(pos: np.ndarray, spacing: float, lead: int = 0, step: float = 0.25, tol: float = 1e-4,
          max_iter: int = 20_000) -> tuple[np.ndarray, bool]:
    """The equilibrium the field alone leads a cluster to (no orbits, no noise).

    Every chaser moves at once toward its own peak, by at most `step` spacings per
    iteration, until none moves more than `tol` spacings. The lead stays.

    Returns
    -------
    pos : numpy.ndarray
        (N, 3) the final positions [m].
    converged : bool
        Whether the last iteration moved every chaser less than `tol` spacings.
    """
    p = np.array(pos, dtype=float)
    for _ in range(max_iter):
        target = np.array([p[i] if i == lead else peak(i, p, spacing, lead) for i in range(len(p))])
        move = target - p
        n = np.linalg.norm(move, axis=1)
        p += move * np.minimum(1.0, step * spacing / np.maximum(n, 1e-300))[:, None]
        if n.max() < tol * spacing:
            return p, True
    return p, False


def nn_error(pos: np.ndarray, spacing: float) -> float:
    """Worst |nearest-neighbour distance / d - 1| of an arrangement [-]."""
    d = np.linalg.norm(pos[:, None] - pos[None], axis=-1) + np.diag(np.full(len(pos), np.inf))
    return float(np.abs(d.min(axis=1) / spacing - 1.0).max())
