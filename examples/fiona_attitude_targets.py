"""Attitude target vectors over one orbit (Eyer et al. 2010, Figs. 11-12): the unit
thrust directions FIONA sends to the attitude control, in ECI, for a 1000 m ATO and a
100 m PCO, from the start on the reference (so the first targets are the transient).

Shows: every target is a unit vector; the ATO thrusts in the orbit plane, the PCO also
out of it.
"""

from __future__ import annotations

import sys

import matplotlib.pyplot as plt
import numpy as np
from _common import out_dir
from formflight.fiona import FionaConfig, FormationSpec, run_station_keeping
from formflight.frames import hill_from_eci

CHIEF = ("chief_pos_eci_x_m", "chief_pos_eci_y_m", "chief_pos_eci_z_m",
         "chief_vel_eci_x_m_s", "chief_vel_eci_y_m_s", "chief_vel_eci_z_m_s")


def main(argv=None):
    d = out_dir(argv)
    cfg = FionaConfig()
    fig = plt.figure(figsize=(10, 4.8))
    medians = {}
    for k, spec in enumerate((FormationSpec("ato", 1000.0), FormationSpec("pco", 100.0))):
        r = run_station_keeping(cfg, spec, 2, settle_orbits=0.0)
        h = r.history
        n = int(cfg.period_s / cfg.record_period_s)
        tgt = np.column_stack([h[f"target_eci_{c}"] for c in "xyz"])[:n]
        chief = np.column_stack([h[c] for c in CHIEF])[:n]
        normal = np.array([hill_from_eci(c)[2] for c in chief])
        oop = np.abs(np.sum(tgt * normal, axis=1))
        medians[spec.kind] = float(np.median(oop))
        assert np.allclose(np.linalg.norm(tgt, axis=1), 1.0, atol=1e-12)
        ax = fig.add_subplot(1, 2, k + 1, projection="3d")
        step = max(1, n // 120)
        z = np.zeros(len(tgt[::step]))
        ax.quiver(z, z, z, tgt[::step, 0], tgt[::step, 1], tgt[::step, 2], length=1.0, linewidth=0.6,
                  color=plt.cm.viridis(np.linspace(0, 1, len(z))))
        ax.set_xlim(-1, 1), ax.set_ylim(-1, 1), ax.set_zlim(-1, 1)
        ax.set_xlabel("x_eci"), ax.set_ylabel("y_eci"), ax.set_zlabel("z_eci")
        ax.set_title(f"{spec.separation_m:.0f} m {spec.kind.upper()}: target_eci over one orbit", fontsize=9)
    fig.tight_layout()
    fig.savefig(d / "fiona_attitude_targets.png", dpi=110)
    plt.close(fig)
    print(f"median |target . orbit normal|: ATO {medians['ato']:.3f}, PCO {medians['pco']:.3f}")
    assert medians["ato"] < 0.05 and medians["pco"] > 0.2
    return medians


if __name__ == "__main__":
    main(sys.argv[1:])
