"""Relative-motion targeting: two-impulse transfers under HCW and Yamanaka-Ankersen, and
the two-thrust reconfiguration solve (eq. 28), on Hill relative states [m, m/s] (the frame
and conventions of formflight.relative, which re-exports these functions)."""

from __future__ import annotations

import numpy as np

from formflight import _core
from formflight._checks import finite_non_negative, finite_positive, float_array
from formflight._relative_inputs import _broadcast_rows, _eccentricity, _finite, _states, _times

__all__ = ["hcw_two_impulse", "ya_two_impulse", "solve_two_thrusts", "hcw_state_with_thrusts"]


# ---------------------------------------------------------------- targeting


def _two_impulse_args(rel0, rel_target, tf_s):
    x0, single = _states("rel0", rel0)
    xt, single_t = _states("rel_target", rel_target)
    tf, tf_scalar = _times("tf_s", tf_s)
    n = max(x0.shape[0], xt.shape[0], tf.shape[0])
    x0 = _broadcast_rows("rel0", x0, n)
    xt = _broadcast_rows("rel_target", xt, n)
    tf = _broadcast_rows("tf_s", tf, n)
    if np.any(tf <= 0):
        raise ValueError(f"tf_s = {tf[tf <= 0][0]}: must be > 0")
    return x0, xt, tf, single and single_t and tf_scalar


def hcw_two_impulse(rel0, rel_target, n, tf_s) -> tuple[np.ndarray, np.ndarray]:
    """Two-impulse transfer under HCW (Kimmich's deltaV, 3D, moving target).

    Parameters
    ----------
    rel0 : array_like
        Hill relative state(s) at t = 0, shape (6,) or (N, 6) [m, m/s].
    rel_target : array_like
        Target Hill relative state(s) at t = tf, shape (6,) or (N, 6) [m, m/s].
    n : float
        Chief mean motion [rad/s], > 0.
    tf_s : float or array_like
        Transfer time(s) tf [s], scalar or shape (N,).

    Returns
    -------
    dv1 : numpy.ndarray
        Velocity change at t = 0 [m/s, Hill], shape (3,) or (N, 3).
    dv2 : numpy.ndarray
        Velocity change at t = tf [m/s, Hill], same shape.

    Raises
    ------
    ValueError
        A transfer time at which the target cannot be reached (whole periods in-plane, half
        periods out-of-plane unless the coast meets the target's z).
    """
    x0, xt, tf, single = _two_impulse_args(rel0, rel_target, tf_s)
    dv1, dv2 = _core.relative_hcw_two_impulse(x0, xt, finite_positive("n", n), tf)
    return (dv1[0], dv2[0]) if single else (dv1, dv2)


def ya_two_impulse(rel0, rel_target, e, nu0, a_m, mu, tf_s) -> tuple[np.ndarray, np.ndarray]:
    """Two-impulse transfer under the Yamanaka-Ankersen model of an elliptic chief.

    Parameters
    ----------
    rel0 : array_like
        Hill relative state(s) at the first impulse, shape (6,) or (N, 6) [m, m/s].
    rel_target : array_like
        Target Hill relative state(s), shape (6,) or (N, 6) [m, m/s].
    e : float
        Chief eccentricity [-], 0 <= e < 1.
    nu0 : float
        Chief true anomaly at the first impulse [rad].
    a_m : float
        Chief semi-major axis [m].
    mu : float
        Gravitational parameter [m^3/s^2].
    tf_s : float or array_like
        Transfer time(s) [s], scalar or shape (N,).

    Returns
    -------
    dv1 : numpy.ndarray
        First velocity change [m/s, Hill], shape (3,) or (N, 3).
    dv2 : numpy.ndarray
        Second velocity change [m/s, Hill], same shape.
    """
    x0, xt, tf, single = _two_impulse_args(rel0, rel_target, tf_s)
    dv1, dv2 = _core.relative_ya_two_impulse(x0, xt, _eccentricity(e), _finite("nu0", nu0),
                                             finite_positive("a_m", a_m), finite_positive("mu", mu), tf)
    return (dv1[0], dv2[0]) if single else (dv1, dv2)


def _thrust_times(starts_s, durations_s):
    st = float_array("starts_s", starts_s, (2,))
    du = float_array("durations_s", durations_s, (2,))
    for k in range(2):
        finite_non_negative(f"starts_s[{k}]", st[k])
        finite_non_negative(f"durations_s[{k}]", du[k])
    return (float(st[0]), float(st[1])), (float(du[0]), float(du[1]))


def solve_two_thrusts(x0, x_target, n, t_end_s, starts_s, durations_s) -> tuple[np.ndarray, np.ndarray]:
    """Two-thrust reconfiguration of eq. 28 under HCW.

    Parameters
    ----------
    x0 : array_like
        Hill relative state(s) at t = 0, shape (6,) or (N, 6) [m, m/s].
    x_target : array_like
        Hill relative state(s) to meet at t_end_s, shape (6,) or (N, 6) [m, m/s].
    n : float
        Chief mean motion [rad/s], > 0.
    t_end_s : float
        Time at which x_target is met [s].
    starts_s : array_like
        Burn start times, shape (2,) [s].
    durations_s : array_like
        Burn durations, shape (2,) [s]; 0 is an impulse.

    Returns
    -------
    u1 : numpy.ndarray
        First thrust, shape (3,) or (N, 3): a constant Hill-frame acceleration [m/s^2] for a
        finite burn, a velocity change [m/s] for an impulse.
    u2 : numpy.ndarray
        Second thrust, same form.
    """
    a, single = _states("x0", x0)
    b, single_t = _states("x_target", x_target)
    rows = max(a.shape[0], b.shape[0])
    a = _broadcast_rows("x0", a, rows)
    b = _broadcast_rows("x_target", b, rows)
    st, du = _thrust_times(starts_s, durations_s)
    u1, u2 = _core.relative_solve_two_thrusts(a, b, finite_positive("n", n), finite_positive("t_end_s", t_end_s),
                                              st, du)
    return (u1[0], u2[0]) if single and single_t else (u1, u2)


def hcw_state_with_thrusts(x0, n, t, starts_s, durations_s, u1, u2) -> np.ndarray:
    """HCW relative state(s) with the two thrusts of `solve_two_thrusts` applied.

    A thrust under way at t counts up to t.

    Parameters
    ----------
    x0 : array_like
        Hill relative state at t = 0, shape (6,) [m, m/s].
    n : float
        Chief mean motion [rad/s], > 0.
    t : float or array_like
        Time(s) [s], scalar or shape (N,).
    starts_s : array_like
        Burn start times, shape (2,) [s].
    durations_s : array_like
        Burn durations, shape (2,) [s]; 0 is an impulse.
    u1 : array_like
        First thrust, shape (3,) [m/s^2, or m/s for an impulse].
    u2 : array_like
        Second thrust, shape (3,), same units.

    Returns
    -------
    numpy.ndarray
        Shape (6,), or (N, 6) [m, m/s].
    """
    x = float_array("x0", x0, (6,))
    ts, scalar = _times("t", t)
    st, du = _thrust_times(starts_s, durations_s)
    a = float_array("u1", u1, (3,))
    b = float_array("u2", u2, (3,))
    out = _core.relative_hcw_state_with_thrusts(x, finite_positive("n", n), ts, st, du,
                                                [float(v) for v in a], [float(v) for v in b])
    return out[0] if scalar else out
