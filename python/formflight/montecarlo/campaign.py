"""Monte Carlo campaigns: the same dispersed runs serially, on local threads, or on a Dask
cluster, each run written to DIR/runs/ as it finishes so a campaign can be resumed."""

from __future__ import annotations

import concurrent.futures as cf
import json
import math
import os
import tempfile
import time
import traceback
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from formflight.io.atomic import durable_replace
from formflight.io.results import read_json, write_json
from formflight.montecarlo import stop_signal
from formflight.montecarlo.campaign_dir import (
    CampaignMismatch,
    campaign_lock,
    one_line,
    remove_dead_scratch,
    remove_temporaries,
    scratch_prefix,
)
from formflight.montecarlo.dask_runs import run_dask
from formflight.montecarlo.dispersions import apply_values, draw, nominal_dict, run_seeds
from formflight.scenario import MonteCarlo, validate_scenario

RUNS_DIR = "runs"
TIMING_SUFFIXES = ("wall_time_s", "optimization_time_s", "_cpu_s")


def run_file(out_dir: Path, index: int) -> Path:
    """Path of a run's record.

    Parameters
    ----------
    out_dir : pathlib.Path
        The campaign directory.
    index : int
        Run index.

    Returns
    -------
    pathlib.Path
        ``runs/run_NNNNNN.parquet``.
    """
    return Path(out_dir) / RUNS_DIR / f"run_{index:06d}.parquet"


def flatten(summary: Any, prefix: str = "") -> dict[str, float]:
    """Numeric leaves of a summary (lists indexed by position).

    Parameters
    ----------
    summary : object
        Nested dicts and lists.
    prefix : str
        Dotted prefix of the keys.

    Returns
    -------
    dict of str to float
        {dotted.key: value}.

    Examples
    --------
    >>> from formflight.montecarlo.campaign import flatten
    >>> flatten({"dv": {"chaser1": 1.5}, "ok": "yes"})
    {'dv.chaser1': 1.5}
    """
    out: dict[str, float] = {}
    if isinstance(summary, dict):
        items: Iterable = summary.items()
    elif isinstance(summary, (list, tuple)):
        items = enumerate(summary)
    else:
        if isinstance(summary, (bool, np.bool_)):
            return {prefix: float(summary)}
        if isinstance(summary, (int, float, np.integer, np.floating)):
            return {prefix: float(summary)}
        return {}
    for k, v in items:
        out.update(flatten(v, f"{prefix}.{k}" if prefix else str(k)))
    return out


def _envelope(runner, model, tmp: Path, points: int) -> tuple[list[float], list[float]]:
    fname = runner.envelope_file
    column = runner.envelope_column_for(model)
    if not fname or not column or not (tmp / fname).is_file():
        return [], []
    import pyarrow.parquet as pq

    table = pq.read_table(tmp / fname, columns=["t_s", column])
    t = table.column("t_s").to_numpy()
    y = table.column(column).to_numpy()
    if len(t) == 0:
        return [], []
    grid = np.linspace(t[0], t[-1], points)
    return grid.tolist(), np.interp(grid, t, y).tolist()


def _scratch_dir() -> str | None:
    # A run's files are read once and deleted: keep them in memory where the system allows.
    shm = Path("/dev/shm")
    return str(shm) if shm.is_dir() and os.access(shm, os.W_OK) else None


def execute_run(nominal: dict, index: int, root_seed: int, envelope_points: int = 200) -> dict:
    """Run one member of a campaign: draw, check, simulate, summarize.

    Never raises: a failure comes back as status "failed" with its error, so the campaign
    goes on. A pure function of its arguments, so any thread, process or machine computes
    the same record.

    Parameters
    ----------
    nominal : dict
        The nominal scenario (JSON-able dump).
    index : int
        Run index, >= 0.
    root_seed : int
        The campaign's root seed.
    envelope_points : int
        Samples of the run's envelope series kept.

    Returns
    -------
    dict
        The run record: run, seed, status, error, wall_time_s, dispersions, figures, timing
        and the envelope.
    """
    from formflight.runners import campaign_run, get_runner

    t0 = time.perf_counter()
    rng, seed = run_seeds(root_seed, index)
    record: dict[str, Any] = {"run": int(index), "seed": seed, "status": "ok", "error": "",
                              "dispersions": {}, "figures": {}, "timing": {}, "envelope_t_s": [], "envelope": []}
    try:
        mc = MonteCarlo.model_validate(nominal.get("montecarlo") or {})
        data, record["dispersions"] = apply_values(nominal, draw(mc, rng, nominal))
        model = validate_scenario(data)
        runner = get_runner(model.kind)
        with tempfile.TemporaryDirectory(prefix=scratch_prefix(index), dir=_scratch_dir()) as tmp:
            # Runs are the parallel unit: BLAS/LAPACK inside a run stays on one thread (its
            # worker threads would otherwise spin on the cores the other runs need).
            from threadpoolctl import threadpool_limits

            with campaign_run(), threadpool_limits(limits=1):
                summary = runner.fn(model, Path(tmp), seed)
            record["envelope_t_s"], record["envelope"] = _envelope(runner, model, Path(tmp), envelope_points)
        flat = flatten(summary)
        for k, v in flat.items():
            if k.endswith(TIMING_SUFFIXES):
                record["timing"][k] = v
            elif k != "seed":
                record["figures"][k] = v
        bad = [k for k, v in record["figures"].items() if not math.isfinite(v)]
        if bad:
            raise FloatingPointError(f"summary figures not finite: {', '.join(bad[:5])}")
    except Exception as exc:  # noqa: BLE001 - a failed run is data, not a crash
        record["status"] = "failed"
        last = traceback.extract_tb(exc.__traceback__)[-1] if exc.__traceback__ else None
        where = f" (at {Path(last.filename).name}:{last.lineno})" if last else ""
        record["error"] = one_line(f"{type(exc).__name__}: {exc}{where}")
    record["wall_time_s"] = time.perf_counter() - t0
    record["worker"] = _worker_name()
    return record


