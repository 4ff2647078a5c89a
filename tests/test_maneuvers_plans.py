"""Maneuver plans: the eq. 28 finite-burn solve at the thruster's one thrust level, the
baseline's impulse times against the closed-form HCW optimum, and the JSON form."""

import math

import numpy as np
import pytest
from formflight import relative as rel
from formflight.fiona.settings import FionaConfig, FormationSpec
from formflight.maneuvers import (
    MISSION_FORMATIONS,
    Burn,
    ManeuverPlan,
    default_duration_s,
    formation_start_states,
    plan_reconfiguration,
    transfer_problem,
)
from formflight.maneuvers.baseline import optimal_impulse_times
from formflight.maneuvers.transfer import _burn_accels, finite_burn_solution, impulsive_solution

CFG = FionaConfig()


@pytest.fixture(scope="module")
def ato_problem():
    c0, d0 = formation_start_states(CFG, MISSION_FORMATIONS[0])
    return transfer_problem(CFG, c0, d0, MISSION_FORMATIONS[1], default_duration_s(CFG))


def test_duration_is_one_orbit_on_the_gnc_grid():
    T = default_duration_s(CFG)
    assert T % CFG.gnc_period_s == 0
    assert 0 <= T - CFG.period_s < CFG.gnc_period_s


@pytest.mark.parametrize("starts", [(300.0, 5000.0), (40.0, 3100.0), (1500.0, 4400.0)])
def test_finite_burns_reach_the_target_in_the_linear_model_at_thrust_level(ato_problem, starts):
    p = ato_problem
    dirs, dur, u = finite_burn_solution(p, starts)
    acc = _burn_accels(p, dur)
    # One thrust level: the accelerations eq. 28 asks for are the thruster's.
    np.testing.assert_allclose(np.linalg.norm(u, axis=1), acc, rtol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(dirs, axis=1), 1.0, rtol=1e-12)
    x = rel.hcw_state_with_thrusts(p.rel0, p.n_rad_s, p.duration_s, starts, tuple(dur),
                                   dirs[0] * acc[0], dirs[1] * acc[1])
    np.testing.assert_allclose(x, p.target_rel_hill, atol=1e-9)
    # The finite burns deliver about the impulsive delta-v (more, by the finite-burn loss).
    dv1, dv2 = impulsive_solution(p, starts)
    imp = np.linalg.norm(dv1) + np.linalg.norm(dv2)
    assert imp * 0.99 < float((acc * dur).sum()) < imp * 1.05


def test_baseline_impulse_times_meet_the_closed_form_along_track_optimum(ato_problem):
    # An along-track shift dy by two tangential impulses one period apart costs
    # |dy| n / (3 pi) (each impulse |dy| n / (6 pi)); the optimum in a one-orbit window,
    # with the burns a little less than a period apart at the window edges, is within a
    # fraction of a percent of it (a small radial component trades against the shorter time).
    p = ato_problem
    t1, t2 = optimal_impulse_times(p)
    dv1, dv2 = impulsive_solution(p, (t1, t2))
    closed = 500.0 * p.n_rad_s / (3 * math.pi)
    total = np.linalg.norm(dv1) + np.linalg.norm(dv2)
    assert abs(total / closed - 1.0) < 0.005
    assert abs(dv1[1]) / np.linalg.norm(dv1) > 0.99 and abs(dv2[1]) / np.linalg.norm(dv2) > 0.99  # tangential
    assert t2 - t1 > 0.97 * p.duration_s


def test_plan_json_round_trip(tmp_path, ato_problem):
    p = ato_problem
    plan = plan_reconfiguration(CFG, p.chief0, p.deputy0, MISSION_FORMATIONS[1], "baseline")
    back = ManeuverPlan.load(plan.save(tmp_path / "plan.json"))
    assert back.burns == plan.burns and back.duration_s == plan.duration_s and back.method == "baseline"
    assert back.target == plan.target
    np.testing.assert_array_equal(back.target_rel_hill, plan.target_rel_hill)
    np.testing.assert_array_equal(back.predicted_error_hill, plan.predicted_error_hill)
    assert back.to_phase() == plan.to_phase()


