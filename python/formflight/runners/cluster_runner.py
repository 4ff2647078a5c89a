"""Runner of `kind = "cluster"`: decentralized cluster navigation (Kimmich 2009).

`run_scenario("kimmich2009", out_dir)` loads the scenario through
`formflight.scenario.load_scenario` (a file path or a built-in name) and writes into out_dir:
  summary.json           final pairwise distances, smallest distance ever, time to
                         converge, dV per satellite (and per planned rendezvous), the
                         field constants; a held formation's dV per orbit (`hold`)
  manifest.json          the scenario as run, the seed, the version, the wall time
  ephemeris.parquet      t_s and, per satellite, {name}_pos/vel_eci_{x,y,z}_m(_s)
  distances.parquet      t_s, dist_{a}_{b}_m for every pair, min_pair_distance_m
  guidance.parquet       t_s and, per satellite, dv_cum_m_s; per chaser dv_eci_*_m_s,
                         step_eci_*_m, peak_eci_*_m, working_spacing_m, ignored_count,
                         phase_count (0 gather, 1 wait, 2 coast, 3 field, 4 hold)
  field_single.png       potential field of one satellite (the paper's Fig. 1)
  field_cluster.png      net field seen by a chaser (Fig. 2)
  distances.png          pairwise distances and dV over time
  eci_animation.gif      the satellites in ECI and around the lead (Fig. 4)
The figures follow the scenario's `figures` and `animation_frames` keys. A campaign keeps
the smallest pairwise distance over time as its envelope and writes no figures.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from formflight.cluster.simulate import ClusterResults, field_constants, run_cluster
from formflight.runners import register
from formflight.scenario.cluster import ClusterScenario

#: Relative tolerance on the nearest-neighbour distances that defines convergence.
CONVERGE_TOL = 0.05

DISTANCES_FILE = "distances.parquet"


def load_cluster(scenario: str | Path | ClusterScenario) -> ClusterScenario:
    """The checked cluster scenario of a file path, built-in name or model.

    Parameters
    ----------
    scenario : str, pathlib.Path or ClusterScenario
        A scenario file, a built-in name or a model (returned as is).

    Returns
    -------
    ClusterScenario
        The scenario.

    Raises
    ------
    ValueError
        The scenario is of another kind (or fails its checks).

    Examples
    --------
    >>> load_cluster("kimmich2009").kind
    'cluster'
    """
    from formflight.scenario import load_scenario

    sc = scenario if isinstance(scenario, ClusterScenario) else load_scenario(scenario)
    if not isinstance(sc, ClusterScenario):
        raise ValueError(f"kind = {sc.kind!r}: this runner handles 'cluster' scenarios")
    return sc


def summarize(res: ClusterResults) -> dict:
    """The numbers of a run that summary.json reports (SI units, keys unit-suffixed).

    Convergence is judged on the satellites other than a failed one, with the relative
    tolerance `CONVERGE_TOL` on the nearest-neighbour distances.

    Parameters
    ----------
    res : ClusterResults
        The run.

    Returns
    -------
    dict
        Final pairwise and nearest-neighbour distances [m], the smallest distance ever
        [m], when [s] and between whom, whether the keep-out was violated, the time to
        converge [s] (None if never), dV per satellite and in total [m/s], the planned
        rendezvous dV [m/s] and re-plans per satellite, the duration [s], the field
        constants and, for a held formation, ``hold`` (dV per orbit [m/s], corrections,
        safety vetoes).

    Examples
    --------
    >>> summary = summarize(run_cluster(load_cluster("kimmich2009"), 0))  # doctest: +SKIP
    """
    cfg = res
    names = res.names
    d = res.pairwise_distances()[-1]
    n = len(names)
    pairs = {f"{names[i]}-{names[j]}": float(d[i, j]) for i in range(n) for j in range(i + 1, n)}
    active = [i for i in range(n) if cfg.failure is None or i != cfg.failure.satellite]
    t_conv = res.time_to_converge(CONVERGE_TOL, satellites=active)
    fin = np.array(list(pairs.values()))
    k = field_constants(cfg.spacing_m, cfg.keep_out_m, cfg.ridge_length_m)
    return {
        "kind": "cluster",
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
        "dv_total_m_s": float(res.dv_total_m_s.sum()),
        "guidance_mode": res.scenario.guidance.mode,
        "planned_rendezvous_dv_m_s": dict(zip(names, map(float, res.planned_dv_m_s))),
        "replans": dict(zip(names, map(int, res.replans))),
        "duration_s": float(res.t_s[-1]),
        "field": {"ridge_length_m": k["ridge_length_m"], "lambda": k["lambda"], "valley_a_m6": k["a_m6"],
                  "reach_spacings": k["reach"]},
        "error": res.error,
        **_hold_summary(res),
    }


def _hold_summary(res: ClusterResults) -> dict:
    """A held formation's figures: |dv| per chaser per orbit (worst and mean over the whole
    orbits) and the corrections flown; nothing for the other guidance modes."""
    if res.scenario.guidance.mode != "hold" or res.scenario.formation is None:
        return {}
    per = res.dv_per_orbit_m_s()
    chasers = [i for i in range(res.n_satellites) if i != res.lead]
    return {"hold": {
        "shape": res.scenario.formation.shape,
        "orbit_period_s": res.orbit_period_s(),
        "orbits": int(per.shape[0]),
        "dv_per_orbit_max_m_s": {res.names[i]: float(per[:, i].max()) if per.size else None for i in chasers},
        "dv_per_orbit_mean_m_s": {res.names[i]: float(per[:, i].mean()) if per.size else None for i in chasers},
        "corrections": {res.names[i]: int(res.replans[i]) for i in chasers},
        "safety_vetoes": {res.names[i]: int(res.safety_vetoes[i]) for i in chasers}
        if res.safety_vetoes is not None else None,
    }}


def write_histories(res: ClusterResults, out_dir: Path) -> list[Path]:
    """Write a run's time histories: the ECI ephemerides (with each row's impulses, for the
    OEM export), ``distances.parquet`` and ``guidance.parquet`` (columns in the module
    notes).

    Parameters
    ----------
    res : ClusterResults
        The run.
    out_dir : pathlib.Path
        The directory (existing).

    Returns
    -------
    list of pathlib.Path
        The ephemeris, distances and guidance files.

    Examples
    --------
    >>> write_histories(run_cluster(load_cluster("kimmich2009"), 0), Path("out"))  # doctest: +SKIP
    """
    from formflight.io.results import write_ephemerides
    from formflight.io.tables import write_table

    names = res.names
    t = res.t_s
    # Row k holds each state before that row's impulses (dv_eci_m_s[k]).
    ephem = write_ephemerides(out_dir, t, {nm: res.states[:, i] for i, nm in enumerate(names)},
                              {nm: res.dv_eci_m_s[:, i] for i, nm in enumerate(names)})
    dist = {"t_s": t}
    D = res.pairwise_distances()
    for i in range(len(names)):
        for j in range(i + 1, len(names)):
            dist[f"dist_{names[i]}_{names[j]}_m"] = D[:, i, j]
    iu = np.triu_indices(len(names), 1)
    dist["min_pair_distance_m"] = D[:, iu[0], iu[1]].min(axis=1)
    gd = {"t_s": t}
    for i, nm in enumerate(names):
        gd[f"{nm}_dv_cum_m_s"] = res.dv_cum_m_s[:, i]
        if i == res.lead:
            continue
        for c, ax in enumerate("xyz"):
            gd[f"{nm}_dv_eci_{ax}_m_s"] = res.dv_eci_m_s[:, i, c]
            gd[f"{nm}_step_eci_{ax}_m"] = res.step_eci_m[:, i, c]
            gd[f"{nm}_peak_eci_{ax}_m"] = res.peak_eci_m[:, i, c]
        gd[f"{nm}_working_spacing_m"] = res.working_spacing_m[:, i]
        gd[f"{nm}_ignored_count"] = res.ignored_count[:, i]
        gd[f"{nm}_phase_count"] = res.phase[:, i]
    meta = {"frame": "eci", "units": "SI"}
    return [ephem, write_table(out_dir / DISTANCES_FILE, dist, meta), write_table(out_dir / "guidance.parquet", gd, meta)]


def run_model(sc: ClusterScenario, out_dir: str | Path, seed: int = 0) -> dict:
    """Run a checked scenario, write its histories and figures into `out_dir`, return the
    summary (the framework's runner function; summary.json and manifest.json are the
    framework's). Inside a campaign run no figures are written.

    Parameters
    ----------
    sc : ClusterScenario
        The scenario.
    out_dir : str or pathlib.Path
        The directory, created if missing.
    seed : int
        Seed of the random streams.

    Returns
    -------
    dict
        The summary (`summarize`).

    Examples
    --------
    >>> run_model(load_cluster("kimmich2009"), "out/kimmich2009")  # doctest: +SKIP
    """
    from formflight.plotting import cluster_figures as plots
    from formflight.runners import figures_wanted

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    res = run_cluster(sc, seed)
    write_histories(res, out)
    if figures_wanted():  # a campaign run keeps its tables only
        if sc.figures:
            plots.write_all(res, out, animation_frames=sc.animation_frames)
        elif sc.animation_frames > 0:
            plots.animate_eci(res, out / "eci_animation.gif", frames=sc.animation_frames)
    return summarize(res)


def run_scenario(scenario: str | Path | ClusterScenario, out_dir: str | Path, seed: int = 0, *,
                 animation: bool = True) -> dict:
    """Run a cluster scenario into `out_dir`: the histories, figures, summary.json and
    manifest.json.

    Parameters
    ----------
    scenario : str, pathlib.Path or ClusterScenario
        A scenario file, a built-in name or a model.
    out_dir : str or pathlib.Path
        The directory, created if missing.
    seed : int
        Seed of the random streams.
    animation : bool
        False leaves out the GIF (``animation_frames = 0``).

    Returns
    -------
    dict
        The summary.

    Examples
    --------
    >>> summary = run_scenario("kimmich2009", "out/kimmich2009", animation=False)  # doctest: +SKIP
    """
    from formflight.runners import run_scenario as run_framework

    sc = load_cluster(scenario)
    if not animation:
        sc = sc.model_copy(update={"animation_frames": 0})
    return run_framework(sc, out_dir, seed)


register("cluster", run_model, envelope_file=DISTANCES_FILE, envelope_column="min_pair_distance_m")
