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
from formflight._checks import finite_positive, float_array
from formflight.fiona.settings import FionaConfig, FormationSpec
from formflight.maneuvers.baseline import plan_baseline
from formflight.maneuvers.optimized import plan_optimized
from formflight.maneuvers.plans import ManeuverPlan
from formflight.maneuvers.transfer import transfer_problem

# The CanX-4&5 formation sequence (section 3): 1000 m ATO, 500 m ATO, 50 m PCO, 100 m PCO.
MISSION_FORMATIONS = (
    FormationSpec("ato", 1000.0),
    FormationSpec("ato", 500.0),
    FormationSpec("pco", 50.0),
    FormationSpec("pco", 100.0),
)
MISSION_RECONFIGURATIONS = (("ATO -> ATO", 0, 1), ("ATO -> PCO", 1, 2), ("PCO -> PCO", 2, 3))

PLAN_METHODS = ("optimized", "baseline", "multi_arc")


def default_duration_s(config: FionaConfig, orbits: float = 1.0) -> float:
    """A maneuver duration: `orbits` Keplerian periods rounded up to a whole GNC period.

    Parameters
    ----------
    config : FionaConfig
        Its orbital period and ``gnc_period_s`` [s].
    orbits : float
        Orbits [-], finite and > 0.

    Returns
    -------
    float
        The duration [s].

    Raises
    ------
    ValueError
        `orbits` not a finite number > 0.

    Examples
    --------
    >>> from formflight.fiona.settings import FionaConfig
    >>> cfg = FionaConfig()
    >>> default_duration_s(cfg) % cfg.gnc_period_s, default_duration_s(cfg) >= cfg.period_s
    (0.0, True)
    """
    if not (math.isfinite(orbits) and orbits > 0):
        raise ValueError(f"orbits = {orbits!r}: must be a finite number > 0")
    g = config.gnc_period_s
    return math.ceil(orbits * config.period_s / g) * g


def plan_reconfiguration(config: FionaConfig, chief0, deputy0, target: FormationSpec, method: str = "optimized", *,
                         duration_s: float | None = None, deputy_mass_kg: float | None = None,
                         hcw_rate: str = "nominal", axis_eci=None, **options) -> ManeuverPlan:
    """Plan a reconfiguration from the ECI states at the maneuver start to the reference
    state of `target` at the maneuver end (`transfer_problem`, then the method's planner).

    Parameters
    ----------
    config : FionaConfig
        The settings (thruster, timing, onboard model).
    chief0, deputy0 : array_like, shape (6,)
        ECI states at the start [m, m/s].
    target : FormationSpec
        The formation the maneuver leads into.
    method : str
        "optimized" (eq. 28 burns, SQP start times, checked in the J2..J6 propagation),
        "baseline" (impulsive HCW, centred finite burns) or "multi_arc" (a linear program
        over many short burns, for corrections too large for two burns).
    duration_s : float, optional
        Maneuver duration [s], a whole multiple of ``config.step_s``; default one orbit
        (`default_duration_s`).
    deputy_mass_kg : float, optional
        The deputy's mass at the start [kg]; default the wet mass.
    hcw_rate : str
        "nominal" (the Keplerian mean motion) or "swept" (the chief's mean angular rate
        over the transfer) for the HCW model.
    axis_eci : array_like, shape (3,), optional
        The deputy's thrust axis (ECI) at the start, so the plan's flights wait for the
        slew onto a burn as the flight will (a firing starts only on target); default:
        turned onto the first burn.
    **options
        Keyword arguments of the method's planner: `plan_optimized` or `plan_multi_arc`
        (none for "baseline").

    Returns
    -------
    ManeuverPlan
        The plan; `info` also holds the start states ``start_chief_eci`` and
        ``start_deputy_eci`` [m, m/s].

    Raises
    ------
    ValueError
        An unknown method, options given to "baseline", bad states or duration, an empty
        tank, or no plan the method can make.

    Examples
    --------
    >>> from formflight.fiona.settings import FionaConfig
    >>> cfg = FionaConfig()
    >>> c0, d0 = formation_start_states(cfg, MISSION_FORMATIONS[0])  # doctest: +SKIP
    >>> plan = plan_reconfiguration(cfg, c0, d0, MISSION_FORMATIONS[1])  # doctest: +SKIP
    >>> plan.method, len(plan.burns)  # doctest: +SKIP
    """
    if method not in PLAN_METHODS:
        raise ValueError(f"method = {method!r}: must be one of {', '.join(map(repr, PLAN_METHODS))}")
    dur = default_duration_s(config) if duration_s is None else duration_s
    p = transfer_problem(config, chief0, deputy0, target, dur, deputy_mass_kg=deputy_mass_kg, hcw_rate=hcw_rate,
                         axis_eci=axis_eci)
    if method == "baseline":
        if options:
            raise ValueError(f"method = 'baseline' takes no options; got {sorted(options)}")
        plan = plan_baseline(p)
    elif method == "multi_arc":
        from formflight.maneuvers.multi_arc import plan_multi_arc

        plan = plan_multi_arc(p, **options)
    else:
        plan = plan_optimized(p, **options)
    # Where the plan starts from, so that it can be re-flown or checked later.
    plan.info["start_chief_eci"] = [float(v) for v in p.chief0]
    plan.info["start_deputy_eci"] = [float(v) for v in p.deputy0]
    return plan


