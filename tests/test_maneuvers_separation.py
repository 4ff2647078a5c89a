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
