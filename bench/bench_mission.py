"""Benchmark: the whole built-in CanX-4&5 mission, `formflight.load("canx45")`: the very
mission `formflight run canx45` flies (issue 7).

Prints the simulation time of the ~200-orbit mission with navigation, PWM, prediction
and the maneuvers (`wall_time_s`, target < 2 s on one core), the maneuver optimization
time (`optimization_time_s`, reported apart), and the whole job with figures and report
(target < 20 s).
"""

from __future__ import annotations

import tempfile
import time

import formflight as ff
from formflight.mission.outputs import write_mission_outputs
from formflight.mission.table import print_table


def main():
    t0 = time.perf_counter()
    r = ff.run(ff.load("canx45")).details
    t_run = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as d:
        t1 = time.perf_counter()
        write_mission_outputs(r, d)
        t_out = time.perf_counter() - t1
    print_table(r.summary())
    print(f"{'quantity':<52}{'s':>8}{'target s':>10}")
    print(f"{'mission simulation (wall_time_s)':<52}{r.wall_time_s:>8.2f}{2.0:>10.1f}")
    print(f"{'maneuver optimization (optimization_time_s)':<52}{r.optimization_time_s:>8.2f}{'-':>10}")
    print(f"{'figures, Parquet and report':<52}{t_out:>8.2f}{'-':>10}")
    print(f"{'whole job (run + outputs)':<52}{t_run + t_out:>8.2f}{20.0:>10.1f}")


if __name__ == "__main__":
    main()
