"""`formflight` command: run scenarios, propagate orbits, validate files."""

from __future__ import annotations

import sys

import typer

from formflight.cli.builtin_cmds import list_cmd, show_cmd
from formflight.cli.errors import OneLineErrorsTyper, fail, one_line
from formflight.cli.mc_cmd import mc_cmd
from formflight.cli.propagate_cmd import propagate_cmd
from formflight.cli.scenario_cmds import export_oem_cmd, run_cmd, schema_cmd, validate_cmd

# rich_markup_mode=None: help texts are printed as written, so the units in brackets
# ([m], [deg], [s]) and table names ([montecarlo]) are not taken for markup.
app = OneLineErrorsTyper(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False,
                         rich_markup_mode=None, context_settings={"help_option_names": ["-h", "--help"]},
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


app.command("list")(list_cmd)
app.command("show")(show_cmd)
app.command("propagate")(propagate_cmd)
app.command("run")(run_cmd)
app.command("validate")(validate_cmd)
app.command("schema")(schema_cmd)
app.command("export-oem")(export_oem_cmd)
app.command("mc")(mc_cmd)


def entry_point(argv: list[str] | None = None) -> int:
    """The installed `formflight` command: every failure is one line on stderr.

    Parameters
    ----------
    argv : list of str, optional
        Arguments after the program name (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit code: 0 on success, 2 for any error, 130 when interrupted.
    """
    return one_line(app, sys.argv[1:] if argv is None else list(argv))


__all__ = ["app", "entry_point", "fail"]

if __name__ == "__main__":  # pragma: no cover
    sys.exit(entry_point())
