"""Runners of `kind = "station_keeping"` and `kind = "mission"`: scenario models to FIONA
settings, the run, and its files (histories, ephemerides for OEM export, figures,
report)."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import cast

import numpy as np

from formflight import Gravity, _core
from formflight.errors import InputError, SimulationStopped
from formflight.fiona.handoff import fly_supervised_formation
from formflight.fiona.lqr import paper_gain
from formflight.fiona.settings import FionaConfig
from formflight.io.results import write_ephemerides
from formflight.io.tables import write_table
from formflight.runners import Result, figures_wanted, register, report_progress
from formflight.runners.chief_start import chief_start
from formflight.scenario import station_keeping as sk
from formflight.scenario.chief_sources import source_of
from formflight.scenario.common import EARTH_MU_M3_S2

_CHIEF = [f"chief_{q}_eci_{a}_{u}" for q, u in (("pos", "m"), ("vel", "m_s")) for a in "xyz"]
_DEPUTY = [c.replace("chief_", "deputy_") for c in _CHIEF]


def fiona_config(sc: sk.SpacecraftScenario, seed: int, run: int = 0) -> FionaConfig:
    """The FIONA settings a station-keeping or mission scenario describes: what the
    planner and the figures read (the simulation itself is built by the core from
    `to_core()`).

    The chief's elements are those of `chief_start` (whatever source gave them), its
    altitude taken above 6378136.3 m; the onboard gravity degree is the truth's
    (``dynamics.gravity_degree``); the thrust window is the PWM period less the attitude
    horizon; the record period defaults to the GNC period. The LQR's overall Q factor
    stays 1 (the scenario has only the position, velocity and R factors).

    Parameters
    ----------
    sc : StationKeepingScenario or MissionScenario
        The scenario.
    seed : int
        Seed of the random streams.
    run : int
        The run's index in a campaign.

    Returns
    -------
    FionaConfig
        The settings.

    Raises
    ------
    ValueError
        Settings that fail `FionaConfig`'s checks.

    Examples
    --------
    >>> import formflight as ff
    >>> fiona_config(ff.load("sk_pco100"), 0).thrust_window_s
    15.0
    """
    d, t, g, a = sc.dynamics, sc.thruster, sc.gnc, sc.attitude
    o = chief_start(sc, Gravity.egm2008(d.gravity_degree))
    altitude = o.a_m - 6378136.3
    q_pos, q_vel = sc.lqr.q_pos_scale, sc.lqr.q_vel_scale
    return FionaConfig(
        altitude_m=altitude, e=o.e, inc_deg=o.inc_deg, raan_deg=o.raan_deg, argp_deg=o.argp_deg, nu_deg=o.nu_deg,
        gravity_degree=d.gravity_degree, onboard_gravity_degree=d.gravity_degree,
        drag_ballistic_coeff_kg_m2=d.ballistic_coeff_kg_m2 if d.drag else None,
        step_s=d.step_s, gnc_period_s=g.gnc_period_s, pwm_period_s=g.pwm_period_s,
        thrust_window_s=g.pwm_period_s - a.horizon_s, record_period_s=g.record_period_s or g.gnc_period_s,
        thrust_n=t.thrust_n, isp_s=t.isp_s, wet_mass_kg=sc.deputy.wet_mass_kg, propellant_kg=t.propellant_kg,
        min_on_time_s=t.min_on_time_s, thrust_magnitude_sigma=t.magnitude_error_sigma_frac,
        thrust_direction_sigma_deg=t.direction_error_sigma_deg, slew_rate_deg_s=a.slew_rate_deg_s,
        firing_tolerance_deg=a.firing_tolerance_deg,
        attitude_prediction=a.prediction, lqr_q_pos_scale=q_pos, lqr_q_vel_scale=q_vel, lqr_r_scale=sc.lqr.r_scale,
        seed=int(seed), run=int(run), truth=truth_dict(sc, o.a_m))


def truth_dict(sc: sk.SpacecraftScenario, a_m: float | None = None) -> dict | None:
    """The `[truth]` table for the core with the run's place in time: the scenario epoch,
    and the run length the Earth orientation and ephemerides are tabulated over.

    Parameters
    ----------
    sc : StationKeepingScenario or MissionScenario
        The scenario.
    a_m : float, optional
        The chief's semi-major axis at the start [m] (a TLE, state or OEM chief's
        osculating one); default the elements' (`chief.semi_major_axis_m()`).

    Returns
    -------
    dict or None
        `Truth.core_dict()` with ``epoch``, ``time_scale``, ``eop_file`` and
        ``duration_s``: (orbits + 1) Keplerian periods of the chief (mu
        3.986004415e14 m^3/s^2) [s], the orbits of a mission being every phase's, the
        separation's coast included; None without a ``[truth]`` table.

    Examples
    --------
    >>> import formflight as ff
    >>> truth_dict(ff.load("sk_pco100")) is None
    True
    """
    if sc.truth is None:
        return None
    a = sc.chief.semi_major_axis_m() if a_m is None else float(a_m)
    period = 2 * math.pi * math.sqrt(a ** 3 / 3.986004415e14)
    if isinstance(sc, sk.StationKeepingScenario):
        orbits = float(sc.orbits)
    else:
        # The separation's coast too: the run lasts every phase.
        mission = cast(sk.MissionScenario, sc)
        orbits = mission.total_orbits() + sum(getattr(p, "coast_orbits", 0.0) for p in mission.phases)
    return {**sc.truth.core_dict(), "epoch": sc.epoch, "time_scale": sc.time_scale,
            "eop_file": sc.eop_file, "duration_s": (float(orbits) + 1.0) * period}


def _ephemerides(out: Path, history: dict) -> None:
    t = history["t_s"]
    chief = np.column_stack([history[c] for c in _CHIEF])
    deputy = np.column_stack([history[c] for c in _DEPUTY])
    write_ephemerides(out, t, {"chief": chief, "deputy": deputy})


def _chief_elements(sc: sk.SpacecraftScenario) -> tuple[float, float]:
    """(semi-major axis [m], eccentricity [-]) of the chief at the start: its elements, or
    the osculating ones of the state its source gives (as the core computes them)."""
    if source_of(sc.chief) is None:
        return sc.chief.semi_major_axis_m(), sc.chief.e
    o = chief_start(sc, Gravity.egm2008(sc.dynamics.gravity_degree))
    return o.a_m, o.e


def lqr_gain_of(sc: sk.SpacecraftScenario) -> list[float]:
    """The LQR gain of the scenario's `[lqr]` weights at the chief's mean motion.

    Parameters
    ----------
    sc : StationKeepingScenario or MissionScenario
        The scenario; its chief gives the mean motion n = sqrt(mu / a^3) [rad/s].

    Returns
    -------
    list of float, length 18
        The (3, 6) gain, row-major, from the Hill relative state [m, m/s] to the commanded
        acceleration [m/s^2].

    Examples
    --------
    >>> import formflight as ff
    >>> len(lqr_gain_of(ff.load("sk_pco100")))
    18
    """
    q = sc.lqr
    a_m, _ = _chief_elements(sc)
    n = sc.chief.mean_motion_rad_s() if source_of(sc.chief) is None else math.sqrt(EARTH_MU_M3_S2 / a_m**3)
    k = paper_gain(n, 1.0, q.r_scale, q.q_pos_scale, q.q_vel_scale)
    return [float(v) for v in k.reshape(-1)]


def compute_station_keeping(sc: sk.StationKeepingScenario, seed: int, run: int = 0) -> Result:
    """Fly a station-keeping scenario in memory.

    The core builds the simulation from the scenario's `to_core()` (its truth world, the
    chief from its elements or its source's GCRF state, the hand-off ratio); with
    `[handoff]` enabled the sequencer of `formflight.fiona.handoff` plans the corrections
    between its phases.

    Parameters
    ----------
    sc : StationKeepingScenario
        The scenario.
    seed, run : int
        Random streams: the campaign seed and the run's index in it.

    Returns
    -------
    Result
        The summary (dV [m/s], tracking errors [m], propellant [kg], ...), the history and
        firing tables, and the phase summary in `details`.

    Raises
    ------
    SimulationStopped
        A run that could not go on (a spacecraft below the surface, a correction the
        thruster cannot make), with the records up to the stop in `.partial`.
    """
    report_progress(0, 1, f"{sc.orbits} orbits of station keeping")
    sim, phase_json = _core.station_keeping_simulation(json.dumps(sc.to_core()), int(seed), int(run), lqr_gain_of(sc))
    phase = json.loads(phase_json)
    options = sc.handoff.options()
    try:
        if options is None:
            s = sim.run_phase(phase)
        else:
            s = _fly_with_handoffs(sc, sim, phase, seed, run, options)
    except SimulationStopped as exc:
        raise exc.with_partial(_partial(sim, {})) from None
    except InputError:
        raise
    except ValueError as exc:
        # A correction the planner found no way to make: the run stops there.
        raise _stopped(str(exc), _partial(sim, {})) from exc
    history, firings = sim.records()
    report_progress(1, 1, "writing results")
    _, chief_e = _chief_elements(sc)
    summary = {
        "formation": sc.formation.kind, "separation_m": sc.formation.separation_m,
        "reference": sc.formation.resolved_reference(chief_e), "orbits": sc.orbits,
        "navigation": sc.navigation.mode, "dv_m_s": s["dv_m_s"], "dv_per_orbit_m_s": s["dv_m_s"] / sc.orbits,
        "rms_tracking_error_m": s["rms_tracking_error_m"], "max_tracking_error_m": s["max_tracking_error_m"],
        "propellant_used_kg": s["propellant_kg"], "on_time_s": s["on_time_s"], "firings": s["firings"],
        # A count, so every run of a campaign has the same figures; the hand-offs
        # themselves are in the result's details.
        "handoffs": len(s.get("handoffs", [])),
        # The report written beside the run names its seed (run_scenario adds the rest).
        "seed": int(seed),
    }
    return Result("station_keeping", summary, history, firings, details=s)


def _fly_with_handoffs(sc: sk.StationKeepingScenario, sim, phase: dict, seed: int, run: int, options: dict) -> dict:
    """The configuration's phase flown by the hand-off sequencer; its summary with the
    propellant and on-time of the whole run."""
    # The planner reads its settings (thruster, timing, onboard model) from the FIONA
    # settings of the same scenario; the simulation is the core configuration's.
    planning = fiona_config(sc, seed, run)
    s = fly_supervised_formation(sim, planning, sc.formation.spec(), phase["duration_s"], phase["settle_s"],
                                 start_on_reference=phase["start_on_reference"], **options).as_dict()
    _, firings = sim.records()
    s["propellant_kg"] = sc.deputy.wet_mass_kg - float(sim.mass_kg())
    s["on_time_s"] = float(np.sum(firings.get("on_time_s", [])))
    return s


def _partial(sim, summary: dict) -> dict:
    """What a stopped run keeps: its records up to the stop."""
    history, firings = sim.records()
    return {"history": history, "firings": firings, "summary": summary}


def _stopped(message: str, partial: dict) -> SimulationStopped:
    """The typed stop of a run whose core error came back as its message (the core's
    `FfError` text: "<body> below the surface at t = T s: ...", "<body> re-entered at t = T s: ...",
    "<body> left every bound Earth orbit at t = T s: ..." or "numerical blow-up at t = T s")."""
    m = re.match(r"(?:(\w+ (?:below the surface|re-entered|left every bound Earth orbit))|numerical blow-up)"
                 r" at t = ([-+0-9.eE]+) s", message)
    if m is None:
        return SimulationStopped(message, partial=partial)
    reason = m.group(1) or "non-finite state"
    return SimulationStopped(message, t_s=float(m.group(2)), reason=reason, partial=partial)


def write_station_keeping(sc: sk.StationKeepingScenario, r: Result, out: Path) -> None:
    """Write a station-keeping run's files: ``history.parquet``, ``firings.parquet``, the
    chief and deputy ECI ephemerides and ``report.html``; inside a campaign run only
    ``history.parquet`` with ``t_s`` and ``tracking_error_m``.

    Parameters
    ----------
    sc : StationKeepingScenario
        The scenario (for the report).
    r : Result
        The run (`compute_station_keeping`).
    out : pathlib.Path
        The directory (existing).

    Examples
    --------
    >>> write_station_keeping(sc, compute_station_keeping(sc, 0), Path("out"))  # doctest: +SKIP
    """
    if figures_wanted():
        write_table(out / "history.parquet", r.history, metadata={"frames": "eci, hill (chief's: x radial, z normal)"})
        write_table(out / "firings.parquet", r.firings)
        _ephemerides(out, r.history)
        from formflight.report.html_report import write_report

        write_report(out / "report.html", r.summary, {}, r.history, firings=r.firings, scenario=sc)
    else:
        # A campaign run keeps only its envelope column.
        write_table(out / "history.parquet", {k: r.history[k] for k in ("t_s", "tracking_error_m")})


def compute_mission(sc: sk.MissionScenario, seed: int) -> Result:
    """Fly a mission scenario in memory (`formflight.mission.run_mission`).

    Parameters
    ----------
    sc : MissionScenario
        The scenario.
    seed : int
        Seed of the random streams.

    Returns
    -------
    Result
        The summary (`MissionResult.summary`), the history and firing tables, and the
        `MissionResult` in `details`.

    Raises
    ------
    SimulationStopped
        A run that could not go on; a transfer the planner could not fit names the
        phase's ``transfer_orbits`` key and what would help.

    Examples
    --------
    >>> import formflight as ff
    >>> r = compute_mission(ff.load("canx45"), 0)  # doctest: +SKIP
    """
    from formflight.mission import run_mission

    current = [0]

    def progress(k, total, name):
        current[0] = k
        report_progress(k, total + 1, name)

    try:
        r = run_mission(sc, seed, progress=progress)
    except SimulationStopped as stop:
        # A transfer the planner cannot fit (burns longer than the window): name the file's key.
        ph = sc.phases[current[0]]
        if stop.reason != "no transfer fits" or not isinstance(ph, (sk.ReconfigurationPhase, sk.SeparationPhase)):
            raise
        raise SimulationStopped(
            f"phases.{current[0]}.transfer_orbits = {ph.transfer_orbits!r}: the planner found no burns that fit "
            f"this transfer at thruster.thrust_n = {sc.thruster.thrust_n:g} N at t = {stop.t_s:.1f} s "
            f"({str(stop).split(': ', 1)[-1]}); allowed: a longer transfer, a stronger thruster or a smaller change "
            "of formation", t_s=stop.t_s, reason=f"phases.{current[0]}: no transfer fits", partial=stop.partial) from None
    return Result("mission", r.summary(), r.history, r.firings, details=r)


def write_mission(sc: sk.MissionScenario, r: Result, out: Path) -> None:
    """Write a mission run's files (`formflight.mission.outputs.write_mission_outputs`)
    and the chief and deputy ECI ephemerides; inside a campaign run only
    ``history.parquet`` with ``t_s`` and ``tracking_error_m``, and the ephemerides.

    Parameters
    ----------
    sc : MissionScenario
        The scenario.
    r : Result
        The run (`compute_mission`).
    out : pathlib.Path
        The directory (existing).

    Examples
    --------
    >>> write_mission(sc, compute_mission(sc, 0), Path("out"))  # doctest: +SKIP
    """
    from formflight.mission.outputs import write_mission_outputs

    n = len(sc.phases)
    report_progress(n, n + 1, "figures and report")
    if figures_wanted():
        write_mission_outputs(r.details, out, scenario=sc)
    else:
        write_table(out / "history.parquet", {k: r.history[k] for k in ("t_s", "tracking_error_m")})
    _ephemerides(out, r.history)
    report_progress(n + 1, n + 1, "done")


def _print_mission(summary: dict) -> None:
    from formflight.mission.table import print_table

    print_table(summary)


register("station_keeping", compute=compute_station_keeping, write=write_station_keeping,
         envelope_file="history.parquet", envelope_column="tracking_error_m")
register("mission", compute=compute_mission, write=write_mission, envelope_file="history.parquet",
         envelope_column="tracking_error_m", printer=_print_mission)


def run_station_keeping_scenario(sc: sk.StationKeepingScenario, out_dir: Path, seed: int) -> dict:
    """Fly a station-keeping scenario and write its files into `out_dir`
    (`compute_station_keeping`, then `write_station_keeping`).

    Parameters
    ----------
    sc : StationKeepingScenario
        The scenario.
    out_dir : pathlib.Path
        The directory (existing).
    seed : int
        Seed of the random streams.

    Returns
    -------
    dict
        The summary.

    Examples
    --------
    >>> run_station_keeping_scenario(sc, Path("out"), 0)  # doctest: +SKIP
    """
    r = compute_station_keeping(sc, seed)
    write_station_keeping(sc, r, Path(out_dir))
    return r.summary


def run_mission_scenario(sc: sk.MissionScenario, out_dir: Path, seed: int) -> dict:
    """Fly a mission scenario and write its files into `out_dir` (`compute_mission`, then
    `write_mission`).

    Parameters
    ----------
    sc : MissionScenario
        The scenario.
    out_dir : pathlib.Path
        The directory (existing).
    seed : int
        Seed of the random streams.

    Returns
    -------
    dict
        The summary.

    Examples
    --------
    >>> run_mission_scenario(sc, Path("out"), 0)  # doctest: +SKIP
    """
    r = compute_mission(sc, seed)
    write_mission(sc, r, Path(out_dir))
    return r.summary
