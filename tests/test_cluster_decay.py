"""The failed satellite both ways the paper names (Kimmich 2009, conclusion): it stops
navigating, or its orbit decays (a deployed panel: its ballistic coefficient falls to 2
kg/m^2 under the drag truth). Followed blindly with the egalitarian field; detected and
excluded by the residual monitor within a time predicted from the HCW closed form."""

import formflight as ff
import numpy as np
import pytest
from formflight.cluster import run_cluster
from formflight.frames import rel_state_hill
from formflight.plotting.cluster_figures import detection_time_s
from formflight.relative import hcw_stm
from formflight.scenario import load_scenario

D = 1000.0
OMEGA_EARTH_RAD_S = 7.292115e-5
# Vallado Table 8-4, the 300 km layer: base density [kg/m^3], scale height [m].
RHO_300_KG_M3, H_300_M = 2.418e-11, 53.628e3
R_EARTH_M = 6378136.3
CONFIRM_CYCLES = 2  # failure_monitor.rs: two misses in a row exclude


@pytest.fixture(scope="module")
def runs():
    names = ("kimmich2009_failure", "kimmich2009_failure_monitored", "kimmich2009_decay",
             "kimmich2009_decay_monitored")
    return {n: run_cluster(load_scenario(n)) for n in names}


def _along_track_drag_m_s2(state, b_kg_m2: float) -> float:
    # The Vallado 300 km layer, written out here (second method for the core's table).
    r, v = state[:3], state[3:]
    rho = RHO_300_KG_M3 * np.exp(-(np.linalg.norm(r) - R_EARTH_M - 300e3) / H_300_M)
    v_rel = v - np.cross([0.0, 0.0, OMEGA_EARTH_RAD_S], r)
    a = -0.5 * rho * np.linalg.norm(v_rel) * v_rel / b_kg_m2
    return float(a @ (v / np.linalg.norm(v)))


def _hcw_with_along_track_force(rel0, n: float, f: float, t: float) -> np.ndarray:
    """HCW position at t from rel0 plus the closed-form response to a constant along-track
    acceleration f: x = 2f/n^2 (nt - sin nt), y = f/n^2 (4 (1 - cos nt) - 3/2 (nt)^2)."""
    nt = n * t
    forced = np.array([2 * f / n**2 * (nt - np.sin(nt)), f / n**2 * (4 * (1 - np.cos(nt)) - 1.5 * nt**2), 0.0])
    return (hcw_stm(n, t) @ rel0)[:3] + forced


def _predicted_detection_s(res, extra_drag_m_s2: float) -> float:
    """The monitor's rule (failure_monitor.rs) applied to the failed satellite's offsets: the
    true ones before the failure, the HCW closed form (with the extra drag) after it."""
    sc = res.scenario
    f = res.failure
    k0 = int(np.searchsorted(res.t_s, f.t_s))
    w = int(round(sc.monitor.window_s / sc.replan_s))
    lead = res.states[k0, res.lead]
    sat = res.states[k0, f.satellite] + np.concatenate([[0, 0, 0], res.dv_eci_m_s[k0, f.satellite]])
    rel0 = rel_state_hill(lead, sat)
    n = np.sqrt(ff.Gravity.point_mass().mu / np.linalg.norm(lead[:3]) ** 3)
    before = [rel_state_hill(res.states[k, res.lead], res.states[k, f.satellite])[:3] for k in range(k0)]
    after = [_hcw_with_along_track_force(rel0, n, extra_drag_m_s2, k * sc.replan_s) for k in range(200)]
    p = np.array(before + after)
    misses = 0
    for k in range(k0, k0 + 200):
        pred = p[k - 2 * w:k - w].mean(axis=0)
        misses = misses + 1 if np.linalg.norm(p[k] - pred) > sc.monitor.residual_m else 0
        if misses == CONFIRM_CYCLES:
            return float(res.t_s[k])
    return np.inf


def test_decaying_satellite_coasts_under_its_own_drag(runs):
    # Second method: chaser2's state after its failure, propagated alone with the core's
    # Vallado drag at the failed satellite's 2 kg/m^2, is where the cluster truth has it.
    res = runs["kimmich2009_decay"]
    f = res.failure
    k = int(np.searchsorted(res.t_s, f.t_s))
    assert np.all(res.dv_cum_m_s[k:, 2] == res.dv_cum_m_s[k, 2])
    dur = res.t_s[-1] - res.t_s[k]
    ref = ff.propagate(res.states[k, 2], dur, step=1.0, gravity=ff.Gravity.point_mass(), drag=ff.Drag(2.0))
    np.testing.assert_allclose(res.states[-1, 2], ref.states[-1], rtol=0, atol=1e-5)
    # And the drag is not nothing: without it the end is kilometres away.
    nodrag = ff.propagate(res.states[k, 2], dur, step=1.0, gravity=ff.Gravity.point_mass())
    assert np.linalg.norm(nodrag.states[-1, :3] - res.states[-1, 2, :3]) > 10 * D


