"""Campaigns and what batch systems do to them: one campaign per directory (a lock), the
manifest `complete` only once the statistics exist, a non-zero exit when runs failed,
temporaries of killed campaigns removed, and one-line messages."""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
from formflight.io.results import read_json
from formflight.montecarlo import (
    CampaignLocked,
    campaign_status,
    read_runs,
    run_campaign,
    run_seeds,
)
from formflight.montecarlo.campaign_dir import campaign_lock, is_locked, one_line, scratch_prefix
from formflight.scenario import validate_scenario
from montecarlo_cases import CASES
from toml_writer import to_toml

EXE = str(Path(sys.executable).with_name("formflight"))


def small_case(runs: int, root_seed: int = 424242) -> dict:
    data = CASES["propagation"]()
    data["montecarlo"].update(runs=runs, root_seed=root_seed)
    return data


def test_a_held_lock_refuses_a_second_campaign(tmp_path):
    model = validate_scenario(small_case(2))
    with campaign_lock(tmp_path):
        assert is_locked(tmp_path)
        with pytest.raises(CampaignLocked, match=r"^--out = .*: a campaign is running in this directory \(pid "):
            run_campaign(model, tmp_path)
    assert not is_locked(tmp_path)
    assert not (tmp_path / "runs").exists()  # refused before anything was written


