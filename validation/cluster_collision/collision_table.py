"""Print the collision-risk Monte Carlo table of docs/models/natural_formations.md ("Safety
under uncertainty") and docs/validation/cluster_navigation.md: the N-sigma check against
navigation errors, 400 geometries x 50 draws, seed 7, 200 m keep-out, 20-sample fits of 1 m
positions 30 s apart, a 3000 s horizon checked every 10 s.

Run:  python validation/cluster_collision/collision_table.py
"""

from __future__ import annotations

from formflight import _core

KEEP_OUT_M, SIGMA_M, FIT_SAMPLES, SAMPLE_STEP_S = 200.0, 1.0, 20, 30.0
HORIZON_S, CHECK_STEP_S, GEOMETRIES, DRAWS, SEED = 3000.0, 10.0, 400, 50, 7


def rows() -> list[str]:
    out = ["| N | unsafe checks (true approach < 200 m) | passed anyway | safe checks | flagged (false alarm) |",
           "|---|---|---|---|---|"]
    for n_sigma in range(5):
        r = _core.cluster_collision_monte_carlo(KEEP_OUT_M, float(n_sigma), SIGMA_M, FIT_SAMPLES, SAMPLE_STEP_S,
                                                HORIZON_S, CHECK_STEP_S, GEOMETRIES, DRAWS, SEED)
        out.append(_row(n_sigma, r))
    return out


def _row(n_sigma: int, r: dict[str, int]) -> str:
    unsafe, safe = r["unsafe_total"], r["safe_total"]
    missed, flagged = r["unsafe_passed"], r["safe_flagged"]
    miss = "0" if missed == 0 else f"{missed} ({100 * missed / unsafe:.2g} %)"
    return f"| {n_sigma} | {unsafe} | {miss} | {safe} | {flagged} ({100 * flagged / safe:.2g} %) |"


if __name__ == "__main__":
    print("\n".join(rows()))
