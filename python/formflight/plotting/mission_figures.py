"""Mission figures: Hill-frame path (Fig. 16), tracking error and cumulative dV, attitude
target vectors over one orbit (Figs. 11-12), GPS outage timeline."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _phase_masks(history, phases):
    idx = history["phase_row"].astype(int)
    return [(k, p, idx == k) for k, p in enumerate(phases)]


def hill_path(history, phases, path: Path) -> Path:
    """The deputy's path in the chief's Hill frame, coloured by phase (3D).

    Parameters
    ----------
    history : dict of str to numpy.ndarray
        The mission's history columns.
    phases : list of dict
        The mission's phase summaries.
    path : pathlib.Path
        The PNG file to write.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    colors = plt.cm.tab10(np.linspace(0, 1, 10))
    for k, p, m in _phase_masks(history, phases):
        if m.any():
            ax.plot(history["rel_pos_hill_x_m"][m], history["rel_pos_hill_y_m"][m], history["rel_pos_hill_z_m"][m],
                    lw=0.5, color=colors[k % 10], label=p["name"])
    ax.scatter([0], [0], [0], color="k", s=20, label="chief")
    ax.set_xlabel("rel_pos_hill_x_m [m]")
    ax.set_ylabel("rel_pos_hill_y_m [m]")
    ax.set_zlabel("rel_pos_hill_z_m [m]")
    ax.set_title("Deputy relative to chief, Hill frame, whole mission")
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def tracking_and_dv(history, period_s, path: Path) -> Path:
    """Tracking error (log scale) and cumulative dV over the mission.

    Parameters
    ----------
    history : dict of str to numpy.ndarray
        The mission's history columns.
    period_s : float
        The chief's orbital period [s] (the time axis is in orbits).
    path : pathlib.Path
        The PNG file to write.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    t = history["t_s"] / period_s
    fig, ax = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
    ax[0].semilogy(t, np.maximum(history["tracking_error_m"], 1e-4), lw=0.3)
    ax[0].set_ylabel("tracking_error_m [m]")
    ax[0].set_title("Tracking error (formations; 0 during maneuvers) and cumulative dV")
    ax[1].plot(t, history["dv_m_s"])
    ax[1].set_ylabel("dv_m_s [m/s]")
    ax[1].set_xlabel("t [orbits]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def attitude_targets(history, phases, period_s, record_s, path: Path) -> Path:
    """Targets over the second orbit of the first ATO and the first PCO formation.

    Parameters
    ----------
    history : dict of str to numpy.ndarray
        The mission's history columns.
    phases : list of dict
        The mission's phase summaries.
    period_s : float
        The chief's orbital period [s].
    record_s : float
        The history's record period [s].
    path : pathlib.Path
        The PNG file to write.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    fig = plt.figure(figsize=(10, 4.6))
    n = int(round(period_s / record_s))
    shown = 0
    for kind in ("ATO", "PCO"):
        for _k, p, m in _phase_masks(history, phases):
            if p["kind"] == "formation" and kind in p["name"]:
                ii = np.flatnonzero(m)[n:2 * n]
                if len(ii) == 0:
                    ii = np.flatnonzero(m)[:n]
                tgt = np.column_stack([history[f"target_eci_{c}"][ii] for c in "xyz"])
                ax = fig.add_subplot(1, 2, shown + 1, projection="3d")
                step = max(1, len(tgt) // 120)
                z = np.zeros(len(tgt[::step]))
                ax.quiver(z, z, z, *tgt[::step].T, length=1.0, linewidth=0.5,
                          color=plt.cm.viridis(np.linspace(0, 1, len(z))))
                ax.set_xlim(-1, 1), ax.set_ylim(-1, 1), ax.set_zlim(-1, 1)
                ax.set_title(f"{p['name']}: attitude targets (ECI), one orbit", fontsize=9)
                shown += 1
                break
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def outage_timeline(history, period_s, path: Path, orbits: float = 3.0) -> Path:
    """GPS outages (with warm starts) over the first orbits.

    Parameters
    ----------
    history : dict of str to numpy.ndarray
        The mission's history columns.
    period_s : float
        The chief's orbital period [s].
    path : pathlib.Path
        The PNG file to write.
    orbits : float
        Orbits shown.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    t = history["t_s"]
    m = t <= orbits * period_s
    fig, ax = plt.subplots(figsize=(9, 2.2))
    ax.fill_between(t[m] / 60.0, 0, 1 - history["gps_available"][m], step="post", color="tab:red", alpha=0.7,
                    label="GPS outage (incl. warm start)")
    ax.set_yticks([])
    ax.set_xlabel("t [min]")
    frac = 1 - history["gps_available"].mean()
    ax.set_title(f"GPS outages, first {orbits:g} orbits (whole mission: {100 * frac:.0f} % of the time without data)",
                 fontsize=9)
    ax.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def all_figures(result, out_dir: Path) -> dict[str, Path]:
    """Every mission figure of a result.

    Parameters
    ----------
    result : MissionResult
        A mission run.
    out_dir : pathlib.Path
        Directory of the figures.

    Returns
    -------
    dict of str to pathlib.Path
        Figure name to file.
    """
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    h, c = result.history, result.config
    return {
        "hill_path": hill_path(h, result.phases, out_dir / "hill_path.png"),
        "tracking_dv": tracking_and_dv(h, c.period_s, out_dir / "tracking_and_dv.png"),
        "attitude_targets": attitude_targets(h, result.phases, c.period_s, c.record_period_s, out_dir / "attitude_targets.png"),
        "outages": outage_timeline(h, c.period_s, out_dir / "outage_timeline.png"),
    }
