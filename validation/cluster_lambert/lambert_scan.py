"""Best two-impulse rendezvous of Kimmich (2009) Table 1 within the 10 000 s window.

The yardstick of the fuel-aware cluster guidance (docs/models/fuel_aware_guidance.md).
Independent of formflight: the states are the paper's Table 1 positions on circular
two-body orbits, propagated in closed form (a circle turns at its mean motion), and every
transfer is solved by lamberthub's Izzo (2015) solver, multi-revolution branches
included (lamberthub 1.0.0, installed from the package index; `pip install lamberthub`).

A transfer departs the chaser at t_d and arrives on the lead at t_a = t_d + tof, both on
a 100 s grid within [0, 10 000] s, with 0 or 1 whole revolutions (both branches for 1);
its cost is |v1 - v_chaser(t_d)| + |v_lead(t_a) - v2|. A rendezvous with the lead itself
and with a point 1 km from it differ by well under 1 m/s at these distances.

Writes lambert_scan.json beside this file: the best transfer of each chaser and, per
departure time, the best cost (the yardstick's shape). Run:
    python validation/cluster_lambert/lambert_scan.py
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
from lamberthub import izzo2015

MU = 3.986004415e14  # EGM2008 GM [m^3/s^2], the scenario's point-mass gravity
TABLE1_KM = {"lead": (6678.0, 0.0), "chaser1": (6970.0, 20.0), "chaser2": (6480.0, 50.0)}
WINDOW_S = 10_000.0
STEP_S = 100.0


def circle(x_km: float, y_km: float):
    """State function t -> (r, v) of the circular orbit through (x, y) in the x-y plane."""
    r = math.hypot(x_km, y_km) * 1e3
    th0 = math.atan2(y_km, x_km)
    n = math.sqrt(MU / r**3)
    v = math.sqrt(MU / r)

    def state(t: float):
        th = th0 + n * t
        return (np.array([r * math.cos(th), r * math.sin(th), 0.0]),
                np.array([-v * math.sin(th), v * math.cos(th), 0.0]))
    return state


def best_transfers(chaser, lead):
    best = (math.inf, None, None, None)
    per_departure = []
    for td in np.arange(0.0, WINDOW_S, STEP_S):
        r1, vc = chaser(td)
        row = math.inf
        for ta in np.arange(td + STEP_S, WINDOW_S + 1e-9, STEP_S):
            r2, vl = lead(ta)
            tof = ta - td
            for m, low in ((0, True), (1, True), (1, False)):
                try:
                    v1, v2 = izzo2015(MU, r1, r2, tof, M=m, prograde=True, low_path=low)
                except Exception:  # no solution with m revolutions for this flight time
                    continue
                v1, v2 = np.asarray(v1), np.asarray(v2)
                if not (np.all(np.isfinite(v1)) and np.all(np.isfinite(v2))):
                    continue
                cost = float(np.linalg.norm(v1 - vc) + np.linalg.norm(vl - v2))
                row = min(row, cost)
                if cost < best[0]:
                    best = (cost, float(td), float(tof), m)
        per_departure.append([float(td), row])
    return best, per_departure


def main() -> None:
    lead = circle(*TABLE1_KM["lead"])
    out = {"source": __doc__.strip().splitlines()[0], "solver": "lamberthub 1.0.0 izzo2015",
           "mu_m3_s2": MU, "window_s": WINDOW_S, "grid_step_s": STEP_S, "chasers": {}}
    for name in ("chaser1", "chaser2"):
        (cost, td, tof, m), rows = best_transfers(circle(*TABLE1_KM[name]), lead)
        out["chasers"][name] = {"best_dv_m_s": cost, "t_depart_s": td, "tof_s": tof, "revolutions": m,
                                "best_dv_by_departure": rows}
        print(f"{name}: best {cost:.1f} m/s, depart {td:.0f} s, flight {tof:.0f} s, {m} rev")
    Path(__file__).with_name("lambert_scan.json").write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
