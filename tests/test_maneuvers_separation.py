"""The separation sequence: spring impulses, one orbit of drift, the stop into the 1000 m ATO."""

import math

import numpy as np
import pytest
from formflight import _core
from formflight import relative as rel
from formflight.fiona.settings import FionaConfig
from formflight.maneuvers import (
    POSITION_TOLERANCE_M,
    VELOCITY_TOLERANCE_M_S,
    SeparationPlan,
    plan_separation,
    separation_impulses,
    separation_plan,
)
from formflight.maneuvers.transfer import planning_core_dict

CFG = FionaConfig()


@pytest.fixture(scope="module")
def sep():
    return separation_plan(CFG)


def test_impulses_are_opposite_and_split_as_in_section_3():
    dc, dd = separation_impulses(0.08, 0.026)
    np.testing.assert_allclose(dc, -dd, atol=0)
    assert np.linalg.norm(dd) == pytest.approx(0.08, rel=1e-12)
    assert dd[1] == -0.026 and dd[0] == 0.0
    assert dd[2] == pytest.approx(math.sqrt(0.08**2 - 0.026**2), rel=1e-12)
    with pytest.raises(ValueError, match="along_track_each_m_s"):
        separation_impulses(0.08, 0.09)


def test_drift_after_one_orbit_matches_hcw(sep):
    # HCW: a relative along-track impulse dv_y moves the deputy by -6 pi dv_y / n per
    # orbit and leaves x = z = 0 after a whole period; J2..J6 and e = 0.001 bend it by
    # well under 1 %.
    x = np.array(sep.stop.info["separation_start_rel_hill"])
    rel_dvy = sep.dv_deputy_hill_m_s[1] - sep.dv_chief_hill_m_s[1]
    rel_dvz = sep.dv_deputy_hill_m_s[2] - sep.dv_chief_hill_m_s[2]
    n = CFG.mean_motion_rad_s
    # The coast is one period rounded up to the GNC grid; HCW over that exact time.
    hcw = rel.hcw_propagate(np.array([0, 0, 0, 0, rel_dvy, rel_dvz]), n, sep.coast_s)
    assert x[1] == pytest.approx(-6 * math.pi * rel_dvy / n, rel=0.01)
    np.testing.assert_allclose(x[:3], hcw[:3], atol=0.01 * abs(hcw[1]))
    np.testing.assert_allclose(x[3:], hcw[3:], atol=2e-3)


def test_stop_ends_in_the_1000_m_ato(sep):
    e = sep.stop.predicted_error_hill
    assert np.all(np.abs(e[:3]) < POSITION_TOLERANCE_M) and np.all(np.abs(e[3:]) < VELOCITY_TOLERANCE_M_S), e
    assert sep.stop.target.separation_m == 1000.0 and sep.stop.target.kind == "ato"
    # The out-of-plane oscillation the springs started (relative vz at the node) costs at
    # least |vz| to remove; the whole relative velocity is an upper bound for a cheap stop.
    x = np.array(sep.stop.info["separation_start_rel_hill"])
    assert abs(x[5]) <= sep.stop.predicted_dv_m_s < 1.05 * np.linalg.norm(x[3:])


def test_whole_sequence_flown_reaches_the_ato(sep):
    cfg = planning_core_dict(CFG)
    c0 = CFG.chief_state0()
    phases = SeparationPlan.from_dict(sep.to_dict()).phases()
    out = _core.maneuver_final_states(cfg, c0, c0.copy(), phases)
    # The plan was evaluated from the post-coast states as a fresh run (times from 0);
    # flown on from the separation the burn times are offset by the coast, which changes
    # the rounding of the switching times: agreement to ~1e-8 m.
    np.testing.assert_allclose(out["rel_hill"] - sep.stop.target_rel_hill, sep.stop.predicted_error_hill, atol=1e-6)
    assert out["phases"][2]["dv_m_s"] == pytest.approx(sep.stop.predicted_dv_m_s, rel=1e-9)


