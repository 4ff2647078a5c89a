"""Benchmark: a canx45 Monte Carlo campaign with dispersions on a local Dask cluster.

Each run flies the whole CanX-4&5 mission (separation, four formations, three
reconfigurations planned from the run's own states, GPS/EKF navigation) with dispersed
thrust errors, deputy mass and chief altitude, as a campaign run (no figures). The
campaign goes to a LocalCluster of `--workers` single-thread processes; the script prints
the wall time, runs per second, the mean cost of a run, and the load the machine carried
(the 1-minute load average before and after, and the cores other processes used).

    python bench/bench_mission_campaign.py [--runs 1000] [--workers 2]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _machine import load_average, machine_busy_s  # noqa: E402
from formflight.montecarlo.campaign import run_campaign  # noqa: E402
from formflight.scenario.loader import load_scenario  # noqa: E402
from formflight.scenario.montecarlo_table import Dispersion, MonteCarlo  # noqa: E402

DISPERSIONS = [
    Dispersion(parameter="thruster.magnitude_error_sigma_frac", distribution="uniform", low=0.005, high=0.02,
               apply="set"),
    Dispersion(parameter="deputy.wet_mass_kg", sigma=0.05),
    Dispersion(parameter="chief.altitude_m", sigma=2000.0),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=1000)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    sc = load_scenario("canx45")
    sc = sc.model_copy(update={"montecarlo": MonteCarlo(root_seed=45, runs=args.runs, dispersions=DISPERSIONS)})
    print(f"canx45 campaign: {args.runs} runs on a Dask LocalCluster of {args.workers} single-thread workers; "
          f"load before {load_average()}")
    with tempfile.TemporaryDirectory() as d:
        t0, b0 = time.perf_counter(), machine_busy_s()
        res = run_campaign(sc, Path(d) / "camp", local_cluster=args.workers, finalize=False)
        wall, busy = time.perf_counter() - t0, machine_busy_s() - b0
    print(f"wall time {wall:.1f} s = {wall / 60:.2f} min ({args.runs / wall:.2f} runs/s; "
          f"{args.workers * wall / args.runs:.2f} s of a worker per run); completed {res.completed}, "
          f"failed {res.failed}")
    print(f"all processes together kept {busy / wall:.2f} cores busy (the {args.workers} workers included); "
          f"load after {load_average()}")


if __name__ == "__main__":
    main()
