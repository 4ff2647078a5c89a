"""One-line errors for every command: a failure is `error: ...` on stderr and exit code 2,
never a traceback (set FORMFLIGHT_DEBUG=1 to see one).

Only typer's public API is used: `typer.Exit`, `typer.Abort`, and the duck type of a
Click usage error (`format_message()` and `exit_code`), so the same code works whether
typer carries its own copy of Click or uses the `click` package."""

from __future__ import annotations

import functools
import os
from collections.abc import Callable
from typing import Any

import typer

EXIT_ERROR = 2
EXIT_INTERRUPTED = 130


def _flat(text: str) -> str:
    return " ".join(str(text).split())


def message_of(exc: BaseException) -> str:
    """The one-line message of an exception raised inside a command.

    Parameters
    ----------
    exc : BaseException
        The exception.

    Returns
    -------
    str
        For an OSError the file and what went wrong; for a ValueError, ArithmeticError or
        RuntimeError its message on one line; anything else is reported as an internal error.
    """
    if isinstance(exc, OSError):
        # "[Errno 13] Permission denied: 'x'" -> "permission denied: x"
        where = exc.filename if exc.filename is not None else ""
        what = exc.strerror or _flat(str(exc))
        return f"{where}: {what.lower()}" if where != "" else what.lower()
    if isinstance(exc, (ValueError, ArithmeticError, RuntimeError)):
        return _flat(str(exc)) or type(exc).__name__
    # Anything else is a fault of formflight, not of the input: say so, still in one line.
    return f"internal error ({type(exc).__name__}: {_flat(str(exc))}); rerun with FORMFLIGHT_DEBUG=1 for details"


def fail(message: str, code: int = EXIT_ERROR) -> None:
    """Print ``error: message`` on stderr and stop the command.

    Parameters
    ----------
    message : str
        What is wrong, naming the flag or key, the value and what is allowed.
    code : int
        Exit code (2 for bad input or a failed run).

    Raises
    ------
    typer.Exit
        Always.
    """
    text = _flat(message)
    typer.echo(text if text.startswith(("error:", "interrupted")) else f"error: {text}", err=True)
    raise typer.Exit(code)


def guarded(fn: Callable[..., Any]) -> Callable[..., Any]:
    """Wrap a command so that whatever it raises becomes one line and exit code 2.

    Parameters
    ----------
    fn : callable
        The command.

    Returns
    -------
    callable
        The wrapped command (same signature, so Typer reads the same options).
    """

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return fn(*args, **kwargs)
        except (typer.Exit, typer.Abort):
            raise
        except KeyboardInterrupt:
            fail("interrupted", EXIT_INTERRUPTED)
        except Exception as exc:
            if os.environ.get("FORMFLIGHT_DEBUG"):
                raise
            if _is_click_error(exc):
                raise
            fail(message_of(exc))

    return wrapper


class OneLineErrorsTyper(typer.Typer):
    """A Typer app whose every command is `guarded`."""

    def command(self, *args: Any, **kwargs: Any):
        """Register a command whose failures are one line and exit code 2 (see `guarded`).

        Parameters
        ----------
        *args
            As for ``typer.Typer.command`` (the command's name).
        **kwargs
            As for ``typer.Typer.command`` (help, context settings, ...).

        Returns
        -------
        callable
            A decorator registering the guarded command and returning the function unchanged.
        """
        register = super().command(*args, **kwargs)

        def decorator(fn: Callable[..., Any]) -> Callable[..., Any]:
            register(guarded(fn))
            return fn

        return decorator


def _is_click_error(exc: BaseException) -> bool:
    return callable(getattr(exc, "format_message", None)) and isinstance(getattr(exc, "exit_code", None), int)


def one_line(app: typer.Typer, args: list[str]) -> int:
    """Run the CLI without Click's standalone mode; usage errors become one line.

    Parameters
    ----------
    app : typer.Typer
        The application.
    args : list of str
        Command-line arguments (none: ``--help``).

    Returns
    -------
    int
        The exit code: 0, 2 for a usage or command error, 130 when interrupted.
    """
    if not args:
        args = ["--help"]
    try:
        rc = app(args=args, prog_name="formflight", standalone_mode=False)
    except typer.Exit as exc:
        return int(exc.exit_code or 0)
    except (typer.Abort, KeyboardInterrupt):
        typer.echo("interrupted", err=True)
        return EXIT_INTERRUPTED
    except Exception as exc:
        if os.environ.get("FORMFLIGHT_DEBUG"):
            raise
        if _is_click_error(exc):
            click_exc: Any = exc
            typer.echo(f"error: {_flat(click_exc.format_message())}", err=True)
            code = click_exc.exit_code
            return EXIT_ERROR if code in (None, 0, 1) else int(code)
        typer.echo(f"error: {message_of(exc)}", err=True)
        return EXIT_ERROR
    return rc if isinstance(rc, int) else 0
