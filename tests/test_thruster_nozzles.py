"""The nozzle model of [thruster.nozzles] (docs/models/thruster_nozzles.md) through the
scenario files: a single error-free nozzle is the ideal one bit for bit; the cruciform's
off-pulsing costs the thrust its closed-form trim and the flight software fires longer by
it; a centre of mass off the thrust line fills the wheels unless off-pulsing trims it.
The nozzle physics itself (torque, trim, bias and impulse-bit statistics, the angular
momentum a burn's torque adds) is tested in the core beside actuators/thruster_set.rs."""

from __future__ import annotations

import numpy as np
import pytest
from formflight import run
from formflight.mission import run_mission
from formflight.scenario import validate_scenario


def _sk(nozzles: dict, attitude_model: str = "kinematic") -> dict:
    return {"kind": "station_keeping", "orbits": 2, "navigation": {"mode": "perfect"},
            "formation": {"kind": "pco", "separation_m": 100.0},
            "attitude": {"model": attitude_model}, "thruster": {"nozzles": nozzles}}


@pytest.mark.parametrize("attitude_model", ["kinematic", "dynamics"])
def test_a_single_error_free_nozzle_is_the_ideal_nozzle(attitude_model):
    ideal = run(validate_scenario(_sk({"layout": "ideal"}, attitude_model)))
    single = run(validate_scenario(_sk({"layout": "single"}, attitude_model)))
    for key in ("deputy_pos_eci_x_m", "deputy_vel_eci_z_m_s", "dv_m_s", "axis_eci_y"):
        np.testing.assert_array_equal(single.history[key], ideal.history[key])


def _mission(nozzles: dict, orbits: int = 3):
    data = {"kind": "mission", "attitude": {"model": "dynamics"}, "thruster": {"nozzles": nozzles},
            "phases": [{"kind": "separation"}, {"kind": "formation", "orbits": orbits}]}
    return validate_scenario(data)


def test_an_untrimmed_centre_of_mass_offset_fills_the_wheels_and_off_pulsing_empties_them():
    com = [0.0, 0.003, -0.002]
    base = run_mission(_mission({"layout": "ideal"}), seed=0)
    raw = run_mission(_mission({"layout": "cruciform", "com_offset_body_m": com, "off_pulsing": False}), seed=0)
    trim = run_mission(_mission({"layout": "cruciform", "com_offset_body_m": com}), seed=0)
    on_time = float(np.sum(raw.firings["on_time_s"]))
    # Untrimmed: F |c_perp| per second of firing, at most (its direction turns with the
    # body between firings, so the wheels keep less than the sum).
    bound = 0.005 * np.hypot(com[1], com[2]) * on_time
    assert base.wheel_momentum_peak_n_m_s < raw.wheel_momentum_peak_n_m_s <= bound + base.wheel_momentum_peak_n_m_s
    assert raw.wheel_momentum_peak_n_m_s > 0.2 * bound
    # Trimmed, the torque is gone: the wheels hold what the slews need, as with the ideal nozzle.
    assert trim.wheel_momentum_peak_n_m_s == pytest.approx(base.wheel_momentum_peak_n_m_s, rel=0.05)
    # The same dV either way (the trimmed nozzles fire longer by what the trim costs).
    assert trim.total_dv_m_s == pytest.approx(raw.total_dv_m_s, rel=0.05)


def test_wheels_saturated_by_the_nozzles_torque_are_named_in_a_warning():
    # 20 mm off the thrust line untrimmed on 1 mN m s wheels: more than they hold.
    sc = _mission({"layout": "cruciform", "com_offset_body_m": [0.0, 0.02, 0.0], "off_pulsing": False}, orbits=2)
    att = sc.attitude.model_copy(update={"dynamics": sc.attitude.dynamics.model_copy(
        update={"wheel_momentum_max_n_m_s": 1e-3})})
    r = run_mission(sc.model_copy(update={"attitude": att}), seed=0)
    assert any(w.startswith("a reaction wheel saturated (0.001 N m s") and "thruster.nozzles" in w for w in r.warnings), r.warnings
    assert r.wheel_momentum_peak_n_m_s == pytest.approx(1e-3, rel=1e-6)
