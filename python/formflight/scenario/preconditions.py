"""What a run needs of its inputs beyond each key's own range: memory and step count within
the core's limits, every spacecraft starting outside the Earth on a closed orbit, frames that
exist (docs/models/resource_limits.md; the epoch's own checks are in scenario/epoch.py). Each
problem names the file's key."""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np

from formflight.scenario.common import (
    EARTH_MU_M3_S2,
    EARTH_RADIUS_M,
    MIN_PERIGEE_ALTITUDE_M,
    ChiefOrbit,
    Problem,
    RelativeState,
)

# The core's limits (crates/formflight-core/src/limits.rs): the largest buffer one run holds,
# and the most integration steps of one run. tests/test_resource_limits.py checks that the
# core refuses at the same place.
MAX_BUFFER_BYTES = 1 << 30
MAX_STEPS = 1e9
# Columns of the station-keeping/mission history (HistoryRow in formation_history.rs), f64 each.
FORMATION_HISTORY_COLUMNS = 75
# Columns of its firing log (FiringRow in formation_history.rs).
FIRING_COLUMNS = 9


# The core's stop rule (crates/formflight-core/src/stop_rule.rs): with drag on, a run stops
# when a spacecraft falls below this altitude (re-entered).
REENTRY_ALTITUDE_M = 100e3
# Density at the re-entry altitude (Vallado Table 8-4, the [dynamics] atmosphere) [kg/m^3].
DENSITY_AT_REENTRY_KG_M3 = 5.297e-7
# Classical RK4 is stable for h * lambda on the negative real axis down to -2.785.
RK4_STABILITY_LIMIT = 2.785
EARTH_ROTATION_RATE_RAD_S = 7.292115e-5


def _gib(b: float) -> str:
    return f"{b / 2**30:.3g} GiB"


def steps_problem(key: str, value: float, steps: float, what: str) -> Iterator[Problem]:
    """A run that would take more integration steps than allowed.

    Parameters
    ----------
    key : str
        The key to change.
    value : float
        Its value.
    steps : float
        Integration steps the run needs.
    what : str
        What needs them, for the message.

    Yields
    ------
    Problem
        When `steps` exceeds the limit (1e9).
    """
    if not steps <= MAX_STEPS:
        yield Problem(key, value, f"a step giving at most {MAX_STEPS:.0e} integration steps per run "
                                  f"({what} needs {steps:.3g})")


def rows_problem(key: str, value, rows: float, row_bytes: float, what: str, hint: str) -> Iterator[Problem]:
    """A run whose history would not fit in memory.

    Parameters
    ----------
    key : str
        The key to change.
    value : object
        Its value.
    rows : float
        Rows the history would hold.
    row_bytes : float
        Bytes per row [B].
    what : str
        What makes the rows, for the message.
    hint : str
        How to fix it, for the message.

    Yields
    ------
    Problem
        When rows x row_bytes exceeds the limit (1 GiB).
    """
    need = rows * row_bytes
    if not need <= MAX_BUFFER_BYTES:
        yield Problem(key, value, f"a run whose history fits in {_gib(MAX_BUFFER_BYTES)} ({what}: {rows:.3g} rows "
                                  f"of {row_bytes:.0f} B = {_gib(need)}); {hint}")


def chief_state(o: ChiefOrbit) -> tuple[np.ndarray, np.ndarray]:
    """Two-body ECI position and velocity of the chief at the epoch.

    Parameters
    ----------
    o : ChiefOrbit
        The chief's osculating elements.

    Returns
    -------
    r : numpy.ndarray
        Position, shape (3,) [m].
    v : numpy.ndarray
        Velocity, shape (3,) [m/s].
    """
    a, e = o.semi_major_axis_m(), o.e
    inc, raan, argp, nu = (math.radians(v) for v in (o.inc_deg, o.raan_deg, o.argp_deg, o.nu_deg))
    p = a * (1 - e * e)
    r_pf = p / (1 + e * math.cos(nu)) * np.array([math.cos(nu), math.sin(nu), 0.0])
    v_pf = math.sqrt(EARTH_MU_M3_S2 / p) * np.array([-math.sin(nu), e + math.cos(nu), 0.0])
    cO, sO, ci, si, cw, sw = math.cos(raan), math.sin(raan), math.cos(inc), math.sin(inc), math.cos(argp), math.sin(argp)
    rot = np.array([[cO * cw - sO * sw * ci, -cO * sw - sO * cw * ci, sO * si],
                    [sO * cw + cO * sw * ci, -sO * sw + cO * cw * ci, -cO * si],
                    [sw * si, cw * si, ci]])
    return rot @ r_pf, rot @ v_pf


