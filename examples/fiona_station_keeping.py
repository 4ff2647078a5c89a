"""Fifty orbits of station keeping in the 1000 m ATO and the 100 m PCO, with perfect
navigation and with the full navigation (GPS noise, outages, EKF, hybrid state), beside
the paper's Table 1 (Eyer et al. 2010).

Shows: RMS tracking error below 0.25 m with perfect navigation and below 1 m with the
full navigation; the dV per orbit for each.
"""

from __future__ import annotations

import sys

import formflight as ff
import matplotlib.pyplot as plt
from _common import out_dir
from formflight.scenario import Formation, Navigation, StationKeepingScenario

PAPER = {"ato": (0.0595, 0.236), "pco": (0.0275, 0.0165)}  # dV per orbit [m/s], RMS error [m]


def main(argv=None, orbits: int = 50):
    d = out_dir(argv)
    rows = []
    fig, ax = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for spec in (Formation(kind="ato", separation_m=1000.0), Formation(kind="pco", separation_m=100.0)):
        for label in ("perfect", "hybrid"):
            sc = StationKeepingScenario(formation=spec, orbits=orbits, navigation=Navigation(mode=label))
            r = ff.run(sc)
            rows.append((spec, label, r))
            t = r.history["t_s"] / sc.chief.period_s()
            ax[0 if spec.kind == "ato" else 1].plot(t, r.history["tracking_error_m"], lw=0.4, label=f"{label} navigation")
    for a, spec in zip(ax, ("1000 m ATO", "100 m PCO")):
        a.set_ylabel("tracking_error_m [m]")
        a.set_title(spec, fontsize=9)
        a.legend(fontsize=8)
    ax[1].set_xlabel("orbits")
    fig.tight_layout()
    fig.savefig(d / "fiona_station_keeping.png", dpi=110)
    plt.close(fig)
    print(f"{'formation':<12}{'navigation':<12}{'dV/orbit m/s':>14}{'paper':>9}{'RMS err m':>11}{'paper':>9}")
    for spec, label, r in rows:
        pdv, perr = PAPER[spec.kind]
        print(f"{spec.separation_m:>5.0f} m {spec.kind.upper():<6}{label:<12}{r.summary['dv_per_orbit_m_s']:>14.4f}{pdv:>9.4f}"
              f"{r.summary['rms_tracking_error_m']:>11.4f}{perr:>9.4f}")
        assert r.summary["rms_tracking_error_m"] < (0.25 if label == "perfect" else 1.0)
    return rows


if __name__ == "__main__":
    main(sys.argv[1:])
