"""A two-burn transfer between relative states: its setup, the eq. 28 burns for given
start times, and the high-fidelity evaluation of candidate burn plans.

The setup flies the chief (and the drifting deputy) over the transfer in the same
J2..J6 RK4 propagation the mission uses, to get
- the relative state at the start (truth, chief Hill frame),
- the chief at the maneuver end, from which the target formation's reference state is
  taken exactly as the following station-keeping phase will start it,
- the HCW rate n: by default ("nominal") the mean motion sqrt(mu / a^3) of the nominal
  orbit; "swept" takes the chief's mean angular rate over the transfer instead (the
  angle its position vector sweeps in the orbit plane over the duration), which J2
  makes ~7e-4 faster. Measured over the three mission reconfigurations the nominal
  rate leaves the smaller model error (docs/validation.md, "Reconfiguration").

Planning is deterministic: the thrust magnitude and direction errors are switched off;
the mission flies the plan with them and the station keeping absorbs the difference.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from formflight import _core
from formflight import relative as rel
from formflight._checks import finite_positive, float_array
from formflight.fiona.settings import FionaConfig, FormationSpec
from formflight.gravity import STANDARD_GRAVITY_M_S2


def tank_is_empty(config: FionaConfig, deputy_mass_kg: float) -> bool:
    """Whether the deputy at `deputy_mass_kg` has spent its propellant.

    The mass is the wet mass less the sum of many small burns: an emptied tank may read a
    rounding above or below the dry mass.

    Parameters
    ----------
    config : FionaConfig
        The settings (wet mass and propellant).
    deputy_mass_kg : float
        The deputy's mass [kg].

    Returns
    -------
    bool
        True when the propellant used is the whole load, to rounding.

    Examples
    --------
    >>> from formflight.fiona.settings import FionaConfig
    >>> c = FionaConfig()
    >>> tank_is_empty(c, c.wet_mass_kg - c.propellant_kg), tank_is_empty(c, c.wet_mass_kg)
    (True, False)
    """
    m = float(deputy_mass_kg)
    used = config.wet_mass_kg - m
    return bool(used >= config.propellant_kg * (1.0 - 1e-12) and m > 0.0 and used <= config.propellant_kg * (1.0 + 1e-9))


def planning_core_dict(config: FionaConfig, deputy_mass_kg: float | None = None) -> dict:
    """The core configuration for planning: `FionaConfig.core_dict` with the thrust
    errors and the navigation off, the onboard model as the truth, and the deputy's mass
    at the maneuver start (the propellant left shrinks by what has been used).

    Parameters
    ----------
    config : FionaConfig
        The settings.
    deputy_mass_kg : float, optional
        The deputy's mass at the maneuver start [kg], between the dry and the wet mass;
        default the wet mass.

    Returns
    -------
    dict
        The core configuration.

    Raises
    ------
    ValueError
        The mass is at the dry mass (to rounding: "the tank is empty") or outside
        [dry, wet].

    Examples
    --------
    >>> from formflight.fiona.settings import FionaConfig
    >>> cfg = planning_core_dict(FionaConfig(), deputy_mass_kg=6.95)
    >>> cfg["magnitude_sigma"], cfg["wet_mass_kg"], cfg["truth"]
    (0.0, 6.95, None)
    """
    cfg = config.core_dict()
    cfg["magnitude_sigma"] = 0.0
    cfg["direction_sigma_rad"] = 0.0
    cfg["navigation"] = None
    # Planning predicts with the onboard model, never the truth.
    cfg["truth"] = None
    if deputy_mass_kg is not None:
        m = finite_positive("deputy_mass_kg", deputy_mass_kg)
        used = config.wet_mass_kg - m
        if tank_is_empty(config, m):
            raise ValueError(f"deputy_mass_kg = {m!r}: the tank is empty (dry mass "
                             f"{config.wet_mass_kg - config.propellant_kg:.6g} kg), no propellant is left to plan a transfer")
        if not (0.0 <= used < config.propellant_kg):
            raise ValueError(f"deputy_mass_kg = {m!r}: must lie between the dry mass "
                             f"{config.wet_mass_kg - config.propellant_kg:.4f} kg and the wet mass {config.wet_mass_kg} kg")
        cfg["wet_mass_kg"] = m
        cfg["propellant_kg"] = config.propellant_kg - used
    return cfg


def reference_state(target: FormationSpec, config: FionaConfig, chief: np.ndarray) -> np.ndarray:
    """The reference state the station keeping of `target` starts from, for a chief ECI
    state (as the station-keeping phase computes it at its first tick).

    Parameters
    ----------
    target : FormationSpec
        The formation.
    config : FionaConfig
        The settings (the chief's eccentricity resolves the reference model; mu).
    chief : array_like, shape (6,)
        The chief's ECI state [m, m/s].

    Returns
    -------
    numpy.ndarray
        Shape (6,) [m, m/s], chief Hill frame.

    Examples
    --------
    >>> from formflight.fiona.settings import FionaConfig, FormationSpec
    >>> cfg = FionaConfig()
    >>> x = reference_state(FormationSpec("pco", 100.0), cfg, cfg.chief_state0())
    >>> x.shape
    (6,)
    """
    return np.asarray(_core.formation_reference_state(
        target.kind, float(target.separation_m), math.radians(target.phase_deg),
        target.reference_model(config.e), np.asarray(chief, dtype=float), config.gravity.mu), dtype=float)


def swept_rate(chief_track: np.ndarray, t_s: np.ndarray) -> float:
    """The mean angular rate of a chief track: the unwrapped in-plane angle swept from
    the first to the last sample over the time (the plane of the first two samples).

    Parameters
    ----------
    chief_track : numpy.ndarray
        ECI positions, shape (N, 3) [m], N >= 2.
    t_s : numpy.ndarray
        Sample times, shape (N,) [s].

    Returns
    -------
    float
        The rate [rad/s].

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0.0, 100.0, 11)
    >>> r = 7e6 * np.column_stack([np.cos(1e-3 * t), np.sin(1e-3 * t), np.zeros(11)])
    >>> round(swept_rate(r, t), 9)
    0.001
    """
    r0 = chief_track[0]
    h = np.cross(chief_track[0], chief_track[1])
    e1 = r0 / np.linalg.norm(r0)
    e2 = np.cross(h / np.linalg.norm(h), e1)
    ang = np.unwrap(np.arctan2(chief_track @ e2, chief_track @ e1))
    return float((ang[-1] - ang[0]) / (t_s[-1] - t_s[0]))


@dataclass
class TransferProblem:
    """Everything a planner needs for one transfer of `duration_s` [s] (`transfer_problem`).

    `core` is the planning core configuration (`planning_core_dict`); `chief0`,
    `deputy0` the ECI start states (6,) [m, m/s]; `rel0` the deputy's start relative to
    the chief (6,) [m, m/s, chief Hill frame]; `chief_end` the chief's ECI state at the
    end; `target_rel_hill` the target formation's reference state there (6,) [m, m/s];
    `n_rad_s` the HCW rate [rad/s]; `mass_kg` the deputy's start mass [kg]; `axis0_eci`
    the thrust axis (3,) at the start, None when each candidate starts turned onto its
    first burn.
    """

    config: FionaConfig
    core: dict
    chief0: np.ndarray
    deputy0: np.ndarray
    duration_s: float
    target: FormationSpec
    rel0: np.ndarray
    chief_end: np.ndarray
    target_rel_hill: np.ndarray
    n_rad_s: float
    mass_kg: float
    # The thrust axis (ECI) the maneuver starts with; None: turned onto the first burn.
    axis0_eci: np.ndarray | None = None

    @property
    def thrust_n(self) -> float:
        """Thrust when on [N]."""
        return float(self.core["thrust_n"])

    @property
    def mass_flow_kg_s(self) -> float:
        """Propellant flow while thrusting, F / (Isp g0) [kg/s]."""
        return self.thrust_n / (float(self.core["isp_s"]) * STANDARD_GRAVITY_M_S2)

    @property
    def u_max_m_s2(self) -> float:
        """Thrust acceleration at the start mass [m/s^2] (U_max of eq. 22)."""
        return self.thrust_n / self.mass_kg


HCW_RATES = ("nominal", "swept")


def transfer_problem(config: FionaConfig, chief0, deputy0, target: FormationSpec, duration_s: float, *,
                     deputy_mass_kg: float | None = None, hcw_rate: str = "nominal",
                     axis_eci=None) -> TransferProblem:
    """Set up a transfer: coast both spacecraft over the window in the planning
    propagation for the start relative state, the chief at the end and the target's
    reference state there.

    Parameters
    ----------
    config : FionaConfig
        The settings.
    chief0, deputy0 : array_like, shape (6,)
        ECI states at the start [m, m/s].
    target : FormationSpec
        The formation to arrive on.
    duration_s : float
        The window [s], > 0 and a whole multiple of ``config.step_s``.
    deputy_mass_kg : float, optional
        The deputy's mass at the start [kg]; default the wet mass.
    hcw_rate : str
        "nominal" (the Keplerian mean motion of the nominal orbit) or "swept" (the
        chief's mean angular rate over the window, `swept_rate`).
    axis_eci : array_like, shape (3,), optional
        The deputy's thrust axis at the start, ECI (its candidate flights wait for the
        slew onto a burn as the flight will); None: each candidate starts turned onto its
        first burn.

    Returns
    -------
    TransferProblem
        The transfer.

    Raises
    ------
    ValueError
        Bad states, axis, target, duration, rate or mass (an empty tank included), or the
        coast failed in the core.

    Examples
    --------
    >>> from formflight.fiona.settings import FionaConfig, FormationSpec
    >>> from formflight.maneuvers import formation_start_states
    >>> cfg = FionaConfig()
    >>> c0, d0 = formation_start_states(cfg, FormationSpec("ato", 1000.0))  # doctest: +SKIP
    >>> p = transfer_problem(cfg, c0, d0, FormationSpec("ato", 500.0), 5800.0)  # doctest: +SKIP
    >>> p.target_rel_hill.shape  # doctest: +SKIP
    (6,)
    """
    c0 = float_array("chief0", chief0, (6,))
    d0 = float_array("deputy0", deputy0, (6,))
    axis = None if axis_eci is None else float_array("axis_eci", axis_eci, (3,))
    if axis is not None and not (np.all(np.isfinite(axis)) and np.linalg.norm(axis) > 0):
        raise ValueError(f"axis_eci = {axis.tolist()!r}: must be a finite, non-zero direction")
    if not isinstance(target, FormationSpec):
        raise ValueError(f"target = {target!r}: must be a FormationSpec")
    dur = finite_positive("duration_s", duration_s)
    if hcw_rate not in HCW_RATES:
        raise ValueError(f"hcw_rate = {hcw_rate!r}: must be one of {', '.join(map(repr, HCW_RATES))}")
    if abs(dur / config.step_s - round(dur / config.step_s)) > 1e-9:
        raise ValueError(f"duration_s = {dur!r}: must be a whole multiple of step_s = {config.step_s}")
    core = planning_core_dict(config, deputy_mass_kg)
    coast = [dict(kind="coast", duration_s=dur)]
    run = _core.run_formation(core, c0, d0, coast)
    if run["error"]:
        raise ValueError(f"transfer setup: the coast over {dur} s failed: {run['error']}")
    h = run["history"]
    end = _core.maneuver_final_states(core, c0, d0, coast)
    track = np.column_stack([h["chief_pos_eci_x_m"], h["chief_pos_eci_y_m"], h["chief_pos_eci_z_m"]])
    track = np.vstack([track, end["chief"][:3]])
    t = np.append(h["t_s"], end["t_s"])
    rel0 = np.array([h[f"rel_{q}_hill_{a}_{u}"][0] for q, u in (("pos", "m"), ("vel", "m_s")) for a in "xyz"])
    n = swept_rate(track, t) if hcw_rate == "swept" else config.mean_motion_rad_s
    return TransferProblem(config=config, core=core, chief0=c0, deputy0=d0, duration_s=dur, target=target,
                           rel0=rel0, chief_end=np.asarray(end["chief"]),
                           target_rel_hill=reference_state(target, config, end["chief"]),
                           n_rad_s=n, mass_kg=float(core["wet_mass_kg"]), axis0_eci=axis)


# ------------------------------------------------------------------ eq. 28 burns


def _two_thrusts(p: TransferProblem, xt: np.ndarray, starts_s, durations_s) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 28 for this problem, straight to the core kernel: the planners call it
    thousands of times per plan with states checked once by `transfer_problem`, so the
    public wrapper's argument checks are left to `rel.solve_two_thrusts` callers."""
    st = (float(starts_s[0]), float(starts_s[1]))
    du = (float(durations_s[0]), float(durations_s[1]))
    if not all(math.isfinite(v) and v >= 0.0 for v in st + du):
        # The public wrapper words the error for the field at fault.
        return rel.solve_two_thrusts(p.rel0, xt, p.n_rad_s, p.duration_s, st, du)
    u1, u2 = _core.relative_solve_two_thrusts(p.rel0.reshape(1, 6), np.reshape(xt, (1, 6)), p.n_rad_s,
                                              p.duration_s, st, du)
    return u1[0], u2[0]


