"""Differential drag and station-keeping dV (the paper's footnote): deputy mass (full and empty
tank), cube facets at the attitude against a cannonball, at 650 km and at a lower altitude.

Run: `python3 validation/truth_world/differential_drag.py [orbits] [altitude_km ...]`
(default 10 orbits at 650 and 400 km). sk_ato1000 with perfect navigation (the truth's relative
state in the loop, so the dV is the control's alone), seed 0 in every case (same thrust
errors). Prints per case the dV per orbit and its change from the same run without drag, and
the differential drag itself: (a_truth - a_onboard)_deputy - (...)_chief of the case minus the
same of the no-drag run, record by record on the coasting records of both (accel_budget.py's
method), as its 3D RMS and its mean along the chief's velocity. For a cannonball the
differential drag scales as 1/m_c - 1/m_d, so full/empty tank is (1/6.5 - 1/7.0)/(1/6.5 - 1/6.716)
= 2.22 and equal masses give none.
"""

from __future__ import annotations

import sys

import formflight as ff
import numpy as np
from _common import CHIEF_VEL, columns, scenario
from accel_budget import accel_difference
from formflight.scenario.truth import Truth

PROPELLANT_KG = 0.2840819558944744  # the scenario's thruster.propellant_kg default


def cases(wet_kg: float) -> dict:
    """name -> (Truth, deputy mass at the start [kg])."""
    dry = wet_kg - PROPELLANT_KG
    return {
        "no drag (rest of the full truth)": (Truth(drag="none"), wet_kg),
        "cube, full tank": (Truth(), wet_kg),
        "cube, empty tank": (Truth(), dry),
        "cannonball, full tank": (Truth(area_model="cannonball"), wet_kg),
        "cannonball, empty tank": (Truth(area_model="cannonball"), dry),
        "cannonball, chief mass = deputy mass": (Truth(area_model="cannonball", chief_mass_kg=wet_kg), wet_kg),
    }


def fly(altitude_m: float, truth: Truth, deputy_kg: float, orbits: int) -> tuple[float, dict, np.ndarray]:
    """(dV per orbit [m/s], accel_difference of the run, chief velocity direction per sample)."""
    sc = scenario("sk_ato1000", full_truth=True, orbits=orbits, mode="perfect", truth=truth)
    sc = sc.model_copy(update={"chief": sc.chief.model_copy(update={"altitude_m": altitude_m}),
                               "deputy": sc.deputy.model_copy(update={"wet_mass_kg": deputy_kg})})
    r = ff.run(sc, seed=0)
    v = columns(r.history, CHIEF_VEL)[:-1]
    return r.summary["dv_m_s"] / orbits, accel_difference(r.history), v / np.linalg.norm(v, axis=1, keepdims=True)


def differential_drag(run: dict, no_drag: dict, along: np.ndarray) -> tuple[float, float]:
    """(3D RMS, mean along the chief's velocity) of the differential drag [m/s^2]."""
    keep = run["coasting"] & no_drag["coasting"]
    d = (run["deputy"] - run["chief"] - no_drag["deputy"] + no_drag["chief"])[keep]
    return float(np.sqrt(np.mean(np.sum(d ** 2, axis=1)))), float(np.mean(np.sum(d * along[keep], axis=1)))


def main(argv: list[str]) -> dict:
    orbits = int(argv[0]) if argv else 10
    altitudes = [float(x) * 1e3 for x in argv[1:]] or [650e3, 400e3]
    wet = ff.load("sk_ato1000").deputy.wet_mass_kg
    out = {}
    for alt in altitudes:
        base = None
        print(f"{alt / 1e3:.0f} km, 1000 m ATO, {orbits} orbits, perfect navigation, chief 6.5 kg, deputy wet {wet} kg")
        print("  case                                   dV [mm/s/orbit]  change   diff. drag RMS  along-track mean [m/s^2]")
        for name, (truth, m) in cases(wet).items():
            dv, acc, along = fly(alt, truth, m, orbits)
            if base is None:
                base = (dv, acc)
            rms, mean_along = differential_drag(acc, base[1], along)
            out[(alt, name)] = dict(dv_per_orbit_m_s=dv, diff_drag_rms_m_s2=rms, diff_drag_along_m_s2=mean_along)
            print(f"  {name:38s} {1e3 * dv:8.3f}        {1e3 * (dv - base[0]):+7.3f}    {rms:.3e}       {mean_along:+.3e}",
                  flush=True)
    return out


if __name__ == "__main__":
    main(sys.argv[1:])