def _worker_name() -> str:
    """Who computed the run (a Dask worker's name, else the thread): provenance only."""
    import sys
    import threading

    if "distributed" in sys.modules:
        try:
            from distributed import get_worker

            return f"dask:{get_worker().name}"
        except ValueError:
            pass
    return f"thread:{threading.current_thread().name}"


def write_run(out_dir: Path, record: dict) -> Path:
    """Write a run's record as a one-row Parquet file, atomically.

    Columns run, seed, status, error, wall_time_s, disp.*, fig.*, timing.*, and the
    envelope as two list columns.

    Parameters
    ----------
    out_dir : pathlib.Path
        The campaign directory.
    record : dict
        The run record (`execute_run`).

    Returns
    -------
    pathlib.Path
        The file written.
    """
    import pyarrow as pa
    import pyarrow.parquet as pq

    cols: dict[str, Any] = {"run": pa.array([record["run"]], pa.int64()),
                            "seed": pa.array([record["seed"]], pa.uint64()),
                            "status": pa.array([record["status"]]), "error": pa.array([record["error"]]),
                            "wall_time_s": pa.array([record["wall_time_s"]], pa.float64()),
                            "worker": pa.array([record.get("worker", "")])}
    for group, pre in (("dispersions", "disp."), ("figures", "fig."), ("timing", "timing.")):
        for k, v in record[group].items():
            cols[pre + k] = pa.array([v], pa.float64())
    cols["envelope_t_s"] = pa.array([record["envelope_t_s"]], pa.list_(pa.float64()))
    cols["envelope"] = pa.array([record["envelope"]], pa.list_(pa.float64()))
    path = run_file(out_dir, record["run"])
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    pq.write_table(pa.table(cols), tmp)
    durable_replace(tmp, path)
    return path


def read_runs(out_dir: Path) -> list[dict]:
    """Every run record written so far, ordered by run index.

    Parameters
    ----------
    out_dir : pathlib.Path
        The campaign directory.

    Returns
    -------
    list of dict
        The records.
    """
    import pyarrow.parquet as pq

    out = []
    for p in sorted((Path(out_dir) / RUNS_DIR).glob("run_*.parquet")):
        row = pq.read_table(p).to_pylist()[0]
        rec: dict[str, Any] = {"run": row["run"], "seed": row["seed"], "status": row["status"], "error": row["error"],
                               "wall_time_s": row["wall_time_s"], "worker": row.get("worker", ""), "dispersions": {}, "figures": {}, "timing": {},
                               "envelope_t_s": row["envelope_t_s"], "envelope": row["envelope"]}
        for k, v in row.items():
            for group, pre in (("dispersions", "disp."), ("figures", "fig."), ("timing", "timing.")):
                if k.startswith(pre):
                    rec[group][k[len(pre):]] = v
        out.append(rec)
    return sorted(out, key=lambda r: r["run"])


@dataclass
class CampaignResult:
    out_dir: Path
    runs: int
    completed: int
    failed: int
    executed: int
    wall_time_s: float
    statistics: dict = field(default_factory=dict)