def impulsive_solution(p: TransferProblem, times_s, aim=None) -> tuple[np.ndarray, np.ndarray]:
    """The two impulses at given times that meet the target at the end under HCW
    (eq. 28 with zero durations).

    Parameters
    ----------
    p : TransferProblem
        The transfer.
    times_s : sequence of float, length 2
        Impulse times [s] from the maneuver start.
    aim : array_like, shape (6,), optional
        Replaces the target state the linear model aims at [m, m/s, chief Hill frame].

    Returns
    -------
    dv1, dv2 : numpy.ndarray
        Each shape (3,) [m/s], chief Hill frame.

    Raises
    ------
    ValueError
        Negative or non-finite times, or a singular pair of times.

    Examples
    --------
    >>> from formflight.fiona.settings import FionaConfig, FormationSpec
    >>> from formflight.maneuvers import formation_start_states
    >>> cfg = FionaConfig()
    >>> c0, d0 = formation_start_states(cfg, FormationSpec("ato", 1000.0))  # doctest: +SKIP
    >>> p = transfer_problem(cfg, c0, d0, FormationSpec("ato", 500.0), 5800.0)  # doctest: +SKIP
    >>> dv1, dv2 = impulsive_solution(p, (600.0, 5200.0))  # doctest: +SKIP
    """
    xt = p.target_rel_hill if aim is None else float_array("aim", aim, (6,))
    return _two_thrusts(p, xt, times_s, (0.0, 0.0))


