"""Linearized relative motion: HCW and Yamanaka-Ankersen STMs, ATO/PCO reference
trajectories (circular HCW and elliptical Lawden), the true-anomaly rate estimate,
two-impulse targeting and the two-thrust reconfiguration solve (eq. 28).

Frame: every relative state is the deputy minus the chief in the chief's Hill frame
(x radial outward, z along the chief's orbital angular momentum, y = z x x), with the
velocity seen in the rotating frame: ``[x, y, z, vx, vy, vz]`` [m, m/s].
Units: SI throughout (m, m/s, s, rad, rad/s). Functions accept batches: a time or
anomaly argument may be a scalar or an array of shape (N,), states (6,) or (N, 6); the
output carries the leading N (or none, for scalar/single input).
The numerics run in the Rust core (formflight._core); see docs/models/ for the equations.
"""

from __future__ import annotations

import math

import numpy as np

from formflight import _core
from formflight._checks import finite_positive, float_array
from formflight._relative_inputs import (
    FORMATIONS,
    _broadcast_rows,
    _eccentricity,
    _finite,
    _formation,
    _states,
    _times,
)
from formflight.relative_targeting import (
    hcw_state_with_thrusts,
    hcw_two_impulse,
    solve_two_thrusts,
    ya_two_impulse,
)

__all__ = [
    "FORMATIONS",
    "hcw_system_matrix",
    "hcw_input_matrix",
    "hcw_stm",
    "hcw_burn_input_matrix",
    "hcw_propagate",
    "ya_stm",
    "ya_propagate",
    "lerm_system_matrix",
    "true_anomaly_after",
    "circular_reference",
    "elliptical_reference",
    "elliptical_reference_from_chief",
    "backward_difference_rate",
    "eq17_rate_of_states",
    "hcw_two_impulse",
    "ya_two_impulse",
    "solve_two_thrusts",
    "hcw_state_with_thrusts",
]

# ---------------------------------------------------------------- HCW


def hcw_system_matrix(n) -> np.ndarray:
    """HCW system matrix A of x' = A x + B u on Hill relative states.

    Parameters
    ----------
    n : float
        Chief mean motion [rad/s], > 0.

    Returns
    -------
    numpy.ndarray
        A, shape (6, 6), acting on ``[x, y, z, vx, vy, vz]`` [m, m/s].

    Examples
    --------
    >>> import formflight.relative as rel
    >>> float(rel.hcw_system_matrix(1e-3)[3, 0])  # 3 n^2
    3e-06
    """
    return _core.relative_hcw_system_matrix(finite_positive("n", n))


def hcw_input_matrix() -> np.ndarray:
    """HCW input matrix B = [0; I]: a Hill-frame acceleration drives the velocity.

    Returns
    -------
    numpy.ndarray
        B, shape (6, 3); the input is an acceleration [m/s^2].
    """
    return _core.relative_hcw_input_matrix()


def hcw_stm(n, t) -> np.ndarray:
    """HCW state transition matrix exp(A t).

    Parameters
    ----------
    n : float
        Chief mean motion [rad/s], > 0.
    t : float or array_like
        Time(s) [s], scalar or shape (N,), any sign.

    Returns
    -------
    numpy.ndarray
        Shape (6, 6), or (N, 6, 6) for an array t, acting on Hill relative states [m, m/s].
    """
    ts, scalar = _times("t", t)
    out = _core.relative_hcw_stm(finite_positive("n", n), ts)
    return out[0] if scalar else out


def hcw_burn_input_matrix(n, duration) -> np.ndarray:
    """Finite-burn input matrix G(D) = int_0^D exp(A s) B ds.

    The state reached from rest after a constant Hill-frame acceleration u held for D is G u.

    Parameters
    ----------
    n : float
        Chief mean motion [rad/s], > 0.
    duration : float or array_like
        Burn duration(s) D [s], >= 0, scalar or shape (N,).

    Returns
    -------
    numpy.ndarray
        Shape (6, 3), or (N, 6, 3); maps u [m/s^2] to a state [m, m/s].

    Raises
    ------
    ValueError
        A negative duration.
    """
    ds, scalar = _times("duration", duration)
    if np.any(ds < 0):
        raise ValueError(f"duration = {ds[ds < 0][0]}: must be >= 0")
    out = _core.relative_hcw_burn_input_matrix(finite_positive("n", n), ds)
    return out[0] if scalar else out


def hcw_propagate(x0, n, t) -> np.ndarray:
    """HCW relative state(s) after t from x0.

    Parameters
    ----------
    x0 : array_like
        Initial Hill relative state, shape (6,) [m, m/s].
    n : float
        Chief mean motion [rad/s], > 0.
    t : float or array_like
        Time(s) [s], scalar or shape (N,).

    Returns
    -------
    numpy.ndarray
        Shape (6,), or (N, 6) [m, m/s].
    """
    x = float_array("x0", x0, (6,))
    phi = hcw_stm(n, t)
    return phi @ x


