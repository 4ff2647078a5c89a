"""Parameter studies of the FIONA loop (Eyer et al. 2010, sections 4.4, 6 and 7.1):
PWM period, attitude prediction, reference choice, velocity noise, filter consistency.

Each study runs the Rust simulation for every case and returns plain records, so
examples can plot them and tests can assert on them.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from scipy.linalg import expm
from scipy.stats import chi2

from formflight.fiona.lqr import hcw_a_matrix, hcw_b_matrix
from formflight.fiona.navigation import NavigationConfig
from formflight.fiona.settings import FionaConfig, FormationSpec
from formflight.fiona.station_keeping import run_station_keeping


def sampled_loop_spectral_radius(config: FionaConfig, period_s: float) -> float:
    """Spectral radius of the PWM loop sampled at its thrusts: the impulse u T lands at
    the window start and the state then drifts for a period, x+ = Phi(T) (I - T B K) x.
    Above 1 the sampled loop is unstable (a linear prediction of the PWM limit)."""
    n = config.mean_motion_rad_s
    k = config.gain()
    m = expm(hcw_a_matrix(n) * period_s) @ (np.eye(6) - period_s * hcw_b_matrix() @ k)
    return float(np.max(np.abs(np.linalg.eigvals(m))))


def sampled_loop_stability_limit_s(config: FionaConfig, lo: float = 1.0, hi: float = 1000.0) -> float:
    """Smallest PWM period at which the sampled loop loses stability (bisection) [s]."""
    if sampled_loop_spectral_radius(config, hi) <= 1.0:
        return math.inf
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if sampled_loop_spectral_radius(config, mid) > 1.0:
            hi = mid
        else:
            lo = mid
    return hi


def _record(r, **extra) -> dict:
    rec = dict(rms_tracking_error_m=r.summary["rms_tracking_error_m"],
               max_tracking_error_m=r.summary["max_tracking_error_m"],
               dv_per_orbit_m_s=r.dv_per_orbit_m_s, error=r.error)
    rec.update(extra)
    return rec


def pwm_period_sweep(periods_s, *, config: FionaConfig | None = None, formation: FormationSpec | None = None,
                     orbits: int = 10, prediction=(True, False)) -> list[dict]:
    """Station keeping for each PWM period, with attitude prediction on and off."""
    config = FionaConfig() if config is None else config
    formation = FormationSpec("ato", 1000.0) if formation is None else formation
    out = []
    for period in periods_s:
        for pred in prediction:
            cfg = replace(config, pwm_period_s=float(period), attitude_prediction=bool(pred))
            out.append(_record(run_station_keeping(cfg, formation, orbits), pwm_period_s=float(period), prediction=bool(pred)))
    return out


def instability_period_s(records: list[dict], *, prediction: bool = True, factor: float = 3.0,
                         nominal_period_s: float = 65.0) -> float:
    """First swept period whose dV per orbit exceeds `factor` times the nominal period's:
    the PWM loop has left its linear regime and runs a saturated limit cycle [s]."""
    rows = sorted((r for r in records if r["prediction"] == prediction), key=lambda r: r["pwm_period_s"])
    base = next(r["dv_per_orbit_m_s"] for r in rows if r["pwm_period_s"] == nominal_period_s)
    for r in rows:
        if r["dv_per_orbit_m_s"] > factor * base:
            return r["pwm_period_s"]
    return math.inf


def reference_selection_sweep(eccentricities, *, formation: FormationSpec, config: FionaConfig | None = None,
                              orbits: int = 6) -> list[dict]:
    """Circular against elliptical references for each chief eccentricity (Figs. 8-9)."""
    config = FionaConfig() if config is None else config
    out = []
    for e in eccentricities:
        for ref in ("circular", "elliptical"):
            r = run_station_keeping(replace(config, e=float(e)), replace(formation, reference=ref), orbits)
            out.append(_record(r, e=float(e), reference=ref))
    return out


def velocity_noise_sweep(rel_vel_sigmas_m_s, *, control_states=("gps", "hybrid"), config: FionaConfig | None = None,
                         formation: FormationSpec | None = None, orbits: int = 10, outages: bool = False) -> list[dict]:
    """Tracking error against the relative-velocity noise with GPS velocities in the
    control state and with the hybrid state (Fig. 15)."""
    config = FionaConfig() if config is None else config
    formation = FormationSpec("ato", 1000.0) if formation is None else formation
    out = []
    for sig in rel_vel_sigmas_m_s:
        for cs in control_states:
            nav = NavigationConfig(rel_vel_sigma_m_s=float(sig), control_state=cs, outages=outages)
            out.append(_record(run_station_keeping(config, formation, orbits, navigation=nav),
                               rel_vel_sigma_m_s=float(sig), control_state=cs))
    return out


def crossing(xs, ys, level: float) -> float:
    """First x at which the piecewise-linear y(x) reaches `level` (inf if never)."""
    xs = np.asarray(xs, float)
    ys = np.asarray(ys, float)
    for i in range(1, len(xs)):
        if ys[i - 1] < level <= ys[i]:
            return float(xs[i - 1] + (level - ys[i - 1]) * (xs[i] - xs[i - 1]) / (ys[i] - ys[i - 1]))
    return 0.0 if ys[0] >= level else math.inf


def nees_campaign(runs: int = 50, orbits: int = 10, *, config: FionaConfig | None = None,
                  formation: FormationSpec | None = None, navigation: NavigationConfig | None = None,
                  skip_orbits: float = 0.5) -> dict:
    """Average NEES over seeded runs with noise and outages, against its 95 % chi-square
    bounds for 12 states, and the relative-position estimation error RMS."""
    config = FionaConfig() if config is None else config
    formation = FormationSpec("ato", 1000.0) if formation is None else formation
    navigation = NavigationConfig() if navigation is None else navigation
    nees = []
    pos_err = []
    t = None
    for seed in range(runs):
        r = run_station_keeping(replace(config, seed=seed), formation, orbits, navigation=navigation)
        h = r.history
        nees.append(h["nees"])
        pos_err.append(np.sqrt(sum(h[f"est_err_rel_pos_eci_{c}_m"] ** 2 for c in "xyz")))
        t = h["t_s"]
    avg = np.array(nees).mean(axis=0)
    dof = 12 * runs
    lo, hi = chi2.ppf(0.025, dof) / runs, chi2.ppf(0.975, dof) / runs
    assert t is not None  # runs >= 1
    keep = t >= skip_orbits * config.period_s
    inside = (avg[keep] >= lo) & (avg[keep] <= hi)
    err = np.array(pos_err)[:, keep]
    return dict(t_s=t, anees=avg, lower=lo, upper=hi, fraction_inside=float(inside.mean()),
                anees_mean=float(avg[keep].mean()), rel_pos_error_rms_m=float(np.sqrt(np.mean(err ** 2))),
                runs=runs, orbits=orbits)