def _burn_accels(p: TransferProblem, durations) -> np.ndarray:
    """Thrust acceleration [m/s^2] of each burn at its mid-burn mass (the mass falls by
    ~2e-4 of itself over a 70 s burn; the mid-burn value makes the constant-acceleration
    model of eq. 28 deliver the rocket-equation delta-v)."""
    flow = p.mass_flow_kg_s
    m = p.mass_kg
    out = []
    for d in durations:
        out.append(p.thrust_n / (m - 0.5 * flow * d))
        m -= flow * d
    return np.array(out)


def finite_burn_solution(p: TransferProblem, starts_s, *, max_iter: int = 40, aim=None):
    """Eq. 28 with finite constant-thrust burns starting at given times.

    The thruster has one thrust level, so the unknowns are each burn's direction and
    on-time: the durations are iterated until the accelerations eq. 28 asks for equal
    the thruster's at each burn's mid-burn mass (D <- D |u| / U, starting from the
    impulsive |dv| / U).

    Parameters
    ----------
    p : TransferProblem
        The transfer.
    starts_s : sequence of float, length 2
        Burn start times [s] from the maneuver start, increasing and before the end.
    max_iter : int
        Iterations of the on-times at most [-] (stops earlier at a 1e-9 s change).
    aim : array_like, shape (6,), optional
        Replaces the target state the linear model aims at [m, m/s, chief Hill frame]
        (differential correction).

    Returns
    -------
    directions : numpy.ndarray
        Shape (2, 3), unit vectors in the chief's Hill frame (+x for a zero burn).
    durations : numpy.ndarray
        On-times, shape (2,) [s].
    accelerations : numpy.ndarray
        The accelerations eq. 28 asks for, shape (2, 3) [m/s^2], chief Hill frame.

    Raises
    ------
    ValueError
        Starts not increasing or not before the end, a singular solve, or converged burns
        that overlap or run past the end.

    Examples
    --------
    >>> from formflight.fiona.settings import FionaConfig, FormationSpec
    >>> from formflight.maneuvers import formation_start_states
    >>> cfg = FionaConfig()
    >>> c0, d0 = formation_start_states(cfg, FormationSpec("ato", 1000.0))  # doctest: +SKIP
    >>> p = transfer_problem(cfg, c0, d0, FormationSpec("ato", 500.0), 5800.0)  # doctest: +SKIP
    >>> dirs, dur, u = finite_burn_solution(p, (600.0, 5200.0))  # doctest: +SKIP
    """
    st = (float(starts_s[0]), float(starts_s[1]))
    xt = p.target_rel_hill if aim is None else float_array("aim", aim, (6,))
    dv1, dv2 = _two_thrusts(p, xt, st, (0.0, 0.0))
    dur = np.array([np.linalg.norm(dv1), np.linalg.norm(dv2)]) / _burn_accels(p, (0.0, 0.0))
    u = np.vstack([dv1, dv2])
    room = np.array([st[1] - st[0], p.duration_s - st[1]])
    if np.any(room <= 0):
        raise ValueError(f"burn starts {st} s: must be increasing and before the maneuver end ({p.duration_s} s)")
    for _ in range(max_iter):
        # While iterating a burn may not outgrow its room; the converged one is checked.
        d_try = np.minimum(dur, room)
        u1, u2 = _two_thrusts(p, xt, st, d_try)
        u = np.vstack([u1, u2])
        dur_new = d_try * np.linalg.norm(u, axis=1) / _burn_accels(p, d_try)
        done = np.max(np.abs(dur_new - dur)) < 1e-9
        dur = dur_new
        if done:
            break
    if np.any(dur > room):
        raise ValueError(f"burn starts {st} s: the burns (on-times {dur[0]:.1f} s, {dur[1]:.1f} s) overlap "
                         f"or run past the maneuver end ({p.duration_s} s)")
    norms = np.linalg.norm(u, axis=1)
    dirs = np.where(norms[:, None] > 0, u / np.where(norms > 0, norms, 1.0)[:, None], np.array([1.0, 0.0, 0.0]))
    return dirs, dur, u


