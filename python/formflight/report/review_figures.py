"""The review report's figures (PNG): estimation error against the filter's +-3 sigma per
axis and NEES with its chi-square bounds, tracking error per Hill axis, propellant and mass
over time. Long histories are thinned to the minimum and maximum of each bucket, so a
spike survives the thinning and the file stays small."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from formflight.report import review_data as rd  # noqa: E402

DPI = 90
MAX_BUCKETS = 1500


def envelope(t: np.ndarray, y: np.ndarray, buckets: int = MAX_BUCKETS) -> tuple[np.ndarray, np.ndarray]:
    """Minimum and maximum of `y` per bucket of samples, in time order (NaN kept as gaps).

    Parameters
    ----------
    t : numpy.ndarray, shape (N,)
        Sample times, in any unit (returned in the same).
    y : numpy.ndarray, shape (N,)
        Sample values.
    buckets : int
        Number of equal runs of samples; a series of at most ``2 * buckets`` samples is
        returned unchanged.

    Returns
    -------
    tuple of (numpy.ndarray, numpy.ndarray)
        Times and values, each of shape (M,) with M <= 2 * buckets: per bucket its minimum
        and maximum sample in time order, or, for a bucket with no finite value, NaN at its
        first and last time.

    Examples
    --------
    >>> import numpy as np
    >>> from formflight.report.review_figures import envelope
    >>> envelope(np.arange(8.0), np.array([0.0, 5.0, 1.0, 2.0, -3.0, 4.0, 0.0, 1.0]), buckets=2)
    (array([0., 1., 4., 5.]), array([ 0.,  5., -3.,  4.]))
    """
    n = t.size
    if n <= 2 * buckets:
        return t, y
    edges = np.linspace(0, n, buckets + 1).astype(int)
    tt, yy = [], []
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        seg = y[a:b]
        if not np.any(np.isfinite(seg)):
            tt += [t[a], t[b - 1]]
            yy += [np.nan, np.nan]
            continue
        i, j = int(np.nanargmin(seg)), int(np.nanargmax(seg))
        for k in sorted((i, j)):
            tt.append(t[a + k])
            yy.append(seg[k])
    return np.asarray(tt), np.asarray(yy)


def _shade_maneuvers(ax, t_orb: np.ndarray, maneuver: np.ndarray) -> None:
    """Grey bands over the maneuvers (no reference to track there)."""
    if not maneuver.any():
        return
    d = np.diff(np.concatenate([[0], maneuver.astype(int), [0]]))
    for a, b in zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1) - 1, strict=True):
        ax.axvspan(t_orb[a], t_orb[b], color="0.85", lw=0)


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def navigation_figure(history: dict, period_s: float, path: Path) -> Path:
    """Relative position estimation error per ECI axis against the filter's +-3 sigma, and
    the NEES against its chi-square bounds.

    Three panels of estimate minus truth (deputy minus chief) per ECI axis [cm] over the
    filter's +-3 sigma band, each spanning 1.2 times the 99.5th percentile of both; a fourth
    of the NEES [-] on a log scale with the `review_data.nees_bounds` interval (dashed) and
    the expected mean (the 12 states). Time in orbits; every curve thinned by `envelope`.

    Parameters
    ----------
    history : dict of str to numpy.ndarray
        The run's time history, columns of shape (N,): ``t_s`` [s],
        ``est_err_rel_pos_eci_{x,y,z}_m`` and ``est_sigma_rel_pos_eci_{x,y,z}_m`` [m],
        ``nees`` [-].
    period_s : float
        The chief's orbital period [s], the time axis's unit.
    path : pathlib.Path
        The PNG file to write.

    Returns
    -------
    pathlib.Path
        `path`.
    """
    t = history["t_s"] / period_s
    fig, ax = plt.subplots(4, 1, figsize=(9, 8.5), sharex=True)
    for k, a in enumerate(rd.AXES):
        e = history[f"est_err_rel_pos_eci_{a}_m"] * 100.0
        s = 3.0 * history[f"est_sigma_rel_pos_eci_{a}_m"] * 100.0
        ts, hi = envelope(t, s)
        ax[k].fill_between(ts, -hi, hi, color="tab:blue", alpha=0.2, lw=0, label="filter's ±3σ")
        ax[k].plot(*envelope(t, e), lw=0.5, color="k", label="estimate − truth")
        ax[k].set_ylabel(f"ECI {a} error [cm]")
        lim = np.nanpercentile(np.abs(np.concatenate([e, s])), 99.5)
        ax[k].set_ylim(-1.2 * lim, 1.2 * lim)
    ax[0].legend(fontsize=8, loc="upper right")
    ax[0].set_title("Relative position estimation error (deputy − chief, ECI axes) against the filter's ±3σ\n"
                    "(axes span the 99.5th percentile; larger excursions run off them)", fontsize=10)
    nees = np.asarray(history["nees"], dtype=float)
    nees_lo, nees_hi = rd.nees_bounds()
    ok = np.isfinite(nees) & (nees > 0)
    ax[3].semilogy(*envelope(t[ok], nees[ok]), lw=0.5, color="k", label="NEES (12 states)")
    for v in (nees_lo, nees_hi):
        ax[3].axhline(v, color="tab:red", lw=1, ls="--")
    ax[3].axhline(rd.NEES_DOF, color="tab:green", lw=1, label=f"expected mean {rd.NEES_DOF}")
    ax[3].set_ylabel("NEES [-]")
    ax[3].set_xlabel("time [orbits]")
    ax[3].legend(fontsize=8, loc="upper right",
                 title=f"dashed: {100 * rd.NEES_PROBABILITY:.0f} % χ²({rd.NEES_DOF}) bounds {nees_lo:.1f}, {nees_hi:.1f}",
                 title_fontsize=8)
    return _save(fig, path)


def tracking_axes_figure(history: dict, maneuver: np.ndarray, period_s: float, path: Path) -> Path:
    """Tracking error (deputy minus reference) per Hill axis against time, one panel per axis.

    The error [m] is left blank over the maneuvers, which are shaded grey (no reference is
    tracked there); time in orbits; curves thinned by `envelope`.

    Parameters
    ----------
    history : dict of str to numpy.ndarray
        The run's time history, columns of shape (N,): ``t_s`` [s],
        ``rel_pos_hill_{x,y,z}_m`` and ``ref_pos_hill_{x,y,z}_m`` [m].
    maneuver : numpy.ndarray of bool, shape (N,)
        The records flown in a maneuver phase.
    period_s : float
        The chief's orbital period [s], the time axis's unit.
    path : pathlib.Path
        The PNG file to write.

    Returns
    -------
    pathlib.Path
        `path`.
    """
    t = history["t_s"] / period_s
    e = rd.tracking_by_axis(history)
    e[maneuver] = np.nan
    fig, ax = plt.subplots(3, 1, figsize=(9, 6.5), sharex=True)
    for k, a in enumerate(rd.AXES):
        _shade_maneuvers(ax[k], t, maneuver)
        ax[k].plot(*envelope(t, e[:, k]), lw=0.5, color="tab:blue")
        ax[k].set_ylabel(f"{rd.HILL_AXIS_NAMES[a]} ({a}) [m]")
        ax[k].axhline(0, color="k", lw=0.5)
    ax[0].set_title("Tracking error per Hill axis (deputy − reference); grey: maneuvers, no reference")
    ax[2].set_xlabel("time [orbits]")
    return _save(fig, path)


def propellant_figure(history: dict, dry_mass_kg: float, dv_budget_m_s: float | None, period_s: float,
                      path: Path) -> Path:
    """Propellant left and the deputy's mass, and cumulative dV against the budget, over time.

    Top: propellant left (mass minus dry mass) [g], with the deputy's mass [kg] on the
    right-hand axis. Bottom: cumulative dV [m/s]; the budget is drawn as a dashed line once
    the dV used reaches 20 % of it, and otherwise named in the panel's title with the share
    used. Time in orbits.

    Parameters
    ----------
    history : dict of str to numpy.ndarray
        The run's time history, columns of shape (N,): ``t_s`` [s], ``mass_kg`` (the
        deputy's) [kg], ``dv_m_s`` (cumulative) [m/s].
    dry_mass_kg : float
        The deputy's mass without propellant [kg].
    dv_budget_m_s : float or None
        The dV budget [m/s]; None (or 0) shows no budget.
    period_s : float
        The chief's orbital period [s], the time axis's unit.
    path : pathlib.Path
        The PNG file to write.

    Returns
    -------
    pathlib.Path
        `path`.
    """
    t = history["t_s"] / period_s
    fig, ax = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
    m = np.asarray(history["mass_kg"], dtype=float)
    ax[0].plot(t, 1000.0 * (m - dry_mass_kg), color="tab:orange")
    ax[0].set_ylabel("propellant left [g]")
    ax[0].set_title(f"Propellant and mass (deputy dry mass {dry_mass_kg:.3f} kg)")
    right = ax[0].twinx()
    right.plot(t, m, alpha=0)  # same curve on the mass scale, for the right-hand axis only
    right.set_ylabel("deputy mass [kg]")
    ax[1].plot(t, history["dv_m_s"], color="tab:blue", label="cumulative ΔV")
    dv = np.asarray(history["dv_m_s"], dtype=float)
    if dv_budget_m_s and dv[-1] >= 0.2 * dv_budget_m_s:
        ax[1].axhline(dv_budget_m_s, color="tab:red", ls="--", lw=1, label=f"budget {dv_budget_m_s:.2f} m/s")
    elif dv_budget_m_s:
        # A line far above the curve would flatten it; the budget is named instead.
        ax[1].set_title(f"ΔV used: {dv[-1]:.4f} m/s of a {dv_budget_m_s:.2f} m/s budget "
                        f"({100 * dv[-1] / dv_budget_m_s:.2f} %)", fontsize=9)
    ax[1].set_ylabel("cumulative ΔV [m/s]")
    ax[1].set_xlabel("time [orbits]")
    ax[1].legend(fontsize=8, loc="upper left")
    return _save(fig, path)
