"""Cluster scenarios: load a TOML file (or a built-in name), run it, write the results.

`run_scenario("kimmich2009", out_dir)` writes into out_dir:
  summary.json           final pairwise distances, smallest distance ever, time to
                         converge, dV per satellite, the field constants
  states.parquet         t_s and, per satellite, pos/vel_eci_{x,y,z}_m(_s), dv_cum_m_s
  distances.parquet      t_s and dist_{a}_{b}_m for every pair
  guidance.parquet       t_s and, per chaser, dv_eci_*_m_s, step_eci_*_m, peak_eci_*_m,
                         working_spacing_m, ignored_count
  field_single.png       potential field of one satellite (the paper's Fig. 1)
  field_cluster.png      net field seen by a chaser (Fig. 2)
  distances.png          pairwise distances and dV over time
  eci_animation.gif      the satellites in ECI and around the lead (Fig. 4)
"""

from __future__ import annotations

import json
import math
import time
import tomllib
from pathlib import Path

import numpy as np

from formflight.cluster.config import ClusterConfig, ClusterScenarioFile
from formflight.cluster.simulate import ClusterResults, field_constants, run_cluster

#: Where built-in scenario names are looked up (the repository's scenarios/ folder).
SCENARIO_DIR = Path(__file__).resolve().parents[3] / "scenarios"

#: Relative tolerance on the nearest-neighbour distances that defines convergence.
CONVERGE_TOL = 0.05


def scenario_path(scenario: str | Path) -> Path:
    """A scenario file path, or the file of a built-in name such as "kimmich2009"."""
    p = Path(scenario)
    if p.suffix == ".toml" and p.is_file():
        return p
    named = SCENARIO_DIR / f"{scenario}.toml"
    if named.is_file():
        return named
    known = sorted(q.stem for q in SCENARIO_DIR.glob("*.toml")) if SCENARIO_DIR.is_dir() else []
    raise ValueError(f"scenario = {str(scenario)!r}: not a .toml file nor a built-in scenario name "
                     f"(built-in: {', '.join(known) or 'none found'})")


def load_scenario(scenario: str | Path, seed: int | None = None) -> tuple[dict, ClusterConfig]:
    """Read and validate a cluster scenario; returns its [scenario] table and the config."""
    path = scenario_path(scenario)
    with open(path, "rb") as fh:
        raw = tomllib.load(fh)
    kind = raw.get("scenario", {}).get("kind", "cluster")
    if kind != "cluster":
        raise ValueError(f"scenario.kind = {kind!r}: this runner handles 'cluster' scenarios")
    spec = ClusterScenarioFile.model_validate(raw)
    meta = {"name": path.stem, **spec.scenario, "file": str(path)}
    return meta, spec.to_config(seed=seed)


def summarize(res: ClusterResults, wall_s: float | None = None) -> dict:
    """The numbers of a run that summary.json reports (SI units, keys unit-suffixed)."""
    cfg = res.config
    names = res.names
    d = res.pairwise_distances()[-1]
    n = len(names)
    pairs = {f"{names[i]}-{names[j]}": float(d[i, j]) for i in range(n) for j in range(i + 1, n)}
    active = [i for i in range(n) if cfg.failure is None or i != cfg.failure.satellite]
    t_conv = res.time_to_converge(CONVERGE_TOL, satellites=active)
    fin = np.array(list(pairs.values()))
    k = field_constants(cfg.spacing_m, cfg.keep_out_m, cfg.ridge_length_m)
    out = {
        "n_satellites": n,
        "spacing_m": cfg.spacing_m,
        "keep_out_m": cfg.keep_out_m,
        "final_pairwise_distance_m": pairs,
        "final_side_spread": float((fin.max() - fin.min()) / fin.mean()) if n == 3 else None,
        "final_nearest_neighbour_distance_m": dict(zip(names, map(float, res.nearest_neighbour_distances()[-1]))),
        "min_distance_m": res.min_distance_m,
        "min_distance_t_s": res.min_distance_t_s,
        "min_distance_pair": [names[res.min_distance_pair[0]], names[res.min_distance_pair[1]]],
        "keep_out_violated": bool(res.min_distance_m < cfg.keep_out_m),
        "converge_tolerance": CONVERGE_TOL,
        "converge_satellites": [names[i] for i in active],
        "time_to_converge_s": t_conv,
        "dv_m_s": dict(zip(names, map(float, res.dv_total_m_s))),
        "duration_s": float(res.t_s[-1]),
        "field": {"ridge_length_m": k["ridge_length_m"], "lambda": k["lambda"], "valley_a_m6": k["a_m6"],
                  "reach_spacings": k["reach"]},
        "error": res.error,
    }
    if wall_s is not None:
        out["wall_time_s"] = wall_s
    return out


