"""Fly a mission: one simulation carries the states, the propellant and the records from
phase to phase; each maneuver is planned from the states at its start."""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass, field

import numpy as np

from formflight import _core
from formflight.errors import SimulationStopped
from formflight.fiona.settings import FionaConfig, FormationSpec
from formflight.fiona.station_keeping import formation_phase
from formflight.gravity import STANDARD_GRAVITY_M_S2
from formflight.maneuvers.separation import separation_impulses
from formflight.maneuvers.transfer import tank_is_empty
from formflight.scenario.station_keeping import (
    FormationPhase,
    MissionScenario,
    ReconfigurationPhase,
    SeparationPhase,
)


@dataclass
class MissionResult:
    """Per-phase summary (`phases`), the whole time history and firing log, and totals.
    `config` holds the timing and thruster settings the planner and the figures read."""

    scenario: MissionScenario
    seed: int
    config: FionaConfig
    phases: list
    history: dict
    firings: dict
    total_dv_m_s: float
    propellant_used_kg: float
    dv_budget_m_s: float
    wall_time_s: float
    optimization_time_s: float
    plans: list = field(default_factory=list)
    # Process CPU time [s] of the same two parts (all threads): what the work costs
    # when other processes share the cores.
    simulation_cpu_s: float = float("nan")
    optimization_cpu_s: float = float("nan")
    warnings: list = field(default_factory=list)
    # The largest momentum any reaction wheel held [N m s]; None with the kinematic attitude.
    wheel_momentum_peak_n_m_s: float | None = None

    def summary(self) -> dict:
        """The run's summary (``summary.json``): per-phase rows with the paper's Table 1
        beside them, the conditions, the requirements, the totals and the timings.

        Returns
        -------
        dict
            JSON-ready values; see `formflight.mission.table.with_paper`,
            `formflight.mission.conditions.mission_conditions` and `mission_requirements`.
        """
        from formflight.mission.conditions import mission_conditions, mission_requirements
        from formflight.mission.gps_outages import outage_statistics
        from formflight.mission.table import with_paper

        return {
            "scenario": self.scenario.name or "mission",
            "seed": self.seed,
            "conditions": mission_conditions(self.scenario, self.config),
            "phases": with_paper(self.phases),
            "requirements": mission_requirements(self.phases, self.total_dv_m_s, self.history),
            "gps_outages": outage_statistics(self.history, self.config.period_s),
            "total_dv_m_s": self.total_dv_m_s,
            "propellant_used_kg": self.propellant_used_kg,
            "dv_budget_m_s": self.dv_budget_m_s,
            "wall_time_s": self.wall_time_s,
            "optimization_time_s": self.optimization_time_s,
            "simulation_cpu_s": self.simulation_cpu_s,
            "optimization_cpu_s": self.optimization_cpu_s,
            "wheel_momentum_peak_n_m_s": self.wheel_momentum_peak_n_m_s,
            "warnings": self.warnings,
        }


def dv_budget_from_propellant(config: FionaConfig) -> float:
    """Rocket-equation dV of the deputy's propellant: Isp g0 ln(m_wet / (m_wet - m_prop)).

    Parameters
    ----------
    config : FionaConfig
        Its ``isp_s`` [s], ``wet_mass_kg`` and ``propellant_kg`` [kg].

    Returns
    -------
    float
        dV [m/s].

    Examples
    --------
    >>> round(dv_budget_from_propellant(FionaConfig()), 2)  # the paper's budget
    14.22
    """
    m0 = config.wet_mass_kg
    return config.isp_s * STANDARD_GRAVITY_M_S2 * math.log(m0 / (m0 - config.propellant_kg))


def _arrival_error(sim, target: FormationSpec, config: FionaConfig) -> tuple[float, float]:
    """Position and velocity distance [m, m/s] of the deputy from the target formation's
    starting reference at the current chief state."""
    ref = _core.formation_reference_state(target.kind, float(target.separation_m), math.radians(target.phase_deg),
                                          target.reference_model(config.e), sim.chief(), config.gravity.mu)
    rel = sim.rel_hill()
    return float(np.linalg.norm(rel[:3] - ref[:3])), float(np.linalg.norm(rel[3:] - ref[3:]))


def _row(name, kind, orbits, dv, rms=None, mx=None, overshoot=None, overshoot_vel=None, settle_orbits=None) -> dict:
    if kind == "formation":
        measure = ("RMS tracking error over all orbits" if settle_orbits == 0
                   else f"RMS tracking error after entry (first {settle_orbits:g} orbit(s) left out)")
    else:
        measure = "arrival position error"
    return dict(name=name, kind=kind, orbits=orbits, dv_m_s=dv, dv_per_orbit_m_s=dv / orbits if orbits else None,
                rms_tracking_error_m=rms, max_tracking_error_m=mx, overshoot_m=overshoot,
                overshoot_vel_m_s=overshoot_vel, error_measure=measure)


