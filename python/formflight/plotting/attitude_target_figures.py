"""Attitude target vectors over one orbit (the paper's Figs. 11 and 12): the thrust axis
FIONA asks the attitude controller for at each firing, drawn from the origin, for the
1000 m ATO (Fig. 11) and the 100 m PCO (Fig. 12). The paper draws them in the inertial
frame from the formation's start (t = 0, before the limit cycle settles), colour encoding
time since the formation started (colorbar); the second column gives the same vectors'
direction in the chief's Hill frame against time, where their pattern can be read."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Line3DCollection  # noqa: E402

from formflight.frames import hill_from_eci  # noqa: E402
from formflight.plotting.hill_path_figures import save_with_time_colorbar  # noqa: E402

# The paper's figures: (kind, separation [m], figure number).
PAPER_FIGURES = (("ato", 1000.0, 11), ("pco", 100.0, 12))


def pick_formations(formations: list[tuple[int, str, float]]) -> list[tuple[int, int]]:
    """(phase row, figure number) of the paper's two formations among (row, kind,
    separation): the one of the paper's separation, else the largest of that kind.

    Parameters
    ----------
    formations : list of tuple of (int, str, float)
        Summary row, kind (``"ato"``, ``"pco"``, ...) and separation [m] of each formation
        phase.

    Returns
    -------
    list of tuple of (int, int)
        Summary row and figure number: the ATO's (11), then the PCO's (12); a kind the list
        lacks is left out.

    Examples
    --------
    >>> from formflight.plotting.attitude_target_figures import pick_formations
    >>> pick_formations([(1, "pco", 50.0), (3, "ato", 1000.0), (5, "pco", 200.0)])
    [(3, 11), (5, 12)]
    """
    out = []
    for kind, sep, fig_no in PAPER_FIGURES:
        same = [f for f in formations if f[1] == kind]
        if not same:
            continue
        exact = [f for f in same if abs(f[2] - sep) < 1e-6]
        out.append(((exact or sorted(same, key=lambda f: -f[2]))[0][0], fig_no))
    return out


def _targets(history: dict, firings: dict, row: int, period_s: float):
    """Targets at the firings of the formation's first orbit: times [orbits since the
    formation started], ECI unit vectors, the same in the Hill frame, and the thrust as
    flown (the firing log's direction, errors included; None without it) in the Hill frame."""
    t = np.asarray(history["t_s"], dtype=float)
    rows = np.asarray(history["phase_row"], dtype=float).astype(int)
    idx = np.flatnonzero(rows == row)
    t0 = t[idx[0]]
    ft = np.asarray(firings["t_start_s"], dtype=float)
    sel = (np.asarray(firings["phase_row"]).astype(int) == row) & (ft < t0 + period_s)
    i = np.clip(np.searchsorted(t, ft[sel], side="right") - 1, 0, t.size - 1)
    eci = np.column_stack([history[f"target_eci_{a}"][i] for a in "xyz"])
    chief = np.column_stack([history[f"chief_{q}_eci_{a}_{u}"][i] for q, u in (("pos", "m"), ("vel", "m_s"))
                             for a in "xyz"])
    hill = np.array([hill_from_eci(c) @ v for c, v in zip(chief, eci, strict=True)]).reshape(-1, 3)
    flown = None
    if "dir_eci_x" in firings:
        d = np.column_stack([np.asarray(firings[f"dir_eci_{a}"], dtype=float)[sel] for a in "xyz"])
        flown = np.array([hill_from_eci(c) @ v for c, v in zip(chief, d, strict=True)]).reshape(-1, 3)
    return (ft[sel] - t0) / period_s, eci, hill, flown


def _vectors(ax, vec: np.ndarray, tt: np.ndarray, norm, labels: tuple[str, str, str]) -> None:
    seg = np.stack([np.zeros_like(vec), vec], axis=1)
    lc = Line3DCollection(seg, cmap="viridis", norm=norm, lw=0.8)
    lc.set_array(tt)
    ax.add_collection3d(lc)
    for setter in (ax.set_xlim, ax.set_ylim, ax.set_zlim):
        setter(-1, 1)
    ax.set_box_aspect((1, 1, 1))
    for setter, lab in zip((ax.set_xlabel, ax.set_ylabel, ax.set_zlabel), labels, strict=True):
        setter(lab, fontsize=8, labelpad=1)
    ax.tick_params(labelsize=7, pad=0)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(5))


