"""The three mission reconfigurations (1000 m ATO -> 500 m ATO -> 50 m PCO -> 100 m PCO),
planned by both methods and checked in the J2..J6 propagation with the constant-thrust
thruster; and a more eccentric chief orbit, where the baseline overshoots."""

import json

import numpy as np
import pytest
from formflight import _core
from formflight.fiona.settings import FionaConfig
from formflight.frames import hill_from_eci
from formflight.maneuvers import (
    MISSION_FORMATIONS,
    MISSION_RECONFIGURATIONS,
    POSITION_TOLERANCE_M,
    VELOCITY_TOLERANCE_M_S,
    ManeuverPlan,
    formation_start_states,
    plan_reconfiguration,
)
from formflight.maneuvers.transfer import planning_core_dict

CFG = FionaConfig()


def _within(err) -> bool:
    e = np.asarray(err)
    return bool(np.all(np.abs(e[:3]) < POSITION_TOLERANCE_M) and np.all(np.abs(e[3:]) < VELOCITY_TOLERANCE_M_S))


@pytest.fixture(scope="module")
def plans(tmp_path_factory):
    """Both methods' plans of the three reconfigurations, cached to JSON for this module."""
    path = tmp_path_factory.mktemp("plans") / "mission_plans.json"
    out = {}
    for name, a, b in MISSION_RECONFIGURATIONS:
        c0, d0 = formation_start_states(CFG, MISSION_FORMATIONS[a])
        for method in ("baseline", "optimized"):
            out[(name, method)] = (plan_reconfiguration(CFG, c0, d0, MISSION_FORMATIONS[b], method), c0, d0)
    path.write_text(json.dumps({f"{k[0]}|{k[1]}": v[0].to_dict() for k, v in out.items()}))
    back = {tuple(k.split("|")): ManeuverPlan.from_dict(d) for k, d in json.loads(path.read_text()).items()}
    return {k: (back[k], c0, d0) for k, (_, c0, d0) in out.items()}


@pytest.mark.parametrize("name", [r[0] for r in MISSION_RECONFIGURATIONS])
def test_optimized_meets_the_arrival_constraints(plans, name):
    plan, _, _ = plans[(name, "optimized")]
    # Met by the start times alone (the paper's method), no aim correction needed.
    assert plan.info["feasible"] and plan.info["aim_corrections"] == 0
    assert _within(plan.predicted_error_hill), plan.predicted_error_hill
    assert len(plan.burns) == 2


@pytest.mark.parametrize("name", [r[0] for r in MISSION_RECONFIGURATIONS])
def test_baseline_overshoot_and_dv_reported(plans, name):
    base, _, _ = plans[(name, "baseline")]
    opt, _, _ = plans[(name, "optimized")]
    # The centred finite burns deliver the impulses' delta-v (on-time |dv| / U_max; the
    # rocket equation adds the mass loss, ~1e-4).
    assert base.predicted_dv_m_s == pytest.approx(base.info["impulsive_dv_m_s"], rel=1e-3)
    assert np.all(np.isfinite(base.predicted_error_hill))
    # Starting from the baseline's times, SQP never spends less than the impulsive HCW
    # optimum by more than the finite-burn difference, and spends more only to meet the
    # constraints.
    assert opt.predicted_dv_m_s > 0.995 * base.predicted_dv_m_s
    if _within(base.predicted_error_hill):
        assert opt.predicted_dv_m_s < 1.01 * base.predicted_dv_m_s


def _turned_axis(plan, chief0) -> np.ndarray:
    """The thrust axis (ECI) along the plan's first burn: the attitude a plan made without
    one assumes at its start."""
    return hill_from_eci(chief0).T @ np.asarray(plan.burns[0].direction_hill)


@pytest.mark.parametrize("name", [r[0] for r in MISSION_RECONFIGURATIONS])
def test_reflown_plan_reproduces_its_evaluation(plans, name):
    plan, c0, d0 = plans[(name, "optimized")]
    cfg = planning_core_dict(CFG)
    out = _core.maneuver_final_states(cfg, c0, d0, [plan.to_phase()], _turned_axis(plan, c0))
    np.testing.assert_allclose(out["rel_hill"] - plan.target_rel_hill, plan.predicted_error_hill, atol=1e-9)
    assert out["phases"][0]["dv_m_s"] == pytest.approx(plan.predicted_dv_m_s, rel=1e-12)
    assert out["phases"][0]["on_time_s"] == pytest.approx(plan.on_time_s, rel=1e-9)
    # From a fresh simulation's nadir axis a first burn due before the slew onto it is done
    # waits for it, and the same plan arrives elsewhere (so plans take the deputy's axis,
    # axis_eci=); one due after the slew flies as planned.
    nadir = _core.maneuver_final_states(cfg, c0, d0, [plan.to_phase()])
    to_burn = _turned_axis(plan, c0) @ (-c0[:3] / np.linalg.norm(c0[:3]))
    slew_s = (np.degrees(np.arccos(np.clip(to_burn, -1.0, 1.0))) - CFG.firing_tolerance_deg) / CFG.slew_rate_deg_s
    moved = np.abs(nadir["rel_hill"][:3] - out["rel_hill"][:3]).max()
    if plan.burns[0].start_s < slew_s:
        assert moved > 1e-3
    else:
        assert moved < 1e-6


