"""Benchmark: the CanX-4&5 mission under the full truth beside its J2..J6 truth, same run.

`canx45` as a campaign run (no figures), three ways: the built-in file (J2..J6 truth, the
onboard model), the same with a `[truth]` table at its defaults (EGM2008 20 x 20, Sun,
Moon, Harris-Priester, SRP with shadow, cube facets; multirate, slow forces every 10 s),
and, with `--every-stage`, the same truth with every force at every RK4 stage
(`truth.slow_forces_period_s = 0`). Prints the simulation time (`wall_time_s`) of each
and its ratio to the J2..J6 run (the truth-world issue asks <= 2 for the full truth).

    python bench/bench_truth_mission.py [--every-stage]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import formflight as ff  # noqa: E402
from _machine import load_average  # noqa: E402
from formflight.scenario.truth import Truth  # noqa: E402


def simulate(truth: Truth | None) -> tuple[float, float]:
    """(simulation wall time [s], total dV [m/s]) of canx45 with the given truth."""
    sc = ff.load("canx45").model_copy(update={"truth": truth})
    r = ff.run(sc)
    return r.summary["wall_time_s"], r.summary["total_dv_m_s"]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--every-stage", action="store_true", help="also run the single-rate full truth (slow)")
    args = ap.parse_args()
    runs = [("J2..J6 truth (canx45 as built in)", None), ("full truth, multirate 10 s", Truth())]
    if args.every_stage:
        runs.append(("full truth, every force at every stage", Truth(slow_forces_period_s=0.0)))
    print(f"canx45 simulation time, load average {load_average()} at the start")
    base = None
    for name, truth in runs:
        t, dv = simulate(truth)
        base = base or t
        print(f"  {name:<44}{t:>9.2f} s  {t / base:>6.2f}x   total dV {dv:.4f} m/s")
    print(f"  (asked: full truth <= 2x the J2..J6 time); load average {load_average()} at the end")


if __name__ == "__main__":
    main()
