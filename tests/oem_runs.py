"""Run a scenario through the CLI and export its OEM: shared by the OEM and time-scale tests."""

from __future__ import annotations

from pathlib import Path

from formflight.cli.main import app
from typer.testing import CliRunner


def run_and_export_oem(out: Path, scenario_toml: str) -> tuple[Path, str]:
    """(results directory, OEM text) of `formflight run` + `formflight export-oem`."""
    scen = out / "s.toml"
    scen.write_text(scenario_toml)
    run_dir = out / "run"
    res = CliRunner().invoke(app, ["run", str(scen), "--out", str(run_dir)])
    assert res.exit_code == 0, res.stdout + res.stderr
    res = CliRunner().invoke(app, ["export-oem", str(run_dir)])
    assert res.exit_code == 0, res.stdout + res.stderr
    return run_dir, (run_dir / "ephemeris.oem").read_text()
