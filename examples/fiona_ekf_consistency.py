"""EKF consistency: the average NEES of 50 seeded 10-orbit runs of a 1000 m ATO with GPS
noise and outages, against its 95 % chi-square bounds.

Shows: the filter is consistent (ANEES inside the bounds almost all the time) and its
relative-position error is well below the relative GPS noise.
"""

from __future__ import annotations

import sys

import matplotlib.pyplot as plt
from _common import out_dir
from formflight.fiona.studies import nees_campaign


def main(argv=None, runs: int = 50):
    d = out_dir(argv)
    r = nees_campaign(runs=runs, orbits=10)
    fig, ax = plt.subplots(figsize=(8, 3.5))
    ax.plot(r["t_s"] / 3600, r["anees"], lw=0.6, label=f"average NEES, {runs} runs")
    ax.axhline(r["lower"], color="k", ls=":", lw=0.8, label="95 % bounds")
    ax.axhline(r["upper"], color="k", ls=":", lw=0.8)
    ax.axhline(12, color="g", lw=0.8, label="12 states")
    ax.set_ylim(0, 30)
    ax.set_xlabel("t [h]")
    ax.set_ylabel("ANEES [-]")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(d / "fiona_ekf_consistency.png", dpi=110)
    plt.close(fig)
    print(f"ANEES mean {r['anees_mean']:.2f}, inside [{r['lower']:.2f}, {r['upper']:.2f}] "
          f"{100 * r['fraction_inside']:.1f} % of the time; rel. position error RMS {100 * r['rel_pos_error_rms_m']:.2f} cm")
    assert r["fraction_inside"] > 0.9 and r["rel_pos_error_rms_m"] < 0.035
    return r


if __name__ == "__main__":
    main(sys.argv[1:])
