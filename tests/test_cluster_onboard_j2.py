"""The J2 onboard model of the fuel-aware chasers (issue 19, item 4): Kimmich (2009)
Table 1 (built-in kimmich2009_fuel) under J2..J6 truth with `guidance.onboard_gravity_degree
= 2` meets the bounds of tests/test_cluster_fuel_aware.py (sides within 5 %, no keep-out
violation, dV within 1.2x the stored two-impulse yardstick), and arrives nearer its slot
than the two-body onboard model under the same truth and noise. The open-loop check of
the J2-planned arc against the core's DOP853 J2..J6 truth, and of the J2 propagation
against the closed-form secular rates, are the Rust tests in
crates/formflight-core/src/cluster/onboard_model_tests.rs."""

import json
from pathlib import Path

import numpy as np
import pytest
from formflight.cluster import run_cluster
from formflight.frames import rel_state_hill
from formflight.scenario import load_scenario

SCAN = json.loads((Path(__file__).resolve().parents[1] / "validation" / "cluster_lambert" /
                   "lambert_scan.json").read_text())
YARDSTICK_M_S = {name: c["best_dv_m_s"] for name, c in SCAN["chasers"].items()}
SEEDS = range(10)


def _scenario(onboard_degree: int):
    sc = load_scenario("kimmich2009_fuel")
    sc.dynamics.gravity_degree = 6
    sc.guidance.onboard_gravity_degree = onboard_degree
    return sc


@pytest.fixture(scope="module")
def runs():
    return {deg: [run_cluster(_scenario(deg), seed) for seed in SEEDS] for deg in (1, 2)}


def _arrival_error_m(res, i: int) -> float:
    """True distance of chaser i from its slot (lead's Hill frame) when it arrived."""
    k = int(np.searchsorted(res.t_s, res.arrived_t_s[i]))
    assert res.t_s[k] == res.arrived_t_s[i]
    s = res.scenario.satellites[i]
    slot = np.array([s.slot_hill_x_m, s.slot_hill_y_m, s.slot_hill_z_m])
    return float(np.linalg.norm(rel_state_hill(res.states[k, res.lead], res.states[k, i])[:3] - slot))


def test_j2_onboard_meets_the_table1_bounds_under_j2_to_j6_truth(runs):
    for seed, res in zip(SEEDS, runs[2]):
        assert res.error is None, (seed, res.error)
        sc = res.scenario
        d = res.pairwise_distances()[-1][np.triu_indices(3, 1)]
        assert np.all(np.abs(d / sc.spacing_m - 1.0) < 0.05), (seed, d)
        assert res.min_distance_m > sc.keep_out_m, (seed, res.min_distance_m)
        for i, name in ((1, "chaser1"), (2, "chaser2")):
            assert res.dv_total_m_s[i] <= 1.2 * YARDSTICK_M_S[name], (seed, name, res.dv_total_m_s[i])


def test_j2_onboard_arrives_nearer_its_slot_than_the_two_body_model(runs):
    # chaser1 flies its plan to the end in every run (chaser2 is often handed to the
    # field by the clearance step near the formed chaser1). A seed draws the same sensor
    # noise for both models, so the runs pair by seed: "nearer" is a mean paired
    # difference of arrival errors above twice its standard error. The closed loop's
    # re-plans (past 100 m of prediction error) absorb most of the model error, so the
    # gain here is tens of metres; open loop it is 6 km against 19 m (Rust test). And the
    # model error no longer drives re-plans.
    err = {deg: np.array([_arrival_error_m(r, 1) for r in runs[deg]]) for deg in (1, 2)}
    diff = err[1] - err[2]
    se = diff.std(ddof=1) / np.sqrt(len(diff))
    assert diff.mean() > 2.0 * se, (err, diff.mean(), se)
    replans = {deg: np.array([r.replans[1] for r in runs[deg]]) for deg in (1, 2)}
    assert replans[2].mean() < replans[1].mean(), replans


def test_onboard_gravity_degree_is_refused_outside_one_and_two():
    from formflight.scenario import ClusterScenario

    doc = load_scenario("kimmich2009_fuel").model_dump()
    doc["guidance"]["onboard_gravity_degree"] = 3
    with pytest.raises(ValueError, match="onboard_gravity_degree"):
        ClusterScenario.model_validate(doc)
