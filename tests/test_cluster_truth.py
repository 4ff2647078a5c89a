"""The cluster under a `[truth]` world (issue 19, item 4: "truth from the truth world";
docs/models/truth_and_onboard_models.md, "Clusters"): the station-keeping table, keys and
rules, every satellite flying the EGM2008 field, Sun, Moon, drag and radiation pressure,
the chasers' onboard models unchanged. The agreement of a coasting cluster satellite with
station keeping's truth stepping of the same world is the Rust test in
crates/formflight-core/src/cluster/cluster_truth_tests.rs; here, the issue's bounds."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from formflight.cluster import run_cluster
from formflight.scenario import ScenarioError, load_scenario, loads_scenario
from formflight.scenario.cluster import ClusterScenario
from formflight.scenario.loader import builtin_text
from test_cluster_hold import _with_shape

SCAN = json.loads((Path(__file__).resolve().parents[1] / "validation" / "cluster_lambert" /
                   "lambert_scan.json").read_text())
YARDSTICK_M_S = {name: c["best_dv_m_s"] for name, c in SCAN["chasers"].items()}
SEEDS = range(5)


def _under_truth(sc: ClusterScenario, **truth) -> ClusterScenario:
    """`sc` flown in a [truth] world (the table's defaults, edited by `truth`)."""
    d = sc.model_dump(mode="json")
    d["truth"] = truth
    d["dynamics"]["gravity_degree"] = 1  # the zonal truth the table replaces
    return ClusterScenario.model_validate(d)


def _table1(**truth) -> ClusterScenario:
    sc = load_scenario("kimmich2009_fuel")
    sc.guidance.onboard_gravity_degree = 2
    return _under_truth(sc, **truth)


def _formed(res, sc) -> tuple[bool, float]:
    d = res.pairwise_distances()[-1][np.triu_indices(3, 1)]
    return bool(np.all(np.abs(d / sc.spacing_m - 1.0) < 0.05)), float(res.min_distance_m)


def test_the_truth_table_reaches_the_core_with_its_sky():
    text = builtin_text("kimmich2009_fuel") + '\n[truth]\narea_model = "cannonball"\n'
    sc = loads_scenario(text.replace('name = "kimmich2009_fuel"', 'name = "t"\nepoch = 2020-06-01T00:00:00'))
    core = json.loads(sc.core_json())
    assert core["truth"]["area_model"] == "cannonball" and core["truth"]["gravity_degree"] == 20
    assert core["epoch"].startswith("2020-06-01T00:00:00") and core["time_scale"] == "UTC"
    assert "name" not in core and "montecarlo" not in core
    # The sky is the epoch's: the tesserals' phase (Earth's rotation angle) and the Sun move
    # the lead by far more than a metre over an orbit between two epochs.
    sc.duration_s = 5400.0
    other = _under_truth(sc.model_copy(update={"epoch": "2010-01-01T00:00:00"}), area_model="cannonball")
    a, b = run_cluster(sc, 0).states[-1, 0, :3], run_cluster(other, 0).states[-1, 0, :3]
    assert np.linalg.norm(a - b) > 1.0


def test_the_truth_table_keeps_its_rules_and_refuses_the_zonal_truth_it_replaces():
    base = load_scenario("kimmich2009_fuel").model_dump(mode="json")
    for edit, key in (({"truth": {"gravity_degree": 10, "gravity_order": 12}}, "truth.gravity_order"),
                      ({"truth": {}, "dynamics": {"gravity_degree": 6}}, "dynamics.gravity_degree"),
                      ({"truth": {}, "dynamics": {"drag": True}}, "dynamics.drag")):
        d = json.loads(json.dumps(base))
        for table, keys in edit.items():
            d[table] = {**(d.get(table) or {}), **keys}
        with pytest.raises((ScenarioError, ValueError), match=key.replace(".", r"\.")):
            ClusterScenario.model_validate(d)


@pytest.fixture(scope="module")
def table1_runs():
    worlds = {"full": {}, "no_drag": {"drag": "none"}}
    return {w: (sc := _table1(**t), [run_cluster(sc, seed) for seed in SEEDS]) for w, t in worlds.items()}


def test_table1_meets_the_bounds_under_the_truth_world_without_its_atmosphere(table1_runs):
    # EGM2008 20 x 20, Sun, Moon and radiation pressure on the cube; the onboard model J2.
    sc, results = table1_runs["no_drag"]
    for seed, res in zip(SEEDS, results):
        assert res.error is None, (seed, res.error)
        formed, closest = _formed(res, sc)
        assert formed and closest > sc.keep_out_m, (seed, closest)
        for i, name in ((1, "chaser1"), (2, "chaser2")):
            assert res.dv_total_m_s[i] <= 1.2 * YARDSTICK_M_S[name], (seed, name, res.dv_total_m_s[i])


def test_table1_forms_under_the_full_truth_world_and_its_drag_costs_chaser2(table1_runs):
    # Table 1's chaser2 starts 102 km up, where Harris-Priester drag on the 6.5 kg cube
    # (B = m / (C_D A) = 74 kg/m^2) is 0.5 rho v^2 / B ~ 0.2 m/s^2: the onboard model does
    # not know it, the re-plans pay it. The triangle still forms without a keep-out
    # violation and chaser1 (590 km up) meets its bound; chaser2's figures are in
    # docs/models/fuel_aware_guidance.md ("Under the truth world").
    sc, full = table1_runs["full"]
    _, no_drag = table1_runs["no_drag"]
    rho_100km, v = 4.974e-7, math.sqrt(3.986004415e14 / 6480e3)
    assert 0.1 < 0.5 * rho_100km * v**2 / (6.5 / (2.2 * 0.04)) < 0.3
    for seed, res, ref in zip(SEEDS, full, no_drag):
        assert res.error is None, (seed, res.error)
        formed, closest = _formed(res, sc)
        assert formed and closest > sc.keep_out_m, (seed, closest)
        assert res.dv_total_m_s[1] <= 1.2 * YARDSTICK_M_S["chaser1"], (seed, res.dv_total_m_s[1])
        assert res.dv_total_m_s[2] > ref.dv_total_m_s[2] + 10.0, (seed, res.dv_total_m_s[2], ref.dv_total_m_s[2])


@pytest.mark.parametrize("shape", ["circular", "ei_separated"])
def test_natural_triangle_is_kept_20_orbits_under_the_truth_world(shape):
    # The bound (<= 1 m/s per chaser per orbit, never inside the keep-out radius),
    # sensing noise on, the onboard J2 model against the full truth world (drag included).
    sc = _under_truth(_with_shape(load_scenario("cluster_hold_circular"), shape))
    res = run_cluster(sc, 1)
    assert res.error is None
    per = res.dv_per_orbit_m_s()
    assert per.shape[0] == 20
    assert per[:, 1:].max() <= 1.0, per.max(axis=0)
    assert res.min_distance_m > sc.keep_out_m
    assert np.all(res.safety_vetoes == 0)
    d = res.pairwise_distances()[:, [0, 0, 1], [1, 2, 2]]
    assert d.min() > 0.98 * sc.spacing_m
    assert d.max() < (1.02 if shape == "circular" else 1.02 * math.sqrt(5)) * sc.spacing_m
