"""Parameter studies of the FIONA loop (Eyer et al. 2010, sections 4.4, 6 and 7.1):
PWM period, attitude prediction, reference choice, velocity noise, filter consistency.

Each study varies keys of a `StationKeepingScenario` (the paper's defaults unless one is
given), flies every case with `formflight.run` and returns plain records, so examples can
plot them and tests can assert on them. The hand-off is off: the studies measure the LQR
loop itself.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import expm
from scipy.stats import chi2

from formflight.errors import SimulationStopped
from formflight.fiona.lqr import hcw_a_matrix, hcw_b_matrix
from formflight.scenario.station_keeping import (
    Formation,
    Handoff,
    Navigation,
    StationKeepingScenario,
)

# Thrust window of the sweeps [s]: the paper's 15 s at the end of every PWM period (the
# attitude gets the rest of the period, attitude.horizon_s = pwm_period_s - 15 s).
THRUST_WINDOW_S = 15.0


def study_scenario(scenario: StationKeepingScenario | None = None, orbits: int = 10) -> StationKeepingScenario:
    """The scenario a study starts from.

    Parameters
    ----------
    scenario : StationKeepingScenario, optional
        Default: the paper's settings holding the 1000 m ATO.
    orbits : int
        Orbits each case flies [-] (>= 2; the first settles).

    Returns
    -------
    StationKeepingScenario
        The scenario with `orbits` and the hand-off off.

    Examples
    --------
    >>> study_scenario(orbits=4).orbits
    4
    """
    sc = StationKeepingScenario(formation=Formation(kind="ato", separation_m=1000.0)) if scenario is None else scenario
    return sc.model_copy(update={"orbits": orbits, "handoff": Handoff(enabled=False)})


def _gain(sc: StationKeepingScenario) -> np.ndarray:
    from formflight.runners.fiona_runner import lqr_gain_of

    return np.array(lqr_gain_of(sc)).reshape(3, 6)


def sampled_loop_spectral_radius(scenario: StationKeepingScenario, period_s: float) -> float:
    """Spectral radius of the PWM loop sampled at its thrusts: the impulse u T lands at
    the window start and the state then drifts for a period, x+ = Phi(T) (I - T B K) x.

    Parameters
    ----------
    scenario : StationKeepingScenario
        Its chief (mean motion n [rad/s]) and `[lqr]` weights (the gain K).
    period_s : float
        PWM period T [s].

    Returns
    -------
    float
        The spectral radius [-]; above 1 the sampled loop is unstable (a linear
        prediction of the PWM limit).
    """
    n = scenario.chief.mean_motion_rad_s()
    m = expm(hcw_a_matrix(n) * period_s) @ (np.eye(6) - period_s * hcw_b_matrix() @ _gain(scenario))
    return float(np.max(np.abs(np.linalg.eigvals(m))))


def sampled_loop_stability_limit_s(scenario: StationKeepingScenario | None = None, lo: float = 1.0,
                                   hi: float = 1000.0) -> float:
    """Smallest PWM period at which the sampled loop loses stability (bisection).

    Parameters
    ----------
    scenario : StationKeepingScenario, optional
        The chief and weights (default: the paper's).
    lo, hi : float
        Bracket of the bisection [s].

    Returns
    -------
    float
        The period [s] (infinite if the loop is stable at `hi`).

    Examples
    --------
    >>> round(sampled_loop_stability_limit_s(), 0)  # doctest: +SKIP
    155.0
    """
    sc = study_scenario(scenario) if scenario is None else scenario
    if sampled_loop_spectral_radius(sc, hi) <= 1.0:
        return math.inf
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if sampled_loop_spectral_radius(sc, mid) > 1.0:
            hi = mid
        else:
            lo = mid
    return hi


def _record(sc: StationKeepingScenario, seed: int = 0, **extra) -> dict:
    """The figures of one case; a run that stops records NaN and the reason."""
    from formflight.runners import run

    try:
        s = run(sc, seed=seed).summary
        rec = dict(rms_tracking_error_m=s["rms_tracking_error_m"], max_tracking_error_m=s["max_tracking_error_m"],
                   dv_per_orbit_m_s=s["dv_per_orbit_m_s"], error=None)
    except SimulationStopped as exc:
        rec = dict(rms_tracking_error_m=math.nan, max_tracking_error_m=math.nan, dv_per_orbit_m_s=math.nan,
                   error=str(exc))
    rec.update(extra)
    return rec


def pwm_period_sweep(periods_s, *, scenario: StationKeepingScenario | None = None, orbits: int = 10,
                     prediction=(True, False)) -> list[dict]:
    """Station keeping for each PWM period, with attitude prediction on and off.

    Parameters
    ----------
    periods_s : sequence of float
        PWM periods [s], whole multiples of the GNC period above the 15 s thrust window
        (periods from the 155 s stability limit on are flown: the sweep finds it).
    scenario : StationKeepingScenario, optional
        The case (default: the paper's, 1000 m ATO).
    orbits : int
        Orbits per case [-].
    prediction : sequence of bool
        Attitude prediction settings to fly.

    Returns
    -------
    list of dict
        One record per case: RMS and maximum tracking error [m], dV per orbit [m/s],
        `pwm_period_s`, `prediction`, `error` (None, or why the run stopped).
    """
    base = study_scenario(scenario, orbits)
    out = []
    for period in periods_s:
        for pred in prediction:
            sc = base.model_copy(update={
                "gnc": base.gnc.model_copy(update={"pwm_period_s": float(period), "allow_unstable_pwm": True}),
                "attitude": base.attitude.model_copy(update={"prediction": bool(pred),
                                                             "horizon_s": float(period) - THRUST_WINDOW_S})})
            out.append(_record(sc, pwm_period_s=float(period), prediction=bool(pred)))
    return out


def instability_period_s(records: list[dict], *, prediction: bool = True, factor: float = 3.0,
                         nominal_period_s: float = 65.0) -> float:
    """The first swept PWM period whose dV per orbit exceeds `factor` times the nominal
    period's: there the loop has left its linear regime and runs a saturated limit cycle.

    Parameters
    ----------
    records : list of dict
        Records of `pwm_period_sweep` (``pwm_period_s`` [s], ``prediction``,
        ``dv_per_orbit_m_s`` [m/s]); a stopped run (NaN dV) counts as unstable.
    prediction : bool
        Which attitude-prediction setting to read.
    factor : float
        dV ratio to the nominal period's that marks instability [-].
    nominal_period_s : float
        The period the ratio is taken to [s]; it must be among the records.

    Returns
    -------
    float
        The period [s]; infinite if no swept period exceeds the factor.

    Raises
    ------
    StopIteration
        No record at `nominal_period_s` with this `prediction`.

    Examples
    --------
    >>> rows = [dict(pwm_period_s=p, prediction=True, dv_per_orbit_m_s=v)
    ...         for p, v in ((65.0, 0.05), (130.0, 0.08), (195.0, 0.4))]
    >>> instability_period_s(rows)
    195.0
    """
    rows = sorted((r for r in records if r["prediction"] == prediction), key=lambda r: r["pwm_period_s"])
    base = next(r["dv_per_orbit_m_s"] for r in rows if r["pwm_period_s"] == nominal_period_s)
    for r in rows:
        if not r["dv_per_orbit_m_s"] <= factor * base:  # a stopped (NaN) run counts as unstable
            return r["pwm_period_s"]
    return math.inf


def reference_selection_sweep(eccentricities, *, formation: Formation,
                              scenario: StationKeepingScenario | None = None, orbits: int = 6) -> list[dict]:
    """Circular against elliptical references for each chief eccentricity (Figs. 8-9).

    Parameters
    ----------
    eccentricities : sequence of float
        Chief eccentricities [-] (the chief's other elements as the scenario's).
    formation : Formation
        The formation; its `reference` is set to each model in turn.
    scenario : StationKeepingScenario, optional
        The case (default: the paper's).
    orbits : int
        Orbits per case [-].

    Returns
    -------
    list of dict
        One record per case with `e` and `reference`.
    """
    base = study_scenario(scenario, orbits)
    out = []
    for e in eccentricities:
        for ref in ("circular", "elliptical"):
            sc = base.model_copy(update={"chief": base.chief.model_copy(update={"e": float(e)}),
                                         "formation": formation.model_copy(update={"reference": ref})})
            out.append(_record(sc, e=float(e), reference=ref))
    return out


def velocity_noise_sweep(rel_vel_sigmas_m_s, *, control_states=("gps", "hybrid"),
                         scenario: StationKeepingScenario | None = None, orbits: int = 10,
                         outages: bool = False) -> list[dict]:
    """Tracking error against the relative-velocity noise with GPS velocities in the
    control state and with the hybrid state (Fig. 15).

    Parameters
    ----------
    rel_vel_sigmas_m_s : sequence of float
        1-sigma relative-velocity noise per axis [m/s] (`navigation.gps.rel_vel_sigma_m_s`).
    control_states : sequence of str
        `navigation.mode` values to fly.
    scenario : StationKeepingScenario, optional
        The case (default: the paper's, 1000 m ATO).
    orbits : int
        Orbits per case [-].
    outages : bool
        GPS blackouts on.

    Returns
    -------
    list of dict
        One record per case with `rel_vel_sigma_m_s` and `control_state`.
    """
    base = study_scenario(scenario, orbits)
    out = []
    for sig in rel_vel_sigmas_m_s:
        for cs in control_states:
            nav = base.navigation
            gps = nav.gps.model_copy(update={"rel_vel_sigma_m_s": float(sig), "outages": bool(outages)})
            sc = base.model_copy(update={"navigation": nav.model_copy(update={"mode": cs, "gps": gps})})
            out.append(_record(sc, rel_vel_sigma_m_s=float(sig), control_state=cs))
    return out


def crossing(xs, ys, level: float) -> float:
    """The first x at which the piecewise-linear y(x) rises to `level`.

    Parameters
    ----------
    xs, ys : array_like, shape (N,)
        Samples of the curve, `xs` increasing (units of the caller's quantities).
    level : float
        The level, in the units of `ys`.

    Returns
    -------
    float
        The interpolated x of the first upward crossing; without one, 0.0 (not
        ``xs[0]``) if the first sample is already at or above the level, else infinity.

    Examples
    --------
    >>> crossing([0.0, 1.0, 2.0], [0.0, 0.5, 1.5], 1.0)
    1.5
    """
    xs = np.asarray(xs, float)
    ys = np.asarray(ys, float)
    for i in range(1, len(xs)):
        if ys[i - 1] < level <= ys[i]:
            return float(xs[i - 1] + (level - ys[i - 1]) * (xs[i] - xs[i - 1]) / (ys[i] - ys[i - 1]))
    return 0.0 if ys[0] >= level else math.inf


def nees_campaign(runs: int = 50, orbits: int = 10, *, scenario: StationKeepingScenario | None = None,
                  skip_orbits: float = 0.5) -> dict:
    """Average NEES over seeded runs with noise and outages, against its 95 % chi-square
    bounds for 12 states, and the relative-position estimation error RMS.

    Parameters
    ----------
    runs : int
        Seeds 0 .. runs - 1.
    orbits : int
        Orbits per run [-].
    scenario : StationKeepingScenario, optional
        The case (default: the paper's 1000 m ATO with the hybrid navigation and outages).
    skip_orbits : float
        Start of the statistics [orbits].

    Returns
    -------
    dict
        `t_s` (N,) [s], `anees` (N,), the bounds `lower`, `upper`, `fraction_inside`,
        `anees_mean` and `rel_pos_error_rms_m` [m].
    """
    if scenario is None:
        scenario = StationKeepingScenario(formation=Formation(kind="ato", separation_m=1000.0),
                                          navigation=Navigation(mode="hybrid"))
    sc = study_scenario(scenario, orbits)
    from formflight.runners import run

    nees = []
    pos_err = []
    t = None
    for seed in range(runs):
        h = run(sc, seed=seed).history
        nees.append(h["nees"])
        pos_err.append(np.sqrt(sum(h[f"est_err_rel_pos_eci_{c}_m"] ** 2 for c in "xyz")))
        t = h["t_s"]
    avg = np.array(nees).mean(axis=0)
    dof = 12 * runs
    lo, hi = chi2.ppf(0.025, dof) / runs, chi2.ppf(0.975, dof) / runs
    assert t is not None  # runs >= 1
    keep = t >= skip_orbits * sc.chief.period_s()
    inside = (avg[keep] >= lo) & (avg[keep] <= hi)
    err = np.array(pos_err)[:, keep]
    return dict(t_s=t, anees=avg, lower=lo, upper=hi, fraction_inside=float(inside.mean()),
                anees_mean=float(avg[keep].mean()), rel_pos_error_rms_m=float(np.sqrt(np.mean(err ** 2))),
                runs=runs, orbits=orbits)