def _manifest(out_dir: Path, nominal: dict, root_seed: int, runs: int, executor: str, status: str,
              wall_time_s: float, completed: int, failed: int) -> None:
    from formflight import __version__
    from formflight.runners import get_runner

    model = validate_scenario(nominal)
    runner = get_runner(model.kind)
    write_json(out_dir / "manifest.json", {
        "formflight_version": __version__, "kind": nominal["kind"], "scenario": nominal,
        "root_seed": int(root_seed), "runs": int(runs), "executor": executor, "status": status,
        "completed": int(completed), "failed": int(failed), "not_run": int(runs) - int(completed),
        "wall_time_s": float(wall_time_s),
        "envelope_column": runner.envelope_column_for(model),
        "seeding": "numpy SeedSequence(root_seed, spawn_key=(run,)): child 0 draws the dispersions, child 1 seeds the run",
    })


def _check_resume(out_dir: Path, nominal: dict, root_seed: int) -> None:
    path = out_dir / "manifest.json"
    if not path.exists():
        return
    old = read_json(path)
    if old.get("scenario") != json.loads(json.dumps(nominal)) or int(old.get("root_seed", -1)) != int(root_seed):
        raise CampaignMismatch(
            f"--out = {str(out_dir)!r}: holds a campaign of a different scenario or root seed; "
            "allowed: the same scenario and seed (to resume) or an empty directory")


def run_campaign(scenario: Any, out_dir: str | Path, *, runs: int | None = None, threads: int = 1,
                 scheduler: str | None = None, local_cluster: int | None = None, retry_failed: bool = False,
                 progress: bool = False, on_record: Callable[[dict], None] | None = None,
                 finalize: bool = True, scheduler_timeout_s: float = 30.0,
                 worker_timeout_s: float = 60.0) -> CampaignResult:
    """Run (or resume) the Monte Carlo campaign of a scenario.

    Runs already in ``out_dir/runs`` are kept (failed ones too, unless `retry_failed`); only
    the missing ones are computed.

    Parameters
    ----------
    scenario : ScenarioBase or dict
        The scenario; its ``[montecarlo]`` table sets the dispersions.
    out_dir : str or pathlib.Path
        The campaign directory.
    runs : int, optional
        Number of runs (default: ``montecarlo.runs``).
    threads : int
        Local worker threads (1: serially in this thread).
    scheduler : str, optional
        Address of a running Dask scheduler, ``tcp://host:port``.
    local_cluster : int, optional
        Start a Dask LocalCluster with this many worker processes.
    retry_failed : bool
        Rerun the runs that failed.
    progress : bool
        Show a progress bar.
    on_record : callable, optional
        Called with each run record as it arrives.
    finalize : bool
        Write campaign.parquet, statistics.json and plots/ at the end.
    scheduler_timeout_s : float
        How long to wait for the scheduler to answer [s].
    worker_timeout_s : float
        How long the Dask cluster may have no worker, at the start (then NoDaskWorkers) or
        mid-campaign (then CampaignIncomplete), before the campaign stops [s].

    Returns
    -------
    CampaignResult
        out_dir, runs asked, completed, failed and executed counts, wall_time_s [s], statistics.

    Raises
    ------
    ValueError
        Bad arguments, naming them.
    CampaignMismatch
        A directory holding another campaign (CampaignLocked: one running now).
    NoDaskWorkers
        No Dask worker joined within `worker_timeout_s`.
    """
    model = validate_scenario(scenario) if isinstance(scenario, dict) else scenario
    mc = model.montecarlo or MonteCarlo()
    nominal = nominal_dict(model.model_copy(update={"montecarlo": mc}))
    nominal = validate_scenario(nominal).model_dump(mode="json")
    runs = mc.runs if runs is None else runs
    if not isinstance(runs, int) or runs < 1:
        raise ValueError(f"runs = {runs!r}: must be a whole number >= 1")
    if not isinstance(threads, int) or threads < 1:
        raise ValueError(f"threads = {threads!r}: must be a whole number >= 1")
    if scheduler is not None and local_cluster is not None:
        raise ValueError("scheduler and local_cluster: give at most one")
    for name, value in (("scheduler_timeout_s", scheduler_timeout_s), ("worker_timeout_s", worker_timeout_s)):
        if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
            raise ValueError(f"{name} = {value!r}: must be a finite number of seconds > 0")
    if local_cluster is not None and (not isinstance(local_cluster, int) or local_cluster < 1):
        raise ValueError(f"local_cluster = {local_cluster!r}: must be a whole number >= 1")
    from formflight.runners import get_runner

    get_runner(model.kind)  # fail before any work if the kind cannot run
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    with campaign_lock(out):
        # Under the lock: no other campaign writes here, so what a killed one left is stale.
        remove_temporaries(out)
        remove_dead_scratch(_scratch_dir())
        return _run_locked(out, nominal, mc, runs, threads, scheduler, local_cluster, retry_failed, progress,
                           on_record, finalize, (scheduler_timeout_s, worker_timeout_s))


