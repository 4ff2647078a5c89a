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
    """ECI state (6,) [m, m/s] of an elliptic orbit. Raises ValueError naming the element
    for e >= 1 (parabolic/hyperbolic), non-finite values, or a periapsis below the surface."""
    mu, radius = _mu(gravity)
    vals = dict(a_m=a_m, e=e, inc=inc, raan=raan, argp=argp, nu=nu)
    for k, v in vals.items():
        if not isinstance(v, (int, float, np.floating, np.integer)) or not math.isfinite(float(v)):
            raise ValueError(f"{k} = {v!r}: must be a finite number")
    return _core.elements_to_state(float(a_m), float(e), float(inc), float(raan), float(argp), float(nu), mu, radius)


def state_to_elements(state, *, gravity: Gravity | None = None) -> Elements:
    """Elements of an ECI state (6,). Circular orbits get argp = 0 and nu = argument of
    latitude; equatorial orbits get raan = 0 with argp measured from the x axis."""
    mu, _ = _mu(gravity)
    return Elements(*_core.state_to_elements(float_array("state", state, (6,)), mu))


def true_anomaly(states, *, gravity: Gravity | None = None) -> np.ndarray | float:
    """True anomaly [rad] of ECI states (N, 6) or (6,) from the osculating geometry
    (eqs. 15-16 of Eyer et al. 2010, in the atan2 form that stays defined as e -> 0)."""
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
    """True anomaly from mean anomaly by Kepler's equation (0 <= e < 1) [rad]."""
    return _core.true_from_mean(float(m), float(e))


def mean_from_true(nu: float, e: float) -> float:
    """Mean anomaly from true anomaly [rad]."""
    return _core.mean_from_true(float(nu), float(e))
