"""Tracking error against relative-velocity noise (Eyer et al. 2010, Fig. 15), with GPS
velocities in the control state and with the hybrid state of eq. 27.

Shows: with GPS velocities the 1 m requirement is crossed at a few mm/s of noise (the
paper: 2.7 mm/s); the hybrid state is insensitive to it.
"""

from __future__ import annotations

import sys

import matplotlib.pyplot as plt
from _common import out_dir
from formflight.fiona.studies import crossing, velocity_noise_sweep

SIGMAS = [0.0, 0.001, 0.002, 0.003, 0.005, 0.01, 0.02, 0.03]


def main(argv=None):
    d = out_dir(argv)
    recs = velocity_noise_sweep(SIGMAS, orbits=6)
    fig, ax = plt.subplots(figsize=(6, 4))
    curves = {}
    for cs, style in (("gps", "o-"), ("hybrid", "s--")):
        rows = [r for r in recs if r["control_state"] == cs]
        curves[cs] = [r["rms_tracking_error_m"] for r in rows]
        ax.plot([1e3 * r["rel_vel_sigma_m_s"] for r in rows], curves[cs], style,
                label={"gps": "GPS velocities", "hybrid": "hybrid (eq. 27)"}[cs])
    x = crossing(SIGMAS, curves["gps"], 1.0)
    ax.axhline(1.0, color="k", lw=0.8, ls=":", label="1 m requirement")
    ax.axvline(2.7, color="r", lw=0.8, ls="-.", label="paper: 2.7 mm/s")
    ax.set_xlabel("rel_vel_sigma [mm/s]")
    ax.set_ylabel("rms_tracking_error_m [m]")
    ax.set_title("1000 m ATO, 6 orbits, no outages")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(d / "fiona_velocity_noise.png", dpi=110)
    plt.close(fig)
    print(f"GPS-velocity loop crosses 1 m at {1e3 * x:.1f} mm/s (paper 2.7 mm/s); hybrid max "
          f"{max(curves['hybrid']):.3f} m")
    assert 0.002 < x < 0.006 and max(curves["hybrid"]) < 0.15
    return dict(crossing_m_s=x, curves=curves)


if __name__ == "__main__":
    main(sys.argv[1:])