def write_histories(res: ClusterResults, out_dir: Path) -> list[Path]:
    from formflight.io.tables import write_table

    names = res.names
    t = res.t_s
    st = {"t_s": t}
    for i, nm in enumerate(names):
        for c, ax in enumerate("xyz"):
            st[f"{nm}_pos_eci_{ax}_m"] = res.states[:, i, c]
        for c, ax in enumerate("xyz"):
            st[f"{nm}_vel_eci_{ax}_m_s"] = res.states[:, i, 3 + c]
        st[f"{nm}_dv_cum_m_s"] = res.dv_cum_m_s[:, i]
    dist = {"t_s": t}
    D = res.pairwise_distances()
    for i in range(len(names)):
        for j in range(i + 1, len(names)):
            dist[f"dist_{names[i]}_{names[j]}_m"] = D[:, i, j]
    gd = {"t_s": t}
    for i, nm in enumerate(names):
        if i == res.config.lead:
            continue
        for c, ax in enumerate("xyz"):
            gd[f"{nm}_dv_eci_{ax}_m_s"] = res.dv_eci_m_s[:, i, c]
            gd[f"{nm}_step_eci_{ax}_m"] = res.step_eci_m[:, i, c]
            gd[f"{nm}_peak_eci_{ax}_m"] = res.peak_eci_m[:, i, c]
        gd[f"{nm}_working_spacing_m"] = res.working_spacing_m[:, i]
        gd[f"{nm}_ignored_count"] = res.ignored_count[:, i]
    meta = {"frame": "eci", "units": "SI"}
    return [write_table(out_dir / "states.parquet", st, meta), write_table(out_dir / "distances.parquet", dist, meta),
            write_table(out_dir / "guidance.parquet", gd, meta)]


def run_scenario(scenario: str | Path, out_dir: str | Path, seed: int | None = None, *,
                 animation: bool = True) -> dict:
    """Run a cluster scenario (file path or built-in name) and write summary.json, the
    Parquet histories, the figures and (unless `animation` is False) the ECI GIF into
    `out_dir`. `seed` overrides the scenario's seed. Returns the summary."""
    from formflight.cluster import plots

    meta, cfg = load_scenario(scenario, seed=seed)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    res = run_cluster(cfg)
    wall = time.perf_counter() - t0
    summary = {"scenario": meta, "seed": int(cfg.seed), **summarize(res, wall)}
    files = [p.name for p in write_histories(res, out)]
    files += [p.name for p in plots.write_all(res, out, animation=animation)]
    summary["files"] = sorted(files + ["summary.json"])
    tmp = out / ".summary.json.tmp"
    tmp.write_text(json.dumps(summary, indent=2, allow_nan=False, default=_json_default))
    tmp.replace(out / "summary.json")
    return summary


def _json_default(o):
    if isinstance(o, (np.floating, np.integer)):
        v = o.item()
        return None if isinstance(v, float) and not math.isfinite(v) else v
    raise TypeError(f"{type(o).__name__} is not JSON serializable")
