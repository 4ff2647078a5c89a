"""Cluster navigation speed (docs/performance.md, "Cluster navigation") and the 3D
campaign figures quoted in docs/validation.md.

    python bench/bench_cluster.py            # Table 1 timing and the 3D campaigns
    python bench/bench_cluster.py --quick    # Table 1 timing only
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import tempfile
import time

import numpy as np
from _machine import load_average
from formflight.cluster import circular_state, run_cluster
from formflight.runners.cluster_runner import run_scenario
from formflight.scenario import load_scenario
from formflight.scenario.cluster import ClusterScenario, PotentialField, RandomCluster, Satellite


def _best(f, repeat):
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t0)
    return min(ts), statistics.median(ts)


def _edited(sc: ClusterScenario, **tables: dict) -> ClusterScenario:
    """`sc` with the keys of `tables` replaced (a table given as {} is added with its defaults)."""
    d = sc.model_dump(mode="json")
    for name, keys in tables.items():
        d[name] = {**(d.get(name) or {}), **keys}
    return ClusterScenario.model_validate(d)


def table1(repeat: int) -> None:
    sc = load_scenario("kimmich2009")
    res = run_cluster(sc)
    n_steps = int(sc.duration_s / sc.dynamics.step_s)
    best, med = _best(lambda: run_cluster(sc), repeat)
    print(f"Table 1 scenario (3 satellites, {sc.duration_s:.0f} s, RK4 {sc.dynamics.step_s:g} s = {n_steps} steps, "
          f"{len(res.t_s) - 1} plans per chaser):")
    print(f"  simulation (Rust core, two-body)      best {best * 1e3:8.2f} ms   median {med * 1e3:8.2f} ms")
    sc6 = sc.model_copy(update={"dynamics": sc.dynamics.model_copy(update={"gravity_degree": 6})})
    best, med = _best(lambda: run_cluster(sc6), repeat)
    print(f"  simulation (Rust core, J2..J6)        best {best * 1e3:8.2f} ms   median {med * 1e3:8.2f} ms")
    fuel = load_scenario("kimmich2009_fuel")
    best, med = _best(lambda: run_cluster(fuel), repeat)
    print(f"  fuel-aware (Lambert plan + field)     best {best * 1e3:8.2f} ms   median {med * 1e3:8.2f} ms"
          f"   (target <= 1000 ms; the paper's mode above is the yardstick of the same run)")
    fuel6 = _edited(fuel, dynamics={"gravity_degree": 6}, guidance={"onboard_gravity_degree": 2})
    best, med = _best(lambda: run_cluster(fuel6), repeat)
    print(f"  fuel-aware, onboard J2, J2..J6 truth  best {best * 1e3:8.2f} ms   median {med * 1e3:8.2f} ms"
          f"   (target <= 1000 ms)")
    fuel_truth = _edited(fuel, truth={}, guidance={"onboard_gravity_degree": 2})
    best, med = _best(lambda: run_cluster(fuel_truth), repeat)
    print(f"  fuel-aware, onboard J2, [truth] world best {best * 1e3:8.2f} ms   median {med * 1e3:8.2f} ms"
          f"   (EGM2008 20 x 20, Sun, Moon, HP drag, SRP, cube; multirate 10 s)")
    for name in ("cluster_hold_circular", "cluster_hold_rigid"):
        hold = load_scenario(name)
        best, med = _best(lambda: run_cluster(hold), repeat)
        print(f"  {name:22s} (3 sats, 20 orbits J2..J6, RK4 5 s)  best {best * 1e3:8.2f} ms   median {med * 1e3:8.2f} ms")
    hold_truth = _edited(load_scenario("cluster_hold_circular"), truth={}, dynamics={"gravity_degree": 1})
    best, med = _best(lambda: run_cluster(hold_truth), repeat)
    print(f"  {'cluster_hold_circular':22s} (the same, [truth] world)        best {best * 1e3:8.2f} ms   "
          f"median {med * 1e3:8.2f} ms")
    with tempfile.TemporaryDirectory() as tmp:
        best, med = _best(lambda: run_scenario("kimmich2009", tmp, animation=False), max(1, repeat // 5))
        print(f"  run_scenario without the GIF          best {best:8.3f} s    median {med:8.3f} s")
        best, med = _best(lambda: run_scenario("kimmich2009", tmp), 3)
        print(f"  run_scenario with the GIF (30 frames) {best:8.3f} s")


def _yardsticks(n_satellites: int) -> dict[int, np.ndarray]:
    """Seed -> each chaser's stored two-impulse yardstick (validation/cluster_3d) [m/s]."""
    import json
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "validation" / "cluster_3d" / "lambert_yardstick.json"
    runs = json.loads(path.read_text())["campaigns"].get(str(n_satellites), [])
    return {r["seed"]: np.array([s["best_dv_m_s"] for s in r["satellites"]]) for r in runs}


