"""`formflight` command: run scenarios, propagate orbits, validate files."""

from __future__ import annotations

import sys

import typer

from formflight.cli.mc_cmd import mc_cmd
from formflight.cli.propagate_cmd import propagate_cmd
from formflight.cli.scenario_cmds import export_oem_cmd, run_cmd, schema_cmd, validate_cmd

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False,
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
