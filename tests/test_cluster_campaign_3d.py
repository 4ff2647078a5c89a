"""3D clusters of 6 and 12 satellites over 20 seeds each (the paper's field guidance):
never inside the keep-out, and each satellite's dV against its own two-impulse
yardstick, the best Lambert transfer to where it ended, stored in
validation/cluster_3d/lambert_yardstick.json (lamberthub's Izzo solver, closed-form
circular orbits; its script beside it). Whether these runs formed, and how close their
nearest neighbours come to the spacing: tests/test_cluster_3d.py (the same runs)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from formflight.cluster import circular_state, run_cluster
from formflight.scenario.cluster import ClusterScenario, PotentialField, RandomCluster, Satellite

YARDSTICK = json.loads((Path(__file__).resolve().parents[1] / "validation" / "cluster_3d"
                        / "lambert_yardstick.json").read_text())


def campaign_scenario(n_satellites: int) -> ClusterScenario:
    """As validation/cluster_3d/lambert_yardstick.py and bench/bench_cluster.py run it."""
    lead = circular_state([6878e3, 0.0, 0.0])
    return ClusterScenario(
        dims=3, duration_s=15000.0, figures=False, animation_frames=0,
        satellites=[Satellite(name="lead", role="lead", pos_x_m=float(lead[0]), pos_y_m=float(lead[1]))],
        random=RandomCluster(count=n_satellites - 1, radius_m=50e3, min_separation_m=1000.0),
        field=PotentialField(max_step_m=20e3))


@pytest.fixture(scope="module", params=[6, 12], ids=lambda n: f"{n}sats")
def campaign(request):
    n = request.param
    return n, [(run, run_cluster(campaign_scenario(n), run["seed"])) for run in YARDSTICK["campaigns"][str(n)]]


def test_every_seed_ends_without_a_keep_out_violation(campaign):
    n, runs = campaign
    assert len(runs) == 20
    for run, res in runs:
        assert res.error is None
        assert res.min_distance_m > res.keep_out_m, (run["seed"], res.min_distance_m)


def test_yardstick_belongs_to_these_runs(campaign):
    # The stored transfers start where these runs start and end where they ended.
    n, runs = campaign
    for run, res in runs:
        starts = np.array([s["start_eci"] for s in run["satellites"]])
        np.testing.assert_allclose(starts, res.states[0, 1:], rtol=0, atol=1e-6)
        fin = res.states[-1]
        x = fin[0, :3] / np.linalg.norm(fin[0, :3])
        z = np.cross(fin[0, :3], fin[0, 3:])
        z /= np.linalg.norm(z)
        m = np.array([x, np.cross(z, x), z])
        off = np.array([s["final_offset_hill_m"] for s in run["satellites"]])
        np.testing.assert_allclose(off, (fin[1:, :3] - fin[0, :3]) @ m.T, rtol=0, atol=1e-3)


def test_regression_pin_field_dv_against_the_two_impulse_yardstick(campaign):
    # Measured (docs/models/cluster_navigation.md, "3D clusters"): the paper's field spends
    # a median 9x each satellite's best two-impulse transfer to its place. Pinned by the 5th
    # percentile, not the least ratio: the least is one chaser of one arrangement and moved
    # from 5.0 to 4.45 with nalgebra 0.33 -> 0.35's rounding; the 5th percentile, 5.7-6.2.
    n, runs = campaign
    ratio = np.concatenate([res.dv_total_m_s[1:] / np.array([s["best_dv_m_s"] for s in run["satellites"]])
                            for run, res in runs])
    assert ratio.size == 20 * (n - 1)
    assert np.percentile(ratio, 5) > 5.0, np.percentile(ratio, 5)
    assert 8.0 < np.median(ratio) < 12.0, np.median(ratio)