def burns_as_core(starts_s, durations_s, directions) -> list[dict]:
    """Core burn dicts of burn starts, on-times and directions (zero-length burns dropped).

    Parameters
    ----------
    starts_s : sequence of float
        Burn starts [s] from the maneuver start.
    durations_s : sequence of float
        On-times [s].
    directions : sequence of array_like, each shape (3,)
        Thrust directions, chief Hill frame (unit).

    Returns
    -------
    list of dict
        ``start_s``, ``duration_s`` [s] and ``direction_hill`` per burn with an on-time
        > 0.

    Examples
    --------
    >>> burns_as_core([0.0, 10.0], [5.0, 0.0], [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0)])
    [{'start_s': 0.0, 'duration_s': 5.0, 'direction_hill': [1.0, 0.0, 0.0]}]
    """
    out = []
    for s, d, u in zip(starts_s, durations_s, directions):
        if d > 0:
            out.append(dict(start_s=float(s), duration_s=float(d), direction_hill=[float(v) for v in u]))
    return out


# ------------------------------------------------------------------ high fidelity


def evaluate(p: TransferProblem, candidates: list[list[dict]]) -> tuple[np.ndarray, np.ndarray]:
    """Fly candidate burn lists in the planning propagation (`p.core`: the zonal J2..J6
    model, no full truth, thrust errors off) with the constant-thrust thruster, in
    parallel in the core.

    Parameters
    ----------
    p : TransferProblem
        The transfer (its core configuration, start states and thrust axis).
    candidates : list of list of dict
        N burn lists (core burn dicts).

    Returns
    -------
    errors : numpy.ndarray
        Arrival errors, shape (N, 6) [m, m/s]: the final relative state minus the
        target, chief Hill frame.
    dv : numpy.ndarray
        Delta-v of each candidate, shape (N,) [m/s].

    Raises
    ------
    ValueError
        A candidate the core could not fly (its index and the core's message).

    Examples
    --------
    >>> from formflight.fiona.settings import FionaConfig, FormationSpec
    >>> from formflight.maneuvers import formation_start_states
    >>> cfg = FionaConfig()
    >>> c0, d0 = formation_start_states(cfg, FormationSpec("ato", 1000.0))  # doctest: +SKIP
    >>> p = transfer_problem(cfg, c0, d0, FormationSpec("ato", 500.0), 5800.0)  # doctest: +SKIP
    >>> err, dv = evaluate(p, [[{"start_s": 600.0, "duration_s": 30.0,
    ...                          "direction_hill": [0.0, 1.0, 0.0]}]])  # doctest: +SKIP
    """
    states, dv, errs = _core.evaluate_maneuver_batch(p.core, p.chief0, p.deputy0, candidates, p.duration_s,
                                                     p.axis0_eci)
    for k, e in enumerate(errs):
        if e:
            raise ValueError(f"candidate {k}: {e}")
    return np.asarray(states) - p.target_rel_hill, np.asarray(dv)