def test_two_cli_campaigns_with_different_seeds_into_one_directory(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text(to_toml(small_case(30)), encoding="utf-8")
    out = tmp_path / "out"
    first = subprocess.Popen([EXE, "mc", str(path), "--out", str(out), "--threads", "1", "--seed", "1"],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.time() + 120
        while not (is_locked(out) and (out / "manifest.json").exists()) and time.time() < deadline:
            time.sleep(0.02)
        assert first.poll() is None, "the first campaign ended before the second could start"
        second = subprocess.run([EXE, "mc", str(path), "--out", str(out), "--threads", "1", "--seed", "2"],
                                capture_output=True, text=True, timeout=120)
        assert second.returncode == 2, second.stderr
        lines = [ln for ln in second.stderr.splitlines() if ln.strip()]
        assert len(lines) == 1 and "a campaign is running in this directory" in lines[0], lines
        _, err = first.communicate(timeout=300)
        assert first.returncode == 0, err
    finally:
        if first.poll() is None:
            first.kill()
    recs = read_runs(out)
    assert [r["run"] for r in recs] == list(range(30))
    assert [r["seed"] for r in recs] == [run_seeds(1, i)[1] for i in range(30)]  # only the first seed's runs
    assert read_json(out / "manifest.json")["root_seed"] == 1


def test_complete_is_written_only_after_the_statistics(tmp_path, monkeypatch):
    import formflight.montecarlo.statistics as statistics

    model = validate_scenario(small_case(3))
    real = statistics.finalize_campaign
    seen = {}

    def failing(out, records, nominal):
        seen["status"] = read_json(Path(out) / "manifest.json")["status"]
        seen["table"] = (Path(out) / "campaign.parquet").exists()
        raise RuntimeError("disk full")

    monkeypatch.setattr(statistics, "finalize_campaign", failing)
    with pytest.raises(RuntimeError, match="disk full"):
        run_campaign(model, tmp_path)
    assert seen == {"status": "running", "table": False}
    assert read_json(tmp_path / "manifest.json")["status"] == "interrupted"
    monkeypatch.setattr(statistics, "finalize_campaign", real)
    res = run_campaign(model, tmp_path)  # resume: nothing to run, the statistics are written
    assert res.executed == 0 and res.completed == 3
    assert (tmp_path / "campaign.parquet").exists() and (tmp_path / "statistics.json").exists()
    assert read_json(tmp_path / "manifest.json")["status"] == "complete"
    assert campaign_status(tmp_path) == "complete"


def test_runs_done_without_statistics_is_not_complete(tmp_path):
    run_campaign(validate_scenario(small_case(2)), tmp_path, finalize=False)
    assert read_json(tmp_path / "manifest.json")["status"] == "runs_done"
    assert not (tmp_path / "statistics.json").exists()


def _failing_case(tmp_path: Path) -> Path:
    # A uniform altitude over 50-300 km: draws below the 100 km perigee limit fail their run.
    data = small_case(8, root_seed=5)
    data["orbits"] = 1
    data["montecarlo"]["dispersions"] = [
        {"parameter": "chief.altitude_m", "distribution": "uniform", "low": 50e3, "high": 300e3, "apply": "set"}]
    path = tmp_path / "failing.toml"
    path.write_text(to_toml(data), encoding="utf-8")
    return path


def test_failed_runs_make_a_non_zero_exit(tmp_path):
    path = _failing_case(tmp_path)
    out = tmp_path / "out"
    res = subprocess.run([EXE, "mc", str(path), "--out", str(out), "--threads", "2"],
                         capture_output=True, text=True, timeout=300)
    recs = read_runs(out)
    failed = sum(r["status"] != "ok" for r in recs)
    assert 0 < failed < 8  # seed 5: some draws fall below the limit, some not
    assert res.returncode == 1, res.stderr
    assert res.stderr.strip().splitlines()[-1].startswith(f"error: {failed} of 8 runs failed")
    assert read_json(out / "manifest.json")["status"] == "complete"  # every run recorded
    for r in recs:
        if r["status"] != "ok":
            assert "\n" not in r["error"] and len(r["error"]) <= 400
            assert r["error"].startswith("ScenarioError") or "chief.altitude_m" in r["error"], r["error"]
    again = subprocess.run([EXE, "mc", str(path), "--out", str(out), "--allow-failed"],
                           capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr


def test_leftover_temporaries_are_removed_on_the_next_start(tmp_path):
    model = validate_scenario(small_case(2))
    run_campaign(model, tmp_path, runs=1)
    stale = [tmp_path / ".manifest.json.abc123.tmp", tmp_path / "runs" / ".run_000001.parquet.4242.tmp",
             tmp_path / ".campaign.parquet.x.tmp"]
    for p in stale:
        p.write_bytes(b"half")
    # The scratch directory of a process that is gone (a finished child's pid).
    from formflight.montecarlo.campaign import _scratch_dir

    dead = subprocess.run([sys.executable, "-c", f"import os; print(os.getpid(), {scratch_prefix(0)!r})"],
                          capture_output=True, text=True).stdout.split()[0]
    scratch = Path(_scratch_dir() or __import__("tempfile").gettempdir()) / f"formflight-{dead}-run7-zz"
    scratch.mkdir()
    keep = tmp_path / "notes.tmp"  # not a hidden temporary of an atomic write: kept
    keep.write_text("mine")
    res = run_campaign(model, tmp_path)
    assert res.executed == 1 and res.completed == 2
    assert not any(p.exists() for p in stale)
    assert not scratch.exists()
    assert keep.exists()


def test_messages_are_one_short_line():
    long = "line one\n" + "x" * 5000 + "\r\n\tend"
    flat = one_line(long)
    assert "\n" not in flat and "\r" not in flat and "\t" not in flat
    assert len(flat) <= 400 and flat.endswith(f"({len(' '.join(long.split()))} characters)")
    from formflight.scenario import ScenarioError

    with pytest.raises(ScenarioError) as exc:
        validate_scenario({"kind": "propagation", "name": "n" * 5000})
    line = exc.value.problems[0].line()
    assert line.startswith("name: value 'nnn") and len(line) < 200, line


def test_campaign_status_reads_a_dead_running_campaign_as_interrupted(tmp_path):
    # A manifest left at "running" by a killed process: nobody holds the lock.
    from formflight.io.results import write_json

    write_json(tmp_path / "manifest.json", {"status": "running"})
    assert campaign_status(tmp_path) == "interrupted"
    with campaign_lock(tmp_path):
        assert campaign_status(tmp_path) == "running"
    assert os.path.exists(tmp_path / ".campaign.lock")


def test_a_stop_signal_whose_exception_a_finalizer_dropped_still_stops_the_campaign(tmp_path):
    # Python drops an exception raised inside a finalizer (a Parquet writer's __del__, say)
    # with "Exception ignored": the signal handler's Terminated can vanish that way and the
    # campaign went on to exit 0 (seen once in the Dask fault test). The handler also notes
    # the signal; the campaign raises it at its next recorded run, which is kept.
    from formflight.montecarlo import stop_signal
    from formflight.montecarlo.stop_signal import Terminated

    model = validate_scenario(small_case(6))
    stop_signal.note(15)  # as if the handler's exception had been dropped
    try:
        with pytest.raises(Terminated) as info:
            run_campaign(model, tmp_path, threads=1)
    finally:
        stop_signal.clear()
    assert info.value.signum == 15
    assert read_json(tmp_path / "manifest.json")["status"] == "interrupted"
    assert len(list((tmp_path / "runs").glob("*.parquet"))) == 1
    res = run_campaign(model, tmp_path, threads=1)  # a plain resume finishes it
    assert res.completed == 6 and res.executed == 5
