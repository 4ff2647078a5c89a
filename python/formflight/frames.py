"""ECI <-> Hill frame rotations and relative states (see docs/frames.md)."""

from __future__ import annotations

import numpy as np

from formflight import _core
from formflight._checks import float_array


def _rows(name, x):
    """(N, 6) float array of `x` given as (6,) or (N, 6), and whether it was one state."""
    try:
        arr = np.asarray(x, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: cannot be read as an array of numbers") from None
    single = arr.ndim == 1
    if single and arr.shape != (6,):
        raise ValueError(f"{name}: shape {arr.shape} is not allowed; expected (6,) or (N, 6)")
    return float_array(name, arr.reshape(1, -1) if single else arr, (None, 6)), single


def hill_from_eci(chief) -> np.ndarray:
    """Rotation from ECI to the chief's Hill frame.

    Parameters
    ----------
    chief : array_like, shape (6,)
        Chief ECI state [m, m/s].

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        Rows are the Hill axes (x radial, y = z x x, z along the orbital angular momentum)
        in ECI, so ``v_hill = hill_from_eci(chief) @ v_eci``.

    Examples
    --------
    >>> hill_from_eci([7e6, 0, 0, 0, 7.5e3, 0]).round(12)  # doctest: +SKIP
    array([[ 1.,  0.,  0.],
           [ 0.,  1.,  0.],
           [ 0.,  0.,  1.]])
    """
    return _core.hill_from_eci(float_array("chief", chief, (6,)))


def rel_state_hill(chief, deputy) -> np.ndarray:
    """Deputy relative to the chief in the chief's Hill frame.

    Parameters
    ----------
    chief, deputy : array_like, shape (6,) or (N, 6)
        ECI states [m, m/s].

    Returns
    -------
    numpy.ndarray, shape (6,) or (N, 6)
        ``rel_pos_hill`` [m] and ``rel_vel_hill`` [m/s]; the velocity is the one seen in
        the rotating frame (it includes -omega x r).
    """
    c, single = _rows("chief", chief)
    d, _ = _rows("deputy", deputy)
    out = _core.rel_states_hill(c, d)
    return out[0] if single else out


def eci_from_rel_hill(chief, rel) -> np.ndarray:
    """Deputy ECI state from the chief's and a Hill relative state (inverse of `rel_state_hill`).

    Parameters
    ----------
    chief : array_like, shape (6,) or (N, 6)
        Chief ECI state [m, m/s].
    rel : array_like, shape (6,) or (N, 6)
        Deputy relative state in the chief's Hill frame [m, m/s], velocity as seen in the
        rotating frame.

    Returns
    -------
    numpy.ndarray, shape (6,) or (N, 6)
        Deputy ECI state [m, m/s].
    """
    c, single = _rows("chief", chief)
    r, _ = _rows("rel", rel)
    out = _core.eci_states_from_rel_hill(c, r)
    return out[0] if single else out