def test_plan_separation_returns_impulses_coast_and_plan():
    (dc, dd), coast, stop = plan_separation(CFG, method="baseline")
    assert coast == pytest.approx(math.ceil(CFG.period_s / CFG.gnc_period_s) * CFG.gnc_period_s)
    assert stop.method == "baseline" and len(stop.burns) == 2
    np.testing.assert_allclose(dc + dd, 0.0, atol=0)


def test_a_radially_tilted_spring_drifts_as_hcw_says():
    # A spring direction error: both impulses turned by 10 deg toward the radial, |dv| kept.
    # HCW is linear, so after the coast the relative state is cos(tilt) times the untilted
    # drift plus the HCW response to the relative radial impulse 2 dv sin(tilt) over the
    # same time (a radial impulse alone leaves no secular drift: back at the start after a
    # whole period, off only by the coast's rounding to the GNC grid). Flown in J2..J6 at
    # e = 0.001 the difference to the untilted run agrees with that to 1 % of the radial
    # impulse's HCW amplitudes (dv_x / n radial, 2 dv_x / n along-track, dv_x in velocity:
    # J2 and e shift the epicycle's phase over the orbit, measured 0.85 % of them: 0.22 m of
    # the 25.7 m radial one).
    dv, at, tilt = 0.08, 0.026, 10.0
    dc, dd = separation_impulses(dv, at, tilt)
    np.testing.assert_allclose(dc, -dd, atol=0)
    assert np.linalg.norm(dd) == pytest.approx(dv, rel=1e-12)
    assert dd[0] == pytest.approx(dv * math.sin(math.radians(tilt)), rel=1e-12)
    assert dd[1] / dd[2] == pytest.approx(-at / math.sqrt(dv**2 - at**2), rel=1e-12)
    with pytest.raises(ValueError, match="radial_tilt_deg"):
        separation_impulses(dv, at, 95.0)

    cfg = planning_core_dict(CFG)
    c0 = CFG.chief_state0()
    n = CFG.mean_motion_rad_s
    coast = math.ceil(CFG.period_s / CFG.gnc_period_s) * CFG.gnc_period_s

    def drift(t_deg):
        c, d = separation_impulses(dv, at, t_deg)
        phases = [dict(kind="separation", dv_chief_hill_m_s=list(c), dv_deputy_hill_m_s=list(d)),
                  dict(kind="coast", duration_s=coast)]
        return np.asarray(_core.maneuver_final_states(cfg, c0, c0.copy(), phases)["rel_hill"])

    straight, tilted = drift(0.0), drift(tilt)
    c, s = math.cos(math.radians(tilt)), math.sin(math.radians(tilt))
    radial = rel.hcw_propagate(np.array([0, 0, 0, 2 * dv * s, 0, 0]), n, coast)
    want = (c - 1.0) * straight + radial
    got = tilted - straight
    dvx = 2 * dv * s
    amp = np.array([dvx / n, 2 * dvx / n, dvx / n, dvx, 2 * dvx, dvx])
    assert np.all(np.abs(got - want) < 0.01 * amp), (got - want) / amp
    # The secular part is the untilted drift scaled by cos(tilt): 14 m closer along-track.
    assert got[1] == pytest.approx((c - 1.0) * straight[1], rel=0.01)


def test_the_mission_flies_the_tilted_springs():
    # phases[].radial_tilt_deg reaches the impulses the mission flies: right after the
    # separation the relative velocity is twice the deputy's impulse (equal and opposite
    # springs), the deputy's normal part toward -z as in canx45; the Hill frame's own
    # rotation terms stay below 1e-5 m/s.
    import formflight as ff

    data = ff.load("canx45").model_dump(mode="json")
    data["phases"] = data["phases"][:2]
    data["phases"][1]["orbits"] = 2.0
    data["phases"][0]["radial_tilt_deg"] = 10.0
    h = ff.run(data, seed=0).history
    assert h["t_s"][0] == 0.0
    got = np.array([h[f"rel_vel_hill_{a}_m_s"][0] for a in "xyz"])
    _, dep = separation_impulses(0.08, 0.026, 10.0)
    np.testing.assert_allclose(got, 2 * dep * np.array([1.0, 1.0, -1.0]), atol=1e-5)
