"""Fault injection: SIGTERM and SIGKILL at random points of a local campaign and of a Dask
campaign (a worker, the client, the scheduler; all on 127.0.0.1, started and stopped here),
each followed by a plain resume. At the end every run is present once and bit-identical to
an uninterrupted campaign, and the status a reader gets was true at every point."""

from __future__ import annotations

import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from dask_procs import free_port, start_scheduler, start_worker, stop, wait_workers
from formflight.io.results import read_json
from formflight.montecarlo import campaign_status, read_runs, run_campaign
from formflight.scenario import validate_scenario
from montecarlo_cases import CASES
from toml_writer import to_toml

EXE = str(Path(sys.executable).with_name("formflight"))
RUNS = 40
# The kill points are drawn, and printed on failure, from this seed.
FAULT_SEED = 20261215


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    data = CASES["propagation"]()
    data["montecarlo"]["runs"] = RUNS
    model = validate_scenario(data)
    ref = tmp_path_factory.mktemp("reference")
    run_campaign(model, ref, threads=1, finalize=False)
    path = tmp_path_factory.mktemp("scenario") / "campaign.toml"
    path.write_text(to_toml(model.model_dump(mode="json")), encoding="utf-8")
    return path, read_runs(ref)


def figures_of(records):
    return [(r["run"], r["seed"], r["status"], r["dispersions"], r["figures"], r["envelope"]) for r in records]


def n_runs(out: Path) -> int:
    return len(list((out / "runs").glob("run_*.parquet"))) if (out / "runs").exists() else 0


class Watch:
    """Polls the campaign directory while a command runs: the status a reader sees must be
    "running" while the process lives (never "complete" before the statistics exist)."""

    def __init__(self, out: Path):
        self.out = out
        self.seen: list[str] = []

    def check(self) -> None:
        status = campaign_status(self.out)
        if status is None:
            return
        if not self.seen or self.seen[-1] != status:
            self.seen.append(status)
        if status == "complete":
            assert (self.out / "campaign.parquet").exists() and (self.out / "statistics.json").exists()


def run_until(cmd: list[str], out: Path, at_runs: int | None, act, watch: Watch, timeout: float = 240.0):
    """Start `cmd`; once `at_runs` run files exist, call act(proc) (None: let it run to its
    end); return (proc, stderr)."""
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + timeout
    acted = at_runs is None
    while proc.poll() is None and time.time() < deadline:
        watch.check()
        if not acted and n_runs(out) >= at_runs:
            act(proc)
            acted = True
        time.sleep(0.01)
    _, err = proc.communicate(timeout=120)
    watch.check()
    assert acted, f"the campaign ended before {at_runs} runs: {err[-500:]}"
    return proc, err


def assert_resumable(out: Path, before: int) -> int:
    assert campaign_status(out) == "interrupted"
    recs = read_runs(out)  # every run file on disk is whole
    assert all(r["status"] == "ok" for r in recs)  # a stop never records a run as failed
    assert len(recs) >= before
    return len(recs)


def resume_to_end(cmd: list[str], out: Path, ref, watch: Watch) -> None:
    proc, err = run_until(cmd, out, None, None, watch)
    assert proc.returncode == 0, err[-2000:]
    assert read_json(out / "manifest.json")["status"] == "complete"
    assert figures_of(read_runs(out)) == figures_of(ref)
    import pyarrow.parquet as pq

    table = pq.read_table(out / "campaign.parquet")
    assert sorted(table.column("run").to_pylist()) == list(range(RUNS))  # each run once
    assert np.all(table.column("ok").to_numpy())
    assert not list(out.rglob(".*.tmp"))  # no temporaries left behind
    assert watch.seen[-1] == "complete" and "complete" not in watch.seen[:-1]


def test_local_campaign_survives_sigterm_and_sigkill(case, tmp_path):
    path, ref = case
    rng = random.Random(FAULT_SEED)
    out = tmp_path / "out"
    cmd = [EXE, "mc", str(path), "--out", str(out), "--threads", "2"]
    watch = Watch(out)
    k1 = rng.randint(2, 12)
    proc, err = run_until(cmd, out, k1, lambda p: p.send_signal(signal.SIGTERM), watch)
    assert proc.returncode == 128 + signal.SIGTERM, err[-2000:]
    assert "resume" in err and "Traceback" not in err
    done = assert_resumable(out, k1)
    assert done < RUNS, f"k1 = {k1}: the stop came after the last run"
    k2 = rng.randint(done + 2, done + 12)
    proc, err = run_until(cmd, out, k2, lambda p: p.send_signal(signal.SIGKILL), watch)
    assert proc.returncode == -signal.SIGKILL
    assert read_json(out / "manifest.json")["status"] == "running"  # what the killed process left ...
    assert_resumable(out, k2)  # ... which a reader gets as "interrupted"
    resume_to_end(cmd, out, ref, watch)
    assert watch.seen == ["running", "interrupted", "running", "interrupted", "running", "complete"]


def test_dask_campaign_survives_a_lost_worker_client_and_scheduler(case, tmp_path):
    path, ref = case
    rng = random.Random(FAULT_SEED + 1)
    logs = tmp_path / "logs"
    logs.mkdir()
    out = tmp_path / "out"
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    cmd = [EXE, "mc", str(path), "--out", str(out), "--scheduler", address]
    watch = Watch(out)
    procs: list[subprocess.Popen] = []

    def start_cluster(tag: str) -> subprocess.Popen:
        sched = start_scheduler(port, logs / f"scheduler-{tag}.log")
        workers = [start_worker(address, f"{tag}-w{i}", logs / f"{tag}-w{i}.log") for i in range(2)]
        procs.extend([sched, *workers])
        wait_workers(address, 2)
        return workers[0]

    try:
        victim = start_cluster("a")
        # A worker killed at a random point: its runs go to the other worker, none is lost;
        # then SIGTERM to the client at another.
        k1 = rng.randint(2, 10)
        k2 = rng.randint(k1 + 2, k1 + 10)

        proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.time() + 240
        stage = 0
        while proc.poll() is None and time.time() < deadline:
            watch.check()
            if stage == 0 and n_runs(out) >= k1:
                victim.send_signal(signal.SIGKILL)
                stage = 1
            elif stage == 1 and n_runs(out) >= k2:
                proc.send_signal(signal.SIGTERM)
                stage = 2
            time.sleep(0.01)
        _, err = proc.communicate(timeout=120)
        watch.check()
        assert stage == 2, f"the campaign ended before k2 = {k2}: {err[-500:]}"
        assert victim.wait(timeout=10) == -signal.SIGKILL
        assert proc.returncode == 128 + signal.SIGTERM, err[-2000:]
        done = assert_resumable(out, k2)
        # Resumed, then the scheduler is lost at a random point: the runs not done are not
        # run (not failed), the command says so with exit 1, and a plain resume computes them.
        k3 = rng.randint(done + 2, min(done + 10, RUNS - 2))
        scheduler = procs[0]
        proc, err = run_until(cmd, out, k3, lambda p: scheduler.send_signal(signal.SIGKILL), watch)
        assert proc.returncode == 1, err[-2000:]
        last = err.strip().splitlines()[-1]
        assert last.startswith("error: ") and "runs not run" in last and "resume" in last, last
        assert "Traceback" not in err
        assert_resumable(out, k3)
        for p in procs:
            stop(p)
        procs.clear()
        start_cluster("b")
        resume_to_end(cmd, out, ref, watch)
        assert watch.seen == ["running", "interrupted", "running", "interrupted", "running", "complete"]
    finally:
        for p in reversed(procs):
            stop(p)