def deputy_state(o: ChiefOrbit, rel: RelativeState) -> tuple[np.ndarray, np.ndarray]:
    """ECI position and velocity of a deputy given in the chief's Hill frame.

    The relative velocity is the one seen in the rotating frame (docs/frames.md).

    Parameters
    ----------
    o : ChiefOrbit
        The chief's osculating elements.
    rel : RelativeState
        The deputy's Hill relative state [m, m/s].

    Returns
    -------
    r : numpy.ndarray
        Position, shape (3,) [m].
    v : numpy.ndarray
        Velocity, shape (3,) [m/s].
    """
    rc, vc = chief_state(o)
    h = np.cross(rc, vc)
    x = rc / np.linalg.norm(rc)
    z = h / np.linalg.norm(h)
    eci_from_hill = np.column_stack([x, np.cross(z, x), z])
    omega = h / float(rc @ rc)
    v = rel.vector()
    rho = eci_from_hill @ np.array(v[:3])
    rho_dot = eci_from_hill @ np.array(v[3:])
    return rc + rho, vc + rho_dot + np.cross(omega, rho)


def orbit_problems(key: str, value: float, r: np.ndarray, v: np.ndarray, who: str) -> Iterator[Problem]:
    """A start outside the Earth with margin, on a closed orbit whose perigee clears it.

    Parameters
    ----------
    key : str
        The key to change.
    value : float
        Its value.
    r : numpy.ndarray
        ECI position, shape (3,) [m].
    v : numpy.ndarray
        ECI velocity, shape (3,) [m/s].
    who : str
        The spacecraft, for the message.

    Yields
    ------
    Problem
        A start too low, an open orbit, or a perigee too low.
    """
    rn = float(np.linalg.norm(r))
    alt = rn - EARTH_RADIUS_M
    if alt < MIN_PERIGEE_ALTITUDE_M:
        yield Problem(key, value, f"a start at least {MIN_PERIGEE_ALTITUDE_M:.0f} m above the surface "
                                  f"({who} starts at an altitude of {alt:.0f} m)")
        return
    energy = float(v @ v) / 2 - EARTH_MU_M3_S2 / rn
    if energy >= 0:
        yield Problem(key, value, f"a closed orbit ({who} starts at {float(np.linalg.norm(v)):.0f} m/s, "
                                  f"at or above the escape speed {math.sqrt(2 * EARTH_MU_M3_S2 / rn):.0f} m/s)")
        return
    a = -EARTH_MU_M3_S2 / (2 * energy)
    h = float(np.linalg.norm(np.cross(r, v)))
    e = math.sqrt(max(0.0, 1 - h * h / (EARTH_MU_M3_S2 * a)))
    perigee_alt = a * (1 - e) - EARTH_RADIUS_M
    if perigee_alt < 0:
        yield Problem(key, value, f"an orbit whose perigee is above the surface (the perigee altitude of "
                                  f"{who} is {perigee_alt:.0f} m)")


def drag_step_problems(dynamics) -> Iterator[Problem]:
    """With drag on, RK4 must stay stable down to the re-entry altitude: the drag Jacobian's
    largest eigenvalue rho |v_rel| / B times the step within RK4_STABILITY_LIMIT, at the
    fastest air speed there (circular, retrograde against the rotating atmosphere). Past it
    the step diverges instead of decaying the orbit.

    Parameters
    ----------
    dynamics : Dynamics
        The scenario's `[dynamics]` table (`drag`, `ballistic_coeff_kg_m2` [kg/m^2], `step_s` [s]).

    Yields
    ------
    Problem
        `dynamics.ballistic_coeff_kg_m2` below the stable bound at this step, with the bound.
    """
    if not dynamics.drag:
        return
    yield from _ballistic_problems("dynamics.ballistic_coeff_kg_m2", dynamics.ballistic_coeff_kg_m2, dynamics.step_s)


