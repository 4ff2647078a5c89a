"""Kimmich (2009) Table 1: the lead and two chasers settle into an equilateral triangle."""

import json

import formflight as ff
import numpy as np
import pytest
from formflight.cluster import run_cluster
from formflight.io.tables import read_table
from formflight.runners.cluster_runner import load_cluster, run_scenario
from formflight.scenario import load_scenario
from formflight.scenario.loader import set_path


def _edit(sc, **changes):
    """A checked copy of `sc` with dotted keys (`dynamics__step_s` for dynamics.step_s) changed."""
    data = sc.model_dump()
    for key, value in changes.items():
        set_path(data, key.replace("__", "."), value)
    return type(sc).model_validate(data)


@pytest.fixture(scope="module")
def scenario_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("kimmich2009")
    return out, run_scenario("kimmich2009", out)


def test_table1_initial_positions_are_the_papers():
    x = load_scenario("kimmich2009").initial_states_eci()
    np.testing.assert_allclose(x[:, :3] / 1e3,
                               [[6678, 0, 0], [6970, 20, 0], [6480, 50, 0]], rtol=0, atol=1e-9)
    # Circular orbits: v^2 r = mu, v perpendicular to r, co-planar (z = 0).
    r = np.linalg.norm(x[:, :3], axis=1)
    v = np.linalg.norm(x[:, 3:], axis=1)
    np.testing.assert_allclose(v**2 * r / ff.Gravity.point_mass().mu, 1.0, rtol=1e-13)
    assert np.all(x[:, [2, 5]] == 0.0)


def test_equilateral_triangle_within_tolerances(scenario_run):
    out, s = scenario_run
    sides = np.array(list(s["final_pairwise_distance_m"].values()))
    assert sides.max() / sides.min() - 1.0 < 0.05, sides           # within 5 % of each other
    assert np.all(np.abs(sides / s["spacing_m"] - 1.0) < 0.10), sides  # within 10 % of spacing
    assert s["min_distance_m"] > s["keep_out_m"]
    assert not s["keep_out_violated"]
    assert s["time_to_converge_s"] is not None and s["time_to_converge_s"] < 8000.0
    assert s["dv_m_s"]["lead"] == 0.0
    assert s["dv_m_s"]["chaser1"] > 0.0 and s["dv_m_s"]["chaser2"] > 0.0
    assert s["error"] is None


def test_triangle_forms_for_other_noise_seeds():
    sc = load_scenario("kimmich2009")
    for seed in range(10):
        res = run_cluster(sc, seed)
        d = res.pairwise_distances()[-1][np.triu_indices(3, 1)]
        assert d.max() / d.min() - 1.0 < 0.05 and np.all(np.abs(d / 1000.0 - 1.0) < 0.10), (seed, d)
        assert res.min_distance_m > 200.0, (seed, res.min_distance_m)


def test_scenario_writes_every_product(scenario_run):
    out, s = scenario_run
    for name in ("summary.json", "manifest.json", "ephemeris.parquet", "distances.parquet", "guidance.parquet",
                 "field_single.png", "field_cluster.png", "distances.png", "eci_animation.gif"):
        assert (out / name).stat().st_size > 0, name
    assert json.loads((out / "summary.json").read_text())["dv_m_s"] == s["dv_m_s"]
    dist = read_table(out / "distances.parquet")
    st = read_table(out / "ephemeris.parquet")
    # t_s and the absolute epoch columns of every result table, then the distances.
    assert set(dist) == {"t_s", "epoch_utc", "epoch_tai_s", "dist_lead_chaser1_m", "dist_lead_chaser2_m",
                         "dist_chaser1_chaser2_m", "min_pair_distance_m"}
    # The distance table agrees with the ephemerides.
    d = np.sqrt(sum((st[f"lead_pos_eci_{a}_m"] - st[f"chaser1_pos_eci_{a}_m"]) ** 2 for a in "xyz"))
    np.testing.assert_allclose(dist["dist_lead_chaser1_m"], d, rtol=1e-12)
    pairs = np.column_stack([dist[k] for k in dist if k.startswith("dist_")])
    assert np.array_equal(dist["min_pair_distance_m"], pairs.min(axis=1))
    assert all(c in ("t_s", "epoch_utc", "epoch_tai_s") or c.endswith(("_m", "_m_s", "_count"))
               for c in read_table(out / "guidance.parquet"))


