"""Figures of a cluster run: the field of one satellite and of the cluster (Kimmich's
Figs. 1-2), distances over time, and the ECI animation (Fig. 4) as a GIF."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from formflight.cluster.simulate import ClusterResults, field, field_constants


def _plt():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _paper_field_gradient_per_km(r_km: np.ndarray) -> np.ndarray:
    """dq/dr of the paper's field (its script: a = (4 - r^2) r^6 with r = 0.2 km, ridge
    3 exp(-0.5 R), R in km) [1/km]; positive = repulsive (field rises away)."""
    a = (4.0 - 0.2**2) * 0.2**6
    return 6.0 * a / r_km**7 - 1.5 * np.exp(-0.5 * r_km)


def plot_field_single(spacing_m: float, keep_out_m: float, path, ridge_length_m: float | None = None,
                      continuation_ratio: float | None = None) -> Path:
    """Fig. 1: the field of one satellite and its gradient against distance.

    Negative values are shown as zero, as the paper does; the gradient is compared with the
    paper's constants.

    Parameters
    ----------
    spacing_m : float
        Spacing d of the formation [m].
    keep_out_m : float
        Keep-out radius [m].
    path : str or pathlib.Path
        The image file to write.
    ridge_length_m : float, optional
        Length of the field's ridge [m] (default: from the spacing).
    continuation_ratio : float, optional
        The run's continuation ratio of the field beyond the ridge; without it the stretched
        curve is left out.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    plt = _plt()
    d = spacing_m
    n = 241
    ax = np.linspace(-3 * d, 3 * d, n)
    X, Y = np.meshgrid(ax, ax)
    pts = np.column_stack([X.ravel(), Y.ravel(), np.zeros(X.size)])
    q, _ = field(pts, np.zeros((1, 3)), d, keep_out_m, ridge_length_m)
    Q = np.clip(q.reshape(X.shape), 0.0, None)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.6))
    im = a1.pcolormesh(X / 1e3, Y / 1e3, Q, shading="auto", cmap="viridis")
    th = np.linspace(0, 2 * np.pi, 200)
    a1.plot(d / 1e3 * np.cos(th), d / 1e3 * np.sin(th), "w--", lw=0.8, label=f"peak, r = d = {d:g} m")
    a1.plot(keep_out_m / 1e3 * np.cos(th), keep_out_m / 1e3 * np.sin(th), "r-", lw=0.8,
            label=f"keep-out {keep_out_m:g} m")
    a1.set_aspect("equal")
    a1.set_xlabel("x_km")
    a1.set_ylabel("y_km")
    a1.set_title("field of one satellite q [-] (negative shown as 0)")
    a1.legend(loc="upper right", fontsize=7)
    fig.colorbar(im, ax=a1)
    # Gradient against distance: ours at the designed spacing and with the working
    # spacing stretched to r / continuation_ratio (the lead-anchored continuation), the paper's.
    r_km = np.logspace(-1, np.log10(600.0), 400)
    k = field_constants(d, keep_out_m, ridge_length_m)
    lam, c = k["lambda"], k["c"]

    def dq(rho):
        return 6 * c / rho**7 - np.exp(-rho / lam) / lam

    ours = dq(r_km * 1e3 / d) / d  # [1/m]
    curves = [(ours, f"designed field, d = {d:g} m", "-")]
    if continuation_ratio:  # the run's field.continuation_ratio; the curve is left out when it is not known
        s = np.maximum(d, r_km * 1e3 / continuation_ratio)
        curves.append((dq(r_km * 1e3 / s) / s, f"stretched to s = max(d, r/{continuation_ratio:g})", "-"))
    paper = _paper_field_gradient_per_km(r_km) / 1e3
    for y, lab, st in [*curves, (paper, "paper's constants (its script)", "--")]:
        a2.loglog(r_km[y < 0], -y[y < 0], st, label=f"{lab}: attracts")
        if np.any(y > 0):
            a2.loglog(r_km[y > 0], y[y > 0], ":", label=f"{lab}: repels")
    for r_t in (204.2, 292.7):
        a2.axvline(r_t, color="0.6", lw=0.6)
    a2.set_ylim(1e-60, 1e2)
    a2.set_xlabel("distance to the satellite r_km")
    a2.set_ylabel("|dq/dr| [1/m]")
    a2.set_title("gradient vs distance (grey: Table 1 start)")
    a2.legend(fontsize=6)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_field_cluster(res: ClusterResults, path, chaser: int | None = None, row: int = -1) -> Path:
    """Fig. 2: the net field of the other satellites seen by a chaser.

    In the chaser's orbit plane (chaser at the origin, green), with the final target (the
    highest peak on the grid, red) and the peak the chaser climbs to (orange).

    Parameters
    ----------
    res : ClusterResults
        A cluster run.
    path : str or pathlib.Path
        The image file to write.
    chaser : int, optional
        Index of the chaser (default: the first that is not the lead).
    row : int
        History row shown.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    plt = _plt()
    cfg = res
    i = chaser if chaser is not None else next(j for j in range(cfg.n_satellites) if j != cfg.lead)
    x = res.states[row]
    ri, vi = x[i, :3], x[i, 3:]
    ex = ri / np.linalg.norm(ri)
    ez = np.cross(ri, vi)
    ez /= np.linalg.norm(ez)
    ey = np.cross(ez, ex)
    M = np.vstack([ex, ey, ez])  # hill_from_eci of the chaser
    others = [j for j in range(cfg.n_satellites) if j != i]
    src = np.array([M @ (x[j, :3] - ri) for j in others])
    src[:, 2] = 0.0
    ext = max(2.0 * cfg.spacing_m, 1.3 * np.abs(src[:, :2]).max())
    n = 241
    g = np.linspace(-ext, ext, n)
    X, Y = np.meshgrid(g, g)
    pts = np.column_stack([X.ravel(), Y.ravel(), np.zeros(X.size)])
    q, _ = field(pts, src, cfg.spacing_m, cfg.keep_out_m, cfg.ridge_length_m)
    Q = q.reshape(X.shape)
    kbest = np.argmax(Q)
    peak = pts[kbest]
    step = M @ res.step_eci_m[row, i] if row != -1 or np.any(res.step_eci_m[row, i]) else np.zeros(3)
    fig, ax = plt.subplots(figsize=(6.4, 5.6))
    im = ax.pcolormesh(X / 1e3, Y / 1e3, np.clip(Q, 0.0, None), shading="auto", cmap="viridis")
    names = res.names
    for j, p in zip(others, src):
        ax.plot(p[0] / 1e3, p[1] / 1e3, "wo", ms=6)
        ax.annotate(names[j], (p[0] / 1e3, p[1] / 1e3), color="w", fontsize=8, xytext=(4, 4),
                    textcoords="offset points")
    ax.plot(0, 0, "gs", ms=8, label=f"{names[i]} (chaser)")
    ax.plot(peak[0] / 1e3, peak[1] / 1e3, "rs", ms=8, label="final target (highest peak)")
    if np.linalg.norm(step) > 0:
        ax.arrow(0, 0, step[0] / 1e3, step[1] / 1e3, color="orange", width=ext / 1e3 / 150,
                 length_includes_head=True, label="intermediate target")
    ax.set_aspect("equal")
    ax.set_xlabel("hill_x_km (radial)")
    ax.set_ylabel("hill_y_km (along-track)")
    ax.set_title(f"net field seen by {names[i]} at t = {res.t_s[row]:.0f} s (negative shown as 0)", fontsize=9)
    ax.legend(fontsize=7, loc="lower right")
    fig.colorbar(im, ax=ax)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_distances(res: ClusterResults, path) -> Path:
    """Pairwise distances (log scale) with the spacing and keep-out, and dV over time.

    Parameters
    ----------
    res : ClusterResults
        A cluster run.
    path : str or pathlib.Path
        The image file to write.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    plt = _plt()
    cfg = res
    D = res.pairwise_distances()
    names = res.names
    t = res.t_s
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    for i in range(len(names)):
        for j in range(i + 1, len(names)):
            a1.semilogy(t, D[:, i, j], lw=0.9, label=f"{names[i]}-{names[j]}" if len(names) <= 6 else None)
    a1.axhline(cfg.spacing_m, color="k", ls="--", lw=0.8, label=f"spacing {cfg.spacing_m:g} m")
    a1.axhspan(0.9 * cfg.spacing_m, 1.1 * cfg.spacing_m, color="0.85", zorder=0)
    a1.axhline(cfg.keep_out_m, color="r", ls=":", lw=0.8, label=f"keep-out {cfg.keep_out_m:g} m")
    if cfg.failure is not None:
        a1.axvline(cfg.failure.t_s, color="m", lw=0.8, label=f"{names[cfg.failure.satellite]} stops")
        a2.axvline(cfg.failure.t_s, color="m", lw=0.8)
    a1.set_ylabel("distance_m")
    a1.legend(fontsize=7, ncol=2)
    a1.set_title(f"pairwise distances (min {res.min_distance_m:.0f} m at t = {res.min_distance_t_s:.0f} s)")
    for i, nm in enumerate(names):
        a2.plot(t, res.dv_cum_m_s[:, i], label=nm if len(names) <= 6 else None)
    a2.set_xlabel("t_s")
    a2.set_ylabel("cumulative dv_m_s")
    if len(names) <= 6:
        a2.legend(fontsize=7)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def detection_time_s(res: ClusterResults, watcher: int) -> float | None:
    """First time at which `watcher`'s guard ignores a satellite.

    Parameters
    ----------
    res : ClusterResults
        A cluster run with a failed satellite.
    watcher : int
        Index of the watching chaser.

    Returns
    -------
    float or None
        The time [s]; None if the guard never excluded a satellite.
    """
    rows = np.flatnonzero(res.ignored_count[:, watcher] > 0)
    return float(res.t_s[rows[0]]) if rows.size else None


