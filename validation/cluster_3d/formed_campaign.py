"""How the 3D clusters of 6 and 12 satellites end, over many seeds: formed by what measure.

The 3D campaign of tests/test_cluster_campaign_3d.py and tests/test_cluster_3d.py (the
same scenario: chasers at random within 50 km of the lead, 15 000 s, field guidance with
max_step_m 20 km). For every run it records, at the end and over the last 5000 s:

- the worst nearest-neighbour error |nn / d - 1| (issue 8's 10 % measure);
- the smallest distance ever between two satellites (the keep-out is 200 m);
- whether the satellites closer than 1.2 d join into one cluster;
- how much the shape still moves: the largest change of a neighbour distance (a pair
  closer than 1.2 d at the end) over the last 5000 s;
- each chaser's distance to the peak of its own field built from the others' positions,
  found independently of formflight by field_peaks.py (numpy and scipy), at the end and
  at 1000 s intervals over the last 5000 s: the cluster is a fixed point of the guidance
  when every chaser sits at its peak, up to the guidance loop's lag (`loop_lag_m`).

Writes formed_campaign_<label>.json beside this file. Run with the formflight to measure
(label: the nalgebra it was built with; about 1 minute for 100 seeds), then print the
table of docs/models/cluster_navigation.md from the stored files:
    python validation/cluster_3d/formed_campaign.py --label nalgebra-0.35 --seeds 100
    python validation/cluster_3d/formed_campaign.py --summarize
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import field_peaks  # noqa: E402

MU = 3.986004415e14  # EGM2008 GM [m^3/s^2], the campaign's point-mass gravity
REPLAN_S, T_F_S = 30.0, 200.0  # the scenario defaults: re-planning period, CW transfer time
WINDOW_S = 5000.0  # the end window over which settling is judged
LINK = 1.2  # satellites closer than LINK * d count as neighbours
# A chaser is at its fixed point when it lies within its loop lag plus this of its field
# peak. The sensor noise scatters that residual by -14/+17 m (1st-99th percentile of the
# 1600 chasers per build in formed_campaign_*.json); one moving between places is 60-360 m off.
FIXED_POINT_TOL_M = 50.0


def campaign_scenario(n_satellites: int):
    """The 3D campaign's scenario (as tests/test_cluster_campaign_3d.py runs it)."""
    from formflight.cluster import circular_state
    from formflight.scenario.cluster import (
        ClusterScenario,
        PotentialField,
        RandomCluster,
        Satellite,
    )

    lead = circular_state([6878e3, 0.0, 0.0])
    return ClusterScenario(
        dims=3, duration_s=15000.0, figures=False, animation_frames=0,
        satellites=[Satellite(name="lead", role="lead", pos_x_m=float(lead[0]), pos_y_m=float(lead[1]))],
        random=RandomCluster(count=n_satellites - 1, radius_m=50e3, min_separation_m=1000.0),
        field=PotentialField(max_step_m=20e3))


def hill_axes(state: np.ndarray) -> np.ndarray:
    """Rows: the Hill x (radial), y, z (angular momentum) axes of a state, in ECI."""
    x = state[:3] / np.linalg.norm(state[:3])
    z = np.cross(state[:3], state[3:])
    z /= np.linalg.norm(z)
    return np.array([x, np.cross(z, x), z])


def hcw_stm(n: float, t: float) -> np.ndarray:
    """Clohessy-Wiltshire state transition over t at orbit rate n (x radial, y along-track)."""
    c, s = math.cos(n * t), math.sin(n * t)
    return np.array([
        [4 - 3 * c, 0, 0, s / n, 2 * (1 - c) / n, 0],
        [6 * (s - n * t), 1, 0, -2 * (1 - c) / n, (4 * s - 3 * n * t) / n, 0],
        [0, 0, c, 0, 0, s / n],
        [3 * n * s, 0, 0, c, 2 * s, 0],
        [-6 * n * (1 - c), 0, 0, -2 * s, 4 * c - 3, 0],
        [0, 0, -n * s, 0, 0, c]])


def loop_lag_m(hill_pos: np.ndarray, n: float) -> np.ndarray:
    """How far the guidance loop holds a chaser from its intermediate target, (N,) [m].

    A chaser held still in the lead's Hill frame at x needs a thrust against the gravity
    gradient. The guidance gives it one only through its step: every REPLAN_S it adds the
    CW velocity that would take it to its target, the step Delta ahead, in T_F_S as if it
    were at rest relative to the target (the comoving target takes the chaser's own
    velocity; the sensed motion of a still lead adds nothing). Stationary under the CW
    coast over REPLAN_S (position and velocity repeat): v+ = Phi_rv^-1 (I - Phi_rr) x,
    and the impulse v+ - v- = (I - Phi_vv) v+ - Phi_vr x must equal K Delta with
    K = Phi_rv(T_F_S)^-1 Phi_rr(T_F_S). Near a peak the step is as long as the peak
    distance, so |Delta| is the distance at which the chaser rests from its peak.
    """
    p, f = hcw_stm(n, REPLAN_S), hcw_stm(n, T_F_S)
    k = np.linalg.solve(f[:3, 3:], f[:3, :3])
    out = np.zeros(len(hill_pos))
    for i, x in enumerate(hill_pos):
        v_plus = np.linalg.solve(p[:3, 3:], (np.eye(3) - p[:3, :3]) @ x)
        out[i] = np.linalg.norm(np.linalg.solve(k, (np.eye(3) - p[3:, 3:]) @ v_plus - p[3:, :3] @ x))
    return out


def connected(adj: np.ndarray) -> bool:
    """Whether the graph of adjacency matrix `adj` is connected."""
    seen, todo = {0}, [0]
    while todo:
        i = todo.pop()
        for j in np.flatnonzero(adj[i]):
            if int(j) not in seen:
                seen.add(int(j))
                todo.append(int(j))
    return len(seen) == adj.shape[0]


