"""Built-in scenarios, their packaged copies, the paper's defaults and the JSON Schema."""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path

import jsonschema
import numpy as np
import pytest
from formflight import scenarios_builtin
from formflight.scenario import (
    FormationPhase,
    MissionScenario,
    ReconfigurationPhase,
    SeparationPhase,
    StationKeepingScenario,
    builtin_names,
    json_schema,
    load_scenario,
    validate_scenario,
)

ROOT = Path(__file__).resolve().parents[1]
# The one copy of the built-in scenarios: the package's (what `pip install` ships).
SCENARIOS = sorted(Path(scenarios_builtin.__file__).parent.glob("*.toml"))


def test_the_builtin_names_are_the_packaged_files():
    assert [p.stem for p in SCENARIOS] == builtin_names()
    assert {"canx45", "sk_ato1000", "sk_pco100", "propagation_demo"} <= set(builtin_names())


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_repo_scenarios_load_and_round_trip(path):
    model = load_scenario(path)
    again = validate_scenario(json.loads(json.dumps(model.model_dump(mode="json"))))
    assert again == model
    assert load_scenario(path.stem) == model


def test_canx45_is_the_papers_mission():
    # Eyer et al. 2010, section 9 / Table 1: four formations of 50 orbits with
    # reconfigurations between them after the separation.
    m = load_scenario("canx45")
    assert isinstance(m, MissionScenario)
    kinds = [type(p) for p in m.phases]
    assert kinds == [SeparationPhase, FormationPhase, ReconfigurationPhase, FormationPhase,
                     ReconfigurationPhase, FormationPhase, ReconfigurationPhase, FormationPhase]
    forms = [(p.formation.kind, p.formation.separation_m, p.orbits) for p in m.phases if isinstance(p, FormationPhase)]
    assert forms == [("ato", 1000.0, 50), ("ato", 500.0, 50), ("pco", 50.0, 50), ("pco", 100.0, 50)]
    assert all(p.max_overshoot_m == 2.5 for p in m.phases if isinstance(p, ReconfigurationPhase))
    assert m.navigation.mode == "hybrid" and m.navigation.gps.outages
    assert m.dynamics.gravity_degree == 6
    assert m.dv_budget_m_s is None  # from the propellant by the rocket equation: 14.22 m/s
    assert m.thruster.propellant_kg == pytest.approx(0.28408, abs=1e-5)


def test_defaults_are_the_papers_settings():
    # Eyer et al. 2010: 5 mN thrust, 7 kg, Isp 35 s (section 2); GNC 5 s, PWM 65 s (section 6);
    # prediction horizon 50 s (6.1); GPS noise ranges 2-5 m, 5-10 cm/s, 2-5 cm, 1-3 cm/s (2.3);
    # 20-50 outages per orbit of 5-360 s with a 30 s warm start (section 7).
    sk = StationKeepingScenario()
    assert (sk.thruster.thrust_n, sk.deputy.wet_mass_kg, sk.thruster.isp_s) == (0.005, 7.0, 35.0)
    assert (sk.gnc.gnc_period_s, sk.gnc.pwm_period_s, sk.dynamics.step_s) == (5.0, 65.0, 1.0)
    assert sk.attitude.horizon_s == 50.0 and sk.attitude.prediction
    g = sk.navigation.gps
    assert 2 <= g.abs_pos_sigma_m <= 5 and 0.05 <= g.abs_vel_sigma_m_s <= 0.10
    assert 0.02 <= g.rel_pos_sigma_m <= 0.05 and 0.01 <= g.rel_vel_sigma_m_s <= 0.03
    assert (g.outages_per_orbit_min, g.outages_per_orbit_max) == (20, 50)
    assert (g.outage_duration_min_s, g.outage_duration_max_s, g.warm_start_s) == (5.0, 360.0, 30.0)
    # 650 km: period 2 pi sqrt(a^3/mu) = 5863.7 s with the EGM2008 radius and GM.
    a = 6378136.3 + 650e3
    assert math.isclose(sk.chief.period_s(), 2 * math.pi * math.sqrt(a**3 / 3.986004415e14), rel_tol=1e-15)
    assert 5863 < sk.chief.period_s() < 5864.5


def test_python_api_applies_the_same_checks():
    with pytest.raises(Exception) as exc:
        StationKeepingScenario(thruster={"thrust_n": -1.0})
    assert "thrust_n" in str(exc.value)
    from formflight.scenario import ScenarioError

    with pytest.raises(ScenarioError) as exc2:
        validate_scenario({"kind": "station_keeping", "gnc": {"pwm_period_s": 160.0}})
    assert [p.path for p in exc2.value.problems] == ["gnc.pwm_period_s"]


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_json_schema_accepts_the_builtins(path):
    schema = json_schema()
    jsonschema.validate(tomllib.loads(path.read_text()), schema)


