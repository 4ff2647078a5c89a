"""Keplerian elements <-> ECI Cartesian states, anomalies (angles in rad, SI)."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from formflight import _core
from formflight._checks import float_array
from formflight.gravity import Gravity


class Elements(NamedTuple):
    """Classical elements: a_m [m], e [-], inc, raan, argp, nu [rad]."""

    a_m: float
    e: float
    inc: float
    raan: float
    argp: float
    nu: float


def _mu(gravity: Gravity | None) -> tuple[float, float]:
    g = Gravity.egm2008(6) if gravity is None else gravity
    return g.mu, g.radius


def elements_to_state(a_m, e, inc, raan, argp, nu, *, gravity: Gravity | None = None) -> np.ndarray:
    """ECI state of an elliptic orbit from classical elements.

    Parameters
    ----------
    a_m : float
        Semi-major axis [m].
    e : float
        Eccentricity [-], 0 <= e < 1.
    inc, raan, argp, nu : float
        Inclination, right ascension of the ascending node, argument of periapsis and true
        anomaly [rad].
    gravity : Gravity, optional
        Its mu [m^3/s^2] and radius [m] (default EGM2008).

    Returns
    -------
    numpy.ndarray, shape (6,)
        Position [m] and velocity [m/s] in ECI.

    Raises
    ------
    ValueError
        Naming the element: e >= 1, a non-finite value, or a periapsis below the surface.

    Examples
    --------
    >>> x = elements_to_state(6378136.3 + 650e3, 0.001, 1.7104, 0.0, 0.0, 0.0)  # doctest: +SKIP
    """
    mu, radius = _mu(gravity)
    vals = dict(a_m=a_m, e=e, inc=inc, raan=raan, argp=argp, nu=nu)
    for k, v in vals.items():
        if not isinstance(v, (int, float, np.floating, np.integer)) or not math.isfinite(float(v)):
            raise ValueError(f"{k} = {v!r}: must be a finite number")
    return _core.elements_to_state(float(a_m), float(e), float(inc), float(raan), float(argp), float(nu), mu, radius)


def state_to_elements(state, *, gravity: Gravity | None = None) -> Elements:
    """Osculating classical elements of an ECI state.

    Parameters
    ----------
    state : array_like, shape (6,)
        ECI position [m] and velocity [m/s].
    gravity : Gravity, optional
        Its mu [m^3/s^2] (default EGM2008).

    Returns
    -------
    Elements
        a_m [m], e [-], inc, raan, argp, nu [rad]. Circular orbits get argp = 0 and nu =
        argument of latitude; equatorial orbits get raan = 0 with argp from the x axis.
    """
    mu, _ = _mu(gravity)
    return Elements(*_core.state_to_elements(float_array("state", state, (6,)), mu))


def true_anomaly(states, *, gravity: Gravity | None = None) -> np.ndarray | float:
    """True anomaly of ECI states from the osculating geometry.

    Eqs. 15-16 of Eyer et al. (2010), in the atan2 form that stays defined as e -> 0.

    Parameters
    ----------
    states : array_like, shape (6,) or (N, 6)
        ECI states [m, m/s].
    gravity : Gravity, optional
        Its mu [m^3/s^2] (default EGM2008).

    Returns
    -------
    float or numpy.ndarray, shape (N,)
        True anomaly [rad].
    """
    mu, _ = _mu(gravity)
    try:
        arr = np.asarray(states, dtype=float)
    except (TypeError, ValueError):
        raise ValueError("states: cannot be read as an array of numbers") from None
    single = arr.ndim == 1
    arr2 = float_array("states", arr.reshape(1, -1) if single else arr, (None, 6))
    nu = _core.true_anomaly_of_states(arr2, mu)
    return float(nu[0]) if single else nu


def true_from_mean(m: float, e: float) -> float:
    """True anomaly from mean anomaly by Kepler's equation.

    Parameters
    ----------
    m : float
        Mean anomaly [rad].
    e : float
        Eccentricity [-], 0 <= e < 1.

    Returns
    -------
    float
        True anomaly [rad].
    """
    return _core.true_from_mean(float(m), float(e))


def mean_from_true(nu: float, e: float) -> float:
    """Mean anomaly from true anomaly.

    Parameters
    ----------
    nu : float
        True anomaly [rad].
    e : float
        Eccentricity [-], 0 <= e < 1.

    Returns
    -------
    float
        Mean anomaly [rad].
    """
    return _core.mean_from_true(float(nu), float(e))