def plot_failure_both_ways(blind: ClusterResults, guarded: ClusterResults, path, watcher: int = 1) -> Path:
    """The failed-satellite case both ways.

    The watching chaser's distance to the lead and to the failed satellite, and its
    cumulative dV, when it follows the failed one blindly and when its guard detects and
    excludes it (the detection time marked).

    Parameters
    ----------
    blind : ClusterResults
        The run without the guard.
    guarded : ClusterResults
        The same run with the guard.
    path : str or pathlib.Path
        The image file to write.
    watcher : int
        Index of the watching chaser.

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    ValueError
        When either run has no `[failure]` table.
    """
    plt = _plt()
    f = guarded.failure
    if f is None or blind.failure is None:
        raise ValueError("blind, guarded: both runs must have a [failure] table")
    t_det = detection_time_s(guarded, watcher)
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(8, 7), sharex=True)
    for res, style, label in ((blind, "-", "followed blindly"), (guarded, "--", "detected and excluded")):
        d = res.pairwise_distances()
        a1.semilogy(res.t_s, d[:, res.lead, watcher], "C0" + style, lw=1.0,
                    label=f"{res.names[watcher]} to {res.names[res.lead]}, {label}")
        a1.semilogy(res.t_s, d[:, f.satellite, watcher], "C1" + style, lw=1.0,
                    label=f"{res.names[watcher]} to {res.names[f.satellite]}, {label}")
        a2.plot(res.t_s, res.dv_cum_m_s[:, watcher], "C0" + style, label=f"{res.names[watcher]}, {label}")
    for ax in (a1, a2):
        ax.axvline(f.t_s, color="m", lw=0.8)
        if t_det is not None:
            ax.axvline(t_det, color="g", lw=0.8)
    a1.axhline(guarded.spacing_m, color="k", ls=":", lw=0.8)
    if guarded.scenario.guard is not None:
        a1.axhline(guarded.scenario.guard.bound_m, color="g", ls=":", lw=0.8, label="guard bound")
    det = "never" if t_det is None else f"{t_det - f.t_s:.0f} s after"
    a1.set_title(f"{guarded.names[f.satellite]} fails at t = {f.t_s:.0f} s; excluded {det}")
    a1.set_ylabel("distance_m")
    a1.legend(fontsize=7)
    a2.set_xlabel("t_s")
    a2.set_ylabel("cumulative dv_m_s")
    a2.legend(fontsize=7)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def animate_eci(res: ClusterResults, path, frames: int = 30, fps: int = 5) -> Path:
    """Fig. 4 as a GIF: the satellites in ECI beside their positions in the lead's Hill frame.

    Parameters
    ----------
    res : ClusterResults
        A cluster run.
    path : str or pathlib.Path
        The .gif file to write.
    frames : int
        Frames of the animation.
    fps : int
        Frames per second.

    Returns
    -------
    pathlib.Path
        The file written.
    """
    plt = _plt()
    from matplotlib.animation import PillowWriter

    cfg = res
    names = res.names
    K = len(res.t_s)
    rows = np.unique(np.linspace(0, K - 1, min(frames, K)).round().astype(int))
    P = res.states[:, :, :3] / 1e3
    lead = res.states[:, cfg.lead]
    rel = np.zeros_like(P)
    for k in range(K):
        r, v = lead[k, :3], lead[k, 3:]
        ex = r / np.linalg.norm(r)
        ez = np.cross(r, v)
        ez /= np.linalg.norm(ez)
        M = np.vstack([ex, np.cross(ez, ex), ez])
        rel[k] = (res.states[k, :, :3] - r) @ M.T / 1e3
    # The axes and artists are made once and only their data change per frame (clearing and
    # redrawing the axes cost several times more); a small figure keeps each frame cheap.
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(8, 4))
    th = np.linspace(0, 2 * np.pi, 200)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    a1.fill(6378.1 * np.cos(th), 6378.1 * np.sin(th), color="#cde")
    a1.set_xlim(-8000, 8000)
    a1.set_ylim(-8000, 8000)
    a1.set_aspect("equal")
    a1.set_xlabel("eci_x_km")
    a1.set_ylabel("eci_y_km")
    a2.set_aspect("equal")
    a2.set_xlabel("hill_x_km (radial)")
    a2.set_ylabel("hill_y_km (along-track)")
    a2.set_title("relative to the lead (Hill frame)")
    from matplotlib.ticker import MaxNLocator

    for ax in (a1, a2):  # tick labels are most of a frame's drawing time: keep them few
        ax.xaxis.set_major_locator(MaxNLocator(4))
        ax.yaxis.set_major_locator(MaxNLocator(4))
    n = len(names)
    trail = [a1.plot([], [], color=colors[i % len(colors)], lw=0.5)[0] for i in range(n)]
    dot = [a1.plot([], [], "o", color=colors[i % len(colors)], ms=4)[0] for i in range(n)]
    rtrail = [a2.plot([], [], color=colors[i % len(colors)], lw=0.6)[0] for i in range(n)]
    rdot = [a2.plot([], [], "o", color=colors[i % len(colors)], ms=5, label=names[i] if n <= 6 else None)[0]
            for i in range(n)]
    if n <= 6:
        a2.legend(fontsize=7, loc="upper right")
    title = a1.set_title("ECI, t = 00000 s")
    fig.tight_layout()
    writer = PillowWriter(fps=fps)
    path = Path(path)
    with writer.saving(fig, str(path), dpi=70):
        for k in rows:
            for i in range(n):
                trail[i].set_data(P[: k + 1, i, 0], P[: k + 1, i, 1])
                dot[i].set_data(P[k: k + 1, i, 0], P[k: k + 1, i, 1])
                rtrail[i].set_data(rel[max(0, k - 40): k + 1, i, 0], rel[max(0, k - 40): k + 1, i, 1])
                rdot[i].set_data(rel[k: k + 1, i, 0], rel[k: k + 1, i, 1])
            title.set_text(f"ECI, t = {res.t_s[k]:.0f} s")
            span = max(3.0 * cfg.spacing_m / 1e3, 1.2 * np.abs(rel[k, :, :2]).max())
            a2.set_xlim(-span, span)
            a2.set_ylim(-span, span)
            writer.grab_frame()
    plt.close(fig)
    return path


def write_all(res: ClusterResults, out_dir, animation_frames: int = 30) -> list[Path]:
    """Every cluster figure of a run.

    Parameters
    ----------
    res : ClusterResults
        A cluster run.
    out_dir : str or pathlib.Path
        Directory of the figures.
    animation_frames : int
        Frames of the ECI animation (0: none).

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    out = Path(out_dir)
    cfg = res
    files = [plot_field_single(cfg.spacing_m, cfg.keep_out_m, out / "field_single.png", cfg.ridge_length_m,
                               getattr(cfg, "continuation_ratio", None)),
             plot_field_cluster(res, out / "field_cluster.png", row=len(res.t_s) - 2),
             plot_distances(res, out / "distances.png")]
    if animation_frames > 0:
        files.append(animate_eci(res, out / "eci_animation.gif", frames=animation_frames))
    return files