def _run_locked(out: Path, nominal: dict, mc: MonteCarlo, runs: int, threads: int, scheduler: str | None,
                local_cluster: int | None, retry_failed: bool, progress: bool,
                on_record: Callable[[dict], None] | None, finalize: bool,
                timeouts_s: tuple[float, float] = (30.0, 60.0)) -> CampaignResult:
    _check_resume(out, nominal, mc.root_seed)
    done = {r["run"]: r["status"] for r in read_runs(out)}
    todo = [i for i in range(runs) if i not in done or (retry_failed and done[i] != "ok")]
    executor = ("dask " + scheduler if scheduler else f"dask LocalCluster({local_cluster})" if local_cluster
                else f"threads({threads})" if threads > 1 else "serial")
    t0 = time.perf_counter()
    status = {i: s for i, s in done.items() if i < runs}
    bar = _Progress(progress, runs, runs - len(todo))
    executed = 0

    def manifest(state: str) -> None:
        failed = sum(1 for s in status.values() if s != "ok")
        _manifest(out, nominal, mc.root_seed, runs, executor, state, time.perf_counter() - t0, len(status), failed)

    def accept(record: dict) -> None:
        nonlocal executed
        write_run(out, record)
        status[record["run"]] = record["status"]
        executed += 1
        bar.advance(record["status"] != "ok")
        if on_record is not None:
            on_record(record)
        # A stop signal whose exception a finalizer dropped stops the campaign here, the
        # run just finished kept.
        stop_signal.raise_if_pending()

    manifest("running")
    args = (nominal, mc.root_seed, mc.envelope_points)
    stats: dict = {}
    try:
        with bar:
            if scheduler is not None or local_cluster is not None:
                run_dask(execute_run, todo, args, accept, scheduler, local_cluster, timeouts_s)
            elif threads == 1:
                for i in todo:
                    accept(execute_run(nominal, i, mc.root_seed, mc.envelope_points))
            else:
                _run_threads(todo, args, accept, threads)
        stop_signal.raise_if_pending()
        if len(status) == runs and finalize:
            from formflight.montecarlo.statistics import finalize_campaign

            records = [r for r in read_runs(out) if r["run"] < runs]
            stats = finalize_campaign(out, records, nominal)
    except BaseException:
        # Stopped (signal, lost scheduler, a failing finalization): what is on disk resumes.
        manifest("interrupted")
        raise
    # "complete" only once campaign.parquet and statistics.json exist; every run recorded
    # but no statistics asked for is "runs_done"; runs missing (none lost here) "interrupted".
    manifest("complete" if len(status) == runs and finalize else "runs_done" if len(status) == runs
             else "interrupted")
    failed = sum(1 for s in status.values() if s != "ok")
    return CampaignResult(out, runs, len(status), failed, executed, time.perf_counter() - t0, stats)


def _run_threads(todo: list[int], args: tuple, accept: Callable[[dict], None], threads: int) -> None:
    nominal, root_seed, points = args
    pool = cf.ThreadPoolExecutor(max_workers=threads, thread_name_prefix="formflight-mc")
    futures = [pool.submit(execute_run, nominal, i, root_seed, points) for i in todo]
    accepted: set[int] = set()
    try:
        for fut in cf.as_completed(futures):
            accept(fut.result())
            accepted.add(id(fut))
    except BaseException:
        # Interrupted: drop the runs not started, keep those that finish meanwhile.
        for f in futures:
            f.cancel()
        pool.shutdown(wait=True)
        for f in futures:
            if id(f) not in accepted and f.done() and not f.cancelled() and f.exception() is None:
                accept(f.result())
        raise
    pool.shutdown(wait=True)


class _Progress:
    """rich progress bar (on stderr) when asked for, else nothing."""

    def __init__(self, enabled: bool, total: int, completed: int) -> None:
        self.enabled = enabled
        self.total, self.completed, self.failed = total, completed, 0
        self._prog = None

    def __enter__(self):
        if self.enabled:
            from rich.console import Console
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                Progress,
                TextColumn,
                TimeRemainingColumn,
            )

            self._prog = Progress(TextColumn("[bold]runs"), BarColumn(), MofNCompleteColumn(),
                                  TextColumn("{task.fields[failed]} failed"), TimeRemainingColumn(),
                                  console=Console(stderr=True))
            self._prog.__enter__()
            self._task = self._prog.add_task("runs", total=self.total, completed=self.completed, failed=0)
        return self

    def advance(self, failed: bool) -> None:
        self.completed += 1
        self.failed += int(failed)
        if self._prog is not None:
            self._prog.update(self._task, advance=1, failed=self.failed)

    def __exit__(self, *exc):
        if self._prog is not None:
            self._prog.__exit__(*exc)
        return False
