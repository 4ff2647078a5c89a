"""Reconfiguration plans between formations, and the mission's three of them.

`plan_reconfiguration` is what the mission sequencer calls: from the chief and deputy
states at the maneuver start it plans the burns that bring the deputy onto the target
formation's reference state at the maneuver end (the reference of the station keeping
that follows, taken with the chief propagated to that time).

Transfer duration: one orbit by default, rounded up to a whole GNC period. Over one
orbit a two-burn HCW transfer can shift an ATO along-track with two tangential burns
almost a period apart (the cheapest way), and every in-plane and out-of-plane target is
reachable; shorter transfers cost more delta-v, longer ones give the perturbations more
time to act on the linear plan.
"""

from __future__ import annotations

import math

import numpy as np

from formflight import _core
from formflight.fiona.settings import FionaConfig, FormationSpec
from formflight.maneuvers.baseline import plan_baseline
from formflight.maneuvers.optimized import plan_optimized
from formflight.maneuvers.plans import ManeuverPlan
from formflight.maneuvers.transfer import reference_state, transfer_problem

# The CanX-4&5 formation sequence (section 3): 1000 m ATO, 500 m ATO, 50 m PCO, 100 m PCO.
MISSION_FORMATIONS = (
    FormationSpec("ato", 1000.0),
    FormationSpec("ato", 500.0),
    FormationSpec("pco", 50.0),
    FormationSpec("pco", 100.0),
)
MISSION_RECONFIGURATIONS = (("ATO -> ATO", 0, 1), ("ATO -> PCO", 1, 2), ("PCO -> PCO", 2, 3))

PLAN_METHODS = ("optimized", "baseline")


def default_duration_s(config: FionaConfig, orbits: float = 1.0) -> float:
    """`orbits` orbital periods rounded up to a whole GNC period [s]."""
    if not (math.isfinite(orbits) and orbits > 0):
        raise ValueError(f"orbits = {orbits!r}: must be a finite number > 0")
    g = config.gnc_period_s
    return math.ceil(orbits * config.period_s / g) * g


def plan_reconfiguration(config: FionaConfig, chief0, deputy0, target: FormationSpec, method: str = "optimized", *,
                         duration_s: float | None = None, deputy_mass_kg: float | None = None,
                         hcw_rate: str = "nominal", **options) -> ManeuverPlan:
    """Plan a two-burn reconfiguration from ECI states chief0, deputy0 [m, m/s] to the
    reference state of `target` at the maneuver end.

    method: "optimized" (eq. 28 burns, SQP start times, checked in the J2..J6
    propagation) or "baseline" (impulsive HCW, centred finite burns). duration_s: the
    maneuver duration [s], one orbit by default. deputy_mass_kg: the deputy's mass at the
    start (default: the wet mass). Further options go to the method (`plan_optimized`).
    """
    if method not in PLAN_METHODS:
        raise ValueError(f"method = {method!r}: must be one of {', '.join(map(repr, PLAN_METHODS))}")
    dur = default_duration_s(config) if duration_s is None else duration_s
    p = transfer_problem(config, chief0, deputy0, target, dur, deputy_mass_kg=deputy_mass_kg, hcw_rate=hcw_rate)
    if method == "baseline":
        if options:
            raise ValueError(f"method = 'baseline' takes no options; got {sorted(options)}")
        return plan_baseline(p)
    return plan_optimized(p, **options)


def formation_start_states(config: FionaConfig, formation: FormationSpec, chief0=None) -> tuple[np.ndarray, np.ndarray]:
    """ECI states (chief, deputy) with the deputy exactly on `formation`'s reference."""
    c0 = config.chief_state0() if chief0 is None else np.asarray(chief0, dtype=float)
    x = reference_state(formation, config, c0)
    # The core's own Hill-frame conversion (full frame rotation), as the simulation uses.
    cfg = config.core_dict()
    out = _core.run_formation(cfg, c0, c0.copy(), [dict(kind="station_keeping", formation=formation.kind,
                                                           separation_m=float(formation.separation_m),
                                                           phase_rad=math.radians(formation.phase_deg),
                                                           reference=formation.reference_model(config.e),
                                                           duration_s=config.step_s, start_on_reference=True,
                                                           settle_s=0.0)])
    h = out["history"]
    d0 = np.array([h[f"deputy_{q}_eci_{a}_{u}"][0] for q, u in (("pos", "m"), ("vel", "m_s")) for a in "xyz"])
    rel0 = np.array([h[f"rel_{q}_hill_{a}_{u}"][0] for q, u in (("pos", "m"), ("vel", "m_s")) for a in "xyz"])
    if not np.allclose(rel0, x, atol=1e-6):
        raise RuntimeError(f"formation start state: {rel0} does not match the reference {x}")
    return c0, d0
