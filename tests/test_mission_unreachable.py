"""Missions and hand-offs from states the plans cannot serve: a mission that begins in a
formation starts where the file says; a transfer whose two burns cannot fit from the state
reached flies as many short burns, and one the thruster cannot make in its window flies
to the nearest reachable state. The run completes and names the key in a warning instead
of stopping (docs/models/mission_sequencer.md, "When no plan fits")."""

from __future__ import annotations

import numpy as np
import pytest
from formflight import relative as rel
from formflight.maneuvers.multi_arc import solve_segment_impulses
from formflight.maneuvers.reconfiguration import formation_start_states
from formflight.maneuvers.transfer import transfer_problem
from formflight.mission import run_mission
from formflight.runners.fiona_runner import fiona_config
from formflight.scenario import validate_scenario
from scipy.optimize import minimize


def _mission(**over):
    data = {"kind": "mission", "navigation": {"mode": "perfect"},
            "thruster": {"magnitude_error_sigma_frac": 0.0, "direction_error_sigma_deg": 0.0},
            "phases": [{"kind": "formation", "orbits": 1}, {"kind": "reconfiguration"},
                       {"kind": "formation", "orbits": 1, "formation": {"kind": "pco", "separation_m": 100.0}}]}
    for key, value in over.items():
        data[key] = {**data.get(key, {}), **value} if isinstance(value, dict) else value
    return validate_scenario(data)


def _rel0(r):
    h = r.history
    return np.array([h[f"rel_{q}_hill_{a}_{u}"][0] for q, u in (("pos", "m"), ("vel", "m_s")) for a in "xyz"])


def test_a_mission_that_begins_in_a_formation_starts_on_its_reference():
    r = run_mission(_mission(), seed=1)
    # The 1000 m ATO reference: 1000 m along-track, at rest in the Hill frame (HCW closed form).
    np.testing.assert_allclose(np.abs(_rel0(r)), [0, 1000.0, 0, 0, 0, 0], atol=1e-6)
    assert r.history["tracking_error_m"][0] < 1e-6
    assert not r.warnings


def test_deputy_initial_is_where_a_formation_first_mission_starts():
    start = {"rel_pos_hill_x_m": 20.0, "rel_pos_hill_y_m": 950.0, "rel_vel_hill_z_m_s": 0.01}
    r = run_mission(_mission(deputy={"initial": start}, phases=[{"kind": "formation", "orbits": 2}]), seed=1)
    np.testing.assert_allclose(_rel0(r)[:3], [20.0, 950.0, 0], atol=1e-9)
    # As station keeping reads the same key (the recorded Hill frame turns with the J2
    # perturbed chief, so the velocity reads 4e-7 m/s off the input's unperturbed frame).
    from formflight import run

    sk = run(validate_scenario({"kind": "station_keeping", "orbits": 2, "navigation": {"mode": "perfect"},
                                "deputy": {"initial": start}}))
    np.testing.assert_array_equal(_rel0(r), _rel0(sk))


def test_a_transfer_two_burns_cannot_fit_flies_as_multi_arc_naming_its_key():
    # 300 m short of the ATO with a one-orbit first phase: too short for a hand-off, the
    # saturated LQR leaves the deputy kilometres off and drifting (about 2.4 m/s) when the
    # ATO -> PCO transfer starts; two burns cannot fit that in one orbit (this stopped the run).
    r = run_mission(_mission(deputy={"initial": {"rel_pos_hill_y_m": 700.0}}), seed=1)
    assert r.warnings[0].startswith("phases.1: no two-burn plan fits from the state reached")
    assert "flown as a multi-arc plan" in r.warnings[0]
    transfer, plan = r.phases[1], r.plans[-1]
    assert plan.method == "multi_arc" and transfer["dv_m_s"] > 1.0
    # Without execution errors the flight is the plan's own propagation (the same delta-v);
    # from kilometres off it arrives within metres (the aim corrections of the linear
    # model do not close the last ones at 3.6 m/s).
    assert transfer["dv_m_s"] == pytest.approx(plan.predicted_dv_m_s, rel=1e-9)
    assert transfer["overshoot_m"] < 10.0


def test_an_unreachable_transfer_flies_to_the_nearest_reachable_state():
    # 0.02 mN on 7 kg: at most 0.017 m/s in the orbit, the 1000 m ATO -> 100 m PCO needs ~0.17.
    r = run_mission(_mission(thruster={"thrust_n": 2e-5}), seed=1)
    w = [m for m in r.warnings if m.startswith("phases.1.transfer_orbits: no thrust history")]
    assert len(w) == 1 and "flown to the nearest reachable state" in w[0], r.warnings
    transfer = r.phases[1]
    # It spends (nearly) all the window can give, and arrives far off but nearer than a coast.
    assert transfer["dv_m_s"] > 0.8 * 2e-5 / 7.0 * 5865.0
    assert 100.0 < transfer["overshoot_m"] < 1000.0


