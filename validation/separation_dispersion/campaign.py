"""The first formation's entry under a dispersed spring separation: a Monte Carlo.

The canx45 mission cut to its separation and 3 orbits of the 1000 m ATO, flown with the
springs' dV magnitude, in-plane direction (its along-track share) and radial tilt drawn per
run (`formflight.montecarlo`, the campaign machinery `formflight mc` uses). The dispersion
sizes are assumptions (the paper gives none): 5 % (1 sigma) of the 8 cm/s, 2.8 mm/s of
along-track share (about 2 deg in the along-track/normal plane) and 2 deg toward the
radial. Prints the statistics beside the undispersed run.

Run: `python3 validation/separation_dispersion/campaign.py [runs] [threads]` (default 40
runs on 2 threads; about a second per run).
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import formflight as ff
import numpy as np
import pyarrow.parquet as pq
from formflight.montecarlo import run_campaign

DISPERSIONS = [
    dict(parameter="phases.0.dv_each_m_s", distribution="normal", mean=1.0, sigma=0.05, apply="scale"),
    dict(parameter="phases.0.along_track_m_s", distribution="normal", mean=0.0, sigma=0.0028, apply="add"),
    dict(parameter="phases.0.radial_tilt_deg", distribution="normal", mean=0.0, sigma=2.0, apply="add"),
]
FIGURES = [("phases.0.dv_m_s", "stop dV [m/s]"), ("phases.0.overshoot_m", "stop arrival error [m]"),
           ("phases.1.rms_tracking_error_m", "1000 m ATO RMS after its first orbit [m]"),
           ("phases.1.max_tracking_error_m", "1000 m ATO max error after its first orbit [m]"),
           ("phases.1.dv_per_orbit_m_s", "1000 m ATO dV per orbit [m/s]")]


def scenario(runs: int) -> dict:
    """canx45 cut to the separation and 3 orbits of the first formation, with the dispersions."""
    data = ff.load("canx45").model_dump(mode="json")
    data["name"] = "canx45_separation_dispersion"
    data["phases"] = data["phases"][:2]
    data["phases"][1]["orbits"] = 3.0
    data["montecarlo"] = dict(root_seed=20100101, runs=runs, envelope_points=20, dispersions=DISPERSIONS)
    return data


def main(argv=None) -> None:
    argv = sys.argv[1:] if argv is None else argv
    runs = int(argv[0]) if argv else 40
    threads = int(argv[1]) if len(argv) > 1 else 2
    data = scenario(runs)
    nominal = ff.run({**data, "montecarlo": None}, seed=0).summary
    with tempfile.TemporaryDirectory(prefix="sep_mc_") as out:
        run_campaign(data, out, threads=threads)
        rows = pq.read_table(sorted(Path(out, "runs").glob("*.parquet"))).to_pydict()
    ok = np.array(rows["status"]) == "ok"
    print(f"{int(ok.sum())} of {runs} runs ok")
    print("| figure | undispersed | mean | 95th percentile | max |")
    print("|---|---|---|---|---|")
    for key, label in FIGURES:
        v = np.array(rows["fig." + key], dtype=float)[ok]
        k = key.split(".")
        nom = nominal["phases"][int(k[1])][k[2]]
        print(f"| {label} | {nom:.4g} | {v.mean():.4g} | {np.percentile(v, 95):.4g} | {v.max():.4g} |")
    d = np.array(rows["disp.phases.0.dv_each_m_s"], dtype=float)[ok]
    v = np.array(rows["fig.phases.0.dv_m_s"], dtype=float)[ok]
    print(f"stop dV against the spring dV: correlation {np.corrcoef(d, v)[0, 1]:.3f}")

if __name__ == "__main__":
    main()
