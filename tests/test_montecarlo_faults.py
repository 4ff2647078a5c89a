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
RUNS = 60
# The kill points are drawn, and printed on failure, from this seed.
FAULT_SEED = 20261215


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    data = CASES["propagation"]()
    data["montecarlo"]["runs"] = RUNS
    data["orbits"] = 1  # short runs: the faults, not the runs, are the subject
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


def run_until(cmd: list[str], out: Path, faults, watch: Watch, timeout: float = 240.0):
    """Start `cmd`; for each (at_runs, act) of `faults` in turn, call act(proc) once
    `at_runs` run files exist; return (proc, stderr) when the command has ended."""
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + timeout
    pending = list(faults)
    while proc.poll() is None and time.time() < deadline:
        watch.check()
        if pending and n_runs(out) >= pending[0][0]:
            pending.pop(0)[1](proc)
        time.sleep(0.01)
    _, err = proc.communicate(timeout=120)
    watch.check()
    assert not pending, f"the campaign ended before {pending[0][0]} runs: {err[-500:]}"
    return proc, err


def assert_resumable(out: Path, before: int) -> int:
    assert campaign_status(out) == "interrupted"
    recs = read_runs(out)  # every run file on disk is whole
    assert all(r["status"] == "ok" for r in recs)  # a stop never records a run as failed
    assert len(recs) >= before
    return len(recs)


def resume_to_end(cmd: list[str], out: Path, ref, watch: Watch) -> None:
    proc, err = run_until(cmd, out, [], watch)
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
    proc, err = run_until(cmd, out, [(k1, lambda p: p.send_signal(signal.SIGTERM))], watch)
    assert proc.returncode == 128 + signal.SIGTERM, err[-2000:]
    assert "resume" in err and "Traceback" not in err
    done = assert_resumable(out, k1)
    assert done < RUNS, f"k1 = {k1}: the stop came after the last run"
    k2 = rng.randint(done + 2, done + 12)
    proc, err = run_until(cmd, out, [(k2, lambda p: p.send_signal(signal.SIGKILL))], watch)
    assert proc.returncode == -signal.SIGKILL
    assert read_json(out / "manifest.json")["status"] == "running"  # what the killed process left ...
    assert_resumable(out, k2)  # ... which a reader gets as "interrupted"
    resume_to_end(cmd, out, ref, watch)
    assert watch.seen == ["running", "interrupted", "running", "interrupted", "running", "complete"]


def test_dask_campaign_survives_lost_workers_client_and_scheduler(case, tmp_path):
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

    def start_cluster(tag: str) -> tuple[subprocess.Popen, subprocess.Popen]:
        """A scheduler and two workers on `port`: (scheduler, first worker)."""
        sched = start_scheduler(port, logs / f"scheduler-{tag}.log")
        workers = [start_worker(address, f"{tag}-w{i}", logs / f"{tag}-w{i}.log") for i in range(2)]
        procs.extend([sched, *workers])
        wait_workers(address, 2)
        return sched, workers[0]

    def restart_cluster(tag: str) -> tuple[subprocess.Popen, subprocess.Popen]:
        for p in procs:
            stop(p)
        procs.clear()
        return start_cluster(tag)

    def assert_cluster_lost(proc, err, at_runs):
        # The runs not done are not run (not failed): exit 1 saying so, resumable.
        assert proc.returncode == 1, err[-2000:]
        last = err.strip().splitlines()[-1]
        assert last.startswith("error: ") and "runs not run" in last and "resume" in last, last
        assert "Traceback" not in err
        return assert_resumable(out, at_runs)

    try:
        # 1. A worker SIGKILLed at a random point (its runs go to the other worker, none is
        # lost), then the client SIGTERMed at another: exit 143, interrupted.
        sched, worker = start_cluster("a")
        k1 = rng.randint(2, 8)
        k2 = rng.randint(k1 + 2, k1 + 8)
        proc, err = run_until(cmd, out, [(k1, lambda p: worker.send_signal(signal.SIGKILL)),
                                         (k2, lambda p: p.send_signal(signal.SIGTERM))], watch)
        assert worker.wait(timeout=10) == -signal.SIGKILL
        assert proc.returncode == 128 + signal.SIGTERM, err[-2000:]
        done = assert_resumable(out, k2)
        # 2. Resumed, then the scheduler SIGKILLed.
        k3 = rng.randint(done + 2, done + 8)
        proc, err = run_until(cmd, out, [(k3, lambda p: sched.send_signal(signal.SIGKILL))], watch)
        done = assert_cluster_lost(proc, err, k3)
        # 3. On a new cluster: a worker SIGTERMed (it leaves, the other carries on), then the
        # scheduler SIGTERMed.
        sched, worker = restart_cluster("b")
        k4 = rng.randint(done + 2, done + 6)
        k5 = rng.randint(k4 + 2, k4 + 6)
        proc, err = run_until(cmd, out, [(k4, lambda p: worker.send_signal(signal.SIGTERM)),
                                         (k5, lambda p: sched.send_signal(signal.SIGTERM))], watch)
        assert worker.wait(timeout=30) is not None
        done = assert_cluster_lost(proc, err, k5)
        assert done < RUNS
        # 4. A plain resume on a new cluster finishes the campaign.
        restart_cluster("c")
        resume_to_end(cmd, out, ref, watch)
        assert watch.seen == ["running", "interrupted"] * 3 + ["running", "complete"]
    finally:
        for p in reversed(procs):
            stop(p)
