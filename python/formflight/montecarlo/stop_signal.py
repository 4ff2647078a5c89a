"""A stop asked for by a signal, kept until the campaign has acted on it.

The `mc` command turns SIGTERM and SIGINT into an exception raised from the signal
handler. Python runs a handler between bytecodes of the main thread, and an exception raised
while that thread is inside a finalizer (e.g. a Parquet writer's ``__del__``) is printed as
"Exception ignored" and dropped, so the campaign would go on and exit 0. The handler also
notes the signal here, and the campaign raises it again at its next recorded run."""

from __future__ import annotations

_pending: int | None = None


class Terminated(KeyboardInterrupt):
    """A signal (SIGTERM from batch systems, `timeout`, containers; SIGINT) raised like
    Ctrl-C for a clean stop.

    Parameters
    ----------
    signum : int
        The signal number; the command exits 128 + signum.
    """

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


def note(signum: int) -> None:
    """Remember that signal `signum` asked the campaign to stop.

    Parameters
    ----------
    signum : int
        The signal number.
    """
    global _pending
    _pending = int(signum)


def clear() -> None:
    """Forget a noted signal (the command that installed the handler has ended)."""
    global _pending
    _pending = None


def raise_if_pending() -> None:
    """Raise `Terminated` for a noted signal whose first exception may have been lost.

    Raises
    ------
    Terminated
        A signal was noted and not yet cleared.
    """
    if _pending is not None:
        raise Terminated(_pending)


__all__ = ["Terminated", "note", "clear", "raise_if_pending"]
