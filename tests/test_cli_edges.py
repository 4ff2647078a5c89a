"""The command line at its edges: every failure is one line on stderr and exit code 2 (no
traceback), help texts keep their units, built-ins can be listed and shown, `run` refuses
to mix results, and an unreachable Dask scheduler is named in one line."""

from __future__ import annotations

import os
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
from formflight.cli.main import entry_point
from formflight.scenario.loader import builtin_names, builtin_text, load_scenario

EXE = str(Path(sys.executable).with_name("formflight"))

SHORT_PROPAGATION = 'schema_version = 1\nkind = "propagation"\norbits = 1\noutput_step_s = 60.0\n[dynamics]\nstep_s = 10.0\n' \
                    '[chief]\naltitude_m = 600e3\n'


def cli(*args: str, cwd: Path | None = None, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run([EXE, *args], capture_output=True, text=True, timeout=timeout, cwd=cwd)


def assert_one_line_error(res, *words: str) -> str:
    """Exit 2, no traceback, exactly one `error:` line on stderr, and it is the last line."""
    out = res.stdout + res.stderr
    assert res.returncode == 2, out
    assert "Traceback" not in out
    lines = [ln for ln in res.stderr.splitlines() if ln.strip()]
    errors = [ln for ln in lines if ln.startswith("error:")]
    assert len(errors) == 1 and lines[-1] == errors[0], res.stderr
    for w in words:
        assert w in errors[0], errors[0]
    return errors[0]


def test_run_into_an_existing_file_is_one_line(tmp_path):
    (tmp_path / "afile").write_text("x")
    assert_one_line_error(cli("run", "sk_pco100", "--out", "afile", cwd=tmp_path), "--out", "afile")


def test_propagate_into_an_unwritable_place_is_one_line(tmp_path):
    res = cli("propagate", "--orbits", "0.01", "--out", "/proc/formflight/x.parquet")
    assert_one_line_error(res, "/proc/formflight")


@pytest.mark.parametrize("exc, words", [
    (PermissionError(13, "Permission denied", "/results/summary.json"), ("/results/summary.json", "permission denied")),
    (RuntimeError("the run stopped at t_s = 12.0"), ("t_s = 12.0",)),
    (KeyError("oops"), ("internal error", "KeyError")),
    (ValueError("orbits: value -1: allowed: > 0"), ("orbits",)),
])
def test_an_exception_raised_inside_a_command_is_one_line(exc, words, monkeypatch, tmp_path, capsys):
    import formflight.runners as runners

    def boom(*_a, **_k):
        raise exc

    monkeypatch.setattr(runners, "run_scenario", boom)
    monkeypatch.delenv("FORMFLIGHT_DEBUG", raising=False)
    rc = entry_point(["run", "sk_pco100", "--out", str(tmp_path / "r")])
    err = capsys.readouterr().err
    assert rc == 2
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error:"), err
    assert all(w in lines[0] for w in words), lines[0]


def test_interrupt_inside_a_command_exits_130(monkeypatch, tmp_path, capsys):
    import formflight.runners as runners

    def stop(*_a, **_k):
        raise KeyboardInterrupt

    monkeypatch.setattr(runners, "run_scenario", stop)
    assert entry_point(["run", "sk_pco100", "--out", str(tmp_path / "r")]) == 130
    assert "Traceback" not in capsys.readouterr().err


@pytest.mark.parametrize("args, words", [
    (["propagate", "--orbits", "abc"], ("'--orbits'",)),
    (["propagate", "--orbits", "-1"], ("--orbits = -1.0", "> 0")),
    (["propagate", "--step-s", "0"], ("--step-s",)),
    (["propagate", "--bogus"], ("--bogus",)),
    (["run", "sk_pco100"], ("'--out'",)),
    (["nosuchcommand"], ("nosuchcommand",)),
    (["mc", "sk_pco100", "--out", "m", "--threads", "2", "--local-cluster", "2"], ("--threads and --local-cluster",)),
    (["show", "sk_pco10"], ("sk_pco10", "did you mean 'sk_pco100'")),
    (["export-oem", "nodir"], ("nodir",)),
])
def test_usage_errors_are_one_line_naming_the_flag(args, words, tmp_path):
    assert_one_line_error(cli(*args, cwd=tmp_path), *words)


def test_help_keeps_units_and_table_names():
    prop = cli("propagate", "--help")
    assert prop.returncode == 0
    text = " ".join(prop.stdout.split())
    for unit in ("[m]", "[deg]", "[s]", "[-]"):
        assert unit in text, unit
    mc = cli("mc", "-h")
    assert mc.returncode == 0 and "[montecarlo]" in " ".join(mc.stdout.split())


def test_no_arguments_prints_help_and_exits_zero():
    res = cli()
    assert res.returncode == 0 and "Commands" in res.stdout and "list" in res.stdout


def test_unknown_keys_get_a_suggestion_and_every_problem_comes_in_one_round(tmp_path):
    f = tmp_path / "typos.toml"
    f.write_text('schema_version = 1\nkind = "station_keeping"\n[gnc]\npwm_perod_s = 150.0\n'
                 '[thruster]\nthrust_n = -1.0\n[chief]\naltitde_m = 5e5\n')
    res = cli("validate", str(f))
    assert res.returncode == 2 and "Traceback" not in res.stderr
    lines = res.stderr.splitlines()
    assert len(lines) == 3, res.stderr
    assert any(ln.startswith("gnc.pwm_perod_s:") and "did you mean `pwm_period_s`" in ln for ln in lines)
    assert any(ln.startswith("chief.altitde_m:") and "did you mean `altitude_m`" in ln for ln in lines)
    assert any(ln.startswith("thruster.thrust_n:") for ln in lines)


def test_list_names_every_builtin_with_its_kind():
    res = cli("list")
    assert res.returncode == 0
    rows = [ln.split() for ln in res.stdout.splitlines() if ln.strip()]
    assert [r[0] for r in rows] == builtin_names()
    for r in rows:
        assert r[1] == tomllib.loads(builtin_text(r[0]))["kind"]
        assert len(r) > 2  # a description follows


def test_show_prints_a_file_that_loads_as_the_builtin(tmp_path):
    res = cli("show", "sk_ato1000")
    assert res.returncode == 0
    f = tmp_path / "mine.toml"
    f.write_text(res.stdout)
    assert load_scenario(f).model_dump() == load_scenario("sk_ato1000").model_dump()


def test_run_refuses_a_non_empty_out_unless_force_which_clears_the_old_run(tmp_path):
    scen = tmp_path / "short.toml"
    scen.write_text(SHORT_PROPAGATION)
    out = tmp_path / "res"
    assert cli("run", str(scen), "--out", str(out)).returncode == 0
    (out / "old_listed.parquet").write_text("stale")
    man = out / "manifest.json"
    import json

    data = json.loads(man.read_text())
    data["files"].append("old_listed.parquet")
    man.write_text(json.dumps(data))
    (out / "notes.txt").write_text("mine")
    assert_one_line_error(cli("run", str(scen), "--out", str(out)), "--out", "--force")
    res = cli("run", str(scen), "--out", str(out), "--force")
    assert res.returncode == 0, res.stderr
    assert not (out / "old_listed.parquet").exists()  # the previous run's file is gone
    assert (out / "notes.txt").read_text() == "mine"  # a file no manifest listed stays
    assert "old_listed.parquet" not in json.loads(man.read_text())["files"]


def test_unreachable_scheduler_says_where_it_connects_and_fails_in_one_line(tmp_path):
    scen = tmp_path / "short.toml"
    scen.write_text(SHORT_PROPAGATION)
    env_port = "tcp://127.0.0.1:1"  # port 1: nothing listens, the connection is refused
    res = cli("mc", str(scen), "--runs", "2", "--out", str(tmp_path / "c"), "--scheduler", env_port,
              "--scheduler-timeout-s", "2", timeout=60)
    assert "connecting to the Dask scheduler at tcp://127.0.0.1:1 (timeout 2 s)" in res.stderr
    assert_one_line_error(res, "--scheduler = 'tcp://127.0.0.1:1'", "2 s")


def test_debug_variable_shows_the_traceback(monkeypatch, tmp_path):
    import formflight.runners as runners

    def boom(*_a, **_k):
        raise KeyError("x")

    monkeypatch.setattr(runners, "run_scenario", boom)
    monkeypatch.setenv("FORMFLIGHT_DEBUG", "1")
    with pytest.raises(KeyError):
        entry_point(["run", "sk_pco100", "--out", str(tmp_path / "r")])
    assert os.environ["FORMFLIGHT_DEBUG"] == "1"
