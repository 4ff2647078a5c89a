"""Benchmark: maneuver planning times (separation stop and the three reconfigurations),
and the throughput of the high-fidelity candidate evaluation the optimizer calls.

Prints, per maneuver and method, the planning time (median of --repeat runs), the
number of high-fidelity evaluations and batches, and SLSQP's iterations; then the
evaluate_maneuver_batch throughput (one-orbit candidates per second) by batch size.

Run:  python bench/bench_maneuvers.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import os
import statistics
import time

from formflight.fiona.settings import FionaConfig
from formflight.maneuvers import (
    MISSION_FORMATIONS,
    MISSION_RECONFIGURATIONS,
    formation_start_states,
    plan_mission_maneuvers,
    plan_reconfiguration,
    separation_plan,
)
from formflight.maneuvers.transfer import evaluate, transfer_problem


def timed(fn, repeat):
    times, out = [], None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times), out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args(argv)
    cfg = FionaConfig()
    c0 = cfg.chief_state0()
    print(f"machine: {os.cpu_count()} logical cores; maneuver duration one orbit ({cfg.period_s:.0f} s), RK4 1 s, J2..J6")
    print(f"{'maneuver':<11} {'method':<9} {'plan_time_s':>11} {'evaluations':>11} {'batches':>7} {'slsqp_iter':>10}")
    total = 0.0
    for method in ("baseline", "optimized"):
        dt, sep = timed(lambda: separation_plan(cfg, c0, method=method), args.repeat)
        i = sep.stop.info
        print(f"{'Separation':<11} {method:<9} {dt:11.3f} {i.get('evaluations', 1):11d} {i.get('batches', 1):7d} "
              f"{i.get('slsqp_iterations', 0):10d}")
    for name, a, b in MISSION_RECONFIGURATIONS:
        c, d = formation_start_states(cfg, MISSION_FORMATIONS[a], c0)
        for method in ("baseline", "optimized"):
            dt, plan = timed(lambda: plan_reconfiguration(cfg, c, d, MISSION_FORMATIONS[b], method), args.repeat)
            if method == "optimized":
                total += dt
            i = plan.info
            print(f"{name:<11} {method:<9} {dt:11.3f} {i.get('evaluations', 1):11d} {i.get('batches', 1):7d} "
                  f"{i.get('slsqp_iterations', 0):10d}")
    print(f"optimized, three reconfigurations together: {total:.3f} s")

    # The mission's own maneuvers (after separation and 50 orbits per formation), where
    # the start times alone do not meet the constraints in the ATO departures.
    print("mission maneuvers (plan_mission_maneuvers, 50 orbits per formation), optimized:")
    print(f"{'maneuver':<11} {'time_s':>7} {'evaluations':>11} {'slsqp_iter':>10} {'aim_corr':>8}")
    mm = plan_mission_maneuvers(cfg, orbits_per_formation=50)
    names = ["Separation"] + [r[0] for r in MISSION_RECONFIGURATIONS]
    for name, plan in zip(names, [mm.separation.stop] + mm.reconfigurations):
        i = plan.info
        print(f"{name:<11} {i['optimization_time_s']:7.3f} {i['evaluations']:11d} {i['slsqp_iterations']:10d} "
              f"{i['aim_corrections']:8d}")

    c, d = formation_start_states(cfg, MISSION_FORMATIONS[0], c0)
    p = transfer_problem(cfg, c, d, MISSION_FORMATIONS[1], 5865.0)
    burns = plan_reconfiguration(cfg, c, d, MISSION_FORMATIONS[1], "baseline").core_burns()
    print(f"{'batch_size':>10} {'candidates_per_s':>16} {'ms_per_candidate':>16}")
    for n in (1, 2, 4, 8, 16):
        dt, _ = timed(lambda: evaluate(p, [burns] * n), args.repeat)
        print(f"{n:10d} {n / dt:16.1f} {1e3 * dt / n:16.2f}")


if __name__ == "__main__":
    main()
