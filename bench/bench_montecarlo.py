"""Monte Carlo throughput: the same campaign on 1 and on 2 local threads (the runners
release the GIL in the Rust core), and the per-run cost that plans a 1,000-run mission
campaign on a cluster.

    python bench/bench_montecarlo.py [--runs 24] [--orbits 40] [--repeat 3]

Prints runs per second for each thread count, the speed-up, and the measured per-run
costs; figures go in docs/performance.md, section "Monte Carlo"."""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from _machine import machine_busy_s  # noqa: E402
from formflight.montecarlo import execute_run, run_campaign  # noqa: E402
from formflight.runners import get_runner  # noqa: E402
from formflight.scenario import load_scenario, validate_scenario  # noqa: E402
from montecarlo_cases import CASES, propagation_case  # noqa: E402

OTHERS: dict[int, list[float]] = {1: [], 2: []}


def campaign_time(model, runs: int, threads: int) -> tuple[float, float]:
    """(wall time, CPU time of this process) of a campaign [s]; records in OTHERS the cores
    that other processes kept busy meanwhile."""
    out = Path(tempfile.mkdtemp(prefix="ff-bench-mc-"))
    try:
        t0, c0, b0 = time.perf_counter(), time.process_time(), machine_busy_s()
        res = run_campaign(model, out, runs=runs, threads=threads, finalize=False)
        dt, dc, db = time.perf_counter() - t0, time.process_time() - c0, machine_busy_s() - b0
        assert res.completed == runs and res.failed == 0
        OTHERS.setdefault(threads, []).append(max(0.0, (db - dc) / dt))
        return dt, dc
    finally:
        shutil.rmtree(out, ignore_errors=True)


def per_run_cost(data: dict, repeat: int) -> float:
    model = validate_scenario(data)
    nominal = model.model_dump(mode="json")
    mc = model.montecarlo
    times = []
    for i in range(repeat):
        t0 = time.perf_counter()
        rec = execute_run(nominal, i, mc.root_seed, mc.envelope_points)
        times.append(time.perf_counter() - t0)
        assert rec["status"] == "ok", rec["error"]
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=24)
    ap.add_argument("--orbits", type=int, default=None,
                    help="orbits per run; 40 makes a run cost about 0.1-0.2 s, like a 10-orbit station keeping with navigation")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--kind", default=None,
                    help="campaign case from tests/montecarlo_cases.py (default: station_keeping when it has "
                         "a runner, else the propagation case sized by --orbits)")
    ap.add_argument("--integrator", choices=("rk4", "dop853"), default="rk4",
                    help="rk4 at 1 s returns every step to Python; dop853 returns only the output samples")
    args = ap.parse_args()
    kind = args.kind
    if kind is None:
        kind = "propagation"
        if "station_keeping" in CASES:
            try:
                get_runner("station_keeping")
                kind = "station_keeping"
            except ValueError:
                pass
    if kind == "propagation":
        data = propagation_case()
        data["orbits"] = args.orbits or 40
        data["output_step_s"] = 60.0
        data["integrator"] = args.integrator
        how = "RK4 1 s" if args.integrator == "rk4" else "DOP853 rtol 1e-12, output 60 s"
        what = f"a {data['orbits']}-orbit chief+deputy propagation (J2..J6, {how}) with 7 dispersions"
    else:
        data = CASES[kind]()
        if kind == "station_keeping":
            # The example: a 10-orbit 1000 m ATO with navigation.
            data["orbits"] = args.orbits or 10
        what = f"the {kind} case of tests/montecarlo_cases.py ({data.get('orbits', '-')} orbits)"
    model = validate_scenario(data)
    print(f"machine: {os.cpu_count()} logical cores; campaign: {args.runs} runs of {what}")
    campaign_time(model, 2, 2)  # warm-up: imports, first allocation
    print(f"load average before: {', '.join(f'{x:.2f}' for x in os.getloadavg())}")
    # Alternate 1 and 2 threads so that both see the same background load on a shared machine.
    ms: dict[int, list[tuple[float, float]]] = {1: [], 2: []}
    for _ in range(args.repeat):
        for threads in (1, 2):
            ms[threads].append(campaign_time(model, args.runs, threads))
    OTHERS[1], OTHERS[2] = OTHERS[1][-args.repeat:], OTHERS[2][-args.repeat:]
    for threads in (1, 2):
        wall, cpu = min(ms[threads])
        k = ms[threads].index(min(ms[threads]))
        print(f"threads={threads}: best {wall:.3f} s of {args.repeat} ({args.runs / wall:.2f} runs/s; "
              f"CPU/wall {cpu / wall:.2f}; other processes busy {OTHERS[threads][k]:.2f} cores; "
              f"all: {', '.join(f'{t:.3f}' for t, _ in ms[threads])})")
    best = min(t for t, _ in ms[1]) / min(t for t, _ in ms[2])
    pairs = sorted(a[0] / b[0] for a, b in zip(ms[1], ms[2]))
    print(f"speed-up 2 threads vs 1: best-of {best:.2f}x, median of adjacent pairs {pairs[len(pairs) // 2]:.2f}x "
          "(issue 9 asks >= 1.8x)")
    # Share of a serial campaign spent in the Rust propagation (GIL released): on two free
    # cores Amdahl's law bounds the speed-up by 1 / ((1 - p) + p / 2). Both parts stretch
    # alike under background load, so p is a steadier figure than the speed-up itself.
    import formflight.propagation as fprop

    # The Rust entry points a campaign run spends its simulation in (GIL released inside).
    core = fprop._core
    names = ("propagate", "run_formation")
    inner = {n: getattr(core, n) for n in names}
    spent = [0.0]

    def timer(fn):
        def timed(*a, **k):
            t0 = time.perf_counter()
            try:
                return fn(*a, **k)
            finally:
                spent[0] += time.perf_counter() - t0
        return timed

    for n in names:
        setattr(core, n, timer(inner[n]))
    try:
        shares = []
        for _ in range(3):
            spent[0] = 0.0
            wall, _ = campaign_time(model, args.runs, 1)
            shares.append(spent[0] / wall)
    finally:
        for n in names:
            setattr(core, n, inner[n])
    p = max(shares)
    print(f"share of the serial campaign inside the Rust simulation (GIL released): {p:.3f} "
          f"(all: {', '.join(f'{x:.3f}' for x in shares)}); Amdahl bound on two free cores "
          f"counting only that part as parallel: {1 / ((1 - p) + p / 2):.2f}x")
    print(f"load average after: {', '.join(f'{x:.2f}' for x in os.getloadavg())} "
          "(other processes on the same cores lower the 2-thread figure)")

    # Per-run costs for the cluster plan.
    mission_prop = propagation_case()
    mission_prop.update(orbits=204, output_step_s=60.0)  # the mission's ~204 orbits of truth propagation
    cost_prop = per_run_cost(mission_prop, args.repeat)
    print(f"per run, truth propagation of chief + deputy over 204 orbits (J2..J6, RK4 1 s): {cost_prop:.3f} s")
    try:
        get_runner("mission")
        mission = load_scenario("canx45").model_dump(mode="json")
        mission["montecarlo"] = {"root_seed": 1, "runs": 1, "dispersions": []}
        cost_mission = per_run_cost(mission, 1)
        print(f"per run, full canx45 mission: {cost_mission:.3f} s")
    except ValueError as exc:
        print(f"full mission per-run cost: not measured here ({exc})")


if __name__ == "__main__":
    main()
