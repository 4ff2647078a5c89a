"""Benchmark: 50 orbits of FIONA station keeping on one core (issues 4 and 5).

Prints wall times (best of several repeats) for
- station keeping with perfect navigation (truth J2..J6 RK4 at 1 s for chief and deputy,
  LQR, PWM, attitude prediction), target < 0.25 s;
- the same with GPS noise, outages and the EKF in the loop, target < 0.5 s;
- the truth propagation alone of the two spacecraft over 200 orbits (RK4 1 s, J2..J6), the
  yardstick the issue quotes at about 0.24 s for a plain compiled loop.
"""

from __future__ import annotations

import time

import formflight as ff
import numpy as np
from formflight.elements import elements_to_state
from formflight.scenario import Formation, Navigation, StationKeepingScenario


def best_of(fn, repeats=5):
    best = np.inf
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def main():
    sc = StationKeepingScenario(formation=Formation(kind="ato", separation_m=1000.0), orbits=50)
    nav = sc.model_copy(update={"navigation": Navigation(mode="hybrid")})
    ff.run(sc.model_copy(update={"orbits": 2}))  # warm up
    t_perfect = best_of(lambda: ff.run(sc))
    t_nav = best_of(lambda: ff.run(nav))
    c = sc.chief
    x0 = elements_to_state(c.semi_major_axis_m(), c.e, np.radians(c.inc_deg), 0.0, 0.0, 0.0)
    two = np.vstack([x0, x0 + np.array([0, 1000.0, 0, 0, 0, 0])])
    t_truth = best_of(lambda: ff.propagate_batch(two, 200 * 2 * np.pi / c.mean_motion_rad_s(), step=1.0, threads=1),
                      repeats=3)
    print("FIONA station keeping, 1000 m ATO, one core")
    print(f"{'case':<58}{'wall s':>9}{'target s':>10}")
    print(f"{'50 orbits, perfect navigation':<58}{t_perfect:>9.3f}{0.25:>10.2f}")
    print(f"{'50 orbits, GPS + outages + EKF + hybrid state':<58}{t_nav:>9.3f}{0.50:>10.2f}")
    print(f"{'truth alone: 2 spacecraft x 200 orbits, RK4 1 s, J2..J6':<58}{t_truth:>9.3f}{'~0.24':>10}")


if __name__ == "__main__":
    main()
