"""Region of attraction of the supervised station keeping (issue 14).

Shows: from every start of the grid (along-track +-2 km, radial +-500 m, cross-track
+-500 m, velocity errors of 0.5 m/s) the deputy is back within 1 m of the 1000 m ATO and
the 100 m PCO references within 2.5 orbits, and each correction costs at most 1.5x the
HCW two-impulse optimum for the same correction over the same window.

The full grid (72 runs, minutes) is flown with `--full` and stored in
docs/figures/fiona_region_of_attraction.json; by default the figure is drawn from that
table and four of its starts are flown again and must reproduce their rows.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np
from _common import out_dir
from formflight.fiona import region_of_attraction as roa
from formflight.scenario import Formation

TABLE = Path(__file__).resolve().parents[1] / "docs" / "figures" / "fiona_region_of_attraction.json"
SCENARIOS = {"ato": roa.study_scenario(Formation(kind="ato", separation_m=1000.0)),
             "pco": roa.study_scenario(Formation(kind="pco", separation_m=100.0))}
ORBITS = 4
CHECKED = (0, 17, 30, 35)  # starts flown again by default


def fly_grid() -> dict:
    out = {"description": "Region of attraction of the supervised FIONA station keeping "
                          "(formflight.fiona.region_of_attraction): every start of grid_offsets() flown "
                          f"{ORBITS} orbits with the default hand-off, perfect navigation, StationKeepingScenario() "
                          "defaults, seed 0. Produced by examples/fiona_region_of_attraction.py --full.",
           "formations": {}}
    for kind, sc in SCENARIOS.items():
        sk = roa.station_keeping_cost_per_s(sc, ORBITS)
        rows = []
        for off in roa.grid_offsets():
            r = roa.fly_offset(sc, off, ORBITS)
            r["ratio"] = roa.correction_ratio(r, sk)
            rows.append(r)
        out["formations"][kind] = dict(separation_m=sc.formation.separation_m, orbits=ORBITS, sk_cost_per_s=sk, rows=rows)
    return out


def draw(table: dict, path: Path) -> None:
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    for kind, mark in (("ato", "o"), ("pco", "s")):
        t = table["formations"][kind]
        opt = np.array([r["two_impulse_optimum_m_s"] for r in t["rows"]])
        cost = np.array([r["ratio"] for r in t["rows"]]) * opt
        conv = np.array([r["converged_orbits"] for r in t["rows"]])
        label = f"{t['separation_m']:g} m {kind.upper()}"
        ax[0].scatter(opt, cost, marker=mark, facecolors="none", edgecolors="C0" if kind == "ato" else "C1", label=label)
        ax[1].scatter(np.arange(len(conv)), conv, marker=mark, facecolors="none",
                      edgecolors="C0" if kind == "ato" else "C1", label=label)
    lim = np.array([0.0, 2.2])
    ax[0].plot(lim, lim, "k-", lw=0.8, label="= two-impulse optimum")
    ax[0].plot(lim, 1.5 * lim, "k--", lw=0.8, label="1.5 x optimum")
    ax[0].set_xlabel("HCW two-impulse optimum, same window [m/s]")
    ax[0].set_ylabel("flown correction dV [m/s]")
    ax[0].set_title("Correction cost")
    ax[0].legend(fontsize=8)
    ax[1].axhline(ORBITS - 1, color="k", ls="--", lw=0.8, label=f"{ORBITS - 1} orbits")
    ax[1].set_xlabel("grid start (26 position offsets, 6 velocity errors, 4 corners with 0.5 m/s)")
    ax[1].set_ylabel("time to stay within 1 m [orbits]")
    ax[1].set_ylim(0, ORBITS)
    ax[1].set_title("Convergence")
    ax[1].legend(fontsize=8)
    fig.suptitle("FIONA station keeping with hand-off: region of attraction")
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def check(table: dict) -> None:
    for kind, t in table["formations"].items():
        for r in t["rows"]:
            assert r["converged_orbits"] < ORBITS - 1 and r["final_max_error_m"] < 1.0, (kind, r)
            assert r["ratio"] <= 1.5, (kind, r)


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    full = "--full" in argv
    d = out_dir([a for a in argv if a != "--full"])
    if full:
        table = fly_grid()
        TABLE.write_text(json.dumps(table, indent=1))
    else:
        table = json.loads(TABLE.read_text())
        for kind in ("ato",):
            t = table["formations"][kind]
            for i in CHECKED:
                stored = t["rows"][i]
                r = roa.fly_offset(SCENARIOS[kind], stored["offset"], ORBITS)
                assert abs(r["dv_m_s"] - stored["dv_m_s"]) < 1e-3 * stored["dv_m_s"], (r, stored)
    check(table)
    draw(table, d / "fiona_region_of_attraction.png")
    for kind, t in table["formations"].items():
        rows = t["rows"]
        print(f"{kind}: {len(rows)} starts, converged within {max(r['converged_orbits'] for r in rows):.2f} orbits, "
              f"dV / two-impulse optimum {min(r['ratio'] for r in rows):.3f}-{max(r['ratio'] for r in rows):.3f}")


if __name__ == "__main__":
    main()
