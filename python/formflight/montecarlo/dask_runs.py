"""Monte Carlo runs on a Dask cluster: connect (bounded), wait for a worker (bounded), submit,
and collect the records while telling a lost run from a lost cluster."""

from __future__ import annotations

import concurrent.futures as cf
import time
from collections.abc import Callable

from formflight.montecarlo.campaign_dir import CampaignIncomplete, one_line, one_line_dask_logs
from formflight.montecarlo.dispersions import run_seeds


class SchedulerUnreachable(RuntimeError):
    """No Dask scheduler answered at the address given."""


class NoDaskWorkers(SchedulerUnreachable):
    """The scheduler answered but no worker joined it within the timeout: nothing was run
    (the runs stay missing on disk, so the same command computes them once workers exist)."""


# While results are awaited and none is ready, the scheduler is asked this often how many
# workers it has [s], so that a cluster left without workers stops the campaign.
WORKER_POLL_S = 1.0
# Longest wait for the result of a finished run [s]; past it, the run is watched again.
RESULT_FETCH_S = 2.0


def run_dask(execute: Callable[..., dict], todo: list[int], args: tuple, accept: Callable[[dict], None],
             scheduler: str | None, local_cluster: int | None, timeouts_s: tuple[float, float] = (30.0, 60.0)) -> None:
    """Run `execute(*args[:1], index, *args[1:])` for every index of `todo` on a Dask cluster
    and hand each record to `accept` as it finishes.

    Parameters
    ----------
    execute : callable
        The run function (`execute_run(nominal, index, root_seed, envelope_points)`).
    todo : list of int
        Run indices to compute.
    args : tuple
        (nominal, root_seed, envelope_points).
    accept : callable
        Called with each finished run's record.
    scheduler : str, optional
        Address of a running scheduler, ``tcp://host:port``.
    local_cluster : int, optional
        Start a LocalCluster with this many worker processes instead.
    timeouts_s : tuple of float
        How long to wait for the scheduler, and how long the cluster may have no worker [s].

    Raises
    ------
    SchedulerUnreachable
        No scheduler answered at `scheduler`.
    NoDaskWorkers
        No worker joined within the worker timeout.
    CampaignIncomplete
        The cluster lost every worker or failed mid-campaign; the finished runs are kept.
    """
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise RuntimeError("--scheduler / --local-cluster: Dask is not installed; allowed: "
                           "pip install 'formflight[dask]', or --threads") from None

    one_line_dask_logs()
    timeout_s, worker_timeout_s = timeouts_s
    cluster = None
    if local_cluster is not None:
        cluster = LocalCluster(n_workers=local_cluster, threads_per_worker=1, processes=True,
                               dashboard_address=":0", host="127.0.0.1")
        client = Client(cluster)
    else:
        try:
            client = Client(scheduler, timeout=timeout_s)
        except (OSError, TimeoutError) as exc:
            raise SchedulerUnreachable(
                f"--scheduler = {scheduler!r}: no Dask scheduler answered within {timeout_s:g} s "
                f"({type(exc).__name__}); allowed: the address of a running scheduler "
                "(`dask scheduler` prints it), or --threads / --local-cluster") from None
    try:
        try:
            # Tasks given to a scheduler without workers wait for ever: wait for one, bounded.
            client.wait_for_workers(1, timeout=worker_timeout_s)
        except TimeoutError:
            where = f"--scheduler = {scheduler!r}" if scheduler else f"--local-cluster = {local_cluster}"
            raise NoDaskWorkers(
                f"{where}: no Dask worker joined within {worker_timeout_s:g} s (--worker-timeout-s), "
                f"{len(todo)} runs not run; allowed: a scheduler with workers (`dask worker ADDRESS`), "
                "a longer --worker-timeout-s, or --threads") from None
        _collect(client, execute, todo, args, accept, worker_timeout_s)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def _worker_count(client) -> int | None:
    """How many workers the scheduler has, or None if it did not say within 5 s."""
    try:
        return len(client.nthreads(callback_timeout=5))
    except Exception:  # noqa: BLE001 - a lost scheduler shows in the futures themselves
        return None


def _collect(client, execute: Callable[..., dict], todo: list[int], args: tuple, accept: Callable[[dict], None],
             worker_timeout_s: float) -> None:
    """Submit the runs and accept their records as they finish; stop (CampaignIncomplete)
    when the cluster has had no worker for `worker_timeout_s`."""
    import asyncio
    import uuid

    from distributed import as_completed
    from distributed.scheduler import KilledWorker

    nominal, root_seed, points = args
    token = uuid.uuid4().hex[:8]
    futures = [client.submit(execute, nominal, i, root_seed, points, key=f"formflight-run-{i}-{token}",
                             pure=False, retries=2) for i in todo]
    lost: list[str] = []
    pending = as_completed(futures)
    polled = without_workers = time.monotonic()
    while not pending.is_empty():
        now = time.monotonic()
        if now - polled >= WORKER_POLL_S:
            polled = now
            if _worker_count(client) != 0:
                without_workers = now
            elif now - without_workers > worker_timeout_s:
                raise CampaignIncomplete(
                    f"{pending.count()} runs not run: every Dask worker left and none joined within "
                    f"{worker_timeout_s:g} s (--worker-timeout-s); the finished runs are kept, run the same "
                    "command again to resume")
        if not pending.has_ready():
            time.sleep(0.05)
            continue
        for fut in pending.next_batch(block=False):
            i = int(fut.key.split("-")[2])
            try:
                rec = fut.result(timeout=RESULT_FETCH_S)
            except TimeoutError:
                # Its result was on a worker that left: the scheduler recomputes it once a
                # worker is there, so watch it again (the loop stops if none comes).
                pending.add(fut)
                continue
            except KilledWorker as exc:
                # The run took down every worker it was given (retries spent): that is the
                # run's outcome, kept as failed (`--retry-failed` tries it again).
                rec = {"run": i, "seed": run_seeds(root_seed, i)[1], "status": "failed",
                       "error": one_line(f"{type(exc).__name__}: {exc}"), "dispersions": {}, "figures": {},
                       "timing": {}, "envelope_t_s": [], "envelope": [], "wall_time_s": 0.0}
            except (Exception, asyncio.CancelledError, cf.CancelledError) as exc:  # noqa: BLE001
                # The cluster failed, not the run (scheduler lost, connection closed): not run,
                # so the next start computes it.
                lost.append(one_line(f"{type(exc).__name__}: {exc}", 200))
                continue
            accept(rec)
    if lost:
        raise CampaignIncomplete(f"{len(lost)} runs not run: the Dask cluster failed ({lost[0]}); "
                                 "the finished runs are kept, run the same command again to resume")
