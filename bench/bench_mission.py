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
import resource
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


def time_floor(binary: Path, repeats: int = 3) -> tuple[float, float]:
    """(best wall time, mean CPU time) [s] of the yardstick flying the two spacecraft."""
    steps, states = floor_states()
    args = [str(binary), str(steps), str(repeats)] + [",".join(repr(float(v)) for v in x) for x in states]
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = subprocess.run(args, capture_output=True, text=True, check=True, timeout=600).stdout
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime) / repeats
    return float(out.split()[1]), cpu


def time_mission(with_outputs: bool, record_period_s: float | None = None) -> dict:
    sc = load_scenario("canx45")
    if record_period_s is not None:
        sc = sc.model_copy(update={"gnc": sc.gnc.model_copy(update={"record_period_s": record_period_s})})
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
    ap.add_argument("--record-period-s", type=float, default=None,
                    help="also time one pair with the history thinned to this record period [s]")
    args = ap.parse_args()
    binary = cargo_bin("bench_truth_floor")
    rows, last = [], None
    print(f"{'pair':<5}{'floor s':>9}{'sim s':>8}{'plan s':>8}{'sim/fl':>8}{'plan/fl':>8}  |"
          f"{'floor cpu':>10}{'sim cpu':>8}{'plan cpu':>9}{'sim/fl':>8}{'plan/fl':>8}  load")
    for k in range(args.repeat):
        f, fc = time_floor(binary)
        s = last = time_mission(False)
        rows.append((f, s["wall_time_s"], s["optimization_time_s"], fc, s["simulation_cpu_s"],
                     s["optimization_cpu_s"]))
        w, sw, pw, c, sc, pc = rows[-1]
        print(f"{k:<5}{w:>9.3f}{sw:>8.3f}{pw:>8.3f}{sw / w:>8.2f}{pw / w:>8.2f}  |"
              f"{c:>10.3f}{sc:>8.3f}{pc:>9.3f}{sc / c:>8.2f}{pc / c:>8.2f}  {load_average()}")
    print_table(last)
    best = [min(col) for col in zip(*rows)]
    f, s, p, fc, sc, pc = best
    print()
    print("best of each column (wall: time that passed; cpu: process CPU time, all threads)")
    print(f"{'quantity':<52}{'wall s':>8}{'x floor':>9}{'cpu s':>8}{'x floor':>9}{'target':>8}")
    print(f"{'truth floor: yardstick loop, 2 spacecraft x 200 orbits':<52}{f:>8.3f}{1.0:>9.2f}{fc:>8.3f}{1.0:>9.2f}")
    print(f"{'canx45 simulation (wall_time_s)':<52}{s:>8.3f}{s / f:>9.2f}{sc:>8.3f}{sc / fc:>9.2f}{SIM_TARGET:>8.1f}")
    print(f"{'canx45 maneuver planning (optimization_time_s)':<52}{p:>8.3f}{p / f:>9.2f}{pc:>8.3f}{pc / fc:>9.2f}"
          f"{PLAN_TARGET:>8.1f}")
    if args.record_period_s:
        f, fc = time_floor(binary)
        t = time_mission(False, args.record_period_s)
        print(f"{f'simulation, history every {args.record_period_s:g} s (own pair)':<52}{t['wall_time_s']:>8.3f}"
              f"{t['wall_time_s'] / f:>9.2f}{t['simulation_cpu_s']:>8.3f}{t['simulation_cpu_s'] / fc:>9.2f}")
    if args.outputs:
        o = time_mission(True)
        print(f"{'whole job with figures, Parquet and report':<52}{o['job_s']:>8.3f}{o['job_s'] / f:>9.2f}"
              f"  ({o['bytes'] / 1e6:.1f} MB written)")


if __name__ == "__main__":
    main()
