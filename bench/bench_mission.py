"""Benchmark: the built-in CanX-4&5 mission against its truth floor, in the same run.

The floor is the yardstick loop of bench/rust (hand-written RK4 at 1 s, J2..J6) flying
the two spacecraft for 200 orbits. The mission is `formflight run canx45` as a campaign
run (no figures): its simulation time (`wall_time_s`: truth, GPS, EKF, LQR, PWM, attitude
prediction, recording) and its maneuver planning (`optimization_time_s`). The two are
timed alternately, `--repeat` times; the ratios are taken from the best of each, and
the load average is printed beside each pair.

    python bench/bench_mission.py [--repeat 3] [--outputs]
"""

from __future__ import annotations

import argparse
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import formflight as ff  # noqa: E402
from _machine import cargo_bin, load_average  # noqa: E402
from formflight.elements import elements_to_state  # noqa: E402
from formflight.mission.table import print_table  # noqa: E402
from formflight.runners import campaign_run, run_scenario  # noqa: E402
from formflight.scenario.loader import load_scenario  # noqa: E402

SIM_TARGET = 2.5
PLAN_TARGET = 1.5


def floor_states() -> tuple[int, list[np.ndarray]]:
    """Steps of 200 orbits and the two start states (canx45's chief, deputy 1 km ahead)."""
    g = ff.Gravity.egm2008(6)
    a = g.radius + 650e3
    chief = elements_to_state(a, 0.001, math.radians(98.0), 0.0, 0.0, 0.0)
    deputy = chief + np.array([0.0, 1000.0, 0.0, 0.0, 0.0, 0.0])
    return round(200 * 2 * math.pi * math.sqrt(a**3 / g.mu)), [chief, deputy]


def time_floor(binary: Path) -> float:
    steps, states = floor_states()
    args = [str(binary), str(steps), "3"] + [",".join(repr(float(v)) for v in x) for x in states]
    out = subprocess.run(args, capture_output=True, text=True, check=True, timeout=600).stdout
    return float(out.split()[1])


def time_mission(with_outputs: bool) -> dict:
    sc = load_scenario("canx45")
    with tempfile.TemporaryDirectory() as d:
        t0, c0 = time.perf_counter(), time.process_time()
        if with_outputs:
            summary = run_scenario(sc, d)
        else:
            with campaign_run():
                summary = run_scenario(sc, d)
        size = sum(f.stat().st_size for f in Path(d).rglob("*") if f.is_file())
        summary = dict(summary, job_s=time.perf_counter() - t0, cpu_s=time.process_time() - c0, bytes=size)
    return summary


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--outputs", action="store_true", help="also time one run with figures, Parquet and report")
    args = ap.parse_args()
    binary = cargo_bin("bench_truth_floor")
    floors, sims, plans, last = [], [], [], None
    print(f"{'pair':<6}{'floor s':>9}{'sim s':>8}{'plan s':>8}{'sim/floor':>11}{'plan/floor':>12}  load")
    for k in range(args.repeat):
        f = time_floor(binary)
        s = last = time_mission(False)
        floors.append(f)
        sims.append(s["wall_time_s"])
        plans.append(s["optimization_time_s"])
        print(f"{k:<6}{f:>9.3f}{sims[-1]:>8.3f}{plans[-1]:>8.3f}{sims[-1] / f:>11.2f}{plans[-1] / f:>12.2f}  "
              f"{load_average()}")
    print_table(last)
    f, s, p = min(floors), min(sims), min(plans)
    print()
    print(f"{'quantity':<58}{'s':>8}{'x floor':>9}{'target':>8}")
    print(f"{'truth floor: yardstick loop, 2 spacecraft x 200 orbits':<58}{f:>8.3f}{1.0:>9.2f}{'':>8}")
    print(f"{'canx45 simulation (wall_time_s)':<58}{s:>8.3f}{s / f:>9.2f}{SIM_TARGET:>8.1f}")
    print(f"{'canx45 maneuver planning (optimization_time_s)':<58}{p:>8.3f}{p / f:>9.2f}{PLAN_TARGET:>8.1f}")
    if args.outputs:
        o = time_mission(True)
        print(f"{'whole job with figures, Parquet and report':<58}{o['job_s']:>8.3f}{o['job_s'] / f:>9.2f}"
              f"  ({o['bytes'] / 1e6:.1f} MB written)")


if __name__ == "__main__":
    main()
