"""The deputy's path in the chief's Hill frame (the paper's Fig. 16): the whole mission, and
one panel per phase at its own scale so that a 50 m PCO or a 0.2 m limit cycle is as
legible as the 1000 m ATO. Every panel has one scale on its three axes (equal box
aspect); in the phase panels colour encodes time since the phase started (colorbar)."""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Line3DCollection  # noqa: E402

AXIS_LABELS = ("radial x [m]", "along-track y [m]", "orbit normal z [m]")
MAX_SEGMENTS = 3000


def equal_scale(ax, pts: np.ndarray) -> None:
    """A cube around the points: the same metres per unit length on every axis.

    The cube's side is the largest span of the points (at least 2 mm), its centre theirs.

    Parameters
    ----------
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D
        The 3D axes to set the limits and box aspect of.
    pts : numpy.ndarray, shape (N, 3)
        The points [m]; NaN is ignored.
    """
    lo, hi = np.nanmin(pts, axis=0), np.nanmax(pts, axis=0)
    c, r = 0.5 * (lo + hi), max(0.5 * float(np.max(hi - lo)), 1e-3)
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(c[2] - r, c[2] + r)
    ax.set_box_aspect((1, 1, 1))


def _label(ax, fontsize: float) -> None:
    for setter, lab in zip((ax.set_xlabel, ax.set_ylabel, ax.set_zlabel), AXIS_LABELS, strict=True):
        setter(lab, fontsize=fontsize, labelpad=1)
    ax.tick_params(labelsize=fontsize - 1, pad=0)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(4))


def _thin(idx: np.ndarray, n: int = MAX_SEGMENTS) -> np.ndarray:
    return idx if idx.size <= n else idx[np.unique(np.linspace(0, idx.size - 1, n).astype(int))]


def hill_path(history: dict, phases: list[dict], period_s: float, path) -> object:
    """The deputy's path in the chief's Hill frame: the whole mission, then each phase.

    The first panel draws the whole mission, a colour per phase, the chief at the origin;
    below it, four to a row, one panel per phase about the centre of its own box (named in
    its title with the box's size), coloured by time since the phase started [orbits]. Every
    panel has one scale on its three axes; a phase with fewer than two records is not drawn,
    and each is thinned to at most `MAX_SEGMENTS` points.

    Parameters
    ----------
    history : dict of str to numpy.ndarray
        The mission's time history, columns of shape (N,): ``t_s`` [s], ``phase_row`` (each
        record's summary row), ``rel_pos_hill_{x,y,z}_m`` [m].
    phases : list of dict
        The summary's phase rows; ``"name"`` labels each.
    period_s : float
        The chief's orbital period [s], the colour scale's unit.
    path : pathlib.Path or str
        The PNG file to write.

    Returns
    -------
    pathlib.Path or str
        `path`, as given.
    """
    pos = np.column_stack([history[f"rel_pos_hill_{a}_m"] for a in "xyz"])
    rows = np.asarray(history["phase_row"], dtype=float).astype(int)
    t = np.asarray(history["t_s"], dtype=float)
    shown = [(k, p, np.flatnonzero(rows == k)) for k, p in enumerate(phases)]
    shown = [s for s in shown if s[2].size > 1]
    cols = 4
    nrow = 1 + math.ceil(len(shown) / cols)
    fig = plt.figure(figsize=(13, 4.2 * nrow))
    ax = fig.add_subplot(nrow, 2, 1, projection="3d")
    colors = plt.cm.tab10(np.linspace(0, 1, 10))
    for k, p, idx in shown:
        q = pos[_thin(idx)]
        ax.plot(q[:, 0], q[:, 1], q[:, 2], lw=0.7, color=colors[k % 10], label=p["name"])
    ax.scatter([0], [0], [0], color="k", s=15, label="chief")
    equal_scale(ax, np.vstack([pos, np.zeros((1, 3))]))
    _label(ax, 8)
    ax.set_title("Whole mission, one scale on all axes", fontsize=10)
    fig.legend(*ax.get_legend_handles_labels(), loc="upper left", bbox_to_anchor=(0.55, 0.9), fontsize=9,
               title="phase (colours of the whole-mission panel)")
    norm = plt.Normalize(0.0, max((t[s[2][-1]] - t[s[2][0]]) / period_s for s in shown))
    for n, (_k, p, idx) in enumerate(shown):
        a = fig.add_subplot(nrow, cols, cols + n + 1, projection="3d")
        idx = _thin(idx)
        # About the centre of its own box, named in the title: a 0.2 m limit cycle 1000 m
        # down the track keeps readable tick labels.
        q = pos[idx]
        centre = 0.5 * (np.nanmin(q, axis=0) + np.nanmax(q, axis=0))
        q = q - centre
        seg = np.stack([q[:-1], q[1:]], axis=1)
        lc = Line3DCollection(seg, cmap="viridis", norm=norm, lw=0.8)
        lc.set_array((t[idx[:-1]] - t[idx[0]]) / period_s)
        a.add_collection3d(lc)
        equal_scale(a, q)
        _label(a, 7)
        a.view_init(elev=20, azim=25)
        span = float(np.max(np.nanmax(q, axis=0) - np.nanmin(q, axis=0)))
        a.set_title(f"{p['name']}: box {span:.3g} m about\n({centre[0]:.1f}, {centre[1]:.1f}, {centre[2]:.1f}) m",
                    fontsize=8)
    fig.subplots_adjust(left=0.02, right=0.9, top=0.93, bottom=0.03, wspace=0.15, hspace=0.25)
    return save_with_time_colorbar(fig, norm, (0.93, 0.08, 0.012, 0.45), "time since the phase started [orbits]",
                                   "Deputy relative to the chief in the chief's Hill frame (Fig. 16)", path, 80)


def save_with_time_colorbar(fig, norm, rect: tuple[float, float, float, float], label: str, title: str, path,
                            dpi: int):
    """Write `fig` with a viridis colorbar of `norm` at `rect` (figure fraction) and close it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    norm : matplotlib.colors.Normalize
        The range of the colour scale (the one the figure's time-coloured lines use).
    rect : tuple of (float, float, float, float)
        Left, bottom, width and height of the colorbar, as fractions of the figure.
    label : str
        The colorbar's label.
    title : str
        The figure's overall title.
    path : pathlib.Path or str
        The PNG file to write.
    dpi : int
        Resolution [dots per inch].

    Returns
    -------
    pathlib.Path or str
        `path`, as given.
    """
    fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap="viridis"), cax=fig.add_axes(rect), label=label)
    fig.suptitle(title, fontsize=11)
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path
