"""dV of the Table 1 approach (Kimmich 2009) against an independent figure: the Hohmann
transfer between the chaser's and the lead's circular orbits, from vis-viva."""

import math

import formflight as ff
import numpy as np
import pytest
from formflight.cluster import run_cluster
from formflight.scenario import load_scenario
from formflight.scenario.loader import builtin_text

# Stated bound: each chaser within 7 Hohmann dVs (measured 4.8 and 6.2 at seed 0, at most
# 5.0 and 6.6 over noise seeds 0-9 and the 100-run campaign, docs/validation.md). The
# fixed-t_f comoving guidance it replaces costs 13.6 and 15.7.
HOHMANN_FACTOR = 7.0
# Pinned convergence bound (5 % formation error); measured 4620 s, at most 4950 s over
# noise seeds 0-9 and 5070 s over the 100-run campaign.
CONVERGE_BOUND_S = 5500.0


def _hohmann_m_s(r1_m: float, r2_m: float, mu: float) -> float:
    a = 0.5 * (r1_m + r2_m)
    v1, v2 = math.sqrt(mu / r1_m), math.sqrt(mu / r2_m)
    return abs(math.sqrt(mu * (2 / r1_m - 1 / a)) - v1) + abs(v2 - math.sqrt(mu * (2 / r2_m - 1 / a)))


@pytest.fixture(scope="module")
def runs():
    sc = load_scenario("kimmich2009")
    fixed = sc.model_copy(update={"field": sc.field.model_copy(
        update={"max_approach_speed_m_s": None, "target_velocity": "comoving"})})
    return sc, run_cluster(sc), run_cluster(fixed)


def test_hohmann_closed_form_matches_vis_viva_energy():
    # Second method for the helper: the two burns change the specific energy from
    # -mu/(2 r1) to -mu/(2 r2); for a small gap the sum tends to |v1 - v2| of the circles.
    mu = ff.Gravity.point_mass().mu
    r1, r2 = 6678e3, 6679e3
    assert _hohmann_m_s(r1, r2, mu) == pytest.approx(abs(math.sqrt(mu / r1) - math.sqrt(mu / r2)), rel=1e-6)
    assert _hohmann_m_s(6970e3, 6678e3, mu) == pytest.approx(_hohmann_m_s(6678e3, 6970e3, mu), rel=1e-12)


def test_table1_dv_within_a_factor_of_hohmann(runs):
    cfg, res, fixed = runs
    mu = ff.Gravity.point_mass().mu
    r = np.linalg.norm(cfg.initial_states_eci()[:, :3], axis=1)
    for i in (1, 2):
        hohmann = _hohmann_m_s(r[i], r[cfg.lead_index()], mu)
        assert res.dv_total_m_s[i] < HOHMANN_FACTOR * hohmann, (i, res.dv_total_m_s[i], hohmann)
        # The fixed 200 s comoving transfers cost more than twice as much.
        assert fixed.dv_total_m_s[i] > 2.0 * res.dv_total_m_s[i], (i, fixed.dv_total_m_s[i])
    assert res.error is None and res.min_distance_m > cfg.keep_out_m


def test_table1_converges_within_the_pinned_time(runs):
    cfg, res, _ = runs
    t = res.time_to_converge(0.05)
    assert t is not None and t < CONVERGE_BOUND_S, t
    d = res.pairwise_distances()[-1][np.triu_indices(3, 1)]
    assert d.max() / d.min() - 1.0 < 0.05 and np.all(np.abs(d / cfg.spacing_m - 1.0) < 0.10), d


def test_bad_approach_speed_names_the_field():
    sc = load_scenario("kimmich2009")
    with pytest.raises(ValueError, match="max_approach_speed_m_s"):
        sc.field.max_approach_speed_m_s = -1.0


def test_scenario_key_reaches_the_config_and_bad_values_name_it():
    from formflight.scenario import ScenarioError, loads_scenario

    sc = load_scenario("kimmich2009")
    assert (sc.field.max_approach_speed_m_s, sc.field.target_velocity, sc.t_f_s) == (120.0, "natural", 200.0)
    assert load_scenario("kimmich2009_failure").field.max_approach_speed_m_s is None
    text = builtin_text("kimmich2009")
    assert "max_approach_speed_m_s = 120.0" in text
    with pytest.raises(ScenarioError) as exc:
        loads_scenario(text.replace("max_approach_speed_m_s = 120.0", "max_approach_speed_m_s = 0.0"))
    assert any(p.path == "field.max_approach_speed_m_s" for p in exc.value.problems), str(exc.value)