# ---------------------------------------------------------------- Yamanaka-Ankersen


def ya_stm(e, nu0, a_m, mu, dt) -> np.ndarray:
    """Yamanaka-Ankersen state transition matrix for an elliptic Keplerian chief.

    Reduces to the HCW STM at e = 0.

    Parameters
    ----------
    e : float
        Chief eccentricity [-], 0 <= e < 1.
    nu0 : float
        Chief true anomaly at the start [rad].
    a_m : float
        Chief semi-major axis [m].
    mu : float
        Gravitational parameter [m^3/s^2].
    dt : float or array_like
        Elapsed time(s) [s], scalar or shape (N,).

    Returns
    -------
    numpy.ndarray
        Shape (6, 6), or (N, 6, 6), on Hill relative states [m, m/s].
    """
    ts, scalar = _times("dt", dt)
    out = _core.relative_ya_stm(_eccentricity(e), _finite("nu0", nu0), finite_positive("a_m", a_m),
                                finite_positive("mu", mu), ts)
    return out[0] if scalar else out


def ya_propagate(x0, e, nu0, a_m, mu, dt) -> np.ndarray:
    """Yamanaka-Ankersen relative state(s) after dt from x0.

    Parameters
    ----------
    x0 : array_like
        Initial Hill relative state, shape (6,) [m, m/s].
    e : float
        Chief eccentricity [-], 0 <= e < 1.
    nu0 : float
        Chief true anomaly at the start [rad].
    a_m : float
        Chief semi-major axis [m].
    mu : float
        Gravitational parameter [m^3/s^2].
    dt : float or array_like
        Elapsed time(s) [s], scalar or shape (N,).

    Returns
    -------
    numpy.ndarray
        Shape (6,), or (N, 6) [m, m/s].
    """
    x = float_array("x0", x0, (6,))
    return ya_stm(e, nu0, a_m, mu, dt) @ x


def lerm_system_matrix(e, nu, a_m, mu) -> np.ndarray:
    """System matrix A(nu) of the linearized relative motion about an elliptic chief.

    Parameters
    ----------
    e : float
        Chief eccentricity [-], 0 <= e < 1.
    nu : float or array_like
        Chief true anomaly [rad], scalar or shape (N,).
    a_m : float
        Chief semi-major axis [m].
    mu : float
        Gravitational parameter [m^3/s^2].

    Returns
    -------
    numpy.ndarray
        Shape (6, 6), or (N, 6, 6), on Hill relative states [m, m/s].
    """
    nus, scalar = _times("nu", nu)
    out = _core.relative_lerm_system_matrix(_eccentricity(e), nus, finite_positive("a_m", a_m),
                                            finite_positive("mu", mu))
    return out[0] if scalar else out


def true_anomaly_after(e, nu0, n, dt) -> np.ndarray | float:
    """Keplerian true anomaly after dt, continuous in dt (counts on past 2 pi).

    Parameters
    ----------
    e : float
        Eccentricity [-], 0 <= e < 1.
    nu0 : float
        True anomaly at dt = 0 [rad].
    n : float
        Chief mean motion [rad/s], > 0.
    dt : float or array_like
        Elapsed time(s) [s], scalar or shape (N,).

    Returns
    -------
    float or numpy.ndarray
        True anomaly [rad], a float for a scalar dt, else shape (N,).
    """
    ts, scalar = _times("dt", dt)
    out = _core.relative_true_anomaly_after(_eccentricity(e), _finite("nu0", nu0), finite_positive("n", n), ts)
    return float(out[0]) if scalar else out


# ---------------------------------------------------------------- references


def circular_reference(formation: str, d_m, n, t, *, alpha_rad=0.0) -> np.ndarray:
    """Circular HCW reference (paper eqs. 9-11) with its velocity, Hill frame.

    Parameters
    ----------
    formation : {"ato", "pco"}
        "ato": constant along-track offset d (c1 = c2 = 0, c3 = d); "pco": projected
        circular orbit y^2 + z^2 = d^2 (c1 = c2 = d, c3 = 0).
    d_m : float
        Separation d [m].
    n : float
        Chief mean motion [rad/s], > 0.
    t : float or array_like
        Time(s) since the reference epoch [s], scalar or shape (N,).
    alpha_rad : float
        Phase of the reference [rad].

    Returns
    -------
    numpy.ndarray
        Shape (6,), or (N, 6) [m, m/s].

    Examples
    --------
    >>> import formflight.relative as rel
    >>> float(rel.circular_reference("ato", 1000.0, 1e-3, 0.0)[1])
    1000.0
    """
    ts, scalar = _times("t", t)
    out = _core.relative_circular_reference(_formation(formation), _finite("d_m", d_m),
                                            _finite("alpha_rad", alpha_rad), finite_positive("n", n), ts)
    return out[0] if scalar else out


