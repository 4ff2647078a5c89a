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


def planning_core_dict(config: FionaConfig, deputy_mass_kg: float | None = None) -> dict:
    """Core config for planning: thrust errors off; the deputy's mass at the maneuver
    start (the propellant left shrinks by what has been used)."""
    cfg = config.core_dict()
    cfg["magnitude_sigma"] = 0.0
    cfg["direction_sigma_rad"] = 0.0
    cfg["navigation"] = None
    # Planning predicts with the onboard model, never the truth.
    cfg["truth"] = None
    if deputy_mass_kg is not None:
        m = finite_positive("deputy_mass_kg", deputy_mass_kg)
        used = config.wet_mass_kg - m
        # The mass is the wet mass less the sum of many small burns: an emptied tank may read
        # a rounding above or below the dry mass.
        if used >= config.propellant_kg * (1.0 - 1e-12) and m > 0.0 and used <= config.propellant_kg * (1.0 + 1e-9):
            raise ValueError(f"deputy_mass_kg = {m!r}: the tank is empty (dry mass "
                             f"{config.wet_mass_kg - config.propellant_kg:.6g} kg), no propellant is left to plan a transfer")
        if not (0.0 <= used < config.propellant_kg):
            raise ValueError(f"deputy_mass_kg = {m!r}: must lie between the dry mass "
                             f"{config.wet_mass_kg - config.propellant_kg:.4f} kg and the wet mass {config.wet_mass_kg} kg")
        cfg["wet_mass_kg"] = m
        cfg["propellant_kg"] = config.propellant_kg - used
    return cfg


def reference_state(target: FormationSpec, config: FionaConfig, chief: np.ndarray) -> np.ndarray:
    """The reference state [m, m/s] the station keeping of `target` starts from, for a chief
    ECI state (as the station-keeping phase computes it at its first tick)."""
    return np.asarray(_core.formation_reference_state(
        target.kind, float(target.separation_m), math.radians(target.phase_deg),
        target.reference_model(config.e), np.asarray(chief, dtype=float), config.gravity.mu), dtype=float)


def swept_rate(chief_track: np.ndarray, t_s: np.ndarray) -> float:
    """Mean angular rate [rad/s] of chief ECI positions (N, 3) sampled at t_s (N,): the
    unwrapped in-plane angle swept from the first to the last sample over the time."""
    r0 = chief_track[0]
    h = np.cross(chief_track[0], chief_track[1])
    e1 = r0 / np.linalg.norm(r0)
    e2 = np.cross(h / np.linalg.norm(h), e1)
    ang = np.unwrap(np.arctan2(chief_track @ e2, chief_track @ e1))
    return float((ang[-1] - ang[0]) / (t_s[-1] - t_s[0]))


@dataclass
class TransferProblem:
    """Everything a planner needs for one transfer of `duration_s` [s]."""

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
        return float(self.core["thrust_n"])

    @property
    def mass_flow_kg_s(self) -> float:
        return self.thrust_n / (float(self.core["isp_s"]) * STANDARD_GRAVITY_M_S2)

    @property
    def u_max_m_s2(self) -> float:
        """Thrust acceleration at the start mass [m/s^2] (U_max of eq. 22)."""
        return self.thrust_n / self.mass_kg


HCW_RATES = ("nominal", "swept")


def transfer_problem(config: FionaConfig, chief0, deputy0, target: FormationSpec, duration_s: float, *,
                     deputy_mass_kg: float | None = None, hcw_rate: str = "nominal",
                     axis_eci=None) -> TransferProblem:
    """Set up the transfer from the ECI states chief0, deputy0 [m, m/s] to the reference
    of `target` at `duration_s` [s] after the start. `axis_eci` (3,): the deputy's thrust
    axis at the start (its candidate flights wait for the slew onto a burn as the flight
    will); None: each candidate starts turned onto its first burn."""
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
    """Impulses dv1, dv2 [m/s, Hill] at times_s (2,) meeting the target at the end (eq. 28,
    zero durations); `aim` replaces the target state the linear model aims at."""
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
    """Eq. 28 with finite constant-thrust burns starting at starts_s (2,) [s].

    The thruster has one thrust level, so the unknowns are each burn's direction and
    on-time: the durations are iterated until the accelerations eq. 28 asks for equal
    the thruster's (D <- D |u| / U, starting from the impulsive |dv| / U).
    `aim` replaces the target state the linear model aims at (differential correction).
    Returns (directions (2, 3) unit Hill vectors, durations (2,) [s], accelerations (2, 3)).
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
    """Core burn dicts (zero-length burns dropped)."""
    out = []
    for s, d, u in zip(starts_s, durations_s, directions):
        if d > 0:
            out.append(dict(start_s=float(s), duration_s=float(d), direction_hill=[float(v) for v in u]))
    return out


# ------------------------------------------------------------------ high fidelity


def evaluate(p: TransferProblem, candidates: list[list[dict]]) -> tuple[np.ndarray, np.ndarray]:
    """Fly candidate burn lists in the J2..J6 propagation with the constant-thrust
    thruster (in parallel in the core). Returns (arrival errors (N, 6) [m, m/s]: final
    relative state minus the target; delta-v (N,) [m/s])."""
    states, dv, errs = _core.evaluate_maneuver_batch(p.core, p.chief0, p.deputy0, candidates, p.duration_s,
                                                     p.axis0_eci)
    for k, e in enumerate(errs):
        if e:
            raise ValueError(f"candidate {k}: {e}")
    return np.asarray(states) - p.target_rel_hill, np.asarray(dv)
