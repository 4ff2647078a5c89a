"""Every file in tests/data/bad_scenarios (each valid but for one defect) is rejected by
`formflight validate` and by `formflight run` with exit code 2 and one line naming the field
its first line expects, no traceback, and no result file written."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from formflight.cli.main import app
from typer.testing import CliRunner

BAD = sorted((Path(__file__).parent / "data" / "bad_scenarios").glob("*.toml"))


def expected_path(path: Path) -> str:
    first = path.read_text().splitlines()[0]
    assert first.startswith("# expect: ")
    return first[len("# expect: "):].strip()


def test_there_are_at_least_a_hundred_bad_files():
    assert len(BAD) >= 100


@pytest.mark.parametrize("path", BAD, ids=lambda p: p.stem)
def test_bad_file_rejected_naming_the_field(path):
    res = CliRunner().invoke(app, ["validate", str(path)])
    out = res.stdout + res.stderr
    assert res.exit_code == 2, out
    assert "Traceback" not in out
    lines = [ln for ln in out.splitlines() if ln.strip()]
    want = expected_path(path)
    assert len(lines) == 1, lines  # one defect, one line
    assert lines[0].startswith(f"{want}: value ") and ": allowed: " in lines[0], out
    assert len(lines[0]) < 400
    assert res.exception is None or isinstance(res.exception, SystemExit)


@pytest.mark.parametrize("path", BAD, ids=lambda p: p.stem)
def test_bad_file_run_writes_nothing(path, tmp_path):
    out = tmp_path / "out"
    res = CliRunner().invoke(app, ["run", str(path), "--out", str(out)])
    lines = [ln for ln in (res.stdout + res.stderr).splitlines() if ln.strip()]
    assert res.exit_code == 2, lines
    assert len(lines) == 1 and lines[0].startswith(f"{expected_path(path)}: value "), lines
    assert not out.exists() or not any(out.iterdir())


@pytest.mark.parametrize("name", ["pwm_period_unstable", "nan_value", "unknown_key"])
def test_bad_file_rejected_by_the_installed_command(name):
    path = next(p for p in BAD if p.stem == name)
    exe = Path(sys.executable).with_name("formflight")
    res = subprocess.run([str(exe), "validate", str(path)], capture_output=True, text=True, timeout=60)
    assert res.returncode == 2
    assert "Traceback" not in res.stderr + res.stdout
    assert res.stderr.splitlines()[0].startswith(expected_path(path) + ": value ")


def test_good_file_exit_zero(tmp_path):
    good = tmp_path / "ok.toml"
    good.write_text('schema_version = 1\nkind = "station_keeping"\n[gnc]\npwm_period_s = 150.0\n')
    res = CliRunner().invoke(app, ["validate", str(good)])
    assert res.exit_code == 0, res.stdout + res.stderr


def test_several_problems_one_line_each(tmp_path):
    f = tmp_path / "many.toml"
    f.write_text('schema_version = 1\nkind = "station_keeping"\n[thruster]\nthrust_n = -1.0\nisp_s = 0.0\n'
                 '[deputy]\nwet_mass_kg = -7.0\n')
    res = CliRunner().invoke(app, ["validate", str(f)])
    assert res.exit_code == 2
    paths = sorted(ln.split(":")[0] for ln in res.stderr.splitlines() if ln.strip())
    assert paths == ["deputy.wet_mass_kg", "thruster.isp_s", "thruster.thrust_n"]
