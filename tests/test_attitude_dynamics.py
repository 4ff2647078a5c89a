"""The deputy as a rigid body with wheels in FIONA's loop (docs/models/attitude_dynamics.md):
the recorded axis never turns faster than the rate limit, settles on its target to the
knowledge error, the station keeping holds, and bad tables are refused by key."""

from __future__ import annotations

import formflight as ff
import numpy as np
import pytest


def _sk(model: str, orbits: int = 2, **dynamics):
    sc = ff.load("sk_pco100")
    att = sc.attitude.model_copy(update={
        "model": model, "dynamics": sc.attitude.dynamics.model_copy(update=dynamics)})
    return sc.model_copy(update={"orbits": orbits, "attitude": att})


def _axis_errors_deg(h):
    ax = np.column_stack([h[f"axis_eci_{c}"] for c in "xyz"])
    tg = np.column_stack([h[f"target_eci_{c}"] for c in "xyz"])
    err = np.degrees(np.arctan2(np.linalg.norm(np.cross(ax, tg), axis=1), np.sum(ax * tg, axis=1)))
    rate = np.degrees(np.arccos(np.clip(np.sum(ax[1:] * ax[:-1], axis=1), -1.0, 1.0))) / np.diff(h["t_s"])
    return err, rate


def test_body_turns_within_the_rate_limit_and_settles_to_its_knowledge_error():
    kin = ff.run(_sk("kinematic"), seed=1)
    dyn = ff.run(_sk("dynamics"), seed=1)
    e_kin, r_kin = _axis_errors_deg(kin.history)
    e_dyn, r_dyn = _axis_errors_deg(dyn.history)
    # Kinematic: exactly the rate limit, on target when settled.
    assert r_kin.max() == pytest.approx(3.0, rel=1e-6) and np.median(e_kin) < 1e-3
    # Rigid body: never faster (5 s records average the rate), settled off by the knowledge
    # error: 0.3 deg per axis, two axes across the thrust axis, a Rayleigh median of
    # 0.3 x 1.18 = 0.35 deg (2 orbits hold about 20 correlation times of 600 s: between
    # half and twice that).
    assert r_dyn.max() <= 3.0 * 1.01
    assert 0.18 < np.median(e_dyn) < 0.7
    # The station keeping holds: RMS within 20 % of the kinematic run's, dV within 10 %.
    assert dyn.summary["rms_tracking_error_m"] < 1.2 * kin.summary["rms_tracking_error_m"]
    assert dyn.summary["dv_m_s"] == pytest.approx(kin.summary["dv_m_s"], rel=0.1)


def test_without_knowledge_error_the_body_settles_on_target():
    dyn = ff.run(_sk("dynamics", knowledge_sigma_deg=0.0), seed=1)
    e, _ = _axis_errors_deg(dyn.history)
    # The target turns at the orbit rate in ECI only while held in the Hill frame; between
    # re-targets it is fixed, and the body lands on it.
    assert np.median(e) < 0.01


@pytest.mark.parametrize(("update", "field"), [
    ({"inertia_kg_m2": [[0.05, 0.0, 0.0], [0.0, -0.01, 0.0], [0.0, 0.0, 0.05]]}, "attitude.dynamics.inertia_kg_m2"),
    ({"inertia_kg_m2": [[0.05, 0.02, 0.0], [0.0, 0.05, 0.0], [0.0, 0.0, 0.05]]}, "attitude.dynamics.inertia_kg_m2"),
    ({"wheel_torque_max_n_m": 0.0}, "attitude.dynamics.wheel_torque_max_n_m"),
    ({"wheel_momentum_max_n_m_s": -1.0}, "attitude.dynamics.wheel_momentum_max_n_m_s"),
])
def test_bad_rigid_body_is_refused_by_key(update, field):
    sc = ff.load("sk_pco100")
    data = sc.model_dump()
    data["attitude"]["model"] = "dynamics"
    data["attitude"]["dynamics"].update(update)
    with pytest.raises(ValueError, match=field.replace(".", r"\.")):
        type(sc).model_validate(data)


def test_tip_off_rates_are_damped_into_the_wheels_and_refused_without_the_rigid_body():
    # The springs leave the deputy tumbling at (2, -3, 1.5) deg/s: the wheels take its
    # momentum J w0 (0.0467 kg m^2 x 0.071 rad/s = 3.3 mN m s over the three axes, at
    # most 2.4 mN m s on one), and the stop maneuver flies as without it.
    from formflight.mission import run_mission
    from formflight.scenario import ScenarioError, validate_scenario

    def mission(rate, model="dynamics"):
        return validate_scenario({"kind": "mission", "attitude": {"model": model},
                                  "phases": [{"kind": "separation", "tip_off_rate_deg_s": rate},
                                             {"kind": "formation", "orbits": 2}]})
    still = run_mission(mission([0.0, 0.0, 0.0]), seed=0)
    tumbling = run_mission(mission([2.0, -3.0, 1.5]), seed=0)
    j = 7.0 * 0.2 ** 2 / 6.0
    w0 = np.radians([2.0, -3.0, 1.5])
    assert tumbling.wheel_momentum_peak_n_m_s >= j * np.abs(w0).max() * 0.99
    assert tumbling.wheel_momentum_peak_n_m_s <= still.wheel_momentum_peak_n_m_s + j * np.linalg.norm(w0)
    assert tumbling.phases[0]["overshoot_m"] == pytest.approx(still.phases[0]["overshoot_m"], abs=0.1)
    assert not tumbling.warnings
    with pytest.raises(ScenarioError, match=r"phases\.0\.tip_off_rate_deg_s"):
        mission([1.0, 0.0, 0.0], model="kinematic")