def formation_start_states(config: FionaConfig, formation: FormationSpec, chief0=None, *,
                           phase_gain_rad: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """ECI states with the deputy exactly on a formation's reference, converted to ECI by
    the core's own Hill-frame conversion (a one-step station-keeping run started on the
    reference).

    Parameters
    ----------
    config : FionaConfig
        The settings.
    formation : FormationSpec
        The formation.
    chief0 : array_like, shape (6,), optional
        The chief's ECI state [m, m/s]; default `config.chief_state0()`.
    phase_gain_rad : float
        Added to the formation's phase [rad] (the argument of latitude a station keeping
        has gained).

    Returns
    -------
    chief : numpy.ndarray
        Shape (6,) [m, m/s], ECI.
    deputy : numpy.ndarray
        Shape (6,) [m, m/s], ECI.

    Raises
    ------
    RuntimeError
        The recorded relative state differs from the reference by more than 1e-6.

    Examples
    --------
    >>> from formflight.fiona.settings import FionaConfig
    >>> c0, d0 = formation_start_states(FionaConfig(), MISSION_FORMATIONS[0])
    >>> c0.shape, d0.shape
    ((6,), (6,))
    """
    c0 = config.chief_state0() if chief0 is None else float_array("chief0", chief0, (6,))
    phase = math.radians(formation.phase_deg) + float(phase_gain_rad)
    x = np.asarray(_core.formation_reference_state(formation.kind, float(formation.separation_m), phase,
                                                   formation.reference_model(config.e), c0, config.gravity.mu))
    # The core's own Hill-frame conversion (full frame rotation), as the simulation uses:
    # a station-keeping phase that starts on the reference records the deputy at t = 0.
    out = _core.run_formation(config.core_dict(), c0, c0.copy(), [dict(
        kind="station_keeping", formation=formation.kind, separation_m=float(formation.separation_m),
        phase_rad=phase, reference=formation.reference_model(config.e), duration_s=config.step_s,
        start_on_reference=True, settle_s=0.0)])
    h = out["history"]
    d0 = np.array([h[f"deputy_{q}_eci_{a}_{u}"][0] for q, u in (("pos", "m"), ("vel", "m_s")) for a in "xyz"])
    rel0 = np.array([h[f"rel_{q}_hill_{a}_{u}"][0] for q, u in (("pos", "m"), ("vel", "m_s")) for a in "xyz"])
    if not np.allclose(rel0, x, atol=1e-6):
        raise RuntimeError(f"formation start state: {rel0} does not match the reference {x}")
    return c0, d0


def _argument_of_latitude(states: np.ndarray) -> np.ndarray:
    """Argument of latitude [rad] of ECI states (N, 6): angle of r from the ascending node."""
    r, v = states[:, :3], states[:, 3:]
    h = np.cross(r, v)
    node = np.cross(np.array([0.0, 0.0, 1.0]), h)
    n_hat = node / np.linalg.norm(node, axis=1)[:, None]
    m_hat = np.cross(h / np.linalg.norm(h, axis=1)[:, None], n_hat)
    return np.arctan2(np.einsum("ij,ij->i", r, m_hat), np.einsum("ij,ij->i", r, n_hat))


def states_after_formation(config: FionaConfig, chief0, formation: FormationSpec,
                           duration_s: float) -> tuple[np.ndarray, np.ndarray]:
    """Nominal ECI states at the end of a station-keeping phase, for planning the
    reconfiguration that follows before the run.

    The chief is propagated in the onboard model (it never thrusts), the deputy put on
    the formation's reference there. A PCO's reference phase turns with the chief's
    argument of latitude, which J2 advances ~7e-4 faster than 2 pi per Keplerian period
    (~13 deg over 50 orbits), so the phase gain is taken from the propagation.

    Parameters
    ----------
    config : FionaConfig
        The settings (the truth model is replaced by the onboard one).
    chief0 : array_like, shape (6,)
        The chief's ECI state at the phase start [m, m/s].
    formation : FormationSpec
        The formation held.
    duration_s : float
        Length of the phase [s], > 0.

    Returns
    -------
    chief : numpy.ndarray
        Shape (6,) [m, m/s], ECI, at the phase end.
    deputy : numpy.ndarray
        Shape (6,) [m, m/s], ECI, on the reference there.

    Raises
    ------
    ValueError
        Bad arguments, or the core's propagation failed.

    Examples
    --------
    >>> from formflight.fiona.settings import FionaConfig
    >>> cfg = FionaConfig()
    >>> c, d = states_after_formation(cfg, cfg.chief_state0(), MISSION_FORMATIONS[0], 6000.0)  # doctest: +SKIP
    """
    c0 = float_array("chief0", chief0, (6,))
    dur = finite_positive("duration_s", duration_s)
    cfg = config.core_dict()
    cfg["truth"] = None  # nominal states for planning: the onboard model
    coast = [dict(kind="coast", duration_s=dur)]
    run = _core.run_formation(cfg, c0, c0.copy(), coast)
    if run["error"]:
        raise ValueError(f"states_after_formation: {run['error']}")
    end = _core.maneuver_final_states(cfg, c0, c0.copy(), coast)
    h = run["history"]
    track = np.column_stack([h[f"chief_{q}_eci_{a}_{u}"] for q, u in (("pos", "m"), ("vel", "m_s")) for a in "xyz"])
    track = np.vstack([track, end["chief"]])
    gain = float(np.unwrap(_argument_of_latitude(track))[-1] - _argument_of_latitude(track[:1])[0])
    return formation_start_states(config, formation, end["chief"], phase_gain_rad=gain)