def campaign(n_satellites: int, seeds: int) -> None:
    lead = circular_state([6878e3, 0.0, 0.0])
    walls, conv, dv, nn_err, dmin, lead_far, ratio = [], [], [], [], [], [], []
    yard = _yardsticks(n_satellites)
    for seed in range(seeds):
        sc = ClusterScenario(
            dims=3, duration_s=15000.0,
            satellites=[Satellite(name="lead", role="lead", pos_x_m=float(lead[0]), pos_y_m=float(lead[1]))],
            random=RandomCluster(count=n_satellites - 1, radius_m=50e3, min_separation_m=1000.0),
            field=PotentialField(max_step_m=20e3))
        t0 = time.perf_counter()
        r = run_cluster(sc, seed)
        walls.append(time.perf_counter() - t0)
        c = r.time_to_converge(0.10)
        conv.append(np.nan if c is None else c)
        dv.append(r.dv_total_m_s[1:])
        if seed in yard:
            ratio.append(r.dv_total_m_s[1:] / yard[seed])
        nn_err.append(np.abs(r.nearest_neighbour_distances()[-1] / 1000.0 - 1).max())
        dmin.append(r.min_distance_m)
        lead_far.append(np.linalg.norm(r.states[-1, :, :3] - r.states[-1, 0, :3], axis=1).max())
    dv = np.concatenate(dv)
    print(f"3D, {n_satellites} satellites, {seeds} seeds, random starts within 50 km, 15000 s:")
    target = "   (target <= 2000 ms)" if n_satellites == 12 else ""
    print(f"  wall per run            median {statistics.median(walls) * 1e3:7.1f} ms   max {max(walls) * 1e3:7.1f} ms"
          + target)
    print(f"  worst final |nn/d - 1|  {max(nn_err):.3f}    closest approach {min(dmin):.0f} m")
    print(f"  time to converge (10 %) median {np.nanmedian(conv):.0f} s   max {np.nanmax(conv):.0f} s   "
          f"never {int(np.isnan(conv).sum())}")
    print(f"  dV per chaser           median {np.median(dv):.0f} m/s   max {dv.max():.0f} m/s")
    print(f"  farthest from the lead  median {np.median(lead_far):.0f} m   max {max(lead_far):.0f} m")
    if ratio:
        rr = np.concatenate(ratio)
        print(f"  dV / own two-impulse yardstick (validation/cluster_3d)  min {rr.min():.1f}   "
              f"median {np.median(rr):.1f}   max {rr.max():.1f}")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--repeat", type=int, default=20)
    a = ap.parse_args()
    print(f"# {platform.processor() or platform.machine()}, {os.cpu_count()} cpus, Python {platform.python_version()}, "
          f"load {load_average()}")
    table1(a.repeat)
    if not a.quick:
        campaign(6, 20)
        campaign(12, 20)


if __name__ == "__main__":
    main()
