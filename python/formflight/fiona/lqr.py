"""LQR gain design for the HCW error dynamics (eqs. 18-21 of Eyer et al. 2010)."""

from __future__ import annotations

import functools

import numpy as np
from scipy.linalg import solve_continuous_are

from formflight import relative
from formflight._checks import finite_positive


def hcw_a_matrix(n: float) -> np.ndarray:
    """HCW system matrix (6, 6) for mean motion n [rad/s], state [x y z vx vy vz] (Hill):
    the core's (`formflight.relative.hcw_system_matrix`)."""
    return relative.hcw_system_matrix(n)


def hcw_b_matrix() -> np.ndarray:
    """Input matrix B = [0; I] (6, 3): the control is an acceleration [m/s^2]."""
    return relative.hcw_input_matrix()


def paper_weights(n: float, q_scale: float = 1.0, r_scale: float = 1.0, *,
                  q_pos_scale: float = 1.0, q_vel_scale: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Q = diag(n^2, n^2, n^2, 1, 1, 1) and R = 0.01 / n^2 I (eq. 20), optionally scaled
    (q_scale on all of Q, q_pos_scale / q_vel_scale on its position / velocity parts)."""
    n = finite_positive("n", n)
    qp = finite_positive("q_pos_scale", q_pos_scale)
    qv = finite_positive("q_vel_scale", q_vel_scale)
    q = np.diag([n * n * qp] * 3 + [qv] * 3) * finite_positive("q_scale", q_scale)
    r = np.eye(3) * 0.01 / (n * n) * finite_positive("r_scale", r_scale)
    return q, r


def lqr_gain(n: float, q: np.ndarray | None = None, r: np.ndarray | None = None) -> np.ndarray:
    """Gain K (3, 6) minimizing the integral of x'Qx + u'Ru under the HCW dynamics:
    K = R^-1 B^T P with P from the continuous algebraic Riccati equation."""
    a = hcw_a_matrix(n)
    b = hcw_b_matrix()
    if q is None or r is None:
        q0, r0 = paper_weights(n)
        q = q0 if q is None else q
        r = r0 if r is None else r
    q = np.asarray(q, dtype=float)
    r = np.asarray(r, dtype=float)
    if q.shape != (6, 6):
        raise ValueError(f"q: shape {q.shape} is not allowed; expected (6, 6)")
    if r.shape != (3, 3):
        raise ValueError(f"r: shape {r.shape} is not allowed; expected (3, 3)")
    p = solve_continuous_are(a, b, q, r)
    return np.linalg.solve(r, b.T @ p)


@functools.lru_cache(maxsize=256)
def _paper_gain(n: float, q_scale: float, r_scale: float, q_pos_scale: float, q_vel_scale: float) -> np.ndarray:
    # Solved once per orbit and weights: a campaign's runs share it, and the LAPACK call
    # would otherwise run (and spin its threads) in every run.
    q, r = paper_weights(n, q_scale, r_scale, q_pos_scale=q_pos_scale, q_vel_scale=q_vel_scale)
    return lqr_gain(n, q, r)


def paper_gain(n: float, q_scale: float = 1.0, r_scale: float = 1.0, q_pos_scale: float = 1.0,
               q_vel_scale: float = 1.0) -> np.ndarray:
    """The gain (3, 6) of the paper's weights (eq. 20) scaled as given, at mean motion n [rad/s]."""
    return _paper_gain(float(n), float(q_scale), float(r_scale), float(q_pos_scale), float(q_vel_scale)).copy()
