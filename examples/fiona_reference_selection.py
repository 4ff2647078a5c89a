"""Circular against elliptical reference trajectories as the chief's eccentricity grows
(Eyer et al. 2010, Figs. 8-9): 100 m PCO and 1000 m ATO, dV and tracking error.

Shows: for the PCO the circular reference wins for e < 0.05 (as the paper says); for the
ATO the elliptical reference wins once e exceeds about 0.007, while near e = 0 the J2
noise on the osculating true anomaly makes the circular one better.
"""

from __future__ import annotations

import sys

import matplotlib.pyplot as plt
from _common import out_dir
from formflight.fiona.studies import reference_selection_sweep
from formflight.scenario import Formation

E = [0.0005, 0.002, 0.005, 0.01, 0.02, 0.03, 0.05]


def main(argv=None):
    d = out_dir(argv)
    res = {}
    fig, ax = plt.subplots(2, 2, figsize=(10, 7))
    for row, spec in enumerate((Formation(kind="pco", separation_m=100.0), Formation(kind="ato", separation_m=1000.0))):
        recs = reference_selection_sweep(E, formation=spec, orbits=4)
        res[spec.kind] = recs
        for ref, style in (("circular", "o-"), ("elliptical", "s--")):
            rows = [r for r in recs if r["reference"] == ref]
            ax[row, 0].semilogy([r["e"] for r in rows], [r["rms_tracking_error_m"] for r in rows], style, label=ref)
            ax[row, 1].semilogy([r["e"] for r in rows], [r["dv_per_orbit_m_s"] for r in rows], style, label=ref)
        ax[row, 0].set_ylabel(f"{spec.kind.upper()} {spec.separation_m:.0f} m\nrms_tracking_error_m [m]")
        ax[row, 1].set_ylabel("dv_per_orbit_m_s [m/s]")
        for a in ax[row]:
            a.set_xlabel("chief eccentricity e [-]")
            a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(d / "fiona_reference_selection.png", dpi=110)
    plt.close(fig)

    def err(kind, e, ref):
        return next(r["rms_tracking_error_m"] for r in res[kind] if r["e"] == e and r["reference"] == ref)

    for e in E:
        print(f"e={e:<7} PCO circ {err('pco', e, 'circular'):.3f} ell {err('pco', e, 'elliptical'):.3f} | "
              f"ATO circ {err('ato', e, 'circular'):.3f} ell {err('ato', e, 'elliptical'):.3f}")
    assert all(err("pco", e, "circular") < err("pco", e, "elliptical") for e in E)
    assert all(err("ato", e, "elliptical") < err("ato", e, "circular") for e in E if e >= 0.01)
    assert err("ato", 0.0005, "circular") < err("ato", 0.0005, "elliptical")
    return res


if __name__ == "__main__":
    main(sys.argv[1:])