def _ballistic_problems(key: str, b: float, step_s: float) -> Iterator[Problem]:
    # The RK4 bound of drag_step_problems for one ballistic coefficient under `key`.
    r = EARTH_RADIUS_M + REENTRY_ALTITUDE_M
    v_rel = math.sqrt(EARTH_MU_M3_S2 / r) + EARTH_ROTATION_RATE_RAD_S * r
    b_min = step_s * DENSITY_AT_REENTRY_KG_M3 * v_rel / RK4_STABILITY_LIMIT
    if b < b_min:
        yield Problem(key, b,
                      f">= {b_min:.3g} kg/m^2 at dynamics.step_s = {step_s:g} s: above the re-entry altitude "
                      f"({REENTRY_ALTITUDE_M / 1e3:.0f} km) step_s x rho x |v| / B must stay <= {RK4_STABILITY_LIMIT} "
                      "for RK4 to decay the orbit instead of diverging; or a shorter dynamics.step_s")


def _rel_key(path: str, rel: RelativeState) -> tuple[str, float]:
    # Name the largest position component: the one most likely to be the typo.
    comps = {"rel_pos_hill_x_m": rel.rel_pos_hill_x_m, "rel_pos_hill_y_m": rel.rel_pos_hill_y_m,
             "rel_pos_hill_z_m": rel.rel_pos_hill_z_m}
    k = max(comps, key=lambda c: abs(comps[c]))
    if all(v == 0.0 for v in comps.values()):
        vel = {"rel_vel_hill_x_m_s": rel.rel_vel_hill_x_m_s, "rel_vel_hill_y_m_s": rel.rel_vel_hill_y_m_s,
               "rel_vel_hill_z_m_s": rel.rel_vel_hill_z_m_s}
        k = max(vel, key=lambda c: abs(vel[c]))
        return f"{path}.{k}", vel[k]
    return f"{path}.{k}", comps[k]


def propagation_problems(sc) -> Iterator[Problem]:
    """What a propagation scenario's run needs: every start on a closed orbit, a bounded number of steps and memory.

    Parameters
    ----------
    sc : ScenarioBase
        The scenario, its keys each valid.

    Yields
    ------
    Problem
        Each rule broken, under the key to change.
    """
    period = sc.chief.period_s()
    duration = sc.orbits * period
    for i, d in enumerate(sc.deputies):
        key, value = _rel_key(f"deputies.{i}", d)
        yield from orbit_problems(key, value, *deputy_state(sc.chief, d), f"deputy {d.name!r}")
    if sc.integrator == "rk4":
        yield from drag_step_problems(sc.dynamics)
        yield from steps_problem("dynamics.step_s", sc.dynamics.step_s, duration / sc.dynamics.step_s,
                                 f"orbits = {sc.orbits} at this step")
    n_sc = 1 + len(sc.deputies)
    # Python holds the ephemerides (time + 6 per spacecraft) and the relative states (6 per deputy).
    row = 8 * (1 + 6 * n_sc + 6 * len(sc.deputies))
    yield from rows_problem("output_step_s", sc.output_step_s, duration / sc.output_step_s + 1, row,
                            f"orbits = {sc.orbits}", "lengthen output_step_s or propagate fewer orbits")


def _formation_run_problems(sc, orbits: float, orbits_key: str, orbits_value) -> Iterator[Problem]:
    duration = orbits * sc.chief.period_s()
    yield from drag_step_problems(sc.dynamics)
    yield from steps_problem("dynamics.step_s", sc.dynamics.step_s, duration / sc.dynamics.step_s,
                             f"{orbits:g} orbits at this step")
    # The history (one row per record period) and the firing log (at most one firing per
    # PWM period), held together: their bytes per record period.
    every = sc.gnc.record_period_s or sc.gnc.gnc_period_s
    row = 8 * (FORMATION_HISTORY_COLUMNS + FIRING_COLUMNS * every / sc.gnc.pwm_period_s)
    yield from rows_problem(orbits_key, orbits_value, duration / every + 1, row,
                            f"one row per {every:g} s and one firing per PWM period over {orbits:g} orbits",
                            "fly fewer orbits per run, or record less often (a longer gnc.record_period_s)")
    if sc.deputy.initial is not None:
        key, value = _rel_key("deputy.initial", sc.deputy.initial)
        yield from orbit_problems(key, value, *deputy_state(sc.chief, sc.deputy.initial), "the deputy")


