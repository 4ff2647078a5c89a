"""Benchmark: the canx45 mission with the deputy's attitude as a rigid body with wheels
(`attitude.model = "dynamics"`) against the same mission with the kinematic slew, in the
same run (issue ask: within 1.5x).

Both are `formflight run canx45` as a campaign run (no figures), timed alternately
`--repeat` times; the ratio is of the best simulation times (`wall_time_s`: truth, GPS,
EKF, LQR, PWM, attitude, recording), the planning times printed beside.

    python bench/bench_attitude_dynamics.py [--repeat 3]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import formflight as ff  # noqa: E402
from _machine import load_average  # noqa: E402
from formflight.mission import run_mission  # noqa: E402

TARGET = 1.5


def with_model(model: str):
    sc = ff.load("canx45")
    return sc.model_copy(update={"attitude": sc.attitude.model_copy(update={"model": model})})


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    best = {"kinematic": (float("inf"), 0.0), "dynamics": (float("inf"), 0.0)}
    for k in range(args.repeat):
        for model in best:
            r = run_mission(with_model(model), 0)
            print(f"run {k + 1} {model:9s}: simulation {r.wall_time_s:.2f} s, planning {r.optimization_time_s:.2f} s, "
                  f"total dV {r.total_dv_m_s:.4f} m/s (load {load_average()})", flush=True)
            if r.wall_time_s < best[model][0]:
                best[model] = (r.wall_time_s, r.optimization_time_s)
    (sk, pk), (sd, pd) = best["kinematic"], best["dynamics"]
    print(f"best simulation: kinematic {sk:.2f} s, dynamics {sd:.2f} s: ratio {sd / sk:.2f}x (ask <= {TARGET}x)")
    print(f"planning beside them: kinematic {pk:.2f} s, dynamics {pd:.2f} s: ratio {pd / pk:.2f}x")


if __name__ == "__main__":
    main()
