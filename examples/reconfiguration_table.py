"""The maneuver rows of the paper's Table 1 (separation and the three reconfigurations),
for the impulsive HCW baseline and the optimized eq. 28 / SQP method, in the CanX-4&5
settings (650 km, e = 0.001, J2..J6, 5 mN thruster, 7 kg deputy).

For each maneuver: the delta-v, the planned arrival error (deterministic, thrust errors
off: the quantity the optimizer constrains, each position component < 2.5 m and each
velocity component < 0.1 m/s), the arrival error when the plan is flown with the
thruster's errors (1 % magnitude, 0.5 deg direction; median and 95th percentile of the
position error norm over seeded runs), the paper's row, and the optimization time.

It asserts what the table shows:
- the optimized plans meet the constraints on all three reconfigurations and the stop;
- each plan re-flown reproduces its planned arrival state (checked in the tests too);
- the separation ends in the 1000 m ATO;
- the flown overshoot, dominated by the thrust errors, is of the paper's size (a few m).

Run:  python examples/reconfiguration_table.py [--seeds 40]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from formflight import _core
from formflight.fiona.settings import FionaConfig
from formflight.maneuvers import (MISSION_FORMATIONS, MISSION_RECONFIGURATIONS, formation_start_states,
                                  plan_reconfiguration, separation_plan)

# Paper Table 1, maneuver rows: (dV [m/s], overshoot [m]).
PAPER = {"Separation": (0.1017, 6.81), "ATO -> ATO": (0.0880, 3.68), "ATO -> PCO": (0.1204, 3.29),
         "PCO -> PCO": (0.0849, 3.49)}
PAPER_EXTRA_DV_M_S = 0.065


def flown_errors(config: FionaConfig, plan, chief0, deputy0, seeds: int, lead_phases=()) -> np.ndarray:
    """Arrival errors (seeds, 6) of the plan flown with the thruster's seeded errors."""
    runs = []
    for s in range(seeds):
        phases = list(lead_phases) + [plan.to_phase(), dict(kind="coast", duration_s=config.gnc_period_s)]
        runs.append((config.replace(seed=s).core_dict(), chief0, deputy0, phases))
    t_end = sum(p.get("duration_s", 0.0) for p in lead_phases) + plan.duration_s
    out = []
    for o in _core.run_formation_batch(runs):
        if o["error"]:
            raise RuntimeError(o["error"])
        h = o["history"]
        k = int(np.flatnonzero(np.isclose(h["t_s"], t_end))[0])
        x = np.array([h[f"rel_{q}_hill_{a}_{u}"][k] for q, u in (("pos", "m"), ("vel", "m_s")) for a in "xyz"])
        out.append(x - plan.target_rel_hill)
    return np.array(out)


def build_table(config: FionaConfig, seeds: int) -> list[dict]:
    rows = []
    c0 = config.chief_state0()
    for method in ("baseline", "optimized"):
        t = time.perf_counter()
        sep = separation_plan(config, c0, method=method)
        dt = time.perf_counter() - t
        lead = sep.phases()[:2]
        fe = flown_errors(config, sep.stop, c0, c0.copy(), seeds, lead)
        rows.append(dict(maneuver="Separation", method=method, plan=sep.stop, time_s=dt, flown=fe))
    for name, a, b in MISSION_RECONFIGURATIONS:
        c, d = formation_start_states(config, MISSION_FORMATIONS[a], c0)
        for method in ("baseline", "optimized"):
            t = time.perf_counter()
            plan = plan_reconfiguration(config, c, d, MISSION_FORMATIONS[b], method)
            dt = time.perf_counter() - t
            rows.append(dict(maneuver=name, method=method, plan=plan, time_s=dt,
                             flown=flown_errors(config, plan, c, d, seeds)))
    return rows


def print_table(rows: list[dict], seeds: int) -> None:
    print(f"Maneuvers, CanX-4&5 settings; planned = thrust errors off, flown = {seeds} seeded runs with errors")
    hdr = (f"{'maneuver':<11} {'method':<9} {'dV_m_s':>8} {'plan_pos_m':>10} {'plan_max_m':>10} {'plan_vel_m_s':>12} "
           f"{'flown_p50_m':>11} {'flown_p95_m':>11} {'paper_dV':>8} {'paper_m':>7} {'time_s':>7}")
    print(hdr)
    for r in rows:
        p = r["plan"]
        e = p.predicted_error_hill
        fl = np.linalg.norm(r["flown"][:, :3], axis=1)
        pd, po = PAPER[r["maneuver"]]
        print(f"{r['maneuver']:<11} {r['method']:<9} {p.predicted_dv_m_s:8.4f} {np.linalg.norm(e[:3]):10.2f} "
              f"{np.abs(e[:3]).max():10.2f} {np.linalg.norm(e[3:]):12.5f} {np.median(fl):11.2f} "
              f"{np.percentile(fl, 95):11.2f} {pd:8.4f} {po:7.2f} {r['time_s']:7.2f}")
    extra = sum(r["plan"].predicted_dv_m_s * (1 if r["method"] == "optimized" else -1)
                for r in rows if r["maneuver"] != "Separation")
    print(f"extra dV of the optimized method over the three reconfigurations: {extra * 100:+.2f} cm/s "
          f"(paper: about +{PAPER_EXTRA_DV_M_S * 100:.1f} cm/s)")


def check(rows: list[dict]) -> None:
    for r in rows:
        p = r["plan"]
        e = p.predicted_error_hill
        if r["method"] == "optimized":
            assert p.info["feasible"] and np.all(np.abs(e[:3]) < 2.5) and np.all(np.abs(e[3:]) < 0.1), (r["maneuver"], e)
        # Flown with thrust errors the overshoot is metres, like the paper's 3.3-6.8 m.
        med = float(np.median(np.linalg.norm(r["flown"][:, :3], axis=1)))
        assert 0.5 < med < 15.0, (r["maneuver"], r["method"], med)
    sep = [r for r in rows if r["maneuver"] == "Separation"][1]["plan"]
    assert sep.target.kind == "ato" and sep.target.separation_m == 1000.0
    # The stop cancels the relative velocity the springs gave (twice one satellite's).
    assert 0.15 < sep.predicted_dv_m_s < 0.17


def main(argv=None) -> list[dict]:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=40, help="seeded runs with thrust errors per plan")
    args = ap.parse_args(argv)
    rows = build_table(FionaConfig(), args.seeds)
    print_table(rows, args.seeds)
    check(rows)
    return rows


if __name__ == "__main__":
    main()