def test_json_schema_rejects_unknown_keys_and_covers_every_kind():
    schema = json_schema()
    kinds = {d["properties"]["kind"]["const"] for d in schema["$defs"].values()
             if "kind" in d.get("properties", {}) and "const" in d["properties"]["kind"]
             and d["title"].endswith("Scenario")}
    assert kinds == {"propagation", "station_keeping", "mission", "cluster"}
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate({"kind": "propagation", "chief": {"altitude_km": 650}}, schema)


def test_cluster_model_takes_the_papers_table_1():
    # Kimmich 2009, Table 1 (km in the paper): lead (6678, 0), chasers (6970, 20), (6480, 50).
    m = load_scenario("kimmich2009")
    assert [s.role for s in m.satellites] == ["lead", "chaser", "chaser"]
    assert [(s.pos_x_m, s.pos_y_m) for s in m.satellites] == [(6678e3, 0.0), (6970e3, 20e3), (6480e3, 50e3)]
    assert (m.t_f_s, m.replan_s, m.keep_out_m) == (200.0, 30.0, 200.0)
    assert m.dynamics.gravity_degree == 1  # two-body, as the paper


def _key_paths(model, prefix=""):
    import typing

    from pydantic import BaseModel

    def sub(ann):
        for a in (typing.get_args(ann) or (ann,)):
            if isinstance(a, type) and issubclass(a, BaseModel):
                return a
            if typing.get_args(a) and (r := sub(a)) is not None:
                return r
        return None

    for name, f in model.model_fields.items():
        path = prefix + name
        m = sub(f.annotation)
        if name in ("montecarlo", "phases") or m is None:
            yield path
        else:
            is_list = typing.get_origin(f.annotation) is list
            yield path + ("[]" if is_list else "")
            yield from _key_paths(m, path + ("[]." if is_list else "."))


def test_docs_list_every_key_with_its_unit():
    from formflight.scenario import ClusterScenario, MonteCarlo, PropagationScenario

    text = (ROOT / "docs" / "scenarios.md").read_text()
    models = [(PropagationScenario, ""), (StationKeepingScenario, ""), (MissionScenario, ""),
              (ClusterScenario, ""), (SeparationPhase, "phases[]."), (FormationPhase, "phases[]."),
              (ReconfigurationPhase, "phases[]."), (MonteCarlo, "montecarlo.")]
    missing = [p for m, pre in models for p in _key_paths(m, pre) if f"| `{p}` |" not in text]
    assert not missing, missing


def test_cluster_circular_starts_are_circular():
    # No velocity given: v = sqrt(mu / r) along normal x r, so v . r = 0 and the specific
    # energy is -mu / (2 r) (a circular orbit's closed form).
    from formflight.scenario import loads_scenario

    m = loads_scenario('schema_version = 1\nkind = "cluster"\n[[satellites]]\nname = "lead"\nrole = "lead"\n'
                       'pos_x_m = 6678000.0\npos_y_m = 0.0\n[[satellites]]\nname = "c1"\npos_x_m = 6970000.0\n'
                       'pos_y_m = 20000.0\n')
    mu = 3.986004415e14
    st = m.initial_states_eci(mu)
    for s in st:
        r = np.linalg.norm(s[:3])
        assert abs(np.dot(s[:3], s[3:])) < 1e-6 * r
        assert math.isclose(0.5 * np.dot(s[3:], s[3:]) - mu / r, -mu / (2 * r), rel_tol=1e-14)
        assert s[5] == 0.0 and np.cross(s[:3], s[3:])[2] > 0  # prograde about +z
    assert m.lead_index() == 0


def test_schema_command_prints_the_json_schema():
    from formflight.cli.main import app
    from typer.testing import CliRunner

    res = CliRunner().invoke(app, ["schema"])
    assert res.exit_code == 0
    assert json.loads(res.stdout) == json_schema()


def test_python_construction_runs_the_cross_field_checks():
    # The checks across keys guard direct construction and assignment too.
    import pydantic

    with pytest.raises(pydantic.ValidationError, match="gnc.pwm_period_s: value 200.0"):
        StationKeepingScenario(gnc={"pwm_period_s": 200.0})
    sk = StationKeepingScenario()
    with pytest.raises(ValueError, match="a whole multiple of gnc.gnc_period_s"):
        sk.gnc = {"pwm_period_s": 63.0}


def test_unstable_pwm_period_only_when_asked_for():
    from formflight.scenario import ScenarioError

    with pytest.raises(ScenarioError, match="gnc.pwm_period_s"):
        validate_scenario({"kind": "station_keeping", "gnc": {"pwm_period_s": 200.0}})
    m = validate_scenario({"kind": "station_keeping", "gnc": {"pwm_period_s": 200.0, "allow_unstable_pwm": True}})
    assert m.gnc.pwm_period_s == 200.0
    with pytest.raises(ScenarioError, match="whole multiple"):
        validate_scenario({"kind": "station_keeping", "gnc": {"pwm_period_s": 201.0, "allow_unstable_pwm": True}})
