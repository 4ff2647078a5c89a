"""`formflight run | validate | schema | export-oem`: scenario files in, results out."""

from __future__ import annotations

import json
from pathlib import Path

import typer


def _fail(message: str, code: int = 2) -> None:
    from formflight.cli.errors import fail

    fail(message, code)


def _load(scenario: str):
    from formflight.scenario import ScenarioError, load_scenario

    try:
        return load_scenario(scenario)
    except ScenarioError as exc:
        for p in exc.problems:
            typer.echo(p.line(), err=True)
        raise typer.Exit(2) from None


def validate_cmd(file: str = typer.Argument(..., metavar="FILE", help="Scenario file (.toml) or built-in name.")) -> None:
    """Check a scenario file: exit 0, or exit 2 with one line per problem
    (`path.to.field: value V: allowed: ...`)."""
    try:
        model = _load(file)
    except typer.Exit:
        raise
    except Exception as exc:  # noqa: BLE001 - a checker must never show a traceback
        _fail(f"<file>: value {file!r}: allowed: a readable scenario ({type(exc).__name__}: {exc})", 2)
        return
    typer.echo(f"{file}: ok ({model.kind}, schema_version {model.schema_version})")


def schema_cmd(out: Path = typer.Option(None, "--out", help="Write the schema to this file instead of stdout.")) -> None:
    """Print the JSON Schema of scenario files (for editors: completion and checking)."""
    from formflight.scenario import json_schema

    text = json.dumps(json_schema(), indent=2)
    if out is None:
        typer.echo(text)
    else:
        out.write_text(text + "\n", encoding="utf-8")
        typer.echo(f"wrote {out}")


def run_cmd(
    scenario: str = typer.Argument(..., metavar="SCENARIO",
                                   help="Scenario file (.toml) or built-in name (see `formflight list`)."),
    out: Path = typer.Option(..., "--out", help="Results directory (created; must be empty unless --force)."),
    seed: int = typer.Option(0, "--seed", min=0, help="Seed of every random draw of the run."),
    force: bool = typer.Option(False, "--force", help="Run into a non-empty --out, removing the files a "
                               "previous run listed in its manifest.json."),
) -> None:
    """Run a scenario and write its results (Parquet histories, summary.json, manifest.json)."""
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from formflight.cli.out_dir import prepare_out_dir
    from formflight.runners import progress_reporter, run_scenario

    model = _load(scenario)
    prepare_out_dir(out, force=force)
    console = Console(stderr=True)
    try:
        with Progress(TextColumn("{task.description}"), BarColumn(), TimeElapsedColumn(), console=console,
                      transient=True) as bar:
            task = bar.add_task(f"{model.kind} {model.name or scenario}", total=None)

            def show(done, total, label):
                bar.update(task, completed=done, total=total, description=f"{model.name or scenario}: {label}")

            with progress_reporter(show):
                summary = run_scenario(model, out, seed)
    except ValueError as exc:
        _fail(f"error: {exc}", 2)
        return
    except (FloatingPointError, RuntimeError, ArithmeticError) as exc:
        _fail(f"error: the run stopped: {exc}", 2)
        return
    from formflight.runners import get_runner

    runner = get_runner(model.kind)
    if runner.printer is not None:
        runner.printer(summary)
    elif runner.cli_table:
        _print_summary(summary)
    typer.echo(f"wrote {out}/ (summary.json, manifest.json and time histories)")


def _print_summary(summary: dict) -> None:
    from rich.table import Table

    from formflight.montecarlo.campaign import flatten

    flat = flatten(summary)
    table = Table(title="summary", show_header=True)
    table.add_column("figure")
    table.add_column("value", justify="right")
    for k, v in list(flat.items())[:40]:
        table.add_row(k, f"{v:.6g}")
    _wide_console().print(table)


def export_oem_cmd(
    dir: Path = typer.Argument(..., metavar="DIR", help="Results directory written by `formflight run`."),
    out: Path = typer.Option(None, "--out", help="Directory for ephemeris_<name>.oem (default DIR), or one "
                             ".oem file with --spacecraft."),
    spacecraft: str = typer.Option(None, "--spacecraft", help="Export only this spacecraft (default: each one)."),
    step_s: float = typer.Option(None, "--step-s", help="Output spacing, a whole multiple of the results' "
                                 "sampling [s] (default: every sample)."),
    start: str = typer.Option(None, "--start", help="Start of the window: seconds since the epoch [s] or an "
                              "ISO 8601 UTC time."),
    stop: str = typer.Option(None, "--stop", help="End of the window: seconds since the epoch [s] or an "
                             "ISO 8601 UTC time."),
    degree: int = typer.Option(5, "--degree", help="Hermite INTERPOLATION_DEGREE written in the files (odd) [-]."),
    time_system: str = typer.Option("UTC", "--time-system", help="TIME_SYSTEM of the epochs: UTC (leap seconds "
                                    "labelled 23:59:60), TAI, TT, GPS or TDB."),
) -> None:
    """Write each spacecraft's ECI ephemeris as a CCSDS OEM (KVN): one file per spacecraft,
    a new segment at every impulsive velocity change."""
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

    from formflight.io.oem import export_oem

    with Progress(TextColumn("OEM states"), BarColumn(), MofNCompleteColumn(), console=Console(stderr=True),
                  transient=True) as bar:
        task = bar.add_task("oem", total=None)
        paths = export_oem(dir, out, spacecraft=spacecraft, step_s=step_s, start=start, stop=stop, degree=degree,
                           time_system=time_system,
                           progress=lambda done, total: bar.update(task, completed=done, total=total))
    for path in paths:
        typer.echo(f"wrote {path}")


__all__ = ["validate_cmd", "schema_cmd", "run_cmd", "export_oem_cmd"]


def _wide_console():
    """A rich console; when the output is not a terminal, wide enough for the figure names."""
    from rich.console import Console

    console = Console()
    return console if console.is_terminal else Console(width=160)
