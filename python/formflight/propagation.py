"""Orbit propagation of one spacecraft or of a batch (Rust core, GIL released)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from formflight import _core
from formflight._checks import finite_positive, float_array
from formflight.errors import SimulationStopped
from formflight.gravity import Drag, Gravity

_INTEGRATORS = ("rk4", "dop853")


@dataclass(frozen=True)
class Propagation:
    """A propagated trajectory.

    t: times since the initial state [s], shape (N,);
    states: ECI states [m, m/s], shape (N, 6);
    evaluations: force-model evaluations spent.
    """

    t: np.ndarray
    states: np.ndarray
    evaluations: int


class PropagationError(SimulationStopped):
    """A propagation stopped mid-way (below the surface, or a non-finite state). `partial`
    is the Propagation computed up to the last good step, `t_s` its last time."""

    def __init__(self, message: str, partial: Propagation):
        t_s = float(partial.t[-1]) if len(partial.t) else 0.0
        super().__init__(message, t_s=t_s, reason=message.split(" at t")[0], partial=partial)


def _settings(integrator, step, rtol, atol, gravity, drag):
    if integrator not in _INTEGRATORS:
        raise ValueError(f"integrator = {integrator!r}: must be one of {', '.join(map(repr, _INTEGRATORS))}")
    if step is not None:
        step = finite_positive("step", step)
    if rtol is not None:
        rtol = finite_positive("rtol", rtol)
    if atol is not None:
        atol = finite_positive("atol", atol)
    gravity = Gravity.egm2008(6) if gravity is None else gravity
    if not isinstance(gravity, Gravity):
        raise ValueError(f"gravity = {gravity!r}: must be a formflight.Gravity")
    if drag is not None and not isinstance(drag, Drag):
        raise ValueError(f"drag = {drag!r}: must be None or a formflight.Drag")
    return step, rtol, atol, gravity, (None if drag is None else drag.to_core())


def propagate(state0, duration, *, integrator="rk4", step=None, rtol=None, atol=None,
              gravity=None, drag=None) -> Propagation:
    """Propagate one ECI state.

    Parameters
    ----------
    state0 : array_like
        Initial ECI state, shape (6,) [m, m/s].
    duration : float
        Time to propagate [s], > 0.
    integrator : {"rk4", "dop853"}
        "rk4": fixed step, one row per step; "dop853": adaptive, output every `step`.
    step : float, optional
        RK4 step [s] (default 1), or DOP853 output interval [s] (default 60).
    rtol : float, optional
        DOP853 relative tolerance (default 1e-12).
    atol : float, optional
        DOP853 absolute tolerance [m, m/s] (default 1e-6).
    gravity : Gravity, optional
        Gravity model (default EGM2008 J2..J6).
    drag : Drag, optional
        Drag model (default none).

    Returns
    -------
    Propagation
        Times t (N,) [s], states (N, 6) [m, m/s] and the number of force evaluations.

    Raises
    ------
    ValueError
        Bad input, naming the argument.
    PropagationError
        The run stopped mid-way (a FloatingPointError); its `partial` holds the states
        computed up to then.

    Examples
    --------
    >>> import numpy as np, formflight as ff
    >>> from formflight.elements import elements_to_state
    >>> x0 = elements_to_state(7.0e6, 0.0, 0.5, 0.0, 0.0, 0.0)
    >>> ff.propagate(x0, 10.0, step=1.0).states.shape
    (11, 6)
    """
    x0 = float_array("state0", state0, (6,))
    duration = finite_positive("duration", duration)
    step, rtol, atol, gravity, drag_core = _settings(integrator, step, rtol, atol, gravity, drag)
    t, states, n_eval, error = _core.propagate(x0, duration, integrator, step, rtol, atol,
                                               gravity.mu, gravity.radius, list(gravity.zonal), drag_core)
    result = Propagation(t=t, states=states, evaluations=n_eval)
    if error is not None:
        raise PropagationError(error, result)
    return result


def propagate_batch(states0, duration, *, integrator="rk4", step=None, rtol=None, atol=None,
                    gravity=None, drag=None, threads=None) -> np.ndarray:
    """Propagate many ECI states in parallel; the final states.

    Parameters
    ----------
    states0 : array_like
        Initial ECI states, shape (N, 6) [m, m/s].
    duration : float
        Time to propagate [s], > 0.
    integrator : {"rk4", "dop853"}
        As in `propagate`.
    step : float, optional
        As in `propagate` [s].
    rtol : float, optional
        As in `propagate`.
    atol : float, optional
        As in `propagate`.
    gravity : Gravity, optional
        Gravity model (default EGM2008 J2..J6).
    drag : Drag, optional
        Drag model (default none).
    threads : int, optional
        Worker threads, >= 1 (default: all cores).

    Returns
    -------
    numpy.ndarray
        Final states, shape (N, 6) [m, m/s].

    Raises
    ------
    ValueError
        Bad input, naming the argument.
    """
    x0s = float_array("states0", states0, (None, 6))
    duration = finite_positive("duration", duration)
    step, rtol, atol, gravity, drag_core = _settings(integrator, step, rtol, atol, gravity, drag)
    if threads is not None and (not isinstance(threads, int) or threads < 1):
        raise ValueError(f"threads = {threads!r}: must be a whole number >= 1")
    return _core.propagate_batch(x0s, duration, integrator, step, rtol, atol, gravity.mu,
                                 gravity.radius, list(gravity.zonal), drag_core, threads)
