"""The built-in canx45_paper: the CanX-4&5 mission under the paper's conditions, flown whole
(50 orbits per formation, about 15 s) and held against the paper's Table 1 (Eyer, Damaren,
Zee & Cannon 2010, section 9): each formation's dV per orbit within 30 %, each RMS tracking
error and each reconfiguration's arrival error within a factor 3.

Rows measured outside those bounds are strict xfails naming the measured cause
(docs/validation.md, "CanX-4&5 mission: the paper's conditions"): they fail the suite once
they come inside."""

import math

import formflight as ff
import pytest
from formflight.mission.conditions import mission_conditions
from formflight.scenario.station_keeping import (
    FormationPhase,
    ReconfigurationPhase,
    SeparationPhase,
)

# Eyer et al. (2010), Table 1: dV [m/s] (per orbit for formations) and tracking (formations,
# RMS) or overshoot (maneuvers) error [m].
TABLE1 = {
    "Separation": (0.1017, 6.81),
    "1000 m ATO": (0.0595, 0.236),
    "ATO -> ATO": (0.0880, 3.68),
    "500 m ATO": (0.0299, 0.127),
    "ATO -> PCO": (0.1204, 3.29),
    "50 m PCO": (0.0138, 0.110),
    "PCO -> PCO": (0.0849, 3.49),
    "100 m PCO": (0.0275, 0.0165),
}
FORMATIONS = ["1000 m ATO", "500 m ATO", "50 m PCO", "100 m PCO"]
RECONFIGURATIONS = ["ATO -> ATO", "ATO -> PCO", "PCO -> PCO"]
# Section 4.4: perigee altitude >= 550 km, apogee altitude <= 900 km.
MIN_PERIGEE_M, MAX_APOGEE_M = 550e3, 900e3

_HCW_MISS = ("the paper's method at e = 0.0246: eq. 29's HCW transition matrix mispredicts the one-orbit "
             "transfer by e x separation x ~7 (~170 m at 1000 m); no start times meet the 2.5 m constraint")
KNOWN_OFF = {
    ("rms", "1000 m ATO"): "the separation's open-loop miss enters the all-orbit RMS, over the 0.44 m "
                           "osculating-reference floor",
    ("rms", "100 m PCO"): "the PCO -> PCO open-loop miss (5-7 m) enters the all-orbit RMS",
    ("arrival", "ATO -> ATO"): _HCW_MISS,
    ("arrival", "ATO -> PCO"): _HCW_MISS,
}


def _check(kind: str, name: str):
    reason = KNOWN_OFF.get((kind, name))
    return pytest.param(name, marks=pytest.mark.xfail(strict=True, reason=reason)) if reason else name


@pytest.fixture(scope="module")
def paper_run():
    r = ff.run(ff.load("canx45_paper"), seed=0)
    return {p["name"]: p for p in r.summary["phases"]}, r.summary


def test_canx45_paper_states_the_papers_conditions():
    sc = ff.load("canx45_paper")
    c = mission_conditions(sc)
    assert c["perigee_altitude_m"] >= MIN_PERIGEE_M and c["apogee_altitude_m"] <= MAX_APOGEE_M
    # The largest e the envelope allows at its mid altitude: (900 - 550) / 2 km over a.
    a = sc.chief.semi_major_axis_m()
    assert sc.chief.e == pytest.approx(175e3 / a, abs=1e-4)
    forms = [p for p in sc.phases if isinstance(p, FormationPhase)]
    # Section 4.4: elliptical references for the ATOs, circular for the PCOs.
    assert [p.formation.resolved_reference(sc.chief.e) for p in forms] == ["elliptical"] * 2 + ["circular"] * 2
    assert all(p.settle_orbits == 0 for p in forms)
    maneuvers = [p for p in sc.phases if isinstance(p, (SeparationPhase, ReconfigurationPhase))]
    assert all(p.optimize and not p.midcourse_correction and not p.aim_point_correction for p in maneuvers)
    assert sc.truth is None and sc.dynamics.gravity_degree == 6
    assert c["truth_model"] == "J2..J6 zonal, the same as the onboard model"
    # canx45 stays formflight's choice.
    base = mission_conditions(ff.load("canx45"))
    assert (base["midcourse_correction"], base["aim_point_correction"]) == ("on", "on")