def test_bad_input_names_the_field(ato_problem):
    with pytest.raises(ValueError, match="direction_hill"):
        Burn(0.0, 10.0, (1.0, 1.0, 0.0))
    with pytest.raises(ValueError, match="burn.duration_s"):
        Burn(0.0, -1.0, (1.0, 0.0, 0.0))
    p = ato_problem
    with pytest.raises(ValueError, match="method"):
        plan_reconfiguration(CFG, p.chief0, p.deputy0, MISSION_FORMATIONS[1], "vaddi")
    with pytest.raises(ValueError, match="duration_s"):
        transfer_problem(CFG, p.chief0, p.deputy0, MISSION_FORMATIONS[1], 100.5)
    with pytest.raises(ValueError, match="deputy_mass_kg"):
        transfer_problem(CFG, p.chief0, p.deputy0, MISSION_FORMATIONS[1], 1000.0, deputy_mass_kg=1.0)
    # An emptied tank reads a rounding off the dry mass (the wet mass less many small burns).
    dry_kg = CFG.wet_mass_kg - CFG.propellant_kg
    for m in (dry_kg, np.nextafter(dry_kg, 0.0)):
        with pytest.raises(ValueError, match=r"deputy_mass_kg = .*the tank is empty"):
            transfer_problem(CFG, p.chief0, p.deputy0, MISSION_FORMATIONS[1], 1000.0, deputy_mass_kg=m)
    with pytest.raises(ValueError, match="hcw_rate"):
        transfer_problem(CFG, p.chief0, p.deputy0, MISSION_FORMATIONS[1], 1000.0, hcw_rate="mean")
    with pytest.raises(ValueError, match="overlap"):
        finite_burn_solution(p, (0.0, 5.0))
    with pytest.raises(ValueError, match="plan.duration_s"):
        ManeuverPlan([Burn(10.0, 50.0, (0, 1, 0))], 40.0, "baseline", FormationSpec(), np.zeros(6), np.zeros(6), 0.0)


def test_arrival_is_smooth_in_the_burn_start_time_across_gnc_ticks():
    # The optimizer differentiates the arrival by finite differences in the start times,
    # so a burn must be held along its planned Hill direction whatever the age of the
    # last navigation fix (5 s GNC ticks at 5 and 10 s here). A stale frame would turn
    # the burn by up to n * 5 s = 5 mrad and make the arrival jump by ~0.1 m at a tick;
    # flown continuously, the second differences over 0.25 s steps stay at the 1e-5 m
    # level of the curve's own bending.
    from formflight import _core
    from formflight.maneuvers.transfer import planning_core_dict

    c0, d0 = formation_start_states(CFG, MISSION_FORMATIONS[0])
    starts = np.arange(2.0, 13.0, 0.25)
    cands = [[dict(start_s=float(s), duration_s=40.0, direction_hill=[0.0, 1.0, 0.0])] for s in starts]
    states, _, errs = _core.evaluate_maneuver_batch(planning_core_dict(CFG), c0, d0, cands, 3000.0)
    assert not any(errs)
    d1 = np.diff(states[:, :3], axis=0)
    d2 = np.diff(d1, axis=0)
    assert np.abs(d1[:, 1]).max() > 0.04  # the start time matters (0.05 m per 0.25 s along track)
    assert np.abs(d2).max() < 1e-4


def test_a_plan_from_a_turned_away_axis_waits_for_the_slew_and_flies_as_evaluated(ato_problem):
    # A firing starts only with the thrust axis within firing_tolerance_deg of its direction.
    # Planned from an axis opposite to the first burn of the plan made without an attitude,
    # the first burn starts no earlier than the slew onto it at slew_rate_deg_s allows (a
    # half turn at 3 deg/s: ~60 s); flown from the same axis, the plan arrives exactly where
    # its evaluation said and within the constraints.
    from formflight import _core
    from formflight.frames import hill_from_eci
    from formflight.maneuvers.transfer import planning_core_dict

    p = ato_problem
    turned = plan_reconfiguration(CFG, p.chief0, p.deputy0, MISSION_FORMATIONS[1], "optimized")
    axis = -(hill_from_eci(p.chief0).T @ np.asarray(turned.burns[0].direction_hill))
    plan = plan_reconfiguration(CFG, p.chief0, p.deputy0, MISSION_FORMATIONS[1], "optimized", axis_eci=axis)
    d1 = hill_from_eci(p.chief0).T @ np.asarray(plan.burns[0].direction_hill)
    angle_deg = math.degrees(math.acos(np.clip(axis @ d1 / np.linalg.norm(d1), -1.0, 1.0)))
    assert angle_deg > 150.0
    assert plan.burns[0].start_s >= (angle_deg - CFG.firing_tolerance_deg) / CFG.slew_rate_deg_s
    assert turned.burns[0].start_s < plan.burns[0].start_s
    assert plan.meets_tolerances()
    out = _core.maneuver_final_states(planning_core_dict(CFG), p.chief0, p.deputy0, [plan.to_phase()], axis)
    np.testing.assert_allclose(np.asarray(out["rel_hill"]) - plan.target_rel_hill, plan.predicted_error_hill,
                               atol=1e-9)
    for bad in ([0.0, 0.0, 0.0], [1.0, float("nan"), 0.0]):
        with pytest.raises(ValueError, match="axis_eci"):
            plan_reconfiguration(CFG, p.chief0, p.deputy0, MISSION_FORMATIONS[1], "optimized", axis_eci=bad)
