"""All maneuvers of the CanX-4&5 mission planned ahead of the run, and its phase list.

The chief never thrusts, so its state at every maneuver start is known by propagation;
the deputy is nominally on the reference of the formation it leaves (the station
keeping holds it there to its limit cycle, ~0.1 m). So the separation stop and the
three reconfigurations can be planned once, before the mission is flown, from these
nominal states (`states_after_formation`), and reused. What the nominal states cannot
know is the deputy's mass at each maneuver (it depends on the noisy station keeping):
the sequencer rescales each plan with `ManeuverPlan.for_mass` from the mass it has when
the maneuver starts.

Limit: a one-orbit transfer is open loop, so the deputy's offset from its reference when
the maneuver starts (the station keeping's limit cycle, ~0.1 m and ~1e-4 m/s) grows to
metres at the arrival (measured: up to 6 m along track after an ATO). To meet the 2.5 m
constraints from the state actually reached, plan each maneuver when it starts
(`plan_reconfiguration` from that state and mass, 0.1-0.5 s), or, for an error-free
run, use `fly_station_keeping=True`, which flies each formation (perfect navigation, no
thrust errors) and plans from the state and mass it reaches.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

from formflight import _core
from formflight.fiona.settings import FionaConfig, FormationSpec
from formflight.fiona.station_keeping import formation_phase
from formflight.maneuvers.plans import ManeuverPlan
from formflight.maneuvers.reconfiguration import (
    MISSION_FORMATIONS,
    PLAN_METHODS,
    default_duration_s,
    plan_reconfiguration,
    states_after_formation,
)
from formflight.maneuvers.separation import SeparationPlan, separation_plan
from formflight.maneuvers.transfer import planning_core_dict


@dataclass
class MissionManeuvers:
    """The separation (impulses, coast, stop) and one plan per formation change, with the
    formations and their station-keeping durations [s] they were planned for."""

    separation: SeparationPlan
    reconfigurations: list[ManeuverPlan]
    formations: list[FormationSpec]
    formation_durations_s: list[float]

    def phases(self, config: FionaConfig, *, settle_s: float = 0.0) -> list[dict]:
        """The core's phase list of the whole mission: separation, coast, stop, then each
        formation's station keeping followed by the reconfiguration to the next."""
        out = list(self.separation.phases())
        for k, (f, d) in enumerate(zip(self.formations, self.formation_durations_s)):
            out.append(formation_phase(f, config.e, d, settle_s, False))
            if k < len(self.reconfigurations):
                out.append(self.reconfigurations[k].to_phase())
        return out

    def to_dict(self) -> dict:
        return dict(separation=self.separation.to_dict(),
                    reconfigurations=[p.to_dict() for p in self.reconfigurations],
                    formations=[dict(kind=f.kind, separation_m=f.separation_m, phase_deg=f.phase_deg,
                                     reference=f.reference) for f in self.formations],
                    formation_durations_s=[float(d) for d in self.formation_durations_s])

    @classmethod
    def from_dict(cls, d: dict) -> MissionManeuvers:
        return cls(separation=SeparationPlan.from_dict(d["separation"]),
                   reconfigurations=[ManeuverPlan.from_dict(p) for p in d["reconfigurations"]],
                   formations=[FormationSpec(**f) for f in d["formations"]],
                   formation_durations_s=[float(x) for x in d["formation_durations_s"]])

    def save(self, path) -> Path:
        p = Path(path)
        p.write_text(json.dumps(self.to_dict(), indent=2))
        return p

    @classmethod
    def load(cls, path) -> MissionManeuvers:
        return cls.from_dict(json.loads(Path(path).read_text()))


def plan_mission_maneuvers(config: FionaConfig, *, orbits_per_formation: float = 50.0,
                           formation_durations_s: list[float] | None = None,
                           formations: tuple[FormationSpec, ...] = MISSION_FORMATIONS,
                           method: str = "optimized", fly_station_keeping: bool = False,
                           **options) -> MissionManeuvers:
    """Plan the separation and every reconfiguration of the mission from the config's
    chief start. Station-keeping durations: `formation_durations_s` (one per formation)
    or `orbits_per_formation` orbits each, rounded up to a whole GNC period. `options`
    go to `plan_reconfiguration` (e.g. duration_s). fly_station_keeping: plan each
    reconfiguration from the state and mass an error-free station keeping reaches
    instead of the nominal reference state (see the module notes)."""
    if method not in PLAN_METHODS:
        raise ValueError(f"method = {method!r}: must be one of {', '.join(map(repr, PLAN_METHODS))}")
    if len(formations) < 1:
        raise ValueError("formations: must hold at least one formation")
    if formation_durations_s is None:
        formation_durations_s = [default_duration_s(config, orbits_per_formation)] * len(formations)
    if len(formation_durations_s) != len(formations):
        raise ValueError(f"formation_durations_s: {len(formation_durations_s)} values for {len(formations)} formations")
    for k, dur in enumerate(formation_durations_s):
        if not (math.isfinite(dur) and dur > 0 and abs(dur / config.step_s - round(dur / config.step_s)) < 1e-9):
            raise ValueError(f"formation_durations_s[{k}] = {dur!r}: must be > 0 and a whole multiple of step_s = {config.step_s}")
    core = planning_core_dict(config)
    c0 = config.chief_state0()
    sep = separation_plan(config, c0, target=formations[0], method=method)
    after = _core.maneuver_final_states(core, c0, c0.copy(), sep.phases())
    chief, deputy, mass, axis = after["chief"], after["deputy"], after["mass_kg"], after["axis_eci"]
    plans = []
    for k in range(len(formations) - 1):
        if fly_station_keeping:
            sk = formation_phase(formations[k], config.e, formation_durations_s[k], 0.0, False)
            cfg = planning_core_dict(config, deputy_mass_kg=mass)
            reached = _core.maneuver_final_states(cfg, chief, deputy, [sk], axis)
            c, d, mass, axis = reached["chief"], reached["deputy"], reached["mass_kg"], reached["axis_eci"]
            m_plan = mass
        else:
            # Planned ahead: the attitude the station keeping leaves is not known.
            c, d = states_after_formation(config, chief, formations[k], formation_durations_s[k])
            m_plan, axis = None, None
        plan = plan_reconfiguration(config, c, d, formations[k + 1], method, deputy_mass_kg=m_plan, axis_eci=axis,
                                    **options)
        plans.append(plan)
        flown = _core.maneuver_final_states(planning_core_dict(config, deputy_mass_kg=m_plan), c, d, [plan.to_phase()],
                                            axis)
        chief, deputy, axis = flown["chief"], flown["deputy"], flown["axis_eci"]
        if fly_station_keeping:
            mass = flown["mass_kg"]
    return MissionManeuvers(separation=sep, reconfigurations=plans, formations=list(formations),
                            formation_durations_s=[float(x) for x in formation_durations_s])