@pytest.mark.parametrize("name, b_fail", [("kimmich2009_failure_monitored", None),
                                          ("kimmich2009_decay_monitored", 2.0)])
def test_monitor_excludes_the_failed_satellite_when_hcw_says(runs, name, b_fail):
    # The detection time against the rule applied to the HCW closed form: free motion from
    # the failed satellite's state after its last impulse, plus, when it decays, the
    # constant along-track deceleration of its extra drag (the Vallado 300 km layer written
    # out above, 1/B_fail - 1/B). One planning cycle of slack: 1 m sensor noise on the
    # 60 m threshold, the observer's Hill axes for the lead's, HCW over ~1 km.
    res = runs[name]
    f = res.failure
    k = int(np.searchsorted(res.t_s, f.t_s))
    extra = 0.0
    if b_fail is not None:
        b = res.scenario.dynamics.ballistic_coeff_kg_m2
        s = res.states[k, f.satellite]
        extra = _along_track_drag_m_s2(s, b_fail) - _along_track_drag_m_s2(s, b)
        assert -4e-4 < extra < -2e-4, extra  # about 40x the others' drag at 300 km
    t_pred = _predicted_detection_s(res, extra)
    t_det = detection_time_s(res, 1)
    assert t_det is not None
    assert abs(t_det - t_pred) <= res.scenario.replan_s, (t_det, t_pred)
    # The stated time: within 300 s of the failure (the guard took 1390 s for the first).
    assert t_det - f.t_s <= 300.0, t_det - f.t_s


@pytest.mark.parametrize("blind, monitored", [("kimmich2009_failure", "kimmich2009_failure_monitored"),
                                              ("kimmich2009_decay", "kimmich2009_decay_monitored")])
def test_followed_blindly_against_detected_and_excluded(runs, blind, monitored):
    b, m = runs[blind], runs[monitored]
    k = int(np.searchsorted(m.t_s, m.failure.t_s))
    db, dm = b.pairwise_distances(), m.pairwise_distances()
    # Blind: chaser1 leaves the lead to follow chaser2, more than 5 spacings out.
    assert db[k:, 0, 1].max() > 5 * D, db[k:, 0, 1].max()
    assert np.all(b.ignored_count[:, 1] == 0)
    # Excluded: a brief push while the failed one is still within a spacing of chaser1 (its
    # field then only repels, ChaserGuidance::excluded), never a follow; within 10 % of the
    # spacing from the lead for the last half of the run; out of everyone's keep-out; a
    # fraction of the blind dV.
    assert dm[k:, 0, 1].max() < 1.5 * D, dm[k:, 0, 1].max()
    half = (k + len(m.t_s)) // 2
    assert np.all(np.abs(dm[half:, 0, 1] / D - 1.0) < 0.10), np.abs(dm[half:, 0, 1] / D - 1.0).max()
    assert m.min_distance_m > m.keep_out_m
    assert m.dv_total_m_s[1] - m.dv_cum_m_s[k, 1] < 0.1 * (b.dv_total_m_s[1] - b.dv_cum_m_s[k, 1])
    # The lead is never excluded, and before the failure nobody was.
    assert np.all(m.ignored_count[:k, 1] == 0)


def test_monitor_raises_no_alarm_on_a_healthy_formation():
    # No failure over 20 000 s and five seeds: the formed triangle's residuals stay inside
    # the threshold (a false alarm would leave a healthy member out of the field).
    sc = load_scenario("kimmich2009_decay_monitored").model_copy(update={"failure": None})
    for seed in range(5):
        res = run_cluster(sc, seed)
        assert np.all(res.ignored_count == 0), seed


def test_decay_keys_refused_by_name():
    sc = load_scenario("kimmich2009_failure")
    with pytest.raises(ValueError, match="failure.ballistic_coeff_kg_m2"):
        bad = sc.model_copy(update={"failure": sc.failure.model_copy(update={"ballistic_coeff_kg_m2": 2.0})})
        run_cluster(bad)


def test_example_regenerates_both_failure_figures(tmp_path):
    # examples/cluster_failure_both_ways.py asserts what its figures show, as a user runs it.
    import subprocess
    import sys
    from pathlib import Path

    ex = Path(__file__).resolve().parents[1] / "examples"
    proc = subprocess.run([sys.executable, str(ex / "cluster_failure_both_ways.py"), str(tmp_path)], cwd=ex,
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    for png in ("cluster_failure_both_ways.png", "cluster_failure_decay.png"):
        assert (tmp_path / png).stat().st_size > 10_000


def test_decay_figure_needs_failure_runs(runs, tmp_path):
    from formflight.plotting.cluster_failure_figures import plot_failure_decay

    with pytest.raises(ValueError, match="failure"):
        plot_failure_decay(runs["kimmich2009_decay"], run_cluster(load_scenario("kimmich2009")), tmp_path / "x.png")
