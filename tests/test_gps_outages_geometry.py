"""GPS outages from the antenna's geometry (docs/models/gps_outages.md): the recorded
availability against an independent recomputation from the recorded attitude and orbit,
the outage statistics, the filter told of the separation springs, and bad input."""

from __future__ import annotations

import math

import formflight as ff
import numpy as np
import pytest
from formflight.mission.gps_outages import antenna_off_zenith_deg, outage_statistics


def _geometry_sk(mask_deg: float, orbits: int = 2, axis=(-1.0, 0.0, 0.0)):
    sc = ff.load("sk_ato1000")
    nav = sc.navigation
    gps = nav.gps.model_copy(update={"outage_model": "geometry", "antenna_mask_deg": mask_deg, "outages": True})
    nav = nav.model_copy(update={"mode": "hybrid", "gps": gps})
    att = sc.attitude.model_copy(update={"initial_thrust_axis_hill": list(axis)})
    return sc.model_copy(update={"orbits": orbits, "navigation": nav, "attitude": att})


def _lock_rule(t_s, off_deg, mask_deg, warm_s):
    """Data at t when the antenna has been within the mask for the whole warm start."""
    avail = np.zeros(t_s.size, dtype=bool)
    since = -math.inf
    for k, (t, off) in enumerate(zip(t_s, off_deg)):
        if off > mask_deg:
            since = None
        elif since is None:
            since = t
        avail[k] = since is not None and t - since >= warm_s
    return avail


def test_availability_follows_the_antenna_geometry():
    # Each record's availability recomputed from the recorded thrust axis and deputy
    # position: antenna off the zenith asin(|axis . r|/|r|), lock after 30 s in the mask.
    sc = _geometry_sk(45.0)
    h = ff.run(sc, seed=1).history
    off = antenna_off_zenith_deg(h)
    expected = _lock_rule(h["t_s"], off, 45.0, sc.navigation.gps.warm_start_s)
    got = np.asarray(h["gps_available"]).astype(bool)
    # Record 0 precedes the first attitude sample (the receiver starts in lock).
    assert np.array_equal(got[1:], expected[1:])
    # The geometry does make outages here, and data too.
    assert 0.05 < 1 - got.mean() < 0.95


def test_the_mask_bounds_the_outages():
    # A mask of 90 deg: the antenna is never outside it, so no outage at all; a mask of 0:
    # data only while the axis is exactly horizontal, i.e. practically never after the start.
    h90 = ff.run(_geometry_sk(90.0), seed=1).history
    assert np.all(np.asarray(h90["gps_available"])[1:])
    h0 = ff.run(_geometry_sk(0.0), seed=1).history
    assert np.mean(np.asarray(h0["gps_available"])[1:]) < 0.01


def test_outage_statistics_count_and_durations():
    t = np.arange(0.0, 100.0, 5.0)
    a = np.ones(t.size, dtype=int)
    a[2:5] = 0   # 10-25 s: one outage of 15 s
    a[10:11] = 0  # 50 s: one of 5 s
    a[18:] = 0   # from 90 s to the end: 10 s so far
    st = outage_statistics({"t_s": t, "gps_available": a}, period_s=50.0)
    assert st["count"] == 3
    assert st["per_orbit"] == pytest.approx(3 / 2.0)
    assert (st["duration_min_s"], st["duration_median_s"], st["duration_max_s"]) == (5.0, 10.0, 15.0)
    assert st["fraction_without_data"] == pytest.approx(6 / 20)


def test_antenna_angle_closed_form():
    # Axis along-track: 0 deg; radial: 90 deg; 30 deg above the horizontal: 30 deg.
    r = np.array([7.0e6, 0.0, 0.0])
    axes = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [math.sin(math.radians(30)), math.cos(math.radians(30)), 0]])
    h = {f"axis_eci_{c}": axes[:, i] for i, c in enumerate("xyz")}
    h.update({f"deputy_pos_eci_{c}_m": np.full(3, r[i]) for i, c in enumerate("xyz")})
    assert antenna_off_zenith_deg(h) == pytest.approx([0.0, 90.0, 30.0], abs=1e-12)


def test_filter_knows_the_separation_springs():
    # Through a scheduled outage over the separation, the relative estimate does not take
    # the springs' velocity change as error: after 300 s without data it is off by the
    # initial uncertainty's drift (sigma 1 cm/s per axis), not by the 16.7 cm/s springs.
    sc = ff.load("canx45")
    sc = sc.model_copy(update={"phases": sc.phases[:2]})
    form = sc.phases[1].model_copy(update={"orbits": 1})
    gps = sc.navigation.gps.model_copy(update={"scheduled_outages_s": [[0.0, 300.0]]})
    sc = sc.model_copy(update={"phases": [sc.phases[0], form],
                               "navigation": sc.navigation.model_copy(update={"gps": gps})})
    h = ff.run(sc, seed=0).history
    t = np.asarray(h["t_s"])
    err = np.linalg.norm(np.column_stack([h[f"est_err_rel_pos_eci_{c}_m"] for c in "xyz"]), axis=1)
    k = np.searchsorted(t, 295.0)
    # The springs alone would give 0.167 m/s x 295 s = 49 m.
    assert err[k] < 0.04 * 295.0
    # And the filter's covariance covers it: the 12-state NEES below its 99.9 % bound
    # (chi-square, 12 degrees of freedom: 32.9).
    assert h["nees"][k] < 32.9


@pytest.mark.parametrize("mask", [-1.0, 90.5])
def test_mask_outside_0_90_is_refused(mask):
    with pytest.raises(ValueError, match=r"antenna_mask_deg"):
        ff.load("sk_ato1000").navigation.gps.model_validate(
            {**ff.load("sk_ato1000").navigation.gps.model_dump(), "antenna_mask_deg": mask})


def test_zero_initial_axis_is_refused():
    sc = ff.load("sk_ato1000")
    with pytest.raises(ValueError, match=r"attitude\.initial_thrust_axis_hill"):
        ff.scenario.StationKeepingScenario.model_validate(
            {**sc.model_dump(), "attitude": {**sc.attitude.model_dump(), "initial_thrust_axis_hill": [0.0, 0.0, 0.0]}})