def test_eccentric_chief_baseline_overshoots_and_the_optimizer_meets_the_constraints():
    # e = 0.005: the HCW model error grows with the eccentricity; the impulsive plan
    # misses the 500 m ATO by more than 2.5 m along track; the optimized planner meets
    # every constraint and keeps the cheapest plan that does (here within 5 % of the
    # baseline's delta-v, where the paper's times-only optimizer paid extra).
    cfg = FionaConfig(e=0.005)
    c0, d0 = formation_start_states(cfg, MISSION_FORMATIONS[0])
    base = plan_reconfiguration(cfg, c0, d0, MISSION_FORMATIONS[1], "baseline")
    opt = plan_reconfiguration(cfg, c0, d0, MISSION_FORMATIONS[1], "optimized")
    assert np.max(np.abs(base.predicted_error_hill[:3])) > 2 * POSITION_TOLERANCE_M
    assert opt.info["feasible"] and _within(opt.predicted_error_hill)
    assert opt.predicted_dv_m_s == pytest.approx(base.predicted_dv_m_s, rel=0.05)


def test_very_eccentric_chief_needs_the_aim_correction():
    # e = 0.01: the start times alone cannot trade away the ~11 m along-track model error
    # (SLSQP ends infeasible); the differential correction of the aim point at the
    # impulsive-optimum times then meets the constraints at about the baseline delta-v.
    cfg = FionaConfig(e=0.01)
    c0, d0 = formation_start_states(cfg, MISSION_FORMATIONS[0])
    base = plan_reconfiguration(cfg, c0, d0, MISSION_FORMATIONS[1], "baseline")
    opt = plan_reconfiguration(cfg, c0, d0, MISSION_FORMATIONS[1], "optimized")
    assert np.max(np.abs(base.predicted_error_hill[:3])) > 4 * POSITION_TOLERANCE_M
    assert opt.info["aim_corrections"] >= 1 and opt.info["feasible"] and _within(opt.predicted_error_hill)
    assert opt.predicted_dv_m_s == pytest.approx(base.predicted_dv_m_s, rel=0.05)
    # Without the correction the paper's method reports the miss instead of hiding it.
    c0b, d0b = formation_start_states(cfg, MISSION_FORMATIONS[0])
    only_times = plan_reconfiguration(cfg, c0b, d0b, MISSION_FORMATIONS[1], "optimized", aim_corrections=0)
    assert not only_times.info["feasible"]


@pytest.mark.parametrize("formation", [MISSION_FORMATIONS[2], MISSION_FORMATIONS[0]], ids=["pco50", "ato1000"])
def test_nominal_states_after_a_formation_match_the_station_keeping(formation):
    # The reconfiguration after a formation starts where its station keeping left the
    # deputy. Against an error-free FIONA station keeping of 5 orbits: the chief agrees
    # to the step splitting at the firings (< 1e-5 m), the deputy to its control limit
    # cycle; for a PCO only with the phase the reference gained from the chief's
    # argument of latitude (without it the 50 m PCO is off by 1.4 m after 5 orbits).
    from formflight.fiona.station_keeping import formation_phase
    from formflight.maneuvers import states_after_formation

    dur = 5 * CFG.period_s // CFG.gnc_period_s * CFG.gnc_period_s
    c0, d0 = formation_start_states(CFG, formation)
    flown = _core.maneuver_final_states(CFG.core_dict(), c0, d0, [formation_phase(formation, CFG.e, dur, 0.0, False)])
    c1, d1 = states_after_formation(CFG, c0, formation, dur)
    assert np.abs(flown["chief"] - c1).max() < 1e-5
    assert np.linalg.norm(flown["deputy"][:3] - d1[:3]) < 0.1
    if formation.kind == "pco":
        _, d_no_gain = formation_start_states(CFG, formation, c1)
        assert np.linalg.norm(flown["deputy"][:3] - d_no_gain[:3]) > 1.0


def test_plan_rescaled_for_a_lighter_deputy_keeps_its_arrival(plans):
    # A plan made for 7 kg flown by a 6.94 kg deputy (0.9 % lighter, about what 50 orbits
    # of station keeping use): unscaled it overshoots by metres, rescaled by the mass
    # ratio it arrives where the plan said (to the burns' small change of shape).
    plan, c0, d0 = plans[("ATO -> ATO", "optimized")]
    assert plan.mass_kg == CFG.wet_mass_kg
    light = 6.94
    cfg = planning_core_dict(CFG, deputy_mass_kg=light)
    def arrival(p):
        out = _core.maneuver_final_states(cfg, c0, d0, [p.to_phase()], _turned_axis(p, c0))
        return out["rel_hill"] - p.target_rel_hill
    scaled = plan.for_mass(light)
    assert scaled.on_time_s == pytest.approx(plan.on_time_s * light / CFG.wet_mass_kg, rel=1e-12)
    e_scaled, e_raw = arrival(scaled), arrival(plan)
    assert np.max(np.abs(e_raw[:3] - plan.predicted_error_hill[:3])) > 2.0
    assert np.max(np.abs(e_scaled[:3] - plan.predicted_error_hill[:3])) < 0.1
    assert ManeuverPlan.from_json(scaled.to_json()).mass_kg == light
