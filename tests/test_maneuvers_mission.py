"""All mission maneuvers planned ahead from nominal states, then flown in one run."""

import numpy as np
import pytest
from formflight import _core
from formflight.fiona.settings import FionaConfig
from formflight.maneuvers import (
    POSITION_TOLERANCE_M,
    VELOCITY_TOLERANCE_M_S,
    MissionManeuvers,
    plan_mission_maneuvers,
)
from formflight.maneuvers.transfer import planning_core_dict

CFG = FionaConfig()


def _fly(mm, tmp_path):
    mm = MissionManeuvers.load(mm.save(tmp_path / "mission.json"))
    phases = mm.phases(CFG)
    assert [p["kind"] for p in phases] == (["separation", "coast", "maneuver"] + ["station_keeping", "maneuver"] * 3
                                           + ["station_keeping"])
    out = _core.run_formation(planning_core_dict(CFG), CFG.chief_state0(), CFG.chief_state0(), phases)
    assert out["error"] is None
    h = out["history"]
    ends = np.cumsum([p.get("duration_s", 0.0) for p in phases])
    errors = []
    for plan, k in zip([mm.separation.stop] + mm.reconfigurations, (2, 4, 6, 8)):
        row = int(np.flatnonzero(np.isclose(h["t_s"], ends[k]))[0])
        x = np.array([h[f"rel_{q}_hill_{a}_{u}"][row] for q, u in (("pos", "m"), ("vel", "m_s")) for a in "xyz"])
        errors.append((plan, x - plan.target_rel_hill, out["phases"][k]))
    return errors


def test_mission_planned_from_the_reached_states_arrives_as_planned(tmp_path):
    # Short formations (2 orbits each) keep the run fast; the planning is the same as for
    # 50. Planned from the states and masses an error-free station keeping reaches, the
    # whole mission flown in one run reproduces every planned arrival and meets the
    # constraints on each maneuver. (Planning flew each formation from a fresh attitude;
    # in one run the attitude carries over, which moves the station keeping's firings
    # slightly: < 1 mm at the arrivals.)
    mm = plan_mission_maneuvers(CFG, orbits_per_formation=2, fly_station_keeping=True)
    for plan, e, summary in _fly(mm, tmp_path):
        assert np.all(np.abs(e[:3]) < POSITION_TOLERANCE_M) and np.all(np.abs(e[3:]) < VELOCITY_TOLERANCE_M_S), e
        np.testing.assert_allclose(e, plan.predicted_error_hill, atol=2e-3)
        assert summary["dv_m_s"] == pytest.approx(plan.predicted_dv_m_s, rel=1e-5)


def test_mission_planned_ahead_from_nominal_states_misses_by_metres(tmp_path):
    # Planned ahead from the nominal states (deputy exactly on its reference), the open-loop
    # one-orbit transfers carry the station keeping's limit-cycle offset (~0.07 m radial at
    # the ATO) into the arrival: HCW turns a radial offset x0 into 6 pi x0 ~ 1.3 m along
    # track per orbit, and the velocity offset adds more. The arrivals stay within a few
    # metres of the plan, which is why plans are made when the maneuver starts.
    mm = plan_mission_maneuvers(CFG, orbits_per_formation=2)
    dev = [np.abs(e[:3] - plan.predicted_error_hill[:3]).max() for plan, e, _ in _fly(mm, tmp_path)]
    assert dev[0] < 1e-5  # the separation stop starts from the state it was planned for
    assert max(dev[1:]) > POSITION_TOLERANCE_M
    assert max(dev[1:]) < 4 * POSITION_TOLERANCE_M


def test_bad_durations_are_named():
    with pytest.raises(ValueError, match="formation_durations_s"):
        plan_mission_maneuvers(CFG, formation_durations_s=[100.0, 100.0])
    with pytest.raises(ValueError, match=r"formation_durations_s\[1\]"):
        plan_mission_maneuvers(CFG, formation_durations_s=[100.0, 100.5, 100.0, 100.0])
