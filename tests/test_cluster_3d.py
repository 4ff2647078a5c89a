"""3D clusters of 6 and 12 satellites from random starts within 50 km (issue 8, "Must
show"): every nearest-neighbour distance within 10 % of the designed spacing at the end
and no two satellites ever closer than the keep-out radius, over 20 seeds each."""

import numpy as np
import pytest
from formflight.cluster import circular_state, random_starts, run_cluster
from formflight.scenario.cluster import ClusterScenario, PotentialField, RandomCluster, Satellite

SPACING_M, KEEP_OUT_M = 1000.0, 200.0
LEAD = circular_state([6878e3, 0.0, 0.0])


def _connected(adj):
    seen, todo = {0}, [0]
    while todo:
        i = todo.pop()
        for j in np.flatnonzero(adj[i]):
            if int(j) not in seen:
                seen.add(int(j))
                todo.append(int(j))
    return len(seen) == adj.shape[0]


def _run(n_satellites, seed):
    sc = ClusterScenario(
        dims=3, spacing_m=SPACING_M, keep_out_m=KEEP_OUT_M, duration_s=15000.0,
        satellites=[Satellite(name="lead", role="lead", pos_x_m=float(LEAD[0]), pos_y_m=float(LEAD[1]))],
        random=RandomCluster(count=n_satellites - 1, radius_m=50e3, min_separation_m=SPACING_M),
        field=PotentialField(max_step_m=20e3))
    res = run_cluster(sc, seed)
    # The random chasers are the ones random_starts draws from the run seed.
    np.testing.assert_array_equal(res.states[0], random_starts(LEAD, n_satellites - 1, 50e3, SPACING_M, seed=seed))
    return res


def test_random_starts_lie_within_50_km_and_one_spacing_apart():
    s = random_starts(LEAD, 11, 50e3, SPACING_M, seed=4)
    rel = s[:, :3] - LEAD[:3]
    assert np.all(np.linalg.norm(rel, axis=1) <= 50e3)
    d = np.linalg.norm(rel[:, None] - rel[None], axis=-1) + np.eye(12) * 1e9
    assert d.min() >= SPACING_M
    assert np.abs(rel[:, 2]).max() > 10e3  # truly 3D


@pytest.mark.parametrize("n_satellites", [6, 12])
def test_cluster_settles_over_20_seeds(n_satellites):
    worst_nn, worst_min = 0.0, np.inf
    for seed in range(20):
        res = _run(n_satellites, seed)
        assert res.error is None, (seed, res.error)
        nn = res.nearest_neighbour_distances()[-1]
        err = np.abs(nn / SPACING_M - 1.0).max()
        worst_nn = max(worst_nn, err)
        worst_min = min(worst_min, res.min_distance_m)
        assert err < 0.10, (seed, nn)
        assert res.min_distance_m > KEEP_OUT_M, (seed, res.min_distance_m, res.min_distance_pair)
        # One cluster, not fragments: linking satellites closer than 1.2 spacings joins all.
        assert _connected(res.pairwise_distances()[-1] < 1.2 * SPACING_M), seed
    print(f"{n_satellites} satellites: worst nn error {worst_nn:.3f}, closest approach {worst_min:.0f} m")
