"""A chaser that stops maneuvering (Kimmich 2009, conclusion): with the egalitarian field
the other chaser follows it; with the guard it ignores it and stays with the lead."""

import formflight as ff
import numpy as np
import pytest
from formflight.cluster import run_cluster
from formflight.runners.cluster_runner import run_scenario
from formflight.scenario import load_scenario

D = 1000.0


@pytest.fixture(scope="module")
def runs():
    out = {}
    for name in ("kimmich2009_failure", "kimmich2009_failure_guarded"):
        out[name] = run_cluster(load_scenario(name))
    return out


def test_triangle_forms_before_the_failure(runs):
    for res in runs.values():
        k = np.searchsorted(res.t_s, res.failure.t_s)
        d = res.pairwise_distances()[k][np.triu_indices(3, 1)]
        assert np.all(np.abs(d / D - 1.0) < 0.10), d


def test_failed_chaser_coasts_on_its_natural_orbit(runs):
    # After its last impulse it never maneuvers: its state matches a free propagation.
    res = runs["kimmich2009_failure"]
    f = res.failure
    k = np.searchsorted(res.t_s, f.t_s)
    assert np.all(res.dv_cum_m_s[k:, 2] == res.dv_cum_m_s[k, 2])
    x0 = res.states[k, 2] + np.concatenate([[0, 0, 0], res.dv_eci_m_s[k, 2]])
    dur = res.t_s[-1] - res.t_s[k]
    ref = ff.propagate(x0, dur, step=1.0, gravity=ff.Gravity.point_mass())
    np.testing.assert_allclose(res.states[-1, 2], ref.states[-1], rtol=0, atol=1e-5)
    # -1 m/s along-track lowers the orbit: it drifts away from the lead.
    assert np.linalg.norm(res.states[-1, 2, :3] - res.states[-1, 0, :3]) > 20 * D


def test_without_guard_the_other_chaser_follows(runs):
    res = runs["kimmich2009_failure"]
    d = res.pairwise_distances()
    # chaser1 leaves the lead to follow chaser2: several spacings from the lead at the end.
    assert d[-1, 0, 1] > 5 * D, d[-1, 0, 1]
    assert np.all(res.ignored_count[:, 1] == 0)


def test_with_guard_the_other_chaser_stays_with_the_lead(runs):
    res = runs["kimmich2009_failure_guarded"]
    d = res.pairwise_distances()
    k = np.searchsorted(res.t_s, res.failure.t_s)
    # A brief pull while chaser2 is still within the guard's bound, never a follow ...
    assert d[k:, 0, 1].max() < 1.5 * D, d[k:, 0, 1].max()
    # ... and back within 10 % of the spacing for the last half of the run.
    half = (k + len(res.t_s)) // 2
    assert np.all(np.abs(d[half:, 0, 1] / D - 1.0) < 0.10), d[half:, 0, 1]
    assert res.ignored_count[-2, 1] == 1  # the last row is the final state, with no plan
    assert res.min_distance_m > res.keep_out_m
    # And at a fraction of the unguarded run's dV.
    assert res.dv_total_m_s[1] < 0.5 * runs["kimmich2009_failure"].dv_total_m_s[1]


def test_failure_scenarios_run_end_to_end(tmp_path):
    s = run_scenario("kimmich2009_failure_guarded", tmp_path, animation=False)
    assert s["converge_satellites"] == ["lead", "chaser1"]
    assert s["time_to_converge_s"] is not None
    assert (tmp_path / "distances.png").stat().st_size > 0


def test_guard_excludes_the_failed_chaser_when_hcw_says_it_leaves_the_bound(runs):
    # Second method for the detection time: the failed chaser's relative state to the
    # lead just after its last impulse, coasted with the HCW state transition matrix,
    # first lies beyond the guard's 2 km bound at t_hcw; the guard must exclude it at the
    # first cycle after that (30 s planning grid, 1 m sensor noise, HCW's linearisation
    # over ~1 km: one cycle of slack either way). Measured: 1380 s after the failure.
    from formflight.frames import rel_state_hill
    from formflight.relative import hcw_stm

    res = runs["kimmich2009_failure_guarded"]
    k = int(np.searchsorted(res.t_s, res.failure.t_s))
    chaser = res.states[k, 2] + np.concatenate([[0, 0, 0], res.dv_eci_m_s[k, 2]])
    lead = res.states[k, 0]
    rel0 = rel_state_hill(lead, chaser)
    n = np.sqrt(ff.Gravity.point_mass().mu / np.linalg.norm(lead[:3]) ** 3)
    ts = np.arange(0.0, 3000.0, 1.0)
    dist = np.array([np.linalg.norm((hcw_stm(n, t) @ rel0)[:3]) for t in ts])
    t_hcw = res.t_s[k] + ts[np.argmax(dist > 2000.0)]
    t_guard = res.t_s[np.flatnonzero(res.ignored_count[:, 1] > 0)[0]]
    assert t_hcw - 30.0 <= t_guard <= t_hcw + 60.0, (t_guard, t_hcw)
    assert t_guard - res.failure.t_s < 1500.0


def test_failure_figure_shows_both_ways(runs, tmp_path):
    from formflight.plotting.cluster_figures import detection_time_s, plot_failure_both_ways

    blind, guarded = runs["kimmich2009_failure"], runs["kimmich2009_failure_guarded"]
    # The detection time the figure marks is the guard's first exclusion (the test above
    # checks it against the HCW coast); the blind run never excludes.
    assert detection_time_s(blind, 1) is None
    assert detection_time_s(guarded, 1) == guarded.t_s[np.flatnonzero(guarded.ignored_count[:, 1] > 0)[0]]
    p = plot_failure_both_ways(blind, guarded, tmp_path / "failure_both_ways.png")
    assert p.stat().st_size > 10_000
    with pytest.raises(ValueError, match="failure"):
        plot_failure_both_ways(blind, run_cluster(load_scenario("kimmich2009")), tmp_path / "x.png")
