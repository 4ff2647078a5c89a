"""canx45 (formflight's choices) beside canx45_paper (the paper's conditions), each
difference isolated: from canx45 one choice at a time set to the paper's, and from
canx45_paper one choice at a time set back to formflight's.

Run: `python3 validation/canx45_paper/ablation.py [seed]` (default seed 0; 15 full
missions, about 12 s each). Prints one markdown table: per variant the dV per
orbit and the tracking error of the four formations, the arrival error of the separation
and the three reconfigurations, and the total dV. The truth is the onboard J2..J6 model in
both scenarios, so it has no row. canx45's GPS outages follow the deputy antenna's geometry,
canx45_paper's the paper's random statistics; a row of each swaps them.
"""

from __future__ import annotations

import sys

import formflight as ff
from formflight.mission import run_mission
from formflight.mission.table import PAPER_TABLE1, PAPER_TOTAL_DV_M_S

FORMATIONS = ["1000 m ATO", "500 m ATO", "50 m PCO", "100 m PCO"]
MANEUVERS = ["Separation", "ATO -> ATO", "ATO -> PCO", "PCO -> PCO"]


def with_phases(sc, **keys):
    """`sc` with each key set on every phase that has it (e.g. ``settle_orbits=0.0``)."""
    phases = [p.model_copy(update={k: v for k, v in keys.items() if k in type(p).model_fields}) for p in sc.phases]
    return sc.model_copy(update={"phases": phases})


def with_reference(sc, rule: str | None):
    """`sc` with every formation's reference rule set to `rule` (None: canx45's own rules)."""
    own = {p.name: p.formation.reference for p in ff.load("canx45").phases if hasattr(p, "formation")}
    phases = []
    for p in sc.phases:
        if hasattr(p, "formation"):
            r = own[p.name] if rule is None else rule
            p = p.model_copy(update={"formation": p.formation.model_copy(update={"reference": r})})
        phases.append(p)
    return sc.model_copy(update={"phases": phases})


def with_orbit(sc, source: str):
    """`sc` with the chief orbit of the scenario `source`."""
    return sc.model_copy(update={"chief": ff.load(source).chief})


def with_outages(sc, model: str, initial_axis_hill=None):
    """`sc` with `navigation.gps.outage_model` set (and the deputy's initial thrust axis)."""
    gps = sc.navigation.gps.model_copy(update={"outage_model": model})
    sc = sc.model_copy(update={"navigation": sc.navigation.model_copy(update={"gps": gps})})
    if initial_axis_hill is not None:
        att = sc.attitude.model_copy(update={"initial_thrust_axis_hill": list(initial_axis_hill)})
        sc = sc.model_copy(update={"attitude": att})
    return sc


def variants():
    """(label, scenario) of every run of the table, in its order."""
    base, paper = ff.load("canx45"), ff.load("canx45_paper")
    return [
        ("canx45 (formflight's choices)", base),
        ("canx45, paper orbit (e = 0.0246, 725 km)", with_orbit(base, "canx45_paper")),
        ("canx45, paper reference rule", with_reference(base, "paper")),
        ("canx45, no mid-course correction", with_phases(base, midcourse_correction=False)),
        ("canx45, no aim-point correction", with_phases(base, aim_point_correction=False)),
        ("canx45, statistics over all orbits", with_phases(base, settle_orbits=0.0)),
        ("canx45, the paper's random outages", with_outages(base, "random")),
        ("canx45, random outages, axis radial at the start", with_outages(base, "random", (-1.0, 0.0, 0.0))),
        ("canx45_paper (the paper's conditions)", paper),
        ("canx45_paper, formflight orbit (e = 0.001, 650 km)", with_orbit(paper, "canx45")),
        ("canx45_paper, formflight reference rules", with_reference(paper, None)),
        ("canx45_paper, mid-course correction on", with_phases(paper, midcourse_correction=True)),
        ("canx45_paper, aim-point correction on", with_phases(paper, aim_point_correction=True)),
        ("canx45_paper, statistics after the first orbit", with_phases(paper, settle_orbits=1.0)),
        ("canx45_paper, geometry outages, antenna at the zenith at the start",
         with_outages(paper, "geometry", (0.0, 1.0, 0.0))),
    ]


def measure(sc, seed: int) -> dict:
    """Name to (dV [m/s], error [m]) per Table 1 row, and the total dV [m/s]."""
    r = run_mission(sc, seed)
    out = {}
    for p in r.phases:
        if p["kind"] == "formation":
            out[p["name"]] = (p["dv_per_orbit_m_s"], p["rms_tracking_error_m"])
        else:
            out[p["name"]] = (p["dv_m_s"], p["overshoot_m"])
    out["total"] = r.total_dv_m_s
    return out


def main(seed: int = 0) -> None:
    """Fly every variant and print the markdown table."""
    head = (["variant"] + [f"{n} dV/orbit" for n in FORMATIONS] + [f"{n} RMS" for n in FORMATIONS]
            + [f"{n} arrival" for n in MANEUVERS] + ["total dV"])
    print("| " + " | ".join(head) + " |")
    print("|" + "---|" * len(head))
    paper = (["**paper, Table 1**"] + [f"{PAPER_TABLE1[n][0]:.4f}" for n in FORMATIONS]
             + [f"{PAPER_TABLE1[n][1]:.3g}" for n in FORMATIONS] + [f"{PAPER_TABLE1[n][1]:.3g}" for n in MANEUVERS]
             + [f"{PAPER_TOTAL_DV_M_S:.2f}"])
    print("| " + " | ".join(paper) + " |")
    for label, sc in variants():
        m = measure(sc, seed)
        cells = ([label] + [f"{m[n][0]:.4f}" for n in FORMATIONS] + [f"{m[n][1]:.3g}" for n in FORMATIONS]
                 + [f"{m[n][1]:.3g}" for n in MANEUVERS] + [f"{m['total']:.2f}"])
        print("| " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 0)