@pytest.mark.parametrize("name", FORMATIONS)
def test_formation_dv_per_orbit_within_30_percent_of_table1(paper_run, name):
    rows, _ = paper_run
    assert rows[name]["dv_per_orbit_m_s"] == pytest.approx(TABLE1[name][0], rel=0.30)


@pytest.mark.parametrize("name", [_check("rms", n) for n in FORMATIONS])
def test_rms_tracking_error_within_a_factor_3_of_table1(paper_run, name):
    rows, _ = paper_run
    ratio = rows[name]["rms_tracking_error_m"] / TABLE1[name][1]
    assert 1 / 3 <= ratio <= 3, f"{name}: {rows[name]['rms_tracking_error_m']:.4f} m, {ratio:.2f}x the paper"


@pytest.mark.parametrize("name", [_check("arrival", n) for n in RECONFIGURATIONS])
def test_arrival_error_within_a_factor_3_of_table1(paper_run, name):
    rows, _ = paper_run
    ratio = rows[name]["overshoot_m"] / TABLE1[name][1]
    assert 1 / 3 <= ratio <= 3, f"{name}: {rows[name]['overshoot_m']:.2f} m, {ratio:.2f}x the paper"


def test_summary_gives_ratios_measures_and_requirements(paper_run):
    rows, s = paper_run
    for name, (pdv, perr) in TABLE1.items():
        p = rows[name]
        dv = p["dv_per_orbit_m_s"] if p["kind"] == "formation" else p["dv_m_s"]
        err = p["rms_tracking_error_m"] if p["kind"] == "formation" else p["overshoot_m"]
        assert (p["paper_dv_m_s"], p["paper_error_m"]) == (pdv, perr)
        assert p["dv_ratio"] == pytest.approx(dv / pdv, rel=1e-12)
        assert p["error_ratio"] == pytest.approx(err / perr, rel=1e-12)
        assert p["error_measure"] == ("RMS tracking error over all orbits" if p["kind"] == "formation"
                                      else "arrival position error")
    req = {q["limit"]: q for q in s["requirements"]}
    # The mission requirements: < 1 m control, < 10 cm relative navigation, 14.22 m/s of dV.
    assert set(req) == {"< 1 m", "< 0.1 m", "< 14.22 m/s"}
    worst = max(rows[n]["rms_tracking_error_m"] for n in FORMATIONS)
    assert req["< 1 m"]["measured"] == worst and req["< 1 m"]["passed"] == (worst < 1.0)
    assert req["< 14.22 m/s"]["passed"] == (s["total_dv_m_s"] < 14.22)
    nav = req["< 0.1 m"]["measured"]
    assert nav is not None and math.isfinite(nav) and req["< 0.1 m"]["passed"] == (nav < 0.1)
    assert s["conditions"]["chief_e"] == 0.0246 and s["conditions"]["midcourse_correction"] == "off"


def test_settle_orbits_out_of_range_is_refused_with_its_key():
    import json

    from formflight import _core
    from formflight.runners.fiona_runner import lqr_gain_of
    from formflight.scenario import ScenarioError, validate_scenario

    sc = ff.load("canx45_paper")
    k = next(i for i, p in enumerate(sc.phases) if isinstance(p, FormationPhase))
    bad = sc.model_dump(mode="json")
    bad["phases"][k]["settle_orbits"] = 50.5
    with pytest.raises(ScenarioError) as exc:
        validate_scenario(bad)
    assert [(p.path, p.value) for p in exc.value.problems] == [(f"phases.{k}.settle_orbits", 50.5)]
    # The core refuses it on its own, naming the key, the value and what is allowed.
    core = sc.to_core()
    core["phases"][k]["settle_orbits"] = -1.0
    with pytest.raises(Exception, match=rf"phases\.{k}\.settle_orbits.*-1.*>= 0 and <= orbits \(50\)"):
        _core.mission_simulation(json.dumps(core), 0, 0, lqr_gain_of(sc))
