"""LQR gain design for the HCW error dynamics (eqs. 18-21 of Eyer et al. 2010)."""

from __future__ import annotations

import functools

import numpy as np
from scipy.linalg import solve_continuous_are

from formflight import relative
from formflight._checks import finite_positive


def hcw_a_matrix(n: float) -> np.ndarray:
    """HCW system matrix A of x' = A x + B u, the core's
    (`formflight.relative.hcw_system_matrix`).

    Parameters
    ----------
    n : float
        Chief mean motion [rad/s], > 0.

    Returns
    -------
    numpy.ndarray
        A, shape (6, 6), acting on the Hill relative state ``[x, y, z, vx, vy, vz]`` [m, m/s].

    Raises
    ------
    InputError
        `n` not a finite number > 0.

    Examples
    --------
    >>> float(hcw_a_matrix(1e-3)[3, 0])  # 3 n^2
    3e-06
    """
    return relative.hcw_system_matrix(n)


def hcw_b_matrix() -> np.ndarray:
    """HCW input matrix B = [0; I]: a Hill-frame acceleration drives the velocity.

    Returns
    -------
    numpy.ndarray
        B, shape (6, 3); the input is an acceleration [m/s^2] in the chief's Hill frame.

    Examples
    --------
    >>> hcw_b_matrix().shape
    (6, 3)
    """
    return relative.hcw_input_matrix()


def paper_weights(n: float, q_scale: float = 1.0, r_scale: float = 1.0, *,
                  q_pos_scale: float = 1.0, q_vel_scale: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """The LQR weights of the paper, Q = diag(n^2, n^2, n^2, 1, 1, 1) and R = 0.01 / n^2 I
    (eq. 20), optionally scaled.

    Parameters
    ----------
    n : float
        Chief mean motion [rad/s], > 0.
    q_scale : float
        Factor on all of Q [-], > 0.
    r_scale : float
        Factor on R [-], > 0.
    q_pos_scale, q_vel_scale : float
        Factors on the position (first three) and velocity (last three) diagonal entries
        of Q [-], > 0.

    Returns
    -------
    q : numpy.ndarray
        Shape (6, 6), weighting the Hill relative state [m, m/s].
    r : numpy.ndarray
        Shape (3, 3), weighting the commanded acceleration [m/s^2].

    Raises
    ------
    InputError
        A parameter not a finite number > 0.

    Examples
    --------
    >>> q, r = paper_weights(1e-3)
    >>> float(q[0, 0]), float(q[3, 3]), float(r[0, 0])
    (1e-06, 1.0, 10000.0)
    """
    n = finite_positive("n", n)
    qp = finite_positive("q_pos_scale", q_pos_scale)
    qv = finite_positive("q_vel_scale", q_vel_scale)
    q = np.diag([n * n * qp] * 3 + [qv] * 3) * finite_positive("q_scale", q_scale)
    r = np.eye(3) * 0.01 / (n * n) * finite_positive("r_scale", r_scale)
    return q, r


def lqr_gain(n: float, q: np.ndarray | None = None, r: np.ndarray | None = None) -> np.ndarray:
    """LQR gain minimizing the integral of x'Qx + u'Ru under the HCW dynamics:
    K = R^-1 B^T P with P from the continuous algebraic Riccati equation (scipy).

    Parameters
    ----------
    n : float
        Chief mean motion [rad/s], > 0.
    q : array_like, shape (6, 6), optional
        State weight on the Hill relative state [m, m/s]; default the paper's (eq. 20).
    r : array_like, shape (3, 3), optional
        Control weight on the acceleration [m/s^2]; default the paper's (eq. 20).

    Returns
    -------
    numpy.ndarray
        K, shape (3, 6): the commanded acceleration u = -K x [m/s^2] from the Hill relative
        state error x [m, m/s].

    Raises
    ------
    ValueError
        `q` or `r` of the wrong shape; `n` not a finite number > 0 (InputError).

    Examples
    --------
    >>> lqr_gain(1.1e-3).shape
    (3, 6)
    """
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
    """The LQR gain of the paper's weights (eq. 20) scaled as given; solved once per set of
    arguments (cached) and returned as a copy.

    Parameters
    ----------
    n : float
        Chief mean motion [rad/s], > 0.
    q_scale, r_scale, q_pos_scale, q_vel_scale : float
        Weight factors [-], as in `paper_weights`.

    Returns
    -------
    numpy.ndarray
        K, shape (3, 6), from the Hill relative state [m, m/s] to the acceleration [m/s^2].

    Examples
    --------
    >>> import numpy as np
    >>> bool(np.allclose(paper_gain(1.1e-3), lqr_gain(1.1e-3)))
    True
    """
    return _paper_gain(float(n), float(q_scale), float(r_scale), float(q_pos_scale), float(q_vel_scale)).copy()
