"""The decaying failed satellite (Kimmich 2009's second failure case) as a figure: what the
watching chaser does when it follows the failed one blindly and when its residual monitor
excludes it, beside the failed satellite's decay."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from formflight.cluster.simulate import ClusterResults
from formflight.plotting.cluster_figures import _plt, detection_time_s


def _radial_offset_m(res: ClusterResults, j: int) -> np.ndarray:
    # Radius of satellite j minus the lead's: its altitude above the lead [m].
    return np.linalg.norm(res.states[:, j, :3], axis=1) - np.linalg.norm(res.states[:, res.lead, :3], axis=1)


def plot_failure_decay(blind: ClusterResults, detected: ClusterResults, path, watcher: int = 1) -> Path:
    """The decay case both ways: distances, altitudes above the lead, the watcher's dV.

    Parameters
    ----------
    blind : ClusterResults
        The run in which the watcher follows the failed satellite.
    detected : ClusterResults
        The same run with the residual monitor (`[monitor]`).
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
    f = detected.failure
    if f is None or blind.failure is None:
        raise ValueError("blind, detected: both runs must have a [failure] table")
    t_det = detection_time_s(detected, watcher)
    fig, (a1, a2, a3) = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    for res, style, label in ((blind, "-", "followed blindly"), (detected, "--", "detected and excluded")):
        d = res.pairwise_distances()
        a1.semilogy(res.t_s, d[:, res.lead, watcher], "C0" + style, lw=1.0,
                    label=f"{res.names[watcher]} to {res.names[res.lead]}, {label}")
        a1.semilogy(res.t_s, d[:, f.satellite, watcher], "C1" + style, lw=1.0,
                    label=f"{res.names[watcher]} to {res.names[f.satellite]}, {label}")
        a2.plot(res.t_s, _radial_offset_m(res, watcher) / 1e3, "C0" + style, lw=1.0,
                label=f"{res.names[watcher]}, {label}")
        a3.plot(res.t_s, res.dv_cum_m_s[:, watcher], "C0" + style, label=f"{res.names[watcher]}, {label}")
    decay_km = _radial_offset_m(detected, f.satellite) / 1e3
    a2.plot(detected.t_s, decay_km, "C1", lw=1.2, label=f"{detected.names[f.satellite]} (failed, decaying)")
    # The gathering starts hundreds of km out: scale the altitudes to the time after the failure.
    after = detected.t_s >= f.t_s
    lim = 1.2 * max(np.abs(decay_km[after]).max(), np.abs(_radial_offset_m(blind, watcher)[after]).max() / 1e3)
    a2.set_ylim(-lim, lim)
    for ax in (a1, a2, a3):
        ax.axvline(f.t_s, color="m", lw=0.8)
        if t_det is not None:
            ax.axvline(t_det, color="g", lw=0.8)
    a1.axhline(detected.spacing_m, color="k", ls=":", lw=0.8)
    det = "never" if t_det is None else f"{t_det - f.t_s:.0f} s after"
    a1.set_title(f"{detected.names[f.satellite]} fails and decays at t = {f.t_s:.0f} s; excluded {det}")
    a1.set_ylabel("distance_m")
    a1.legend(fontsize=7)
    a2.set_ylabel("radius above the lead_km")
    a2.legend(fontsize=7)
    a3.set_xlabel("t_s")
    a3.set_ylabel("cumulative dv_m_s")
    a3.legend(fontsize=7)
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