def fixed_point_residual_m(res, row: int = -1) -> np.ndarray:
    """Each chaser's distance to its own field peak less its loop lag, at a history row, (N-1,) [m]."""
    st = res.states[row]
    rel = st[:, :3] - st[res.lead, :3]
    off = field_peaks.peak_offsets(rel, res.spacing_m, res.lead)
    n = math.sqrt(MU / np.linalg.norm(st[res.lead, :3]) ** 3)
    lag = loop_lag_m(rel @ hill_axes(st[res.lead]).T, n)
    return np.delete(off - lag, res.lead)


def formed_metrics(res) -> dict:
    """The measures of one run's end (see the module docstring); distances in metres."""
    d = res.spacing_m
    lead = res.lead
    err = res.formation_error()
    window = res.t_s >= res.t_s[-1] - WINDOW_S
    pair = res.pairwise_distances()
    near = pair[-1] < LINK * d
    np.fill_diagonal(near, False)
    shape_move = float(np.abs(pair[window] - pair[-1])[:, near].max())
    rows = [int(np.searchsorted(res.t_s, t)) for t in np.arange(res.t_s[-1] - WINDOW_S, res.t_s[-1] + 1, 1000.0)]
    offsets = {}
    for k in rows:
        rel = res.states[k, :, :3] - res.states[k, lead, :3]
        offsets[k] = field_peaks.peak_offsets(rel, d, lead)
    end = res.states[-1]
    n = math.sqrt(MU / np.linalg.norm(end[lead, :3]) ** 3)
    hill = (end[:, :3] - end[lead, :3]) @ hill_axes(end[lead]).T
    lag = loop_lag_m(hill, n)
    off_end = offsets[rows[-1]]
    chasers = np.arange(res.n_satellites) != lead
    fixed_point = bool(np.all(off_end[chasers] - lag[chasers] < FIXED_POINT_TOL_M))
    return {
        "formed": bool(res.error is None and res.min_distance_m > res.keep_out_m and connected(near) and fixed_point),
        "fixed_point": fixed_point,
        "seed": res.seed,
        "error": res.error,
        "nn_error_end": float(err[-1]),
        "nn_error_window_max": float(err[window].max()),
        "nn_error_window_min": float(err[window].min()),
        "min_distance_m": float(res.min_distance_m),
        "connected_end": connected(near),
        "shape_change_window_m": shape_move,
        "peak_offset_end_m": off_end[chasers].tolist(),
        "loop_lag_end_m": lag[chasers].tolist(),
        "peak_offset_window_max_m": float(max(o.max() for o in offsets.values())),
        "dist_to_lead_end_m": np.linalg.norm(hill, axis=1)[chasers].tolist(),
    }


def summarize() -> None:
    """Print the table of docs/models/cluster_navigation.md ("3D clusters") from the JSON files."""
    for path in sorted(HERE.glob("formed_campaign_*.json")):
        data = json.loads(path.read_text())
        for n_sat, runs in data["campaigns"].items():
            nn = np.array([r["nn_error_end"] for r in runs])
            win = np.array([r["nn_error_window_max"] for r in runs])
            fixed = np.array([r["fixed_point"] for r in runs])
            resid = np.concatenate([np.subtract(r["peak_offset_end_m"], r["loop_lag_end_m"]) for r in runs])
            moving = sum(r["shape_change_window_m"] > 100.0 for r in runs)
            pct = np.percentile(100 * nn, [50, 90, 100])
            print(f"| {data['label']} | {n_sat} | {sum(r['formed'] for r in runs)} of {len(runs)} "
                  f"| {pct[0]:.1f} / {pct[1]:.1f} / {pct[2]:.1f} % | {np.sum(nn >= 0.1)} | {np.sum(win >= 0.1)} "
                  f"({100 * win.max():.1f} %) | {100 * nn[fixed].max():.1f} % | {moving} "
                  f"| {np.percentile(resid, 1):.0f} / {np.percentile(resid, 99):.0f} m "
                  f"| {min(r['min_distance_m'] for r in runs):.0f} m |")
            print("   not at their fixed point:", [(r["seed"], round(max(r["peak_offset_end_m"]))) for r in runs
                                                  if not r["fixed_point"]])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--label", help="what the measured formflight was built with")
    ap.add_argument("--seeds", type=int, default=100)
    ap.add_argument("--summarize", action="store_true", help="print the docs' table from the stored files")
    args = ap.parse_args()
    if args.summarize:
        summarize()
        return
    if not args.label:
        ap.error("--label is needed to measure")
    from formflight.cluster import run_cluster

    out = {"source": __doc__.splitlines()[0], "label": args.label, "window_s": WINDOW_S, "link": LINK,
           "campaigns": {}}
    for n_sat in (6, 12):
        runs = [formed_metrics(run_cluster(campaign_scenario(n_sat), seed)) for seed in range(args.seeds)]
        out["campaigns"][str(n_sat)] = runs
        nn = np.array([r["nn_error_end"] for r in runs])
        win = np.array([r["nn_error_window_max"] for r in runs])
        formed = np.array([r["formed"] for r in runs])
        print(f"{n_sat} satellites: formed {formed.sum()} of {len(runs)}; worst nn error at the end median "
              f"{np.median(nn):.3f}, max {nn.max():.3f}, >= 10 %: {np.sum(nn >= 0.10)}; over the last "
              f"{WINDOW_S:.0f} s >= 10 %: {np.sum(win >= 0.10)}; formed runs' max {nn[formed].max():.3f}")
    (HERE / f"formed_campaign_{args.label}.json").write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
