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
        formation's station keeping followed by the reconfiguration to the next.

        Parameters
        ----------
        config : FionaConfig
            The settings (the chief's eccentricity resolves each reference model).
        settle_s : float
            Time left out of each formation's tracking statistics [s].

        Returns
        -------
        list of dict
            Core phase dicts, in flight order.

        Examples
        --------
        >>> m = plan_mission_maneuvers(FionaConfig())  # doctest: +SKIP
        >>> [p["kind"] for p in m.phases(FionaConfig())][:4]  # doctest: +SKIP
        ['separation', 'coast', 'maneuver', 'station_keeping']
        """
        out = list(self.separation.phases())
        for k, (f, d) in enumerate(zip(self.formations, self.formation_durations_s)):
            out.append(formation_phase(f, config.e, d, settle_s, False))
            if k < len(self.reconfigurations):
                out.append(self.reconfigurations[k].to_phase())
        return out

    def to_dict(self) -> dict:
        """The plans as JSON-ready values (the inverse of `from_dict`).

        Returns
        -------
        dict
            ``separation``, ``reconfigurations``, ``formations`` (kind, ``separation_m``
            [m], ``phase_deg`` [deg], reference) and ``formation_durations_s`` [s].

        Examples
        --------
        >>> d = plan_mission_maneuvers(FionaConfig()).to_dict()  # doctest: +SKIP
        """
        return dict(separation=self.separation.to_dict(),
                    reconfigurations=[p.to_dict() for p in self.reconfigurations],
                    formations=[dict(kind=f.kind, separation_m=f.separation_m, phase_deg=f.phase_deg,
                                     reference=f.reference) for f in self.formations],
                    formation_durations_s=[float(d) for d in self.formation_durations_s])

    @classmethod
    def from_dict(cls, d: dict) -> MissionManeuvers:
        """The plans of a `to_dict` dict.

        Parameters
        ----------
        d : dict
            As `to_dict` writes it.

        Returns
        -------
        MissionManeuvers
            The plans.

        Raises
        ------
        KeyError
            A key missing.
        ValueError
            A plan or formation whose values fail their checks.

        Examples
        --------
        >>> m = MissionManeuvers.from_dict(plans.to_dict())  # doctest: +SKIP
        """
        return cls(separation=SeparationPlan.from_dict(d["separation"]),
                   reconfigurations=[ManeuverPlan.from_dict(p) for p in d["reconfigurations"]],
                   formations=[FormationSpec(**f) for f in d["formations"]],
                   formation_durations_s=[float(x) for x in d["formation_durations_s"]])

    def save(self, path) -> Path:
        """Write the plans as JSON (`to_dict`).

        Parameters
        ----------
        path : str or pathlib.Path
            The file, overwritten.

        Returns
        -------
        pathlib.Path
            The file.

        Examples
        --------
        >>> plans.save("mission_plans.json")  # doctest: +SKIP
        """
        p = Path(path)
        p.write_text(json.dumps(self.to_dict(), indent=2))
        return p

    @classmethod
    def load(cls, path) -> MissionManeuvers:
        """Read plans written by `save`.

        Parameters
        ----------
        path : str or pathlib.Path
            The JSON file.

        Returns
        -------
        MissionManeuvers
            The plans.

        Examples
        --------
        >>> plans = MissionManeuvers.load("mission_plans.json")  # doctest: +SKIP
        """
        return cls.from_dict(json.loads(Path(path).read_text()))


def plan_mission_maneuvers(config: FionaConfig, *, orbits_per_formation: float = 50.0,
                           formation_durations_s: list[float] | None = None,
                           formations: tuple[FormationSpec, ...] = MISSION_FORMATIONS,
                           method: str = "optimized", fly_station_keeping: bool = False,
                           **options) -> MissionManeuvers:
    """Plan the separation and every reconfiguration of the mission ahead of the run,
    from the config's chief start.

    Parameters
    ----------
    config : FionaConfig
        The settings (chief start, thruster, timing).
    orbits_per_formation : float
        Station keeping per formation [orbits], rounded up to a whole GNC period; used
        when `formation_durations_s` is not given.
    formation_durations_s : list of float, optional
        Station keeping per formation [s], one per formation, each > 0 and a whole
        multiple of `config.step_s`.
    formations : tuple of FormationSpec
        The formation sequence (default the CanX-4&5 one); the separation stops into the
        first.
    method : str
        "optimized", "baseline" or "multi_arc" (for the separation stop and every
        reconfiguration).
    fly_station_keeping : bool
        Plan each reconfiguration from the state, mass and thrust axis an error-free
        station keeping (onboard model) reaches, instead of the nominal reference state
        at the wet mass (see the module notes).
    **options
        Keyword arguments of `plan_reconfiguration` (e.g. ``duration_s``) for the
        reconfigurations.

    Returns
    -------
    MissionManeuvers
        The separation plan, one plan per formation change, the formations and their
        durations [s].

    Raises
    ------
    ValueError
        An unknown method, no formation, durations not one per formation or not whole
        steps, or a plan that cannot be made.

    Examples
    --------
    >>> plans = plan_mission_maneuvers(FionaConfig(), orbits_per_formation=2)  # doctest: +SKIP
    >>> len(plans.reconfigurations)  # doctest: +SKIP
    3
    """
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
