"""`formflight mc`: a Monte Carlo campaign on local threads or a Dask cluster."""

from __future__ import annotations

import contextlib
from pathlib import Path

import typer

from formflight.montecarlo import stop_signal
from formflight.montecarlo.stop_signal import Terminated


def mc_cmd(
    scenario: str = typer.Argument(..., help="Scenario file (.toml) or built-in name (see `formflight list`); its [montecarlo] table sets the dispersions."),
    runs: int = typer.Option(None, "--runs", min=1, help="Number of runs (default: montecarlo.runs)."),
    out: Path = typer.Option(..., "--out", help="Campaign directory; rerunning into it resumes the campaign."),
    threads: int = typer.Option(None, "--threads", min=1, help="Local worker threads (default: all cores)."),
    scheduler: str = typer.Option(None, "--scheduler", help="Address of a running Dask scheduler, tcp://HOST:PORT."),
    local_cluster: int = typer.Option(None, "--local-cluster", min=1, help="Start a Dask cluster of K worker processes here."),
    seed: int = typer.Option(None, "--seed", min=0, help="Root seed (default: montecarlo.root_seed)."),
    retry_failed: bool = typer.Option(False, "--retry-failed", help="On resume, rerun the runs that failed too."),
    scheduler_timeout_s: float = typer.Option(30.0, "--scheduler-timeout-s", min=0.1,
                                              help="How long to wait for the --scheduler to answer [s]."),
    worker_timeout_s: float = typer.Option(60.0, "--worker-timeout-s", min=0.1,
                                           help="How long the Dask cluster may have no worker before the campaign stops [s]."),
    allow_failed: bool = typer.Option(False, "--allow-failed", help="Exit 0 even when some runs failed (default: exit 1)."),
) -> None:
    """Run (or resume) a campaign; writes runs/, campaign.parquet, statistics.json, plots/ and manifest.json.

    Exit 0: every run ok; 1: some runs failed, or the Dask cluster failed (the runs not run are
    computed on the next start); 2: bad input, a directory in use, or a Dask scheduler that
    is unreachable or has no worker within --worker-timeout-s; 130/143: SIGINT/SIGTERM
    (a clean stop; run the same command again to resume)."""
    import os

    from formflight.cli.scenario_cmds import _fail, _load
    from formflight.montecarlo import CampaignIncomplete, CampaignMismatch, run_campaign
    from formflight.montecarlo.dask_runs import SchedulerUnreachable
    from formflight.scenario import MonteCarlo

    chosen = [o for o, v in (("--threads", threads), ("--scheduler", scheduler), ("--local-cluster", local_cluster))
              if v is not None]
    if len(chosen) > 1:
        _fail(f"error: {' and '.join(chosen)}: give only one of --threads, --scheduler, --local-cluster", 2)
    if scheduler is not None and not scheduler.startswith(("tcp://", "tls://", "inproc://", "ucx://")):
        _fail(f"error: --scheduler = {scheduler!r}: allowed: an address like tcp://HOST:PORT", 2)
    model = _load(scenario)
    mc = model.montecarlo or MonteCarlo()
    if seed is not None:
        mc = mc.model_copy(update={"root_seed": seed})
    model = model.model_copy(update={"montecarlo": mc})
    n_threads = threads if threads is not None else (os.cpu_count() or 1)
    if scheduler is not None:
        typer.echo(f"connecting to the Dask scheduler at {scheduler} (timeout {scheduler_timeout_s:g} s)", err=True)
    try:
        with _terminate_as_interrupt():
            res = run_campaign(model, out, runs=runs, threads=n_threads, scheduler=scheduler,
                               local_cluster=local_cluster, retry_failed=retry_failed, progress=True,
                               scheduler_timeout_s=scheduler_timeout_s, worker_timeout_s=worker_timeout_s)
    except KeyboardInterrupt as exc:
        code = 128 + exc.signum if isinstance(exc, Terminated) else 130
        _fail(f"interrupted: the finished runs are in {out}/runs; run the same command again to resume", code)
        return
    except CampaignIncomplete as exc:
        _fail(f"error: {exc}", 1)
        return
    except (CampaignMismatch, SchedulerUnreachable, ValueError) as exc:
        _fail(f"error: {exc}", 2)
        return
    typer.echo(f"{res.completed} of {res.runs} runs ({res.failed} failed, {res.executed} run now) "
               f"in {res.wall_time_s:.2f} s; wrote {out}/")
    figs = res.statistics.get("figures", {})
    if figs:
        from rich.table import Table

        from formflight.cli.scenario_cmds import _wide_console

        table = Table(title="campaign statistics")
        for c in ("figure", "mean", "p5", "p50", "p95", "max"):
            table.add_column(c, justify="right" if c != "figure" else "left")
        for k, d in list(figs.items())[:30]:
            if d.get("n"):
                table.add_row(k, *(f"{d[c]:.6g}" for c in ("mean", "p5", "p50", "p95", "max")))
        _wide_console().print(table)
    if res.failed and not allow_failed:
        # Pipelines read the exit code: a campaign with failed runs is not a success.
        _fail(f"error: {res.failed} of {res.runs} runs failed (their errors: the error column of {out}/runs/*.parquet); "
              "--allow-failed exits 0 anyway", 1)


@contextlib.contextmanager
def _terminate_as_interrupt():
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handler(signum, frame):
        # Noted too: an exception raised inside a finalizer is dropped (stop_signal.py).
        stop_signal.note(signum)
        raise Terminated(signum)

    old = {s: signal.signal(s, handler) for s in (signal.SIGTERM, signal.SIGINT)}
    try:
        yield
    finally:
        for s, h in old.items():
            signal.signal(s, h)
        stop_signal.clear()