def _ball_least_miss(p, segment_s):
    """Second method: the scaled L1 arrival miss minimized by SLSQP over one impulse per
    segment inside the thrust ball |dv_k| <= U_max segment (the program uses 26 fixed
    directions, a polytope inside that ball). Returns (least miss, scaled L1 size of the
    change the impulses make)."""
    starts = np.arange(0.0, p.duration_s - segment_s + 1e-9, segment_s)
    k, cap = len(starts), p.u_max_m_s2 * segment_s
    scale = np.array([1.0, 1.0, 1.0, 1 / p.n_rad_s, 1 / p.n_rad_s, 1 / p.n_rad_s])
    # Unknowns in units of the ball (impulse / cap) and of the coast's miss (slacks / |r0|).
    eff = cap * scale[None, :, None] * rel.hcw_stm(p.n_rad_s, p.duration_s - starts - 0.5 * segment_s)[:, :, 3:]
    r0 = scale * (p.target_rel_hill - rel.hcw_stm(p.n_rad_s, p.duration_s) @ p.rel0)
    size = np.abs(r0).sum()

    def change(x):
        return np.einsum("kij,kj->i", eff, x[:3 * k].reshape(k, 3))

    def resid(x):
        return (r0 - change(x)) / size

    cons = [dict(type="ineq", fun=lambda x: x[3 * k:] - resid(x)), dict(type="ineq", fun=lambda x: x[3 * k:] + resid(x)),
            dict(type="ineq", fun=lambda x: 1.0 - np.sum(x[:3 * k].reshape(k, 3) ** 2, axis=1))]
    x0 = np.concatenate([np.zeros(3 * k), np.abs(r0) / size])
    res = minimize(lambda x: x[3 * k:].sum(), x0, jac=lambda x: np.r_[np.zeros(3 * k), np.ones(6)],
                   constraints=cons, method="SLSQP", options=dict(maxiter=1000, ftol=1e-12))
    assert res.success, res.message
    return float(np.abs(r0 - change(res.x)).sum()), float(np.abs(change(res.x)).sum())


@pytest.mark.parametrize("thrust_n", [2e-5, 2e-4])
def test_least_miss_program_is_bounded_by_the_thrust_ball_optimum(thrust_n):
    sc = _mission(thruster={"thrust_n": thrust_n})
    cfg = fiona_config(sc, 0)
    c0, d0 = formation_start_states(cfg, sc.phases[0].formation.spec())
    p = transfer_problem(cfg, c0, d0, sc.phases[2].formation.spec(), 5865.0)
    seg = 300.0
    starts, imp, _ = solve_segment_impulses(p, seg, least_miss=True)
    eff = rel.hcw_stm(p.n_rad_s, p.duration_s - starts - 0.5 * seg)[:, :, 3:]
    rhs = p.target_rel_hill - rel.hcw_stm(p.n_rad_s, p.duration_s) @ p.rel0
    scale = np.array([1.0, 1.0, 1.0, 1 / p.n_rad_s, 1 / p.n_rad_s, 1 / p.n_rad_s])
    miss_polytope = float(np.abs(scale * (rhs - np.einsum("kij,kj->i", eff, imp))).sum())
    miss_ball, reach_ball = _ball_least_miss(p, seg)
    assert miss_ball > 1.0  # out of reach in the window
    # The 26 directions' hull holds the ball shrunk by cos 27.4 deg: the polytope's least
    # miss lies between the ball's and the ball's plus the shrunk part of its reach.
    assert miss_ball * (1 - 1e-4) <= miss_polytope <= miss_ball + (1 - np.cos(np.radians(27.4))) * reach_ball + 1e-3


def test_a_hand_off_beyond_reach_corrects_as_far_as_it_can():
    # 50 km along-track off the 1000 m ATO at 0.5 mN: more than the 3-orbit window can remove
    # (this stopped the run: "hand-off found no correction").
    sc = validate_scenario({"kind": "station_keeping", "orbits": 4, "navigation": {"mode": "perfect"},
                            "thruster": {"thrust_n": 5e-4}, "deputy": {"initial": {"rel_pos_hill_y_m": 51e3}}})
    from formflight import run

    r = run(sc)
    hand = r.details["handoffs"]
    assert hand and hand[0]["unreachable_miss_m"] is not None and hand[0]["unreachable_miss_m"] > 1e3
    # The correction removed most of the along-track offset it could not remove whole.
    assert abs(r.history["rel_pos_hill_y_m"][-1] - 1000.0) < 45e3