def _midcourse_time(plan, gnc_period_s: float, min_gap_s: float = 600.0) -> float | None:
    """Mid-course correction time: halfway between the end of the first burn and the
    start of the second, on the GNC grid; None when the gap is too short to help."""
    if len(plan.burns) < 2:
        return None
    a = plan.burns[0].start_s + plan.burns[0].duration_s
    b = plan.burns[1].start_s
    if b - a < min_gap_s:
        return None
    return math.floor(0.5 * (a + b) / gnc_period_s) * gnc_period_s


def fallback_plan(planner, config: FionaConfig, chief, deputy, target: FormationSpec, kw: dict, key: str,
                  thrust_n: float, exc: ValueError, warnings: list[str]):
    """A plan where the phase's method found none from the state reached: many short burns
    (multi-arc, 60 s segments or a quarter of the window) and, where no thrust history
    reaches the target in the window, the one ending nearest it (its predicted miss in the
    warning); None when the tank is empty (the window is coasted). Each case appends a
    warning naming the phase's key.

    Parameters
    ----------
    planner : callable
        The mission's planner (`formflight.maneuvers.plan_reconfiguration` or a
        replacement with its signature).
    config : FionaConfig
        The planner's settings.
    chief, deputy : numpy.ndarray, shape (6,)
        Estimated ECI states at the maneuver start [m, m/s].
    target : FormationSpec
        The formation the maneuver leads into.
    kw : dict
        The planner's keywords: ``duration_s`` [s], ``deputy_mass_kg`` [kg], ``axis_eci``.
    key : str
        The phase's key in the scenario file (``phases.K``), for the warnings.
    thrust_n : float
        Thrust [N], for the warning.
    exc : ValueError
        Why the phase's own method found no plan.
    warnings : list of str
        Appended to.

    Returns
    -------
    ManeuverPlan or None
        The multi-arc plan, or None for an empty tank.

    Raises
    ------
    ValueError
        The least-miss multi-arc plan failed too.

    Examples
    --------
    >>> p = fallback_plan(plan_reconfiguration, config, c, d, target, kw, "phases.2",
    ...                   0.005, exc, warnings)  # doctest: +SKIP
    """
    if tank_is_empty(config, kw["deputy_mass_kg"]):
        warnings.append(f"{key}: no propellant left, the transfer window is coasted")
        return None
    # A window too short for 60 s segments gets four.
    seg = dict(segment_s=min(60.0, 0.25 * float(kw["duration_s"])))
    try:
        p = planner(config, chief, deputy, target, "multi_arc", **kw, **seg)
        warnings.append(f"{key}: no two-burn plan fits from the state reached ({exc}); flown as a multi-arc plan")
        return p
    except ValueError:
        p = planner(config, chief, deputy, target, "multi_arc", least_miss=True, **kw, **seg)
        miss = float(np.linalg.norm(p.predicted_error_hill[:3]))
        warnings.append(f"{key}.transfer_orbits: no thrust history at thruster.thrust_n = {thrust_n:g} N reaches the "
                        f"{target.kind} reference in {kw['duration_s']:.0f} s from the state reached; flown to the "
                        f"nearest reachable state (predicted to arrive {miss:.1f} m off)")
        return p


def _next_formation(phases: list, k: int):
    """The formation of the phase after the k-th (the scenario's checks make it a
    formation phase)."""
    nxt = phases[k + 1]
    assert isinstance(nxt, FormationPhase), "a maneuver leads into a formation phase"
    return nxt.formation


def _method(phase: SeparationPhase | ReconfigurationPhase) -> str:
    return "optimized" if phase.optimize else "baseline"


