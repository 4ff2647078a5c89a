"""Receiver-level GNSS: the constellation against its slot table, relative navigation from
carrier phase against the truth, re-convergence after an antenna-driven outage, bad input."""

import formflight as ff
import numpy as np
import pytest
from formflight import gnss
from formflight.elements import elements_to_state

RE = 6378136.3


def _slot_table():
    # SPS PS 2001 Table 3-1: (RAAN, argument of latitude) [deg] at 1993-07-01T00:00Z.
    raan = np.repeat([272.847, 332.847, 32.847, 92.847, 152.847, 212.847], 4)
    u = np.array([268.126, 161.786, 11.676, 41.806, 80.956, 173.336, 309.976, 204.376,
                  111.876, 11.796, 339.666, 241.556, 135.226, 265.446, 35.156, 167.356,
                  197.046, 302.596, 66.066, 333.686, 238.886, 345.226, 105.206, 135.346])
    return np.radians(raan), np.radians(u)


def test_nominal_constellation_matches_its_slot_table():
    raan, u = _slot_table()
    a, inc = 26_559_700.0, np.radians(55.0)
    # Independent: position = a (cos u * node + sin u * (h x node)) for each slot.
    node = np.stack([np.cos(raan), np.sin(raan), np.zeros(24)], axis=1)
    h = np.stack([np.sin(inc) * np.sin(raan), -np.sin(inc) * np.cos(raan), np.full(24, np.cos(inc))], axis=1)
    expected = a * (np.cos(u)[:, None] * node + np.sin(u)[:, None] * np.cross(h, node))
    np.testing.assert_allclose(gnss.nominal_constellation_gcrf(0.0), expected, atol=1e-6)


def _pco_pair(duration_s=5800.0, step=5.0):
    chief0 = elements_to_state(RE + 650e3, 0.0, np.radians(98.0), 0.3, 0.0, 0.0)
    n = np.sqrt(3.986004415e14 / (RE + 650e3) ** 3)
    r, v = chief0[:3], chief0[3:]
    xh = r / np.linalg.norm(r)
    zh = np.cross(r, v) / np.linalg.norm(np.cross(r, v))
    yh = np.cross(zh, xh)
    rot = np.stack([xh, yh, zh], axis=1)
    w = np.cross(r, v) / np.dot(r, r)
    dp = rot @ np.array([0.0, 100.0, 0.0])
    dv = rot @ np.array([50.0 * n, 0.0, 100.0 * n]) + np.cross(w, dp)
    c = ff.propagate(chief0, duration_s, integrator="rk4", step=step)
    d = ff.propagate(np.r_[r + dp, v + dv], duration_s, integrator="rk4", step=step)
    return c.t, c.states, d.states


@pytest.fixture(scope="module")
def pair():
    return _pco_pair()


def test_float_and_fixed_relative_solutions_meet_the_flight_requirement(pair):
    t, c, d = pair
    float_run = gnss.relative_navigation(t, c, d, seed=3)
    fixed_run = gnss.relative_navigation(t, c, d, seed=3, filter={"fix_ambiguities": 1})
    # CanX-4&5 relative navigation requirement: 10 cm (3D RMS) after the first 10 minutes.
    assert float_run.rms_pos_error_m(600.0) < 0.10
    assert fixed_run.rms_pos_error_m(600.0) < 0.10
    assert fixed_run.n_fixed[t > 1800.0].min() > 0
    assert float_run.n_fixed.max() == 0


def test_antenna_turned_away_loses_common_view_and_the_filter_reconverges(pair):
    t, c, d = pair
    # The deputy's antenna points to nadir for 300 s (an attitude manoeuvre): no satellite
    # clears the Earth in that half-space, so there is no common view.
    bore = c[:, :3] / np.linalg.norm(c[:, :3], axis=1)[:, None]
    dep_bore = d[:, :3] / np.linalg.norm(d[:, :3], axis=1)[:, None]
    away = (t >= 2000.0) & (t < 2300.0)
    dep_bore[away] *= -1.0
    run = gnss.relative_navigation(t, c, d, seed=5, chief_boresight=bore, deputy_boresight=dep_bore)
    assert run.n_common[away].max() == 0
    # Tracking resumes after the 10 s re-acquisition time.
    reacquiring = (t >= 2300.0) & (t < 2310.0)
    assert run.n_common[(t > 600.0) & ~away & ~reacquiring].min() >= 4
    times = run.reconvergence_times_s(0.10)
    gap = [dt for end, dt in times if abs(end - 2310.0) < 1.0]
    assert len(gap) == 1 and gap[0] == 0.0
    # Through the 300 s gap the filter coasts on the onboard J2..J6 relative dynamics (the
    # truth here), so the relative position drifts by millimetres, not the paper's 40 cm; all
    # ambiguities are new afterwards and the solution stays within the 10 cm requirement.
    err = np.linalg.norm(run.pos_error_m, axis=1)
    assert err[away].max() < 0.05
    after = (t >= 2310.0) & (t < 2910.0)
    assert np.sqrt(np.mean(err[after] ** 2)) < 0.10


def test_bad_receiver_settings_name_their_key(pair):
    t, c, d = pair
    with pytest.raises(ValueError, match="gnss.mask_angle_deg"):
        gnss.relative_navigation(t[:5], c[:5], d[:5], receiver={"mask_angle_deg": 95.0})
    with pytest.raises(ValueError, match="gnss.antenna_gain_db: not a receiver setting"):
        gnss.relative_navigation(t[:5], c[:5], d[:5], receiver={"antenna_gain_db": 3.0})
    with pytest.raises(ValueError, match="deputy_boresight: shape"):
        gnss.relative_navigation(t[:5], c[:5], d[:5], deputy_boresight=np.ones((4, 3)))
    with pytest.raises(ValueError, match="deputy"):
        gnss.relative_navigation(t[:5], c[:5], d[:4])
