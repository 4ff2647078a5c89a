"""What a mission run is to be read against: the conditions it flew (the choices where
formflight and the paper differ) and the mission requirements, pass or fail (Eyer et al.
2010, sections 1-2: sub-metre control, relative navigation to 10 cm, 14.22 m/s of dV)."""

from __future__ import annotations

import math

import numpy as np

from formflight.scenario.common import EARTH_RADIUS_M
from formflight.scenario.station_keeping import (
    FormationPhase,
    MissionScenario,
    ReconfigurationPhase,
    SeparationPhase,
)

# The mission requirements (paper, sections 1-2 and 9).
CONTROL_REQUIREMENT_M = 1.0
RELATIVE_NAVIGATION_REQUIREMENT_M = 0.10
DV_BUDGET_REQUIREMENT_M_S = 14.22


def _switches(values: list[bool]) -> str:
    """"on", "off" or "mixed" for one switch over the maneuvers."""
    if not values:
        return "-"
    return "on" if all(values) else "off" if not any(values) else "mixed"


def _truth_model(scenario: MissionScenario) -> str:
    truth = getattr(scenario, "truth", None)
    onboard = f"J2..J{scenario.dynamics.gravity_degree} zonal"
    if truth is None:
        return f"{onboard}, the same as the onboard model"
    forces = [f"EGM2008 {truth.gravity_degree}x{truth.gravity_order}"]
    forces += [name for name, on in (("Sun", truth.sun), ("Moon", truth.moon), ("SRP", truth.srp)) if on]
    if truth.drag != "none":
        forces.append(f"drag ({truth.drag})")
    return f"{', '.join(forces)}; onboard {onboard}"


def _gps_outages(scenario: MissionScenario) -> str:
    nav = scenario.navigation
    g = nav.gps
    if nav.mode == "perfect" or not g.outages:
        return "none"
    if g.outage_model == "geometry":
        return f"geometry (deputy antenna > {g.antenna_mask_deg:g} deg off the zenith, warm start {g.warm_start_s:g} s)"
    if g.outage_model == "slews":
        return f"slews (every slew > {g.slew_threshold_deg:g} deg, warm start {g.warm_start_s:g} s)"
    return (f"random ({g.outages_per_orbit_min}-{g.outages_per_orbit_max} per orbit, "
            f"{g.outage_duration_min_s:g}-{g.outage_duration_max_s:g} s, warm start {g.warm_start_s:g} s)")


def mission_conditions(scenario: MissionScenario, config=None) -> dict:
    """The conditions a mission ran under, where formflight's choices and the paper's differ.

    Parameters
    ----------
    scenario : MissionScenario
        The scenario run.
    config : FionaConfig, optional
        The resolved settings of the run (`MissionResult.config`): the chief's elements
        whatever gave them (elements, TLE, state); by default the scenario's own
        ``chief.altitude_m``/``a_m`` and ``chief.e``.

    Returns
    -------
    dict
        ``chief_e`` (osculating eccentricity at the start [-]), ``perigee_altitude_m`` and
        ``apogee_altitude_m`` [m], ``reference`` (formation name to the reference rule and
        the model it resolves to), ``midcourse_correction`` and ``aim_point_correction``
        ("on", "off" or "mixed" over the maneuvers), ``statistics_window`` (formation name
        to the orbits left out at its start), ``handoff`` ("on" or "off": errors too large
        for the LQR handed to a planned correction), ``truth_model`` and ``gps_outages``
        (text: the outage model and its settings).

    Examples
    --------
    >>> import formflight as ff
    >>> mission_conditions(ff.load("canx45_paper"))["aim_point_correction"]
    'off'
    """
    if config is not None:
        e, a = float(config.e), EARTH_RADIUS_M + float(config.altitude_m)
    else:
        e, a = float(scenario.chief.e), float(scenario.chief.semi_major_axis_m())
    forms = [p for p in scenario.phases if isinstance(p, FormationPhase)]
    maneuvers = [p for p in scenario.phases if isinstance(p, (SeparationPhase, ReconfigurationPhase)) and p.optimize]
    return {
        "chief_e": e,
        "perigee_altitude_m": a * (1 - e) - EARTH_RADIUS_M,
        "apogee_altitude_m": a * (1 + e) - EARTH_RADIUS_M,
        "reference": {p.name: f"{p.formation.reference} ({p.formation.resolved_reference(e)})" for p in forms},
        "midcourse_correction": _switches([p.midcourse_correction for p in maneuvers]),
        "aim_point_correction": _switches([p.aim_point_correction for p in maneuvers]),
        "statistics_window": {p.name: ("all orbits" if p.settle_orbits == 0 else f"after the first {p.settle_orbits:g} orbit(s)")
                              for p in forms},
        "handoff": "on" if scenario.handoff.enabled else "off",
        "truth_model": _truth_model(scenario),
        "gps_outages": _gps_outages(scenario),
    }