def run_mission(scenario: MissionScenario, seed: int = 0, *, progress=None, planner=None,
                midcourse: bool = True) -> MissionResult:
    """Fly a mission scenario in one simulation built by the core from `to_core()`.

    Parameters
    ----------
    scenario : MissionScenario
        The phases (separation, formations, reconfigurations) and the spacecraft tables;
        its `[handoff]` lets each formation phase hand an error too large for the LQR to
        a planned correction, its `dv_budget_m_s` sets the budget warning.
    seed : int
        Seed of the random streams (GPS noise, outages, thrust errors).
    progress : callable, optional
        `progress(k, n, name)`, called before each phase.
    planner : callable, optional
        Replaces the maneuver planner: `(config, chief, deputy, target, method,
        duration_s=, deputy_mass_kg=, axis_eci=) -> plan` with `.burns`, `.duration_s` and
        `.to_phase()` (e.g. to reuse plans optimized once).
    midcourse : bool
        Allow the mid-course re-plan of optimized transfers (each phase's
        `midcourse_correction` too).

    Returns
    -------
    MissionResult
        The per-phase rows, the records, the total dV [m/s], propellant [kg] and timings.

    Raises
    ------
    SimulationStopped
        A run that could not go on; `.partial` holds the records and rows so far.

    Examples
    --------
    >>> import formflight as ff
    >>> r = run_mission(ff.load("canx45"), seed=0)  # doctest: +SKIP
    """
    from formflight.runners.fiona_runner import fiona_config, lqr_gain_of

    # The planner's settings (timing, thruster, onboard model) until it reads the core's.
    config = fiona_config(scenario, seed)
    if planner is None:
        from formflight.maneuvers import plan_reconfiguration as planner
    period = config.period_s
    handoff = scenario.handoff.options()
    sim = _core.mission_simulation(json.dumps(scenario.to_core()), int(seed), 0, lqr_gain_of(scenario))
    rows: list[dict] = []
    plans: list = []
    warnings: list[str] = []
    t_sim = t_opt = c_sim = c_opt = 0.0
    phases = list(scenario.phases)
    n_phase = len(phases)

    sim_phase_row = []  # summary row of each phase the core flies

    def fly(phase_dict):
        nonlocal t_sim, c_sim
        sim_phase_row.append(len(rows))
        t0, c0 = time.perf_counter(), time.process_time()
        try:
            s = sim.run_phase(phase_dict)
        except SimulationStopped as stop:
            history, firings = sim.records()
            raise stop.with_partial({"history": history, "firings": firings, "phases": rows}) from None
        t_sim += time.perf_counter() - t0
        c_sim += time.process_time() - c0
        return s

    def plan(target, method, duration_s, key, aim_point_correction=True):
        """The phase's plan from the estimates, or its fallback; None: the tank is empty."""
        nonlocal t_opt, c_opt
        t0, c0 = time.perf_counter(), time.process_time()
        chief, deputy = sim.estimate()
        # Only a switched-off correction is passed on: a custom planner need not know the option.
        options = {} if aim_point_correction or method != "optimized" else {"aim_corrections": 0}
        kw = dict(duration_s=duration_s, deputy_mass_kg=float(sim.mass_kg()), axis_eci=sim.axis_eci())
        try:
            p = planner(config, chief, deputy, target, method, **kw, **options)
        except ValueError as exc:
            # Whether burns fit the window shows only from the states reached.
            try:
                p = fallback_plan(planner, config, chief, deputy, target, kw, key, scenario.thruster.thrust_n, exc,
                                  warnings)
            except ValueError as last:
                t_s = float(sim.t_s())
                history, firings = sim.records()
                raise SimulationStopped(f"no transfer fits at t = {t_s:.1f} s: {last}", t_s=t_s,
                                        reason="no transfer fits",
                                        partial={"history": history, "firings": firings, "phases": rows}) from last
        t_opt += time.perf_counter() - t0
        c_opt += time.process_time() - c0
        if p is not None:
            plans.append(p)
        return p

    def fly_plan(p, duration_s):
        return fly(dict(kind="coast", duration_s=float(duration_s)) if p is None else p.to_phase())

    def maneuver(name, kind, target, method, phase, key, orbits_extra=0.0):
        dur = math.ceil(phase.transfer_orbits * period / config.gnc_period_s) * config.gnc_period_s
        aim = getattr(phase, "aim_point_correction", True)
        p = plan(target, method, dur, key, aim_point_correction=aim)
        use_mc = midcourse and getattr(phase, "midcourse_correction", True) and p is not None and p.method == "optimized"
        t_mc = _midcourse_time(p, config.gnc_period_s) if use_mc else None
        if t_mc is None:
            s = fly_plan(p, dur)
            dv, start, end = s["dv_m_s"], s["start_s"], s["end_s"]
        else:
            # Fly to the mid-course point, then re-plan the rest from the estimates: the
            # first burn's execution errors are corrected before they grow into metres.
            first = dict(kind="maneuver", duration_s=float(t_mc),
                         burns=[b for b in p.to_phase()["burns"] if b["start_s"] + b["duration_s"] <= t_mc])
            s1 = fly(first)
            p2 = plan(target, method, p.duration_s - t_mc, key, aim_point_correction=aim)
            s2 = fly_plan(p2, p.duration_s - t_mc)
            dv, start, end = s1["dv_m_s"] + s2["dv_m_s"], s1["start_s"], s2["end_s"]
        pos, vel = _arrival_error(sim, target, config)
        orbits = (end - start) / period + orbits_extra
        rows.append(_row(name, kind, orbits, dv, overshoot=pos, overshoot_vel=vel))
        if pos > phase.max_overshoot_m:
            warnings.append(f"{name}: arrival position error {pos:.2f} m exceeds max_overshoot_m = {phase.max_overshoot_m:g} m")

    for k, p in enumerate(phases):
        if progress is not None:
            progress(k, n_phase, getattr(p, "name", ""))
        if isinstance(p, SeparationPhase):
            # Deputy backward along-track (lower, faster orbit): it drifts ahead of the chief;
            # its normal part toward -z, and a spring direction error toward +x.
            _, dep = separation_impulses(p.dv_each_m_s, p.along_track_m_s, p.radial_tilt_deg)
            dep[2] = -dep[2]
            fly(dict(kind="separation", dv_chief_hill_m_s=[float(v) for v in -dep],
                     dv_deputy_hill_m_s=[float(v) for v in dep],
                     tip_off_rate_body_rad_s=[math.radians(float(v)) for v in p.tip_off_rate_deg_s]))
            coast = math.ceil(p.coast_orbits * period / config.record_period_s) * config.record_period_s
            fly(dict(kind="coast", duration_s=coast))
            maneuver(p.name, "separation", _next_formation(phases, k).spec(), _method(p), p, f"phases.{k}",
                     orbits_extra=coast / period)
        elif isinstance(p, FormationPhase):
            duration = math.ceil(p.orbits * period / config.record_period_s) * config.record_period_s
            settle_s = p.settle_orbits * period
            # A mission that begins in a formation starts on its reference unless deputy.initial says where.
            on_reference = k == 0 and scenario.deputy.initial is None
            if handoff is None:
                s = fly(formation_phase(p.formation.spec(), config.e, duration, settle_s, on_reference))
            else:
                from formflight.fiona.handoff import fly_supervised_formation

                s = fly_supervised_formation(sim, config, p.formation.spec(), duration, settle_s, fly=fly,
                                             start_on_reference=on_reference, **handoff).as_dict()
                warnings.extend(f"{p.name}: station keeping handed a {h['saturation_ratio']:.1f}x saturated error "
                                f"to a planned correction at t = {h['t_s']:.0f} s ({h['dv_m_s']:.4f} m/s)"
                                + ("" if h["unreachable_miss_m"] is None else
                                   f"; the reference was out of reach within handoff.max_transfer_orbits, flown to "
                                   f"the nearest reachable state ({h['unreachable_miss_m']:.1f} m off)")
                                for h in s["handoffs"])
            # settle_orbits leave the statistics; a phase with no sample after them has none (None, not NaN).
            settled = math.isfinite(s["rms_tracking_error_m"])
            rows.append(_row(p.name, "formation", p.orbits, s["dv_m_s"], s["rms_tracking_error_m"] if settled else None,
                             s["max_tracking_error_m"] if settled else None, settle_orbits=p.settle_orbits))
        elif isinstance(p, ReconfigurationPhase):
            b = _next_formation(phases, k)
            prev = phases[k - 1]
            a = prev.formation if isinstance(prev, FormationPhase) else b
            name = p.name or f"{a.kind.upper()} -> {b.kind.upper()}"
            maneuver(name, "reconfiguration", b.spec(), _method(p), p, f"phases.{k}")
    history, firings = sim.records()
    # The summary row each record belongs to (a separation spans three core phases).
    lookup = np.asarray(sim_phase_row, dtype=float)
    history["phase_row"] = lookup[history["phase_index"].astype(int)]
    firings["phase_row"] = lookup[firings["phase_index"].astype(int)]
    budget = dv_budget_from_propellant(config) if scenario.dv_budget_m_s is None else float(scenario.dv_budget_m_s)
    total = float(sim.dv_m_s())
    if total > budget:
        warnings.append(f"total dV {total:.3f} m/s exceeds the dV budget {budget:.3f} m/s")
    if float(sim.mass_kg()) <= config.wet_mass_kg - config.propellant_kg + 1e-9:
        warnings.append("the deputy ran out of propellant: thrusting stopped before the mission ended")
    wheel_peak = sim.wheel_momentum_peak_n_m_s()
    wheel_max = scenario.attitude.dynamics.wheel_momentum_max_n_m_s
    if wheel_peak is not None and wheel_peak >= (1.0 - 1e-6) * wheel_max:
        warnings.append(f"a reaction wheel saturated ({wheel_max:g} N m s, "
                        "attitude.dynamics.wheel_momentum_max_n_m_s): more momentum than the wheels hold came "
                        "into the body (the separation's tip_off_rate_deg_s, the thruster.nozzles torque)")
    return MissionResult(scenario=scenario, seed=int(seed), config=config, phases=rows, history=history, firings=firings,
                         total_dv_m_s=total, propellant_used_kg=config.wet_mass_kg - float(sim.mass_kg()),
                         dv_budget_m_s=budget, wall_time_s=t_sim, optimization_time_s=t_opt, plans=plans,
                         warnings=warnings, simulation_cpu_s=c_sim, optimization_cpu_s=c_opt,
                         wheel_momentum_peak_n_m_s=wheel_peak)
