"""A Dask campaign against a scheduler that has no worker (started here on 127.0.0.1 as its
own process) stops after --worker-timeout-s with one line and exit 2, nothing run; once a
worker joins, the same command computes every run, bit-identical to a serial campaign. A
cluster whose every worker leaves mid-campaign stops the same way (exit 1, runs not run)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from dask_procs import free_port, start_scheduler, start_worker, stop, wait_workers
from formflight.io.results import read_json
from formflight.montecarlo import CampaignIncomplete, NoDaskWorkers, read_runs, run_campaign
from formflight.scenario import validate_scenario
from montecarlo_cases import CASES
from toml_writer import to_toml

PY = sys.executable
RUNS = 4


@pytest.fixture()
def scheduler(tmp_path):
    port = free_port()
    proc = start_scheduler(port, tmp_path / "scheduler.log")
    address = f"tcp://127.0.0.1:{port}"
    try:
        from distributed import Client

        with Client(address, timeout=60):  # up and answering, still without workers
            pass
        yield address, tmp_path
    finally:
        stop(proc)


def _figures(records):
    return [(r["run"], r["seed"], r["status"], r["dispersions"], r["figures"], r["envelope"]) for r in records]


def test_no_worker_stops_with_exit_2_then_a_worker_resumes_it(scheduler, tmp_path):
    address, logs = scheduler
    scen = tmp_path / "c.toml"
    scen.write_text(to_toml(CASES["propagation"]()))
    out = tmp_path / "out"
    exe = str(Path(PY).with_name("formflight"))
    cmd = [exe, "mc", str(scen), "--runs", str(RUNS), "--out", str(out), "--scheduler", address,
           "--worker-timeout-s", "2"]
    # A hang fails the test through the subprocess timeout.
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    assert res.returncode == 2, res.stderr
    errors = [ln for ln in res.stderr.splitlines() if ln.startswith("error:")]
    assert len(errors) == 1 and "Traceback" not in res.stderr, res.stderr
    assert "no Dask worker joined within 2 s" in errors[0] and "--worker-timeout-s" in errors[0]
    assert f"{RUNS} runs not run" in errors[0]
    man = read_json(out / "manifest.json")
    assert (man["status"], man["completed"], man["not_run"]) == ("interrupted", 0, RUNS)
    assert not list(out.glob("runs/run_*.parquet"))

    worker = start_worker(address, "late", logs / "late.log")
    try:
        wait_workers(address, 1)
        res = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
        assert res.returncode == 0, res.stderr
    finally:
        stop(worker)
    man = read_json(out / "manifest.json")
    assert (man["status"], man["completed"], man["not_run"]) == ("complete", RUNS, 0)
    serial = tmp_path / "serial"
    run_campaign(validate_scenario(CASES["propagation"]()), serial, runs=RUNS, threads=1, finalize=False)
    assert _figures(read_runs(out)) == _figures(read_runs(serial))


def test_api_raises_the_typed_error(scheduler, tmp_path):
    address, _ = scheduler
    with pytest.raises(NoDaskWorkers, match=r"no Dask worker joined within 0\.5 s"):
        run_campaign(validate_scenario(CASES["propagation"]()), tmp_path / "o", runs=2, scheduler=address,
                     worker_timeout_s=0.5)
    assert read_json(tmp_path / "o" / "manifest.json")["not_run"] == 2
    with pytest.raises(ValueError, match="worker_timeout_s = 0"):
        run_campaign(validate_scenario(CASES["propagation"]()), tmp_path / "o", runs=2, scheduler=address,
                     worker_timeout_s=0)


def test_every_worker_leaving_mid_campaign_stops_it(scheduler, tmp_path):
    address, logs = scheduler
    worker = start_worker(address, "only", logs / "only.log")
    try:
        wait_workers(address, 1)
        model = validate_scenario(CASES["propagation"]())

        def on_record(rec):
            # The only worker dies after the first result: the rest cannot run anywhere.
            if worker.poll() is None:
                os.kill(worker.pid, signal.SIGKILL)

        with pytest.raises(CampaignIncomplete, match=r"every Dask worker left and none joined within 2 s"):
            run_campaign(model, tmp_path / "o", runs=40, scheduler=address, worker_timeout_s=2,
                         on_record=on_record)
    finally:
        stop(worker)
    man = read_json(tmp_path / "o" / "manifest.json")
    done = len(read_runs(tmp_path / "o"))
    assert man["status"] == "interrupted" and 1 <= done < 40 and man["not_run"] == 40 - done
