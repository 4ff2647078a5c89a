"""`formflight` command: run scenarios, propagate orbits, validate files."""

from __future__ import annotations

import sys

import typer

from formflight.cli.mc_cmd import mc_cmd
from formflight.cli.propagate_cmd import propagate_cmd
from formflight.cli.scenario_cmds import export_oem_cmd, run_cmd, schema_cmd, validate_cmd


class _OneLineErrorsApp(typer.Typer):
    """A Typer app whose every failure is one line on stderr and a non-zero exit code.

    Click's usage errors (unknown option, unparsable value) would print a usage block
    and a framed box; errors raised by a command would print a traceback.
    """

    def __call__(self, *args, **kwargs):
        try:  # typer >= 0.20 carries its own copy of click
            from typer._click import exceptions as click_exc
        except ImportError:  # pragma: no cover - older typer on the click package
            from click import exceptions as click_exc

        kwargs.setdefault("standalone_mode", False)
        try:
            rc = super().__call__(*args, **kwargs)
        except click_exc.NoArgsIsHelpError as exc:
            typer.echo(exc.format_message())
            sys.exit(0)
        except click_exc.ClickException as exc:
            msg = " ".join(exc.format_message().split())
            typer.echo(f"error: {msg}", err=True)
            sys.exit(exc.exit_code or 2)
        except click_exc.Abort:
            typer.echo("error: aborted", err=True)
            sys.exit(130)
        except (ValueError, FloatingPointError, OSError) as exc:
            msg = " ".join(str(exc).split())
            typer.echo(f"error: {msg}", err=True)
            sys.exit(1)
        sys.exit(rc if isinstance(rc, int) else 0)


app = _OneLineErrorsApp(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False,
                        help="formflight: formation-flying GNC simulator.")


def _version(value: bool) -> None:
    if value:
        from formflight import __version__

        typer.echo(f"formflight {__version__}")
        raise typer.Exit()


@app.callback()
def main(version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                      help="Print the version and exit.")) -> None:
    """formflight: formation-flying GNC simulator."""


app.command("propagate")(propagate_cmd)
app.command("run")(run_cmd)
app.command("validate")(validate_cmd)
app.command("schema")(schema_cmd)
app.command("export-oem")(export_oem_cmd)
app.command("mc")(mc_cmd)


def fail(message: str, code: int = 2) -> None:
    """One-line error on stderr and a non-zero exit, never a traceback."""
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(app())