def elliptical_reference(formation: str, d_m, e, nu, nu_dot, *, alpha_rad=math.pi / 2) -> np.ndarray:
    """Elliptical (Lawden / Tschauner-Hempel) reference of eqs. 12-14 (corrected), Hill frame.

    The default alpha_rad = pi/2 gives the paper's form (ATO: y = d / (1 + e cos nu); PCO:
    x = (d/2) cos nu, z = d cos nu / (1 + e cos nu)); as e -> 0 the result is
    ``circular_reference(formation, d_m, n, nu / n, alpha_rad=alpha_rad)``.

    Parameters
    ----------
    formation : {"ato", "pco"}
        Formation type, as in `circular_reference`.
    d_m : float
        Separation d [m].
    e : float
        Chief eccentricity [-], 0 <= e < 1.
    nu : float or array_like
        Chief true anomaly [rad], scalar or shape (N,).
    nu_dot : float or array_like
        Its rate [rad/s], scalar or shape (N,) (e.g. from `backward_difference_rate` or
        `eq17_rate_of_states`).
    alpha_rad : float
        Phase [rad].

    Returns
    -------
    numpy.ndarray
        Shape (6,), or (N, 6) [m, m/s].
    """
    nus, scalar = _times("nu", nu)
    rates, _ = _times("nu_dot", nu_dot)
    rates = _broadcast_rows("nu_dot", rates, nus.shape[0])
    out = _core.relative_elliptical_reference(_formation(formation), _finite("d_m", d_m),
                                              _finite("alpha_rad", alpha_rad), _eccentricity(e), nus, rates)
    return out[0] if scalar else out


def elliptical_reference_from_chief(formation: str, d_m, chief, nu_dot, *, mu) -> np.ndarray:
    """Elliptical reference driven by chief ECI state(s).

    The eccentricity is the state's osculating one and nu its true anomaly (eqs. 15-16).

    Parameters
    ----------
    formation : {"ato", "pco"}
        Formation type, as in `circular_reference`.
    d_m : float
        Separation d [m].
    chief : array_like
        Chief ECI state(s), shape (6,) or (N, 6) [m, m/s].
    nu_dot : float or array_like
        True-anomaly rate [rad/s], scalar or shape (N,).
    mu : float
        Gravitational parameter [m^3/s^2].

    Returns
    -------
    numpy.ndarray
        Shape (6,), or (N, 6) [m, m/s].
    """
    c, single = _states("chief", chief)
    rates, _ = _times("nu_dot", nu_dot)
    rates = _broadcast_rows("nu_dot", rates, c.shape[0])
    out = _core.relative_elliptical_reference_from_chief(_formation(formation), _finite("d_m", d_m), c,
                                                         finite_positive("mu", mu), rates)
    return out[0] if single else out


def backward_difference_rate(t, nu, *, interval_s=5.0, rate0=0.0) -> np.ndarray:
    """FIONA's true-anomaly rate estimate (section 4.3).

    nu is differenced once per interval_s (angle differences wrapped to (-pi, pi]) and the
    estimate held between updates.

    Parameters
    ----------
    t : array_like
        Sample times [s], shape (N,), non-decreasing.
    nu : array_like
        True anomaly at t [rad], shape (N,).
    interval_s : float
        Differencing interval [s], > 0.
    rate0 : float
        Estimate before the first difference [rad/s].

    Returns
    -------
    numpy.ndarray
        Rate estimate [rad/s], shape (N,).

    Raises
    ------
    ValueError
        nu and t of different shapes.
    """
    ts, _ = _times("t", t)
    nus, _ = _times("nu", nu)
    if nus.shape != ts.shape:
        raise ValueError(f"nu: shape {nus.shape} is not allowed; expected the shape of t {ts.shape}")
    return _core.relative_backward_difference_rates(ts, nus, finite_positive("interval_s", interval_s),
                                                    _finite("rate0", rate0))


def eq17_rate_of_states(states, *, mu) -> tuple[np.ndarray | float, np.ndarray | float]:
    """True anomaly and its rate (eq. 17) from the osculating elements of ECI states.

    Parameters
    ----------
    states : array_like
        ECI state(s), shape (6,) or (N, 6) [m, m/s].
    mu : float
        Gravitational parameter [m^3/s^2].

    Returns
    -------
    nu : float or numpy.ndarray
        True anomaly (eqs. 15-16) [rad], a float or shape (N,).
    nu_dot : float or numpy.ndarray
        Its rate (eq. 17) [rad/s], same shape.
    """
    xs, single = _states("states", states)
    nu, rate = _core.relative_eq17_rates_of_states(xs, finite_positive("mu", mu))
    return (float(nu[0]), float(rate[0])) if single else (nu, rate)