def test_lead_flies_its_orbit_as_an_independent_propagation():
    # The lead never maneuvers: its truth matches the foundation's propagator (RK4, 1 s),
    # here with J2..J6 truth (gravity_degree = 6).
    sc = _edit(load_scenario("kimmich2009"), dynamics__gravity_degree=6, duration_s=3000.0)
    res = run_cluster(sc)
    ref = ff.propagate(sc.initial_states_eci()[0], 3000.0, step=1.0, gravity=ff.Gravity.egm2008(6))
    np.testing.assert_allclose(res.states[-1, 0], ref.states[-1], rtol=0, atol=1e-6)
    assert np.all(res.dv_cum_m_s[:, 0] == 0.0)


def test_j2_to_j6_truth_also_forms_the_triangle():
    res = run_cluster(_edit(load_scenario("kimmich2009"), dynamics__gravity_degree=6))
    d = res.pairwise_distances()[-1][np.triu_indices(3, 1)]
    assert d.max() / d.min() - 1.0 < 0.05 and np.all(np.abs(d / 1000.0 - 1.0) < 0.10), d
    assert res.min_distance_m > 200.0


def test_same_seed_same_run_other_seed_other_noise():
    sc = _edit(load_scenario("kimmich2009"), duration_s=600.0)
    a, b = run_cluster(sc), run_cluster(sc)
    c = run_cluster(sc, 2)
    assert np.array_equal(a.states, b.states)
    assert not np.array_equal(a.states[-1], c.states[-1])
    # Noise-free sensors: the GPS and relative-sensor noise is the only difference.
    quiet = _edit(sc, sensing__gps_pos_sigma_m=0.0, sensing__gps_vel_sigma_m_s=0.0, sensing__rel_pos_sigma_m=0.0)
    q1, q2 = run_cluster(quiet), run_cluster(quiet, 9)
    assert np.array_equal(q1.states, q2.states)


def test_sensing_range_hides_far_satellites():
    # With a 250 km range, chaser1 (293 km from the lead, 491 km from chaser2, and drifting
    # away from both) never senses anyone: it never maneuvers and coasts on its circular
    # orbit, while chaser2 (204 km from the lead) closes in on the lead.
    res = run_cluster(_edit(load_scenario("kimmich2009"), sensing__range_m=250e3, duration_s=3000.0))
    d = res.pairwise_distances()
    assert np.minimum(d[:, 1, 0], d[:, 1, 2]).min() > 250e3
    assert res.dv_total_m_s[1] == 0.0
    r = np.linalg.norm(res.states[:, 1, :3], axis=1)
    np.testing.assert_allclose(r, r[0], rtol=1e-9)
    assert res.dv_total_m_s[2] > 0.0 and d[-1, 0, 2] < 0.5 * d[0, 0, 2]


@pytest.mark.parametrize("update,msg", [
    ({"satellites__0__role": "chaser"}, "satellites"),
    ({"keep_out_m": 600.0}, "keep_out_m"),
    ({"dynamics__step_s": 7.0}, "replan_s"),
    ({"field__continuation_ratio": 0.5}, "field.continuation_ratio"),
    ({"field__target_velocity": "warp"}, "target_velocity"),
    ({"guidance__search_step_s": 100.0}, "guidance.search_step_s"),
    ({"guidance__field_range_m": 900.0}, "guidance.field_range_m"),
])
def test_bad_config_names_the_field(update, msg):
    with pytest.raises(ValueError, match=msg):
        _edit(load_scenario("kimmich2009"), **update)


def test_a_rule_across_keys_is_checked_again_on_assignment():
    sc = load_scenario("kimmich2009")
    with pytest.raises(ValueError, match="keep_out_m"):
        sc.keep_out_m = 600.0


def test_unknown_scenario_key_is_rejected(tmp_path):
    from formflight.scenario import ScenarioError
    from formflight.scenario.loader import builtin_text

    text = builtin_text("kimmich2009").replace("spacing_m = 1000.0", "spacing_km = 1.0")
    p = tmp_path / "bad.toml"
    p.write_text(text)
    with pytest.raises(ScenarioError, match="spacing_km: value 1.0: allowed: no such key"):
        load_cluster(p)
    with pytest.raises(ScenarioError, match="a scenario file or a built-in name"):
        load_cluster("no_such_scenario")
