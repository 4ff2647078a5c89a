"""The covariance-based clearance of the fuel-aware arcs (issue 19, item 3): with
`guidance.safety_n_sigma = 3` Kimmich (2009) Table 1 (built-in kimmich2009_fuel) still
meets the bounds of tests/test_cluster_fuel_aware.py against the stored Lambert-scan
yardstick, and off (0, the default) the runs are the deterministic margin's. The check
itself (closed-form HCW spread; an arc clear as predicted but not at N sigma re-timed or
handed to the field) is tested in crates/formflight-core/src/cluster/fuel_aware_tests.rs."""

import json
from pathlib import Path

import numpy as np
import pytest
from formflight.cluster import run_cluster
from formflight.scenario import ClusterScenario, load_scenario

SCAN = json.loads((Path(__file__).resolve().parents[1] / "validation" / "cluster_lambert" /
                   "lambert_scan.json").read_text())
YARDSTICK_M_S = {name: c["best_dv_m_s"] for name, c in SCAN["chasers"].items()}


@pytest.fixture(scope="module")
def runs():
    sc = load_scenario("kimmich2009_fuel")
    sc.guidance.safety_n_sigma = 3.0
    return [run_cluster(sc, seed) for seed in range(10)]


def test_table1_meets_its_bounds_with_the_three_sigma_clearance(runs):
    for seed, res in enumerate(runs):
        assert res.error is None, (seed, res.error)
        sc = res.scenario
        d = res.pairwise_distances()[-1][np.triu_indices(3, 1)]
        assert np.all(np.abs(d / sc.spacing_m - 1.0) < 0.05), (seed, d)
        assert res.min_distance_m > sc.keep_out_m, (seed, res.min_distance_m)
        for i, name in ((1, "chaser1"), (2, "chaser2")):
            assert res.dv_total_m_s[i] <= 1.2 * YARDSTICK_M_S[name], (seed, name, res.dv_total_m_s[i])


def test_zero_sigma_is_the_deterministic_margin():
    # N = 0 adds nothing to the check: the same run as without the key.
    base = load_scenario("kimmich2009_fuel")
    assert base.guidance.safety_n_sigma == 0.0
    off = base.model_copy(deep=True)
    off.guidance.safety_n_sigma = 0.0
    a, b = run_cluster(base, 3), run_cluster(off, 3)
    np.testing.assert_array_equal(a.dv_cum_m_s, b.dv_cum_m_s)


def test_negative_sigma_is_refused_by_key():
    doc = load_scenario("kimmich2009_fuel").model_dump()
    doc["guidance"]["safety_n_sigma"] = -1.0
    with pytest.raises(ValueError, match="safety_n_sigma"):
        ClusterScenario.model_validate(doc)
