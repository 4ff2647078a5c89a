"""Station keeping with a hand-off of large errors to a planned two-impulse correction.

The LQR flies an error only while its command stays within `handoff_ratio` times the PWM
authority U_max T_w / T. Beyond it the saturated loop is unstable in the orbit plane
(docs/models/saturation_station_keeping.md), so the core ends the station-keeping segment
at that PWM period start, this sequencer plans a two-burn transfer onto the formation's
reference (the eq. 28 / SQP planner the mission's reconfigurations use) from the flight
software's estimates, flies it, and resumes station keeping for the time left.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from formflight.fiona.settings import FionaConfig, FormationSpec
from formflight.fiona.station_keeping import formation_phase

# Command over PWM authority above which the LQR hands off. The loop saturates at 1; a
# sustained ratio above 4.55 (4.95 for the 65 s sampled loop) leaves the in-plane loop
# unstable, and the LQR alone diverged from 4.66 (50 m radial); 2 keeps a factor 2.3
# (docs/models/saturation_station_keeping.md).
HANDOFF_SATURATION_RATIO = 2.0
# Re-plans within one correction, at most.
_MAX_REPLANS = 10


@dataclass
class HandoffRecord:
    """One hand-off: when, how saturated the command was, and the correction flown.

    `t_s` [s] is the end of the station-keeping segment that handed off (simulation
    time); `saturation_ratio` [-] the largest command over PWM authority in it; `dv_m_s`
    [m/s] and `duration_s` [s] the correction's dV and the time it took;
    `following_max_saturation_ratio` [-] the largest ratio of the station keeping that
    followed (None if none followed); `unreachable_miss_m` [m] the predicted arrival miss
    when the reference was out of reach and the correction flew to the nearest reachable
    state, else None.
    """

    t_s: float
    saturation_ratio: float
    dv_m_s: float
    duration_s: float
    following_max_saturation_ratio: float | None = None
    # Predicted arrival miss [m] when no thrust history reached the reference within
    # max_transfer_orbits and the correction flew to the nearest reachable state; else None.
    unreachable_miss_m: float | None = None


@dataclass
class SupervisedSummary:
    """Totals over every segment of one formation phase; the tracking statistics are those
    of the last station-keeping segment."""

    start_s: float
    end_s: float
    dv_m_s: float
    rms_tracking_error_m: float
    max_tracking_error_m: float
    firings: int
    handoffs: list = field(default_factory=list)

    def as_dict(self) -> dict:
        """The summary as plain values.

        Returns
        -------
        dict
            ``start_s``, ``end_s`` [s], ``dv_m_s`` [m/s], ``rms_tracking_error_m``,
            ``max_tracking_error_m`` [m], ``firings`` and ``handoffs`` (one dict of
            `HandoffRecord` fields each).

        Examples
        --------
        >>> SupervisedSummary(0.0, 600.0, 0.01, 0.2, 0.5, 3).as_dict()["handoffs"]
        []
        """
        return dict(start_s=self.start_s, end_s=self.end_s, dv_m_s=self.dv_m_s,
                    rms_tracking_error_m=self.rms_tracking_error_m, max_tracking_error_m=self.max_tracking_error_m,
                    firings=self.firings, handoffs=[vars(h) for h in self.handoffs])


def _whole(t_s: float, grid_s: float) -> float:
    return math.ceil(t_s / grid_s - 1e-9) * grid_s


def fly_supervised_formation(sim, config: FionaConfig, formation: FormationSpec, duration_s: float, settle_s: float,
                             *, handoff_ratio: float = HANDOFF_SATURATION_RATIO, transfer_orbits: float = 2.0,
                             method: str = "optimized", max_handoffs: int = 3, max_transfer_orbits: float = 3.0,
                             planner=None, fly=None, start_on_reference: bool = False) -> SupervisedSummary:
    """Hold `formation` on the core simulation `sim`, handing errors too large for the LQR
    to planned transfers onto the reference.

    The core ends a station-keeping segment at the PWM period start where the command
    exceeds `handoff_ratio` times the PWM authority; a transfer of `transfer_orbits`
    orbits is then planned from the flight software's estimates (the cheaper of `method`
    and a multi-arc plan, re-planned after each burn group) and flown, and station keeping
    resumes for the time left. After `max_handoffs` hand-offs, or when less than an orbit
    and a record period is left, the LQR keeps the error. A correction whose burns do not
    fit in the window is planned over a window 1.5 times longer, up to
    `max_transfer_orbits`; beyond that, and where a re-plan cannot reach the reference, it
    flies to the reachable state nearest the reference
    (`HandoffRecord.unreachable_miss_m`). Durations are rounded up to whole record periods.

    Parameters
    ----------
    sim : formflight._core.FormationSimulation
        The core simulation, flown from its current time.
    config : FionaConfig
        The planner's settings (timing, thruster, onboard model, orbital period).
    formation : FormationSpec
        The formation held.
    duration_s : float
        Time to hold it [s], corrections included.
    settle_s : float
        Time left out of the tracking statistics at the start of the first segment [s]
        (after a correction: one orbit, or what is left).
    handoff_ratio : float
        Command over PWM authority above which the LQR hands off [-], > 0.
    transfer_orbits : float
        Window of a correction [orbits], finite and > 0.
    method : str
        Planning method of `plan_reconfiguration` ("optimized", "baseline" or
        "multi_arc"); the multi-arc plan is always tried beside it.
    max_handoffs : int
        Hand-offs at most [-].
    max_transfer_orbits : float
        Longest window a correction may be widened to [orbits].
    planner : callable, optional
        ``planner(config, chief, deputy, target, method, duration_s=, deputy_mass_kg=,
        axis_eci=)`` returning a `ManeuverPlan` (default
        `formflight.maneuvers.plan_reconfiguration`).
    fly : callable, optional
        ``fly(phase) -> dict`` flies one core phase dict and returns its summary (default
        ``sim.run_phase``).
    start_on_reference : bool
        Put the deputy on the reference at the start (a station-keeping study).

    Returns
    -------
    SupervisedSummary
        Totals over every segment and correction (dV [m/s], firings), the last
        station-keeping segment's tracking statistics [m] and the hand-offs.

    Raises
    ------
    ValueError
        `handoff_ratio` not > 0 or `transfer_orbits` not a finite number > 0.

    Examples
    --------
    >>> s = fly_supervised_formation(sim, config, FormationSpec("ato", 1000.0),
    ...                              10 * config.period_s, config.period_s)  # doctest: +SKIP
    >>> [h.dv_m_s for h in s.handoffs]  # doctest: +SKIP
    """
    if not (handoff_ratio > 0):
        raise ValueError(f"handoff_ratio = {handoff_ratio!r}: must be > 0 (command over PWM authority)")
    if not (math.isfinite(transfer_orbits) and transfer_orbits > 0):
        raise ValueError(f"transfer_orbits = {transfer_orbits!r}: must be a finite number of orbits > 0")
    if planner is None:
        from formflight.maneuvers import plan_reconfiguration as planner
    fly = sim.run_phase if fly is None else fly
    grid = config.record_period_s
    transfer_s = _whole(transfer_orbits * config.period_s, grid)
    left = _whole(duration_s, grid)
    start = float(sim.t_s())
    dv, firings = 0.0, 0
    handoffs: list[HandoffRecord] = []
    settle = settle_s
    while True:
        # Hand off only while a transfer still fits before the phase ends.
        ratio = handoff_ratio if (len(handoffs) < max_handoffs and left > config.period_s + grid) else math.inf
        phase = formation_phase(formation, config.e, left, settle, start_on_reference and not handoffs)
        phase["handoff_saturation_ratio"] = ratio
        s = fly(phase)
        dv += s["dv_m_s"]
        firings += s["firings"]
        left = _whole(left - (s["end_s"] - s["start_s"]), grid)
        if handoffs and handoffs[-1].following_max_saturation_ratio is None:
            handoffs[-1].following_max_saturation_ratio = s["max_saturation_ratio"] if s["end_s"] > s["start_s"] else None
        if not s["handed_off"]:
            return SupervisedSummary(start, float(s["end_s"]), dv, s["rms_tracking_error_m"],
                                     s["max_tracking_error_m"], firings, handoffs)
        window = min(transfer_s, _whole(left - grid, grid))
        m_dv, m_firings, used_s, miss = _fly_correction(sim, fly, planner, config, formation, method, window,
                                                        min(left - grid, max_transfer_orbits * config.period_s))
        dv += m_dv
        firings += m_firings
        left = _whole(left - used_s, grid)
        handoffs.append(HandoffRecord(t_s=float(s["end_s"]), saturation_ratio=float(s["max_saturation_ratio"]),
                                      dv_m_s=float(m_dv), duration_s=used_s, unreachable_miss_m=miss))
        # The first segment's settle time was spent; settle again after the arrival.
        settle = min(config.period_s, max(left - grid, 0.0))


def _replan_time(plan, grid_s: float, slew_wait_s: float = 0.0, min_gap_s: float = 300.0) -> float | None:
    """The first time on the GNC grid after a group of burns, and `slew_wait_s` [s] after
    its planned end, when the next burn is at least `min_gap_s` [s] away: the flight
    software re-plans the rest from its estimates there, so each group's execution errors
    are corrected by the next. The wait leaves room for a burn that started late because
    it waited for its slew (a firing starts only on target), which the segment's end would
    otherwise cut short. None: no later group."""
    end = 0.0
    for a, b in zip(plan.burns, plan.burns[1:]):
        end = max(end, a.start_s + a.duration_s)
        t = math.ceil((end + slew_wait_s) / grid_s - 1e-9) * grid_s
        if b.start_s - end >= min_gap_s and t <= b.start_s:
            return float(t)
    return None


def _plan(planner, config, chief, deputy, formation, methods, dur, mass, axis):
    """The cheapest (predicted dV) of the methods' plans for a window of `dur` [s] from the
    thrust axis `axis` (ECI), or None."""
    plans = []
    for m in dict.fromkeys(methods):
        try:
            plans.append(planner(config, chief, deputy, formation, m, duration_s=dur, deputy_mass_kg=mass,
                                 axis_eci=axis))
        except ValueError:
            continue
    if not plans:
        return None
    # The cheapest plan that arrives within the mission's tolerances, else the most accurate.
    good = [p for p in plans if p.meets_tolerances()]
    if good:
        return min(good, key=lambda p: p.predicted_dv_m_s)
    return min(plans, key=lambda p: float(np.linalg.norm(p.predicted_error_hill[:3])))


def _fly_correction(sim, fly, planner, config: FionaConfig, formation: FormationSpec, method: str, transfer_s: float,
                    longest_s: float) -> tuple[float, int, float, float | None]:
    """Plan from the estimates and fly a transfer onto the reference: the cheaper of the
    two-burn plan (`method`) and the multi-arc plan, re-planned (multi-arc) from the
    estimates after each group of burns; returns (dV [m/s], firings, duration [s], the
    predicted miss [m] if the reference was out of reach, else None)."""
    grid = config.record_period_s
    dur = transfer_s
    chief, deputy = sim.estimate()
    mass = float(sim.mass_kg())
    methods = (method, "multi_arc")
    miss = None
    while (plan := _plan(planner, config, chief, deputy, formation, methods, dur, mass, sim.axis_eci())) is None:
        # The thrust cannot make the correction in the window: give it more time.
        longer = _whole(1.5 * dur, grid)
        if longer > longest_s:
            # Beyond what the thruster can remove in the longest window: fly to the reachable
            # state nearest the reference; the LQR (and the next hand-off) go on from there.
            try:
                plan = planner(config, chief, deputy, formation, "multi_arc", duration_s=dur, deputy_mass_kg=mass,
                               axis_eci=sim.axis_eci(), least_miss=True)
            except ValueError:
                # Nothing to plan with (an empty tank, or a coast the onboard model cannot
                # propagate): no correction, the LQR goes on and the stop rules watch the truth.
                return 0.0, 0, 0.0, None
            miss = float(np.linalg.norm(plan.predicted_error_hill[:3]))
            break
        dur = longer
    dv, firings, t = 0.0, 0, 0.0
    # Closed-loop guidance: fly to the end of a burn group, re-plan the rest, repeat.
    for _ in range(_MAX_REPLANS):
        # The longest a burn can wait for its slew: a half turn at the slew rate.
        t_r = _replan_time(plan, config.gnc_period_s, 180.0 / config.slew_rate_deg_s)
        if t_r is None:
            break
        m = fly(dict(kind="maneuver", duration_s=float(t_r),
                     burns=[b for b in plan.to_phase()["burns"] if b["start_s"] + b["duration_s"] <= t_r]))
        dv, firings, t = dv + m["dv_m_s"], firings + m["firings"], t + t_r
        chief, deputy = sim.estimate()
        nxt = _plan(planner, config, chief, deputy, formation, ("multi_arc",), dur - t, float(sim.mass_kg()),
                    sim.axis_eci())
        if nxt is None:
            # The rest cannot reach the reference from here: the reachable state nearest it.
            try:
                nxt = planner(config, chief, deputy, formation, "multi_arc", duration_s=dur - t,
                              deputy_mass_kg=float(sim.mass_kg()), axis_eci=sim.axis_eci(), least_miss=True,
                              segment_s=min(60.0, 0.25 * (dur - t)))
            except ValueError:
                # Nothing left to plan (an empty tank): the LQR goes on from here.
                return dv, firings, t, miss
            miss = float(np.linalg.norm(nxt.predicted_error_hill[:3]))
        plan = nxt
    m = fly(plan.to_phase())
    return dv + float(m["dv_m_s"]), firings + int(m["firings"]), dur, miss
