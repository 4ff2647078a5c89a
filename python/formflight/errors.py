"""The two ways a formflight call fails, raised the same way from every entry point.

- `InputError` (a `ValueError`): an input outside what is allowed; `.field` names it (the
  scenario file's dotted key where there is one), `.value` is what was given and
  `.allowed` what would be accepted.
- `SimulationStopped` (a `FloatingPointError`): a run that started and could not go on
  (a spacecraft below the surface, a non-finite state); `.t_s` is when, `.reason` why and
  `.partial` what was computed up to then (records of the kind's run, or None).
"""

from __future__ import annotations

from typing import Any


class InputError(ValueError):
    """An input outside its valid domain."""

    def __init__(self, message: str, field: str = "", value: Any = None, allowed: str = ""):
        super().__init__(message)
        self.field = field
        self.value = value
        self.allowed = allowed


class SimulationStopped(FloatingPointError):
    """A run stopped mid-way; what it computed up to then is in `partial`."""

    def __init__(self, message: str, t_s: float = float("nan"), reason: str = "", partial: Any = None):
        super().__init__(message)
        self.t_s = t_s
        self.reason = reason
        self.partial = partial

    def with_partial(self, partial: Any) -> SimulationStopped:
        """The same stop carrying what the caller kept of the run.

        Parameters
        ----------
        partial : object
            The results up to the stop (e.g. a result object or a dict of arrays).

        Returns
        -------
        SimulationStopped
            This exception, with `partial` set.
        """
        self.partial = partial
        return self


__all__ = ["InputError", "SimulationStopped"]
