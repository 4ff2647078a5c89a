"""Cluster scenario files (the framework's `ClusterScenario`) to the simulation's
`ClusterConfig`: every key reaches the run, random chasers follow the run seed."""

from __future__ import annotations

import formflight as ff
import numpy as np
import pytest
from formflight.cluster import cluster_config, load_config
from formflight.runners import run_scenario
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


def test_failure_file_reaches_the_config_as_written():
    # The values written in kimmich2009_failure_guarded.toml, one by one.
    cfg = load_config("kimmich2009_failure_guarded", seed=3)
    assert cfg.names == ("lead", "chaser1", "chaser2") and cfg.lead == 0 and cfg.seed == 3
    assert (cfg.failure.satellite, cfg.failure.t_s, cfg.failure.dv_hill_m_s) == (2, 8000.0, (0.0, -1.0, 0.0))
    assert cfg.guard_bound_m == 2000.0
    assert (cfg.continuation_ratio, cfg.continuation_anchor) == (2.5, "farthest")
    assert (cfg.duration_s, cfg.transfer_time_s, cfg.guidance_period_s, cfg.truth_step_s) == (20000.0, 200.0, 30.0, 1.0)
    assert (cfg.spacing_m, cfg.keep_out_m, cfg.max_step_m, cfg.target_velocity) == (1000.0, 200.0, 1e5, "comoving")
    assert (cfg.gps_pos_sigma_m, cfg.gps_vel_sigma_m_s, cfg.rel_pos_sigma_m, cfg.sensing_range_m) == (5.0, 0.05, 1.0, None)
    assert cfg.gravity_degree == 1 and cfg.dimensions == 2 and cfg.ridge_length_m is None
    plain = load_config("kimmich2009")
    assert plain.failure is None and plain.guard_bound_m is None and plain.continuation_ratio == 2.0
    assert (plain.continuation_anchor, plain.max_step_m) == ("lead", 2e5)


def test_random_chasers_follow_the_run_seed():
    sc = loads_scenario(RANDOM)
    a, b, c = cluster_config(sc, 5), cluster_config(sc, 5), cluster_config(sc, 6)
    assert a.names == ("lead", "random1", "random2", "random3", "random4")
    assert np.array_equal(a.initial_states_eci, b.initial_states_eci)
    assert not np.array_equal(a.initial_states_eci[1:], c.initial_states_eci[1:])
    x = a.initial_states_eci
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
    ("[dynamics]\ndrag = true\n", "dynamics.drag"),
    ("[sensing]\nrel_pos_sigma_m = -1.0\n", "sensing.rel_pos_sigma_m"),
    ("[failure]\nsatellite = \"lead\"\nt_s = 10.0\n", "failure.satellite"),
    ("[[satellites]]\nname = \"random2\"\npos_x_m = 6879000.0\npos_y_m = 0.0\n", "satellites.1.name"),
])
def test_bad_cluster_keys_name_the_field(edit, path):
    with pytest.raises(ScenarioError) as exc:
        loads_scenario(RANDOM + edit)
    assert any(p.path == path for p in exc.value.problems), str(exc.value)


def test_config_needs_a_cluster_model():
    with pytest.raises(ValueError, match="must be a formflight.scenario.ClusterScenario"):
        cluster_config(load_scenario("propagation_demo"))
    with pytest.raises(ValueError, match="'cluster' scenarios"):
        load_config("propagation_demo")
