"""The maneuver rows of the paper's Table 1 (separation and the three reconfigurations),
for the impulsive HCW baseline and the optimized eq. 28 / SQP method, in the CanX-4&5
settings (650 km, e = 0.001, J2..J6, 5 mN thruster, 7 kg deputy).

The maneuvers are those of the mission: planned ahead from the nominal states it
reaches (the separation, then 50 orbits of each formation with the deputy on its
reference; the chief never thrusts). For each maneuver: the delta-v, the planned arrival error (deterministic, thrust errors
off: the quantity the optimizer constrains, each position component < 2.5 m and each
velocity component < 0.1 m/s), the arrival error when the plan is flown with the
thruster's errors (1 % magnitude, 0.5 deg direction; median and 95th percentile of the
position error norm over seeded runs), the paper's row, and the optimization time.

It asserts what the table shows:
- the optimized plans meet the constraints on all three reconfigurations and the stop;
- the baseline misses by more than 10 m in the worst reconfiguration (paper: 14-74 m);
- the separation ends in the 1000 m ATO, its stop costing the relative spring velocity;
- the flown overshoot of the optimized plans, set by the thrust errors, is of the
  paper's size (a few m).

Run:  python examples/reconfiguration_table.py [--seeds 40]
"""

from __future__ import annotations

import argparse

import numpy as np
from formflight import _core
from formflight.fiona.settings import FionaConfig
from formflight.maneuvers import MISSION_RECONFIGURATIONS, plan_mission_maneuvers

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


def build_table(config: FionaConfig, seeds: int, orbits: float) -> list[dict]:
    """Both methods' plans of the mission's maneuvers, planned ahead from the nominal
    states the mission reaches (separation, then `orbits` orbits of each formation)."""
    rows = []
    c0 = config.chief_state0()
    for method in ("baseline", "optimized"):
        mm = plan_mission_maneuvers(config, orbits_per_formation=orbits, method=method)
        sep = mm.separation
        fe = flown_errors(config, sep.stop, c0, c0.copy(), seeds, sep.phases()[:2])
        rows.append(dict(maneuver="Separation", method=method, plan=sep.stop, flown=fe,
                         time_s=sep.stop.info.get("optimization_time_s", sep.stop.info.get("planning_time_s"))))
        for (name, _, _), plan in zip(MISSION_RECONFIGURATIONS, mm.reconfigurations):
            c = np.array(plan.info["start_chief_eci"])
            d = np.array(plan.info["start_deputy_eci"])
            rows.append(dict(maneuver=name, method=method, plan=plan, flown=flown_errors(config, plan, c, d, seeds),
                             time_s=plan.info.get("optimization_time_s", plan.info.get("planning_time_s"))))
    order = ["Separation"] + [r[0] for r in MISSION_RECONFIGURATIONS]
    return sorted(rows, key=lambda r: (order.index(r["maneuver"]), r["method"]))


def print_table(rows: list[dict], seeds: int) -> None:
    print(f"Mission maneuvers, CanX-4&5 settings, planned from the nominal states after separation and each formation;\n"
          f"planned = thrust errors off, flown = {seeds} seeded runs with errors")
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
    recon = [r for r in rows if r["maneuver"] != "Separation"]
    for r in rows:
        p = r["plan"]
        e = p.predicted_error_hill
        if r["method"] == "optimized":
            assert p.info["feasible"] and np.all(np.abs(e[:3]) < 2.5) and np.all(np.abs(e[3:]) < 0.1), (r["maneuver"], e)
            # Flown with thrust errors the overshoot is metres, like the paper's 3.3-6.8 m;
            # the stop's 0.11 m/s first burn, 1 % and 0.5 deg off, drifts ~10 m in an orbit.
            med = float(np.median(np.linalg.norm(r["flown"][:, :3], axis=1)))
            limit = 25.0 if r["maneuver"] == "Separation" else 8.0
            assert 0.5 < med < limit, (r["maneuver"], med)
    # The impulsive HCW plans miss by metres to tens of metres in the mission (paper: 14-74 m).
    worst = max(np.abs(r["plan"].predicted_error_hill[:3]).max() for r in recon if r["method"] == "baseline")
    assert worst > 10.0, worst
    sep = [r for r in rows if r["maneuver"] == "Separation" and r["method"] == "optimized"][0]["plan"]
    assert sep.target.kind == "ato" and sep.target.separation_m == 1000.0
    # The stop cancels the relative velocity the springs gave (twice one satellite's).
    assert 0.15 < sep.predicted_dv_m_s < 0.17


def main(argv=None) -> list[dict]:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=40, help="seeded runs with thrust errors per plan")
    ap.add_argument("--orbits", type=float, default=50.0, help="orbits of station keeping per formation")
    args = ap.parse_args(argv)
    rows = build_table(FionaConfig(), args.seeds, args.orbits)
    print_table(rows, args.seeds)
    check(rows)
    return rows


if __name__ == "__main__":
    main()
