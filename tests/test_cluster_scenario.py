"""Cluster scenario files (the framework's `ClusterScenario`) to the core's cluster
configuration: every key reaches the run, random chasers follow the run seed."""

from __future__ import annotations

import formflight as ff
import numpy as np
import pytest
from formflight.cluster import run_cluster
from formflight.runners import run_scenario
from formflight.runners.cluster_runner import load_cluster
from formflight.scenario import ScenarioError, load_scenario, loads_scenario

RANDOM = '''schema_version = 1
kind = "cluster"
name = "random-2d"
dims = 2
duration_s = 8000.0
figures = false
animation_frames = 0
[[satellites]]
name = "lead"
role = "lead"
pos_x_m = 6878000.0
pos_y_m = 0.0
[random]
count = 4
radius_m = 20000.0
min_separation_m = 1000.0
'''


def test_failure_file_reaches_the_run_as_written():
    # The failure written in kimmich2009_failure_guarded.toml: chaser2 stops at 8000 s
    # after one last -1 m/s along-track impulse in its own Hill frame.
    sc = load_scenario("kimmich2009_failure_guarded")
    res = run_cluster(sc, 3)
    assert res.names == ("lead", "chaser1", "chaser2") and res.lead == 0 and res.seed == 3
    assert res.failure == (2, 8000.0)
    k = int(np.searchsorted(res.t_s, 8000.0))
    x = res.states[k, 2]
    along = np.cross(np.cross(x[:3], x[3:]), x[:3])
    np.testing.assert_allclose(res.dv_eci_m_s[k, 2], -along / np.linalg.norm(along), atol=1e-12)
    assert np.all(res.dv_eci_m_s[k + 1:, 2] == 0.0)
    assert res.ignored_count[-2, 1] == 1  # the guard (bound_m = 2000) is on
    assert (sc.field.continuation_ratio, sc.field.continuation_anchor, sc.guard.bound_m) == (2.5, "farthest", 2000.0)
    # Whole replan_s cycles until duration_s is covered: 667 x 30 s.
    assert res.t_s[-1] == 20010.0 and np.all(np.diff(res.t_s) == 30.0)


def test_random_chasers_follow_the_run_seed():
    sc = loads_scenario(RANDOM)
    a, b, c = sc.initial_states_eci(5), sc.initial_states_eci(5), sc.initial_states_eci(6)
    assert sc.satellite_names(5) == ["lead", "random1", "random2", "random3", "random4"]
    assert np.array_equal(a, b)
    assert not np.array_equal(a[1:], c[1:])
    x = a
    rel = x[1:, :3] - x[0, :3]
    assert np.all(np.linalg.norm(rel, axis=1) <= 20000.0) and np.all(np.linalg.norm(rel, axis=1) >= 1000.0)
    d = np.linalg.norm(x[1:, None, :3] - x[None, 1:, :3], axis=-1)[np.triu_indices(4, 1)]
    assert d.min() >= 1000.0
    # Co-planar (dims = 2) circular orbits: z = 0, v^2 r = mu, v perpendicular to r.
    r, v = np.linalg.norm(x[:, :3], axis=1), np.linalg.norm(x[:, 3:], axis=1)
    assert np.all(x[:, [2, 5]] == 0.0)
    np.testing.assert_allclose(v**2 * r / ff.Gravity.point_mass().mu, 1.0, rtol=1e-12)
    np.testing.assert_allclose(np.einsum("ij,ij->i", x[:, :3], x[:, 3:]) / (r * v), 0.0, atol=1e-12)


def test_random_cluster_settles_through_the_runner(tmp_path):
    s = run_scenario(loads_scenario(RANDOM), tmp_path, seed=1)
    nn = np.array(list(s["final_nearest_neighbour_distance_m"].values()))
    assert s["n_satellites"] == 5 and len(s["final_pairwise_distance_m"]) == 10
    assert np.all(np.abs(nn / 1000.0 - 1.0) < 0.10), nn
    assert s["min_distance_m"] > 200.0 and s["final_side_spread"] is None  # not a triangle
    assert not (tmp_path / "eci_animation.gif").exists() and not (tmp_path / "distances.png").exists()


@pytest.mark.parametrize("edit,path", [
    ("[failure]\nsatellite = \"lead\"\nt_s = 10.0\nballistic_coeff_kg_m2 = 2.0\n", "failure.satellite"),
    ("[[satellites]]\nname = \"extra\"\npos_x_m = 6879000.0\npos_y_m = 0.0\nballistic_coeff_kg_m2 = 5.0\n",
     "satellites.1.ballistic_coeff_kg_m2"),
    ("[sensing]\nrel_pos_sigma_m = -1.0\n", "sensing.rel_pos_sigma_m"),
    ("[failure]\nsatellite = \"lead\"\nt_s = 10.0\n", "failure.satellite"),
    ("[[satellites]]\nname = \"random2\"\npos_x_m = 6879000.0\npos_y_m = 0.0\n", "satellites.1.name"),
])
def test_bad_cluster_keys_name_the_field(edit, path):
    with pytest.raises(ScenarioError) as exc:
        loads_scenario(RANDOM + edit)
    assert any(p.path == path for p in exc.value.problems), str(exc.value)


def test_run_needs_a_cluster_model():
    with pytest.raises(ValueError, match="must be a formflight.scenario.ClusterScenario"):
        run_cluster(load_scenario("propagation_demo"))
    with pytest.raises(ValueError, match="'cluster' scenarios"):
        load_cluster("propagation_demo")
