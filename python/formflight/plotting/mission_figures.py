"""Mission figures: the Hill-frame path whole and per phase (Fig. 16;
plotting/hill_path_figures.py), tracking error and cumulative dV, attitude target vectors
over one orbit of the 1000 m ATO and the 100 m PCO (Figs. 11-12;
plotting/attitude_target_figures.py), GPS outage timeline."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from formflight.plotting.attitude_target_figures import attitude_targets  # noqa: E402
from formflight.plotting.hill_path_figures import hill_path  # noqa: E402


def tracking_and_dv(history, phases, period_s, path: Path) -> Path:
    """Tracking error and cumulative dV against time, in two panels.

    Top: the deputy's distance from its reference [m] on a log scale (floored at 0.1 mm),
    left blank over the maneuvers, which are shaded grey. Bottom: cumulative dV [m/s].
    Time in orbits.

    Parameters
    ----------
    history : dict of str to numpy.ndarray
        The mission's time history, columns of shape (N,): ``t_s`` [s], ``phase_row`` (each
        record's summary row), ``tracking_error_m`` [m], ``dv_m_s`` [m/s].
    phases : list of dict
        The summary's phase rows; a ``"kind"`` other than ``"formation"`` is a maneuver.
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
    rows = np.asarray(history["phase_row"], dtype=float).astype(int)
    maneuver = np.isin(rows, [k for k, p in enumerate(phases) if p["kind"] != "formation"])
    err = np.where(maneuver, np.nan, np.maximum(history["tracking_error_m"], 1e-4))
    fig, ax = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
    ax[0].semilogy(t, err, lw=0.3)
    for k, p in enumerate(phases):
        m = np.flatnonzero(rows == k)
        if p["kind"] != "formation" and m.size:
            ax[0].axvspan(t[m[0]], t[m[-1]], color="0.88", lw=0)
    ax[0].set_ylabel("tracking error [m]")
    ax[0].set_title("Distance of the deputy from its reference (grey: maneuvers, no reference) and cumulative ΔV",
                    fontsize=10)
    ax[1].plot(t, history["dv_m_s"])
    ax[1].set_ylabel("cumulative ΔV [m/s]")
    ax[1].set_xlabel("time [orbits]")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def outage_timeline(history, period_s, path: Path, orbits: float = 3.0, mask_deg: float | None = None) -> Path:
    """GPS outages over the first orbits, against time in minutes, with the deputy
    antenna's angle off the zenith that causes them under the geometry model.

    The title gives the share of the whole run spent without GPS data.

    Parameters
    ----------
    history : dict of str to numpy.ndarray
        The run's time history, columns of shape (N,): ``t_s`` [s] and ``gps_available``
        (1 with GPS data, 0 in an outage, a receiver's warm start included); with
        ``axis_eci_{x,y,z}`` and ``deputy_pos_eci_{x,y,z}_m`` the antenna's angle is drawn.
    period_s : float
        The chief's orbital period [s].
    path : pathlib.Path
        The PNG file to write.
    orbits : float
        How many orbits from the start to draw [-].
    mask_deg : float, optional
        The geometry model's mask (``navigation.gps.antenna_mask_deg``), drawn as a line.

    Returns
    -------
    pathlib.Path
        `path`.
    """
    from formflight.mission.gps_outages import antenna_off_zenith_deg

    t = history["t_s"]
    m = t <= orbits * period_s
    fig, ax = plt.subplots(figsize=(11, 2.8))
    ax.fill_between(t[m] / 60.0, 0, 90 * (1 - history["gps_available"][m]), step="post", color="tab:red",
                    alpha=0.35, label="GPS outage (incl. warm start)")
    if "axis_eci_x" in history and "deputy_pos_eci_x_m" in history:
        ax.plot(t[m] / 60.0, antenna_off_zenith_deg(history)[m], color="tab:blue", lw=0.8,
                label="deputy antenna off the zenith [deg]")
    if mask_deg is not None:
        ax.axhline(mask_deg, color="k", ls="--", lw=0.8, label=f"mask {mask_deg:g} deg")
    ax.set_ylim(0, 92)
    ax.set_ylabel("[deg]")
    ax.set_xlabel("time [min]")
    frac = 1 - history["gps_available"].mean()
    ax.set_title(f"GPS outages, first {orbits:g} orbits (whole mission: {100 * frac:.0f} % of the time without data)",
                 fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def _mask_deg(result) -> float | None:
    """The antenna mask when the run's outages follow the geometry, else None."""
    g = result.scenario.navigation.gps
    return float(g.antenna_mask_deg) if g.outages and g.outage_model == "geometry" else None


def _formations(result) -> list[tuple[int, str, float]]:
    """(summary row, kind, separation [m]) of each formation phase of the mission."""
    out = []
    for k, ph in enumerate(result.scenario.phases):
        f = getattr(ph, "formation", None)
        if f is not None and result.phases[k]["kind"] == "formation":
            out.append((k, f.kind, float(f.separation_m)))
    return out


def all_figures(result, out_dir: Path) -> dict[str, Path]:
    """Write every mission figure into `out_dir` (made if missing).

    Parameters
    ----------
    result : MissionResult
        A flown mission (`formflight.mission.run_mission`): its history, firing log, phase
        rows, spec (for the formations' kind and separation) and ``config.period_s`` are read.
    out_dir : pathlib.Path
        Folder of the PNG files (a str is taken too).

    Returns
    -------
    dict of str to pathlib.Path
        ``"hill_path"``, ``"tracking_dv"``, ``"attitude_targets"`` and ``"outages"`` to
        ``hill_path.png``, ``tracking_and_dv.png``, ``attitude_targets.png`` and
        ``outage_timeline.png`` in `out_dir`.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    h, c = result.history, result.config
    names = [p["name"] for p in result.phases]
    return {
        "hill_path": hill_path(h, result.phases, c.period_s, out_dir / "hill_path.png"),
        "tracking_dv": tracking_and_dv(h, result.phases, c.period_s, out_dir / "tracking_and_dv.png"),
        "attitude_targets": attitude_targets(h, result.firings, _formations(result), names, c.period_s,
                                             out_dir / "attitude_targets.png"),
        "outages": outage_timeline(h, c.period_s, out_dir / "outage_timeline.png", mask_deg=_mask_deg(result)),
    }