def _hill_angles(ax, hill: np.ndarray, tt: np.ndarray, flown: np.ndarray | None = None) -> None:
    """In-plane angle from the radial axis toward along-track, and out-of-plane angle [deg],
    of the targets (dots) and of the thrust as flown (rings)."""
    ax.plot(tt, np.degrees(np.arctan2(hill[:, 1], hill[:, 0])), ".", ms=4, label="target: in-plane angle from radial")
    ax.plot(tt, np.degrees(np.arcsin(np.clip(hill[:, 2], -1, 1))), ".", ms=4, label="target: angle out of the orbit plane")
    if flown is not None and len(flown):
        ax.plot(tt, np.degrees(np.arctan2(flown[:, 1], flown[:, 0])), "o", ms=5, mfc="none", mew=0.6,
                color="tab:blue", label="flown: in-plane")
        ax.plot(tt, np.degrees(np.arcsin(np.clip(flown[:, 2], -1, 1))), "o", ms=5, mfc="none", mew=0.6,
                color="tab:orange", label="flown: out of plane")
    ax.set_ylim(-180, 180)
    ax.set_yticks(range(-180, 181, 90))
    ax.set_xlabel("time since the formation started [orbits]", fontsize=8)
    ax.set_ylabel("thrust axis in the Hill frame [deg]", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")


def attitude_targets(history: dict, firings: dict, formations: list[tuple[int, str, float]], names: list[str],
                     period_s: float, path):
    """Attitude target vectors over the first orbit of the paper's ATO and PCO (Figs. 11-12),
    with the thrust as flown beside them.

    One row per formation `pick_formations` finds: left, the unit thrust axis asked for at
    each firing of the formation's first orbit, drawn from the origin in ECI and coloured by
    time since the formation started [orbits]; right, the same vectors' in-plane angle from
    the radial axis toward along-track and their angle out of the orbit plane in the chief's
    Hill frame [deg], against time, and (rings) the same angles of the thrust as flown, the
    firing log's direction with every error; the title gives their angle from the target.
    A firing's target is the record's at or before its start.

    Parameters
    ----------
    history : dict of str to numpy.ndarray
        The mission's time history, columns of shape (N,): ``t_s`` [s], ``phase_row``,
        ``target_eci_{x,y,z}`` (unit thrust axis, ECI) [-], ``chief_pos_eci_{x,y,z}_m`` [m],
        ``chief_vel_eci_{x,y,z}_m_s`` [m/s].
    firings : dict of str to numpy.ndarray
        The firing log, columns of shape (F,): ``t_start_s`` [s], ``phase_row`` and
        (optional) ``dir_eci_{x,y,z}`` (thrust as flown, unit vector) [-].
    formations : list of tuple of (int, str, float)
        Summary row, kind and separation [m] of each formation phase.
    names : list of str
        Phase names by summary row, for the titles.
    period_s : float
        The chief's orbital period [s]: the span drawn and the time unit.
    path : pathlib.Path or str
        The PNG file to write.

    Returns
    -------
    pathlib.Path or str
        `path`, as given.
    """
    picks = pick_formations(formations)
    fig = plt.figure(figsize=(11, 4.6 * max(len(picks), 1)))
    norm = plt.Normalize(0.0, 1.0)
    for n, (row, fig_no) in enumerate(picks):
        tt, eci, hill, flown = _targets(history, firings, row, period_s)
        a = fig.add_subplot(len(picks), 2, 2 * n + 1, projection="3d")
        _vectors(a, eci, tt, norm, ("ECI x [-]", "ECI y [-]", "ECI z [-]"))
        a.set_title(f"Fig. {fig_no}: {names[row]}, targets in ECI\n({len(tt)} firings)", fontsize=9)
        b = fig.add_subplot(len(picks), 2, 2 * n + 2)
        _hill_angles(b, hill, tt, flown)
        off = ""
        if flown is not None and len(flown):
            ang = np.degrees(np.arccos(np.clip(np.sum(flown * hill, axis=1), -1.0, 1.0)))
            off = f"\n(flown off target: median {np.median(ang):.2f} deg, max {ang.max():.2f} deg)"
        b.set_title(f"{names[row]}, Hill frame: targets and thrust as flown{off}", fontsize=9)
    fig.subplots_adjust(left=0.02, right=0.97, top=0.9, bottom=0.08, wspace=0.6, hspace=0.35)
    return save_with_time_colorbar(fig, norm, (0.42, 0.15, 0.012, 0.6), "time since the formation started [orbits]",
                                   "Attitude target vectors (unit thrust axis) over the first orbit of a formation",
                                   path, 85)