def requirement_caveats(conditions: dict) -> list[str]:
    """What the pass/fail marks do not cover under these conditions.

    Parameters
    ----------
    conditions : dict
        ``summary["conditions"]`` (`mission_conditions`).

    Returns
    -------
    list of str
        One sentence per caveat; empty when none applies.
    """
    out = []
    if "same as the onboard model" in conditions.get("truth_model", ""):
        out.append("The truth is the onboard model: the navigation error holds no model error, so the "
                   "10 cm verdict is for a filter that knows the forces exactly.")
    return out


def relative_navigation_rms_m(history: dict) -> float | None:
    """RMS 3D relative position estimation error of the filter (estimate minus truth,
    deputy minus chief) over every record with a finite error [m]; None without a filter.

    Parameters
    ----------
    history : dict of str to numpy.ndarray
        The run's time history with ``est_err_rel_pos_eci_{x,y,z}_m`` [m] and
        ``est_sigma_rel_pos_eci_{x,y,z}_m`` [m] (no positive sigma: no filter ran).

    Returns
    -------
    float or None
        The RMS [m].
    """
    from formflight.report.review_data import navigation_stats

    st = navigation_stats(history)
    if st is None or st.samples == 0:
        return None
    return float(math.sqrt(sum(v ** 2 for v in st.rms_err_m.values())))


def mission_requirements(phases: list[dict], total_dv_m_s: float, history: dict) -> list[dict]:
    """The mission requirements, each with its measured value and pass/fail.

    Parameters
    ----------
    phases : list of dict
        The per-phase rows of the run (``summary["phases"]``).
    total_dv_m_s : float
        The deputy's total dV [m/s].
    history : dict of str to numpy.ndarray
        The run's time history (for the navigation error).

    Returns
    -------
    list of dict
        ``requirement``, ``limit`` (text), ``measured`` (value or None), ``unit`` and
        ``passed`` (True, False, or None when not measured).
    """
    rms = [p["rms_tracking_error_m"] for p in phases if p["kind"] == "formation" and p["rms_tracking_error_m"] is not None]
    worst = max(rms) if rms else None
    nav = relative_navigation_rms_m(history)

    def row(req, limit, measured, unit, bound):
        passed = None if measured is None or not np.isfinite(measured) else bool(measured < bound)
        return dict(requirement=req, limit=limit, measured=measured, unit=unit, passed=passed)

    return [
        row("control: worst formation RMS tracking error", f"< {CONTROL_REQUIREMENT_M:g} m", worst, "m",
            CONTROL_REQUIREMENT_M),
        row("relative navigation: RMS 3D relative position estimation error", f"< {RELATIVE_NAVIGATION_REQUIREMENT_M:g} m",
            nav, "m", RELATIVE_NAVIGATION_REQUIREMENT_M),
        row("propellant: total dV within the budget", f"< {DV_BUDGET_REQUIREMENT_M_S:g} m/s", float(total_dv_m_s), "m/s",
            DV_BUDGET_REQUIREMENT_M_S),
    ]
