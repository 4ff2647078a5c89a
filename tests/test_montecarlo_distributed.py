"""Campaigns on a Dask cluster started here as separate `dask scheduler` and `dask worker`
processes on 127.0.0.1: the same figures as the serial campaign, no run lost when a worker
is killed mid-campaign, and an interrupted local campaign resumed to the same figures."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from dask_procs import free_port, start_scheduler, start_worker, stop, wait_workers
from formflight.io.results import read_json
from formflight.montecarlo import read_runs, run_campaign
from formflight.scenario import validate_scenario
from montecarlo_cases import CASES
from toml_writer import to_toml as _to_toml

KINDS = sorted(CASES)
PY = sys.executable


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    logs = tmp_path_factory.mktemp("dask-logs")
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    procs = [start_scheduler(port, logs / "scheduler.log")]
    try:
        procs += [start_worker(address, f"w{i}", logs / f"w{i}.log") for i in range(2)]
        wait_workers(address, 2)
        yield address, logs
    finally:
        for p in reversed(procs):
            stop(p)


@pytest.fixture(scope="module", params=KINDS)
def reference(request, tmp_path_factory):
    model = validate_scenario(CASES[request.param]())
    out = tmp_path_factory.mktemp(f"ref-{request.param}")
    run_campaign(model, out, threads=1, finalize=False)
    return model, read_runs(out)


def figures_of(records):
    return [(r["run"], r["seed"], r["status"], r["dispersions"], r["figures"], r["envelope"]) for r in records]


def test_dask_cluster_gives_bit_identical_figures(cluster, reference, tmp_path):
    address, _ = cluster
    model, ref = reference
    res = run_campaign(model, tmp_path, scheduler=address)
    assert res.completed == res.runs == len(ref)
    assert figures_of(read_runs(tmp_path)) == figures_of(ref)
    assert read_json(tmp_path / "manifest.json")["executor"] == f"dask {address}"


def test_killing_a_worker_mid_campaign_loses_no_run(cluster, reference, tmp_path):
    address, logs = cluster
    model, ref = reference
    victim = start_worker(address, "victim", logs / "victim.log")
    try:
        wait_workers(address, 3)
        # Warm the victim up (imports, first run) so that it takes its share from the start.
        from distributed import Client
        from formflight.montecarlo import execute_run

        mc = model.montecarlo
        with Client(address) as probe:
            addr = next(a for a, w in probe.scheduler_info()["workers"].items() if w["name"] == "victim")
            probe.submit(execute_run, model.model_dump(mode="json"), 0, mc.root_seed, mc.envelope_points,
                         workers=[addr], pure=False).result(timeout=60)
        state = {"killed_after": None}

        def on_record(rec):
            on_record.count += 1
            if state["killed_after"] is None and on_record.count >= 30:
                os.kill(victim.pid, signal.SIGKILL)
                state["killed_after"] = on_record.count

        on_record.count = 0
        res = run_campaign(model, tmp_path, scheduler=address, on_record=on_record)
        assert victim.wait(timeout=10) == -signal.SIGKILL
        assert state["killed_after"] < res.runs  # killed with most of the campaign still to run
        recs = read_runs(tmp_path)
        assert any(r["worker"] == "dask:victim" for r in recs)  # it took part before it died
        assert res.completed == res.runs == len(ref) and res.failed == 0
        assert figures_of(recs) == figures_of(ref)
    finally:
        stop(victim)


def test_interrupted_local_campaign_resumes_to_the_same_figures(reference, tmp_path):
    model, ref = reference
    scen = tmp_path / "campaign.json"
    scen.write_text(json.dumps(model.model_dump(mode="json")))
    toml_path = tmp_path / "campaign.toml"
    toml_path.write_text(_to_toml(model.model_dump(mode="json")))
    out = tmp_path / "out"
    exe = str(Path(PY).with_name("formflight"))
    cmd = [exe, "mc", str(toml_path), "--runs", str(len(ref)), "--out", str(out), "--threads", "2"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while time.time() < deadline:
        n = len(list((out / "runs").glob("run_*.parquet"))) if (out / "runs").exists() else 0
        if n >= 15:
            break
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "resume" in err and "Traceback" not in err
    done_before = len(list((out / "runs").glob("run_*.parquet")))
    assert 15 <= done_before < len(ref)
    assert read_json(out / "manifest.json")["status"] == "interrupted"
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr
    assert f"{len(ref) - done_before} run now" in res.stdout
    assert read_json(out / "manifest.json")["status"] == "complete"
    assert figures_of(read_runs(out)) == figures_of(ref)


def test_cli_local_cluster_matches_the_reference(reference, tmp_path):
    from formflight.cli.main import app
    from typer.testing import CliRunner

    model, ref = reference
    toml_path = tmp_path / "c.toml"
    toml_path.write_text(_to_toml(model.model_dump(mode="json")))
    res = CliRunner().invoke(app, ["mc", str(toml_path), "--runs", "12", "--out", str(tmp_path / "o"),
                                   "--local-cluster", "2"])
    assert res.exit_code == 0, res.stdout + res.stderr
    assert figures_of(read_runs(tmp_path / "o")) == figures_of(ref[:12])
    assert read_json(tmp_path / "o" / "manifest.json")["executor"] == "dask LocalCluster(2)"


def test_cli_rejects_two_executors(tmp_path):
    from formflight.cli.main import app
    from typer.testing import CliRunner

    res = CliRunner().invoke(app, ["mc", "propagation_demo", "--out", str(tmp_path), "--threads", "2",
                                   "--scheduler", "tcp://127.0.0.1:1"])
    assert res.exit_code == 2
    assert "--threads and --scheduler" in res.stderr and "Traceback" not in res.stderr
