"""Each satellite's best two-impulse transfer to where it formed, for the 3D clusters of 6
and 12 satellites (20 seeds each) of bench/bench_cluster.py and tests/test_cluster_campaign_3d.py.

The yardstick of the 3D campaigns (docs/models/cluster_navigation.md, "3D clusters").
The runs (the code under test) give only the inputs: each chaser's start (circular
two-body orbit through a random point within 50 km of the lead, formflight's seeded
`[random]` table) and where it ended in the lead's Hill frame. The transfers are solved
independently of formflight: circular orbits propagated in closed form (a circle turns at
its mean motion) and lamberthub's Izzo (2015) solver (lamberthub 1.0.0, from the package
index), 0 to 2 whole revolutions, both branches. A transfer departs at t_d and arrives at
t_a on a 500 s grid within the 15 000 s window; it must arrive at the chaser's final
offset held at rest in the lead's Hill frame, and costs |v1 - v_chaser(t_d)| +
|v_slot(t_a) - v2|.

Writes lambert_yardstick.json beside this file. Run (about 5 minutes):
    python validation/cluster_3d/lambert_yardstick.py
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
from lamberthub import izzo2015

MU = 3.986004415e14  # EGM2008 GM [m^3/s^2], the campaign's point-mass gravity
WINDOW_S = 15_000.0
STEP_S = 500.0
SEEDS = range(20)
COUNTS = (6, 12)


def campaign_scenario(n_satellites: int):
    """The 3D campaign's scenario (as bench/bench_cluster.py runs it)."""
    from formflight.cluster import circular_state
    from formflight.scenario.cluster import (
        ClusterScenario,
        PotentialField,
        RandomCluster,
        Satellite,
    )

    lead = circular_state([6878e3, 0.0, 0.0])
    return ClusterScenario(
        dims=3, duration_s=WINDOW_S, figures=False, animation_frames=0,
        satellites=[Satellite(name="lead", role="lead", pos_x_m=float(lead[0]), pos_y_m=float(lead[1]))],
        random=RandomCluster(count=n_satellites - 1, radius_m=50e3, min_separation_m=1000.0),
        field=PotentialField(max_step_m=20e3))


def circle(state: np.ndarray):
    """t -> (r, v) of the circular orbit with initial state `state` (closed form)."""
    r0, v0 = state[:3], state[3:]
    r = np.linalg.norm(r0)
    n = math.sqrt(MU / r**3)
    u, w = r0 / r, v0 / np.linalg.norm(v0)

    def at(t: float):
        c, s = math.cos(n * t), math.sin(n * t)
        return r * (c * u + s * w), n * r * (-s * u + c * w)
    return at


def hill_axes(r: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Rows: the Hill x (radial), y, z (angular momentum) axes in ECI."""
    x = r / np.linalg.norm(r)
    z = np.cross(r, v)
    z /= np.linalg.norm(z)
    return np.array([x, np.cross(z, x), z])


def best_transfer(chaser, lead, offset_hill: np.ndarray) -> tuple[float, float, float, int]:
    best = (math.inf, math.nan, math.nan, -1)
    for td in np.arange(0.0, WINDOW_S, STEP_S):
        r1, vc = chaser(td)
        for ta in np.arange(td + STEP_S, WINDOW_S + 1e-9, STEP_S):
            rl, vl = lead(ta)
            m_eci = hill_axes(rl, vl).T
            omega = np.cross(rl, vl) / (rl @ rl)
            off = m_eci @ offset_hill
            r2, vs = rl + off, vl + np.cross(omega, off)
            for revs, low in ((0, True), (1, True), (1, False), (2, True), (2, False)):
                try:
                    v1, v2 = izzo2015(MU, r1, r2, ta - td, M=revs, prograde=True, low_path=low)
                except Exception:  # no solution with `revs` revolutions for this flight time
                    continue
                v1, v2 = np.asarray(v1), np.asarray(v2)
                if not (np.all(np.isfinite(v1)) and np.all(np.isfinite(v2))):
                    continue
                cost = float(np.linalg.norm(v1 - vc) + np.linalg.norm(vs - v2))
                if cost < best[0]:
                    best = (cost, float(td), float(ta - td), revs)
    return best


def main() -> None:
    from formflight.cluster import run_cluster

    out = {"source": __doc__.strip().splitlines()[0], "solver": "lamberthub 1.0.0 izzo2015", "mu_m3_s2": MU,
           "window_s": WINDOW_S, "grid_step_s": STEP_S, "campaigns": {}}
    for n in COUNTS:
        runs = []
        for seed in SEEDS:
            res = run_cluster(campaign_scenario(n), seed)
            lead = circle(res.states[0, 0])
            fin = res.states[-1]
            m = hill_axes(fin[0, :3], fin[0, 3:])
            sats = []
            for i in range(1, n):
                offset = m @ (fin[i, :3] - fin[0, :3])
                cost, td, tof, revs = best_transfer(circle(res.states[0, i]), lead, offset)
                sats.append({"start_eci": res.states[0, i].tolist(), "final_offset_hill_m": offset.tolist(),
                             "best_dv_m_s": cost, "t_depart_s": td, "tof_s": tof, "revolutions": revs})
            runs.append({"seed": seed, "satellites": sats})
            print(f"{n} satellites, seed {seed}: yardsticks "
                  + " ".join(f"{s['best_dv_m_s']:.0f}" for s in sats) + " m/s", flush=True)
        out["campaigns"][str(n)] = runs
    Path(__file__).with_name("lambert_yardstick.json").write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