def station_keeping_problems(sc) -> Iterator[Problem]:
    """What a station-keeping run needs: bounded steps and memory over its orbits.

    Parameters
    ----------
    sc : ScenarioBase
        The scenario, its keys each valid.

    Yields
    ------
    Problem
        Each rule broken, under the key to change.
    """
    yield from _formation_run_problems(sc, sc.orbits, "orbits", sc.orbits)


def mission_problems(sc) -> Iterator[Problem]:
    """What a mission run needs: bounded steps and memory over all its phases.

    Parameters
    ----------
    sc : ScenarioBase
        The scenario, its keys each valid.

    Yields
    ------
    Problem
        Each rule broken, under the key to change.
    """
    total = sc.total_orbits() + sum(getattr(p, "coast_orbits", 0.0) for p in sc.phases)
    yield from _formation_run_problems(sc, total, "phases", f"{len(sc.phases)} phases, {total:g} orbits")


def cluster_problems(sc) -> Iterator[Problem]:
    """What a cluster run needs: circular starts off the orbit normal, closed orbits, bounded steps.

    Parameters
    ----------
    sc : ScenarioBase
        The scenario, its keys each valid.

    Yields
    ------
    Problem
        Each rule broken, under the key to change.
    """
    normal = np.array([sc.orbit_normal_eci_x, sc.orbit_normal_eci_y, sc.orbit_normal_eci_z])
    nn = float(np.linalg.norm(normal))
    for i, s in enumerate(sc.satellites):
        r = np.array([s.pos_x_m, s.pos_y_m, s.pos_z_m])
        rn = float(np.linalg.norm(r))
        if s.vel_x_m_s is None:
            # The circular start's velocity is along normal x r: it needs r off the normal.
            if nn > 0 and rn > 0 and np.linalg.norm(np.cross(normal, r)) <= 1e-6 * nn * rn:
                yield Problem(f"satellites.{i}.pos_x_m", s.pos_x_m,
                              "a position not parallel to the orbit normal (orbit_normal_eci_x/y/z): the circular "
                              "start's velocity is along normal x position")
        elif rn > 0:
            v = np.array([s.vel_x_m_s, s.vel_y_m_s, s.vel_z_m_s])
            yield from orbit_problems(f"satellites.{i}.vel_x_m_s", s.vel_x_m_s, r, v, f"satellite {s.name!r}")
    yield from drag_step_problems(sc.dynamics)
    if sc.dynamics.drag:  # the per-satellite and the failed satellite's coefficients too
        for i, s in enumerate(sc.satellites):
            if s.ballistic_coeff_kg_m2 is not None:
                yield from _ballistic_problems(f"satellites.{i}.ballistic_coeff_kg_m2", s.ballistic_coeff_kg_m2,
                                               sc.dynamics.step_s)
        if sc.failure is not None and sc.failure.ballistic_coeff_kg_m2 is not None:
            yield from _ballistic_problems("failure.ballistic_coeff_kg_m2", sc.failure.ballistic_coeff_kg_m2,
                                           sc.dynamics.step_s)
    n = len(sc.satellites) + (sc.random.count if sc.random is not None else 0)
    yield from steps_problem("dynamics.step_s", sc.dynamics.step_s, sc.duration_s / sc.dynamics.step_s * max(n, 1),
                             f"duration_s = {sc.duration_s:g} s for {n} satellites")
    # Seven per-satellite vectors per plan (cluster_sim.rs) and the tables written from them.
    yield from rows_problem("replan_s", sc.replan_s, sc.duration_s / sc.replan_s + 1, max(n, 1) * 144.0,
                            f"one row per plan over duration_s = {sc.duration_s:g} s", "lengthen replan_s")


_BY_KIND = {"propagation": propagation_problems, "station_keeping": station_keeping_problems,
            "mission": mission_problems, "cluster": cluster_problems}


def precondition_problems(model) -> Iterator[Problem]:
    """Everything a run relies on that no single key's range says.

    Parameters
    ----------
    model : ScenarioBase
        The scenario.

    Yields
    ------
    Problem
        Each rule broken, under the key to change.
    """
    fn = _BY_KIND.get(getattr(model, "kind", ""))
    if fn is not None:
        yield from fn(model)
